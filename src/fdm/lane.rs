//! One instance's view of a chunk of the CPU executor: slot reads and writes for the fixed
//! per-lane kernels (atmosphere, eom, aux, mass, propulsion, turbine, forces), which run per
//! instance as a WGSL invocation does. It lives beside the kernels, not in `cpu/`, so the
//! kernels do not depend on the executor that loops over them.

use crate::fdm::ir::Slot;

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
