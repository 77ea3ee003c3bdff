//! The stateful flight-control components over all lanes of a chunk: PID/integrator, lag,
//! lead-lag, washout, second-order filter, actuator, kinematic (`kinematic_step`), sensor
//! and delay line; twin of shaders/ops_filters.wgsl (the functions of the same names).
//! While trimming (`OpCtx::trim`) filters and actuators are at steady state, kinematics
//! jump, integrators hold and a delay line fills with its input.

use super::columns::{at, truth};
use super::context::{lane_counters, OpCtx};
use crate::fdm::ir::{Actuator, Delay, IntegrationRule, Kinematic, Lag, LeadLag, Pid, SecondOrder, Sensor, Slot, Washout};
use crate::rng;

/// [`crate::fdm::ir::Op::Pid`].
pub(super) fn op_pid(p: &Pid, x: &mut [f32], w: usize, ctx: &OpCtx) {
    let dt = if ctx.trim { 0.0 } else { ctx.dt * p.dt_mult };
    for i in 0..w {
        let g = |s: Slot| x[at(s, w) + i];
        let v = g(p.x);
        let (p1, p2) = (g(p.x1), g(p.x2));
        let d = match p.pvdot {
            Some(s) => g(s),
            None if dt > 0.0 => (v - p1) / dt,
            None => 0.0,
        };
        let test = p.trigger.map_or(0.0, g);
        let mut integ = g(p.integral);
        if test.abs() < 1.0e-6 {
            let delta = match p.rule {
                IntegrationRule::Rect => v,
                IntegrationRule::Trapezoidal => 0.5 * (v + p1),
                IntegrationRule::AdamsBashforth2 => 1.5 * v - 0.5 * p1,
                IntegrationRule::AdamsBashforth3 => (23.0 * v - 16.0 * p1 + 5.0 * p2) / 12.0,
            };
            integ += g(p.ki) * dt * delta;
        }
        if test < 0.0 {
            integ = 0.0;
        }
        let (kpv, kdv) = (g(p.kp), g(p.kd));
        let y = if p.standard { kpv * (v + integ + kdv * d) } else { kpv * v + integ + kdv * d };
        x[at(p.integral, w) + i] = integ;
        x[at(p.x2, w) + i] = if test < 0.0 { 0.0 } else { p1 };
        x[at(p.x1, w) + i] = v;
        x[at(p.out, w) + i] = y;
    }
}

/// [`crate::fdm::ir::Op::Lag`].
pub(super) fn op_lag(p: &Lag, x: &mut [f32], w: usize, ctx: &OpCtx) {
    let dt = ctx.dt * p.dt_mult;
    for i in 0..w {
        let g = |s: Slot| x[at(s, w) + i];
        let (v, c) = (g(p.x), g(p.c1));
        let y = if ctx.trim {
            v
        } else if g(p.started) == 0.0 {
            0.0
        } else {
            let den = 2.0 + dt * c;
            (v + g(p.x1)) * (dt * c / den) + g(p.y1) * ((2.0 - dt * c) / den)
        };
        let xin = if !ctx.trim && g(p.started) == 0.0 { 0.0 } else { v };
        x[at(p.x1, w) + i] = xin;
        x[at(p.y1, w) + i] = y;
        x[at(p.started, w) + i] = 1.0;
        x[at(p.out, w) + i] = y;
    }
}

/// [`crate::fdm::ir::Op::LeadLag`].
pub(super) fn op_lead_lag(p: &LeadLag, x: &mut [f32], w: usize, ctx: &OpCtx) {
    let dt = ctx.dt * p.dt_mult;
    for i in 0..w {
        let g = |s: Slot| x[at(s, w) + i];
        let v = g(p.x);
        let [c1, c2, c3, c4] = p.c.map(g);
        let first = !ctx.trim && g(p.started) == 0.0;
        let y = if ctx.trim {
            if c4 != 0.0 {
                c2 / c4 * v
            } else {
                v
            }
        } else if first {
            0.0
        } else {
            let den = 2.0 * c3 + dt * c4;
            v * ((2.0 * c1 + dt * c2) / den) + g(p.x1) * ((dt * c2 - 2.0 * c1) / den) + g(p.y1) * ((2.0 * c3 - dt * c4) / den)
        };
        x[at(p.x1, w) + i] = if first { 0.0 } else { v };
        x[at(p.y1, w) + i] = y;
        x[at(p.started, w) + i] = 1.0;
        x[at(p.out, w) + i] = y;
    }
}

/// [`crate::fdm::ir::Op::Washout`].
pub(super) fn op_washout(p: &Washout, x: &mut [f32], w: usize, ctx: &OpCtx) {
    let dt = ctx.dt * p.dt_mult;
    for i in 0..w {
        let g = |s: Slot| x[at(s, w) + i];
        let (v, c) = (g(p.x), g(p.c1));
        let first = !ctx.trim && g(p.started) == 0.0;
        let y = if ctx.trim || first {
            0.0
        } else {
            let den = 2.0 + dt * c;
            (v - g(p.x1)) * (2.0 / den) + g(p.y1) * ((2.0 - dt * c) / den)
        };
        x[at(p.x1, w) + i] = if first { 0.0 } else { v };
        x[at(p.y1, w) + i] = y;
        x[at(p.started, w) + i] = 1.0;
        x[at(p.out, w) + i] = y;
    }
}

