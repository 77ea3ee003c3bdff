//! A run's memory, estimated from its configuration before anything is allocated or
//! written, and the limit it must fit under: `FTMA_MEMORY_LIMIT_GIB` when set, else the
//! machine's total memory (`MemTotal` of /proc/meminfo), else [`DEFAULT_LIMIT_GIB`].
//!
//! The estimate is simple and errs low (it counts only the big parts, with a small model),
//! so a refusal means the run could not have fitted: the aircraft state of every flight
//! flown at once, the history of one trial of those flights, and every agent's network.

use super::train_config::TrainConfig;
use crate::error::Error;
use crate::task::observation::N;

/// The limit where neither `FTMA_MEMORY_LIMIT_GIB` nor /proc/meminfo gives one (GiB).
pub const DEFAULT_LIMIT_GIB: f64 = 16.0;
/// Model slots per instance the estimate assumes (the smallest shipped aircraft has more).
pub const MIN_SLOTS: f64 = 256.0;
/// Bytes of one recorded decision besides its Q-values and hidden activations: two
/// observations of `N` f32, the costs, two vector headers.
const STEP_BYTES: f64 = (2 * N * 4 + 2 * 24 + 32) as f64;
/// Actions of the smallest tableau (the paper's Table 1).
const MIN_ACTIONS: f64 = 5.0;
const GIB: f64 = (1u64 << 30) as f64;

/// The parts of the estimate (bytes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// Flights flown at once (the most of training, evaluation with its baselines, and
    /// the teacher flights).
    pub flights: f64,
    /// Their aircraft state.
    pub state: f64,
    /// One trial's history of them.
    pub history: f64,
    /// Every agent's network (weights, momentum, masks).
    pub networks: f64,
}

impl Estimate {
    /// The total (bytes).
    pub fn total(&self) -> f64 {
        self.state + self.history + self.networks
    }
}

impl TrainConfig {
    /// The memory estimate of a run of this configuration in which `eval_agents` agents are
    /// evaluated (all of them in `ftma train`, one in `ftma eval`). In f64, so no size
    /// overflows.
    pub fn memory_estimate(&self, eval_agents: usize) -> Estimate {
        let agents = self.agents as f64;
        let starts = self.eval.perturbed as f64 + 1.0;
        // Evaluation flies every agent from every start, then the two baselines from each.
        let flights = agents.max((eval_agents as f64 + 2.0) * starts).max(self.learning.teacher_flights as f64);
        let steps = (self.task.trial_seconds * self.task.decision_hz).max(0.0);
        let hidden = self.network.hidden as f64;
        let per_step = STEP_BYTES + 4.0 * (hidden + MIN_ACTIONS);
        let inputs = N as f64 + 1.0;
        // w1 and its momentum (f32), its mask (bool); w2 and its momentum (f32).
        let per_net = hidden * inputs * 9.0 + MIN_ACTIONS * (hidden + 1.0) * 8.0;
        Estimate { flights, state: flights * MIN_SLOTS * 4.0, history: flights * steps * per_step, networks: agents * per_net }
    }

    /// Refuses (exit 3) a configuration whose [`TrainConfig::memory_estimate`] exceeds
    /// [`memory_limit`], with both figures.
    pub fn check_memory(&self, eval_agents: usize) -> Result<(), Error> {
        let (limit, source) = memory_limit()?;
        let e = self.memory_estimate(eval_agents);
        if e.total() <= limit {
            return Ok(());
        }
        let g = |b: f64| if b / GIB >= 1e4 { format!("{:.3e}", b / GIB) } else { format!("{:.1}", b / GIB) };
        Err(Error::Config(format!(
            "the run needs at least {} GiB of memory (history of a trial {}, aircraft state {}, networks {}; {} flights at once, \
             agents = {}, network.hidden = {}, {} steps a trial from task.trial_seconds × task.decision_hz, eval.perturbed = {}) \
             but the limit is {} GiB ({source})",
            g(e.total()),
            g(e.history),
            g(e.state),
            g(e.networks),
            e.flights,
            self.agents,
            self.network.hidden,
            self.task.trial_seconds * self.task.decision_hz,
            self.eval.perturbed,
            g(limit),
        )))
    }
}

/// The memory limit (bytes) and where it comes from.
pub fn memory_limit() -> Result<(f64, String), Error> {
    if let Some(v) = std::env::var_os("FTMA_MEMORY_LIMIT_GIB") {
        let s = v.to_string_lossy();
        return match s.trim().parse::<f64>() {
            Ok(g) if g > 0.0 && g.is_finite() => Ok((g * GIB, "FTMA_MEMORY_LIMIT_GIB".into())),
            _ => Err(Error::Config(format!("FTMA_MEMORY_LIMIT_GIB='{s}' is not a positive number of GiB"))),
        };
    }
    if let Some(kib) = mem_total_kib() {
        return Ok((kib * 1024.0, "the machine's total memory, /proc/meminfo; set FTMA_MEMORY_LIMIT_GIB to change it".into()));
    }
    Ok((DEFAULT_LIMIT_GIB * GIB, "the default; set FTMA_MEMORY_LIMIT_GIB to change it".into()))
}

/// `MemTotal` of /proc/meminfo (KiB), None where there is none.
fn mem_total_kib() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_fit_and_huge_sizes_do_not() {
        let d = TrainConfig::default();
        assert!(d.memory_estimate(d.agents).total() < GIB, "{:?}", d.memory_estimate(d.agents));
        assert!(d.check_memory(d.agents).is_ok());
        let limit = memory_limit().unwrap().0;
        let huge = |f: &dyn Fn(&mut TrainConfig)| {
            let mut c = TrainConfig::default();
            f(&mut c);
            assert!(c.memory_estimate(c.agents).total() > limit);
            let e = c.check_memory(c.agents).unwrap_err();
            assert_eq!(e.exit_code(), 3);
            assert!(e.to_string().contains("GiB of memory") && e.to_string().contains("but the limit is"), "{e}");
        };
        huge(&|c| c.agents = 1_000_000_000);
        huge(&|c| c.network.hidden = 100_000_000);
        huge(&|c| c.task.trial_seconds = 1e12);
        huge(&|c| c.eval.perturbed = 1_000_000_000);
    }
}
