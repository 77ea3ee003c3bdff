//! WGSL literals of Rust values: exact hex-float `f32` literals ([`lit`]; ±∞ and NaN come
//! from the uniform block), lists of them, `u32`, optional slots (`NONE`), booleans and the
//! frame codes of forces.wgsl.

use super::super::layout::NONE;
use crate::fdm::ir::{Frame, Slot};

/// An exact WGSL f32 literal (hex float), or the uniform's ±∞/NaN.
pub fn lit(v: f32) -> String {
    if v.is_nan() {
        return "P.nan".into();
    }
    if v.is_infinite() {
        return if v > 0.0 { "pinf()".into() } else { "ninf()".into() };
    }
    if v == 0.0 {
        return if v.is_sign_negative() { "(-0.0f)".into() } else { "0.0f".into() };
    }
    let bits = v.to_bits();
    let sign = if bits >> 31 != 0 { "-" } else { "" };
    let exp = ((bits >> 23) & 0xff) as i32;
    let man = bits & 0x7f_ffff;
    let body = if exp == 0 { format!("0x0.{:06x}p-126f", man << 1) } else { format!("0x1.{:06x}p{}f", man << 1, exp - 127) };
    if sign.is_empty() {
        body
    } else {
        format!("(-{body})")
    }
}

pub(super) fn lits(v: &[f32]) -> String {
    v.iter().map(|x| lit(*x)).collect::<Vec<_>>().join(", ")
}

pub(super) fn u(v: u32) -> String {
    format!("{v}u")
}

pub(super) fn opt(s: Option<Slot>) -> String {
    u(s.unwrap_or(NONE))
}

pub(super) fn b(v: bool) -> &'static str {
    if v {
        "true"
    } else {
        "false"
    }
}

pub(super) fn frame_code(f: Frame) -> u32 {
    match f {
        Frame::Body => 0,
        Frame::Stability => 1,
        Frame::Wind => 2,
        Frame::Local => 3,
        Frame::Inertial => 4,
    }
}

#[cfg(test)]
mod tests {
    use super::lit;

    #[test]
    fn hex_literals_are_exact() {
        assert_eq!(lit(1.0), "0x1.000000p0f");
        assert_eq!(lit(-2.5), "(-0x1.400000p1f)");
        assert_eq!(lit(f32::INFINITY), "pinf()");
        assert_eq!(lit(f32::from_bits(1)), "0x0.000002p-126f");
    }
}
