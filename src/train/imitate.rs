//! Imitation of the proportional controller: behaviour cloning with DAgger (Ross, Gordon &
//! Bagnell 2011, "A Reduction of Imitation Learning and Structured Prediction to No-Regret
//! Online Learning"). The network's outputs are trained as action preferences (softmax
//! cross-entropy over the tableau) to pick the controller's action; each round flies the
//! network itself from the training starts, has the controller label every state it
//! visited, and trains on everything gathered so far, so the network also learns what to do
//! in the states its own mistakes lead to. Used to start the evolution-strategy search
//! (`es.imitate_rounds`) from a policy that already flies the manoeuvre.

use crate::agent::network::{bipolar_slope, QNet};
use crate::backend::Episode;
use crate::rng::Below;
use crate::task::baselines::{self, PilotView};
use crate::task::observation::N;
use crate::train::setup::Setup;
use rand::Rng;

/// One labelled state: scaled observation and the controller's action.
#[derive(Debug, Clone, Copy)]
pub struct Example {
    pub x: [f32; N],
    pub action: usize,
}

/// The controller's action in every state of `ep` (Mach rate from consecutive decisions,
/// as the controller itself estimates it in flight).
pub fn label(setup: &Setup, ep: &Episode) -> Vec<Example> {
    let cfg = &setup.cfg;
    let dt = cfg.frames_per_decision() as f32 * crate::fdm::cpu::DT;
    let (th, tm) = (cfg.task.target_altitude_ft as f32, cfg.task.target_mach as f32);
    ep.steps
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let r = &s.raw;
            let mach_dot = if k == 0 { 0.0 } else { (r[6] - ep.steps[k - 1].raw[6]) / dt };
            let view = PilotView { h_ft: r[7], hdot_fps: r[8], mach: r[6], mach_dot, q_dps: r[3], stick: r[0] };
            Example { x: s.x, action: baselines::proportional(&setup.world.tableau, &view, th, tm, &cfg.baseline) }
        })
        .collect()
}

/// Fraction of `data` where the network's greedy action is the label.
pub fn agreement(net: &QNet, data: &[Example]) -> f64 {
    let hits = data.iter().filter(|e| argmax(&net.forward(&e.x).q) == e.action).count();
    hits as f64 / data.len().max(1) as f64
}

fn argmax(q: &[f32]) -> usize {
    q.iter().enumerate().fold(0, |b, (i, v)| if *v > q[b] { i } else { b })
}

/// Settings of one cloning pass.
#[derive(Debug, Clone, Copy)]
pub struct Fit {
    /// Passes over the data (default in `[es]`: 20).
    pub epochs: usize,
    /// Adam step size (default in `[es]`: 0.01).
    pub learning_rate: f32,
    /// Softmax temperature on the outputs (reward units; 0.1).
    pub temperature: f32,
    /// Examples per Adam step (64).
    pub minibatch: usize,
}

