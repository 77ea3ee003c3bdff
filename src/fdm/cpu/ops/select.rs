//! The ops that choose among slots over all lanes of a chunk: `switch`, `interpolate1d`
//! and the channel gates (evaluate, save, restore); twin of shaders/ops_select.wgsl
//! (`op_switch_pick`, `op_gate_eval`; the rest is emitted inline by the code generator).

use super::columns::{at, flag, map1, map3, truth};
use super::context::OpCtx;
use crate::fdm::ir::{Interpolate1d, Slot};

/// [`crate::fdm::ir::Op::Switch`]: out = args[round(index)]; out of range keeps `out`.
pub(super) fn op_switch(out: Slot, index: Slot, args: &[Slot], x: &mut [f32], w: usize) {
    for i in 0..w {
        let k = (x[at(index, w) + i] + 0.5).floor();
        if k >= 0.0 && (k as usize) < args.len() {
            x[at(out, w) + i] = x[at(args[k as usize], w) + i];
        }
    }
}

/// [`crate::fdm::ir::Op::Interpolate1d`].
pub(super) fn op_interpolate1d(p: &Interpolate1d, x: &mut [f32], w: usize) {
    for i in 0..w {
        let v = x[at(p.x, w) + i];
        let k = |j: usize| x[at(p.keys[j], w) + i];
        let val = |j: usize| x[at(p.values[j], w) + i];
        let n = p.keys.len();
        let y = if v <= k(0) {
            val(0)
        } else if v >= k(n - 1) {
            val(n - 1)
        } else {
            let mut j = 0;
            while k(j + 1) <= v {
                j += 1;
            }
            val(j) + (v - k(j)) / (k(j + 1) - k(j)) * (val(j + 1) - val(j))
        };
        x[at(p.out, w) + i] = y;
    }
}

/// [`crate::fdm::ir::Op::GateEval`]: opens the gate on every `rate`-th frame the condition
/// holds (always while trimming).
pub(super) fn op_gate_eval(gate: Slot, cond: Option<Slot>, rate: u32, counter: Slot, x: &mut [f32], w: usize, ctx: &OpCtx) {
    for i in 0..w {
        if ctx.trim {
            x[at(gate, w) + i] = 1.0;
            continue;
        }
        let on = cond.is_none_or(|c| truth(x[at(c, w) + i]));
        let n = x[at(counter, w) + i];
        let run = on && (n as u32).is_multiple_of(rate);
        if on {
            x[at(counter, w) + i] = ((n as u32 + 1) % rate) as f32;
        }
        x[at(gate, w) + i] = flag(run);
    }
}

/// [`crate::fdm::ir::Op::GateSave`]: shadow = slots.
pub(super) fn op_gate_save(slots: &[Slot], shadow: &[Slot], x: &mut [f32], w: usize) {
    for (s, sh) in slots.iter().zip(shadow) {
        map1(x, w, *sh, *s, |v| v);
    }
}

/// [`crate::fdm::ir::Op::GateRestore`]: slots = shadow where the gate is closed.
pub(super) fn op_gate_restore(gate: Slot, slots: &[Slot], shadow: &[Slot], x: &mut [f32], w: usize) {
    for (s, sh) in slots.iter().zip(shadow) {
        map3(x, w, *s, gate, *s, *sh, |gv, cur, old| if truth(gv) { cur } else { old });
    }
}
