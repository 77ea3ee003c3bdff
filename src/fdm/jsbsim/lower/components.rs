//! Flight-control components: parameters (numbers or property reads), switch tests,
//! `<clipto>` and `<delay>`, each component kind as its ops, and the linked surface
//! properties kept in step after a write.

use super::super::fcs::{Clip, Cmp, Component, DelaySpec, Kind, Measured, Param, Test};
use super::builder::{Builder, Phase, Val};
use super::DEFAULT_DT;
use crate::fdm::ir::{
    Actuator, AeroScale, BinFn, Delay, Kinematic, Lag, LeadLag, Measure, MeasuredVector, Op, Pid, Quantize, SecondOrder, Sensor,
    SensorNoise, Slot, Washout, Waypoint, MAG_FIELD,
};
use crate::fdm::props;

impl Builder {
    pub(super) fn param(&mut self, p: &Param, phase: Phase) -> Val {
        match p {
            Param::Const(v) => Val::K(*v),
            Param::Prop(r) => self.read(r, phase),
        }
    }

    pub(super) fn param_slot(&mut self, p: &Param, phase: Phase) -> Slot {
        let v = self.param(p, phase);
        self.slot_of(v)
    }

    fn test(&mut self, t: &Test) -> Val {
        match t {
            Test::Cond { a, cmp, b: rhs } => {
                let av = self.read(a, Phase::Fcs);
                let bv = self.param(rhs, Phase::Fcs);
                let f = match cmp {
                    Cmp::Eq => BinFn::Eq,
                    Cmp::Ne => BinFn::Ne,
                    Cmp::Lt => BinFn::Lt,
                    Cmp::Le => BinFn::Le,
                    Cmp::Gt => BinFn::Gt,
                    Cmp::Ge => BinFn::Ge,
                };
                self.bin(f, av, bv)
            }
            Test::Group { or, items } => {
                let vals: Vec<Val> = items.iter().map(|i| self.test(i)).collect();
                self.chain(if *or { BinFn::Or } else { BinFn::And }, vals)
            }
        }
    }

    fn clip(&mut self, out: Slot, clip: &Option<Clip>) {
        if let Some(c) = clip {
            let min = self.param_slot(&c.min, Phase::Fcs);
            let max = self.param_slot(&c.max, Phase::Fcs);
            self.ops.push(if c.cyclic { Op::ClipCyclic { out, a: out, min, max } } else { Op::Clip { out, a: out, min, max } });
        }
    }

    fn delay(&mut self, out: Slot, delay: &Option<DelaySpec>, dt_mult: f32) {
        let Some(d) = delay else { return };
        let frames = if d.seconds { (d.value / (DEFAULT_DT * dt_mult as f64)).floor() } else { d.value.floor() };
        if frames < 1.0 {
            return;
        }
        let len = frames as u32;
        let buffer = self.slots.len() as Slot;
        for _ in 0..len {
            self.internal("delay", 0.0);
        }
        let cursor = self.internal("delay-cursor", 0.0);
        self.ops.push(Op::Delay(Delay { out, a: out, buffer, len, cursor }));
    }

