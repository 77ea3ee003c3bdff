//! The lowering state ([`Builder`]): slot allocation (public properties, internal state,
//! temporaries, shared constants), name resolution of property reads, named functions
//! evaluated once per phase, and assignment into a slot.

use super::super::function::{FunctionAst, PropRef};
use super::super::xml::Loc;
use crate::error::LoadIssue;
use crate::fdm::ir::{Located, Op, Slot, SlotInfo, Table, UnFn};
use crate::fdm::props::{self, Access};
use std::collections::{HashMap, HashSet};

/// Which model a function or component belongs to (its evaluation phase).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(super) enum Phase {
    Fcs,
    Propulsion,
    Aero,
}

/// A value during lowering: a number known at load, or a slot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Val {
    K(f64),
    S(Slot),
}

/// The lowering state: the slots and names so far, tables and axes, the functions and
/// their per-phase memo, and the ops of the phase being lowered.
pub(super) struct Builder {
    pub(super) slots: Vec<SlotInfo>,
    pub(super) by_name: HashMap<String, Slot>,
    pub(super) consts: HashMap<u64, Slot>,
    pub(super) tables: Vec<Table>,
    pub(super) axes: Vec<Vec<f32>>,
    pub(super) axis_ids: HashMap<Vec<u32>, u32>,
    /// Located inputs reusable within the current phase (not in the FCS, where inputs change).
    pub(super) located: HashMap<(Slot, u32), Located>,
    /// Common subexpressions of the current phase: (op, f, a, b) → result slot. Only in phases
    /// where nothing rewrites an input between two uses (propulsion and aerodynamics).
    pub(super) cse: HashMap<(u8, u8, Slot, Slot), Slot>,
    pub(super) cse_on: bool,
    pub(super) functions: HashMap<String, (FunctionAst, Phase)>,
    pub(super) memo: HashMap<String, Slot>,
    pub(super) evaluating: HashSet<String>,
    pub(super) ops: Vec<Op>,
    pub(super) issues: Vec<LoadIssue>,
    pub(super) random_streams: u32,
    /// Host properties: names the host (the command line's `--init-prop`, a config's
    /// `init_props`) sets, which a read may resolve to when no file defines them.
    pub(super) host: HashSet<String>,
    /// The host properties a read defined, in the order first read.
    pub(super) host_defined: Vec<String>,
    /// A read resolved to an orbital element (`orbital/*`).
    pub(super) reads_orbital: bool,
    /// For each built-in slot, whether a read resolved to it.
    pub(super) builtin_reads: Vec<bool>,
}

impl Builder {
    pub(super) fn new() -> Self {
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
            host: HashSet::new(),
            host_defined: Vec::new(),
            reads_orbital: false,
            builtin_reads: vec![false; props::NAMES.len()],
        };
        for (i, name) in props::NAMES.iter().enumerate() {
            s.slots.push(SlotInfo { name: name.to_string(), init: props::DEFAULTS[i], public: true, constant: false });
            s.by_name.insert(name.to_string(), i as Slot);
        }
        s
    }

    /// Registers (or finds) a public property slot.
    pub(super) fn define(&mut self, name: &str, init: f64) -> Slot {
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
    pub(super) fn internal(&mut self, what: &str, init: f32) -> Slot {
        let s = self.slots.len() as Slot;
        self.slots.push(SlotInfo { name: format!("ftma/{what}/{s}"), init, public: false, constant: false });
        s
    }

    pub(super) fn temp(&mut self) -> Slot {
        self.internal("tmp", 0.0)
    }

    pub(super) fn konst(&mut self, v: f64) -> Slot {
        let key = (v as f32).to_bits() as u64;
        if let Some(&s) = self.consts.get(&key) {
            return s;
        }
        let s = self.slots.len() as Slot;
        self.slots.push(SlotInfo { name: format!("ftma/const/{v}"), init: v as f32, public: false, constant: true });
        self.consts.insert(key, s);
        s
    }

    pub(super) fn slot_of(&mut self, v: Val) -> Slot {
        match v {
            Val::K(k) => self.konst(k),
            Val::S(s) => s,
        }
    }

    pub(super) fn set_init(&mut self, s: Slot, v: f64) {
        self.slots[s as usize].init = v as f32;
    }

    pub(super) fn issue(&mut self, loc: &Loc, msg: impl Into<String>) {
        self.issues.push(loc.issue(msg));
    }

    /// Resolves a property read in `phase`.
    pub(super) fn read(&mut self, r: &PropRef, phase: Phase) -> Val {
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

    pub(super) fn read_name(&mut self, name: &str, loc: &Loc, phase: Phase) -> Val {
        if self.functions.contains_key(name) {
            return Val::S(self.eval_function(name, phase));
        }
        if let Some(&s) = self.by_name.get(name) {
            self.reads_orbital |= crate::fdm::orbit::SLOTS.contains(&s);
            if let Some(r) = self.builtin_reads.get_mut(s as usize) {
                *r = true;
            }
            return Val::S(s);
        }
        if self.host.contains(name) {
            // As in JSBSim, where a property the host creates before the run exists for the
            // aircraft's functions (FlightGear's controls, say).
            self.host_defined.push(name.to_string());
            return Val::S(self.define(name, 0.0));
        }
        self.issue(
            loc,
            format!("unknown property '{name}' (not a JSBSim built-in, nor defined by this aircraft; a host property is defined with --init-prop {name}=VALUE)"),
        );
        // Define it so later reads do not repeat the issue.
        Val::S(self.define(name, 0.0))
    }

    /// Evaluates a named function in `phase` (once per phase) and returns its slot.
    pub(super) fn eval_function(&mut self, name: &str, phase: Phase) -> Slot {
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
    pub(super) fn assign(&mut self, out: Slot, v: Val) {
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

    /// Checks that a component may write `name`.
    pub(super) fn check_writable(&mut self, name: &str, loc: &Loc) {
        if let Some(i) = props::builtin(name) {
            if props::ACCESS[i as usize] == Access::Computed {
                self.issue(loc, format!("'{name}' is computed by the simulation and cannot be written"));
            }
        }
    }

    /// Slots a component writes (its outputs and internal state), for channel gating.
    pub(super) fn written_since(&self, start: usize) -> Vec<Slot> {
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
