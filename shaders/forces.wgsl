// forces.wgsl: aerodynamic force assembly and the frame rotations, twin of
// src/fdm/forces.rs. AERO_* constants (axis system, sum slots, frames) come from the prelude;
// external forces are generated per aircraft (codegen `external`).

// The sines and cosines of α and β, computed once per use site.
struct AlphaBeta {
    sa: f32,
    ca: f32,
    sb: f32,
    cb: f32,
}

fn alpha_beta(alpha: f32, beta: f32) -> AlphaBeta {
    return AlphaBeta(sin(alpha), cos(alpha), sin(beta), cos(beta));
}

// Frame codes: 0 body, 1 stability, 2 wind, 3 local.
fn wind_to_body(t: AlphaBeta, v: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(t.ca * t.cb * v.x - t.ca * t.sb * v.y - t.sa * v.z, t.sb * v.x + t.cb * v.y, t.sa * t.cb * v.x - t.sa * t.sb * v.y + t.ca * v.z);
}

fn body_to_wind(t: AlphaBeta, v: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(t.ca * t.cb * v.x + t.sb * v.y + t.sa * t.cb * v.z, -t.ca * t.sb * v.x + t.cb * v.y - t.sa * t.sb * v.z, -t.sa * v.x + t.ca * v.z);
}

fn stability_to_body(t: AlphaBeta, v: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(t.ca * v.x - t.sa * v.z, v.y, t.sa * v.x + t.ca * v.z);
}

fn to_body(frame: u32, t: AlphaBeta, v: vec3<f32>) -> vec3<f32> {
    if frame == 1u {
        return stability_to_body(t, v);
    }
    if frame == 2u {
        return wind_to_body(t, v);
    }
    return v;
}

fn lift_coefficient() {
    let drag = g(B_FWX_AERO);
    let lift = g(B_FWZ_AERO);
    let qs = g(B_QBAR) * g(B_SW);
    if qs > 0.0 {
        let cl = lift / qs;
        put(B_CL_SQUARED, cl * cl);
    }
    if drag != 0.0 {
        put(B_LOD, abs(lift / drag));
    }
    let w = g(B_WEIGHT);
    if w > 0.0 {
        put(B_LOAD_FACTOR, lift / w);
    }
}

fn aerodynamics() {
    let ab = alpha_beta(g(B_ALPHA_RAD), g(B_BETA_RAD));
    let raw = g3(AERO_FORCE_X, AERO_FORCE_Y, AERO_FORCE_Z);
    var native = raw;
    if AERO_AXES != 1u {
        native = vec3<f32>(-raw.x, raw.y, -raw.z);
    }
    let ff = AERO_FORCE_FRAME;
    let mf = AERO_MOMENT_FRAME;
    var fb = vec3<f32>(0.0);
    fb += to_body(ff.x, ab, vec3<f32>(native.x, 0.0, 0.0));
    fb += to_body(ff.y, ab, vec3<f32>(0.0, native.y, 0.0));
    fb += to_body(ff.z, ab, vec3<f32>(0.0, 0.0, native.z));
    let fw = body_to_wind(ab, fb);
    put(B_FBX_AERO, fb.x);
    put(B_FBY_AERO, fb.y);
    put(B_FBZ_AERO, fb.z);
    put(B_FWX_AERO, -fw.x);
    put(B_FWY_AERO, fw.y);
    put(B_FWZ_AERO, -fw.z);
    var mb = vec3<f32>(0.0);
    mb += to_body(mf.x, ab, vec3<f32>(g(AERO_MOMENT_X), 0.0, 0.0));
    mb += to_body(mf.y, ab, vec3<f32>(0.0, g(AERO_MOMENT_Y), 0.0));
    mb += to_body(mf.z, ab, vec3<f32>(0.0, 0.0, g(AERO_MOMENT_Z)));
    let cg = g3(B_CG_X, B_CG_Y, B_CG_Z);
    var r = structural_to_body(g3(B_ARP_X, B_ARP_Y, B_ARP_Z), cg);
    // The reference point shifted aft by AERO_RP_SHIFT chords (body x points forward).
    r.x -= g(AERO_RP_SHIFT) * g(B_CBARW);
    let t = crossv(r, fb);
    put(B_L_AERO, mb.x + t.x);
    put(B_M_AERO, mb.y + t.y);
    put(B_N_AERO, mb.z + t.z);
}
