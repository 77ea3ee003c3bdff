//! A training run end to end, as `ftma train` does it: set up, train the population with
//! progress on the chosen executor, write metrics as trials end, evaluate, fly the
//! baselines, save checkpoints and the summary, with `meta.json` from start to end.

use crate::backend::{Backend, Pilots, Rollout};
use crate::config::{Algorithm, TrainConfig};
use crate::error::Error;
use crate::log::ProgressMode;
use crate::stats::{mean, median};
use crate::store::{append_jsonl, write_json};
use crate::train::agent::Agent;
use crate::train::checkpoint;
use crate::train::evaluate::{baseline, evaluate};
use crate::train::metrics::{Summary, TrialMetrics};
use crate::train::metrics_writer::MetricsWriter;
use crate::train::progress::Progress;
use crate::train::returns::task_return;
use crate::train::setup::Setup;
use crate::train::trajectory::write_trajectory;
use crate::train::trial::train_trial;
use std::collections::BTreeMap;
use std::path::Path;

/// Saves every agent's checkpoint (safetensors + JSON sidecar) into `dir`.
pub fn save_checkpoints(dir: &Path, setup: &Setup, agents: &[Agent]) -> Result<(), Error> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    for a in agents {
        let base = dir.join(format!("agent{:03}", a.index));
        let meta = BTreeMap::from([
            ("agent".to_string(), a.index.to_string()),
            ("trials".to_string(), a.trials_done.to_string()),
            ("format".to_string(), "ftma-qnet-1".to_string()),
            ("aircraft".to_string(), setup.cfg.aircraft.name.clone()),
            ("tableau".to_string(), setup.world.tableau.len().to_string()),
        ]);
        checkpoint::save_agent(&base.with_extension("safetensors"), &a.net, &a.ages, &meta)?;
        let side = serde_json::json!({
            "agent": a.index,
            "trials": a.trials_done,
            "aircraft": setup.cfg.aircraft.name,
            "tableau": setup.world.tableau,
            "observation_ranges": setup.world.observer.ranges(),
            "reward_scale": setup.reward_scale,
            "terminal_value": setup.terminal_value,
            "config": setup.cfg,
        });
        write_json(&base.with_extension("json"), &side)?;
    }
    Ok(())
}

