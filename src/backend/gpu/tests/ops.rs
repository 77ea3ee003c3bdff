//! Every IR op on seeded random inputs: the CPU interpreter (src/fdm/cpu/ops/) against
//! its WGSL emission (src/backend/gpu/codegen/ + shaders/ops*.wgsl, tables.wgsl, rng.wgsl),
//! 64 lanes, three executions (state carried), in normal and trim mode.

use crate::backend::gpu::codegen::TaskSpec;
use crate::backend::gpu::GpuBatch;
use crate::fdm::cpu::ops::{self, OpCtx};
use crate::fdm::cpu::Mode;
use crate::fdm::ir::{
    Actuator, AeroScale, BinFn, Delay, IntegrationRule, Interpolate1d, Kinematic, Lag, LeadLag, Located, Model, Op, Pid, Quantize, Random,
    SecondOrder, Sensor, SensorNoise, SlotInfo, Table, UnFn, Washout, Waypoint,
};
use crate::fdm::props::b;
use crate::rng::{Below, Pcg32, Span};
use rand::Rng;
use std::collections::BTreeMap;

const W: usize = 64;

pub(super) struct Builder {
    pub(super) m: Model,
    /// (op label, first slot written by it, count) for the report.
    labels: Vec<(String, Vec<u32>)>,
}

impl Builder {
    fn slot(&mut self, init: f32) -> u32 {
        self.m.slots.push(SlotInfo { name: format!("test/{}", self.m.slots.len()), init, public: false, constant: false });
        (self.m.slots.len() - 1) as u32
    }
    fn konst(&mut self, v: f32) -> u32 {
        self.m.slots.push(SlotInfo { name: format!("test/const/{}", self.m.slots.len()), init: v, public: false, constant: true });
        (self.m.slots.len() - 1) as u32
    }
    fn push(&mut self, label: &str, op: Op) {
        let mut w = vec![];
        ops::for_each_write(&op, |s| w.push(s));
        self.labels.push((label.to_string(), w));
        self.m.fcs.push(op);
    }
}

fn toy() -> Model {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/toy/toy.xml");
    crate::fdm::jsbsim::load(p.to_str().unwrap(), None).expect("toy aircraft loads")
}