/// Trains `net` by softmax cross-entropy on `data` with Adam (masked input weights stay
/// zero). Returns the mean cross-entropy of the last epoch.
pub fn fit(net: &mut QNet, data: &[Example], fit: &Fit, rng: &mut (impl Rng + ?Sized)) -> f64 {
    let (n1, nh) = (net.inputs + 1, net.hidden + 1);
    let mut adam1 = Adam::new(net.w1.len());
    let mut adam2 = Adam::new(net.w2.len());
    let mut order: Vec<usize> = (0..data.len()).collect();
    let mut last = f64::NAN;
    for _ in 0..fit.epochs {
        for i in (1..order.len()).rev() {
            order.swap(i, rng.sample(Below(i as u32 + 1)));
        }
        let mut total = 0.0;
        for chunk in order.chunks(fit.minibatch.max(1)) {
            let mut g1 = vec![0.0f32; net.w1.len()];
            let mut g2 = vec![0.0f32; net.w2.len()];
            for &i in chunk {
                let e = &data[i];
                let f = net.forward(&e.x);
                let logits: Vec<f32> = f.q.iter().map(|q| q / fit.temperature).collect();
                let m = logits.iter().copied().fold(f32::NEG_INFINITY, f32::max);
                let z: f32 = logits.iter().map(|l| (l - m).exp()).sum();
                total += (z.ln() + m - logits[e.action]) as f64;
                // dL/dq_k = (p_k − y_k) / T.
                let dq: Vec<f32> = logits
                    .iter()
                    .enumerate()
                    .map(|(k, l)| (((l - m).exp() / z) - (k == e.action) as u8 as f32) / fit.temperature)
                    .collect();
                for (k, d) in dq.iter().enumerate() {
                    for j in 0..net.hidden {
                        g2[k * nh + j] += d * f.hidden[j];
                    }
                    if net.output_bias {
                        g2[k * nh + net.hidden] += d;
                    }
                }
                for j in 0..net.hidden {
                    let back: f32 = dq.iter().enumerate().map(|(k, d)| d * net.w2[k * nh + j]).sum::<f32>() * bipolar_slope(f.hidden[j]);
                    for i in 0..n1 {
                        if net.mask[j * n1 + i] {
                            g1[j * n1 + i] += back * if i < net.inputs { e.x[i] } else { -1.0 };
                        }
                    }
                }
            }
            let scale = 1.0 / chunk.len() as f32;
            adam1.descend(&mut net.w1, &g1, scale, fit.learning_rate);
            adam2.descend(&mut net.w2, &g2, scale, fit.learning_rate);
        }
        last = total / data.len().max(1) as f64;
    }
    last
}

/// Adam moments for one weight array.
struct Adam {
    m: Vec<f32>,
    v: Vec<f32>,
    t: i32,
}

impl Adam {
    fn new(n: usize) -> Self {
        Adam { m: vec![0.0; n], v: vec![0.0; n], t: 0 }
    }

    /// w ← w − lr·m̂/(√v̂ + ε) for the gradient `g`·`scale` (zero gradients, as masked
    /// weights have, leave a weight in place).
    fn descend(&mut self, w: &mut [f32], g: &[f32], scale: f32, lr: f32) {
        self.t += 1;
        let (b1, b2) = (0.9f32, 0.999f32);
        let (c1, c2) = (1.0 - b1.powi(self.t), 1.0 - b2.powi(self.t));
        for k in 0..w.len() {
            let gk = g[k] * scale;
            self.m[k] = b1 * self.m[k] + (1.0 - b1) * gk;
            self.v[k] = b2 * self.v[k] + (1.0 - b2) * gk * gk;
            if self.v[k] > 0.0 {
                w[k] -= lr * (self.m[k] / c1) / ((self.v[k] / c2).sqrt() + 1e-8);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Cloning a rule the network can represent (the action is the sign of one input) reaches
    /// near-perfect agreement and lowers the cross-entropy.
    #[test]
    fn cloning_learns_a_representable_rule() {
        use crate::rng::Span;
        let mut rng = crate::rng::Pcg32::new(3, 1);
        let mut net = QNet::new(N, 8, 3, 0.5, true, &mut rng);
        let data: Vec<Example> = (0..600)
            .map(|_| {
                let mut x = [0.0f32; N];
                x.iter_mut().for_each(|v| *v = rng.sample(Span(-1.0, 1.0)));
                let action = if x[7] > 0.3 {
                    0
                } else if x[7] < -0.3 {
                    1
                } else {
                    2
                };
                Example { x, action }
            })
            .collect();
        let before = agreement(&net, &data);
        let settings = Fit { epochs: 60, learning_rate: 0.02, temperature: 0.1, minibatch: 32 };
        let first = fit(&mut net.clone(), &data, &Fit { epochs: 1, ..settings }, &mut rng);
        let last = fit(&mut net, &data, &settings, &mut rng);
        let after = agreement(&net, &data);
        assert!(last < first, "cross-entropy {first} -> {last}");
        assert!(after > 0.9 && after > before, "agreement {before} -> {after}");
    }
}
