//! Random numbers. Counter-based draws (this module): a hash of (seed, instance, step,
//! stream), identical in Rust and in `shaders/rng.wgsl`, so every executor draws the same
//! numbers for the same counters; only 32-bit integer arithmetic is used (WGSL has no 64-bit
//! integers). Seeded streams on the CPU side ([`pcg`]): the named generator [`Pcg32`] behind
//! rand's traits, and the distributions the project draws from it ([`distributions`]).

pub mod distributions;
pub mod pcg;

pub use distributions::{Below, BoxMuller, Chance, Span};
pub use pcg::Pcg32;

/// One round of a 32-bit integer hash with low bias (C. Wellons' "lowbias32").
#[inline]
pub fn mix32(mut x: u32) -> u32 {
    x ^= x >> 16;
    x = x.wrapping_mul(0x7feb_352d);
    x ^= x >> 15;
    x = x.wrapping_mul(0x846c_a68b);
    x ^= x >> 16;
    x
}

/// Hash of four counters.
#[inline]
pub fn hash4(a: u32, b: u32, c: u32, d: u32) -> u32 {
    mix32(a ^ mix32(b ^ mix32(c ^ mix32(d.wrapping_add(0x9e37_79b9)))))
}

/// Uniform in [0, 1) from 24 hash bits (exact in f32).
#[inline]
pub fn uniform(a: u32, b: u32, c: u32, d: u32) -> f32 {
    (hash4(a, b, c, d) >> 8) as f32 * (1.0 / 16_777_216.0)
}

/// Standard normal by Box-Muller from two independent uniforms.
#[inline]
pub fn gaussian(a: u32, b: u32, c: u32, d: u32) -> f32 {
    let u1 = uniform(a, b, c, d.wrapping_mul(2)).max(1.0e-7);
    let u2 = uniform(a, b, c, d.wrapping_mul(2).wrapping_add(1));
    (-2.0 * u1.ln()).sqrt() * (std::f32::consts::TAU * u2).cos()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_is_in_range_and_spread() {
        let mut sum = 0.0f64;
        let n = 100_000;
        for i in 0..n {
            let u = uniform(7, i, 3, 1);
            assert!((0.0..1.0).contains(&u));
            sum += u as f64;
        }
        assert!((sum / n as f64 - 0.5).abs() < 0.01);
    }

    #[test]
    fn gaussian_moments() {
        let n = 100_000u32;
        let (mut s, mut s2) = (0.0f64, 0.0f64);
        for i in 0..n {
            let g = gaussian(1, 2, i, 5) as f64;
            s += g;
            s2 += g * g;
        }
        let mean = s / n as f64;
        let var = s2 / n as f64 - mean * mean;
        assert!(mean.abs() < 0.02, "mean {mean}");
        assert!((var - 1.0).abs() < 0.03, "var {var}");
    }

    #[test]
    fn counters_change_the_draw() {
        assert_ne!(hash4(1, 2, 3, 4), hash4(1, 2, 3, 5));
        assert_ne!(hash4(1, 2, 3, 4), hash4(2, 1, 3, 4));
    }
}
