// ops_limits.wgsl: clip, cyclic clip, aerosurface scale, deadband, saturation flag and
// quantisation, twin of src/fdm/cpu/ops/limits.rs (the functions of the same names).

fn op_clip(out: u32, a: u32, lo_s: u32, hi_s: u32) {
    let v = g(a);
    let lo = g(lo_s);
    let hi = g(hi_s);
    if hi < lo {
        put(out, v);
    } else {
        put(out, clamp(v, lo, hi));
    }
}

fn op_clip_cyclic(out: u32, a: u32, lo_s: u32, hi_s: u32) {
    let v = g(a);
    let lo = g(lo_s);
    let hi = g(hi_s);
    let range = hi - lo;
    if range <= 0.0 {
        put(out, v);
        return;
    }
    var r = bin_fmod(v - lo, range);
    if r < 0.0 {
        r += range;
    }
    put(out, lo + r);
}

fn op_aero_scale(out: u32, x: u32, d0: f32, d1: f32, r0: f32, r1: f32, zc: bool, gain: u32) {
    let v = g(x);
    let gv = g(gain);
    var y: f32;
    if zc {
        if v == 0.0 {
            y = 0.0;
        } else if v > 0.0 {
            if d1 == 0.0 {
                y = 0.0;
            } else {
                y = v / d1 * r1;
            }
        } else if d0 == 0.0 {
            y = 0.0;
        } else {
            y = v / d0 * r0;
        }
    } else {
        y = r0 + (v - d0) / (d1 - d0) * (r1 - r0);
    }
    put(out, y * gv);
}

fn op_deadband(out: u32, x: u32, width: u32, gain: f32) {
    let v = g(x);
    let h = 0.5 * g(width);
    if v > h {
        put(out, (v - h) * gain);
    } else if v < -h {
        put(out, (v + h) * gain);
    } else {
        put(out, 0.0);
    }
}

fn op_saturated(out: u32, a: u32, lo_s: u32, hi_s: u32) {
    let v = g(a);
    let lo = g(lo_s);
    let hi = g(hi_s);
    put(out, flag((v >= hi && hi != 0.0) || (v <= lo && lo != 0.0)));
}

fn op_quantize(out: u32, a: u32, lo: f32, hi: f32, gran: f32) {
    let c = clamp(g(a), lo, hi);
    if gran > 0.0 {
        put(out, trunc((c - lo) / gran) * gran + lo);
    } else {
        put(out, c);
    }
}
