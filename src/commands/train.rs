//! `ftma train` and `ftma eval`: flags to library calls, results to text.

use crate::backend::{self, Backend, BackendChoice};
use crate::cli::{AdapterArgs, DeviceArgs, EvalArgs, TrainArgs};
use crate::commands::config::layers_of;
use crate::commands::{json_line, json_text};
use crate::config::TrainConfig;
use crate::error::Error;
use crate::store::write_json;
use crate::train::{meta, out_dir, Agent, Reporting, Setup};

/// Resolves the config of `ftma train`: defaults < file (or the embedded default) <
/// --params-json < --set < --backend.
pub fn resolve(a: &TrainArgs) -> Result<TrainConfig, Error> {
    let mut cfg = layers_of(&a.layers).resolve(&[])?;
    if let Some(b) = a.backend {
        cfg.backend = b;
    }
    Ok(cfg)
}

/// Runs `ftma train` on the backend the config (or `--backend`) names.
pub fn run(a: &TrainArgs, adapter: &AdapterArgs) -> Result<String, Error> {
    let cfg = resolve(a)?;
    let backend = backend::from_flags(Some(cfg.backend), BackendChoice::Auto, adapter.name.as_deref(), !a.quiet)?;
    if let Some(o) = &a.out {
        out_dir::prepare(o, a.overwrite)?;
    }
    let stop = super::signals::train_stop()?;
    let report = Reporting { quiet: a.quiet || a.json, progress: a.progress, tensorboard: a.tensorboard, stop: Some(stop) };
    let summary = crate::train::train(cfg, a.out.as_deref(), &report, &backend)?;
    if a.json {
        json_line(&summary)
    } else {
        json_text(&summary)
    }
}

/// Runs `ftma eval` on the backend `--backend` names (default auto).
pub fn eval(a: &EvalArgs, device: &DeviceArgs) -> Result<String, Error> {
    check_checkpoint_files(a)?;
    let backend = backend::from_flags(device.backend, BackendChoice::Auto, device.adapter.name.as_deref(), !a.json)?;
    eval_on(a, &backend)
}

/// The checkpoint and its JSON sidecar exist (checked before a backend is chosen).
fn check_checkpoint_files(a: &EvalArgs) -> Result<(), Error> {
    if !a.checkpoint.is_file() {
        return Err(Error::Usage(format!(
            "--checkpoint {}: no such file (ftma train writes DIR/checkpoints/agentNNN.safetensors)",
            a.checkpoint.display()
        )));
    }
    let side_path = a.checkpoint.with_extension("json");
    if !side_path.is_file() {
        return Err(Error::Usage(format!(
            "--checkpoint {}: its sidecar {} (config and agent, written beside it by ftma train) is missing",
            a.checkpoint.display(),
            side_path.display()
        )));
    }
    Ok(())
}

/// One entry of a checkpoint's identity (its metadata `key`) must equal `expected` (what
/// `whose` says); a missing entry or another value is refused, naming the checkpoint (exit 3).
fn check_identity(
    a: &EvalArgs,
    meta: &crate::train::checkpoint::Meta,
    key: &str,
    expected: Option<&str>,
    whose: &str,
) -> Result<(), Error> {
    let found = meta.get(key).map(String::as_str);
    if found.is_some() && found == expected {
        return Ok(());
    }
    Err(Error::Config(format!(
        "{}: the weights do not belong to {}: checkpoint {key} is {}, {whose} says {}",
        a.checkpoint.display(),
        a.checkpoint.with_extension("json").display(),
        found.map_or("missing".to_string(), |v| format!("'{v}'")),
        expected.map_or("nothing".to_string(), |v| format!("'{v}'"))
    )))
}

