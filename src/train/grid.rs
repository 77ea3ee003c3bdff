//! The held-out grid of an envelope-trained run: every agent greedily (the evaluation ε)
//! and the proportional controller, from the nominal start to each grid pair's targets
//! (`envelope.grid_*`); one row per flight for `grid.jsonl` and the captured fractions for
//! the summary.

use crate::backend::cpu;
use crate::backend::{Flights, Pilots, Rollout};
use crate::error::Error;
use crate::stats::mean;
use crate::train::agent::{pilots, Agent};
use crate::train::envelope::grid_targets;
use crate::train::returns::{flight_metrics, task_return};
use crate::train::setup::Setup;
use serde::Serialize;

/// One flight to one grid pair.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GridRow {
    /// The agent's index, or "pcontrol".
    pub pilot: String,
    pub target_altitude_ft: f64,
    pub target_mach: f64,
    pub delta_altitude_ft: f64,
    pub delta_mach: f64,
    pub end: String,
    pub captured: bool,
    pub final_abs_dh_ft: f64,
    pub final_abs_dmach: f64,
    /// The flight's return without the shaping term.
    pub task_return: f64,
}

/// The grid's flights and captured fractions.
#[derive(Debug, Clone, PartialEq)]
pub struct GridResult {
    pub rows: Vec<GridRow>,
    /// Agents' flights that captured, of all agents' grid flights.
    pub captured_fraction: f64,
    /// The proportional controller's.
    pub pcontrol_captured_fraction: f64,
    pub pairs: usize,
}

/// Flies the grid (agents on `rollout`, the controller on the CPU executor).
pub fn fly_grid(setup: &Setup, agents: &[Agent], rollout: &mut dyn Rollout) -> Result<GridResult, Error> {
    let cfg = &setup.cfg;
    let deltas = cfg.envelope.grid();
    let targets = grid_targets(&cfg.envelope, &cfg.task);
    let pairs = targets.len();
    let world = setup.world.with_pairs(vec![setup.world.starts[0].clone(); pairs], targets.clone());
    let flights = Flights::every_start(agents.len(), pairs);
    let flown = rollout.fly(&world, &pilots(agents, true, 0x4000_0000 | cfg.trials as u32), &flights)?;
    let p_eps = cpu::fly(&world, &Pilots::Proportional(cfg.baseline), &Flights::from_each_start(pairs));
    let row = |pilot: String, k: usize, ep: &crate::backend::Episode, sc: &crate::train::returns::Scales| {
        let m = flight_metrics(setup, sc, ep, 0, cfg.trials, "grid", k);
        GridRow {
            pilot,
            target_altitude_ft: targets[k][0],
            target_mach: targets[k][1],
            delta_altitude_ft: deltas[k][0],
            delta_mach: deltas[k][1],
            end: m.end,
            captured: m.captured,
            final_abs_dh_ft: m.final_abs_dh_ft,
            final_abs_dmach: m.final_abs_dmach,
            task_return: task_return(sc, ep),
        }
    };
    let n = agents.len().max(1);
    let mut rows: Vec<GridRow> =
        flown.episodes.iter().enumerate().map(|(i, ep)| row(agents[i % n].index.to_string(), i / n, ep, &agents[i % n].scales())).collect();
    let captured = |rs: &[GridRow]| mean(&rs.iter().map(|r| r.captured as u8 as f64).collect::<Vec<_>>());
    let captured_fraction = captured(&rows);
    let p_rows: Vec<GridRow> = p_eps.iter().enumerate().map(|(k, ep)| row("pcontrol".into(), k, ep, &setup.scales())).collect();
    let pcontrol_captured_fraction = captured(&p_rows);
    rows.extend(p_rows);
    Ok(GridResult { rows, captured_fraction, pcontrol_captured_fraction, pairs })
}
