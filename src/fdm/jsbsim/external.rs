//! `<external_reactions>` parsed into plain structs: each `<force>` and `<moment>` as
//! JSBSim 1.3.3's FGExternalReactions and FGExternalForce read them (a force: a magnitude,
//! the `<function>` or the property `external_reactions/NAME/magnitude`, times the direction
//! `NAME/x`, `y`, `z`, at a structural `<location>`; a moment: a magnitude, the function or
//! `NAME/magnitude-lbsft`, times the direction `NAME/l`, `m`, `n`, with no location), and the
//! section's `<property>` declarations.

use super::fcs;
use super::function::{self, FunctionAst};
use super::xml::{self, Ctx};
use crate::fdm::ir::{ExternalKind, Frame};
use crate::fdm::props::canonical;

/// An external force or moment as read.
#[derive(Debug, Clone, PartialEq)]
pub struct ExternalAst {
    pub name: String,
    pub kind: ExternalKind,
    pub frame: Frame,
    /// Structural location (in); forces only (a moment has none).
    pub location: [f64; 3],
    /// The direction as written, normalised at load (JSBSim's `Normalize`; a zero vector
    /// stays zero).
    pub direction: [f64; 3],
    /// The magnitude's `<function>`; without one the magnitude is a property.
    pub function: Option<FunctionAst>,
}

/// FGExternalForce's frame: the attribute exactly as JSBSim compares it (case-sensitive);
/// a missing or other value is the body frame (JSBSim says so on the console and goes on).
fn frame_of(attr: Option<&str>) -> Frame {
    match attr {
        Some("LOCAL") => Frame::Local,
        Some("WIND") => Frame::Wind,
        Some("INERTIAL") => Frame::Inertial,
        _ => Frame::Body,
    }
}

fn normalised(v: [f64; 3]) -> [f64; 3] {
    let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    if n > 0.0 {
        v.map(|x| x / n)
    } else {
        v
    }
}

fn parse_one(c: &mut Ctx, e: roxmltree::Node, kind: ExternalKind) -> ExternalAst {
    let name = e.attribute("name").unwrap_or("").to_string();
    let location = match kind {
        ExternalKind::Force => xml::child(e, "location").map(|l| xml::triple(c, l, ["x", "y", "z"], "IN", "IN")).unwrap_or([0.0; 3]),
        ExternalKind::Moment => [0.0; 3],
    };
    // JSBSim reads the direction with FindElementTripletConvertTo("IN"): a unit would scale
    // it, and the normalisation undoes any scale.
    let direction = xml::child(e, "direction").map(|d| normalised(xml::triple(c, d, ["x", "y", "z"], "IN", "IN"))).unwrap_or([0.0; 3]);
    let function = xml::child(e, "function").and_then(|f| function::parse_function(c, f, None));
    ExternalAst { name, kind, frame: frame_of(e.attribute("frame")), location, direction, function }
}

/// Parses `<external_reactions>`: its forces and moments, and its property declarations.
pub fn parse_external(c: &mut Ctx, n: roxmltree::Node) -> (Vec<ExternalAst>, Vec<fcs::Declared>) {
    let mut forces = Vec::new();
    let mut moments = Vec::new();
    let mut declared = Vec::new();
    for e in xml::elements(n) {
        match e.tag_name().name() {
            "force" => forces.push(parse_one(c, e, ExternalKind::Force)),
            "moment" => moments.push(parse_one(c, e, ExternalKind::Moment)),
            "property" => declared.push(fcs::Declared {
                name: canonical(&xml::text(e)),
                value: e.attribute("value").and_then(xml::parse_number).unwrap_or(0.0),
                loc: c.loc(e),
            }),
            "documentation" | "description" => {}
            other => c.err(e, format!("unsupported element <{other}> in <external_reactions>")),
        }
    }
    // FGExternalReactions loads every force, then every moment.
    forces.extend(moments);
    (forces, declared)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_are_read_as_jsbsim_compares_them() {
        assert_eq!(frame_of(Some("INERTIAL")), Frame::Inertial);
        assert_eq!(frame_of(Some("LOCAL")), Frame::Local);
        // JSBSim compares case-sensitively and falls back to the body frame.
        assert_eq!(frame_of(Some("local")), Frame::Body);
        assert_eq!(frame_of(Some("STABILITY")), Frame::Body);
        assert_eq!(frame_of(None), Frame::Body);
    }
}
