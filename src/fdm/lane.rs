//! One instance's view of a chunk of the CPU executor: slot reads and writes for the fixed
//! per-lane kernels (atmosphere, eom, aux, mass, propulsion, turbine, forces), which run per
//! instance as a WGSL invocation does. It lives beside the kernels, not in `cpu/`, so the
//! kernels do not depend on the executor that loops over them. Three slots read or write as
//! a glam `Vec3` ([`Lane::v3`], [`Lane::set_v3`]), as `g3` and three `put`s do in WGSL.

use crate::fdm::ir::Slot;
use glam::Vec3;

/// Lane `i` of a chunk of `w` lanes. Reads and writes are unchecked: a chunk holds
/// `n_slots * w` values and [`crate::fdm::cpu::Batch::new`] checks that every slot a kernel
/// addresses (the built-ins and [`crate::fdm::ir::Model::kernel_slots`]) is below `n_slots`.
pub struct Lane<'a> {
    pub x: &'a mut [f32],
    pub w: usize,
    pub i: usize,
}

impl Lane<'_> {
    /// Reads a slot.
    #[inline(always)]
    pub fn g(&self, s: Slot) -> f32 {
        let k = s as usize * self.w + self.i;
        debug_assert!(k < self.x.len());
        // SAFETY: see the type's documentation.
        unsafe { *self.x.get_unchecked(k) }
    }

    /// Writes a slot.
    #[inline(always)]
    pub fn s(&mut self, s: Slot, v: f32) {
        let k = s as usize * self.w + self.i;
        debug_assert!(k < self.x.len());
        // SAFETY: see the type's documentation.
        unsafe { *self.x.get_unchecked_mut(k) = v }
    }

    /// Reads three consecutive-by-list slots.
    #[inline(always)]
    pub fn g3(&self, s: [Slot; 3]) -> [f32; 3] {
        [self.g(s[0]), self.g(s[1]), self.g(s[2])]
    }

    /// Reads three slots as a vector (WGSL's `g3`).
    #[inline(always)]
    pub fn v3(&self, s: [Slot; 3]) -> Vec3 {
        Vec3::new(self.g(s[0]), self.g(s[1]), self.g(s[2]))
    }

    /// Writes a vector to three slots.
    #[inline(always)]
    pub fn set_v3(&mut self, s: [Slot; 3], v: Vec3) {
        self.s(s[0], v.x);
        self.s(s[1], v.y);
        self.s(s[2], v.z);
    }
}

/// Runs `f` on every lane of a chunk (`x` must hold a whole chunk: see [`Lane`]).
#[inline]
pub fn for_lanes(x: &mut [f32], w: usize, mut f: impl FnMut(&mut Lane)) {
    assert!(x.len().is_multiple_of(w) && x.len() / w >= crate::fdm::props::b::COUNT as usize);
    for i in 0..w {
        let mut l = Lane { x, w, i };
        f(&mut l);
    }
}
