//! Lowering: parsed aircraft parts → [`Model`] (slots, ops, tables, parameters).
//!
//! Names are resolved after every section is read, so a component may read a property
//! written later (it then sees last frame's value, as in JSBSim). A read of a named
//! function evaluates it afresh in the reading phase (JSBSim evaluates functions when their
//! property is read); within one phase the value is computed once. A read of a name that
//! nothing defines is an issue naming the file and line of the read.

use super::aircraft::{AxisAst, EngineAst};
use super::fcs::{Clip, Cmp, Component, DelaySpec, Kind, Param, Test};
use super::function::{Expr, FnOp, FunctionAst, PropRef, TableAst, TableData};
use super::xml::Loc;
use super::Parts;
use crate::error::LoadIssue;
use crate::fdm::ir::*;
use crate::fdm::props::{self, b, Access};
use std::collections::{HashMap, HashSet};

/// The default frame rate's time step (s); used to size time delays.
pub const DEFAULT_DT: f64 = 1.0 / 120.0;

/// Which model a function or component belongs to (its evaluation phase).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Phase {
    Fcs,
    Propulsion,
    Aero,
}

/// A value during lowering: a number known at load, or a slot.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Val {
    K(f64),
    S(Slot),
}

struct Builder {
    slots: Vec<SlotInfo>,
    by_name: HashMap<String, Slot>,
    consts: HashMap<u64, Slot>,
    tables: Vec<Table>,
    axes: Vec<Vec<f32>>,
    axis_ids: HashMap<Vec<u32>, u32>,
    /// Located inputs reusable within the current phase (not in the FCS, where inputs change).
    located: HashMap<(Slot, u32), Located>,
    /// Common subexpressions of the current phase: (op, f, a, b) → result slot. Only in phases
    /// where nothing rewrites an input between two uses (propulsion and aerodynamics).
    cse: HashMap<(u8, u8, Slot, Slot), Slot>,
    cse_on: bool,
    functions: HashMap<String, (FunctionAst, Phase)>,
    memo: HashMap<String, Slot>,
    evaluating: HashSet<String>,
    ops: Vec<Op>,
    issues: Vec<LoadIssue>,
    random_streams: u32,
}

impl Builder {
    fn new() -> Self {
        let mut s = Builder {
            slots: Vec::new(),
            by_name: HashMap::new(),
            consts: HashMap::new(),
            tables: Vec::new(),
            axes: Vec::new(),
            axis_ids: HashMap::new(),
            located: HashMap::new(),
            cse: HashMap::new(),
            cse_on: false,
            functions: HashMap::new(),
            memo: HashMap::new(),
            evaluating: HashSet::new(),
            ops: Vec::new(),
            issues: Vec::new(),
            random_streams: 0,
        };
        for (i, name) in props::NAMES.iter().enumerate() {
            s.slots.push(SlotInfo { name: name.to_string(), init: props::DEFAULTS[i], public: true, constant: false });
            s.by_name.insert(name.to_string(), i as Slot);
        }
        s
    }

    /// Registers (or finds) a public property slot.
    fn define(&mut self, name: &str, init: f64) -> Slot {
        let c = props::canonical(name);
        if let Some(&s) = self.by_name.get(&c) {
            return s;
        }
        let s = self.slots.len() as Slot;
        self.slots.push(SlotInfo { name: c.clone(), init: init as f32, public: true, constant: false });
        self.by_name.insert(c, s);
        s
    }

    /// A fresh internal slot.
    fn internal(&mut self, what: &str, init: f32) -> Slot {
        let s = self.slots.len() as Slot;
        self.slots.push(SlotInfo { name: format!("ftma/{what}/{s}"), init, public: false, constant: false });
        s
    }

    fn temp(&mut self) -> Slot {
        self.internal("tmp", 0.0)
    }

    fn konst(&mut self, v: f64) -> Slot {
        let key = (v as f32).to_bits() as u64;
        if let Some(&s) = self.consts.get(&key) {
            return s;
        }
        let s = self.slots.len() as Slot;
        self.slots.push(SlotInfo { name: format!("ftma/const/{v}"), init: v as f32, public: false, constant: true });
        self.consts.insert(key, s);
        s
    }

    fn slot_of(&mut self, v: Val) -> Slot {
        match v {
            Val::K(k) => self.konst(k),
            Val::S(s) => s,
        }
    }

    fn set_init(&mut self, s: Slot, v: f64) {
        self.slots[s as usize].init = v as f32;
    }

    fn issue(&mut self, loc: &Loc, msg: impl Into<String>) {
        self.issues.push(loc.issue(msg));
    }

    /// Resolves a property read in `phase`.
    fn read(&mut self, r: &PropRef, phase: Phase) -> Val {
        let base = self.read_name(&r.name, &r.loc, phase);
        if r.neg {
            match base {
                Val::K(k) => Val::K(-k),
                Val::S(s) => {
                    let out = self.temp();
                    self.ops.push(Op::Un { out, f: UnFn::Neg, a: s });
                    Val::S(out)
                }
            }
        } else {
            base
        }
    }

