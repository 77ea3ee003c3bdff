//! Scalar semantics of the `Un` and `Bin` ops with JSBSim's edge values (`un`, `bin`,
//! `sign`); twin of shaders/ops_scalar.wgsl (`un_*`, `bin_*`; `sign` is `sign1` of
//! shaders/common.wgsl).

use super::columns::{flag, truth};
use crate::fdm::ir::{BinFn, UnFn};

/// JSBSim `sign`: -1 for negative arguments, else 1.
#[inline]
pub fn sign(v: f32) -> f32 {
    if v < 0.0 {
        -1.0
    } else {
        1.0
    }
}

/// Unary function semantics (JSBSim's edge values: sqrt and logs of bad arguments give
/// -infinity).
#[inline]
pub fn un(f: UnFn, a: f32) -> f32 {
    match f {
        UnFn::Neg => -a,
        UnFn::Abs => a.abs(),
        UnFn::Sqrt => {
            if a < 0.0 {
                f32::NEG_INFINITY
            } else {
                a.sqrt()
            }
        }
        UnFn::Exp => a.exp(),
        UnFn::Ln => {
            if a <= 0.0 {
                f32::NEG_INFINITY
            } else {
                a.ln()
            }
        }
        UnFn::Log2 => {
            if a <= 0.0 {
                f32::NEG_INFINITY
            } else {
                a.log2()
            }
        }
        UnFn::Log10 => {
            if a <= 0.0 {
                f32::NEG_INFINITY
            } else {
                a.log10()
            }
        }
        UnFn::Sin => a.sin(),
        UnFn::Cos => a.cos(),
        UnFn::Tan => a.tan(),
        UnFn::Asin => a.asin(),
        UnFn::Acos => a.acos(),
        UnFn::Atan => a.atan(),
        UnFn::ToRad => a.to_radians(),
        UnFn::ToDeg => a.to_degrees(),
        UnFn::Floor => a.floor(),
        UnFn::Ceil => a.ceil(),
        UnFn::Integer => a.trunc(),
        UnFn::Fraction => a.fract(),
        UnFn::Sign => sign(a),
        UnFn::Not => flag(a == 0.0),
    }
}

/// Binary function semantics (a zero divisor gives +infinity, as JSBSim's HUGE_VAL).
#[inline]
pub fn bin(f: BinFn, a: f32, b: f32) -> f32 {
    match f {
        BinFn::Add => a + b,
        BinFn::Sub => a - b,
        BinFn::Mul => a * b,
        BinFn::Div => {
            if b == 0.0 {
                f32::INFINITY
            } else {
                a / b
            }
        }
        BinFn::Pow => a.powf(b),
        BinFn::Atan2 => a.atan2(b),
        BinFn::Min => a.min(b),
        BinFn::Max => a.max(b),
        BinFn::Fmod => {
            if b == 0.0 {
                f32::INFINITY
            } else {
                a % b
            }
        }
        BinFn::Mod => {
            let (ia, ib) = (a as i32, b as i32);
            if ib == 0 {
                f32::INFINITY
            } else {
                (ia % ib) as f32
            }
        }
        BinFn::RoundMultiple => {
            if b == 0.0 {
                a
            } else {
                (a / b).round() * b
            }
        }
        BinFn::Lt => flag(a < b),
        BinFn::Le => flag(a <= b),
        BinFn::Gt => flag(a > b),
        BinFn::Ge => flag(a >= b),
        BinFn::Eq => flag(a == b),
        BinFn::Ne => flag(a != b),
        BinFn::And => flag(truth(a) && truth(b)),
        BinFn::Or => flag(truth(a) || truth(b)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jsbsim_edge_values() {
        assert_eq!(bin(BinFn::Div, 1.0, 0.0), f32::INFINITY);
        assert_eq!(un(UnFn::Sqrt, -1.0), f32::NEG_INFINITY);
        assert_eq!(un(UnFn::Ln, 0.0), f32::NEG_INFINITY);
        assert_eq!(bin(BinFn::Mod, 7.9, 3.2), 1.0);
        assert_eq!(un(UnFn::Fraction, -2.25), -0.25);
        assert_eq!(un(UnFn::Integer, -2.75), -2.0);
    }
}