    /// Emits a component's ops. `dt_mult` is its channel's rate.
    pub(super) fn component(&mut self, comp: &Component, dt_mult: f32) {
        let ph = Phase::Fcs;
        let out = self.by_name[&comp.name];
        let mut clip_done = false;
        match &comp.kind {
            Kind::Summer { inputs, bias } => {
                let mut vals: Vec<Val> = inputs.iter().map(|p| self.param(p, ph)).collect();
                if *bias != 0.0 || vals.is_empty() {
                    vals.push(Val::K(*bias));
                }
                let v = self.chain(BinFn::Add, vals);
                self.assign(out, v);
            }
            Kind::PureGain { input, gain } => {
                let x = self.param(input, ph);
                let g = self.param(gain, ph);
                let v = self.bin(BinFn::Mul, g, x);
                self.assign(out, v);
            }
            Kind::ScheduledGain { input, gain, table } => {
                let x = self.param(input, ph);
                let g = self.param(gain, ph);
                let t = self.table(table, ph);
                let gt = self.bin(BinFn::Mul, g, t);
                let v = self.bin(BinFn::Mul, gt, x);
                self.assign(out, v);
            }
            Kind::AeroScale { input, gain, domain, range, zero_centered } => {
                let x = self.param_slot(input, ph);
                let gain = self.param_slot(gain, ph);
                let f = |a: [f64; 2]| [a[0] as f32, a[1] as f32];
                self.ops.push(Op::AeroScale(AeroScale {
                    out,
                    x,
                    domain: f(*domain),
                    range: f(*range),
                    zero_centered: *zero_centered,
                    gain,
                }));
            }
            Kind::Switch { default, tests } => {
                let mut y = match default {
                    Some(p) => self.param(p, ph),
                    None => Val::K(0.0),
                };
                let conds: Vec<(Val, Val)> = tests.iter().map(|(t, v)| (self.test(t), self.param(v, ph))).collect();
                for (c, v) in conds.into_iter().rev() {
                    y = match c {
                        Val::K(k) => {
                            if k != 0.0 {
                                v
                            } else {
                                y
                            }
                        }
                        Val::S(cs) => {
                            let (a, bb) = (self.slot_of(v), self.slot_of(y));
                            let t = self.temp();
                            self.ops.push(Op::Select { out: t, cond: cs, a, b: bb });
                            Val::S(t)
                        }
                    };
                }
                self.assign(out, y);
                self.delay(out, &comp.delay, dt_mult);
            }
            Kind::Kinematic { input, positions, times, noscale } => {
                let x = self.param_slot(input, ph);
                let from = comp.outputs.first().map(|o| self.by_name[o]).unwrap_or(out);
                if from != out {
                    self.ops.push(Op::Copy { out, a: from });
                }
                self.ops.push(Op::Kinematic(Kinematic {
                    out,
                    x,
                    positions: positions.iter().map(|v| *v as f32).collect(),
                    times: times.iter().map(|v| *v as f32).collect(),
                    noscale: *noscale,
                    dt_mult,
                }));
            }
            Kind::Pid { input, kp, ki, kd, trigger, pvdot, rule, standard } => {
                let x = self.param_slot(input, ph);
                let kp = self.param_slot(kp, ph);
                let ki = self.param_slot(ki, ph);
                let kd = self.param_slot(kd, ph);
                let trigger = trigger.as_ref().map(|t| self.param_slot(t, ph));
                let pvdot = pvdot.as_ref().map(|t| self.param_slot(t, ph));
                let integral = self.define(&format!("{}/initial-integrator-value", comp.name), 0.0);
                let x1 = self.internal("pid-x1", 0.0);
                let x2 = self.internal("pid-x2", 0.0);
                self.ops.push(Op::Pid(Pid {
                    out,
                    x,
                    kp,
                    ki,
                    kd,
                    trigger,
                    pvdot,
                    rule: *rule,
                    standard: *standard,
                    integral,
                    x1,
                    x2,
                    dt_mult,
                }));
            }
            Kind::Lag { input, c1 } => {
                let x = self.param_slot(input, ph);
                let c1 = self.param_slot(c1, ph);
                let (x1, y1, started) = (self.internal("x1", 0.0), self.internal("y1", 0.0), self.internal("started", 0.0));
                self.ops.push(Op::Lag(Lag { out, x, c1, x1, y1, started, dt_mult }));
            }
            Kind::LeadLag { input, c } => {
                let x = self.param_slot(input, ph);
                let c = [0, 1, 2, 3].map(|i| self.param_slot(&c[i], ph));
                let (x1, y1, started) = (self.internal("x1", 0.0), self.internal("y1", 0.0), self.internal("started", 0.0));
                self.ops.push(Op::LeadLag(LeadLag { out, x, c, x1, y1, started, dt_mult }));
            }
            Kind::Washout { input, c1 } => {
                let x = self.param_slot(input, ph);
                let c1 = self.param_slot(c1, ph);
                let (x1, y1, started) = (self.internal("x1", 0.0), self.internal("y1", 0.0), self.internal("started", 0.0));
                self.ops.push(Op::Washout(Washout { out, x, c1, x1, y1, started, dt_mult }));
            }
            Kind::SecondOrder { input, c } => {
                let x = self.param_slot(input, ph);
                let c = [0, 1, 2, 3, 4, 5].map(|i| self.param_slot(&c[i], ph));
                let (x1, x2) = (self.internal("x1", 0.0), self.internal("x2", 0.0));
                let (y1, y2, started) = (self.internal("y1", 0.0), self.internal("y2", 0.0), self.internal("started", 0.0));
                self.ops.push(Op::SecondOrder(SecondOrder { out, x, c, x1, x2, y1, y2, started, dt_mult }));
            }
            Kind::Actuator { input, lag, rate_incr, rate_decr, deadband, hysteresis, bias } => {
                let x = self.param_slot(input, ph);
                let lag = lag.as_ref().map(|p| self.param_slot(p, ph));
                let rate_incr = rate_incr.as_ref().map(|p| self.param_slot(p, ph));
                let rate_decr = rate_decr.as_ref().map(|p| self.param_slot(p, ph));
                let bias = self.konst(*bias);
                let fail_zero = self.define(&format!("{}/malfunction/fail_zero", comp.name), 0.0);
                let fail_hardover = self.define(&format!("{}/malfunction/fail_hardover", comp.name), 0.0);
                let fail_stuck = self.define(&format!("{}/malfunction/fail_stuck", comp.name), 0.0);
                let saturated = self.define(&format!("{}/saturated", comp.name), 0.0);
                let (lag_x1, lag_y1) = (self.internal("lag-x1", 0.0), self.internal("lag-y1", 0.0));
                let (last, hyst, started) = (self.internal("last", 0.0), self.internal("hyst", 0.0), self.internal("started", 0.0));
                // Hard-over goes to the clip limits.
                let (cmin, cmax) = match &comp.clip {
                    Some(c) => (self.param_slot(&c.min, ph), self.param_slot(&c.max, ph)),
                    None => (self.konst(-1.0), self.konst(1.0)),
                };
                self.ops.push(Op::Actuator(Actuator {
                    out,
                    x,
                    lag,
                    rate_incr,
                    rate_decr,
                    deadband: *deadband as f32,
                    hysteresis: *hysteresis as f32,
                    bias,
                    hard_min: cmin,
                    hard_max: cmax,
                    fail_zero,
                    fail_hardover,
                    fail_stuck,
                    lag_x1,
                    lag_y1,
                    last,
                    hyst,
                    started,
                    dt_mult,
                }));
                self.delay(out, &comp.delay, dt_mult);
                self.clip(out, &comp.clip);
                if comp.clip.is_some() {
                    self.ops.push(Op::Saturated { out: saturated, a: out, min: cmin, max: cmax });
                }
                clip_done = true;
            }
            Kind::FcsFunction { input, function } => {
                let v = self.expr(&function.expr, ph);
                let v = match input {
                    Some(p) => {
                        let x = self.param(p, ph);
                        self.bin(BinFn::Mul, v, x)
                    }
                    None => v,
                };
                self.assign(out, v);
            }
            Kind::Deadband { input, width, gain } => {
                let x = self.param_slot(input, ph);
                let width = self.param_slot(width, ph);
                self.ops.push(Op::Deadband { out, x, width, gain: *gain as f32 });
            }
            Kind::Waypoint { heading, target, source, input_scale, scale } => {
                let rad = |bld: &mut Self, p: &Param, k: f64| -> Slot {
                    let v = bld.param(p, ph);
                    let v = bld.bin(BinFn::Mul, v, Val::K(k));
                    bld.slot_of(v)
                };
                let lat2 = rad(self, &target[0], input_scale[0]);
                let lon2 = rad(self, &target[1], input_scale[1]);
                let lat1 = rad(self, &source[0], input_scale[2]);
                let lon1 = rad(self, &source[1], input_scale[3]);
                let scale = *scale as f32;
                self.ops.push(if *heading {
                    Op::WaypointHeading(Waypoint { out, lat1, lon1, lat2, lon2, scale })
                } else {
                    Op::WaypointDistance(Waypoint { out, lat1, lon1, lat2, lon2, scale })
                });
            }
            Kind::Angle { source, target, input_scale, scale } => {
                let s0 = self.param(source, ph);
                let s0 = self.bin(BinFn::Mul, s0, Val::K(input_scale[0]));
                let t0 = self.param(target, ph);
                let t0 = self.bin(BinFn::Mul, t0, Val::K(input_scale[1]));
                let (source, target) = (self.slot_of(s0), self.slot_of(t0));
                self.ops.push(Op::AngleBetween { out, source, target, scale: *scale as f32 });
            }
            Kind::Sensor { measured, lag, noise, drift_rate, bias, gain, quantize } => {
                let x = self.measured(measured);
                let (lag_x1, lag_y1) = (self.internal("lag-x1", 0.0), self.internal("lag-y1", 0.0));
                let (drift, started) = (self.internal("drift", 0.0), self.internal("started", 0.0));
                let stream = self.random_streams;
                self.random_streams += 1;
                self.ops.push(Op::Sensor(Sensor {
                    out,
                    x,
                    lag: lag.map(|v| v as f32),
                    noise: noise.map(|n| SensorNoise { variation: n.variation as f32, percent: n.percent, gaussian: n.gaussian }),
                    drift_rate: *drift_rate as f32,
                    bias: *bias as f32,
                    gain: *gain as f32,
                    lag_x1,
                    lag_y1,
                    drift,
                    started,
                    stream,
                    dt_mult,
                }));
                self.delay(out, &comp.delay, dt_mult);
                if let Some((bits, min, max)) = quantize {
                    self.ops.push(Op::Quantize { out, a: out, q: Quantize { bits: *bits, min: *min as f32, max: *max as f32 } });
                }
            }
        }
        if !clip_done {
            self.clip(out, &comp.clip);
        }
        self.link(out);
        for o in &comp.outputs {
            let s = self.by_name[o];
            if s != out {
                self.ops.push(Op::Copy { out: s, a: out });
                self.link(s);
            }
        }
    }

    /// The slot of a sensor's raw signal: its input, or a [`Op::Measure`] of the body vector
    /// a dedicated sensor measures.
    fn measured(&mut self, m: &Measured) -> Slot {
        let f = |r: &[f64; 3]| r.map(|v| v as f32);
        let (what, row) = match m {
            Measured::Input(p) => return self.param_slot(p, Phase::Fcs),
            Measured::Accel { location, row } => (MeasuredVector::Accel { location: f(location) }, f(row)),
            Measured::Gyro { row } => (MeasuredVector::Gyro, f(row)),
            Measured::Mag { row } => (MeasuredVector::Mag { field: MAG_FIELD.map(|n| self.define(n, 0.0)) }, f(row)),
        };
        let out = self.temp();
        self.ops.push(Op::Measure(Measure { out, what, row }));
        out
    }

    /// After a write to a linked surface property, keeps its twin and magnitude in step.
    fn link(&mut self, s: Slot) {
        for &(rad, deg, mag) in props::LINKED_SURFACES {
            if s == rad || s == deg {
                self.ops.push(Op::LinkSurface { rad, deg, mag, from_deg: s == deg });
            }
        }
    }
}
