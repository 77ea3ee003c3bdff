// ops_filters.wgsl: the stateful flight-control components (PID, lag, lead-lag, washout,
// second-order filter, actuator, kinematic, sensor, delay line), twin of
// src/fdm/cpu/ops/filters.rs (the functions of the same names).

// rule: 0 rect, 1 trapezoidal, 2 AB2, 3 AB3.
fn op_pid(out: u32, x: u32, kp: u32, ki: u32, kd: u32, trigger: u32, pvdot: u32, rule: u32, standard: bool, integral: u32, x1: u32, x2: u32, dt_mult: f32) {
    var dt = P.fcs_dt * dt_mult;
    if trimming() {
        dt = 0.0;
    }
    let v = g(x);
    let p1 = g(x1);
    let p2 = g(x2);
    var d = 0.0;
    if pvdot != NONE {
        d = g(pvdot);
    } else if dt > 0.0 {
        d = (v - p1) / dt;
    }
    var test = 0.0;
    if trigger != NONE {
        test = g(trigger);
    }
    var integ = g(integral);
    if abs(test) < 1.0e-6 {
        var delta = v;
        if rule == 1u {
            delta = 0.5 * (v + p1);
        } else if rule == 2u {
            delta = 1.5 * v - 0.5 * p1;
        } else if rule == 3u {
            delta = (23.0 * v - 16.0 * p1 + 5.0 * p2) / 12.0;
        }
        integ += g(ki) * dt * delta;
    }
    if test < 0.0 {
        integ = 0.0;
    }
    let kpv = g(kp);
    let kdv = g(kd);
    var y: f32;
    if standard {
        y = kpv * (v + integ + kdv * d);
    } else {
        y = kpv * v + integ + kdv * d;
    }
    put(integral, integ);
    put(x2, select(p1, 0.0, test < 0.0));
    put(x1, v);
    put(out, y);
}

fn op_lag(out: u32, x: u32, c1: u32, x1: u32, y1: u32, started: u32, dt_mult: f32) {
    let dt = P.fcs_dt * dt_mult;
    let v = g(x);
    let c = g(c1);
    var y: f32;
    if trimming() {
        y = v;
    } else if g(started) == 0.0 {
        y = 0.0;
    } else {
        let den = 2.0 + dt * c;
        y = (v + g(x1)) * (dt * c / den) + g(y1) * ((2.0 - dt * c) / den);
    }
    let xin = select(v, 0.0, !trimming() && g(started) == 0.0);
    put(x1, xin);
    put(y1, y);
    put(started, 1.0);
    put(out, y);
}

fn op_lead_lag(out: u32, x: u32, c1s: u32, c2s: u32, c3s: u32, c4s: u32, x1: u32, y1: u32, started: u32, dt_mult: f32) {
    let dt = P.fcs_dt * dt_mult;
    let v = g(x);
    let c1 = g(c1s);
    let c2 = g(c2s);
    let c3 = g(c3s);
    let c4 = g(c4s);
    let first = !trimming() && g(started) == 0.0;
    var y: f32;
    if trimming() {
        if c4 != 0.0 {
            y = c2 / c4 * v;
        } else {
            y = v;
        }
    } else if first {
        y = 0.0;
    } else {
        let den = 2.0 * c3 + dt * c4;
        y = v * ((2.0 * c1 + dt * c2) / den) + g(x1) * ((dt * c2 - 2.0 * c1) / den) + g(y1) * ((2.0 * c3 - dt * c4) / den);
    }
    put(x1, select(v, 0.0, first));
    put(y1, y);
    put(started, 1.0);
    put(out, y);
}

fn op_washout(out: u32, x: u32, c1: u32, x1: u32, y1: u32, started: u32, dt_mult: f32) {
    let dt = P.fcs_dt * dt_mult;
    let v = g(x);
    let c = g(c1);
    let first = !trimming() && g(started) == 0.0;
    var y = 0.0;
    if !(trimming() || first) {
        let den = 2.0 + dt * c;
        y = (v - g(x1)) * (2.0 / den) + g(y1) * ((2.0 - dt * c) / den);
    }
    put(x1, select(v, 0.0, first));
    put(y1, y);
    put(started, 1.0);
    put(out, y);
}

