// cost.wgsl: the immediate cost and the shaping potential, twin of `Cost` in
// src/task/cost.rs (in f32; the CPU computes in f64). COST_KIND: 0 table3, 1 momentum,
// 2 integral, 3 waypoints. The targets are the instance's (its B_TARGET_* slots).

struct CostState {
    h_ft: f32,
    mach: f32,
    hdot_fps: f32,
    mach_dot: f32,
    vt_fps: f32,
    t: f32,
}

fn cost_state(mach_dot: f32, t: f32) -> CostState {
    return CostState(g(B_H_SL_FT), g(B_MACH), g(B_H_DOT), mach_dot, g(B_VT), t);
}

fn cost_distance(h: f32, m: f32, th: f32, tm: f32) -> f32 {
    return COST_G_H * abs((h - th) / COST_H_TOL) + COST_G_M * abs((m - tm) / COST_M_TOL);
}

// The cost after a decision of dt seconds; `integral` is the running integral term.
fn cost_step(s: CostState, dt: f32, integral: ptr<function, f32>) -> f32 {
    let TASK_TARGET_H = g(B_TARGET_H);
    let TASK_TARGET_M = g(B_TARGET_M);
    let h = s.h_ft;
    let m = s.mach;
    if COST_KIND == 1u {
        let tau = COST_LOOKAHEAD;
        return cost_distance(h + tau * s.hdot_fps, m + tau * s.mach_dot, TASK_TARGET_H, TASK_TARGET_M);
    }
    if COST_KIND == 2u {
        let e = (h - TASK_TARGET_H) / COST_H_TOL + (m - TASK_TARGET_M) / COST_M_TOL * COST_G_M / COST_G_H;
        *integral += e * dt;
        return cost_distance(h, m, TASK_TARGET_H, TASK_TARGET_M) + COST_INTEGRAL_GAIN * COST_G_H * abs(*integral);
    }
    if COST_KIND == 3u {
        let f = clamp(s.t / COST_WAYPOINT_S, 0.0, 1.0);
        let th = TASK_START_H + f * (TASK_TARGET_H - TASK_START_H);
        let tm = TASK_START_M + f * (TASK_TARGET_M - TASK_START_M);
        return cost_distance(h, m, th, tm);
    }
    return cost_distance(h, m, TASK_TARGET_H, TASK_TARGET_M);
}

fn potential(s: CostState) -> f32 {
    if COST_SHAPING_W == 0.0 {
        return 0.0;
    }
    let TASK_TARGET_H = g(B_TARGET_H);
    let TASK_TARGET_M = g(B_TARGET_M);
    let gg = 32.174;
    var a = 1000.0;
    if s.mach > 0.0 {
        a = s.vt_fps / s.mach;
    }
    let e = s.h_ft + s.vt_fps * s.vt_fps / (2.0 * gg);
    let e_target = TASK_TARGET_H + (TASK_TARGET_M * a) * (TASK_TARGET_M * a) / (2.0 * gg);
    // Predicted COST_SHAPING_TAU ahead from the altitude and energy rates (ḣ + V a Ṁ / g).
    let e_dot = s.hdot_fps + s.vt_fps * a * s.mach_dot / gg;
    let dh = (s.h_ft + COST_SHAPING_TAU * s.hdot_fps - TASK_TARGET_H) / COST_H_TOL;
    let de = (e + COST_SHAPING_TAU * e_dot - e_target) / COST_H_TOL;
    let dm = (s.mach + COST_SHAPING_TAU * s.mach_dot - TASK_TARGET_M) / COST_M_TOL;
    return -COST_SHAPING_W * (abs(dh) + abs(de) + COST_SHAPING_MACH_W * abs(dm));
}

// The capture bonus of a state: COST_CAPTURE_BONUS inside both capture tolerances.
fn capture_bonus(s: CostState) -> f32 {
    let inside = abs(s.h_ft - g(B_TARGET_H)) < TASK_CAPTURE_H && abs(s.mach - g(B_TARGET_M)) < TASK_CAPTURE_M;
    return select(0.0, COST_CAPTURE_BONUS, inside);
}
