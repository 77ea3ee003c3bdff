//! The `[pqn]` section: the from-scratch batch learner of `learning.algorithm = "pqn"`
//! (parallel Q(λ) over each agent's batch of flights, after Gallici et al. 2025), with the
//! published remedies for a small action gap as switches: dueling heads with the advantage
//! scaled (Wang et al. 2016; Tallec et al. 2019), Munchausen's log-policy term (Vieillard et
//! al. 2020) and advantage learning (`learning.advantage_alpha`, Bellemare et al. 2016).
//! γ, λ, the network's size and layer norm come from `[learning]` and `[network]`.

use crate::error::Error;
use serde::{Deserialize, Serialize};

/// Batch-learner settings (used when `learning.algorithm = "pqn"`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PqnConfig {
    /// Flights each agent flies per trial, in one batch (default: 16). The first is flown
    /// greedily (ε = `policy.eval_epsilon`) from the nominal start, so the agent's metrics
    /// row of a trial is its greedy policy's flight; the others explore from training
    /// starts.
    pub flights: usize,
    /// Training starts: trimmed once, perturbed around the nominal start by `eval`'s
    /// spreads with their own random numbers (never the evaluation starts; default: 16).
    pub train_starts: usize,
    /// Passes over a trial's samples (default: 2).
    pub epochs: usize,
    /// Samples per gradient step (default: 512).
    pub minibatch: usize,
    /// Adam step size (default: 3e-4).
    pub learning_rate: f64,
    /// The step size falls linearly to this fraction of `learning_rate` by the last trial
    /// (PQN anneals to 0; default: 1.0, constant).
    pub learning_rate_end_fraction: f64,
    /// Global gradient-norm clip per step (default: 10; 0 = off).
    pub max_grad_norm: f64,
    /// ε of the exploring flights: from `epsilon_start` down to `epsilon_end` linearly over
    /// the first `epsilon_decay_fraction` of the trials (defaults: 1.0, 0.05, 0.5).
    pub epsilon_start: f64,
    pub epsilon_end: f64,
    pub epsilon_decay_fraction: f64,
    /// Dueling head: Q(s, a) = V(s) + c (A(s, a) − mean_b A(s, b)), V and A linear in the
    /// hidden layer (default: false). The executors see the equivalent plain output layer.
    pub dueling: bool,
    /// The advantage scale c of the dueling head (default: 1.0; Tallec et al.'s advantage
    /// updating takes the decision interval in seconds, 0.1 at 10 Hz).
    pub advantage_scale: f64,
    /// Munchausen term α (default: 0, off; the paper's 0.9 is typical): rewards gain
    /// α τ clip(ln π(a|s), `munchausen_clip`, 0) and bootstraps become soft, π = softmax(Q/τ).
    pub munchausen_alpha: f64,
    /// Munchausen temperature τ (reward units; default: 0.03).
    pub munchausen_tau: f64,
    /// Lower clip of the log-policy (default: −1).
    pub munchausen_clip: f64,
}

impl Default for PqnConfig {
    fn default() -> Self {
        PqnConfig {
            flights: 16,
            train_starts: 16,
            epochs: 2,
            minibatch: 512,
            learning_rate: 3e-4,
            learning_rate_end_fraction: 1.0,
            max_grad_norm: 10.0,
            epsilon_start: 1.0,
            epsilon_end: 0.05,
            epsilon_decay_fraction: 0.5,
            dueling: false,
            advantage_scale: 1.0,
            munchausen_alpha: 0.0,
            munchausen_tau: 0.03,
            munchausen_clip: -1.0,
        }
    }
}

impl PqnConfig {
    /// Checks the ranges; the error names the key.
    #[allow(clippy::neg_cmp_op_on_partial_ord, reason = "a negated comparison also rejects NaN")]
    pub fn validate(&self) -> Result<(), Error> {
        let bad = |key: &str, why: String| Err(Error::invalid(&format!("pqn.{key}"), why));
        for (key, v) in [("flights", self.flights), ("epochs", self.epochs), ("minibatch", self.minibatch)] {
            if v == 0 {
                return bad(key, "must be at least 1".into());
            }
        }
        if self.flights > 4096 {
            return bad("flights", format!("{} is above the limit of 4096 flights per agent per trial", self.flights));
        }
        if !(self.learning_rate > 0.0 && self.learning_rate.is_finite()) {
            return bad("learning_rate", format!("{} must be > 0", self.learning_rate));
        }
        for (key, v) in [
            ("learning_rate_end_fraction", self.learning_rate_end_fraction),
            ("epsilon_start", self.epsilon_start),
            ("epsilon_end", self.epsilon_end),
            ("epsilon_decay_fraction", self.epsilon_decay_fraction),
        ] {
            if !(0.0..=1.0).contains(&v) {
                return bad(key, format!("{v} is outside [0, 1]"));
            }
        }
        if !(self.max_grad_norm >= 0.0 && self.max_grad_norm.is_finite()) {
            return bad("max_grad_norm", format!("{} must be >= 0", self.max_grad_norm));
        }
        if !(self.advantage_scale > 0.0 && self.advantage_scale.is_finite()) {
            return bad("advantage_scale", format!("{} must be > 0", self.advantage_scale));
        }
        if !(0.0..=1.0).contains(&self.munchausen_alpha) {
            return bad("munchausen_alpha", format!("{} is outside [0, 1]", self.munchausen_alpha));
        }
        if !(self.munchausen_tau > 0.0 && self.munchausen_tau.is_finite()) {
            return bad("munchausen_tau", format!("{} must be > 0", self.munchausen_tau));
        }
        if !(self.munchausen_clip < 0.0) {
            return bad("munchausen_clip", format!("{} must be < 0", self.munchausen_clip));
        }
        Ok(())
    }

    /// The Adam step size at `trial` of `trials`.
    pub fn learning_rate_at(&self, trial: usize, trials: usize) -> f64 {
        let f = trial as f64 / trials.max(1) as f64;
        self.learning_rate * (1.0 - (1.0 - self.learning_rate_end_fraction) * f)
    }

    /// ε of the exploring flights at `trial` of `trials`.
    pub fn epsilon(&self, trial: usize, trials: usize) -> f64 {
        let span = (self.epsilon_decay_fraction * trials as f64).max(1.0);
        let f = (trial as f64 / span).min(1.0);
        self.epsilon_start + (self.epsilon_end - self.epsilon_start) * f
    }
}