/// Evaluation (on `rollout`), baselines (on the CPU executor) and the summary for trained
/// agents; writes trajectories under `out`. `backend` names the executor in the summary.
pub fn evaluate_and_summarise(
    setup: &Setup,
    agents: &[Agent],
    out: Option<&Path>,
    train_rows: &[Vec<TrialMetrics>],
    wall_s: f64,
    rollout: &mut dyn Rollout,
    backend: &str,
) -> Result<(Summary, Vec<TrialMetrics>), Error> {
    let cfg = &setup.cfg;
    let dt = setup.world.decision_dt();
    let n_actions = setup.world.tableau.len();
    let (eval_rows, eval_eps) = evaluate(setup, agents, cfg.trials, rollout)?;
    let (noop_rows, noop_eps) = baseline(setup, &Pilots::HoldTrim, "noop");
    let (p_rows, p_eps) = baseline(setup, &Pilots::Proportional(cfg.baseline), "pcontrol");
    if let Some(out) = out {
        let d = out.join("trajectories");
        std::fs::create_dir_all(&d).map_err(|e| Error::io(&d, e))?;
        for (m, ep) in eval_rows.iter().zip(&eval_eps) {
            write_trajectory(&d.join(format!("eval_agent{:03}_start{}.csv", m.agent, m.start)), ep, dt, n_actions)?;
        }
        for (name, eps) in [("noop", &noop_eps), ("pcontrol", &p_eps)] {
            for (k, ep) in eps.iter().enumerate() {
                write_trajectory(&d.join(format!("{name}_start{k}.csv")), ep, dt, n_actions)?;
            }
        }
    }
    let grid = if cfg.envelope.enabled { Some(crate::train::grid::fly_grid(setup, agents, rollout)?) } else { None };
    if let (Some(out), Some(g)) = (out, &grid) {
        crate::store::write_jsonl(&out.join("grid.jsonl"), &g.rows)?;
    }
    let per_agent = |f: &dyn Fn(&TrialMetrics) -> f64, first: bool| -> f64 {
        let p = agents.len();
        let vals: Vec<f64> = (0..p)
            .map(|a| {
                let v: Vec<f64> = train_rows.iter().map(|rows| f(&rows[a])).collect();
                let n = v.len().min(50);
                mean(if first { &v[..n] } else { &v[v.len() - n..] })
            })
            .collect();
        mean(&vals)
    };
    let last50: Vec<&TrialMetrics> = train_rows.iter().rev().take(50).flat_map(|r| r.iter()).collect();
    let agents_captured =
        (0..agents.len()).filter(|&a| eval_rows.iter().filter(|m| m.agent == agents[a].index).all(|m| m.captured)).count();
    let f = |rows: &[TrialMetrics], g: fn(&TrialMetrics) -> f64| rows.iter().map(g).collect::<Vec<f64>>();
    let summary = Summary {
        aircraft: cfg.aircraft.name.clone(),
        agents: agents.len(),
        trials: cfg.trials,
        backend: backend.into(),
        wall_s,
        accuracy_first50_mean: per_agent(&|m| m.accuracy, true),
        accuracy_last50_mean: per_agent(&|m| m.accuracy, false),
        accuracy_last50_median: median(&last50.iter().map(|m| 1.0 - m.xi_median).collect::<Vec<_>>()),
        steps_last50_mean: mean(&last50.iter().map(|m| m.steps as f64).collect::<Vec<_>>()),
        crash_or_departure_last50_fraction: last50.iter().filter(|m| m.end != "time_limit").count() as f64 / last50.len().max(1) as f64,
        eval_flights: eval_rows.len(),
        eval_full_duration_fraction: eval_rows.iter().filter(|m| m.end == "time_limit").count() as f64 / eval_rows.len().max(1) as f64,
        eval_captured_fraction: eval_rows.iter().filter(|m| m.captured).count() as f64 / eval_rows.len().max(1) as f64,
        eval_agents_captured_fraction: agents_captured as f64 / agents.len().max(1) as f64,
        eval_final_abs_dh_ft_median: median(&f(&eval_rows, |m| m.final_abs_dh_ft)),
        eval_final_abs_dmach_median: median(&f(&eval_rows, |m| m.final_abs_dmach)),
        eval_return_mean: mean(&f(&eval_rows, |m| m.mc_return)),
        baseline_pcontrol_return: mean(&f(&p_rows, |m| m.mc_return)),
        baseline_pcontrol_final_abs_dh_ft: median(&f(&p_rows, |m| m.final_abs_dh_ft)),
        baseline_pcontrol_final_abs_dmach: median(&f(&p_rows, |m| m.final_abs_dmach)),
        baseline_noop_return: mean(&f(&noop_rows, |m| m.mc_return)),
        q_positive_alarms: agents.iter().map(|a| a.q_positive_alarms).sum(),
        reward_scale: setup.reward_scale,
        terminal_value: setup.terminal_value,
        eval_task_return_mean: mean(
            &eval_eps.iter().zip(&eval_rows).map(|(e, m)| task_return(&agent_scales(agents, m.agent), e)).collect::<Vec<_>>(),
        ),
        baseline_pcontrol_task_return: mean(&p_eps.iter().map(|e| task_return(&setup.scales(), e)).collect::<Vec<_>>()),
        training_flights_per_agent: cfg.trials * cfg.flights_per_trial(),
        teacher_used: cfg.teacher_used(),
        eval_grid_pairs: grid.as_ref().map(|g| g.pairs),
        eval_grid_captured_fraction: grid.as_ref().map(|g| g.captured_fraction),
        baseline_pcontrol_grid_captured_fraction: grid.as_ref().map(|g| g.pcontrol_captured_fraction),
    };
    let mut all = eval_rows;
    all.extend(noop_rows);
    all.extend(p_rows);
    Ok((summary, all))
}

/// The scales of the agent with index `index` (the first agent's if none has it).
fn agent_scales(agents: &[Agent], index: usize) -> crate::train::returns::Scales {
    agents.iter().find(|a| a.index == index).unwrap_or(&agents[0]).scales()
}

/// What a run reports besides its files: messages, progress and TensorBoard scalars.
#[derive(Debug, Clone, Copy)]
pub struct Reporting {
    /// No messages at all on stderr.
    pub quiet: bool,
    /// Per-trial (or per-generation) progress; `quiet` turns it off too.
    pub progress: ProgressMode,
    /// Also write TensorBoard scalars (events.out.tfevents.*) into the run directory.
    pub tensorboard: bool,
    /// A stop request (`ftma train` sets it on SIGTERM, SIGINT or SIGUSR1; default none): the
    /// run stops after the trial in flight, saving the agents as trained so far.
    pub stop: Option<&'static std::sync::atomic::AtomicBool>,
}

impl Reporting {
    /// Messages and automatic progress, no TensorBoard file (or nothing at all when `quiet`).
    pub fn new(quiet: bool) -> Self {
        Reporting { quiet, progress: ProgressMode::Auto, tensorboard: false, stop: None }
    }
}

