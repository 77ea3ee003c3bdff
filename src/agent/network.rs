//! The FTMA's Q-network (seed paper §2, Table 2): inputs scaled to [-1, 1] plus a constant
//! −1, one hidden layer of bipolar-sigmoid nodes each seeing its own GA-chosen subset of the
//! inputs, and linear outputs, one Q-value per action. Both layers train by gradient descent
//! with momentum.
//!
//! Choices the paper leaves open (defaults, all configurable in `[network]`):
//! - output bias: yes (each output has its own bias weight);
//! - the constant −1 input cannot be masked: every hidden node sees it;
//! - momentum persists across trials;
//! - 20 hidden nodes.

#![allow(clippy::needless_range_loop, reason = "index loops mirror the layer equations and their WGSL twin")]

use crate::rng::{Below, Chance, Span};
use rand::Rng;

/// Bipolar sigmoid, 2/(1 + e^−x) − 1 = tanh(x/2), in (−1, 1).
#[inline]
pub fn bipolar(x: f32) -> f32 {
    2.0 / (1.0 + (-x).exp()) - 1.0
}

/// Derivative of [`bipolar`] written in its output y: ½(1 − y²).
#[inline]
pub fn bipolar_slope(y: f32) -> f32 {
    0.5 * (1.0 - y * y)
}

/// A Q-network. `inputs` counts the state variables; the constant −1 is input `inputs`.
#[derive(Debug, Clone, PartialEq)]
pub struct QNet {
    pub inputs: usize,
    pub hidden: usize,
    pub outputs: usize,
    /// Whether outputs have a bias weight.
    pub output_bias: bool,
    /// Whether the hidden pre-activations are layer-normalised (zero mean, unit variance
    /// across the hidden nodes, no learned gain) before the bipolar sigmoid (PQN, Gallici et
    /// al. 2025; default: false, the paper's network).
    pub layer_norm: bool,
    /// Input weights, row per hidden node, `inputs + 1` columns (last: the −1 input).
    pub w1: Vec<f32>,
    /// Connectivity, same shape as `w1`; a masked weight is held at 0.
    pub mask: Vec<bool>,
    /// Output weights, row per output, `hidden + 1` columns (last: the bias).
    pub w2: Vec<f32>,
    /// Momentum buffers.
    pub v1: Vec<f32>,
    pub v2: Vec<f32>,
}

/// Activations of one forward pass.
#[derive(Debug, Clone, PartialEq)]
pub struct Forward {
    pub hidden: Vec<f32>,
    pub q: Vec<f32>,
}

impl QNet {
    /// A network with random connectivity (each input connected with probability `p_connect`;
    /// at least one per node) and small random weights.
    pub fn new(inputs: usize, hidden: usize, outputs: usize, p_connect: f32, output_bias: bool, rng: &mut (impl Rng + ?Sized)) -> Self {
        let n1 = inputs + 1;
        let mut net = QNet {
            inputs,
            hidden,
            outputs,
            output_bias,
            layer_norm: false,
            w1: vec![0.0; hidden * n1],
            mask: vec![false; hidden * n1],
            w2: vec![0.0; outputs * (hidden + 1)],
            v1: vec![0.0; hidden * n1],
            v2: vec![0.0; outputs * (hidden + 1)],
        };
        for j in 0..hidden {
            let mask = random_mask(inputs, p_connect, rng);
            net.set_node(j, &mask, rng);
        }
        let a = 0.1;
        for k in 0..outputs {
            for j in 0..hidden {
                net.w2[k * (hidden + 1) + j] = rng.sample(Span(-a, a));
            }
        }
        net
    }

    /// Gives hidden node `j` a new connectivity (`mask` over the state inputs; the −1 input
    /// is always connected) and fresh input weights; its output weights and momentum are
    /// zeroed, so a new node does not change Q until learning gives it weight.
    pub fn set_node(&mut self, j: usize, mask: &[bool], rng: &mut (impl Rng + ?Sized)) {
        let n1 = self.inputs + 1;
        let fan_in = mask.iter().filter(|m| **m).count() + 1;
        let a = 1.0 / (fan_in as f32).sqrt();
        for i in 0..n1 {
            let on = if i < self.inputs { mask[i] } else { true };
            self.mask[j * n1 + i] = on;
            self.w1[j * n1 + i] = if on { rng.sample(Span(-a, a)) } else { 0.0 };
            self.v1[j * n1 + i] = 0.0;
        }
        for k in 0..self.outputs {
            self.w2[k * (self.hidden + 1) + j] = 0.0;
            self.v2[k * (self.hidden + 1) + j] = 0.0;
        }
    }

