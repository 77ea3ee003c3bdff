//! What a training trial hands back, whichever learning rule ran it: one metrics row per
//! agent, the flights ([`TrialOutcome`]), the batch learner's rows, and where the time went
//! ([`TrialTiming`]).

use crate::backend::Episode;
use crate::train::metrics::TrialMetrics;

/// Where a training trial's time went.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct TrialTiming {
    /// Flying the trial (observations, network forward passes, actions, the FDM).
    pub rollout_s: f64,
    /// Backward Q(λ) replay and the GA, all agents.
    pub learn_s: f64,
    /// Decisions flown, all agents.
    pub decisions: usize,
    /// Of the rollout: moving the history back from the device (0 on the CPU executor).
    pub transfer_s: f64,
    /// Of learning: the Q(λ) replay and the GA generation (wall time, split in the
    /// proportion of their thread time).
    pub replay_s: f64,
    pub ga_s: f64,
}

/// A training trial's results.
#[derive(Debug, Clone)]
pub struct TrialOutcome {
    /// One metrics row per agent, in agent order.
    pub rows: Vec<TrialMetrics>,
    /// The flights (the batch learner: each agent's greedy flight), in agent order.
    pub episodes: Vec<Episode>,
    /// The batch learner's row per agent (learning.jsonl); empty for the other rules.
    pub batch: Vec<BatchRow>,
    pub timing: TrialTiming,
}

/// One agent's batch in a trial, as `learning.jsonl` records it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BatchRow {
    pub agent: usize,
    pub trial: usize,
    /// Flights in the batch (the greedy one included) and ε of the exploring ones.
    pub flights: usize,
    pub epsilon: f64,
    /// Over the exploring flights: fraction captured, fraction ending in a crash or
    /// departure, mean discounted return.
    pub explore_captured_fraction: f64,
    pub explore_crash_fraction: f64,
    pub explore_return_mean: f64,
    /// The greedy flight's return and whether it captured.
    pub greedy_return: f64,
    pub greedy_captured: bool,
    /// Mean ½(Q − G)² and gradient norm over the update's steps; steps taken.
    pub loss: f64,
    pub grad_norm: f64,
    pub updates: usize,
    /// Mean over the batch's decisions of max_a Q − min_a Q (the action gap the critic sees).
    pub q_spread_mean: f64,
}
