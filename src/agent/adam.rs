//! The Adam optimiser (Kingma & Ba 2015) over a flat parameter vector: bias-corrected first
//! and second moments; parameters whose mask is off stay where they are.

/// Adam's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdamParams {
    /// Step size (default in `[pqn]`: 3e-4).
    pub learning_rate: f32,
    /// First- and second-moment decay (0.9, 0.999).
    pub beta1: f32,
    pub beta2: f32,
    /// Denominator floor (1e-8).
    pub eps: f32,
}

impl AdamParams {
    /// Adam at `learning_rate` with the usual β₁ = 0.9, β₂ = 0.999, ε = 1e-8.
    pub fn new(learning_rate: f32) -> Self {
        AdamParams { learning_rate, beta1: 0.9, beta2: 0.999, eps: 1e-8 }
    }
}

/// The moments of one parameter vector.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Adam {
    pub m: Vec<f32>,
    pub v: Vec<f32>,
    /// Steps taken.
    pub t: u64,
}

impl Adam {
    /// Zero moments for `n` parameters.
    pub fn new(n: usize) -> Self {
        Adam { m: vec![0.0; n], v: vec![0.0; n], t: 0 }
    }

    /// One step of gradient descent on the loss whose gradient is `g` (w ← w − lr·m̂/(√v̂+ε));
    /// where `mask` is given, parameters with `false` keep their value and moments.
    pub fn step(&mut self, w: &mut [f32], g: &[f32], p: &AdamParams, mask: Option<&[bool]>) {
        self.t += 1;
        let c1 = 1.0 - p.beta1.powi(self.t.min(i32::MAX as u64) as i32);
        let c2 = 1.0 - p.beta2.powi(self.t.min(i32::MAX as u64) as i32);
        for i in 0..w.len() {
            if mask.is_some_and(|m| !m[i]) {
                continue;
            }
            self.m[i] = p.beta1 * self.m[i] + (1.0 - p.beta1) * g[i];
            self.v[i] = p.beta2 * self.v[i] + (1.0 - p.beta2) * g[i] * g[i];
            let (mh, vh) = (self.m[i] / c1, self.v[i] / c2);
            w[i] -= p.learning_rate * mh / (vh.sqrt() + p.eps);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first step moves every parameter by the learning rate against its gradient's sign
    /// (m̂ = g, v̂ = g²), by hand; a masked one does not move.
    #[test]
    fn first_step_moves_by_the_learning_rate() {
        let mut a = Adam::new(3);
        let mut w = [1.0f32, 2.0, 3.0];
        a.step(&mut w, &[0.5, -4.0, 1.0], &AdamParams::new(0.1), Some(&[true, true, false]));
        assert!((w[0] - 0.9).abs() < 1e-6 && (w[1] - 2.1).abs() < 1e-6 && w[2] == 3.0, "{w:?}");
        assert_eq!(a.t, 1);
    }

    #[test]
    fn minimises_a_quadratic() {
        let mut a = Adam::new(1);
        let mut w = [5.0f32];
        for _ in 0..2000 {
            let g = [2.0 * (w[0] - 1.5)];
            a.step(&mut w, &g, &AdamParams::new(0.05), None);
        }
        assert!((w[0] - 1.5).abs() < 1e-2, "{w:?}");
    }
}
