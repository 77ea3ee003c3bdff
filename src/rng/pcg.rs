//! PCG32, the named seeded generator of the GA, weight initialisation, evolution-strategy
//! noise, start perturbations and sweep sampling, as a rand `RngCore`: its algorithm is fixed
//! here, so a seed gives the same numbers in every build, and rand's `Rng` methods and
//! distributions draw from it.

use rand::RngCore;

/// PCG32 (O'Neill's permuted congruential generator, XSH-RR variant): the named, seeded
/// generator of the GA and of weight initialisation. Its algorithm is fixed here, so a seed
/// gives the same numbers in every build.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Pcg32 {
    state: u64,
    inc: u64,
}

impl Pcg32 {
    /// A generator for `seed` on stream `stream`.
    pub fn new(seed: u64, stream: u64) -> Self {
        let mut r = Pcg32 { state: 0, inc: (stream << 1) | 1 };
        r.output();
        r.state = r.state.wrapping_add(seed);
        r.output();
        r
    }

    /// Next 32 random bits (PCG's XSH-RR output of the state, then one LCG step).
    fn output(&mut self) -> u32 {
        let old = self.state;
        self.state = old.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(self.inc);
        let xorshifted = (((old >> 18) ^ old) >> 27) as u32;
        let rot = (old >> 59) as u32;
        xorshifted.rotate_right(rot)
    }
}

impl RngCore for Pcg32 {
    fn next_u32(&mut self) -> u32 {
        self.output()
    }

    fn next_u64(&mut self) -> u64 {
        rand::rand_core::impls::next_u64_via_u32(self)
    }

    fn fill_bytes(&mut self, dst: &mut [u8]) {
        rand::rand_core::impls::fill_bytes_via_next(self, dst)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pcg32_reference_stream() {
        // The PCG32 reference demo (seed 42, stream 54) begins 0xa15c02b7, 0x7b47f409.
        let mut r = Pcg32::new(42, 54);
        assert_eq!(r.next_u32(), 0xa15c_02b7);
        assert_eq!(r.next_u32(), 0x7b47_f409);
    }
}