    fn read_name(&mut self, name: &str, loc: &Loc, phase: Phase) -> Val {
        if self.functions.contains_key(name) {
            return Val::S(self.eval_function(name, phase));
        }
        if let Some(&s) = self.by_name.get(name) {
            return Val::S(s);
        }
        self.issue(loc, format!("unknown property '{name}' (not a JSBSim built-in, nor defined by this aircraft)"));
        // Define it so later reads do not repeat the issue.
        Val::S(self.define(name, 0.0))
    }

    /// Evaluates a named function in `phase` (once per phase) and returns its slot.
    fn eval_function(&mut self, name: &str, phase: Phase) -> Slot {
        let slot = self.by_name[name];
        if self.memo.contains_key(name) {
            return slot;
        }
        if !self.evaluating.insert(name.to_string()) {
            let (f, _) = &self.functions[name];
            let loc = f.loc.clone();
            self.issue(&loc, format!("function '{name}' depends on itself"));
            return slot;
        }
        let (f, _) = self.functions[name].clone();
        let v = self.expr(&f.expr, phase);
        self.assign(slot, v);
        self.evaluating.remove(name);
        self.memo.insert(name.to_string(), slot);
        slot
    }

    /// Writes a value into a slot (a constant becomes a copy of a constant slot). A value the
    /// last op has just written into a fresh temporary is written straight into `out`.
    fn assign(&mut self, out: Slot, v: Val) {
        let a = self.slot_of(v);
        if a == out {
            return;
        }
        let fresh = self.slots[a as usize].name.starts_with("ftma/tmp/") && !self.cse.values().any(|&c| c == a);
        if fresh {
            if let Some(last) = self.ops.last_mut() {
                if let Some(o) = single_out(last) {
                    if *o == a {
                        *o = out;
                        return;
                    }
                }
            }
        }
        self.ops.push(Op::Copy { out, a });
    }

    fn un(&mut self, f: UnFn, a: Val) -> Val {
        if let Val::K(k) = a {
            if let Some(v) = fold_un(f, k) {
                return Val::K(v);
            }
        }
        let a = self.slot_of(a);
        let key = (0u8, f as u8, a, 0);
        if self.cse_on {
            if let Some(&s) = self.cse.get(&key) {
                return Val::S(s);
            }
        }
        let out = self.temp();
        self.ops.push(Op::Un { out, f, a });
        if self.cse_on {
            self.cse.insert(key, out);
        }
        Val::S(out)
    }

    fn bin(&mut self, f: BinFn, a: Val, b: Val) -> Val {
        if let (Val::K(x), Val::K(y)) = (a, b) {
            if let Some(v) = fold_bin(f, x, y) {
                return Val::K(v);
            }
        }
        // Identities: x·1, x+0, x−0.
        match (f, a, b) {
            (BinFn::Mul, Val::K(k), v) | (BinFn::Mul, v, Val::K(k)) if k == 1.0 => return v,
            (BinFn::Add, Val::K(k), v) | (BinFn::Add, v, Val::K(k)) if k == 0.0 => return v,
            (BinFn::Sub, v, Val::K(0.0)) => return v,
            _ => {}
        }
        let (mut a, mut b) = (self.slot_of(a), self.slot_of(b));
        let commutative = matches!(f, BinFn::Add | BinFn::Mul | BinFn::Min | BinFn::Max | BinFn::Eq | BinFn::Ne | BinFn::And | BinFn::Or);
        if commutative && a > b {
            std::mem::swap(&mut a, &mut b);
        }
        let key = (1u8, f as u8, a, b);
        if self.cse_on {
            if let Some(&s) = self.cse.get(&key) {
                return Val::S(s);
            }
        }
        let out = self.temp();
        self.ops.push(Op::Bin { out, f, a, b });
        if self.cse_on {
            self.cse.insert(key, out);
        }
        Val::S(out)
    }

    fn chain(&mut self, f: BinFn, args: Vec<Val>) -> Val {
        let mut it = args.into_iter();
        let first = it.next().unwrap_or(Val::K(0.0));
        it.fold(first, |acc, v| self.bin(f, acc, v))
    }

    fn expr(&mut self, e: &Expr, phase: Phase) -> Val {
        match e {
            Expr::Const(v) => Val::K(*v),
            Expr::Prop(r) => self.read(r, phase),
            Expr::Table(t) => self.table(t, phase),
            Expr::Random { gaussian, mean, stddev } => {
                let out = self.temp();
                let stream = self.random_streams;
                self.random_streams += 1;
                self.ops.push(Op::Random(Random { out, gaussian: *gaussian, mean: *mean as f32, stddev: *stddev as f32, stream }));
                Val::S(out)
            }
            Expr::Op { op, args, loc } => self.fn_op(*op, args, loc, phase),
        }
    }

