//! The limiting and shaping ops over all lanes of a chunk: clip, cyclic clip, saturation
//! flag, deadband, aerosurface scale and quantisation; twin of shaders/ops_limits.wgsl
//! (the functions of the same names).

use super::columns::{flag, map1, map2, map3};
use crate::fdm::ir::{AeroScale, Quantize, Slot};

/// [`crate::fdm::ir::Op::Clip`]: out = clamp(a, min, max), unclipped when max < min.
pub(super) fn op_clip(out: Slot, a: Slot, min: Slot, max: Slot, x: &mut [f32], w: usize) {
    map3(x, w, out, a, min, max, |v, lo, hi| if hi < lo { v } else { v.clamp(lo, hi) })
}

/// [`crate::fdm::ir::Op::ClipCyclic`]: out = a wrapped into [min, max).
pub(super) fn op_clip_cyclic(out: Slot, a: Slot, min: Slot, max: Slot, x: &mut [f32], w: usize) {
    map3(x, w, out, a, min, max, |v, lo, hi| {
        let range = hi - lo;
        if range <= 0.0 {
            v
        } else {
            let mut r = (v - lo) % range;
            if r < 0.0 {
                r += range;
            }
            lo + r
        }
    })
}

/// [`crate::fdm::ir::Op::Saturated`]: 1 when `a` is at a non-zero clip limit.
pub(super) fn op_saturated(out: Slot, a: Slot, min: Slot, max: Slot, x: &mut [f32], w: usize) {
    map3(x, w, out, a, min, max, |v, lo, hi| flag((v >= hi && hi != 0.0) || (v <= lo && lo != 0.0)))
}

/// [`crate::fdm::ir::Op::AeroScale`]: the domain mapped onto the range, times the gain.
pub(super) fn op_aero_scale(p: &AeroScale, x: &mut [f32], w: usize) {
    let (d, r, zc) = (p.domain, p.range, p.zero_centered);
    map2(x, w, p.out, p.x, p.gain, |v, g| {
        let y = if zc {
            if v == 0.0 {
                0.0
            } else if v > 0.0 {
                if d[1] == 0.0 {
                    0.0
                } else {
                    v / d[1] * r[1]
                }
            } else if d[0] == 0.0 {
                0.0
            } else {
                v / d[0] * r[0]
            }
        } else {
            r[0] + (v - d[0]) / (d[1] - d[0]) * (r[1] - r[0])
        };
        y * g
    });
}

/// [`crate::fdm::ir::Op::Deadband`]: zero within ±width/2, slope `gain` outside.
pub(super) fn op_deadband(out: Slot, xs: Slot, width: Slot, gain: f32, x: &mut [f32], w: usize) {
    let g = gain;
    map2(x, w, out, xs, width, |v, wd| {
        let h = 0.5 * wd;
        if v > h {
            (v - h) * g
        } else if v < -h {
            (v + h) * g
        } else {
            0.0
        }
    });
}

/// [`crate::fdm::ir::Op::Quantize`]: an ADC of `q.bits` over [q.min, q.max].
pub(super) fn op_quantize(out: Slot, a: Slot, q: &Quantize, x: &mut [f32], w: usize) {
    let divisions = (1u64 << q.bits.min(31)) as f32;
    let gran = (q.max - q.min) / divisions;
    map1(x, w, out, a, |v| {
        let c = v.clamp(q.min, q.max);
        if gran > 0.0 {
            ((c - q.min) / gran).trunc() * gran + q.min
        } else {
            c
        }
    });
}