/// [`crate::fdm::ir::Op::SecondOrder`].
pub(super) fn op_second_order(p: &SecondOrder, x: &mut [f32], w: usize, ctx: &OpCtx) {
    let dt = ctx.dt * p.dt_mult;
    for i in 0..w {
        let g = |s: Slot| x[at(s, w) + i];
        let v = g(p.x);
        let [c1, c2, c3, c4, c5, c6] = p.c.map(g);
        let first = !ctx.trim && g(p.started) == 0.0;
        let (y, xin) = if ctx.trim {
            (if c6 != 0.0 { c3 / c6 * v } else { v }, v)
        } else if first {
            (0.0, 0.0)
        } else {
            let dt2 = dt * dt;
            let n0 = 4.0 * c1 + 2.0 * c2 * dt + c3 * dt2;
            let n1 = -8.0 * c1 + 2.0 * c3 * dt2;
            let n2 = 4.0 * c1 - 2.0 * c2 * dt + c3 * dt2;
            let d0 = 4.0 * c4 + 2.0 * c5 * dt + c6 * dt2;
            let d1 = -8.0 * c4 + 2.0 * c6 * dt2;
            let d2 = 4.0 * c4 - 2.0 * c5 * dt + c6 * dt2;
            ((n0 * v + n1 * g(p.x1) + n2 * g(p.x2) - d1 * g(p.y1) - d2 * g(p.y2)) / d0, v)
        };
        let (px1, py1) = (g(p.x1), g(p.y1));
        let seed_hist = ctx.trim || first;
        x[at(p.x2, w) + i] = if seed_hist { xin } else { px1 };
        x[at(p.y2, w) + i] = if seed_hist { y } else { py1 };
        x[at(p.x1, w) + i] = xin;
        x[at(p.y1, w) + i] = y;
        x[at(p.started, w) + i] = 1.0;
        x[at(p.out, w) + i] = y;
    }
}

/// [`crate::fdm::ir::Op::Actuator`].
pub(super) fn op_actuator(p: &Actuator, x: &mut [f32], w: usize, ctx: &OpCtx) {
    let dt = ctx.dt * p.dt_mult;
    for i in 0..w {
        let g = |s: Slot| x[at(s, w) + i];
        let init = !ctx.trim && g(p.started) != 0.0;
        let mut input = g(p.x);
        if truth(g(p.fail_zero)) {
            input = 0.0;
        }
        if truth(g(p.fail_hardover)) {
            input = if input < 0.0 { g(p.hard_min) } else { g(p.hard_max) };
        }
        let mut y = input;
        let mut st = [g(p.lag_x1), g(p.lag_y1), g(p.last), g(p.hyst)];
        if truth(g(p.fail_stuck)) {
            y = st[2];
        } else {
            if let Some(l) = p.lag {
                let c = g(l);
                if c != 0.0 {
                    let li = y;
                    if init {
                        let den = 2.0 + dt * c;
                        y = (dt * c / den) * (li + st[0]) + st[1] * ((2.0 - dt * c) / den);
                    }
                    st[0] = li;
                    st[1] = y;
                }
            }
            let (ri, rd) = (p.rate_incr.map(g), p.rate_decr.map(g));
            if (ri.is_some_and(|r| r != 0.0) || rd.is_some_and(|r| r != 0.0)) && init {
                let delta = y - st[2];
                if let Some(r) = ri {
                    if delta > dt * r {
                        y = st[2] + r * dt;
                    }
                }
                if let Some(r) = rd {
                    if delta < -dt * r {
                        y = st[2] - r * dt;
                    }
                }
            }
            if p.deadband != 0.0 {
                let h = 0.5 * p.deadband;
                y = if y < -h {
                    y + h
                } else if y > h {
                    y - h
                } else {
                    0.0
                };
            }
            if p.hysteresis != 0.0 {
                let hin = y;
                if init {
                    if hin > st[3] {
                        y = st[3].max(hin - 0.5 * p.hysteresis);
                    } else if hin < st[3] {
                        y = st[3].min(hin + 0.5 * p.hysteresis);
                    }
                }
                st[3] = y;
            }
            y += g(p.bias);
        }
        st[2] = y;
        x[at(p.lag_x1, w) + i] = st[0];
        x[at(p.lag_y1, w) + i] = st[1];
        x[at(p.last, w) + i] = st[2];
        x[at(p.hyst, w) + i] = st[3];
        x[at(p.started, w) + i] = 1.0;
        x[at(p.out, w) + i] = y;
    }
}

