//! Per-agent, per-trial metrics rows (written to metrics.jsonl and metrics.csv as each trial
//! ends by [`crate::train::metrics_writer`]), and the run summary.

use serde::Serialize;

/// One agent's trial.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrialMetrics {
    pub agent: usize,
    pub trial: usize,
    /// "train", "eval", or a baseline name.
    pub kind: String,
    /// Index of the start (0 nominal, then perturbed).
    pub start: usize,
    pub steps: usize,
    pub end: String,
    /// Mean and median of ξ_t = |δ_t| / max(|y_t|, floor) over the trial.
    pub xi_mean: f64,
    pub xi_median: f64,
    /// 1 − mean ξ: the seed paper's "prediction accuracy".
    pub accuracy: f64,
    /// max_a Q(s_0, a), the network's estimate of the trial's return.
    pub q0: f64,
    /// The discounted return actually collected: Σ γ^t r_t, plus γ^T × the terminal value
    /// after a crash or departure.
    pub mc_return: f64,
    /// As `mc_return`, but a time-limit end adds γ^T max_a Q(s_T) (comparable with q0).
    pub mc_return_bootstrapped: f64,
    /// Σ of the raw (unscaled) per-step costs.
    pub total_cost: f64,
    pub final_abs_dh_ft: f64,
    pub final_abs_dmach: f64,
    /// Seconds within the capture tolerance of both targets.
    pub seconds_in_tolerance: f64,
    /// Whether the trial ended within tolerance of both targets after the full duration.
    pub captured: bool,
    /// Fraction of decisions that were exploratory draws.
    pub explore_fraction: f64,
    /// Q-values above zero seen although every reward is negative (a divergence alarm).
    pub q_positive: bool,
    /// Largest |Q| seen in the trial.
    pub q_abs_max: f64,
}

/// CSV header, in field order.
pub const CSV_HEADER: &str = "agent,trial,kind,start,steps,end,xi_mean,xi_median,accuracy,q0,mc_return,mc_return_bootstrapped,total_cost,final_abs_dh_ft,final_abs_dmach,seconds_in_tolerance,captured,explore_fraction,q_positive,q_abs_max";

impl TrialMetrics {
    /// One CSV row.
    pub fn csv_row(&self) -> String {
        format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            self.agent,
            self.trial,
            self.kind,
            self.start,
            self.steps,
            self.end,
            self.xi_mean,
            self.xi_median,
            self.accuracy,
            self.q0,
            self.mc_return,
            self.mc_return_bootstrapped,
            self.total_cost,
            self.final_abs_dh_ft,
            self.final_abs_dmach,
            self.seconds_in_tolerance,
            self.captured,
            self.explore_fraction,
            self.q_positive,
            self.q_abs_max
        )
    }
}

/// One metrics row as a JSON line (NaN as null).
pub fn metrics_json(row: &TrialMetrics) -> Result<String, crate::error::Error> {
    serde_json::to_string(row).map_err(|e| crate::error::Error::Serialize { what: "a metrics row".into(), message: e.to_string() })
}

/// The run summary `ftma train --json` prints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    pub aircraft: String,
    pub agents: usize,
    pub trials: usize,
    pub backend: String,
    pub wall_s: f64,
    /// Mean over agents of the mean accuracy of their first (last) 50 trials.
    pub accuracy_first50_mean: f64,
    pub accuracy_last50_mean: f64,
    /// Median accuracy of the last 50 trials (ξ's mean is dragged by near-zero targets).
    pub accuracy_last50_median: f64,
    pub steps_last50_mean: f64,
    pub crash_or_departure_last50_fraction: f64,
    /// Evaluation flights (ε = 0) from every start, every agent.
    pub eval_flights: usize,
    pub eval_full_duration_fraction: f64,
    pub eval_captured_fraction: f64,
    /// Fraction of agents whose every evaluation flight flew the full duration and ended
    /// within tolerance of both targets.
    pub eval_agents_captured_fraction: f64,
    pub eval_final_abs_dh_ft_median: f64,
    pub eval_final_abs_dmach_median: f64,
    pub eval_return_mean: f64,
    /// The same starts flown by the baselines.
    pub baseline_pcontrol_return: f64,
    pub baseline_pcontrol_final_abs_dh_ft: f64,
    pub baseline_pcontrol_final_abs_dmach: f64,
    pub baseline_noop_return: f64,
    /// Trials where Q turned positive while every reward is negative.
    pub q_positive_alarms: usize,
    pub reward_scale: f64,
    pub terminal_value: f64,
    /// The evaluation's and the proportional controller's mean return without the shaping
    /// term (the task's own cost; equal to the returns above when shaping is off).
    pub eval_task_return_mean: f64,
    pub baseline_pcontrol_task_return: f64,
    /// Training flights each agent learned from (trials × flights per trial).
    pub training_flights_per_agent: usize,
    /// Whether training was shown the proportional controller anywhere (teacher lessons, or
    /// the imitation that starts an evolution-strategy search).
    pub teacher_used: bool,
    /// With a training envelope: the held-out grid's pairs, and the fractions of the agents'
    /// and of the proportional controller's grid flights that captured (`grid.jsonl`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub eval_grid_pairs: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub eval_grid_captured_fraction: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub baseline_pcontrol_grid_captured_fraction: Option<f64>,
}
