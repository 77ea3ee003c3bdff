//! The distributions the project draws from its seeded streams, as rand `Distribution`s.
//! rand's own `StandardUniform` f32 (24 high bits × 2⁻²⁴) is the project's uniform; its
//! `Uniform`, `Bernoulli` and normal samplers use other algorithms (rejection zones, 64-bit
//! comparisons, ziggurat), which would change every stream the golden metrics hash and the
//! published results rest on, so these keep the project's: one draw each, the same bits.

use rand::distr::Distribution;
use rand::Rng;

/// Uniform index in [0, n): the high word of one 32-bit draw times n (Lemire's multiply,
/// without the rejection step: bias below n/2³², under 10⁻⁸ for the project's n).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Below(pub u32);

impl Distribution<usize> for Below {
    fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> usize {
        ((rng.next_u32() as u64 * self.0 as u64) >> 32) as usize
    }
}

/// True with probability p: one uniform f32 below p.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Chance(pub f32);

impl Distribution<bool> for Chance {
    fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> bool {
        rng.random::<f32>() < self.0
    }
}

/// Uniform in [lo, hi): lo + (hi − lo) × one uniform f32.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Span(pub f32, pub f32);

impl Distribution<f32> for Span {
    fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> f32 {
        self.0 + (self.1 - self.0) * rng.random::<f32>()
    }
}

/// Standard normal by Box-Muller from two uniform f32 (the first floored at 10⁻⁷).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BoxMuller;

impl Distribution<f32> for BoxMuller {
    fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> f32 {
        let u1 = rng.random::<f32>().max(1e-7);
        let u2 = rng.random::<f32>();
        (-2.0 * u1.ln()).sqrt() * (std::f32::consts::TAU * u2).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::pcg::Pcg32;
    use rand::RngCore;

    /// rand's standard f32 is the project's uniform: the top 24 bits of one draw × 2⁻²⁴.
    #[test]
    fn rands_standard_f32_is_the_24_bit_uniform() {
        let (mut a, mut b) = (Pcg32::new(9, 3), Pcg32::new(9, 3));
        for _ in 0..1000 {
            assert_eq!(a.random::<f32>(), (b.next_u32() >> 8) as f32 * (1.0 / 16_777_216.0));
        }
    }

    #[test]
    fn below_is_in_range() {
        let mut r = Pcg32::new(1, 1);
        assert!((0..1000).all(|_| r.sample(Below(7)) < 7));
    }

    #[test]
    fn spans_chances_and_normals_have_their_moments() {
        let mut r = Pcg32::new(5, 1);
        let n = 50_000;
        let span: Vec<f32> = (0..n).map(|_| r.sample(Span(-2.0, 6.0))).collect();
        assert!(span.iter().all(|v| (-2.0..6.0).contains(v)));
        assert!((span.iter().sum::<f32>() / n as f32 - 2.0).abs() < 0.05);
        let hits = (0..n).filter(|_| r.sample(Chance(0.25))).count();
        assert!((hits as f64 / n as f64 - 0.25).abs() < 0.01);
        let g: Vec<f64> = (0..n).map(|_| r.sample(BoxMuller) as f64).collect();
        let mean = g.iter().sum::<f64>() / n as f64;
        let var = g.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.02 && (var - 1.0).abs() < 0.03, "{mean} {var}");
    }
}