/// Evaluates the checkpoint of `a` on `backend` (the ACMI export shares it).
pub fn eval_on(a: &EvalArgs, backend: &Backend) -> Result<String, Error> {
    if a.trials == 0 {
        return Err(Error::Usage("--trials must be at least 1".into()));
    }
    check_checkpoint_files(a)?;
    let side_path = a.checkpoint.with_extension("json");
    let side: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&side_path).map_err(|e| Error::io(&side_path, e))?)
        .map_err(|e| Error::Config(format!("{}: {e}", side_path.display())))?;
    let trained: TrainConfig =
        serde_json::from_value(side["config"].clone()).map_err(|e| Error::Config(format!("{}: config: {e}", side_path.display())))?;
    trained.validate()?;
    let cfg = &trained;
    let (net, ages, meta) = crate::train::checkpoint::load_agent(&a.checkpoint)?;
    let agent_of = side["agent"].as_u64().map(|v| v.to_string());
    let trials_of = side["trials"].as_u64().map(|v| v.to_string());
    let aircraft_of = side["aircraft"].as_str().map(str::to_string);
    // The checkpoint's identity against its sidecar and the resolved configuration (the
    // network's own shape is checked against the configured observation and tableau below).
    let want: [(&str, Option<String>, &str); 6] = [
        ("aircraft", Some(cfg.aircraft.name.clone()), "the sidecar's configuration"),
        ("aircraft", aircraft_of, "the sidecar"),
        ("agent", agent_of, "the sidecar"),
        ("trials", trials_of, "the sidecar"),
        ("inputs", Some(crate::task::observation::N.to_string()), "the observation"),
        ("hidden", Some(cfg.network.hidden.to_string()), "the sidecar's configuration"),
    ];
    for (key, expected, whose) in want {
        check_identity(a, &meta, key, expected.as_deref(), whose)?;
    }
    // The flags laid over the checkpoint's configuration, refused where the policy cannot
    // serve them.
    let mut cfg = trained.clone();
    if a.config.is_some() || !a.set.is_empty() {
        let file = match &a.config {
            Some(p) => Some((p.display().to_string(), std::fs::read_to_string(p).map_err(|e| Error::io(p, e))?)),
            None => None,
        };
        cfg = trained.resolve_over(file.as_ref().map(|(n, t)| (n.as_str(), t.as_str())), &a.set)?;
        crate::config::policy_serves(&trained, &cfg)?;
    }
    cfg.eval.perturbed = a.trials - 1;
    cfg.validate()?;
    cfg.check_memory(1)?; // ftma eval evaluates one agent
    let setup = Setup::new(cfg)?;
    let tableau = setup.world.tableau.len().to_string();
    check_identity(a, &meta, "tableau", Some(&tableau), "the configured tableau")?;
    check_identity(a, &meta, "outputs", Some(&tableau), "the configured tableau")?;
    if net.outputs != setup.world.tableau.len() || net.inputs != crate::task::observation::N || net.hidden != setup.cfg.network.hidden {
        return Err(Error::Config(format!("{}: the network does not match the configured tableau/observation", a.checkpoint.display())));
    }
    let mut agent = Agent::new(side["agent"].as_u64().unwrap_or(0) as usize, &setup);
    agent.net = net;
    agent.ages = ages;
    agent.trials_done = side["trials"].as_u64().unwrap_or(0) as usize;
    let started = std::time::Instant::now();
    if let Some(o) = &a.out {
        out_dir::prepare(o, a.overwrite)?;
        let info = meta::RunInfo { cfg: &setup.cfg, backend, member: None, resumed_from_trial: None };
        meta::RunMeta::start(&info).write(o)?;
    }
    let (summary, rows) = crate::train::run::evaluate_and_summarise(
        &setup,
        std::slice::from_ref(&agent),
        a.out.as_deref(),
        &[],
        started.elapsed().as_secs_f64(),
        backend.rollout().as_mut(),
        backend.name(),
    )?;
    if let Some(o) = &a.out {
        write_json(&o.join("eval.json"), &serde_json::json!({"summary": summary, "flights": rows}))?;
        meta::finish(o, "complete", started.elapsed().as_secs_f64())?;
    }
    if a.json {
        json_line(&summary)
    } else {
        json_text(&rows)
    }
}
