//! The end of a sweep member: its evaluation as a stand-alone run of its configuration would
//! have it (summary, baselines, checkpoint), then summary.json and, last, result.json.

use crate::backend::Rollout;
use crate::config::TrainConfig;
use crate::error::Error;
use crate::store::write_json;
use crate::sweep::member::append_metrics;
use crate::sweep::options::RunOptions;
use crate::sweep::plan::Member;
use crate::sweep::state::STATE_FILE;
use crate::train::agent::Agent;
use crate::train::meta;
use crate::train::metrics::{Summary, TrialMetrics};
use crate::train::run::{evaluate_and_summarise, save_checkpoints, summary_json};
use crate::train::setup::{scales, Setup};
use std::path::Path;

/// Evaluates one trained member (its config swapped into `setup` for the call, so the
/// summary, baselines and checkpoint sidecar are those of a stand-alone run of it) and, with
/// `dir`, writes its trajectories and checkpoint.
#[allow(clippy::too_many_arguments, reason = "a member, its context and the executor")]
pub fn evaluate_member(
    setup: &mut Setup,
    cfg: &TrainConfig,
    agent: &Agent,
    rows: &[Vec<TrialMetrics>],
    dir: Option<&Path>,
    wall_s: f64,
    rollout: &mut dyn Rollout,
    backend: &str,
) -> Result<(Summary, Vec<TrialMetrics>), Error> {
    let saved_cfg = std::mem::replace(&mut setup.cfg, cfg.clone());
    let saved = (setup.reward_scale, setup.terminal_value);
    (setup.reward_scale, setup.terminal_value) = scales(cfg);
    let r = evaluate_and_summarise(setup, std::slice::from_ref(agent), dir, rows, wall_s, rollout, backend).and_then(|(s, eval_rows)| {
        if let Some(d) = dir {
            save_checkpoints(&d.join("checkpoints"), setup, std::slice::from_ref(agent))?;
        }
        Ok((s, eval_rows))
    });
    setup.cfg = saved_cfg;
    (setup.reward_scale, setup.terminal_value) = saved;
    r
}

/// Evaluates a member and writes its summary and, last, its result.json.
#[allow(clippy::too_many_arguments, reason = "one member's context, passed once")]
pub(crate) fn finish_member(
    setup: &mut Setup,
    m: &Member,
    agent: &Agent,
    rows: &[Vec<TrialMetrics>],
    dir: &Path,
    train_s: f64,
    t1: std::time::Instant,
    rollout: &mut dyn Rollout,
    opts: &RunOptions,
) -> Result<(), Error> {
    let (backend, tensorboard) = (&opts.backend, opts.tensorboard);
    let (mut summary, eval_rows) = evaluate_member(setup, &m.cfg, agent, rows, Some(dir), train_s, rollout, backend.name())?;
    summary.wall_s = train_s + t1.elapsed().as_secs_f64();
    append_metrics(dir, &eval_rows, tensorboard.then_some(m.cfg.trials))?;
    write_json(&dir.join("summary.json"), &summary_json(&summary, backend))?;
    meta::finish(dir, "complete", summary.wall_s)?;
    let result = serde_json::json!({
        "status": "complete",
        "id": m.id,
        "agent": m.index,
        "point": m.point,
        "repeat": m.repeat,
        "seed": m.seed,
        "overrides": m.overrides,
        "trials": m.cfg.trials,
        "version": env!("CARGO_PKG_VERSION"),
        "summary": summary,
        // results.csv cells, formatted from the exact values (JSON number parsing may be off
        // by an ulp).
        "row": summary_cells(&summary),
    });
    write_json(&dir.join("result.json"), &result)?;
    let _ = std::fs::remove_file(dir.join(STATE_FILE));
    Ok(())
}

/// A summary's fields as results.csv cells.
pub fn summary_cells(summary: &Summary) -> serde_json::Map<String, serde_json::Value> {
    match serde_json::to_value(summary) {
        Ok(serde_json::Value::Object(m)) => {
            m.into_iter().map(|(k, v)| (k, serde_json::Value::String(crate::sweep::collect::cell(&v)))).collect()
        }
        _ => serde_json::Map::new(),
    }
}
