//! The steady-state genetic algorithm over hidden nodes (seed paper §2.1, Table 2): each
//! hidden node is an individual whose genome is its input connectivity. Fitness
//! f_i = D_i·[σ_i + (1 − ξ) + σ_i(1 − ξ)], averaged over the trial's steps, with σ_i the
//! node's firing state (output > 0), ξ the relative Bellman error (clipped to [0, 1] here so
//! one near-zero target cannot dominate), and D_i the variance of the node's output weights
//! over the actions, normalised by the layer's largest. Each generation replaces the worst
//! 10% (at least one) by children of tournament-selected parents (size 2): two-point
//! crossover with probability 0.9, then point mutation with probability 0.01 per gene.
//!
//! Choices the paper leaves open (defaults, configurable in `[ga]`): a new node gets fresh
//! random input weights and zero output weights (so it does not disturb Q until learning
//! weights it), and is protected from replacement for 5 generations so it can earn fitness;
//! the GA runs once per trial, after the replay.

use crate::agent::network::{random_mask, QNet};
use crate::rng::{Below, Chance};
use rand::Rng;

/// GA settings (defaults: the seed paper's Table 2).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GaParams {
    /// Run the GA at all (default: true).
    pub enabled: bool,
    /// Fraction of the hidden nodes replaced per generation (default: 0.1; at least one).
    pub replace_fraction: f32,
    /// Tournament size (default: 2).
    pub tournament: usize,
    /// Two-point crossover probability (default: 0.9).
    pub crossover: f32,
    /// Point mutation probability per gene (default: 0.01).
    pub mutation: f32,
    /// Generations a new node is exempt from replacement (default: 5).
    pub protect_generations: u32,
    /// Trials between generations (default: 1).
    pub every_trials: u32,
}

impl Default for GaParams {
    fn default() -> Self {
        GaParams {
            enabled: true,
            replace_fraction: 0.1,
            tournament: 2,
            crossover: 0.9,
            mutation: 0.01,
            protect_generations: 5,
            every_trials: 1,
        }
    }
}

/// Accumulates the fitness terms σ_i + (1 − ξ) + σ_i(1 − ξ) over a trial.
#[derive(Debug, Clone, PartialEq)]
pub struct FitnessSum {
    pub sum: Vec<f64>,
    pub steps: u64,
}

impl FitnessSum {
    pub fn new(hidden: usize) -> Self {
        FitnessSum { sum: vec![0.0; hidden], steps: 0 }
    }

    /// Adds one step: the hidden activations and that step's ξ.
    pub fn add(&mut self, hidden: &[f32], xi: f64) {
        let acc = 1.0 - xi.clamp(0.0, 1.0);
        for (s, h) in self.sum.iter_mut().zip(hidden) {
            let sigma = if *h > 0.0 { 1.0 } else { 0.0 };
            *s += sigma + acc + sigma * acc;
        }
        self.steps += 1;
    }

    /// f_i = D_i · mean term, with D_i the normalised output-weight variance.
    pub fn fitness(&self, net: &QNet) -> Vec<f64> {
        let var = net.output_weight_variance();
        let vmax = var.iter().copied().fold(0.0f32, f32::max);
        let n = self.steps.max(1) as f64;
        self.sum.iter().zip(&var).map(|(s, v)| if vmax > 0.0 { (*v / vmax) as f64 * s / n } else { 0.0 }).collect()
    }
}

