//! The from-scratch batch learner (`learning.algorithm = "pqn"`): λ-return targets over a
//! batch of flights computed with the network as it is when the batch ends (Peng's Q(λ), or
//! its Munchausen form), then minibatch Adam on ½(Q(s, a) − G)² for a few epochs, with no
//! target network and no replay buffer (PQN, Gallici et al. 2025). The output layer may be a
//! dueling head whose advantages are scaled (Wang et al. 2016; Tallec et al. 2019): its
//! parameters are the learner's, and the network the executors fly holds the equivalent
//! plain output layer.

#![allow(clippy::needless_range_loop, reason = "index loops mirror the head's equations")]

use crate::agent::adam::{Adam, AdamParams};
use crate::agent::backprop::{accumulate, trace, trace_into_transposed, transpose_w1, Grads};
use crate::agent::network::QNet;
use crate::rng::{Below, Pcg32};
use rand::Rng;

/// Munchausen's settings: α, τ (reward units) and the log-policy's lower clip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Munchausen {
    pub alpha: f64,
    pub tau: f64,
    pub clip: f64,
}

/// How targets are formed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TargetParams {
    pub gamma: f64,
    pub lambda: f64,
    /// Munchausen term and soft bootstraps, or none (Peng's max).
    pub munchausen: Option<Munchausen>,
    /// Advantage learning's α: targets G − α (max_b Q(s, b) − Q(s, a)) (0 = off).
    pub advantage_alpha: f64,
}

/// ln softmax(q / τ).
pub fn log_softmax(q: &[f32], tau: f64) -> Vec<f64> {
    let m = q.iter().copied().fold(f32::NEG_INFINITY, f32::max) as f64;
    let z: Vec<f64> = q.iter().map(|v| (*v as f64 - m) / tau).collect();
    let lse = z.iter().map(|v| v.exp()).sum::<f64>().ln();
    z.iter().map(|v| v - lse).collect()
}

/// The soft value Σ_b π(b)(Q_b − τ ln π(b)) under π = softmax(Q/τ).
pub fn soft_value(q: &[f32], tau: f64) -> f64 {
    let lp = log_softmax(q, tau);
    q.iter().zip(&lp).map(|(v, l)| l.exp() * (*v as f64 - tau * l)).sum()
}

fn max(q: &[f32]) -> f64 {
    q.iter().copied().fold(f32::NEG_INFINITY, f32::max) as f64
}

/// λ-return targets of one flight of T steps: `q` holds Q(s_t, ·) for t = 0..T (row T after
/// the last step), `end_value` the value after a crash or departure (`None` at a time limit:
/// bootstrap). Peng's G_t = r_t + γ[(1−λ) max Q(s_{t+1}) + λ G_{t+1}]; with Munchausen,
/// r_t gains α τ clip(ln π(a_t|s_t), l₀, 0) and max becomes the soft value. Advantage
/// learning then subtracts α (max_b Q(s_t, b) − Q(s_t, a_t)).
pub fn targets(p: &TargetParams, q: &[Vec<f32>], actions: &[usize], rewards: &[f64], end_value: Option<f64>) -> Vec<f64> {
    let n = rewards.len();
    assert!(q.len() > n && actions.len() == n, "need Q for every state and the one after the last step");
    let value = |row: &[f32]| match p.munchausen {
        Some(m) => soft_value(row, m.tau),
        None => max(row),
    };
    let bonus = |t: usize| match p.munchausen {
        Some(m) => m.alpha * m.tau * log_softmax(&q[t], m.tau)[actions[t]].clamp(m.clip, 0.0),
        None => 0.0,
    };
    let mut g = vec![0.0; n];
    let mut next = end_value.unwrap_or_else(|| if n > 0 { value(&q[n]) } else { 0.0 });
    for t in (0..n).rev() {
        let boot = if t + 1 == n { next } else { (1.0 - p.lambda) * value(&q[t + 1]) + p.lambda * next };
        g[t] = rewards[t] + bonus(t) + p.gamma * boot;
        next = g[t];
    }
    if p.advantage_alpha > 0.0 {
        for t in 0..n {
            g[t] -= p.advantage_alpha * (max(&q[t]) - q[t][actions[t]] as f64);
        }
    }
    g
}