    fn fn_op(&mut self, op: FnOp, args: &[Expr], loc: &Loc, phase: Phase) -> Val {
        use FnOp::*;
        let vals: Vec<Val> = match op {
            // Lazily lowered below.
            IfThen | Switch | Interpolate1d => Vec::new(),
            _ => args.iter().map(|a| self.expr(a, phase)).collect(),
        };
        let unary = |s: &mut Self, f: UnFn| s.un(f, vals[0]);
        match op {
            Sum => self.chain(BinFn::Add, vals),
            Difference => self.chain(BinFn::Sub, vals),
            Product => self.chain(BinFn::Mul, vals),
            Quotient => self.bin(BinFn::Div, vals[0], vals[1]),
            Pow => self.bin(BinFn::Pow, vals[0], vals[1]),
            Atan2 => self.bin(BinFn::Atan2, vals[0], vals[1]),
            Mod => self.bin(BinFn::Mod, vals[0], vals[1]),
            Fmod => self.bin(BinFn::Fmod, vals[0], vals[1]),
            RoundMultiple => {
                let m = vals.get(1).copied().unwrap_or(Val::K(1.0));
                self.bin(BinFn::RoundMultiple, vals[0], m)
            }
            Lt => self.bin(BinFn::Lt, vals[0], vals[1]),
            Le => self.bin(BinFn::Le, vals[0], vals[1]),
            Gt => self.bin(BinFn::Gt, vals[0], vals[1]),
            Ge => self.bin(BinFn::Ge, vals[0], vals[1]),
            Eq => self.bin(BinFn::Eq, vals[0], vals[1]),
            Nq => self.bin(BinFn::Ne, vals[0], vals[1]),
            Min => self.chain(BinFn::Min, vals),
            Max => self.chain(BinFn::Max, vals),
            Avg => {
                let n = vals.len() as f64;
                let s = self.chain(BinFn::Add, vals);
                self.bin(BinFn::Div, s, Val::K(n))
            }
            And => self.chain(BinFn::And, vals),
            Or => self.chain(BinFn::Or, vals),
            Not => unary(self, UnFn::Not),
            Sqrt => unary(self, UnFn::Sqrt),
            ToRadians => unary(self, UnFn::ToRad),
            ToDegrees => unary(self, UnFn::ToDeg),
            Exp => unary(self, UnFn::Exp),
            Log2 => unary(self, UnFn::Log2),
            Ln => unary(self, UnFn::Ln),
            Log10 => unary(self, UnFn::Log10),
            Abs => unary(self, UnFn::Abs),
            Sign => unary(self, UnFn::Sign),
            Sin => unary(self, UnFn::Sin),
            Cos => unary(self, UnFn::Cos),
            Tan => unary(self, UnFn::Tan),
            Asin => unary(self, UnFn::Asin),
            Acos => unary(self, UnFn::Acos),
            Atan => unary(self, UnFn::Atan),
            Fraction => unary(self, UnFn::Fraction),
            Integer => unary(self, UnFn::Integer),
            Floor => unary(self, UnFn::Floor),
            Ceil => unary(self, UnFn::Ceil),
            Pi => Val::K(std::f64::consts::PI),
            IfThen => {
                let c = self.expr(&args[0], phase);
                let a = self.expr(&args[1], phase);
                let bv = self.expr(&args[2], phase);
                if let Val::K(k) = c {
                    return if k != 0.0 { a } else { bv };
                }
                let (c, a, bv) = (self.slot_of(c), self.slot_of(a), self.slot_of(bv));
                let out = self.temp();
                self.ops.push(Op::Select { out, cond: c, a, b: bv });
                Val::S(out)
            }
            Switch => {
                let idx = self.expr(&args[0], phase);
                let opts: Vec<Val> = args[1..].iter().map(|a| self.expr(a, phase)).collect();
                if let Val::K(k) = idx {
                    let i = (k + 0.5).floor();
                    if i >= 0.0 && (i as usize) < opts.len() {
                        return opts[i as usize];
                    }
                    self.issue(loc, format!("switch index {k} is out of range"));
                    return Val::K(0.0);
                }
                let index = self.slot_of(idx);
                let args: Vec<Slot> = opts.into_iter().map(|v| self.slot_of(v)).collect();
                let out = self.temp();
                self.ops.push(Op::Switch { out, index, args });
                Val::S(out)
            }
            Interpolate1d => {
                let x = self.expr(&args[0], phase);
                let x = self.slot_of(x);
                let mut keys = Vec::new();
                let mut values = Vec::new();
                for pair in args[1..].chunks(2) {
                    let k = self.expr(&pair[0], phase);
                    let v = self.expr(&pair[1], phase);
                    keys.push(self.slot_of(k));
                    values.push(self.slot_of(v));
                }
                let out = self.temp();
                self.ops.push(Op::Interpolate1d(crate::fdm::ir::Interpolate1d { out, x, keys, values }));
                Val::S(out)
            }
        }
    }

    fn axis(&mut self, keys: &[f64]) -> u32 {
        let k: Vec<f32> = keys.iter().map(|v| *v as f32).collect();
        let bits: Vec<u32> = k.iter().map(|v| v.to_bits()).collect();
        if let Some(&id) = self.axis_ids.get(&bits) {
            return id;
        }
        let id = self.axes.len() as u32;
        self.axes.push(k);
        self.axis_ids.insert(bits, id);
        id
    }

    fn locate(&mut self, x: Slot, keys: &[f64], phase: Phase) -> Located {
        let axis = self.axis(keys);
        if phase != Phase::Fcs {
            if let Some(l) = self.located.get(&(x, axis)) {
                return *l;
            }
        }
        let l = Located { index: self.internal("index", 0.0), frac: self.internal("frac", 0.0) };
        self.ops.push(Op::Locate { index: l.index, frac: l.frac, x, axis });
        if phase != Phase::Fcs {
            self.located.insert((x, axis), l);
        }
        l
    }

