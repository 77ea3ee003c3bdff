//! A run's TensorBoard scalars (`--tensorboard`): the population statistics of each trial's
//! metrics rows (`train/accuracy_median`, `train/return_mean`, ...) at the trial's step and,
//! after training, those of the evaluation and baselines (`eval/...`, `pcontrol/...`,
//! `noop/...`) one step past the last trial, written through [`crate::store::tensorboard`].

use crate::stats::{mean, median};
use crate::store::tensorboard::EventWriter;
use crate::train::metrics::TrialMetrics;
use std::path::Path;

/// An event file and the step its next non-training rows get.
pub struct ScalarLog {
    events: EventWriter,
    /// The step given to rows that are not training trials (one past the last trial seen).
    next_step: i64,
}

impl ScalarLog {
    /// Creates a new event file in `dir`.
    pub fn create(dir: &Path) -> std::io::Result<Self> {
        Ok(ScalarLog { events: EventWriter::create(dir)?, next_step: 0 })
    }

    /// Gives rows that are not training trials step `step` (until a later trial is seen):
    /// for a log that only gets a run's evaluation.
    pub fn starting_at(mut self, step: i64) -> Self {
        self.next_step = step;
        self
    }

    /// The file written.
    pub fn path(&self) -> &Path {
        self.events.path()
    }

    /// Writes the statistics of one batch of metrics rows (one trial of every agent, or the
    /// evaluation): training rows at their trial, other rows one step past the last trial.
    pub fn rows(&mut self, rows: &[TrialMetrics]) -> std::io::Result<()> {
        let train: Vec<&TrialMetrics> = rows.iter().filter(|r| r.kind == "train").collect();
        if let Some(step) = train.iter().map(|r| r.trial as i64).max() {
            self.events.scalars(step, &statistics("train", &train))?;
            self.next_step = self.next_step.max(step + 1);
        }
        let mut kinds: Vec<&str> = rows.iter().map(|r| r.kind.as_str()).filter(|k| *k != "train").collect();
        kinds.sort_unstable();
        kinds.dedup();
        for kind in kinds {
            let of: Vec<&TrialMetrics> = rows.iter().filter(|r| r.kind == kind).collect();
            self.events.scalars(self.next_step, &statistics(kind, &of))?;
        }
        Ok(())
    }
}

/// Population statistics of `rows` under `prefix/`. Non-finite values (ξ of a trial with no
/// steps) are left out of a tag rather than written as NaN.
pub fn statistics(prefix: &str, rows: &[&TrialMetrics]) -> Vec<(String, f32)> {
    let col = |f: &dyn Fn(&TrialMetrics) -> f64| rows.iter().map(|r| f(r)).filter(|x| x.is_finite()).collect::<Vec<f64>>();
    let ended = rows.iter().filter(|r| r.end != "time_limit").count() as f64;
    let captured = rows.iter().filter(|r| r.captured).count() as f64;
    let n = rows.len().max(1) as f64;
    let mut out = vec![];
    let mut both = |name: &str, v: Vec<f64>| {
        if !v.is_empty() {
            out.push((format!("{prefix}/{name}_mean"), mean(&v) as f32));
            out.push((format!("{prefix}/{name}_median"), median(&v) as f32));
        }
    };
    both("accuracy", col(&|r| r.accuracy));
    both("xi", col(&|r| r.xi_mean));
    both("steps", col(&|r| r.steps as f64));
    both("return", col(&|r| r.mc_return));
    both("q0", col(&|r| r.q0));
    both("total_cost", col(&|r| r.total_cost));
    both("final_abs_dh_ft", col(&|r| r.final_abs_dh_ft));
    both("final_abs_dmach", col(&|r| r.final_abs_dmach));
    both("seconds_in_tolerance", col(&|r| r.seconds_in_tolerance));
    both("explore_fraction", col(&|r| r.explore_fraction));
    out.push((format!("{prefix}/crash_or_departure_fraction"), (ended / n) as f32));
    out.push((format!("{prefix}/captured_fraction"), (captured / n) as f32));
    out
}
