// tables.wgsl: breakpoint search and table look-ups, twin of src/fdm/cpu/ops/tables.rs
// (`locate` and `op_locate` of the same names, the search binary here; `table1`/`table2` are `run_table` and
// `table_value`). Axes and table values live in the model buffer M at offsets the generated
// code inlines.

// Locates v on the ascending axis M[off .. off + n]: (interval index, fraction).
fn locate(off: u32, n: u32, v: f32) -> vec2<f32> {
    if n < 2u || is_nan(v) || v <= M[off] {
        return vec2<f32>(bitcast<f32>(0u), 0.0);
    }
    if v >= M[off + n - 1u] {
        return vec2<f32>(bitcast<f32>(n - 2u), 1.0);
    }
    // Binary search for the interval with M[i] <= v < M[i + 1] (⌈log2 n⌉ steps; the same
    // interval as the CPU's linear scan, which is unique on an ascending axis).
    var i = 0u;
    var hi = n - 1u;
    while hi - i > 1u {
        let mid = (i + hi) / 2u;
        if M[off + mid] <= v {
            i = mid;
        } else {
            hi = mid;
        }
    }
    return vec2<f32>(bitcast<f32>(i), (v - M[off + i]) / (M[off + i + 1u] - M[off + i]));
}

fn op_locate(index: u32, frac: u32, x: u32, off: u32, n: u32) {
    let r = locate(off, n, g(x));
    put(index, r.x);
    put(frac, r.y);
}

// A 1-D table of n values at M[off..].
fn table1(off: u32, n: u32, ri: u32, rf: u32) -> f32 {
    if n < 2u {
        if n == 1u {
            return M[off];
        }
        return 0.0;
    }
    let k = min(gi(ri), n - 2u);
    let f = g(rf);
    return M[off + k] + f * (M[off + k + 1u] - M[off + k]);
}

// A 2-D table, row-major nr × nc at M[off..].
fn table2(off: u32, nr: u32, nc: u32, ri: u32, rf: u32, ci: u32, cf: u32) -> f32 {
    let r = min(gi(ri), max(nr, 2u) - 2u);
    let c = min(gi(ci), max(nc, 2u) - 2u);
    let r1 = min(r + 1u, nr - 1u);
    let c1 = min(c + 1u, nc - 1u);
    let fr = g(rf);
    let fc = g(cf);
    let v00 = M[off + r * nc + c];
    let v01 = M[off + r * nc + c1];
    let v10 = M[off + r1 * nc + c];
    let v11 = M[off + r1 * nc + c1];
    let a = v00 + fr * (v10 - v00);
    let bb = v01 + fr * (v11 - v01);
    return a + fc * (bb - a);
}

// A 3-D table whose np pages (1-D of n values, or 2-D nr × nc) lie `stride` values apart
// from M[off]: the page index is an offset, the two pages around it blended by the page
// fraction (0 beyond the last interval, as a page switch without a case gives).
fn table3_1d(off: u32, stride: u32, np: u32, n: u32, ri: u32, rf: u32, pi: u32, pf: u32) -> f32 {
    let k = gi(pi);
    if k > np - 2u {
        return 0.0;
    }
    let lo = table1(off + k * stride, n, ri, rf);
    let hi = table1(off + (k + 1u) * stride, n, ri, rf);
    return lo + g(pf) * (hi - lo);
}

fn table3_2d(off: u32, stride: u32, np: u32, nr: u32, nc: u32, ri: u32, rf: u32, ci: u32, cf: u32, pi: u32, pf: u32) -> f32 {
    let k = gi(pi);
    if k > np - 2u {
        return 0.0;
    }
    let lo = table2(off + k * stride, nr, nc, ri, rf, ci, cf);
    let hi = table2(off + (k + 1u) * stride, nr, nc, ri, rf, ci, cf);
    return lo + g(pf) * (hi - lo);
}