    fn table(&mut self, t: &TableAst, phase: Phase) -> Val {
        let mut inputs = Vec::new();
        for v in &t.vars {
            let r = self.read(v, phase);
            inputs.push(self.slot_of(r));
        }
        let f = |v: &[f64]| v.iter().map(|x| *x as f32).collect::<Vec<f32>>();
        let table = match &t.data {
            TableData::D1 { keys, values } => Table::D1 { row: self.locate(inputs[0], keys, phase), values: f(values) },
            TableData::D2 { rows, cols, data } => Table::D2 {
                row: self.locate(inputs[0], rows, phase),
                col: self.locate(inputs[1], cols, phase),
                cols: cols.len() as u32,
                data: f(data),
            },
            TableData::D3 { breakpoints, pages } => {
                let page = self.locate(inputs[2], breakpoints, phase);
                let pages = pages
                    .iter()
                    .map(|(r, c, d)| Table::D2 {
                        row: self.locate(inputs[0], r, phase),
                        col: self.locate(inputs[1], c, phase),
                        cols: c.len() as u32,
                        data: f(d),
                    })
                    .collect();
                Table::D3 { page, pages }
            }
        };
        let id = self.tables.len() as u32;
        self.tables.push(table);
        let out = match &t.name {
            Some(n) => self.define(n, 0.0),
            None => self.temp(),
        };
        self.ops.push(Op::Table { out, table: id });
        Val::S(out)
    }

    fn param(&mut self, p: &Param, phase: Phase) -> Val {
        match p {
            Param::Const(v) => Val::K(*v),
            Param::Prop(r) => self.read(r, phase),
        }
    }

    fn param_slot(&mut self, p: &Param, phase: Phase) -> Slot {
        let v = self.param(p, phase);
        self.slot_of(v)
    }