/// A model whose FCS is one or more ops of every kind, on fresh slots.
pub(super) fn op_model() -> Builder {
    let mut m = toy();
    m.fcs.clear();
    let mut bl = Builder { m, labels: vec![] };
    let s = |bl: &mut Builder| bl.slot(0.0);
    let uns = [
        UnFn::Neg,
        UnFn::Abs,
        UnFn::Sqrt,
        UnFn::Exp,
        UnFn::Ln,
        UnFn::Log2,
        UnFn::Log10,
        UnFn::Sin,
        UnFn::Cos,
        UnFn::Tan,
        UnFn::Asin,
        UnFn::Acos,
        UnFn::Atan,
        UnFn::ToRad,
        UnFn::ToDeg,
        UnFn::Floor,
        UnFn::Ceil,
        UnFn::Integer,
        UnFn::Fraction,
        UnFn::Sign,
        UnFn::Not,
    ];
    for f in uns {
        let (a, out) = (s(&mut bl), s(&mut bl));
        bl.push(&format!("Un {f:?}"), Op::Un { out, f, a });
    }
    let bins = [
        BinFn::Add,
        BinFn::Sub,
        BinFn::Mul,
        BinFn::Div,
        BinFn::Pow,
        BinFn::Atan2,
        BinFn::Min,
        BinFn::Max,
        BinFn::Fmod,
        BinFn::Mod,
        BinFn::RoundMultiple,
        BinFn::Lt,
        BinFn::Le,
        BinFn::Gt,
        BinFn::Ge,
        BinFn::Eq,
        BinFn::Ne,
        BinFn::And,
        BinFn::Or,
    ];
    for f in bins {
        let (a, bb, out) = (s(&mut bl), s(&mut bl), s(&mut bl));
        bl.push(&format!("Bin {f:?}"), Op::Bin { out, f, a, b: bb });
        // The same with a constant (inlined) second argument.
        let (k, out2) = (bl.konst(1.75), s(&mut bl));
        bl.push(&format!("Bin {f:?} const"), Op::Bin { out: out2, f, a, b: k });
    }
    let (a, out) = (s(&mut bl), s(&mut bl));
    bl.push("Copy", Op::Copy { out, a });
    let (c, a, bb, out) = (s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl));
    bl.push("Select", Op::Select { out, cond: c, a, b: bb });
    let (index, a0, a1, a2, out) = (s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl));
    bl.push("Switch", Op::Switch { out, index, args: vec![a0, a1, a2] });
    // Tables: an axis, 1-D, 2-D and 3-D lookups.
    let ax = bl.m.axes.len() as u32;
    bl.m.axes.push(vec![-2.0, -0.5, 0.0, 1.0, 2.5]);
    bl.m.axes.push(vec![-1.0, 0.0, 3.0]);
    bl.m.axes.push(vec![0.0, 1.0]);
    let (xr, xc, xp) = (s(&mut bl), s(&mut bl), s(&mut bl));
    let row = Located { index: s(&mut bl), frac: s(&mut bl) };
    let col = Located { index: s(&mut bl), frac: s(&mut bl) };
    let page = Located { index: s(&mut bl), frac: s(&mut bl) };
    bl.push("Locate", Op::Locate { index: row.index, frac: row.frac, x: xr, axis: ax });
    bl.push("Locate", Op::Locate { index: col.index, frac: col.frac, x: xc, axis: ax + 1 });
    bl.push("Locate", Op::Locate { index: page.index, frac: page.frac, x: xp, axis: ax + 2 });
    let mut rng = Pcg32::new(5, 5);
    let mut vals = |n: usize| (0..n).map(|_| rng.sample(Span(-10.0, 10.0))).collect::<Vec<f32>>();
    let t1 = bl.m.tables.len() as u32;
    bl.m.tables.push(Table::D1 { row, values: vals(5) });
    bl.m.tables.push(Table::D2 { row, col, cols: 3, data: vals(15) });
    let pages = vec![Table::D2 { row, col, cols: 3, data: vals(15) }, Table::D2 { row, col, cols: 3, data: vals(15) }];
    bl.m.tables.push(Table::D3 { page, pages });
    for k in 0..3 {
        let out = s(&mut bl);
        bl.push(&format!("Table D{}", k + 1), Op::Table { out, table: t1 + k });
    }
    let x = s(&mut bl);
    let keys = vec![bl.konst(-1.0), bl.konst(0.5), bl.konst(2.0)];
    let values = vec![s(&mut bl), s(&mut bl), s(&mut bl)];
    let out = s(&mut bl);
    bl.push("Interpolate1d", Op::Interpolate1d(Interpolate1d { out, x, keys, values }));
    for (gaussian, k) in [(true, 1u32), (false, 2)] {
        let out = s(&mut bl);
        bl.push(&format!("Random gaussian={gaussian}"), Op::Random(Random { out, gaussian, mean: 0.5, stddev: 2.0, stream: k }));
    }
    let (a, lo, hi, out) = (s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl));
    bl.push("Clip", Op::Clip { out, a, min: lo, max: hi });
    let out2 = s(&mut bl);
    bl.push("ClipCyclic", Op::ClipCyclic { out: out2, a, min: lo, max: hi });
    let out3 = s(&mut bl);
    bl.push("Saturated", Op::Saturated { out: out3, a, min: lo, max: hi });
    for zc in [true, false] {
        let (x, gain, out) = (s(&mut bl), s(&mut bl), s(&mut bl));
        bl.push(
            &format!("AeroScale zc={zc}"),
            Op::AeroScale(AeroScale { out, x, domain: [-1.5, 2.0], range: [-0.3, 0.4], zero_centered: zc, gain }),
        );
    }
    let (x, width, out) = (s(&mut bl), s(&mut bl), s(&mut bl));
    bl.push("Deadband", Op::Deadband { out, x, width, gain: 1.5 });
    for (rule, trig) in [
        (IntegrationRule::Rect, false),
        (IntegrationRule::Trapezoidal, true),
        (IntegrationRule::AdamsBashforth2, false),
        (IntegrationRule::AdamsBashforth3, true),
    ] {
        let (x, kp, ki, kd) = (s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl));
        let trigger = if trig { Some(s(&mut bl)) } else { None };
        let pvdot = if trig { None } else { Some(s(&mut bl)) };
        let (out, integral, x1, x2) = (s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl));
        bl.push(
            &format!("Pid {rule:?}"),
            Op::Pid(Pid { out, x, kp, ki, kd, trigger, pvdot, rule, standard: trig, integral, x1, x2, dt_mult: 2.0 }),
        );
    }
    let (x, c1, x1, y1, st, out) = (s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl));
    bl.push("Lag", Op::Lag(Lag { out, x, c1, x1, y1, started: st, dt_mult: 1.0 }));
    let c = [s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl)];
    let (x, x1, y1, st, out) = (s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl));
    bl.push("LeadLag", Op::LeadLag(LeadLag { out, x, c, x1, y1, started: st, dt_mult: 1.0 }));
    let (x, c1, x1, y1, st, out) = (s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl));
    bl.push("Washout", Op::Washout(Washout { out, x, c1, x1, y1, started: st, dt_mult: 1.0 }));
    let c = [s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl)];
    let (x, x1, x2, y1, y2, st, out) = (s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl));
    bl.push("SecondOrder", Op::SecondOrder(SecondOrder { out, x, c, x1, x2, y1, y2, started: st, dt_mult: 1.0 }));
    let x = s(&mut bl);
    let (lag, ri, rd, bias) = (s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl));
    let (hmin, hmax, fz, fh, fs) = (bl.konst(-1.0), bl.konst(1.0), bl.konst(0.0), bl.konst(0.0), bl.konst(0.0));
    let (lx1, ly1, last, hyst, st, out) = (s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl));
    bl.push(
        "Actuator",
        Op::Actuator(Actuator {
            out,
            x,
            lag: Some(lag),
            rate_incr: Some(ri),
            rate_decr: Some(rd),
            deadband: 0.1,
            hysteresis: 0.05,
            bias,
            hard_min: hmin,
            hard_max: hmax,
            fail_zero: fz,
            fail_hardover: fh,
            fail_stuck: fs,
            lag_x1: lx1,
            lag_y1: ly1,
            last,
            hyst,
            started: st,
            dt_mult: 1.0,
        }),
    );
    let (x, out) = (s(&mut bl), s(&mut bl));
    bl.push(
        "Kinematic",
        Op::Kinematic(Kinematic { out, x, positions: vec![0.0, 1.0, 3.0], times: vec![0.0, 0.02, 0.01], noscale: false, dt_mult: 1.0 }),
    );
    let (a, out) = (s(&mut bl), s(&mut bl));
    bl.push("Quantize", Op::Quantize { out, a, q: Quantize { bits: 6, min: -2.0, max: 2.0 } });
    let (x, lx1, ly1, drift, st, out) = (s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl));
    bl.push(
        "Sensor",
        Op::Sensor(Sensor {
            out,
            x,
            lag: Some(20.0),
            noise: Some(SensorNoise { variation: 0.05, percent: true, gaussian: true }),
            drift_rate: 0.01,
            bias: 0.1,
            gain: 1.2,
            lag_x1: lx1,
            lag_y1: ly1,
            drift,
            started: st,
            stream: 9,
            dt_mult: 1.0,
        }),
    );
    let a = s(&mut bl);
    let buffer = s(&mut bl);
    for _ in 1..4 {
        s(&mut bl);
    }
    let (cursor, out) = (bl.slot(0.0), s(&mut bl));
    bl.push("Delay", Op::Delay(Delay { out, a, buffer, len: 4, cursor }));
    let (lat1, lon1, lat2, lon2) = (s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl));
    let (o1, o2) = (s(&mut bl), s(&mut bl));
    bl.push("WaypointHeading", Op::WaypointHeading(Waypoint { out: o1, lat1, lon1, lat2, lon2, scale: 57.29578 }));
    bl.push("WaypointDistance", Op::WaypointDistance(Waypoint { out: o2, lat1, lon1, lat2, lon2, scale: 1.0 }));
    let (src, tgt, out) = (s(&mut bl), s(&mut bl), s(&mut bl));
    bl.push("AngleBetween", Op::AngleBetween { out, source: src, target: tgt, scale: 1.0 });
    let (rad, deg, mag) = (s(&mut bl), s(&mut bl), s(&mut bl));
    bl.push("LinkSurface", Op::LinkSurface { rad, deg, mag: Some(mag), from_deg: true });
    let (gs, gsh, gate, cond, counter) = (s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl), s(&mut bl));
    bl.push("GateSave", Op::GateSave { slots: vec![gs], shadow: vec![gsh] });
    bl.push("GateEval", Op::GateEval { gate, cond: Some(cond), rate: 3, counter });
    bl.push("GateRestore", Op::GateRestore { gate, slots: vec![gs], shadow: vec![gsh] });
    bl
}

