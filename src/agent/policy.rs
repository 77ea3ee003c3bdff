//! Acting on Q-values: greedy and ε-greedy selection with counter-based random numbers, so a
//! (seed, agent, trial, step) always draws the same on every executor (the actions
//! themselves are the task's tableau, `task::actions`).

use crate::rng;

/// Index of the largest Q-value (first on ties).
pub fn greedy(q: &[f32]) -> usize {
    let mut best = 0;
    for (i, v) in q.iter().enumerate() {
        if *v > q[best] {
            best = i;
        }
    }
    best
}

/// ε-greedy: with probability ε a uniformly random action, else the greedy one. Returns the
/// action and whether it was exploratory (a random draw, even if it equals the greedy one).
pub fn epsilon_greedy(q: &[f32], epsilon: f32, seed: u32, agent: u32, trial: u32, step: u32) -> (usize, bool) {
    if epsilon > 0.0 && rng::uniform(seed, agent, trial, step.wrapping_mul(2)) < epsilon {
        let n = q.len() as u32;
        let pick = ((rng::hash4(seed, agent, trial, step.wrapping_mul(2).wrapping_add(1)) as u64 * n as u64) >> 32) as usize;
        (pick, true)
    } else {
        (greedy(q), false)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exploration_rate_and_determinism() {
        let q = [0.1, 0.5, -0.2, 0.0, 0.3];
        let n = 20_000;
        let explored = (0..n).filter(|&s| epsilon_greedy(&q, 0.1, 1, 2, 3, s).1).count();
        assert!((explored as f64 / n as f64 - 0.1).abs() < 0.01);
        assert_eq!(epsilon_greedy(&q, 0.1, 1, 2, 3, 77), epsilon_greedy(&q, 0.1, 1, 2, 3, 77));
        assert_eq!(epsilon_greedy(&q, 0.0, 1, 2, 3, 77), (1, false));
    }
}