/// Trains as `ftma train` does, the agents' trials (training and evaluation) flown on
/// `backend`; `out` receives config.toml, meta.json (the run's provenance, ending "complete"
/// or "failed"), metrics, trajectories, checkpoints and summary.json (with the adapter).
pub fn train(cfg: TrainConfig, out: Option<&Path>, report: &Reporting, backend: &Backend) -> Result<Summary, Error> {
    let started = std::time::Instant::now();
    if let Some(o) = out {
        std::fs::create_dir_all(o).map_err(|e| Error::io(o, e))?;
        std::fs::write(o.join("config.toml"), crate::train::meta::config_toml(&cfg)?).map_err(|e| Error::io(o.join("config.toml"), e))?;
        let info = crate::train::meta::RunInfo { cfg: &cfg, backend, member: None, resumed_from_trial: None };
        crate::train::meta::RunMeta::start(&info).write(o)?;
    }
    let progress = if report.quiet { ProgressMode::Never } else { report.progress };
    let report = Reporting { progress, ..*report };
    // A panic inside the run still marks meta.json "failed" as it unwinds.
    let _unwinding = out.map(|o| FailedOnUnwind { dir: o, started });
    let result = train_into(cfg, out, &report, backend, started);
    if let Some(o) = out {
        let status = match &result {
            Ok(_) => "complete",
            Err(Error::Interrupted(_)) => "interrupted",
            Err(_) => "failed",
        };
        let ended = crate::train::meta::finish(o, status, started.elapsed().as_secs_f64());
        if result.is_ok() {
            ended?;
        }
    }
    result
}

/// Marks a run's meta.json "failed" when dropped while a panic unwinds through [`train`] (an
/// orderly end has written its own status and drops it without a word).
struct FailedOnUnwind<'a> {
    dir: &'a Path,
    started: std::time::Instant,
}

impl Drop for FailedOnUnwind<'_> {
    fn drop(&mut self) {
        if std::thread::panicking() {
            let _ = crate::train::meta::finish(self.dir, "failed", self.started.elapsed().as_secs_f64());
        }
    }
}

/// The body of [`train`]: trains, evaluates and writes the run's files into `out`.
fn train_into(
    cfg: TrainConfig,
    out: Option<&Path>,
    report: &Reporting,
    backend: &Backend,
    started: std::time::Instant,
) -> Result<Summary, Error> {
    let (quiet, progress) = (report.quiet, report.progress);
    let mut rollout = backend.rollout();
    let setup = Setup::new(cfg)?;
    let cfg = &setup.cfg;
    if !quiet {
        crate::log::info(format!(
            "ftma train: {} agent(s) × {} trial(s) on {} ({}); reward scale {:.3e}, terminal value {:.3}",
            cfg.agents,
            cfg.trials,
            cfg.aircraft.name,
            backend.describe(),
            setup.reward_scale,
            setup.terminal_value
        ));
    }
    let mut agents: Vec<Agent> = (0..cfg.agents).map(|i| Agent::new(i, &setup)).collect();
    let mut writer = match out {
        Some(o) => {
            let w = MetricsWriter::create(o).map_err(|e| Error::io(o.join("metrics.jsonl"), e))?;
            Some(if report.tensorboard { w.with_tensorboard(o).map_err(|e| Error::io(o.join("events.out.tfevents.*"), e))? } else { w })
        }
        None => None,
    };
    if cfg.learning.algorithm == Algorithm::Es {
        let mut write_error = None;
        let (trained, all_rows) = crate::train::es::train(&setup, cfg, !progress.shows(), rollout.as_mut(), None, |_, rows, _| {
            if let (Some(w), Some(o)) = (writer.as_mut(), out) {
                if let Err(e) = w.write(rows) {
                    write_error.get_or_insert(Error::io(o.join("metrics.jsonl"), e));
                }
            }
            write_error.is_none() && !report.stop.is_some_and(|s| s.load(std::sync::atomic::Ordering::SeqCst))
        })?;
        if let Some(e) = write_error {
            return Err(e);
        }
        agents = trained;
        if all_rows.len() < cfg.trials {
            return Err(interrupted(&setup, &agents, out, all_rows.len()));
        }
        return finish(&setup, &agents, out, &all_rows, started.elapsed().as_secs_f64(), writer.as_mut(), rollout.as_mut(), backend);
    }
    let progress = Progress::new(cfg.trials, progress);
    let mut all_rows = Vec::with_capacity(cfg.trials);
    let mut alarmed = vec![false; agents.len()];
    let dt = setup.world.decision_dt();
    let pqn = cfg.learning.algorithm == Algorithm::Pqn;
    let mut batch_log = match (pqn, out) {
        (true, Some(o)) => Some(std::fs::File::create(o.join("learning.jsonl")).map_err(|e| Error::io(o.join("learning.jsonl"), e))?),
        _ => None,
    };
    let mut pbt_log = match (pqn && cfg.pbt.every_trials > 0, out) {
        (true, Some(o)) => Some(std::fs::File::create(o.join("pbt.jsonl")).map_err(|e| Error::io(o.join("pbt.jsonl"), e))?),
        _ => None,
    };
    let mut scores = crate::train::pbt::Scores::new(agents.len());
    for trial in 0..cfg.trials {
        let done = train_trial(&setup, &mut agents, rollout.as_mut(), trial)?;
        if pqn {
            scores.add(crate::train::pbt::greedy_returns(&done.batch));
            let events = scores.step_if_due(&mut agents, &cfg.pbt, cfg.seed, trial, cfg.trials);
            if let (Some(f), Some(o)) = (pbt_log.as_mut(), out) {
                append_jsonl(f, &events, &o.join("pbt.jsonl"))?;
            }
            if let (Some(f), Some(o)) = (batch_log.as_mut(), out) {
                append_jsonl(f, &done.batch, &o.join("learning.jsonl"))?;
            }
        }
        let (rows, eps) = (done.rows, done.episodes);
        for r in &rows {
            if r.q_positive && !alarmed[r.agent] && !quiet {
                crate::log::warn(format!("alarm: agent {} trial {}: Q turned positive (max |Q| {:.3}) although every reward is negative: the critic is diverging", r.agent, trial, r.q_abs_max));
                alarmed[r.agent] = true;
            }
        }
        if let (Some(w), Some(o)) = (writer.as_mut(), out) {
            w.write(&rows).map_err(|e| Error::io(o.join("metrics.jsonl"), e))?;
            if trial + 1 == cfg.trials {
                let d = o.join("trajectories");
                std::fs::create_dir_all(&d).map_err(|e| Error::io(&d, e))?;
                write_trajectory(&d.join("train_last_agent000.csv"), &eps[0], dt, setup.world.tableau.len())?;
            }
        }
        progress.tick(trial, &rows);
        all_rows.push(rows);
        if report.stop.is_some_and(|s| s.load(std::sync::atomic::Ordering::SeqCst)) && trial + 1 < cfg.trials {
            return Err(interrupted(&setup, &agents, out, trial + 1));
        }
    }
    finish(&setup, &agents, out, &all_rows, started.elapsed().as_secs_f64(), writer.as_mut(), rollout.as_mut(), backend)
}

