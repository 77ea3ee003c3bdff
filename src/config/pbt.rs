//! The `[pbt]` section: population-based training of a batch-learner population
//! (Jaderberg et al. 2017): every `every_trials` trials, the worst `fraction` of the agents
//! copy a random one of the best `fraction` (weights and learner state) and perturb its
//! hyperparameters.

use crate::error::Error;
use serde::{Deserialize, Serialize};

/// Population-based training (used with `learning.algorithm = "pqn"`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PbtConfig {
    /// Trials between exploit-and-explore steps (default: 0, off).
    pub every_trials: usize,
    /// Fraction of the population that copies, and that is copied from (default: 0.25; at
    /// least one agent each when on).
    pub fraction: f64,
    /// Each perturbed hyperparameter is multiplied by one of these two factors, drawn with
    /// equal odds (default: [0.8, 1.25]). Perturbed: `pqn.learning_rate` and the exploring
    /// flights' final ε `pqn.epsilon_end` (clamped to [0, 1]).
    pub factors: [f64; 2],
}

impl Default for PbtConfig {
    fn default() -> Self {
        PbtConfig { every_trials: 0, fraction: 0.25, factors: [0.8, 1.25] }
    }
}

impl PbtConfig {
    /// Checks the ranges; the error names the key.
    #[allow(clippy::neg_cmp_op_on_partial_ord, reason = "a negated comparison also rejects NaN")]
    pub fn validate(&self) -> Result<(), Error> {
        if !(self.fraction > 0.0 && self.fraction <= 0.5) {
            return Err(Error::invalid("pbt.fraction", format!("{} is outside (0, 0.5]", self.fraction)));
        }
        if !self.factors.iter().all(|f| *f > 0.0 && f.is_finite()) {
            return Err(Error::invalid("pbt.factors", format!("{:?}: both factors must be finite and > 0", self.factors)));
        }
        Ok(())
    }
}
