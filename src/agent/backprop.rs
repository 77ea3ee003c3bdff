//! Minibatch gradients of a [`QNet`] (with or without layer normalisation): the gradient of
//! Σ_k dq_k · Q_k(x) with respect to every weight, accumulated over samples, for the batch
//! learners (`agent::pqn`). The per-sample learner of the paper keeps `QNet::train`.

#![allow(clippy::needless_range_loop, reason = "index loops mirror the layer equations")]

use crate::agent::network::{bipolar, bipolar_slope, normalise, QNet};

/// Gradients of both layers, shaped like the network's `w1` and `w2`.
#[derive(Debug, Clone, PartialEq)]
pub struct Grads {
    pub w1: Vec<f32>,
    pub w2: Vec<f32>,
    /// The backward pass's per-sample buffers (hidden-layer gradients), reused.
    scratch: Vec<f32>,
}

impl Grads {
    /// Zero gradients for `net`.
    pub fn zeros(net: &QNet) -> Self {
        Grads { w1: vec![0.0; net.w1.len()], w2: vec![0.0; net.w2.len()], scratch: vec![0.0; net.hidden] }
    }

    /// Sets every gradient back to zero.
    pub fn clear(&mut self) {
        self.w1.iter_mut().for_each(|g| *g = 0.0);
        self.w2.iter_mut().for_each(|g| *g = 0.0);
    }

    /// Adds `other` in.
    pub fn add(&mut self, other: &Grads) {
        self.w1.iter_mut().zip(&other.w1).for_each(|(a, b)| *a += b);
        self.w2.iter_mut().zip(&other.w2).for_each(|(a, b)| *a += b);
    }

    /// The Euclidean norm over both layers.
    pub fn norm(&self) -> f32 {
        self.w1.iter().chain(&self.w2).map(|g| g * g).sum::<f32>().sqrt()
    }

    /// Multiplies every gradient by `s`.
    pub fn scale(&mut self, s: f32) {
        self.w1.iter_mut().chain(self.w2.iter_mut()).for_each(|g| *g *= s);
    }
}

/// A forward pass keeping what the backward pass needs.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    /// Normalised pre-activations (the pre-activations when the net has no layer norm).
    pub s_hat: Vec<f32>,
    /// 1/σ of the layer norm (1 without it).
    pub inv_sigma: f32,
    /// Hidden outputs.
    pub hidden: Vec<f32>,
    /// Outputs.
    pub q: Vec<f32>,
}

/// The forward pass of `net` at `x` (the same values as `QNet::forward`), with its trace.
pub fn trace(net: &QNet, x: &[f32]) -> Trace {
    let mut t = Trace { s_hat: vec![], inv_sigma: 1.0, hidden: vec![], q: vec![] };
    trace_into(net, x, &mut t);
    t
}

/// [`trace`] into `t`, reusing its buffers (the batch learner's per-sample pass).
pub fn trace_into(net: &QNet, x: &[f32], t: &mut Trace) {
    net.pre_activations_into(x, &mut t.s_hat);
    t.inv_sigma = if net.layer_norm { normalise(&mut t.s_hat) } else { 1.0 };
    t.hidden.clear();
    t.hidden.extend(t.s_hat.iter().map(|s| bipolar(*s)));
    net.output_into(&t.hidden, &mut t.q);
}

/// `net`'s input weights transposed: `out[i × hidden + j]` = `w1[j × (inputs + 1) + i]`, so
/// the batch learner's forward pass runs over the hidden nodes in SIMD lanes.
pub fn transpose_w1(net: &QNet, out: &mut Vec<f32>) {
    let (ni, nh) = (net.inputs + 1, net.hidden);
    out.clear();
    out.resize(ni * nh, 0.0);
    for j in 0..nh {
        for i in 0..ni {
            out[i * nh + j] = net.w1[j * ni + i];
        }
    }
}

/// [`trace_into`] from the transposed input weights `w1t` ([`transpose_w1`] of `net`): each
/// hidden node's pre-activation sums its terms in the same order as `QNet::forward` (the
/// bias, then inputs 0, 1, …), so the values are bit for bit the same, but the loop over the
/// hidden nodes is innermost and contiguous (vectorised).
pub fn trace_into_transposed(net: &QNet, w1t: &[f32], x: &[f32], t: &mut Trace) {
    let nh = net.hidden;
    t.s_hat.clear();
    t.s_hat.extend(w1t[net.inputs * nh..(net.inputs + 1) * nh].iter().map(|w| -w));
    for i in 0..net.inputs {
        let xi = x[i];
        for (s, w) in t.s_hat.iter_mut().zip(&w1t[i * nh..(i + 1) * nh]) {
            *s += w * xi;
        }
    }
    t.inv_sigma = if net.layer_norm { normalise(&mut t.s_hat) } else { 1.0 };
    t.hidden.clear();
    t.hidden.extend(t.s_hat.iter().map(|s| bipolar(*s)));
    net.output_into(&t.hidden, &mut t.q);
}

