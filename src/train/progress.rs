//! Progress of long work on stderr: `--progress auto|bar|lines|never` (default auto: a
//! line refreshed in place on a terminal, plain lines every 5% otherwise, so SLURM and CI logs
//! get no control characters).

use crate::log::ProgressMode;
use crate::stats::{mean, median};
use crate::train::metrics::TrialMetrics;

/// Per-trial progress of `ftma train` on stderr.
pub struct Progress {
    mode: ProgressMode,
    total: usize,
    started: std::time::Instant,
    every: usize,
}

impl Progress {
    /// Progress over `total` trials (`Auto` resolved against stderr here).
    pub fn new(total: usize, mode: ProgressMode) -> Self {
        Progress { mode: mode.resolve(), total, started: std::time::Instant::now(), every: (total / 20).max(1) }
    }

    /// Reports trial `trial` (0-based) from its rows.
    pub fn tick(&self, trial: usize, rows: &[TrialMetrics]) {
        let due = (trial + 1).is_multiple_of(self.every) || trial + 1 == self.total;
        match self.mode {
            ProgressMode::Never => return,
            ProgressMode::Lines | ProgressMode::Auto if !due => return,
            _ => {}
        }
        let acc = median(&rows.iter().map(|r| r.accuracy).collect::<Vec<_>>());
        let steps = mean(&rows.iter().map(|r| r.steps as f64).collect::<Vec<_>>());
        let ended = rows.iter().filter(|r| r.end != "time_limit").count();
        let dh = median(&rows.iter().map(|r| r.final_abs_dh_ft).collect::<Vec<_>>());
        let el = self.started.elapsed().as_secs_f64();
        let eta = el / (trial + 1) as f64 * (self.total - trial - 1) as f64;
        let line = format!(
            "trial {}/{}  accuracy(median) {:.3}  steps {:.0}  crash/depart {}/{}  final |dH| {:.0} ft  {:.0}s elapsed, {:.0}s left",
            trial + 1,
            self.total,
            acc,
            steps,
            ended,
            rows.len(),
            dh,
            el,
            eta
        );
        if self.mode == ProgressMode::Bar {
            crate::log::bar(&line);
            if trial + 1 == self.total {
                crate::log::end_bar();
            }
        } else {
            crate::log::progress(line);
        }
    }
}
