//! Per-agent, per-trial metrics (written to metrics.jsonl and metrics.csv as each trial
//! ends, so a killed run keeps what it had), and the run summary.

use serde::Serialize;
use std::io::Write;
use std::path::Path;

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

/// Writes metrics rows to metrics.jsonl and metrics.csv (flushed per trial), and optionally
/// their population statistics as TensorBoard scalars.
pub struct MetricsWriter {
    jsonl: std::io::BufWriter<std::fs::File>,
    csv: std::io::BufWriter<std::fs::File>,
    tensorboard: Option<crate::report::tensorboard::EventWriter>,
}

impl MetricsWriter {
    /// Creates metrics.jsonl and metrics.csv (with its header) in `dir`.
    pub fn create(dir: &Path) -> std::io::Result<Self> {
        let jsonl = std::io::BufWriter::new(std::fs::File::create(dir.join("metrics.jsonl"))?);
        let mut csv = std::io::BufWriter::new(std::fs::File::create(dir.join("metrics.csv"))?);
        writeln!(csv, "{CSV_HEADER}")?;
        Ok(MetricsWriter { jsonl, csv, tensorboard: None })
    }

    /// Also writes each batch of rows as TensorBoard scalars into `dir`.
    pub fn with_tensorboard(mut self, dir: &Path) -> std::io::Result<Self> {
        self.tensorboard = Some(crate::report::tensorboard::EventWriter::create(dir)?);
        Ok(self)
    }

    /// Appends `rows` (one trial of every agent, or an evaluation) and flushes.
    pub fn write(&mut self, rows: &[TrialMetrics]) -> std::io::Result<()> {
        for r in rows {
            writeln!(self.jsonl, "{}", serde_json::to_string(r).unwrap_or_default())?;
            writeln!(self.csv, "{}", r.csv_row())?;
        }
        self.jsonl.flush()?;
        self.csv.flush()?;
        if let Some(tb) = self.tensorboard.as_mut() {
            tb.rows(rows)?;
        }
        Ok(())
    }
}

/// Median of a slice (NaN for an empty one).
pub fn median(v: &[f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let mut s: Vec<f64> = v.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    if n % 2 == 1 {
        s[n / 2]
    } else {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    }
}

/// Mean of a slice (NaN for an empty one).
pub fn mean(v: &[f64]) -> f64 {
    if v.is_empty() {
        f64::NAN
    } else {
        v.iter().sum::<f64>() / v.len() as f64
    }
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
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn medians() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
        assert!(median(&[]).is_nan());
    }
}
