// common.wgsl: the buffers every kernel sees, the lane's slot accessors (twin of
// src/fdm/cpu/lane.rs) and small math helpers shared by the fixed kernels.
// Struct layouts are Rust's (src/backend/gpu/layout.rs); src/backend/gpu/tests/layout.rs checks them.

const WORKGROUP_SIZE: u32 = 64u;
// A slot index meaning "none" (an optional slot that is absent).
const NONE: u32 = 0xffffffffu;

struct Params {
    n: u32,
    n_slots: u32,
    frames: u32,
    trimming: u32,
    dt: f32,
    fcs_dt: f32,
    seed: u32,
    k0: u32,
    k1: u32,
    steps_total: u32,
    chunk_k0: u32,
    n_rec: u32,
    rec_every: u32,
    hist_base: u32,
    eval: u32,
    trial: u32,
    pos_inf: f32,
    neg_inf: f32,
    nan: f32,
    decision_dt: f32,
    gamma: f32,
    hist_stride: u32,
    final_base: u32,
    n_starts: u32,
}

struct AgentParams {
    w1_off: u32,
    w2_off: u32,
    stride: u32,
    hidden: u32,
    outputs: u32,
    output_bias: u32,
    seed: u32,
    index: u32,
    epsilon: f32,
    eval_epsilon: f32,
    explore_hold: u32,
    layer_norm: u32,
}

struct RollState {
    agent: u32,
    start: u32,
    ended: u32,
    steps: u32,
    hold_left: u32,
    hold_action: u32,
    prev_mach: f32,
    mach_dot: f32,
    integral: f32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

@group(0) @binding(0) var<uniform> P: Params;
// Slot-major state: slot s of instance i at s * P.n + i.
@group(0) @binding(1) var<storage, read_write> X: array<f32>;
// Model data: breakpoint axes, table values, kinematic detents (offsets inlined by codegen).
@group(0) @binding(2) var<storage, read> M: array<f32>;
// Start states, one instance after another (n_slots each).
@group(0) @binding(3) var<storage, read> STARTS: array<f32>;
@group(0) @binding(4) var<storage, read> AG: array<AgentParams>;
// Network weights of every agent, interleaved across agents (offsets in AgentParams).
@group(0) @binding(5) var<storage, read> NET: array<f32>;
@group(0) @binding(6) var<storage, read_write> ROLL: array<RollState>;
// History rows of a chunk of decisions (rollout) or recorded rows (fly).
@group(0) @binding(7) var<storage, read_write> HIST: array<f32>;
// Slots recorded by `fly`.
@group(0) @binding(8) var<storage, read> REC: array<u32>;
// The live lanes of a rollout: LIVE[0] their count, LIVE[1 ..] their numbers (compact_main).
@group(0) @binding(9) var<storage, read_write> LIVE: array<atomic<u32>>;
// The workgroup counts of the compacted rollout dispatch (dispatch_workgroups_indirect).
@group(0) @binding(10) var<storage, read_write> ARGS: array<u32>;

var<private> lane: u32;

// Reads a slot of this lane (Lane::g).
fn g(s: u32) -> f32 {
    return X[s * P.n + lane];
}

// Writes a slot of this lane (Lane::s).
fn put(s: u32, v: f32) {
    X[s * P.n + lane] = v;
}

// The dispatch's loads and stores of the lane's private slot variables: empty here, where
// every slot lives in X; the register generator (src/backend/gpu/codegen/registers/) makes
// one pair per entry point from the liveness of its walk.
fn state_load() {
}

fn state_store() {
}

fn g3(a: u32, b: u32, c: u32) -> vec3<f32> {
    return vec3<f32>(g(a), g(b), g(c));
}

// A breakpoint index stored as its bit pattern (ops::slot_to_index).
fn gi(s: u32) -> u32 {
    return bitcast<u32>(g(s));
}

fn pinf() -> f32 {
    return P.pos_inf;
}

fn ninf() -> f32 {
    return P.neg_inf;
}

fn is_nan(v: f32) -> bool {
    return (bitcast<u32>(v) & 0x7fffffffu) > 0x7f800000u;
}

fn is_finite(v: f32) -> bool {
    return (bitcast<u32>(v) & 0x7f800000u) != 0x7f800000u;
}

fn flag(c: bool) -> f32 {
    return select(0.0, 1.0, c);
}

fn truth(v: f32) -> bool {
    return v != 0.0;
}

// f32::to_radians / to_degrees with Rust's constants.
fn to_rad(v: f32) -> f32 {
    return v * 0.017453292519943295;
}

fn to_deg(v: f32) -> f32 {
    return v * 57.29577951308232;
}

// Rounds half away from zero (f32::round).
fn round_away(v: f32) -> f32 {
    let t = trunc(v);
    if abs(v - t) >= 0.5 {
        return t + select(1.0, -1.0, v < 0.0);
    }
    return t;
}

// f32::powf, including negative bases with integral exponents and zero bases.
fn powf(a: f32, b: f32) -> f32 {
    if b == 0.0 {
        return 1.0;
    }
    if a > 0.0 {
        return pow(a, b);
    }
    if a == 0.0 {
        if b > 0.0 {
            return 0.0;
        }
        return pinf();
    }
    if b != trunc(b) {
        return P.nan;
    }
    let m = pow(-a, b);
    let half = b * 0.5;
    if half != trunc(half) {
        return -m;
    }
    return m;
}

// JSBSim sign: -1 for negative arguments, else 1 (ops::sign).
fn sign1(v: f32) -> f32 {
    return select(1.0, -1.0, v < 0.0);
}

// asin and acos through atan2 (the drivers' own asin/acos may be far less accurate: lavapipe's
// differ from f32::asin by 3e-4 relative, atan2 by 3e-6).
fn asin_(x: f32) -> f32 {
    if abs(x) > 1.0 {
        return P.nan;
    }
    return atan2(x, sqrt((1.0 - x) * (1.0 + x)));
}

// atan2 with C's (and Rust's) values at the origin, which WGSL leaves undefined: ±0 for
// x = +0, ±π for x = −0, the sign of y's zero.
fn atan2_(y: f32, x: f32) -> f32 {
    if y == 0.0 && x == 0.0 {
        let s = select(1.0, -1.0, (bitcast<u32>(y) & 0x80000000u) != 0u);
        let negative_x = (bitcast<u32>(x) & 0x80000000u) != 0u;
        return select(0.0, 3.14159265358979, negative_x) * s;
    }
    return atan2(y, x);
}

fn acos_(x: f32) -> f32 {
    if abs(x) > 1.0 {
        return P.nan;
    }
    return atan2(sqrt((1.0 - x) * (1.0 + x)), x);
}