    /// The connectivity of node `j` over the state inputs.
    pub fn node_mask(&self, j: usize) -> Vec<bool> {
        let n1 = self.inputs + 1;
        self.mask[j * n1..j * n1 + self.inputs].to_vec()
    }

    /// Forward pass on scaled inputs `x` (length `inputs`).
    pub fn forward(&self, x: &[f32]) -> Forward {
        let mut hidden = self.pre_activations(x);
        if self.layer_norm {
            normalise(&mut hidden);
        }
        for h in hidden.iter_mut() {
            *h = bipolar(*h);
        }
        let q = self.output(&hidden);
        Forward { hidden, q }
    }

    /// The hidden nodes' weighted input sums (before any normalisation and the sigmoid).
    pub fn pre_activations(&self, x: &[f32]) -> Vec<f32> {
        let mut s = Vec::with_capacity(self.hidden);
        self.pre_activations_into(x, &mut s);
        s
    }

    /// [`QNet::pre_activations`] into `out` (cleared first; a batch learner reuses it).
    pub fn pre_activations_into(&self, x: &[f32], out: &mut Vec<f32>) {
        let n1 = self.inputs + 1;
        out.clear();
        out.extend((0..self.hidden).map(|j| {
            let row = &self.w1[j * n1..(j + 1) * n1];
            let mut s = -row[self.inputs];
            for i in 0..self.inputs {
                s += row[i] * x[i];
            }
            s
        }));
    }

    /// Outputs from hidden activations.
    pub fn output(&self, hidden: &[f32]) -> Vec<f32> {
        let mut q = Vec::with_capacity(self.outputs);
        self.output_into(hidden, &mut q);
        q
    }

    /// [`QNet::output`] into `out` (cleared first; a batch learner reuses it).
    pub fn output_into(&self, hidden: &[f32], out: &mut Vec<f32>) {
        let nh = self.hidden + 1;
        out.clear();
        out.extend((0..self.outputs).map(|k| {
            let row = &self.w2[k * nh..(k + 1) * nh];
            let mut s = if self.output_bias { row[self.hidden] } else { 0.0 };
            for j in 0..self.hidden {
                s += row[j] * hidden[j];
            }
            s
        }));
    }

    /// Gradient of output `k` with respect to every weight: (dQ_k/dw1, dQ_k/dw2).
    pub fn gradient(&self, x: &[f32], f: &Forward, k: usize) -> (Vec<f32>, Vec<f32>) {
        let n1 = self.inputs + 1;
        let nh = self.hidden + 1;
        let mut g1 = vec![0.0f32; self.w1.len()];
        let mut g2 = vec![0.0f32; self.w2.len()];
        for j in 0..self.hidden {
            g2[k * nh + j] = f.hidden[j];
        }
        if self.output_bias {
            g2[k * nh + self.hidden] = 1.0;
        }
        for j in 0..self.hidden {
            let back = self.w2[k * nh + j] * bipolar_slope(f.hidden[j]);
            for i in 0..n1 {
                if self.mask[j * n1 + i] {
                    g1[j * n1 + i] = back * if i < self.inputs { x[i] } else { -1.0 };
                }
            }
        }
        (g1, g2)
    }

    /// One gradient step with momentum toward `target` for output `k` at input `x`:
    /// v ← m·v + η·(target − Q_k)·∇Q_k; w ← w + v. Returns the error before the step.
    pub fn train(&mut self, x: &[f32], k: usize, target: f32, eta: f32, momentum: f32) -> f32 {
        let f = self.forward(x);
        let err = target - f.q[k];
        let n1 = self.inputs + 1;
        let nh = self.hidden + 1;
        // Output layer (only row k has a gradient; the other rows' momentum still decays).
        for kk in 0..self.outputs {
            for j in 0..nh {
                let idx = kk * nh + j;
                let g = if kk == k {
                    if j < self.hidden {
                        f.hidden[j]
                    } else if self.output_bias {
                        1.0
                    } else {
                        0.0
                    }
                } else {
                    0.0
                };
                self.v2[idx] = momentum * self.v2[idx] + eta * err * g;
            }
        }
        for j in 0..self.hidden {
            let back = self.w2[k * nh + j] * bipolar_slope(f.hidden[j]);
            for i in 0..n1 {
                let idx = j * n1 + i;
                let g = if self.mask[idx] { back * if i < self.inputs { x[i] } else { -1.0 } } else { 0.0 };
                self.v1[idx] = momentum * self.v1[idx] + eta * err * g;
            }
        }
        for (w, v) in self.w2.iter_mut().zip(&self.v2) {
            *w += v;
        }
        for ((w, v), m) in self.w1.iter_mut().zip(&self.v1).zip(&self.mask) {
            if *m {
                *w += v;
            }
        }
        err
    }