/// One steady-state generation: replaces the worst unprotected nodes by children; returns
/// the replaced node indices. `ages` counts generations since each node was created.
pub fn generation<R: Rng + ?Sized>(net: &mut QNet, fitness: &[f64], ages: &mut [u32], p: &GaParams, rng: &mut R) -> Vec<usize> {
    let h = net.hidden;
    let n_replace = ((p.replace_fraction * h as f32).round() as usize).clamp(1, h.saturating_sub(1).max(1));
    let mut order: Vec<usize> = (0..h).filter(|&j| ages[j] >= p.protect_generations).collect();
    order.sort_by(|&a, &b| fitness[a].total_cmp(&fitness[b]).then(a.cmp(&b)));
    let worst: Vec<usize> = order.into_iter().take(n_replace).collect();
    let parents_pool: Vec<usize> = (0..h).filter(|j| !worst.contains(j)).collect();
    if parents_pool.is_empty() {
        return vec![];
    }
    let pick = |rng: &mut R| -> usize {
        let mut best = parents_pool[rng.sample(Below(parents_pool.len() as u32))];
        for _ in 1..p.tournament.max(1) {
            let c = parents_pool[rng.sample(Below(parents_pool.len() as u32))];
            if fitness[c] > fitness[best] {
                best = c;
            }
        }
        best
    };
    let mut children = Vec::new();
    for _ in &worst {
        let (a, b) = (pick(rng), pick(rng));
        let (ma, mb) = (net.node_mask(a), net.node_mask(b));
        let n = ma.len();
        let mut child = ma.clone();
        if rng.sample(Chance(p.crossover)) && n > 1 {
            let mut i = rng.sample(Below(n as u32));
            let mut j = rng.sample(Below(n as u32));
            if i > j {
                std::mem::swap(&mut i, &mut j);
            }
            child[i..j].copy_from_slice(&mb[i..j]);
        }
        for g in child.iter_mut() {
            if rng.sample(Chance(p.mutation)) {
                *g = !*g;
            }
        }
        if !child.iter().any(|g| *g) {
            child = random_mask(n, 0.5, rng);
        }
        children.push(child);
    }
    for a in ages.iter_mut() {
        *a = a.saturating_add(1);
    }
    for (&j, child) in worst.iter().zip(children) {
        net.set_node(j, &child, rng);
        ages[j] = 0;
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fitness_on_a_hand_computed_example() {
        let mut rng = crate::rng::Pcg32::new(1, 1);
        let mut net = QNet::new(3, 2, 2, 1.0, true, &mut rng);
        // Node 0 output weights (1, -1): variance 1; node 1 (0.5, 0.5): variance 0.
        net.w2 = vec![1.0, 0.5, 0.0, -1.0, 0.5, 0.0];
        let mut f = FitnessSum::new(2);
        f.add(&[0.3, -0.2], 0.25); // node 0 fires: 1 + 0.75 + 0.75 = 2.5; node 1: 0.75
        f.add(&[-0.1, 0.4], 2.0); // ξ clipped to 1: node 0: 0; node 1: 1
        let fit = f.fitness(&net);
        assert!((fit[0] - 1.0 * (2.5 + 0.0) / 2.0).abs() < 1e-12, "{fit:?}");
        assert_eq!(fit[1], 0.0);
    }

    #[test]
    fn generation_replaces_the_worst_tenth_and_keeps_invariants() {
        let mut rng = crate::rng::Pcg32::new(7, 2);
        let mut net = QNet::new(16, 20, 5, 0.5, true, &mut rng);
        let mut ages = vec![10u32; 20];
        ages[3] = 0; // protected
        let fitness: Vec<f64> = (0..20).map(|j| j as f64).collect();
        let replaced = generation(&mut net, &fitness, &mut ages, &GaParams::default(), &mut rng);
        assert_eq!(replaced.len(), 2);
        assert_eq!(replaced, vec![0, 1], "the two lowest-fitness unprotected nodes");
        assert_eq!(net.hidden, 20);
        for j in 0..20 {
            assert!(net.node_mask(j).iter().any(|g| *g));
            assert!(net.mask[j * 17 + 16], "the -1 input stays connected");
        }
        for &j in &replaced {
            assert_eq!(ages[j], 0);
            assert!((0..5).all(|k| net.w2[k * 21 + j] == 0.0));
        }
        assert_eq!(ages[3], 1);
        // Node 3 (lowest unprotected after 0 and 1 would be 2) was not replaced while protected.
        let fitness: Vec<f64> = (0..20).map(|j| if j == 3 { -1.0 } else { j as f64 + 100.0 }).collect();
        let replaced = generation(&mut net, &fitness, &mut ages, &GaParams { protect_generations: 3, ..Default::default() }, &mut rng);
        assert!(!replaced.contains(&3));
    }
}
