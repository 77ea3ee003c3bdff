//! Breakpoint search and table look-ups: the Rust twin of shaders/tables.wgsl. `locate`
//! and `op_locate` are the WGSL functions of the same names; `run_table` (all lanes, 1-D and
//! 2-D specialised) and `table_value` (one lane, any dimension) are `table1`/`table2` and
//! the generated 3-D page blend.

use super::columns::{at, col, load};
use crate::fdm::ir::{Located, Slot, Table};

/// A breakpoint interval index stored in an f32 slot as its bit pattern (no conversion on
/// lookup; the GPU reads it with `bitcast<u32>`).
#[inline]
pub fn index_to_slot(k: usize) -> f32 {
    f32::from_bits(k as u32)
}

/// The interval index stored by [`index_to_slot`].
#[inline]
pub fn slot_to_index(v: f32) -> usize {
    v.to_bits() as usize
}

/// Locates `v` on ascending `keys`: (interval index, fraction in [0, 1]), clamped at both
/// ends; NaN gives (0, 0).
#[inline]
pub fn locate(keys: &[f32], v: f32) -> (usize, f32) {
    let n = keys.len();
    if n < 2 || v.is_nan() || v <= keys[0] {
        return (0, 0.0);
    }
    if v >= keys[n - 1] {
        return (n - 2, 1.0);
    }
    let mut i = 0;
    while keys[i + 1] <= v {
        i += 1;
    }
    (i, (v - keys[i]) / (keys[i + 1] - keys[i]))
}

/// [`crate::fdm::ir::Op::Locate`] over all lanes: `x` located on `keys` into the `index`
/// and `frac` slots.
pub(super) fn op_locate(index: Slot, frac: Slot, xs: Slot, keys: &[f32], x: &mut [f32], w: usize) {
    let xv = load(x, xs, w);
    for i in 0..w {
        let (k, f) = locate(keys, xv[i]);
        x[at(index, w) + i] = index_to_slot(k);
        x[at(frac, w) + i] = f;
    }
}

/// Runs a table lookup over all lanes, specialised by dimension.
pub(super) fn run_table(t: &Table, out: Slot, x: &mut [f32], w: usize) {
    match t {
        Table::D1 { row, values } if values.len() >= 2 => {
            let (oi, of, oo) = (col(x, row.index, w), col(x, row.frac, w), col(x, out, w));
            for i in 0..w {
                let k = slot_to_index(x[oi + i]).min(values.len() - 2);
                let f = x[of + i];
                x[oo + i] = values[k] + f * (values[k + 1] - values[k]);
            }
        }
        Table::D2 { row, col: c, cols, data } if *cols >= 2 && data.len() >= 2 * *cols as usize => {
            let nc = *cols as usize;
            let nr = data.len() / nc;
            let (ri, rf, ci, cf, oo) = (col(x, row.index, w), col(x, row.frac, w), col(x, c.index, w), col(x, c.frac, w), col(x, out, w));
            for i in 0..w {
                let r = slot_to_index(x[ri + i]).min(nr - 2);
                let cc = slot_to_index(x[ci + i]).min(nc - 2);
                let (fr, fc) = (x[rf + i], x[cf + i]);
                let b0 = r * nc + cc;
                let (v00, v01, v10, v11) = (data[b0], data[b0 + 1], data[b0 + nc], data[b0 + nc + 1]);
                let a = v00 + fr * (v10 - v00);
                let bb = v01 + fr * (v11 - v01);
                x[oo + i] = a + fc * (bb - a);
            }
        }
        _ => {
            for i in 0..w {
                let v = table_value(t, x, w, i);
                x[at(out, w) + i] = v;
            }
        }
    }
}

/// Looks up one lane of a table from its located inputs.
pub fn table_value(t: &Table, x: &[f32], w: usize, lane: usize) -> f32 {
    let get = |l: &Located| (slot_to_index(x[at(l.index, w) + lane]), x[at(l.frac, w) + lane]);
    match t {
        Table::D1 { row, values } => {
            let (i, f) = get(row);
            if values.len() < 2 {
                return values.first().copied().unwrap_or(0.0);
            }
            values[i] + f * (values[i + 1] - values[i])
        }
        Table::D2 { row, col, cols, data } => {
            let (r, fr) = get(row);
            let (c, fc) = get(col);
            let nc = *cols as usize;
            let nr = data.len() / nc.max(1);
            let (r1, c1) = ((r + 1).min(nr - 1), (c + 1).min(nc - 1));
            let v = |ri: usize, ci: usize| data[ri * nc + ci];
            let a = v(r, c) + fr * (v(r1, c) - v(r, c));
            let bb = v(r, c1) + fr * (v(r1, c1) - v(r, c1));
            a + fc * (bb - a)
        }
        Table::D3 { page, pages } => {
            let (p, fp) = get(page);
            let lo = table_value(&pages[p], x, w, lane);
            if pages.len() < 2 {
                return lo;
            }
            let hi = table_value(&pages[p + 1], x, w, lane);
            lo + fp * (hi - lo)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locate_clamps_and_interpolates() {
        let k = [0.0, 1.0, 3.0];
        assert_eq!(locate(&k, -1.0), (0, 0.0));
        assert_eq!(locate(&k, 5.0), (1, 1.0));
        assert_eq!(locate(&k, 2.0), (1, 0.5));
        assert_eq!(locate(&k, 1.0), (1, 0.0));
        assert_eq!(locate(&k, f32::NAN), (0, 0.0));
    }
}
