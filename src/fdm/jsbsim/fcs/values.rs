//! Parameter values of components: a number or a property read (with an optional leading
//! '-'), optional child elements, and a component's output property name.

use super::super::function;
use super::super::xml::{self, Ctx};
use super::types::Param;
use crate::fdm::props::canonical;

/// The output property of a component named `name` (JSBSim: no '/' → "fcs/" + lower-case,
/// spaces to '-').
pub fn output_name(name: &str) -> String {
    if name.contains('/') {
        canonical(name)
    } else {
        format!("fcs/{}", name.trim().to_lowercase().replace(' ', "-"))
    }
}

/// Parses a parameter text.
pub fn param_text(c: &mut Ctx, n: roxmltree::Node, s: &str) -> Option<Param> {
    let s = s.trim();
    if s.is_empty() {
        c.err(n, "empty value");
        return None;
    }
    if let Some(v) = xml::parse_number(s) {
        return Some(Param::Const(v));
    }
    Some(Param::Prop(function::prop_ref(c, n, s)))
}

pub(super) fn param_child(c: &mut Ctx, n: roxmltree::Node, tag: &str) -> Option<Option<Param>> {
    match xml::child(n, tag) {
        Some(ch) => param_text(c, ch, &xml::text(ch)).map(Some),
        None => Some(None),
    }
}

pub(super) fn number_child(c: &mut Ctx, n: roxmltree::Node, tag: &str, default: f64) -> f64 {
    match xml::child(n, tag) {
        Some(ch) => {
            let t = xml::text(ch);
            xml::parse_number(&t).unwrap_or_else(|| {
                c.err(ch, format!("expected a number, found '{t}'"));
                default
            })
        }
        None => default,
    }
}
