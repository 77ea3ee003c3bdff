// ops_scalar.wgsl: JSBSim's edge values of the Un and Bin ops that differ from WGSL's
// built-ins, twin of `un` and `bin` in src/fdm/cpu/ops/scalar.rs (sign1, flag and truth
// are in common.wgsl).

fn un_sqrt(a: f32) -> f32 {
    if a < 0.0 {
        return ninf();
    }
    return sqrt(a);
}

fn un_ln(a: f32) -> f32 {
    if a <= 0.0 {
        return ninf();
    }
    return log(a);
}

fn un_log2(a: f32) -> f32 {
    if a <= 0.0 {
        return ninf();
    }
    return log2(a);
}

fn un_log10(a: f32) -> f32 {
    if a <= 0.0 {
        return ninf();
    }
    return log2(a) * 0.30102999566398120;
}

fn un_fraction(a: f32) -> f32 {
    return a - trunc(a);
}

fn bin_div(a: f32, b: f32) -> f32 {
    if b == 0.0 {
        return pinf();
    }
    return a / b;
}

fn bin_fmod(a: f32, b: f32) -> f32 {
    if b == 0.0 {
        return pinf();
    }
    return a - b * trunc(a / b);
}

fn bin_mod(a: f32, b: f32) -> f32 {
    let ia = i32(a);
    let ib = i32(b);
    if ib == 0 {
        return pinf();
    }
    return f32(ia % ib);
}

fn bin_round_multiple(a: f32, b: f32) -> f32 {
    if b == 0.0 {
        return a;
    }
    return round_away(a / b) * b;
}
