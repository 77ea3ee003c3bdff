// ops.wgsl: the semantics of the IR ops (src/fdm/ir `Op`), twin of src/fdm/cpu/ops/mod.rs
// (`ctx.trim`, `lane_counters`, `op_random`). The generated code calls one of the functions
// of the ops_*.wgsl files (or writes one expression) per op; slot arguments are inlined
// constants. The components' dt is P.fcs_dt, trimming P.trimming != 0. The ops by concern,
// each file the twin of one Rust file: ops_scalar.wgsl (Un/Bin), ops_limits.wgsl (clip,
// deadband, aerosurface scale, quantise), ops_filters.wgsl (the stateful components),
// ops_navigation.wgsl (bearing, distance, included angle), ops_select.wgsl (switch pick,
// channel gate); tables.wgsl (breakpoint search and look-ups).

fn trimming() -> bool {
    return P.trimming != 0u;
}

fn lane_counters() -> vec2<u32> {
    return vec2<u32>(u32(g(B_INSTANCE)), u32(g(B_FRAME)));
}

fn op_random(out: u32, is_gauss: bool, mean: f32, stddev: f32, stream: u32) {
    let c = lane_counters();
    if is_gauss {
        put(out, mean + stddev * rng_gaussian(P.seed, c.x, c.y, stream));
    } else {
        put(out, 2.0 * rng_uniform(P.seed, c.x, c.y, stream) - 1.0);
    }
}
