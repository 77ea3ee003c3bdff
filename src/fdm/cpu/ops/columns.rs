//! Column helpers of the op interpreter: the offset of a slot's column in a chunk of `w`
//! lanes (`x[s * w + i]`), bounds-checked element-wise maps over one to three input
//! columns, a column copied to the stack, and the truth/flag conversions every op shares.
//! The WGSL twins are `g`/`put`/`truth`/`flag` of shaders/common.wgsl (one lane each).

use super::context::MAX_W;
use crate::fdm::ir::Slot;

/// Offset of slot `s`'s column in a chunk of `w` lanes.
#[inline]
pub(super) fn at(s: Slot, w: usize) -> usize {
    s as usize * w
}

/// Bounds check of a column, once per op (the loops below then index without checks).
#[inline]
pub(super) fn col(x: &[f32], s: Slot, w: usize) -> usize {
    let o = at(s, w);
    assert!(o + w <= x.len(), "slot {s} out of range");
    o
}

// The element-wise maps read and write through raw pointers: an op's output column may be
// one of its inputs (in-place clip), which slices cannot express; lane `i` is read before
// it is written, and every column is bounds-checked by `col` first.
#[inline]
pub(super) fn map1(x: &mut [f32], w: usize, out: Slot, a: Slot, f: impl Fn(f32) -> f32) {
    let (oa, oo) = (col(x, a, w), col(x, out, w));
    let p = x.as_mut_ptr();
    for i in 0..w {
        // SAFETY: oa + i and oo + i are < x.len() (checked by `col`).
        unsafe { *p.add(oo + i) = f(*p.add(oa + i)) };
    }
}

#[inline]
pub(super) fn map2(x: &mut [f32], w: usize, out: Slot, a: Slot, b: Slot, f: impl Fn(f32, f32) -> f32) {
    let (oa, ob, oo) = (col(x, a, w), col(x, b, w), col(x, out, w));
    let p = x.as_mut_ptr();
    for i in 0..w {
        // SAFETY: as in map1.
        unsafe { *p.add(oo + i) = f(*p.add(oa + i), *p.add(ob + i)) };
    }
}

#[inline]
pub(super) fn map3(x: &mut [f32], w: usize, out: Slot, a: Slot, b: Slot, c: Slot, f: impl Fn(f32, f32, f32) -> f32) {
    let (oa, ob, oc, oo) = (col(x, a, w), col(x, b, w), col(x, c, w), col(x, out, w));
    let p = x.as_mut_ptr();
    for i in 0..w {
        // SAFETY: as in map1.
        unsafe { *p.add(oo + i) = f(*p.add(oa + i), *p.add(ob + i), *p.add(oc + i)) };
    }
}

/// Copies a column into a stack buffer.
#[inline]
pub(super) fn load(x: &[f32], s: Slot, w: usize) -> [f32; MAX_W] {
    let mut buf = [0.0f32; MAX_W];
    buf[..w].copy_from_slice(&x[at(s, w)..at(s, w) + w]);
    buf
}

#[inline]
pub(super) fn truth(v: f32) -> bool {
    v != 0.0
}

#[inline]
pub(super) fn flag(c: bool) -> f32 {
    if c {
        1.0
    } else {
        0.0
    }
}