/// Adds the gradient of Σ_k `dq[k]` · Q_k(`x`) (the trace `t` of `x`) to `g`; masked input
/// weights get none.
pub fn accumulate(net: &QNet, x: &[f32], t: &Trace, dq: &[f32], g: &mut Grads) {
    let (ni, nh) = (net.inputs + 1, net.hidden + 1);
    // The hidden layer's gradient, then (in place) its pre-activations'.
    let ds = &mut g.scratch;
    ds.iter_mut().for_each(|d| *d = 0.0);
    for (k, &d) in dq.iter().enumerate() {
        if d == 0.0 {
            continue;
        }
        let row = k * nh;
        for j in 0..net.hidden {
            g.w2[row + j] += d * t.hidden[j];
            ds[j] += d * net.w2[row + j];
        }
        if net.output_bias {
            g.w2[row + net.hidden] += d;
        }
    }
    // Through the sigmoid to the (normalised) pre-activations.
    for j in 0..net.hidden {
        ds[j] *= bipolar_slope(t.hidden[j]);
    }
    if net.layer_norm {
        let n = net.hidden as f32;
        let mean_d = ds.iter().sum::<f32>() / n;
        let mean_ds = ds.iter().zip(&t.s_hat).map(|(d, s)| d * s).sum::<f32>() / n;
        for j in 0..net.hidden {
            ds[j] = t.inv_sigma * (ds[j] - mean_d - t.s_hat[j] * mean_ds);
        }
    }
    // Branch-free over each row (a masked weight's gradient stays +0), so it vectorises.
    let bias = [-1.0f32];
    for j in 0..net.hidden {
        let row = j * ni;
        let d = ds[j];
        let xs = x[..net.inputs].iter().chain(&bias);
        for ((gw, &m), &xi) in g.w1[row..row + ni].iter_mut().zip(&net.mask[row..row + ni]).zip(xs) {
            *gw += if m { d * xi } else { 0.0 };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{Pcg32, Span};
    use rand::Rng;

    fn net(layer_norm: bool) -> QNet {
        let mut rng = Pcg32::new(5, 1);
        let mut n = QNet::new(6, 7, 3, 0.7, true, &mut rng);
        n.layer_norm = layer_norm;
        for w in n.w2.iter_mut() {
            *w = rng.sample(Span(-0.8, 0.8));
        }
        n
    }

    /// Central differences of Σ_k dq_k Q_k against the analytic gradient, with and without
    /// layer norm (f32: agreement to 2e-3 at a step of 1e-2).
    #[test]
    fn gradients_match_finite_differences() {
        for ln in [false, true] {
            let n = net(ln);
            let x = [0.3, -0.7, 0.1, 0.9, -0.2, 0.5];
            let dq = [0.5, -1.0, 0.25];
            let t = trace(&n, &x);
            assert_eq!(t.q, n.forward(&x).q);
            let mut w1t = vec![];
            transpose_w1(&n, &mut w1t);
            let mut tt = trace(&n, &[0.0; 6]);
            trace_into_transposed(&n, &w1t, &x, &mut tt);
            assert_eq!(tt, t, "the transposed pass is bit for bit the same");
            let mut g = Grads::zeros(&n);
            accumulate(&n, &x, &t, &dq, &mut g);
            let f = |m: &QNet| m.forward(&x).q.iter().zip(&dq).map(|(q, d)| q * d).sum::<f32>();
            let h = 1e-2f32;
            for idx in 0..n.w1.len() {
                if !n.mask[idx] {
                    assert_eq!(g.w1[idx], 0.0);
                    continue;
                }
                let (mut a, mut b) = (n.clone(), n.clone());
                a.w1[idx] += h;
                b.w1[idx] -= h;
                let fd = (f(&a) - f(&b)) / (2.0 * h);
                assert!((fd - g.w1[idx]).abs() < 2e-3, "ln {ln} w1[{idx}] fd {fd} analytic {}", g.w1[idx]);
            }
            for idx in 0..n.w2.len() {
                let (mut a, mut b) = (n.clone(), n.clone());
                a.w2[idx] += h;
                b.w2[idx] -= h;
                let fd = (f(&a) - f(&b)) / (2.0 * h);
                assert!((fd - g.w2[idx]).abs() < 2e-3, "ln {ln} w2[{idx}] fd {fd} analytic {}", g.w2[idx]);
            }
        }
    }

    #[test]
    fn layer_norm_gives_zero_mean_unit_variance() {
        let n = net(true);
        let t = trace(&n, &[0.3, -0.7, 0.1, 0.9, -0.2, 0.5]);
        let m = t.s_hat.iter().sum::<f32>() / 7.0;
        let v = t.s_hat.iter().map(|s| (s - m) * (s - m)).sum::<f32>() / 7.0;
        assert!(m.abs() < 1e-6 && (v - 1.0).abs() < 1e-3, "mean {m} var {v}");
    }
}
