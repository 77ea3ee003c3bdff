//! The `[es]` section: evolution strategies on the Q-network's weights (Salimans et al.
//! 2017), the alternative learning rule of `learning.algorithm = "es"`, and the imitation
//! that can start it.

use crate::error::Error;
use serde::{Deserialize, Serialize};

/// Evolution-strategy settings (used when `learning.algorithm = "es"`).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EsConfig {
    /// Antithetic pairs per generation (default: 24, i.e. 48 candidates).
    pub pairs: usize,
    /// Noise standard deviation on the weights (default: 0.05).
    pub sigma: f64,
    /// Adam step size (default: 0.02).
    pub learning_rate: f64,
    /// L2 weight decay per step (default: 0.001).
    pub weight_decay: f64,
    /// Starts each candidate flies per generation: the nominal and randomly perturbed ones
    /// (default: 2).
    pub starts: usize,
    /// What a candidate is ranked by: "mean_reward" or "return" (default: mean_reward); see
    /// [`EsFitness`].
    pub fitness: EsFitness,
    /// Added to a flight's fitness when it flies the full trial and ends within the capture
    /// tolerances of both targets (reward units; default: 0). Larger than the spread of the
    /// returns, it ranks every capturing candidate above every other, then by fitness.
    pub capture_bonus: f64,
    /// The bonus needs the final errors within this fraction of the task's capture
    /// tolerances (default: 1.0; 0.5 asks for a margin, so that capture survives other starts).
    pub capture_fraction: f64,
    /// DAgger rounds imitating the proportional controller before the search (see
    /// `train::imitate`; default: 0, off: the search starts from random weights).
    pub imitate_rounds: usize,
    /// Passes over the gathered examples per imitation round (default: 10).
    pub imitate_epochs: usize,
    /// Adam step size of the imitation (default: 0.01).
    pub imitate_learning_rate: f64,
}

impl Default for EsConfig {
    fn default() -> Self {
        EsConfig {
            pairs: 24,
            sigma: 0.05,
            learning_rate: 0.02,
            weight_decay: 0.001,
            starts: 2,
            fitness: EsFitness::MeanReward,
            capture_bonus: 0.0,
            capture_fraction: 1.0,
            imitate_rounds: 0,
            imitate_epochs: 10,
            imitate_learning_rate: 0.01,
        }
    }
}

impl EsConfig {
    /// Checks the settings; errors name the key.
    pub fn validate(&self) -> Result<(), Error> {
        let bad = |key: &str, why: &str| Err(Error::invalid(&format!("es.{key}"), why));
        let positive = |v: f64| v > 0.0 && v.is_finite();
        if self.pairs == 0 {
            return bad("pairs", "must be at least 1");
        }
        if self.starts == 0 {
            return bad("starts", "must be at least 1");
        }
        if !positive(self.sigma) {
            return bad("sigma", "must be > 0");
        }
        if !positive(self.learning_rate) {
            return bad("learning_rate", "must be > 0");
        }
        if self.imitate_rounds > 0 && !positive(self.imitate_learning_rate) {
            return bad("imitate_learning_rate", "must be > 0");
        }
        Ok(())
    }
}

/// What an evolution-strategy candidate is ranked by (`es.fitness`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EsFitness {
    /// The undiscounted mean reward over the whole trial, a crash charging every missing step
    /// at the terminal value's rate, so the last seconds count as much as the first.
    MeanReward,
    /// The discounted return the Q(λ) agent maximises (with γ = 0.99 at 10 Hz it barely sees
    /// the trial's end).
    Return,
}