    /// Zeroes the momentum buffers (when momentum does not persist across trials).
    pub fn reset_momentum(&mut self) {
        self.v1.iter_mut().for_each(|v| *v = 0.0);
        self.v2.iter_mut().for_each(|v| *v = 0.0);
    }

    /// Variance of each hidden node's output weights across the outputs.
    pub fn output_weight_variance(&self) -> Vec<f32> {
        let nh = self.hidden + 1;
        (0..self.hidden)
            .map(|j| {
                let w: Vec<f32> = (0..self.outputs).map(|k| self.w2[k * nh + j]).collect();
                let mean = w.iter().sum::<f32>() / w.len() as f32;
                w.iter().map(|v| (v - mean) * (v - mean)).sum::<f32>() / w.len() as f32
            })
            .collect()
    }
}

/// The variance floor of [`normalise`].
pub const LAYER_NORM_EPS: f32 = 1e-5;

/// Layer normalisation in place: `(s − mean) / sqrt(var + eps)` over the values; returns
/// `1 / sqrt(var + eps)` (the backward pass needs it).
pub fn normalise(s: &mut [f32]) -> f32 {
    let n = s.len().max(1) as f32;
    let mean = s.iter().sum::<f32>() / n;
    let var = s.iter().map(|v| (v - mean) * (v - mean)).sum::<f32>() / n;
    let inv = 1.0 / (var + LAYER_NORM_EPS).sqrt();
    for v in s.iter_mut() {
        *v = (*v - mean) * inv;
    }
    inv
}

/// A random connectivity over `n` inputs (probability `p` each, at least one).
pub fn random_mask(n: usize, p: f32, rng: &mut (impl Rng + ?Sized)) -> Vec<bool> {
    let mut m: Vec<bool> = (0..n).map(|_| rng.sample(Chance(p))).collect();
    if !m.iter().any(|b| *b) {
        m[rng.sample(Below(n as u32))] = true;
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    fn net() -> QNet {
        let mut rng = crate::rng::Pcg32::new(3, 0);
        let mut n = QNet::new(6, 5, 3, 0.6, true, &mut rng);
        for w in n.w2.iter_mut() {
            *w = rng.sample(Span(-0.8, 0.8));
        }
        n
    }

    #[test]
    fn gradients_match_finite_differences() {
        let n = net();
        let x = [0.3, -0.7, 0.1, 0.9, -0.2, 0.5];
        for k in 0..3 {
            let f = n.forward(&x);
            let (g1, g2) = n.gradient(&x, &f, k);
            let h = 1e-2f32;
            for idx in 0..n.w1.len() {
                if !n.mask[idx] {
                    assert_eq!(g1[idx], 0.0);
                    continue;
                }
                let (mut a, mut bb) = (n.clone(), n.clone());
                a.w1[idx] += h;
                bb.w1[idx] -= h;
                let fd = (a.forward(&x).q[k] - bb.forward(&x).q[k]) / (2.0 * h);
                assert!((fd - g1[idx]).abs() < 2e-3, "w1[{idx}] fd {fd} analytic {}", g1[idx]);
            }
            for idx in 0..n.w2.len() {
                let (mut a, mut bb) = (n.clone(), n.clone());
                a.w2[idx] += h;
                bb.w2[idx] -= h;
                let fd = (a.forward(&x).q[k] - bb.forward(&x).q[k]) / (2.0 * h);
                assert!((fd - g2[idx]).abs() < 2e-3, "w2[{idx}] fd {fd} analytic {}", g2[idx]);
            }
        }
    }

    #[test]
    fn training_reduces_the_error_and_keeps_masked_weights_zero() {
        let mut n = net();
        let x = [0.3, -0.7, 0.1, 0.9, -0.2, 0.5];
        let before = (n.forward(&x).q[1] - (-1.0)).abs();
        for _ in 0..200 {
            n.train(&x, 1, -1.0, 0.02, 0.8);
        }
        let after = (n.forward(&x).q[1] - (-1.0)).abs();
        assert!(after < 0.01 * before.max(0.1), "{before} → {after}");
        for (w, m) in n.w1.iter().zip(&n.mask) {
            if !m {
                assert_eq!(*w, 0.0);
            }
        }
    }

    #[test]
    fn bias_input_is_always_connected() {
        let n = net();
        for j in 0..n.hidden {
            assert!(n.mask[j * 7 + 6]);
            assert!(n.node_mask(j).iter().any(|b| *b));
        }
    }
}