/// Moves a kinematic output from `pos` toward `target` through detents for `dt` seconds.
pub fn kinematic_step(positions: &[f32], times: &[f32], mut pos: f32, target: f32, dt: f32) -> f32 {
    let mut left = dt;
    let n = positions.len();
    let mut guard = 0;
    while left > 0.0 && (target - pos).abs() > 1.0e-7 * target.abs().max(1.0) && guard < 2 * n + 2 {
        guard += 1;
        // The segment [positions[k-1], positions[k]] the motion starts in.
        let mut k = 1;
        while k < n - 1 && (if target < pos { positions[k] < pos } else { positions[k] <= pos }) {
            k += 1;
        }
        if times[k] <= 0.0 {
            return target;
        }
        let rate = (positions[k] - positions[k - 1]) / times[k];
        let seg_target = target.clamp(positions[k - 1], positions[k]);
        let need = ((seg_target - pos) / rate).abs();
        if left < need {
            pos += if pos < target { left * rate } else { -left * rate };
            return pos;
        }
        pos = seg_target;
        left -= need;
        if seg_target == target {
            return target;
        }
    }
    pos
}

/// [`crate::fdm::ir::Op::Kinematic`].
pub(super) fn op_kinematic(p: &Kinematic, x: &mut [f32], w: usize, ctx: &OpCtx) {
    let dt = ctx.dt * p.dt_mult;
    let (lo, hi) = (p.positions[0], p.positions[p.positions.len() - 1]);
    for i in 0..w {
        let mut target = x[at(p.x, w) + i];
        if !p.noscale {
            target *= hi;
        }
        target = target.clamp(lo, hi);
        let cur = x[at(p.out, w) + i];
        let y = if ctx.trim { target } else { kinematic_step(&p.positions, &p.times, cur, target, dt) };
        x[at(p.out, w) + i] = y;
    }
}

/// [`crate::fdm::ir::Op::Sensor`].
pub(super) fn op_sensor(p: &Sensor, x: &mut [f32], w: usize, ctx: &OpCtx) {
    let dt = ctx.dt * p.dt_mult;
    for i in 0..w {
        let g = |s: Slot| x[at(s, w) + i];
        let init = !ctx.trim && g(p.started) != 0.0;
        let mut y = g(p.x);
        if let Some(c) = p.lag {
            let li = y;
            if init {
                let den = 2.0 + dt * c;
                y = (dt * c / den) * (li + g(p.lag_x1)) + g(p.lag_y1) * ((2.0 - dt * c) / den);
            }
            x[at(p.lag_x1, w) + i] = li;
            x[at(p.lag_y1, w) + i] = y;
        }
        if let Some(n) = p.noise {
            let (inst, frame) = lane_counters(x, w, i);
            let r = if n.gaussian {
                rng::gaussian(ctx.seed, inst, frame, p.stream)
            } else {
                2.0 * rng::uniform(ctx.seed, inst, frame, p.stream) - 1.0
            };
            if n.percent {
                y *= 1.0 + n.variation * r;
            } else {
                y += n.variation * r;
            }
        }
        if p.drift_rate != 0.0 {
            let d = x[at(p.drift, w) + i] + p.drift_rate * dt;
            x[at(p.drift, w) + i] = d;
            y += d;
        }
        y = y * p.gain + p.bias;
        x[at(p.started, w) + i] = 1.0;
        x[at(p.out, w) + i] = y;
    }
}

/// [`crate::fdm::ir::Op::Delay`].
pub(super) fn op_delay(p: &Delay, x: &mut [f32], w: usize, ctx: &OpCtx) {
    let len = p.len as usize;
    for i in 0..w {
        let v = x[at(p.a, w) + i];
        if ctx.trim {
            for k in 0..len {
                x[at(p.buffer + k as u32, w) + i] = v;
            }
            x[at(p.out, w) + i] = v;
            continue;
        }
        let c = (x[at(p.cursor, w) + i] as usize).min(len - 1);
        x[at(p.buffer + c as u32, w) + i] = v;
        let next = (c + 1) % len;
        x[at(p.cursor, w) + i] = next as f32;
        x[at(p.out, w) + i] = x[at(p.buffer + next as u32, w) + i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinematic_crosses_detents() {
        // 0 → 1 in 2 s, 1 → 3 in 1 s: from 0.5, 1.5 s reaches 1 (1 s) then 2 (0.5 s).
        let p = [0.0, 1.0, 3.0];
        let t = [0.0, 2.0, 1.0];
        let y = kinematic_step(&p, &t, 0.5, 3.0, 1.5);
        assert!((y - 2.0).abs() < 1e-6, "{y}");
        // Zero time means instant.
        assert_eq!(kinematic_step(&[0.0, 1.0], &[0.0, 0.0], 0.0, 1.0, 0.01), 1.0);
        // Down from 3 to 0 over 0.5 s: segment 2 rate is 2/s → 2.0.
        let y = kinematic_step(&p, &t, 3.0, 0.0, 0.5);
        assert!((y - 2.0).abs() < 1e-6, "{y}");
    }
}
