//! `ftma train` and `ftma eval`.

use crate::cli::{EvalArgs, TrainArgs};
use crate::error::Error;
use crate::train::config::TrainConfig;
use crate::train::trainer::{Agent, Setup};

/// The embedded default configuration.
pub const DEFAULT_CONFIG: &str = include_str!("../../configs/default.toml");

/// Resolves the config of `ftma train`: defaults < file (or the embedded default) < --set <
/// flags.
pub fn resolve(a: &TrainArgs) -> Result<TrainConfig, Error> {
    resolve_layers(&a.layers, a.backend.as_deref())
}

/// Resolves a config file (or the embedded default) and `--set` overrides, then `backend`
/// (the `--backend` flag) over them.
pub fn resolve_layers(layers: &crate::cli::ConfigLayers, backend: Option<&str>) -> Result<TrainConfig, Error> {
    let (name, text) = config_file(layers)?;
    let mut sets = override_sets(layers)?;
    if let Some(b) = backend {
        sets.push(format!("backend=\"{b}\""));
    }
    let cfg = TrainConfig::resolve(Some((&name, &text)), &sets)?;
    crate::backend::BackendChoice::parse(&cfg.backend).map_err(|e| Error::Config(format!("backend: {e}")))?;
    Ok(cfg)
}

/// The overrides in order: `--params-json`'s keys, then `--set`.
pub fn override_sets(layers: &crate::cli::ConfigLayers) -> Result<Vec<String>, Error> {
    let mut sets = match &layers.params_json {
        Some(p) => crate::train::params_json::sets(p)?,
        None => vec![],
    };
    sets.extend(layers.set.iter().cloned());
    Ok(sets)
}

/// The config file's name and text: `--config`, else the embedded default.
pub fn config_file(layers: &crate::cli::ConfigLayers) -> Result<(String, String), Error> {
    Ok(match &layers.config {
        Some(p) => (p.display().to_string(), std::fs::read_to_string(p).map_err(|e| Error::io(p, e))?),
        None => ("configs/default.toml (embedded)".to_string(), DEFAULT_CONFIG.to_string()),
    })
}

/// Runs `ftma train` (adapter from `--adapter` / `WGPU_ADAPTER_NAME` when not given).
pub fn run(a: &TrainArgs) -> Result<String, Error> {
    let adapter = crate::cli::AdapterArgs { name: std::env::var("WGPU_ADAPTER_NAME").ok() };
    run_with(a, &adapter)
}

/// Runs `ftma train` on the backend the config (or `--backend`) names.
pub fn run_with(a: &TrainArgs, adapter: &crate::cli::AdapterArgs) -> Result<String, Error> {
    let cfg = resolve(a)?;
    let backend = crate::backend::from_flags(Some(&cfg.backend), "auto", adapter.name.as_deref(), !a.quiet)?;
    if let Some(o) = &a.out {
        crate::train::out_dir::prepare(o, a.overwrite)?;
    }
    let report = crate::train::run::Reporting { quiet: a.quiet || a.json, progress: a.progress, tensorboard: a.tensorboard };
    let summary = crate::train::run::train_with(cfg, a.out.as_deref(), &report, &backend)?;
    let json = serde_json::to_string_pretty(&summary).unwrap_or_default();
    if a.json {
        return Ok(serde_json::to_string(&summary).unwrap_or_default());
    }
    Ok(json)
}

/// Runs `ftma eval` on the CPU executor.
pub fn eval(a: &EvalArgs) -> Result<String, Error> {
    eval_on(a, &crate::backend::Backend::Cpu)
}

/// Runs `ftma eval` on the backend `--backend` names (default auto).
pub fn eval_with(a: &EvalArgs, device: &crate::cli::DeviceArgs) -> Result<String, Error> {
    check_checkpoint_files(a)?;
    let backend = crate::backend::from_flags(device.backend.as_deref(), "auto", device.adapter.name.as_deref(), !a.json)?;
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

fn eval_on(a: &EvalArgs, backend: &crate::backend::Backend) -> Result<String, Error> {
    if a.trials == 0 {
        return Err(Error::Usage("--trials must be at least 1".into()));
    }
    check_checkpoint_files(a)?;
    let side_path = a.checkpoint.with_extension("json");
    let side: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&side_path).map_err(|e| Error::io(&side_path, e))?)
        .map_err(|e| Error::Config(format!("{}: {e}", side_path.display())))?;
    let mut cfg: TrainConfig =
        serde_json::from_value(side["config"].clone()).map_err(|e| Error::Config(format!("{}: config: {e}", side_path.display())))?;
    cfg.eval.perturbed = a.trials - 1;
    cfg.validate()?;
    let (net, ages, _) = crate::train::checkpoint::load_agent(&a.checkpoint)?;
    let setup = Setup::new(cfg)?;
    if net.outputs != setup.tableau.len() || net.inputs != crate::task::observation::N {
        return Err(Error::Config(format!("{}: the network does not match the configured tableau/observation", a.checkpoint.display())));
    }
    let mut agent = Agent::new(side["agent"].as_u64().unwrap_or(0) as usize, &setup);
    agent.net = net;
    agent.ages = ages;
    agent.trials_done = side["trials"].as_u64().unwrap_or(0) as usize;
    let started = std::time::Instant::now();
    if let Some(o) = &a.out {
        crate::train::out_dir::prepare(o, a.overwrite)?;
        let info = crate::train::meta::RunInfo { cfg: &setup.cfg, backend, member: None, resumed_from_trial: None };
        crate::train::meta::RunMeta::start(&info).write(o)?;
    }
    let mut rollout: Option<Box<dyn crate::train::trainer::Rollout>> = match backend {
        crate::backend::Backend::Cpu => None,
        #[cfg(feature = "gpu")]
        crate::backend::Backend::Gpu(ctx) => Some(Box::new(crate::backend::gpu::GpuRollout::new(ctx.clone()))),
    };
    let (summary, rows) = crate::train::run::evaluate_and_summarise_with(
        &setup,
        std::slice::from_ref(&agent),
        a.out.as_deref(),
        &[],
        started.elapsed().as_secs_f64(),
        rollout.as_mut().map(|r| r.as_mut() as &mut dyn crate::train::trainer::Rollout),
        backend.name(),
    )?;
    if let Some(o) = &a.out {
        let p = o.join("eval.json");
        std::fs::write(&p, serde_json::to_string_pretty(&serde_json::json!({"summary": summary, "flights": rows})).unwrap_or_default())
            .map_err(|e| Error::io(&p, e))?;
        crate::train::meta::finish(o, "complete", started.elapsed().as_secs_f64())?;
    }
    Ok(if a.json { serde_json::to_string(&summary).unwrap_or_default() } else { serde_json::to_string_pretty(&rows).unwrap_or_default() })
}