/// A stop after `done` trials: the agents' checkpoints as trained so far (sidecars saying
/// `done` trials) and the error that says so (exit 75). `ftma train` does not resume; a sweep
/// of one member does.
fn interrupted(setup: &Setup, agents: &[Agent], out: Option<&Path>, done: usize) -> Error {
    let trials = setup.cfg.trials;
    let Some(o) = out else { return Error::Interrupted(format!("stopped after trial {done} of {trials} (no --out: nothing saved)")) };
    match save_checkpoints(&o.join("checkpoints"), setup, agents) {
        Ok(()) => Error::Interrupted(format!(
            "stopped after trial {done} of {trials}: the agents as trained so far are in {} (ftma eval reads them; ftma train does not resume, a one-member ftma sweep run does)",
            o.join("checkpoints").display()
        )),
        Err(e) => e,
    }
}

/// Evaluates the trained agents and writes the evaluation rows, checkpoints and summary.json.
#[allow(clippy::too_many_arguments)]
fn finish(
    setup: &Setup,
    agents: &[Agent],
    out: Option<&Path>,
    all_rows: &[Vec<TrialMetrics>],
    wall_s: f64,
    writer: Option<&mut MetricsWriter>,
    rollout: &mut dyn Rollout,
    backend: &Backend,
) -> Result<Summary, Error> {
    let (summary, eval_rows) = evaluate_and_summarise(setup, agents, out, all_rows, wall_s, rollout, backend.name())?;
    if let (Some(w), Some(o)) = (writer, out) {
        w.write(&eval_rows).map_err(|e| Error::io(o.join("metrics.jsonl"), e))?;
        save_checkpoints(&o.join("checkpoints"), setup, agents)?;
        write_json(&o.join("summary.json"), &summary_json(&summary, backend))?;
    }
    Ok(summary)
}

/// A summary as summary.json holds it: its fields, and the GPU adapter when there is one.
pub fn summary_json(summary: &Summary, backend: &Backend) -> serde_json::Value {
    let mut v = serde_json::json!(summary);
    if let (Some(a), Some(obj)) = (backend.adapter(), v.as_object_mut()) {
        obj.insert("adapter".into(), serde_json::json!(a));
    }
    v
}
