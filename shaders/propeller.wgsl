// propeller.wgsl: the fixed helpers of a piston engine and its propeller, twins of
// src/fdm/piston.rs, src/fdm/propeller.rs and src/fdm/prop_drive.rs (f32 here, f64 on the
// CPU). Each such engine's frame is generated (`prop_drive_k` in codegen/propellers.rs) with
// its numbers and slots inlined; it calls these. A kernel table's keys and values lie in the
// model buffer M at offsets the generated code inlines.

const PROP_PI: f32 = 3.14159265358979;

// A propeller's body force and its moment about the CG.
struct PropForce {
    f: vec3<f32>,
    m: vec3<f32>,
}

// A 1-D kernel table: n ascending keys at M[ko..], their values at M[vo..] (clamped ends).
fn ktable1(ko: u32, vo: u32, n: u32, x: f32) -> f32 {
    if n < 2u {
        return M[vo];
    }
    let r = locate(ko, n, x);
    let i = bitcast<u32>(r.x);
    return M[vo + i] + r.y * (M[vo + i + 1u] - M[vo + i]);
}

// A 2-D kernel table: nr row keys at M[ro..], nc column keys at M[co..], row-major values at M[d..].
fn ktable2(ro: u32, nr: u32, co: u32, nc: u32, d: u32, x: f32, y: f32) -> f32 {
    let a = locate(ro, nr, x);
    let b = locate(co, nc, y);
    let r = bitcast<u32>(a.x);
    let c = bitcast<u32>(b.x);
    let r1 = min(r + 1u, nr - 1u);
    let c1 = min(c + 1u, nc - 1u);
    let lo = M[d + r * nc + c] + b.y * (M[d + r * nc + c1] - M[d + r * nc + c]);
    let hi = M[d + r1 * nc + c] + b.y * (M[d + r1 * nc + c1] - M[d + r1 * nc + c]);
    return lo + a.y * (hi - lo);
}

// FGForce's custom transform for a thruster oriented (roll, pitch, yaw) to the body.
fn thruster_transform(roll: f32, pitch: f32, yaw: f32) -> mat3x3<f32> {
    let sp = sin(pitch);
    let cp = cos(pitch);
    let sr = sin(roll);
    let cr = cos(roll);
    let sy = sin(yaw);
    let cy = cos(yaw);
    return mat3x3<f32>(
        vec3<f32>(cp * cy, cp * sy, -sp),
        vec3<f32>(sr * sp * cy - cr * sy, sr * sp * sy + cr * cy, sr * cp),
        vec3<f32>(cr * cy * sp + sr * sy, cr * sy * sp - sr * cy, cr * cp),
    );
}

// The induced velocity of momentum theory, its sign handled apart from its magnitude.
fn induced_velocity(vel: f32, thrust: f32, rho: f32, area: f32) -> f32 {
    let s = vel * abs(vel) + 2.0 * thrust / (rho * area);
    if s > 0.0 {
        return 0.5 * (-vel + sqrt(s));
    }
    return 0.5 * (-vel - sqrt(-s));
}

// JSBSim's exponential seek toward `goal` with time constants (s) up and down (FGTurboProp).
fn exp_seek(v: f32, goal: f32, accel_tau: f32, decel_tau: f32, dt: f32) -> f32 {
    if v > goal {
        return (v - goal) * exp(-dt / decel_tau) + goal;
    }
    if v < goal {
        return (goal - v) * (1.0 - exp(-dt / accel_tau)) + v;
    }
    return v;
}