fn op_second_order(out: u32, x: u32, c1s: u32, c2s: u32, c3s: u32, c4s: u32, c5s: u32, c6s: u32, x1: u32, x2: u32, y1: u32, y2: u32, started: u32, dt_mult: f32) {
    let dt = P.fcs_dt * dt_mult;
    let v = g(x);
    let c1 = g(c1s);
    let c2 = g(c2s);
    let c3 = g(c3s);
    let c4 = g(c4s);
    let c5 = g(c5s);
    let c6 = g(c6s);
    let first = !trimming() && g(started) == 0.0;
    var y: f32;
    var xin: f32;
    if trimming() {
        if c6 != 0.0 {
            y = c3 / c6 * v;
        } else {
            y = v;
        }
        xin = v;
    } else if first {
        y = 0.0;
        xin = 0.0;
    } else {
        let dt2 = dt * dt;
        let n0 = 4.0 * c1 + 2.0 * c2 * dt + c3 * dt2;
        let n1 = -8.0 * c1 + 2.0 * c3 * dt2;
        let n2 = 4.0 * c1 - 2.0 * c2 * dt + c3 * dt2;
        let d0 = 4.0 * c4 + 2.0 * c5 * dt + c6 * dt2;
        let d1 = -8.0 * c4 + 2.0 * c6 * dt2;
        let d2 = 4.0 * c4 - 2.0 * c5 * dt + c6 * dt2;
        y = (n0 * v + n1 * g(x1) + n2 * g(x2) - d1 * g(y1) - d2 * g(y2)) / d0;
        xin = v;
    }
    let px1 = g(x1);
    let py1 = g(y1);
    let seed_hist = trimming() || first;
    put(x2, select(px1, xin, seed_hist));
    put(y2, select(py1, y, seed_hist));
    put(x1, xin);
    put(y1, y);
    put(started, 1.0);
    put(out, y);
}

fn op_actuator(out: u32, x: u32, lag: u32, rate_incr: u32, rate_decr: u32, deadband: f32, hysteresis: f32, bias: u32, hard_min: u32, hard_max: u32, fail_zero: u32, fail_hardover: u32, fail_stuck: u32, lag_x1: u32, lag_y1: u32, last: u32, hyst: u32, started: u32, dt_mult: f32) {
    let dt = P.fcs_dt * dt_mult;
    let init = !trimming() && g(started) != 0.0;
    var input = g(x);
    if truth(g(fail_zero)) {
        input = 0.0;
    }
    if truth(g(fail_hardover)) {
        input = select(g(hard_max), g(hard_min), input < 0.0);
    }
    var y = input;
    var st0 = g(lag_x1);
    var st1 = g(lag_y1);
    var st2 = g(last);
    var st3 = g(hyst);
    if truth(g(fail_stuck)) {
        y = st2;
    } else {
        if lag != NONE {
            let c = g(lag);
            if c != 0.0 {
                let li = y;
                if init {
                    let den = 2.0 + dt * c;
                    y = (dt * c / den) * (li + st0) + st1 * ((2.0 - dt * c) / den);
                }
                st0 = li;
                st1 = y;
            }
        }
        let has_ri = rate_incr != NONE;
        let has_rd = rate_decr != NONE;
        var ri = 0.0;
        var rd = 0.0;
        if has_ri {
            ri = g(rate_incr);
        }
        if has_rd {
            rd = g(rate_decr);
        }
        if ((has_ri && ri != 0.0) || (has_rd && rd != 0.0)) && init {
            let delta = y - st2;
            if has_ri && delta > dt * ri {
                y = st2 + ri * dt;
            }
            if has_rd && delta < -dt * rd {
                y = st2 - rd * dt;
            }
        }
        if deadband != 0.0 {
            let h = 0.5 * deadband;
            if y < -h {
                y = y + h;
            } else if y > h {
                y = y - h;
            } else {
                y = 0.0;
            }
        }
        if hysteresis != 0.0 {
            let hin = y;
            if init {
                if hin > st3 {
                    y = max(st3, hin - 0.5 * hysteresis);
                } else if hin < st3 {
                    y = min(st3, hin + 0.5 * hysteresis);
                }
            }
            st3 = y;
        }
        y += g(bias);
    }
    st2 = y;
    put(lag_x1, st0);
    put(lag_y1, st1);
    put(last, st2);
    put(hyst, st3);
    put(started, 1.0);
    put(out, y);
}

