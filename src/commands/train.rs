//! `ftma train` and `ftma eval`: flags to library calls, results to text.

use crate::backend::{self, Backend, BackendChoice};
use crate::cli::{AdapterArgs, DeviceArgs, EvalArgs, TrainArgs};
use crate::commands::config::layers_of;
use crate::commands::{json_line, json_text};
use crate::config::TrainConfig;
use crate::error::Error;
use crate::store::write_json;
use crate::train::{checkpoint, meta, out_dir, Agent, Reporting, Setup};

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

/// The checkpoint and its JSON sidecar exist (checked before a backend is chosen; a usage
/// error naming `--checkpoint` and the missing file).
fn check_checkpoint_files(a: &EvalArgs) -> Result<(), Error> {
    checkpoint::check_files(&a.checkpoint).map_err(|e| Error::Usage(format!("--checkpoint {e}")))
}

/// Evaluates the checkpoint of `a` on `backend` (the ACMI export shares it).
pub fn eval_on(a: &EvalArgs, backend: &Backend) -> Result<String, Error> {
    if a.trials == 0 {
        return Err(Error::Usage("--trials must be at least 1".into()));
    }
    check_checkpoint_files(a)?;
    let loaded = checkpoint::load_trained(&a.checkpoint)?;
    let trained = &loaded.config;
    // The flags laid over the checkpoint's configuration, refused where the policy cannot
    // serve them.
    let mut cfg = trained.clone();
    if a.config.is_some() || !a.set.is_empty() {
        let file = match &a.config {
            Some(p) => Some((p.display().to_string(), std::fs::read_to_string(p).map_err(|e| Error::io(p, e))?)),
            None => None,
        };
        cfg = trained.resolve_over(file.as_ref().map(|(n, t)| (n.as_str(), t.as_str())), &a.set)?;
        crate::config::policy_serves(trained, &cfg)?;
    }
    cfg.eval.perturbed = a.trials - 1;
    cfg.validate()?;
    cfg.check_memory(1)?; // ftma eval evaluates one agent
    let setup = Setup::new(cfg)?;
    loaded.check_tableau(&a.checkpoint, setup.world.tableau.len())?;
    let mut agent = Agent::new(loaded.agent, &setup);
    agent.net = loaded.net;
    agent.ages = loaded.ages;
    agent.trials_done = loaded.trials;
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