/// A dueling head: per output k, Q_k = V + c (A_k − mean_b A_b), with V = wv·[h; 1] and
/// A_k = wa_k·[h; 1]. Linear in the hidden layer, so it folds into a plain output layer.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DuelingHead {
    /// Advantage rows, outputs × (hidden + 1).
    pub wa: Vec<f32>,
    /// Value row, hidden + 1.
    pub wv: Vec<f32>,
    /// The advantage scale c.
    pub scale: f32,
}

impl DuelingHead {
    /// The head that gives `net`'s Q-values: the advantages carry the output layer (divided
    /// by c), the value its mean over the outputs.
    pub fn from_net(net: &QNet, scale: f32) -> Self {
        let (k, nh) = (net.outputs, net.hidden + 1);
        let mut wv = vec![0.0; nh];
        for j in 0..nh {
            wv[j] = (0..k).map(|a| net.w2[a * nh + j]).sum::<f32>() / k as f32;
        }
        let wa = (0..k * nh).map(|i| (net.w2[i] - wv[i % nh]) / scale).collect();
        DuelingHead { wa, wv, scale }
    }

    /// Writes the equivalent plain output layer into `net`.
    pub fn fold(&self, net: &mut QNet) {
        let (k, nh) = (net.outputs, net.hidden + 1);
        for j in 0..nh {
            let mean = (0..k).map(|a| self.wa[a * nh + j]).sum::<f32>() / k as f32;
            for a in 0..k {
                net.w2[a * nh + j] = self.wv[j] + self.scale * (self.wa[a * nh + j] - mean);
            }
        }
    }

    /// The head's parameters' gradient from the gradient `g2` of the plain output layer:
    /// advantages first, then the value row.
    pub fn gradient(&self, g2: &[f32], outputs: usize, nh: usize) -> Vec<f32> {
        let mut g = vec![0.0; self.wa.len() + self.wv.len()];
        for j in 0..nh {
            let sum = (0..outputs).map(|a| g2[a * nh + j]).sum::<f32>();
            for a in 0..outputs {
                g[a * nh + j] = self.scale * (g2[a * nh + j] - sum / outputs as f32);
            }
            g[outputs * nh + j] = sum;
        }
        g
    }
}

/// How the batch learner steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UpdateParams {
    pub epochs: usize,
    pub minibatch: usize,
    pub adam: AdamParams,
    /// Global gradient-norm clip (0 = off).
    pub max_grad_norm: f32,
}

/// The batch learner's state besides the network: the dueling head (if any) and Adam's
/// moments of the input layer and of the head (the plain output layer without one).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PqnState {
    pub head: Option<DuelingHead>,
    pub adam_w1: Adam,
    pub adam_head: Adam,
}

impl PqnState {
    /// Fresh moments for `net`, with a dueling head of advantage scale `scale` when asked.
    pub fn new(net: &QNet, dueling: Option<f32>) -> Self {
        let head = dueling.map(|c| DuelingHead::from_net(net, c));
        let n_head = head.as_ref().map_or(net.w2.len(), |h| h.wa.len() + h.wv.len());
        PqnState { head, adam_w1: Adam::new(net.w1.len()), adam_head: Adam::new(n_head) }
    }

    /// After the GA gave hidden node `j` new inputs (its output weights zeroed): zeroes the
    /// head's weights from node `j` and the moments of its input and output weights.
    pub fn node_replaced(&mut self, net: &QNet, j: usize) {
        let (ni, nh) = (net.inputs + 1, net.hidden + 1);
        for i in j * ni..(j + 1) * ni {
            self.adam_w1.m[i] = 0.0;
            self.adam_w1.v[i] = 0.0;
        }
        let rows = net.outputs + usize::from(self.head.is_some());
        for a in 0..rows {
            self.adam_head.m[a * nh + j] = 0.0;
            self.adam_head.v[a * nh + j] = 0.0;
        }
        if let Some(h) = self.head.as_mut() {
            for a in 0..net.outputs {
                h.wa[a * nh + j] = 0.0;
            }
            h.wv[j] = 0.0;
        }
    }
}

/// One training sample: a scaled observation, the action taken there and its target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample<'a> {
    pub x: &'a [f32],
    pub action: usize,
    pub target: f32,
}

/// What an update did: mean loss ½(Q − G)² and gradient norm over its steps, steps taken.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct UpdateStats {
    pub loss: f64,
    pub grad_norm: f64,
    pub steps: usize,
}

