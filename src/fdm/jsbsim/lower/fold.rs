//! Constant folding and common subexpressions: `un`/`bin`/`chain` fold operations on
//! numbers known at load (and the identities x·1, x+0, x−0), reuse an equal operation of the
//! current phase where nothing rewrites its inputs in between, and emit an op otherwise.

use super::builder::{Builder, Val};
use crate::fdm::ir::{BinFn, Op, UnFn};

impl Builder {
    pub(super) fn un(&mut self, f: UnFn, a: Val) -> Val {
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

    pub(super) fn bin(&mut self, f: BinFn, a: Val, b: Val) -> Val {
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

    pub(super) fn chain(&mut self, f: BinFn, args: Vec<Val>) -> Val {
        let mut it = args.into_iter();
        let first = it.next().unwrap_or(Val::K(0.0));
        it.fold(first, |acc, v| self.bin(f, acc, v))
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