// Detents at M[off_p .. off_p + n], segment times at M[off_t ..].
fn kinematic_step(off_p: u32, off_t: u32, n: u32, pos0: f32, goal: f32, dt: f32) -> f32 {
    var pos = pos0;
    var left = dt;
    var guard = 0u;
    while left > 0.0 && abs(goal - pos) > 1.0e-7 * max(abs(goal), 1.0) && guard < 2u * n + 2u {
        guard += 1u;
        var k = 1u;
        loop {
            if k >= n - 1u {
                break;
            }
            var more: bool;
            if goal < pos {
                more = M[off_p + k] < pos;
            } else {
                more = M[off_p + k] <= pos;
            }
            if !more {
                break;
            }
            k += 1u;
        }
        let tk = M[off_t + k];
        if tk <= 0.0 {
            return goal;
        }
        let pk = M[off_p + k];
        let pk1 = M[off_p + k - 1u];
        let rate = (pk - pk1) / tk;
        let seg_target = clamp(goal, pk1, pk);
        let need = abs((seg_target - pos) / rate);
        if left < need {
            if pos < goal {
                pos += left * rate;
            } else {
                pos -= left * rate;
            }
            return pos;
        }
        pos = seg_target;
        left -= need;
        if seg_target == goal {
            return goal;
        }
    }
    return pos;
}

fn op_kinematic(out: u32, x: u32, off_p: u32, off_t: u32, n: u32, noscale: bool, dt_mult: f32) {
    let dt = P.fcs_dt * dt_mult;
    let lo = M[off_p];
    let hi = M[off_p + n - 1u];
    var goal = g(x);
    if !noscale {
        goal *= hi;
    }
    goal = clamp(goal, lo, hi);
    let cur = g(out);
    if trimming() {
        put(out, goal);
    } else {
        put(out, kinematic_step(off_p, off_t, n, cur, goal, dt));
    }
}

// noise: 0 none, else bit 0 gaussian, bit 1 percent (noise_on separately).
fn op_sensor(out: u32, x: u32, has_lag: bool, lag: f32, has_noise: bool, variation: f32, percent: bool, is_gauss: bool, drift_rate: f32, bias: f32, gain: f32, lag_x1: u32, lag_y1: u32, drift: u32, started: u32, stream: u32, dt_mult: f32) {
    let dt = P.fcs_dt * dt_mult;
    let init = !trimming() && g(started) != 0.0;
    var y = g(x);
    if has_lag {
        let c = lag;
        let li = y;
        if init {
            let den = 2.0 + dt * c;
            y = (dt * c / den) * (li + g(lag_x1)) + g(lag_y1) * ((2.0 - dt * c) / den);
        }
        put(lag_x1, li);
        put(lag_y1, y);
    }
    if has_noise {
        let cn = lane_counters();
        var r: f32;
        if is_gauss {
            r = rng_gaussian(P.seed, cn.x, cn.y, stream);
        } else {
            r = 2.0 * rng_uniform(P.seed, cn.x, cn.y, stream) - 1.0;
        }
        if percent {
            y *= 1.0 + variation * r;
        } else {
            y += variation * r;
        }
    }
    if drift_rate != 0.0 {
        let d = g(drift) + drift_rate * dt;
        put(drift, d);
        y += d;
    }
    y = y * gain + bias;
    put(started, 1.0);
    put(out, y);
}

fn op_delay(out: u32, a: u32, buffer: u32, len: u32, cursor: u32) {
    let v = g(a);
    if trimming() {
        for (var k = 0u; k < len; k++) {
            put(buffer + k, v);
        }
        put(out, v);
        return;
    }
    let c = min(u32(g(cursor)), len - 1u);
    put(buffer + c, v);
    let next = (c + 1u) % len;
    put(cursor, f32(next));
    put(out, g(buffer + next));
}
