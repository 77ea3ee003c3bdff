// rollout.wgsl: one JSBSim frame (twin of `run_frame` in src/fdm/cpu/mod.rs), and the entry
// points: `frames_main` (fly N frames, recording slots), `ops_main` (the FCS ops alone, for
// parity tests), `reset_main` (every instance to its start, in X), `compact_main` and
// `compact_args_main` (the live instances listed and counted) and `rollout_main` (decisions
// k0..k1 of a trial: observe, Q-network, ε-greedy, controls, 12 frames, cost, termination,
// one history row each; twin of `fly` in src/train/trainer.rs). One invocation per instance.

fn run_frame(dt: f32) {
    if dt > 0.0 {
        propagate(dt);
    }
    derived();
    orbital_elements();
    atmosphere_lane(dt);
    winds(dt);
    cosine_gust(dt);
    throttle_copy();
    fcs_ops();
    mass_balance();
    auxiliary();
    propulsion_ops();
    propulsion(dt, dt == 0.0);
    lift_coefficient();
    aero_ops();
    aerodynamics();
    external_forces();
    buoyant_forces_first(dt);
    ballonet_ops();
    buoyant_forces_finish(dt);
    accelerations();
    let bad = !(is_finite(g(B_VN_DOT)) && is_finite(g(B_VD_DOT)) && is_finite(g(B_QIDOT)) && is_finite(g(B_H_SL_FT)));
    if bad {
        put(B_DIVERGED, 1.0);
    }
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn frames_main(@builtin(global_invocation_id) gid: vec3<u32>) {
    lane = gid.x;
    if lane >= P.n {
        return;
    }
    state_load();
    for (var f = 1u; f <= P.frames; f++) {
        run_frame(P.dt);
        let k = P.k0 + f;
        if P.n_rec > 0u && k % P.rec_every == 0u {
            record_row(k / P.rec_every - 1u);
        }
    }
    state_store();
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn ops_main(@builtin(global_invocation_id) gid: vec3<u32>) {
    lane = gid.x;
    if lane >= P.n {
        return;
    }
    state_load();
    fcs_ops();
    state_store();
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn reset_main(@builtin(global_invocation_id) gid: vec3<u32>) {
    lane = gid.x;
    if lane >= P.n {
        return;
    }
    var rs = ROLL[lane];
    let base = rs.start * P.n_slots;
    for (var s = 0u; s < P.n_slots; s++) {
        if s != B_INSTANCE {
            X[s * P.n + lane] = STARTS[base + s];
        }
    }
    rs.ended = 0u;
    rs.steps = 0u;
    rs.hold_left = 0u;
    rs.hold_action = 0u;
    rs.prev_mach = STARTS[base + B_MACH];
    rs.mach_dot = 0.0;
    rs.integral = 0.0;
    ROLL[lane] = rs;
}

fn write_final(a: AgentParams) {
    var raw: array<f32, 16>;
    var xs: array<f32, 16>;
    var hid: array<f32, HMAX>;
    var q: array<f32, N_ACTIONS>;
    observe(&raw, &xs);
    forward(a, &xs, &hid, &q);
    let base = P.final_base + lane * (16u + N_ACTIONS);
    for (var i = 0u; i < 16u; i++) {
        HIST[base + i] = xs[i];
    }
    for (var k = 0u; k < N_ACTIONS; k++) {
        HIST[base + 16u + k] = q[k];
    }
}

// Live-lane compaction between rollout dispatches: every instance still flying appends its
// number to LIVE (the order does not matter: an instance computes the same wherever it runs),
// then one invocation sizes the next dispatch, so ended instances leave the warps.
// A workgroup counts its live instances first and takes one block of LIVE with a single
// global atomic (workgroup memory starts at zero in every dispatch).
var<workgroup> wg_live: atomic<u32>;
var<workgroup> wg_base: u32;

@compute @workgroup_size(WORKGROUP_SIZE)
fn compact_main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(local_invocation_index) li: u32) {
    let i = gid.x;
    var live = false;
    if i < P.n {
        live = ROLL[i].ended == 0u;
    }
    var at = 0u;
    if live {
        at = atomicAdd(&wg_live, 1u);
    }
    workgroupBarrier();
    if li == 0u {
        wg_base = atomicAdd(&LIVE[0], atomicLoad(&wg_live));
    }
    workgroupBarrier();
    if live {
        atomicStore(&LIVE[1u + wg_base + at], i);
    }
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn compact_args_main(@builtin(global_invocation_id) gid: vec3<u32>) {
    if gid.x != 0u {
        return;
    }
    let live = atomicLoad(&LIVE[0]);
    ARGS[0] = (live + WORKGROUP_SIZE - 1u) / WORKGROUP_SIZE;
    ARGS[1] = 1u;
    ARGS[2] = 1u;
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn rollout_main(@builtin(global_invocation_id) gid: vec3<u32>) {
    // Invocation k flies the k-th live instance (compact_main).
    if gid.x >= atomicLoad(&LIVE[0]) {
        return;
    }
    lane = atomicLoad(&LIVE[1u + gid.x]);
    var rs = ROLL[lane];
    let a = AG[rs.agent];
    var epsilon = a.epsilon;
    var hold = a.explore_hold;
    if P.eval != 0u {
        epsilon = a.eval_epsilon;
        hold = 1u;
    }
    let ddt = P.decision_dt;
    state_load();
    for (var k = P.k0; k < P.k1; k++) {
        let rec = ((k - P.chunk_k0) * P.n + lane) * P.hist_stride + P.hist_base;
        if rs.ended != 0u {
            HIST[rec + H_VALID] = 0.0;
            continue;
        }
        var raw: array<f32, 16>;
        var xs: array<f32, 16>;
        var hid: array<f32, HMAX>;
        var q: array<f32, N_ACTIONS>;
        observe(&raw, &xs);
        forward(a, &xs, &hid, &q);
        var act: u32;
        var explored: bool;
        if rs.hold_left > 0u {
            rs.hold_left -= 1u;
            act = rs.hold_action;
            explored = true;
        } else {
            let r = epsilon_greedy(&q, epsilon, a.seed, a.index, P.trial, k);
            act = r.x;
            explored = r.y != 0u;
            if explored && hold > 1u {
                rs.hold_left = hold - 1u;
                rs.hold_action = act;
            }
        }
        let phi0 = potential(cost_state(rs.mach_dot, f32(k) * ddt));
        apply_action(act);
        for (var i = 0u; i < 16u; i++) {
            HIST[rec + H_X + i] = xs[i];
            HIST[rec + H_RAW + i] = raw[i];
        }
        for (var i = 0u; i < N_ACTIONS; i++) {
            HIST[rec + H_Q + i] = q[i];
        }
        for (var i = 0u; i < H_HIDDEN_N; i++) {
            HIST[rec + H_HIDDEN + i] = hid[i];
        }
        HIST[rec + H_ACTION] = f32(act);
        HIST[rec + H_EXPLORED] = flag(explored);
        for (var f = 0u; f < P.frames; f++) {
            run_frame(P.dt);
        }
        let m = g(B_MACH);
        rs.mach_dot = (m - rs.prev_mach) / ddt;
        rs.prev_mach = m;
        let after = cost_state(rs.mach_dot, f32(k + 1u) * ddt);
        var integral = rs.integral;
        let c = cost_step(after, ddt, &integral);
        rs.integral = integral;
        let phi1 = potential(after);
        HIST[rec + H_COST] = select(0.0, c, is_finite(c));
        HIST[rec + H_SHAPING] = P.gamma * phi1 - phi0 + capture_bonus(after);
        HIST[rec + H_H] = after.h_ft;
        HIST[rec + H_MACH] = after.mach;
        HIST[rec + H_VALID] = 1.0;
        rs.steps += 1u;
        var end = envelope_check();
        if end == 0u && k + 1u == P.steps_total {
            end = END_TIME_LIMIT;
        }
        if end != 0u {
            rs.ended = end;
            write_final(a);
        }
    }
    state_store();
    ROLL[lane] = rs;
}