    /// Checks that a component may write `name`.
    fn check_writable(&mut self, name: &str, loc: &Loc) {
        if let Some(i) = props::builtin(name) {
            if props::ACCESS[i as usize] == Access::Computed {
                self.issue(loc, format!("'{name}' is computed by the simulation and cannot be written"));
            }
        }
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
    fn component(&mut self, comp: &Component, dt_mult: f32) {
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
            Kind::Sensor { input, lag, noise, drift_rate, bias, gain, quantize } => {
                let x = self.param_slot(input, ph);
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

    /// After a write to a linked surface property, keeps its twin and magnitude in step.
    fn link(&mut self, s: Slot) {
        for &(rad, deg, mag) in props::LINKED_SURFACES {
            if s == rad || s == deg {
                self.ops.push(Op::LinkSurface { rad, deg, mag, from_deg: s == deg });
            }
        }
    }

    /// Slots a component writes (its outputs and internal state), for channel gating.
    fn written_since(&self, start: usize) -> Vec<Slot> {
        let mut v: Vec<Slot> = Vec::new();
        for op in &self.ops[start..] {
            crate::fdm::cpu::ops::for_each_write(op, |s| v.push(s));
        }
        v.sort_unstable();
        v.dedup();
        v
    }
}

/// The output slot of an op that writes exactly one slot.
fn single_out(op: &mut Op) -> Option<&mut Slot> {
    match op {
        Op::Copy { out, .. }
        | Op::Un { out, .. }
        | Op::Bin { out, .. }
        | Op::Select { out, .. }
        | Op::Switch { out, .. }
        | Op::Table { out, .. } => Some(out),
        Op::Interpolate1d(p) => Some(&mut p.out),
        _ => None,
    }
}

fn fold_un(f: UnFn, k: f64) -> Option<f64> {
    Some(match f {
        UnFn::Neg => -k,
        UnFn::Abs => k.abs(),
        UnFn::Sqrt if k >= 0.0 => k.sqrt(),
        UnFn::Exp => k.exp(),
        UnFn::Ln if k > 0.0 => k.ln(),
        UnFn::Log2 if k > 0.0 => k.log2(),
        UnFn::Log10 if k > 0.0 => k.log10(),
        UnFn::Sin => k.sin(),
        UnFn::Cos => k.cos(),
        UnFn::Tan => k.tan(),
        UnFn::Asin if k.abs() <= 1.0 => k.asin(),
        UnFn::Acos if k.abs() <= 1.0 => k.acos(),
        UnFn::Atan => k.atan(),
        UnFn::ToRad => k.to_radians(),
        UnFn::ToDeg => k.to_degrees(),
        UnFn::Floor => k.floor(),
        UnFn::Ceil => k.ceil(),
        UnFn::Integer => k.trunc(),
        UnFn::Fraction => k.fract(),
        UnFn::Sign => {
            if k < 0.0 {
                -1.0
            } else {
                1.0
            }
        }
        UnFn::Not => (k == 0.0) as i32 as f64,
        _ => return None,
    })
}

fn fold_bin(f: BinFn, a: f64, b: f64) -> Option<f64> {
    let t = |c: bool| c as i32 as f64;
    Some(match f {
        BinFn::Add => a + b,
        BinFn::Sub => a - b,
        BinFn::Mul => a * b,
        BinFn::Div if b != 0.0 => a / b,
        BinFn::Pow => a.powf(b),
        BinFn::Atan2 => a.atan2(b),
        BinFn::Min => a.min(b),
        BinFn::Max => a.max(b),
        BinFn::Lt => t(a < b),
        BinFn::Le => t(a <= b),
        BinFn::Gt => t(a > b),
        BinFn::Ge => t(a >= b),
        BinFn::Eq => t(a == b),
        BinFn::Ne => t(a != b),
        BinFn::And => t(a != 0.0 && b != 0.0),
        BinFn::Or => t(a != 0.0 || b != 0.0),
        _ => return None,
    })
}

/// JSBSim's turbine defaults for an element absent from the file.
fn turbine_number(e: &EngineAst, key: &str, default: f64) -> f32 {
    *e.turbine.numbers.get(key).unwrap_or(&default) as f32
}

fn engine_prop(i: usize, what: &str) -> String {
    if i == 0 {
        format!("propulsion/engine/{what}")
    } else {
        format!("propulsion/engine[{i}]/{what}")
    }
}

fn indexed(base: &str, i: usize) -> String {
    if i == 0 {
        base.to_string()
    } else {
        format!("{base}[{i}]")
    }
}

/// Lowers parsed parts into a model, appending issues.
pub fn lower(parts: Parts, issues: &mut Vec<LoadIssue>) -> Model {
    let mut bld = Builder::new();
    let metrics = parts.metrics.clone().unwrap_or(Metrics {
        wing_area: 0.0,
        wing_span: 0.0,
        chord: 0.0,
        wing_incidence: 0.0,
        htail_area: 0.0,
        htail_arm: 0.0,
        vtail_area: 0.0,
        vtail_arm: 0.0,
        aero_rp: [0.0; 3],
        eyepoint: [0.0; 3],
        vrp: [0.0; 3],
    });
    set_metric_slots(&mut bld, &metrics);

    // --- definitions: every name a read may resolve to ---
    for (i, (_, bogey)) in parts.contacts.iter().enumerate() {
        let prefix = if *bogey { "gear" } else { "contact" };
        for what in ["WOW", "wheel-speed-fps", "compression-ft", "compression-velocity-fps", "steering-angle-deg", "pos-norm"] {
            let init = if what == "pos-norm" { 1.0 } else { 0.0 };
            bld.define(&format!("{prefix}/unit[{i}]/{what}"), init);
            if *bogey {
                bld.define(&format!("contact/unit[{i}]/{what}"), init);
            }
        }
    }
    let n_contacts = bld.define("gear/num-units", parts.contacts.len() as f64);
    bld.slots[n_contacts as usize].constant = true;

    let point_masses: Vec<PointMass> = parts
        .mass
        .point_masses
        .iter()
        .enumerate()
        .map(|(i, pm)| {
            let w = bld.define(&indexed("inertia/pointmass-weight-lbs", i), pm.weight);
            let loc = ["X", "Y", "Z"].map(|a| bld.define(&indexed(&format!("inertia/pointmass-location-{a}-inches"), i), 0.0));
            for (k, s) in loc.iter().enumerate() {
                bld.set_init(*s, pm.location[k]);
            }
            PointMass {
                name: pm.name.clone(),
                weight: w,
                location: loc,
                own_inertia: [[pm.own_inertia[0], 0.0, 0.0], [0.0, pm.own_inertia[1], 0.0], [0.0, 0.0, pm.own_inertia[2]]],
            }
        })
        .collect();

    let tanks: Vec<Tank> = parts
        .tanks
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let contents = bld.define(&format!("propulsion/{}/contents-lbs", indexed("tank", i)), t.contents);
            let cap = bld.define(&format!("propulsion/{}/capacity-lbs", indexed("tank", i)), t.capacity);
            bld.slots[cap as usize].constant = true;
            bld.define(&format!("propulsion/{}/priority", indexed("tank", i)), t.priority as f64);
            Tank { contents, capacity: t.capacity as f32, unusable: t.unusable as f32, location: t.location, priority: t.priority }
        })
        .collect();
    let total_fuel: f64 = parts.tanks.iter().map(|t| t.contents).sum();
    bld.set_init(b::TOTAL_FUEL, total_fuel);

    let external: Vec<ExternalForce> = parts
        .external
        .iter()
        .map(|x| {
            let norm = (x.direction.iter().map(|v| v * v).sum::<f64>()).sqrt();
            let dir = if norm > 0.0 { x.direction.map(|v| v / norm) } else { [0.0; 3] };
            let magnitude = bld.define(&format!("external_reactions/{}/magnitude", x.name), 0.0);
            let direction = [0, 1, 2].map(|k| bld.define(&format!("external_reactions/{}/{}", x.name, ["x", "y", "z"][k]), dir[k]));
            ExternalForce { name: x.name.clone(), frame: x.frame, location: x.location, direction, magnitude }
        })
        .collect();

    let mut engine_slots = Vec::new();
    for (i, _) in parts.engines.iter().enumerate() {
        let p = |w: &str| engine_prop(i, w);
        let s = EngineSlots {
            thrust: bld.define(&p("thrust-lbs"), 0.0),
            n1: bld.define(&p("n1"), 0.0),
            n2: bld.define(&p("n2"), 0.0),
            fuel_flow_pph: bld.define(&p("fuel-flow-rate-pph"), 0.0),
            fuel_flow_pps: bld.define(&p("fuel-flow-rate-pps"), 0.0),
            fuel_used: bld.define(&p("fuel-used-lbs"), 0.0),
            running: bld.define(&p("set-running"), 0.0),
            starved: bld.define(&p("starved"), 0.0),
            augmentation: bld.define(&p("augmentation"), 0.0),
            injection_cmd: bld.define(&p("injection_cmd"), 0.0),
            injection_timer: bld.define(&p("InjectionTimer"), 0.0),
            epr: bld.define(&p("EPR"), 1.0),
            cutoff: bld.define(&p("cutoff_cmd"), 0.0),
            starter: bld.define(&p("starter_cmd"), 0.0),
            spooled: bld.internal("spooled", 0.0),
            throttle_cmd: bld.define(&indexed("fcs/throttle-cmd-norm", i), 0.0),
            throttle_pos: bld.define(&indexed("fcs/throttle-pos-norm", i), 0.0),
            reverser_angle: bld.define(&p("reverser-angle-rad"), 0.0),
            pitch_angle: bld.define(&p("pitch-angle-rad"), parts.engines[i].thruster_orient[1]),
            yaw_angle: bld.define(&p("yaw-angle-rad"), parts.engines[i].thruster_orient[2]),
        };
        for w in ["mixture-cmd-norm", "mixture-pos-norm", "advance-cmd-norm", "advance-pos-norm", "feather-cmd-norm", "feather-pos-norm"] {
            bld.define(&indexed(&format!("fcs/{w}"), i), if w.starts_with("mixture") { 1.0 } else { 0.0 });
        }
        engine_slots.push(s);
    }

    let mut all_declared: Vec<&super::fcs::Declared> = parts.declared.iter().collect();
    for blk in &parts.blocks {
        all_declared.extend(blk.declared.iter());
    }
    all_declared.extend(parts.aero.declared.iter());
    for d in all_declared {
        let existed = bld.by_name.contains_key(&d.name);
        let s = bld.define(&d.name, d.value);
        if !existed || d.value != 0.0 {
            bld.set_init(s, d.value);
        }
    }
    for blk in &parts.blocks {
        for ch in &blk.channels {
            for comp in &ch.components {
                bld.check_writable(&comp.name, &comp.loc);
                bld.define(&comp.name, 0.0);
                for o in &comp.outputs {
                    bld.check_writable(o, &comp.loc);
                    bld.define(o, 0.0);
                }
            }
        }
    }
    let register_fn = |bld: &mut Builder, f: &FunctionAst, phase: Phase| {
        if let Some(n) = &f.name {
            if bld.functions.contains_key(n) {
                bld.issue(&f.loc, format!("function '{n}' is defined twice"));
                return;
            }
            bld.define(n, 0.0);
            bld.functions.insert(n.clone(), (f.clone(), phase));
        }
    };
    for blk in &parts.blocks {
        for f in &blk.functions {
            register_fn(&mut bld, f, Phase::Fcs);
        }
    }
    for e in &parts.engines {
        for f in &e.turbine.functions {
            register_fn(&mut bld, f, Phase::Propulsion);
        }
        for f in e.turbine.tsfc_fn.iter().chain(e.turbine.atsfc_fn.iter()) {
            register_fn(&mut bld, f, Phase::Propulsion);
        }
    }
    for f in &parts.aero.functions {
        register_fn(&mut bld, f, Phase::Aero);
    }
    for ax in &parts.aero.axes {
        for f in &ax.functions {
            register_fn(&mut bld, f, Phase::Aero);
        }
    }

    // --- FCS: block functions, then channels ---
    bld.memo.clear();
    for blk in &parts.blocks {
        for f in &blk.functions {
            if let Some(n) = &f.name {
                bld.eval_function(n, Phase::Fcs);
            }
        }
    }
    for blk in &parts.blocks {
        for ch in &blk.channels {
            lower_channel(&mut bld, ch);
        }
    }
    let fcs_ops = std::mem::take(&mut bld.ops);

    // --- Propulsion: engine functions ---
    bld.memo.clear();
    bld.located.clear();
    bld.cse.clear();
    bld.cse_on = true;
    let mut engines = Vec::new();
    for (i, e) in parts.engines.iter().enumerate() {
        let fn_slot = |bld: &mut Builder, base: &str| -> Option<Slot> {
            let name = engine_prop(i, base);
            bld.functions.contains_key(&name).then(|| bld.eval_function(&name, Phase::Propulsion))
        };
        for f in &e.turbine.functions {
            if let Some(n) = &f.name {
                bld.eval_function(n, Phase::Propulsion);
            }
        }
        let turbine = TurbineParams {
            mil_thrust: turbine_number(e, "milthrust", 10000.0),
            max_thrust: turbine_number(e, "maxthrust", 10000.0),
            bypass_ratio: turbine_number(e, "bypassratio", 0.0),
            bleed: turbine_number(e, "bleed", 0.0),
            tsfc: turbine_number(e, "tsfc", 0.8),
            atsfc: turbine_number(e, "atsfc", 1.7),
            idle_n1: turbine_number(e, "idlen1", 30.0),
            idle_n2: turbine_number(e, "idlen2", 60.0),
            max_n1: turbine_number(e, "maxn1", 100.0),
            max_n2: turbine_number(e, "maxn2", 100.0),
            augmented: turbine_number(e, "augmented", 0.0) != 0.0,
            aug_method: turbine_number(e, "augmethod", 0.0) as u32,
            injected: turbine_number(e, "injected", 0.0) != 0.0,
            injection_time: turbine_number(e, "injection-time", 30.0),
            injection_n1_inc: turbine_number(e, "injection-N1-inc", 0.0),
            injection_n2_inc: turbine_number(e, "injection-N2-inc", 0.0),
            disable_windmill: turbine_number(e, "disable-windmill", 0.0) != 0.0,
            idle_fuel_flow: turbine_number(e, "milthrust", 10000.0).powf(0.2) * 107.0,
            idle_thrust_fn: fn_slot(&mut bld, "IdleThrust"),
            mil_thrust_fn: fn_slot(&mut bld, "MilThrust"),
            aug_thrust_fn: fn_slot(&mut bld, "AugThrust"),
            injection_fn: fn_slot(&mut bld, "Injection"),
            n1_spool_up_fn: fn_slot(&mut bld, "N1SpoolUp"),
            n1_spool_down_fn: fn_slot(&mut bld, "N1SpoolDown"),
            n2_spool_up_fn: fn_slot(&mut bld, "N2SpoolUp"),
            n2_spool_down_fn: fn_slot(&mut bld, "N2SpoolDown"),
            tsfc_fn: e.turbine.tsfc_fn.as_ref().and_then(|f| f.name.clone()).map(|n| bld.eval_function(&n, Phase::Propulsion)),
            atsfc_fn: e.turbine.atsfc_fn.as_ref().and_then(|f| f.name.clone()).map(|n| bld.eval_function(&n, Phase::Propulsion)),
        };
        if turbine.idle_thrust_fn.is_none() || turbine.mil_thrust_fn.is_none() {
            bld.issue(&e.loc, "turbine_engine needs IdleThrust and MilThrust functions");
        }
        if turbine.augmented && turbine.aug_thrust_fn.is_none() {
            bld.issue(&e.loc, "an augmented turbine_engine needs an AugThrust function");
        }
        if turbine.augmented && turbine.aug_method > 2 {
            bld.issue(&e.loc, format!("augmethod {} is not 0, 1 or 2", turbine.aug_method));
        }
        engines.push(Engine {
            name: e.turbine.name.clone(),
            turbine,
            thruster: Thruster { location: e.thruster_location, orient: e.thruster_orient },
            feeds: e.feeds.clone(),
            slots: engine_slots[i].clone(),
        });
        for &f in &e.feeds {
            if f as usize >= tanks.len() {
                bld.issue(&e.loc, format!("engine feeds from tank {f}, but there are {} tanks", tanks.len()));
            }
        }
    }
    let propulsion_ops = std::mem::take(&mut bld.ops);

    // --- Aerodynamics: pre-functions, then axes ---
    bld.memo.clear();
    bld.located.clear();
    bld.cse.clear();
    for f in &parts.aero.functions {
        if let Some(n) = &f.name {
            bld.eval_function(n, Phase::Aero);
        }
    }
    let aero = lower_axes(&mut bld, &parts.aero.axes, &parts.aero);
    let aero_ops = std::mem::take(&mut bld.ops);

    let mass = MassBalance {
        empty_weight: parts.mass.empty_weight,
        empty_cg: parts.mass.cg,
        base_inertia: base_inertia(&parts.mass),
        point_masses,
    };
    bld.set_init(b::EMPTY_WEIGHT, parts.mass.empty_weight);

    issues.extend(bld.issues);
    Model {
        name: parts.name,
        files: parts.files,
        slots: bld.slots,
        axes: bld.axes,
        tables: bld.tables,
        fcs: fcs_ops,
        propulsion_fns: propulsion_ops,
        aero_fns: aero_ops,
        aero,
        mass,
        metrics,
        engines,
        tanks,
        external,
        notes: parts.notes,
    }
}

fn lower_channel(bld: &mut Builder, ch: &super::fcs::Channel) {
    let gated = ch.rate > 1 || ch.execute.is_some();
    let dt_mult = ch.rate as f32;
    if !gated {
        for comp in &ch.components {
            bld.component(comp, 1.0);
        }
        return;
    }
    let cond = ch.execute.as_ref().map(|r| {
        let v = bld.read(r, Phase::Fcs);
        bld.slot_of(v)
    });
    let gate = bld.internal("gate", 0.0);
    let counter = bld.internal("gate-counter", 0.0);
    bld.ops.push(Op::GateEval { gate, cond, rate: ch.rate, counter });
    let save_at = bld.ops.len();
    let start = bld.ops.len();
    for comp in &ch.components {
        bld.component(comp, dt_mult);
    }
    let slots = bld.written_since(start);
    let shadow: Vec<Slot> = slots.iter().map(|_| bld.internal("shadow", 0.0)).collect();
    bld.ops.insert(save_at, Op::GateSave { slots: slots.clone(), shadow: shadow.clone() });
    bld.ops.push(Op::GateRestore { gate, slots, shadow });
}

fn lower_axes(bld: &mut Builder, axes: &[AxisAst], a: &super::aircraft::AeroAst) -> Aerodynamics {
    let names: Vec<&str> = axes.iter().map(|x| x.name.as_str()).collect();
    let has = |n: &str| names.contains(&n);
    let force_axes = if has("X") || has("Y") || has("Z") {
        ForceAxes::BodyXyz
    } else if has("AXIAL") || has("NORMAL") {
        ForceAxes::AxialNormal
    } else {
        ForceAxes::LiftDrag
    };
    let force_names: [&str; 3] = match force_axes {
        ForceAxes::LiftDrag => ["DRAG", "SIDE", "LIFT"],
        ForceAxes::BodyXyz => ["X", "Y", "Z"],
        ForceAxes::AxialNormal => ["AXIAL", "SIDE", "NORMAL"],
    };
    let default_frame = match force_axes {
        ForceAxes::LiftDrag => Frame::Wind,
        _ => Frame::Body,
    };
    let zero = bld.konst(0.0);
    let mut force = [zero; 3];
    let mut force_frame = [default_frame; 3];
    let mut moment = [zero; 3];
    let mut moment_frame = [Frame::Body; 3];
    for ax in axes {
        let fi = force_names.iter().position(|n| *n == ax.name);
        let mi = ["ROLL", "PITCH", "YAW"].iter().position(|n| *n == ax.name);
        if fi.is_none() && mi.is_none() {
            bld.issue(
                &ax.loc,
                format!("axis '{}' does not belong to the {:?} axis system (axis systems cannot be mixed)", ax.name, force_axes),
            );
            continue;
        }
        let mut vals = Vec::new();
        for f in &ax.functions {
            match &f.name {
                Some(n) => vals.push(Val::S(bld.eval_function(n, Phase::Aero))),
                None => vals.push(bld.expr(&f.expr, Phase::Aero)),
            }
        }
        let sum = bld.chain(BinFn::Add, vals);
        let s = bld.internal("axis-sum", 0.0);
        bld.assign(s, sum);
        if let Some(i) = fi {
            force[i] = s;
            if let Some(fr) = ax.frame {
                force_frame[i] = fr;
            }
        } else if let Some(i) = mi {
            moment[i] = s;
            if let Some(fr) = ax.frame {
                moment_frame[i] = fr;
            }
        }
    }
    let f32s = |v: [f64; 2]| [v[0] as f32, v[1] as f32];
    Aerodynamics {
        force_axes,
        force,
        force_frame,
        moment,
        moment_frame,
        alpha_limits: a.alpha_limits.map(f32s),
        hysteresis: a.hysteresis.map(f32s),
    }
}

fn set_metric_slots(bld: &mut Builder, m: &Metrics) {
    let set = |bld: &mut Builder, s: Slot, v: f64| bld.set_init(s, v);
    set(bld, b::SW, m.wing_area);
    set(bld, b::BW, m.wing_span);
    set(bld, b::CBARW, m.chord);
    set(bld, b::IW_RAD, m.wing_incidence);
    set(bld, b::IW_DEG, m.wing_incidence.to_degrees());
    set(bld, b::SH, m.htail_area);
    set(bld, b::LH, m.htail_arm);
    set(bld, b::SV, m.vtail_area);
    set(bld, b::LV, m.vtail_arm);
    if m.chord > 0.0 {
        set(bld, b::LH_NORM, m.htail_arm / m.chord);
        set(bld, b::LV_NORM, m.vtail_arm / m.chord);
    }
    if m.wing_area > 0.0 && m.chord > 0.0 {
        set(bld, b::VBARH, m.htail_arm * m.htail_area / (m.chord * m.wing_area));
    }
    if m.wing_area > 0.0 && m.wing_span > 0.0 {
        set(bld, b::VBARV, m.vtail_arm * m.vtail_area / (m.wing_span * m.wing_area));
    }
    set(bld, b::ARP_X, m.aero_rp[0]);
    set(bld, b::ARP_Y, m.aero_rp[1]);
    set(bld, b::ARP_Z, m.aero_rp[2]);
    set(bld, b::EYE_X, m.eyepoint[0]);
    set(bld, b::EYE_Y, m.eyepoint[1]);
    set(bld, b::EYE_Z, m.eyepoint[2]);
}

/// The empty aircraft's inertia matrix in body axes. With `negated_crossproduct_inertia`
/// (the default) the file's ixy, ixz, iyz are already the matrix's off-diagonal entries in
/// the structural frame; otherwise they are products of inertia and are negated. Body axes
/// flip x and z, which changes the sign of the xy and yz entries.
fn base_inertia(m: &super::aircraft::MassAst) -> [[f64; 3]; 3] {
    let [ixx, iyy, izz, ixy, ixz, iyz] = m.inertia;
    let s = if m.negated_crossproduct { 1.0 } else { -1.0 };
    let (jxy, jxz, jyz) = (-s * ixy, s * ixz, -s * iyz);
    [[ixx, jxy, jxz], [jxy, iyy, jyz], [jxz, jyz, izz]]
}
