//! `<buoyant_forces>` parsed into plain structs, as JSBSim 1.3.3's FGBuoyantForces,
//! FGGasCell and FGBallonet read them: each `<gas_cell type="HYDROGEN|HELIUM|AIR">` with its
//! structural `<location>`, its shape (`x|y|z_radius`, `x|y|z_width`, ft), `max_overpressure`
//! (psf), `valve_coefficient` (ft⁴·s/slug), `fullness`, the `<heat>` functions (lbs·ft/s)
//! and its `<ballonet>`s (the same elements and a `<blower_input>` function, ft³/s); and the
//! section's `<property>` declarations.

use super::fcs;
use super::function::{self, FunctionAst};
use super::xml::{self, Ctx};
use crate::fdm::props::canonical;

/// The lifting gas (FGGasCell's type; an unknown type is JSBSim's `ttUNKNOWN`, which
/// behaves as air).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Gas {
    Hydrogen,
    Helium,
    Air,
}

/// The envelope common to a gas cell and a ballonet.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvelopeAst {
    /// Structural location (in).
    pub location: [f64; 3],
    /// Radii (ft), x, y, z; zero where absent.
    pub radius: [f64; 3],
    /// Widths (ft), x, y, z; zero where absent.
    pub width: [f64; 3],
    /// Relief pressure above ambient (psf).
    pub max_overpressure: f64,
    /// Valve coefficient (ft⁴·s/slug), at least 0.
    pub valve_coefficient: f64,
    /// Initial fullness (0..1); None when absent or negative (JSBSim warns and ignores it).
    pub fullness: Option<f64>,
    /// The `<heat>` functions (lbs·ft/s each).
    pub heat: Vec<FunctionAst>,
}

/// A ballonet inside a gas cell.
#[derive(Debug, Clone, PartialEq)]
pub struct BallonetAst {
    pub envelope: EnvelopeAst,
    /// The `<blower_input>` function (ft³/s of air blown in).
    pub blower: Option<FunctionAst>,
}

/// One gas cell.
#[derive(Debug, Clone, PartialEq)]
pub struct GasCellAst {
    pub gas: Gas,
    pub envelope: EnvelopeAst,
    pub ballonets: Vec<BallonetAst>,
}

fn parse_envelope(c: &mut Ctx, e: roxmltree::Node, what: &str) -> EnvelopeAst {
    let location = match xml::child(e, "location") {
        Some(l) => xml::triple(c, l, ["x", "y", "z"], "IN", "IN"),
        None => {
            c.err(e, format!("no <location> for this {what} (JSBSim: fatal error)"));
            [0.0; 3]
        }
    };
    let axis = |c: &mut Ctx, tag: &str| xml::child_number(c, e, tag, "FT", "FT").unwrap_or(0.0);
    let radius = [axis(c, "x_radius"), axis(c, "y_radius"), axis(c, "z_radius")];
    let width = [axis(c, "x_width"), axis(c, "y_width"), axis(c, "z_width")];
    let given = |k: usize| {
        xml::child(e, ["x_radius", "y_radius", "z_radius"][k]).is_some() || xml::child(e, ["x_width", "y_width", "z_width"][k]).is_some()
    };
    if !(given(0) && given(1) && given(2)) {
        c.err(e, format!("the {what}'s shape must be given (a radius or width on each axis)"));
    }
    let max_overpressure = xml::child_number(c, e, "max_overpressure", "LBS/FT2", "LBS/FT2").unwrap_or(0.0);
    let valve_coefficient = xml::child_number(c, e, "valve_coefficient", "FT4*SEC/SLUG", "FT4*SEC/SLUG").unwrap_or(0.0).max(0.0);
    let fullness = xml::child(e, "fullness").and_then(|f| xml::parse_number(&xml::text(f))).filter(|f| *f >= 0.0);
    let heat = xml::child(e, "heat")
        .map(|h| xml::children(h, "function").filter_map(|f| function::parse_function(c, f, None)).collect())
        .unwrap_or_default();
    EnvelopeAst { location, radius, width, max_overpressure, valve_coefficient, fullness, heat }
}

const KNOWN: &[&str] = &[
    "location",
    "x_radius",
    "y_radius",
    "z_radius",
    "x_width",
    "y_width",
    "z_width",
    "max_overpressure",
    "valve_coefficient",
    "fullness",
    "heat",
    "documentation",
    "description",
];

fn check_children(c: &mut Ctx, e: roxmltree::Node, extra: &str, what: &str) {
    for ch in xml::elements(e) {
        let t = ch.tag_name().name();
        if !KNOWN.contains(&t) && t != extra {
            c.err(ch, format!("unsupported element <{t}> in <{what}>"));
        }
    }
}

fn gas_cell(c: &mut Ctx, e: roxmltree::Node) -> GasCellAst {
    let gas = match e.attribute("type") {
        Some("HYDROGEN") => Gas::Hydrogen,
        Some("HELIUM") => Gas::Helium,
        _ => Gas::Air,
    };
    check_children(c, e, "ballonet", "gas_cell");
    let envelope = parse_envelope(c, e, "gas cell");
    let ballonets = xml::children(e, "ballonet")
        .map(|b| {
            check_children(c, b, "blower_input", "ballonet");
            let envelope = parse_envelope(c, b, "ballonet");
            let blower =
                xml::child(b, "blower_input").and_then(|bi| xml::child(bi, "function")).and_then(|f| function::parse_function(c, f, None));
            BallonetAst { envelope, blower }
        })
        .collect();
    GasCellAst { gas, envelope, ballonets }
}

/// Parses `<buoyant_forces>`: its gas cells and its property declarations.
pub fn parse_buoyant_forces(c: &mut Ctx, n: roxmltree::Node) -> (Vec<GasCellAst>, Vec<fcs::Declared>) {
    let mut cells = Vec::new();
    let mut declared = Vec::new();
    for e in xml::elements(n) {
        match e.tag_name().name() {
            "gas_cell" => cells.push(gas_cell(c, e)),
            "property" => declared.push(fcs::Declared {
                name: canonical(&xml::text(e)),
                value: e.attribute("value").and_then(xml::parse_number).unwrap_or(0.0),
                loc: c.loc(e),
            }),
            "documentation" | "description" | "limitation" => {}
            other => c.err(e, format!("unsupported element <{other}> in <buoyant_forces>")),
        }
    }
    (cells, declared)
}
