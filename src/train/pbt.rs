//! Population-based training of batch-learner agents (`[pbt]`, Jaderberg et al. 2017): every
//! `pbt.every_trials` trials the agents are ranked by the mean return of their greedy flights
//! since the last step; each of the worst `fraction` copies a random one of the best
//! `fraction` (network, learner state, GA ages and configuration) and perturbs its
//! hyperparameters. Each copy is one [`PbtEvent`] (who copied whom, when, the values), written
//! to `pbt.jsonl`.

use crate::config::PbtConfig;
use crate::rng::{Below, Pcg32};
use crate::train::agent::Agent;
use crate::train::outcome::BatchRow;
use rand::Rng;
use std::sync::Arc;

/// One exploit-and-explore copy.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PbtEvent {
    /// The trial after which the copy was made.
    pub trial: usize,
    /// Agent indices: the one replaced and the one it copied.
    pub agent: usize,
    pub copied_from: usize,
    /// Their scores (mean greedy return since the last step).
    pub score: f64,
    pub source_score: f64,
    /// The hyperparameters after the copy and perturbation.
    pub learning_rate: f64,
    pub epsilon_end: f64,
}

/// Each agent's greedy-flight returns since the last exploit-and-explore step: the scores
/// it is ranked by.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Scores(Vec<(f64, usize)>);

impl Scores {
    /// No returns yet for `n` agents.
    pub fn new(n: usize) -> Self {
        Scores(vec![(0.0, 0); n])
    }

    /// Resumed scores: each agent's (sum of returns, count) since the last step.
    pub fn resumed(sums: Vec<(f64, usize)>) -> Self {
        Scores(sums)
    }

    /// Adds one return per agent (in agent order).
    pub fn add(&mut self, returns: impl IntoIterator<Item = f64>) {
        for (s, r) in self.0.iter_mut().zip(returns) {
            *s = (s.0 + r, s.1 + 1);
        }
    }

    /// After `trial` of `trials`, when a step is due: ranks the agents by their mean score,
    /// copies and perturbs (generator [`step_rng`] of `seed` and the trial), starts the
    /// scores afresh and returns the copies; otherwise nothing.
    pub fn step_if_due(&mut self, agents: &mut [Agent], p: &PbtConfig, seed: u64, trial: usize, trials: usize) -> Vec<PbtEvent> {
        if !due(p, trial, trials) {
            return vec![];
        }
        let mean: Vec<f64> = self.0.iter().map(|(s, n)| s / (*n).max(1) as f64).collect();
        let events = step(agents, &mean, p, &mut step_rng(seed, trial), trial);
        self.0.iter_mut().for_each(|s| *s = (0.0, 0));
        events
    }
}

/// The greedy returns of a trial's batch rows, in agent order.
pub fn greedy_returns(rows: &[BatchRow]) -> impl Iterator<Item = f64> + '_ {
    rows.iter().map(|b| b.greedy_return)
}

/// Which positions copy which: the `k = max(1, round(fraction × n))` lowest scores each copy
/// one of the `k` highest, drawn uniformly by `rng` (ties by position). Empty below 2 agents.
pub fn pairs(scores: &[f64], fraction: f64, rng: &mut Pcg32) -> Vec<(usize, usize)> {
    let n = scores.len();
    if n < 2 {
        return vec![];
    }
    let k = ((fraction * n as f64).round() as usize).clamp(1, n / 2);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| scores[a].total_cmp(&scores[b]).then(a.cmp(&b)));
    let (worst, best) = (&order[..k], &order[n - k..]);
    worst.iter().map(|&w| (w, best[rng.sample(Below(k as u32))])).collect()
}

/// The generator of the exploit-and-explore step after `trial` (derived from the seed and the
/// trial, so a resumed run draws what an uninterrupted one does).
pub fn step_rng(seed: u64, trial: usize) -> Pcg32 {
    Pcg32::new(seed, 0x9b7_0000 + trial as u64)
}

/// Whether an exploit-and-explore step follows `trial` of `trials`.
pub fn due(p: &PbtConfig, trial: usize, trials: usize) -> bool {
    p.every_trials > 0 && (trial + 1).is_multiple_of(p.every_trials) && trial + 1 < trials
}

/// A hyperparameter multiplied by one of the two factors, drawn with equal odds.
pub fn perturb(value: f64, factors: [f64; 2], rng: &mut Pcg32) -> f64 {
    value * factors[rng.sample(Below(2))]
}

/// One exploit-and-explore step over `agents` with `scores` (one per agent) after `trial`.
pub fn step(agents: &mut [Agent], scores: &[f64], p: &PbtConfig, rng: &mut Pcg32, trial: usize) -> Vec<PbtEvent> {
    let mut events = vec![];
    for (w, b) in pairs(scores, p.fraction, rng) {
        let src = agents[b].clone();
        let mut cfg = (*src.cfg).clone();
        cfg.seed = agents[w].cfg.seed;
        cfg.pqn.learning_rate = perturb(cfg.pqn.learning_rate, p.factors, rng);
        cfg.pqn.epsilon_end = perturb(cfg.pqn.epsilon_end, p.factors, rng).clamp(0.0, 1.0);
        let a = &mut agents[w];
        a.net = src.net;
        a.pqn = src.pqn;
        a.ages = src.ages;
        events.push(PbtEvent {
            trial,
            agent: a.index,
            copied_from: src.index,
            score: scores[w],
            source_score: scores[b],
            learning_rate: cfg.pqn.learning_rate,
            epsilon_end: cfg.pqn.epsilon_end,
        });
        a.cfg = Arc::new(cfg);
    }
    events
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Eight agents, fraction 0.25: the two lowest scores (positions 5 and 2) each copy one of
    /// the two highest (positions 0 and 7), never anyone else.
    #[test]
    fn the_worst_copy_the_best() {
        let scores = [3.0, -1.0, -5.0, 0.5, 1.0, -9.0, 0.0, 2.0];
        for seed in 0..20 {
            let mut rng = Pcg32::new(seed, 1);
            let p = pairs(&scores, 0.25, &mut rng);
            assert_eq!(p.iter().map(|x| x.0).collect::<Vec<_>>(), vec![5, 2]);
            assert!(p.iter().all(|x| x.1 == 0 || x.1 == 7), "{p:?}");
        }
        let mut rng = Pcg32::new(1, 1);
        assert!(pairs(&[1.0], 0.25, &mut rng).is_empty());
        // Two agents: one copies the other even at a small fraction.
        assert_eq!(pairs(&[1.0, 2.0], 0.1, &mut rng), vec![(0, 1)]);
    }

    #[test]
    fn perturbation_takes_one_of_the_two_factors() {
        let mut rng = Pcg32::new(4, 2);
        let vals: Vec<f64> = (0..200).map(|_| perturb(1e-3, [0.8, 1.25], &mut rng)).collect();
        assert!(vals.iter().all(|v| (*v - 8e-4).abs() < 1e-15 || (*v - 1.25e-3).abs() < 1e-15));
        let low = vals.iter().filter(|v| **v < 1e-3).count();
        assert!((70..130).contains(&low), "{low} of 200 drew 0.8");
    }
}