/// Seeded random state: op inputs in [-3, 3] (some small integers, flags 0/1).
pub(super) fn random_state(m: &Model, seed: u64) -> Vec<f32> {
    let ns = m.n_slots();
    let mut x = vec![0.0f32; ns * W];
    let mut rng = Pcg32::new(seed, 1);
    for (s, info) in m.slots.iter().enumerate() {
        for i in 0..W {
            x[s * W + i] = if info.constant || (s as u32) < b::COUNT {
                info.init
            } else {
                match rng.sample(Below(6)) {
                    0 => rng.sample(Below(4)) as f32,
                    1 => (rng.sample(Below(3)) as f32) - 1.0,
                    _ => rng.sample(Span(-3.0, 3.0)),
                }
            };
        }
    }
    for i in 0..W {
        x[b::INSTANCE as usize * W + i] = i as f32;
        x[b::FRAME as usize * W + i] = 1234.0 + i as f32;
    }
    x
}

#[test]
fn every_op_matches_its_cpu_twin() {
    let Some(ctx) = super::context_or_skip("every_op_matches_its_cpu_twin") else { return };
    let bl = op_model();
    let m = std::sync::Arc::new(bl.m.clone());
    let mut gpu = GpuBatch::new(ctx, m.clone(), W, TaskSpec::none()).unwrap();
    let mut worst: BTreeMap<String, f32> = BTreeMap::new();
    for (mode, mname) in [(Mode::RUN, "run"), (Mode::TRIM, "trim")] {
        for seed in 1..=3u64 {
            let mut x = random_state(&m, seed);
            gpu.write_state(&x);
            let ctx_ops = OpCtx { dt: mode.fcs_dt, trim: mode.trimming, axes: &m.axes, tables: &m.tables, seed: 0 };
            for _ in 0..3 {
                ops::run(&m.fcs, &mut x, W, &ctx_ops);
                gpu.run_fcs_ops(mode).unwrap();
            }
            let g = gpu.read_state().unwrap();
            for (label, slots) in &bl.labels {
                for &s in slots {
                    for i in 0..W {
                        let (c, v) = (x[s as usize * W + i], g[s as usize * W + i]);
                        let d = if c.is_nan() && v.is_nan() || c == v {
                            0.0
                        } else if m.slots[s as usize].name.starts_with("test/") && (slots[0] == s) && label.starts_with("Locate") {
                            // Interval index slots hold u32 bit patterns: exact or wrong.
                            if c.to_bits() == v.to_bits() {
                                0.0
                            } else {
                                f32::INFINITY
                            }
                        } else {
                            (c - v).abs() / c.abs().max(1.0)
                        };
                        let e = worst.entry(format!("{label} [{mname}]")).or_insert(0.0);
                        *e = e.max(if d.is_nan() { f32::INFINITY } else { d });
                    }
                }
            }
        }
    }
    let mut bad = vec![];
    for (k, v) in &worst {
        eprintln!("{k:32} max rel. diff {v:.2e}");
        // acos near ±1 (the included angle) and the great-circle formulas are ill-conditioned
        // in f32: one ulp of their sin/cos inputs moves the result by ~1e-4.
        let tol = if k.starts_with("AngleBetween") || k.starts_with("Waypoint") { 5e-4 } else { 2e-5 };
        if *v > tol {
            bad.push(format!("{k}: {v:.2e}"));
        }
    }
    assert!(bad.is_empty(), "ops differ: {bad:#?}");
}
