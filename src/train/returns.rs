//! How a flight is scored: rewards and returns under a reward scale, terminal value and
//! discount ([`Scales`]), and the metrics rows of a flight ([`flight_metrics`]) and of its
//! learner ([`learner_metrics`]).

use crate::backend::{Episode, Step};
use crate::stats::{mean, median};
use crate::task::cost::inside;
use crate::task::termination::End;
use crate::train::metrics::TrialMetrics;
use crate::train::setup::Setup;

/// How rewards and returns are measured: reward scale, terminal value, discount.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scales {
    pub reward_scale: f64,
    pub terminal_value: f64,
    pub gamma: f64,
}

impl Scales {
    /// A configuration's scales: its reward scale and terminal value (given, or derived as
    /// [`crate::train::setup::scales`] derives them) and its discount.
    pub fn of(cfg: &crate::config::TrainConfig) -> Self {
        let (reward_scale, terminal_value) = crate::train::setup::scales(cfg);
        Scales { reward_scale, terminal_value, gamma: cfg.learning.gamma }
    }

    /// The reward of a step of raw cost `cost` and shaping term `shaping` (reward units):
    /// −scale × cost + shaping.
    pub fn reward(&self, cost: f64, shaping: f64) -> f64 {
        -self.reward_scale * cost + shaping
    }

    /// The value of the state a flight ended in: the terminal value after a crash,
    /// departure or divergence, 0 at the time limit (where a return bootstraps instead).
    pub fn end_value(&self, end: End) -> f64 {
        if end.terminal() {
            self.terminal_value
        } else {
            0.0
        }
    }
}

impl Setup {
    /// The run configuration's scales (used for the baselines).
    pub fn scales(&self) -> Scales {
        Scales { reward_scale: self.reward_scale, terminal_value: self.terminal_value, gamma: self.cfg.learning.gamma }
    }
}

/// The rewards of an episode (reward units).
pub fn rewards(sc: &Scales, ep: &Episode) -> Vec<f64> {
    ep.steps.iter().map(|s| sc.reward(s.cost, s.shaping)).collect()
}

/// Metrics of a flight that do not depend on the learner.
pub fn flight_metrics(setup: &Setup, sc: &Scales, ep: &Episode, agent: usize, trial: usize, kind: &str, start: usize) -> TrialMetrics {
    let gamma = sc.gamma;
    let r = rewards(sc, ep);
    let mut mc = 0.0;
    let mut disc = 1.0;
    for v in &r {
        mc += disc * v;
        disc *= gamma;
    }
    let mc_return = mc + disc * sc.end_value(ep.end);
    let boot = if ep.end.terminal() { sc.terminal_value } else { ep.final_q.iter().copied().fold(f32::NEG_INFINITY, f32::max) as f64 };
    let mc_return_bootstrapped = mc + disc * if boot.is_finite() { boot } else { 0.0 };
    let t = &setup.cfg.task;
    let dt = t.decision_dt();
    let [target_h, target_m] = ep.target;
    let within = |s: &Step| inside(s.h_ft, s.mach, ep.target, [t.capture_altitude_ft, t.capture_mach]);
    let last = ep.steps.last();
    let final_abs_dh_ft = last.map_or(f64::NAN, |s| (s.h_ft as f64 - target_h).abs());
    let final_abs_dmach = last.map_or(f64::NAN, |s| (s.mach as f64 - target_m).abs());
    let captured = ep.end == End::TimeLimit && last.is_some_and(within);
    let q_abs_max = ep.steps.iter().flat_map(|s| s.q.iter()).map(|v| v.abs() as f64).fold(0.0, f64::max);
    TrialMetrics {
        agent,
        trial,
        kind: kind.into(),
        start,
        steps: ep.steps.len(),
        end: ep.end.name().into(),
        xi_mean: f64::NAN,
        xi_median: f64::NAN,
        accuracy: f64::NAN,
        q0: ep.steps.first().map_or(f64::NAN, |s| s.q.iter().copied().fold(f32::NEG_INFINITY, f32::max) as f64),
        mc_return,
        mc_return_bootstrapped,
        total_cost: ep.steps.iter().map(|s| s.cost).sum(),
        final_abs_dh_ft,
        final_abs_dmach,
        seconds_in_tolerance: ep.steps.iter().filter(|s| within(s)).count() as f64 * dt,
        captured,
        explore_fraction: ep.steps.iter().filter(|s| s.explored).count() as f64 / ep.steps.len().max(1) as f64,
        q_positive: false,
        q_abs_max,
    }
}

/// Trials before the Q > 0 alarm is armed: freshly initialised weights give Q-values
/// scattered around 0.
pub const ALARM_WARMUP_TRIALS: usize = 10;

/// The agent-side statistics of an episode: ξ and the Q > 0 alarm (armed after the
/// warm-up trials).
pub fn learner_metrics(m: &mut TrialMetrics, xi: &[f64], rewards: &[f64], ep: &Episode, trial: usize) {
    m.xi_mean = mean(xi);
    m.xi_median = median(xi);
    m.accuracy = 1.0 - m.xi_mean;
    let all_negative = rewards.iter().all(|r| *r < 0.0);
    m.q_positive = trial >= ALARM_WARMUP_TRIALS && all_negative && ep.steps.iter().any(|s| s.q.iter().any(|q| *q > 0.0));
}

/// Q-value rows (f64) of an episode: one per step plus the final state.
pub fn q_rows(ep: &Episode) -> Vec<Vec<f64>> {
    ep.steps
        .iter()
        .map(|s| s.q.iter().map(|v| *v as f64).collect())
        .chain(std::iter::once(ep.final_q.iter().map(|v| *v as f64).collect()))
        .collect()
}

/// A flight's discounted return without the shaping term: Σ γ^t (−scale × cost), plus γ^T
/// × the terminal value after a crash or departure.
pub fn task_return(sc: &Scales, ep: &Episode) -> f64 {
    let mut g = 0.0;
    let mut disc = 1.0;
    for s in &ep.steps {
        g -= disc * sc.reward_scale * s.cost;
        disc *= sc.gamma;
    }
    if ep.end.terminal() {
        g += disc * sc.terminal_value;
    }
    g
}
