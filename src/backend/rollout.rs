//! The seam between the learner and the executors: a [`Rollout`] flies trials of a
//! [`World`] by [`Pilots`] (a read-only view of each agent's network and exploration, or a
//! fixed baseline pilot) and hands back the [`Episode`]s. The CPU executor
//! ([`super::cpu::CpuRollout`]) and the GPU one (`gpu::GpuRollout`) implement it; the
//! trainer, evaluation and evolution strategies call it without knowing which they hold.

use crate::agent::network::QNet;
use crate::backend::history::Episode;
use crate::error::Error;
use crate::task::baselines::PGains;
use crate::task::World;

/// How one agent flies: its network and how it explores (nothing it learns with).
#[derive(Debug, Clone, Copy)]
pub struct NetPilot<'a> {
    pub net: &'a QNet,
    /// Seed and index keying the agent's counter-based ε-greedy draws.
    pub seed: u32,
    pub index: u32,
    /// Exploration probability in training and in evaluation.
    pub epsilon: f32,
    pub eval_epsilon: f32,
    /// Decisions an exploratory training action is held for (evaluation: 1).
    pub explore_hold: usize,
}

/// Who flies a batch of flights.
#[derive(Debug, Clone)]
pub enum Pilots<'a> {
    /// Agents' networks, ε-greedy with each one's training ε (or evaluation ε when `eval`);
    /// `trial` is the counter of the draws.
    Nets { nets: Vec<NetPilot<'a>>, eval: bool, trial: u32 },
    /// Hold trim: always the tableau's no-op.
    HoldTrim,
    /// The proportional controller, using the tableau's actions.
    Proportional(PGains),
}

/// The seed of the models' random numbers (turbulence, sensor noise; `Batch::seed`) for a
/// batch of flights: a training trial's own (from its counter `trial`), so each trial flies
/// its own gusts and noise; 0 for evaluation and the baseline pilots, so every evaluation
/// (and every agent in it) flies the same air.
pub fn model_seed(eval: bool, trial: u32) -> u32 {
    if eval {
        0
    } else {
        trial.wrapping_add(1).wrapping_mul(0x9E37_79B9)
    }
}

impl Pilots<'_> {
    /// [`model_seed`] of these pilots: a training trial's for agents' networks, else 0.
    pub fn model_seed(&self) -> u32 {
        match self {
            Pilots::Nets { eval, trial, .. } => model_seed(*eval, *trial),
            Pilots::HoldTrim | Pilots::Proportional(_) => 0,
        }
    }
}

/// Which flights to fly: flight `i` starts from `world.starts[start_of[i]]` and is flown by
/// pilot `pilot_of[i]` (an index into [`Pilots::Nets`]'s nets; ignored by fixed pilots).
#[derive(Debug, Clone, PartialEq)]
pub struct Flights {
    pub start_of: Vec<usize>,
    pub pilot_of: Vec<usize>,
    /// The number each flight's model random numbers are keyed on (the `ftma/instance`
    /// property; default: the flight's position). The GPU numbers flights by position.
    pub instance_of: Option<Vec<u32>>,
}

impl Flights {
    /// `n` flights from start 0, flight `i` by pilot `i`.
    pub fn one_each(n: usize) -> Self {
        Flights { start_of: vec![0; n], pilot_of: (0..n).collect(), instance_of: None }
    }

    /// Every pilot of `pilots` from every start of `starts`, in the order (start, pilot).
    pub fn every_start(pilots: usize, starts: usize) -> Self {
        let n = pilots * starts;
        Flights { start_of: (0..n).map(|i| i / pilots).collect(), pilot_of: (0..n).map(|i| i % pilots).collect(), instance_of: None }
    }

    /// One flight from each start (for a fixed pilot).
    pub fn from_each_start(starts: usize) -> Self {
        Flights { start_of: (0..starts).collect(), pilot_of: vec![0; starts], instance_of: None }
    }

    /// Number of flights.
    pub fn len(&self) -> usize {
        self.start_of.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.start_of.is_empty()
    }
}

/// Flights flown.
#[derive(Debug, Clone, PartialEq)]
pub struct Flown {
    /// One episode per flight, in the order of [`Flights`].
    pub episodes: Vec<Episode>,
    /// Seconds spent moving the history back from a device (0 on the CPU).
    pub transfer_s: f64,
}

/// An executor of whole trials. Every implementation flies the same episodes (steps, ends,
/// final states) within the executors' f32 agreement.
pub trait Rollout {
    /// Flies `flights` of `world` by `pilots`.
    fn fly(&mut self, world: &World, pilots: &Pilots, flights: &Flights) -> Result<Flown, Error>;
}
