//! Function expressions (`<function>` content) and tables: each operation of JSBSim's
//! function language as folded arithmetic or an op, random numbers, and tables with their
//! inputs located on shared breakpoint axes (a located input reused within a phase).

use super::super::function::{Expr, FnOp, Page, TableAst, TableData};
use super::super::xml::Loc;
use super::builder::{Builder, Phase, Val};
use crate::fdm::ir::{BinFn, Located, Op, Random, Slot, Table, UnFn};

impl Builder {
    pub(super) fn expr(&mut self, e: &Expr, phase: Phase) -> Val {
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

    /// A 3-D table: 2-D pages of `row` × `col` at the `page` input's breakpoints.
    fn cube(&mut self, row: Slot, col: Slot, page: Slot, breakpoints: &[f64], pages: &[Page], phase: Phase) -> Table {
        let f = |v: &[f64]| v.iter().map(|x| *x as f32).collect::<Vec<f32>>();
        let located = self.locate(page, breakpoints, phase);
        let pages = pages
            .iter()
            .map(|(r, c, d)| Table::D2 {
                row: self.locate(row, r, phase),
                col: self.locate(col, c, phase),
                cols: c.len() as u32,
                data: f(d),
            })
            .collect();
        Table::D3 { page: located, pages }
    }

    pub(super) fn table(&mut self, t: &TableAst, phase: Phase) -> Val {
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
            TableData::D3 { breakpoints, pages } => self.cube(inputs[0], inputs[1], inputs[2], breakpoints, pages, phase),
            TableData::D4 { breakpoints, cubes } => {
                let page = self.locate(inputs[3], breakpoints, phase);
                let pages = cubes.iter().map(|(bp, pg)| self.cube(inputs[0], inputs[1], inputs[2], bp, pg, phase)).collect();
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
}