/// Minibatch Adam on ½(Q(x, a) − target)² over `samples`, `epochs` passes in an order
/// shuffled by `rng` each pass.
pub fn update(net: &mut QNet, state: &mut PqnState, samples: &[Sample], p: &UpdateParams, rng: &mut Pcg32) -> UpdateStats {
    let n = samples.len();
    let mut stats = UpdateStats::default();
    if n == 0 {
        return stats;
    }
    let mut order: Vec<usize> = (0..n).collect();
    let mut g = Grads::zeros(net);
    let mut dq = vec![0.0f32; net.outputs];
    let mut t = trace(net, samples[0].x);
    let mut w1t = Vec::new();
    let nh = net.hidden + 1;
    for _ in 0..p.epochs {
        for i in (1..n).rev() {
            order.swap(i, rng.sample(Below(i as u32 + 1)));
        }
        for chunk in order.chunks(p.minibatch.max(1)) {
            g.clear();
            transpose_w1(net, &mut w1t);
            let b = chunk.len() as f32;
            let mut loss = 0.0f64;
            for &i in chunk {
                let s = &samples[i];
                trace_into_transposed(net, &w1t, s.x, &mut t);
                let err = t.q[s.action] - s.target;
                loss += 0.5 * (err as f64) * (err as f64);
                dq.iter_mut().for_each(|d| *d = 0.0);
                dq[s.action] = err / b;
                accumulate(net, s.x, &t, &dq, &mut g);
            }
            let norm = g.norm();
            if p.max_grad_norm > 0.0 && norm > p.max_grad_norm {
                g.scale(p.max_grad_norm / norm);
            }
            state.adam_w1.step(&mut net.w1, &g.w1, &p.adam, Some(&net.mask));
            match state.head.as_mut() {
                Some(h) => {
                    let gh = h.gradient(&g.w2, net.outputs, nh);
                    let mut params: Vec<f32> = h.wa.iter().chain(&h.wv).copied().collect();
                    state.adam_head.step(&mut params, &gh, &p.adam, None);
                    let k = h.wa.len();
                    h.wa.copy_from_slice(&params[..k]);
                    h.wv.copy_from_slice(&params[k..]);
                    h.fold(net);
                }
                None => state.adam_head.step(&mut net.w2, &g.w2, &p.adam, None),
            }
            stats.loss += loss / b as f64;
            stats.grad_norm += norm as f64;
            stats.steps += 1;
        }
    }
    stats.loss /= stats.steps as f64;
    stats.grad_norm /= stats.steps as f64;
    stats
}

#[cfg(test)]
mod tests {
    use super::*;

    fn peng(gamma: f64, lambda: f64) -> TargetParams {
        TargetParams { gamma, lambda, munchausen: None, advantage_alpha: 0.0 }
    }

    /// Peng's Q(λ) by hand: γ = 0.5, λ = 0.5, rewards (−1, −2), max Q of s1 = 2 and of s2 = 4
    /// (time limit): G1 = −2 + 0.5·4 = 0; G0 = −1 + 0.5(0.5·2 + 0.5·0) = −0.5.
    #[test]
    fn peng_targets_by_hand() {
        let q = vec![vec![0.0, 1.0], vec![2.0, -1.0], vec![3.0, 4.0]];
        let g = targets(&peng(0.5, 0.5), &q, &[0, 1], &[-1.0, -2.0], None);
        assert_eq!(g, vec![-0.5, 0.0]);
        // A crash ends in the terminal value instead: G1 = −2 + 0.5·(−10) = −7,
        // G0 = −1 + 0.5(0.5·2 + 0.5·(−7)) = −2.25.
        let g = targets(&peng(0.5, 0.5), &q, &[0, 1], &[-1.0, -2.0], Some(-10.0));
        assert_eq!(g, vec![-2.25, -7.0]);
    }

    /// Advantage learning subtracts α × the action's gap: at s0 the action 0 has Q 0 and
    /// max 1, so α = 0.5 lowers G0 by 0.5; at s1 action 1 (−1 against 2) by 1.5.
    #[test]
    fn advantage_learning_widens_the_gap() {
        let q = vec![vec![0.0, 1.0], vec![2.0, -1.0], vec![3.0, 4.0]];
        let p = TargetParams { advantage_alpha: 0.5, ..peng(0.5, 0.5) };
        let g = targets(&p, &q, &[0, 1], &[-1.0, -2.0], None);
        assert_eq!(g, vec![-1.0, -1.5]);
    }

    /// Munchausen by hand, one step, two equal Q-values (π = ½ each, ln π = −ln 2): the bonus
    /// is α τ max(−ln 2, clip) and the soft value of the next state (Q = (1, 1)) is
    /// 1 + τ ln 2.
    #[test]
    fn munchausen_bonus_and_soft_value_by_hand() {
        let m = Munchausen { alpha: 0.9, tau: 0.1, clip: -1.0 };
        let p = TargetParams { munchausen: Some(m), ..peng(0.9, 0.0) };
        let q = vec![vec![0.5, 0.5], vec![1.0, 1.0]];
        let g = targets(&p, &q, &[1], &[-1.0], None);
        let ln2 = std::f64::consts::LN_2;
        let want = -1.0 + 0.9 * 0.1 * (-ln2) + 0.9 * (1.0 + 0.1 * ln2);
        assert!((g[0] - want).abs() < 1e-12, "{} vs {want}", g[0]);
        // A very negative log-policy is clipped at l₀ = −1.
        let q = vec![vec![0.0, 10.0], vec![1.0, 1.0]];
        let g = targets(&p, &q, &[0], &[-1.0], Some(0.0));
        assert!((g[0] - (-1.0 - 0.9 * 0.1)).abs() < 1e-12);
    }

    /// The dueling head folds into the network's own Q-values (from_net then fold is the
    /// identity), and its gradient is the chain rule through the fold (finite differences).
    #[test]
    fn dueling_head_folds_and_differentiates() {
        let mut rng = Pcg32::new(2, 3);
        let mut net = QNet::new(4, 3, 3, 1.0, true, &mut rng);
        for (i, w) in net.w2.iter_mut().enumerate() {
            *w = (i as f32 * 0.37).sin();
        }
        let h = DuelingHead::from_net(&net, 0.1);
        let mut back = net.clone();
        h.fold(&mut back);
        for (a, b) in net.w2.iter().zip(&back.w2) {
            assert!((a - b).abs() < 1e-5);
        }
        // L = Σ c_i w2_i; dL/dθ through the fold, against central differences.
        let c: Vec<f32> = (0..net.w2.len()).map(|i| (i as f32 * 0.91).cos()).collect();
        let loss = |h: &DuelingHead| {
            let mut n = net.clone();
            h.fold(&mut n);
            n.w2.iter().zip(&c).map(|(w, c)| w * c).sum::<f32>()
        };
        let g = h.gradient(&c, 3, 4);
        for i in 0..g.len() {
            let (mut a, mut b) = (h.clone(), h.clone());
            let e = 1e-2;
            if i < h.wa.len() {
                a.wa[i] += e;
                b.wa[i] -= e;
            } else {
                a.wv[i - h.wa.len()] += e;
                b.wv[i - h.wa.len()] -= e;
            }
            let fd = (loss(&a) - loss(&b)) / (2.0 * e);
            assert!((fd - g[i]).abs() < 1e-3, "param {i}: fd {fd} analytic {}", g[i]);
        }
    }

    /// The update fits a small regression (two states, their targets) with and without
    /// layer norm and a dueling head.
    #[test]
    fn update_fits_targets() {
        for (ln, duel) in [(false, None), (true, None), (true, Some(0.1))] {
            let mut rng = Pcg32::new(9, 1);
            let mut net = QNet::new(3, 16, 3, 1.0, true, &mut rng);
            net.layer_norm = ln;
            let mut st = PqnState::new(&net, duel);
            let xs = [[0.5f32, -0.2, 0.1], [-0.4, 0.3, 0.8]];
            let samples: Vec<Sample> = (0..64)
                .map(|i| Sample { x: &xs[i % 2], action: i % 3, target: if i % 2 == 0 { -1.0 } else { -0.25 } - 0.1 * (i % 3) as f32 })
                .collect();
            let p = UpdateParams { epochs: 400, minibatch: 16, adam: AdamParams::new(3e-3), max_grad_norm: 10.0 };
            let s = update(&mut net, &mut st, &samples, &p, &mut rng);
            assert!(s.steps == 1600);
            for smp in &samples {
                let q = net.forward(smp.x).q[smp.action];
                assert!((q - smp.target).abs() < 0.02, "ln {ln} duel {duel:?}: {q} vs {}", smp.target);
            }
        }
    }
}
