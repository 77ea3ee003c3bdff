//! The sections of an aircraft file other than systems (metrics, mass balance, ground and
//! external reactions, propulsion, aerodynamics) parsed into plain structs.

use super::fcs;
use super::function::{self, FunctionAst};
use super::xml::{self, Ctx, Loc};
use crate::fdm::ir::{Frame, Metrics};
use crate::fdm::props::canonical;

/// `<mass_balance>` as read.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MassAst {
    pub empty_weight: f64,
    pub cg: [f64; 3],
    /// ixx, iyy, izz, ixy, ixz, iyz as written (slug*ft²).
    pub inertia: [f64; 6],
    pub negated_crossproduct: bool,
    pub point_masses: Vec<PointMassAst>,
}

/// A point mass as read.
#[derive(Debug, Clone, PartialEq)]
pub struct PointMassAst {
    pub name: String,
    pub weight: f64,
    pub location: [f64; 3],
    /// Own inertia (slug*ft², diagonal) from `<form>`, at `weight`.
    pub own_inertia: [f64; 3],
}

/// A tank as read.
#[derive(Debug, Clone, PartialEq)]
pub struct TankAst {
    pub location: [f64; 3],
    pub capacity: f64,
    pub contents: f64,
    pub unusable: f64,
    pub priority: u32,
    /// Fuel density (lbs/gal; JSBSim's default 6.6), from `<density>`.
    pub density: f64,
    /// `type="OXIDIZER"` (else FUEL).
    pub oxidizer: bool,
    /// `<radius>` (in; 0 when absent) and `<inertia_factor>` (default 1).
    pub radius: f64,
    pub inertia_factor: f64,
    /// A solid propellant's `<grain_config>`.
    pub grain: Option<GrainAst>,
}

/// A solid propellant grain (`<grain_config type="CYLINDRICAL|ENDBURNING">`).
#[derive(Debug, Clone, PartialEq)]
pub struct GrainAst {
    /// Burns from a bore outward (CYLINDRICAL), else from its end (ENDBURNING).
    pub cylindrical: bool,
    /// `<length>` and `<bore_diameter>` (in; 0 when absent).
    pub length: f64,
    pub bore_diameter: f64,
}

/// Numbers of a `<turbine_engine>` file (JSBSim defaults where absent).
#[derive(Debug, Clone, PartialEq)]
pub struct TurbineAst {
    pub name: String,
    pub numbers: std::collections::BTreeMap<String, f64>,
    /// The engine file's functions, names made full (propulsion/engine[i]/NAME).
    pub functions: Vec<FunctionAst>,
    pub tsfc_fn: Option<FunctionAst>,
    pub atsfc_fn: Option<FunctionAst>,
}

/// An engine file as read.
#[derive(Debug, Clone, PartialEq)]
pub enum EngineFileAst {
    Turbine(Box<TurbineAst>),
    Piston(super::engine_files::PistonAst),
    Turboprop(super::engine_files::TurbopropAst),
    Rocket(super::rocket_file::RocketAst),
    Electric(super::rocket_file::ElectricAst),
    Bldc(super::rocket_file::BldcAst),
}

impl EngineFileAst {
    /// The engine's name (`name` attribute of its root).
    pub fn name(&self) -> &str {
        match self {
            EngineFileAst::Turbine(t) => &t.name,
            EngineFileAst::Piston(p) => &p.name,
            EngineFileAst::Turboprop(t) => &t.name,
            EngineFileAst::Rocket(r) => &r.name,
            EngineFileAst::Electric(e) => &e.name,
            EngineFileAst::Bldc(m) => &m.name,
        }
    }

    /// The file's functions (engine tables and pre/post functions), names made full.
    pub fn functions(&self) -> &[FunctionAst] {
        match self {
            EngineFileAst::Turbine(t) => &t.functions,
            EngineFileAst::Piston(p) => &p.functions,
            EngineFileAst::Turboprop(t) => &t.functions,
            EngineFileAst::Rocket(r) => &r.functions,
            EngineFileAst::Electric(e) => &e.functions,
            EngineFileAst::Bldc(m) => &m.functions,
        }
    }
}

/// An engine instance as read.
#[derive(Debug, Clone, PartialEq)]
pub struct EngineAst {
    pub file: EngineFileAst,
    /// The propeller, when the thruster is one (else `direct`).
    pub propeller: Option<super::engine_files::PropellerAst>,
    /// A nozzle thruster's exit area (ft²), when the thruster is one.
    pub nozzle_area: Option<f64>,
    /// The thruster's `<sense>` (±1, default 1) and `<p_factor>` (default 0).
    pub sense: f64,
    pub p_factor: f64,
    pub feeds: Vec<u32>,
    pub thruster_location: [f64; 3],
    pub thruster_orient: [f64; 3],
    pub loc: Loc,
}

/// One `<axis>` as read.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisAst {
    pub name: String,
    pub frame: Option<Frame>,
    pub functions: Vec<FunctionAst>,
    pub loc: Loc,
}

/// `<aerodynamics>` as read.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AeroAst {
    pub declared: Vec<fcs::Declared>,
    pub functions: Vec<FunctionAst>,
    pub axes: Vec<AxisAst>,
    pub alpha_limits: Option<[f64; 2]>,
    pub hysteresis: Option<[f64; 2]>,
    /// `<aero_ref_pt_shift_x>`: the function of the reference point's shift aft, in chords.
    pub rp_shift: Option<FunctionAst>,
}

/// Parses `<metrics>`.
pub fn parse_metrics(c: &mut Ctx, n: roxmltree::Node) -> Metrics {
    let mut m = Metrics::default();
    for e in xml::elements(n) {
        let tag = e.tag_name().name();
        let v = |c: &mut Ctx, du: &str, tu: &str| xml::number_in(c, e, du, tu).unwrap_or(0.0);
        match tag {
            "wingarea" => m.wing_area = v(c, "FT2", "FT2"),
            "wingspan" => m.wing_span = v(c, "FT", "FT"),
            "chord" => m.chord = v(c, "FT", "FT"),
            // JSBSim reads an incidence without a unit attribute as radians.
            "wing_incidence" => m.wing_incidence = v(c, "RAD", "RAD"),
            "htailarea" => m.htail_area = v(c, "FT2", "FT2"),
            "htailarm" => m.htail_arm = v(c, "FT", "FT"),
            "vtailarea" => m.vtail_area = v(c, "FT2", "FT2"),
            "vtailarm" => m.vtail_arm = v(c, "FT", "FT"),
            "location" => {
                let p = xml::triple(c, e, ["x", "y", "z"], "IN", "IN");
                match e.attribute("name") {
                    Some("AERORP") => m.aero_rp = p,
                    Some("EYEPOINT") => m.eyepoint = p,
                    Some("VRP") => m.vrp = p,
                    other => c.err(e, format!("unknown metrics location {other:?} (AERORP, EYEPOINT, VRP)")),
                }
            }
            "documentation" | "description" => {}
            other => c.err(e, format!("unsupported element <{other}> in <metrics>")),
        }
    }
    m
}

/// Parses `<mass_balance>`.
pub fn parse_mass(c: &mut Ctx, n: roxmltree::Node) -> MassAst {
    let mut m =
        MassAst { negated_crossproduct: n.attribute("negated_crossproduct_inertia").is_none_or(|v| v != "false"), ..Default::default() };
    for e in xml::elements(n) {
        let tag = e.tag_name().name();
        let idx = ["ixx", "iyy", "izz", "ixy", "ixz", "iyz"].iter().position(|t| *t == tag);
        if let Some(i) = idx {
            m.inertia[i] = xml::number_in(c, e, "SLUG*FT2", "SLUG*FT2").unwrap_or(0.0);
            if i < 3 && m.inertia[i] < 0.0 {
                c.err(e, format!("{tag} {} slug*ft2 must not be negative (a moment of inertia)", m.inertia[i]));
            }
            continue;
        }
        match tag {
            "emptywt" => {
                let w = xml::number_in(c, e, "LBS", "LBS");
                if let Some(w) = w.filter(|w| *w <= 0.0) {
                    c.err(e, format!("empty weight {w} lbs must be positive"));
                }
                m.empty_weight = w.unwrap_or(0.0);
            }
            "location" => m.cg = xml::triple(c, e, ["x", "y", "z"], "IN", "IN"),
            "pointmass" => {
                let weight = xml::child_number(c, e, "weight", "LBS", "LBS").unwrap_or(0.0);
                let location = xml::child(e, "location").map(|l| xml::triple(c, l, ["x", "y", "z"], "IN", "IN")).unwrap_or([0.0; 3]);
                let own_inertia = match xml::child(e, "form") {
                    Some(f) => form_inertia(c, f, weight),
                    None => [0.0; 3],
                };
                m.point_masses.push(PointMassAst { name: e.attribute("name").unwrap_or("").to_string(), weight, location, own_inertia });
            }
            "documentation" | "description" => {}
            other => c.err(e, format!("unsupported element <{other}> in <mass_balance>")),
        }
    }
    m
}

/// Own inertia of a point mass from its `<form shape=...>` (standard rigid-body formulas).
fn form_inertia(c: &mut Ctx, f: roxmltree::Node, weight_lbs: f64) -> [f64; 3] {
    let mass = weight_lbs / 32.174_048_556_430_45;
    let r = xml::child_number(c, f, "radius", "FT", "FT").unwrap_or(0.0);
    let l = xml::child_number(c, f, "length", "FT", "FT").unwrap_or(0.0);
    match f.attribute("shape").unwrap_or("") {
        "tube" => {
            let ixx = mass * r * r;
            let iyy = mass * (6.0 * r * r + l * l) / 12.0;
            [ixx, iyy, iyy]
        }
        "cylinder" | "solid cylinder" => {
            let ixx = 0.5 * mass * r * r;
            let iyy = mass * (3.0 * r * r + l * l) / 12.0;
            [ixx, iyy, iyy]
        }
        "sphere" => [2.0 / 3.0 * mass * r * r; 3],
        "ball" => [0.4 * mass * r * r; 3],
        other => {
            c.err(f, format!("unknown point-mass shape '{other}' (tube, cylinder, solid cylinder, sphere, ball)"));
            [0.0; 3]
        }
    }
}

/// Names of the contacts of `<ground_reactions>` (they are read, not simulated), with
/// whether each is a gear unit (BOGEY) rather than structure.
pub fn parse_contacts(n: roxmltree::Node) -> Vec<(String, bool)> {
    xml::children(n, "contact")
        .map(|e| (e.attribute("name").unwrap_or("").to_string(), e.attribute("type").is_none_or(|t| t == "BOGEY")))
        .collect()
}

/// An aerodynamic axis's frame (BODY, STABILITY or WIND).
fn parse_frame(c: &mut Ctx, e: roxmltree::Node, attr: Option<&str>) -> Option<Frame> {
    match attr.map(|s| s.to_ascii_uppercase()) {
        None => None,
        Some(s) if s == "BODY" => Some(Frame::Body),
        Some(s) if s == "STABILITY" => Some(Frame::Stability),
        Some(s) if s == "WIND" => Some(Frame::Wind),
        Some(s) => {
            c.err(e, format!("unsupported frame '{s}'"));
            None
        }
    }
}

/// Parses a `<tank>`.
pub fn parse_tank(c: &mut Ctx, e: roxmltree::Node) -> TankAst {
    if e.attribute("type").is_some_and(|t| t != "FUEL" && t != "OXIDIZER") {
        c.err(e, format!("unsupported tank type '{}'", e.attribute("type").unwrap_or("")));
    }
    let grain = xml::child(e, "grain_config").and_then(|g| parse_grain(c, g));
    let capacity = xml::child_number(c, e, "capacity", "LBS", "LBS").unwrap_or(0.0);
    let contents = xml::child_number(c, e, "contents", "LBS", "LBS").unwrap_or(0.0);
    let unusable = xml::child_number(c, e, "unusable", "LBS", "LBS").unwrap_or(0.0);
    let priority = xml::child(e, "priority").and_then(|p| xml::parse_number(&xml::text(p))).map(|p| p as u32).unwrap_or(1);
    let density = match xml::child(e, "density") {
        Some(d) if d.attribute("unit").is_none_or(|u| u.eq_ignore_ascii_case("LBS/GAL")) => xml::parse_number(&xml::text(d)).unwrap_or(6.6),
        Some(d) => {
            c.err(d, format!("unit '{}' on <density>: give LBS/GAL", d.attribute("unit").unwrap_or("")));
            6.6
        }
        None => 6.6,
    };
    let location = xml::child(e, "location").map(|l| xml::triple(c, l, ["x", "y", "z"], "IN", "IN")).unwrap_or([0.0; 3]);
    // JSBSim refuses contents above the capacity (swapped, it guesses).
    if capacity < 0.0 {
        c.err(e, format!("capacity {capacity} lbs must not be negative"));
    }
    if contents < 0.0 {
        c.err(e, format!("contents {contents} lbs must not be negative"));
    } else if contents > capacity.max(0.0) {
        c.err(e, format!("contents {contents} lbs exceed the capacity {capacity} lbs (swapped?)"));
    }
    let oxidizer = e.attribute("type") == Some("OXIDIZER");
    let radius = xml::child_number(c, e, "radius", "IN", "IN").unwrap_or(0.0);
    let inertia_factor = xml::child(e, "inertia_factor").and_then(|f| xml::parse_number(&xml::text(f))).unwrap_or(1.0);
    if let Some(g) = &grain {
        if g.cylindrical && radius <= g.bore_diameter / 2.0 {
            c.err(e, format!("the grain's bore diameter {} in must be below its diameter {} in", g.bore_diameter, 2.0 * radius));
        }
        if !g.cylindrical && radius <= 0.0 {
            c.err(e, "an end-burning grain needs a <radius> above 0");
        }
    }
    TankAst {
        location,
        capacity,
        contents: contents.min(capacity.max(contents)),
        unusable,
        priority,
        density,
        oxidizer,
        radius,
        inertia_factor,
        grain,
    }
}

/// Parses a `<grain_config>`; the FUNCTION grain (inertias given as functions) is refused.
fn parse_grain(c: &mut Ctx, g: roxmltree::Node) -> Option<GrainAst> {
    let cylindrical = match g.attribute("type") {
        Some("CYLINDRICAL") => true,
        Some("ENDBURNING") => false,
        other => {
            c.err(g, format!("unsupported grain type '{}' (CYLINDRICAL or ENDBURNING)", other.unwrap_or("")));
            return None;
        }
    };
    let length = xml::child_number(c, g, "length", "IN", "IN").unwrap_or(0.0);
    let bore_diameter = xml::child_number(c, g, "bore_diameter", "IN", "IN").unwrap_or(0.0);
    if cylindrical && length <= 0.0 {
        c.err(g, "a cylindrical grain needs a <length> above 0");
    }
    Some(GrainAst { cylindrical, length, bore_diameter })
}

/// Element names a turbine file may hold as numbers.
const TURBINE_NUMBERS: &[&str] = &[
    "milthrust",
    "maxthrust",
    "bypassratio",
    "bleed",
    "tsfc",
    "atsfc",
    "idlen1",
    "idlen2",
    "maxn1",
    "maxn2",
    "ignitionn1",
    "ignitionn2",
    "n1spinup",
    "n2spinup",
    "n1startrate",
    "n2startrate",
    "n1spindown",
    "n2spindown",
    "augmented",
    "augmethod",
    "injected",
    "injection-time",
    "injection-N1-inc",
    "injection-N2-inc",
    "disable-windmill",
];

/// Parses a `<turbine_engine>` root for engine number `index`.
pub fn parse_turbine(c: &mut Ctx, n: roxmltree::Node, index: usize) -> TurbineAst {
    let mut t = TurbineAst {
        name: n.attribute("name").unwrap_or("").to_string(),
        numbers: Default::default(),
        functions: Vec::new(),
        tsfc_fn: None,
        atsfc_fn: None,
    };
    let prefix = if index == 0 { "propulsion/engine".to_string() } else { format!("propulsion/engine[{index}]") };
    for e in xml::elements(n) {
        let tag = e.tag_name().name();
        if tag == "function" {
            if let Some(mut f) = function::parse_function(c, e, Some(index)) {
                let base = f.name.clone().unwrap_or_default();
                if base == "tsfc" || base == "atsfc" || base == "TSFC" || base == "ATSFC" {
                    if base.eq_ignore_ascii_case("tsfc") {
                        t.tsfc_fn = Some(f);
                    } else {
                        t.atsfc_fn = Some(f);
                    }
                    continue;
                }
                if !base.contains('/') {
                    f.name = Some(format!("{prefix}/{base}"));
                }
                t.functions.push(f);
            }
            continue;
        }
        if (tag == "tsfc" || tag == "atsfc") && xml::child(e, "function").is_some() {
            if let Some(f) = xml::child(e, "function").and_then(|fe| function::parse_function(c, fe, Some(index))) {
                let f = FunctionAst { name: Some(format!("{prefix}/{tag}")), ..f };
                if tag == "tsfc" {
                    t.tsfc_fn = Some(f);
                } else {
                    t.atsfc_fn = Some(f);
                }
            }
            continue;
        }
        if TURBINE_NUMBERS.contains(&tag) {
            let s = xml::text(e);
            match xml::parse_number(&s) {
                Some(v) => {
                    let unit = e.attribute("unit");
                    let v = match (tag, unit) {
                        ("milthrust" | "maxthrust", Some(u)) => {
                            v * xml::unit_factor(u, "LBS").or(xml::unit_factor(u, "LBF")).unwrap_or(1.0)
                        }
                        _ => v,
                    };
                    // JSBSim reads the first element of a name; a repeated one is ignored.
                    t.numbers.entry(tag.to_string()).or_insert(v);
                }
                None => c.err(e, format!("expected a number, found '{s}'")),
            }
            continue;
        }
        match tag {
            "documentation" | "description" => {}
            other => c.err(e, format!("unsupported element <{other}> in <turbine_engine>")),
        }
    }
    t
}

/// Parses `<aerodynamics>`.
pub fn parse_aero(c: &mut Ctx, n: roxmltree::Node) -> AeroAst {
    let mut a = AeroAst::default();
    for e in xml::elements(n) {
        match e.tag_name().name() {
            "function" => {
                if let Some(f) = function::parse_function(c, e, None) {
                    a.functions.push(f);
                }
            }
            "property" => a.declared.push(fcs::Declared {
                name: canonical(&xml::text(e)),
                value: e.attribute("value").and_then(xml::parse_number).unwrap_or(0.0),
                loc: c.loc(e),
            }),
            "axis" => {
                let name = e.attribute("name").unwrap_or("").to_ascii_uppercase();
                let frame = parse_frame(c, e, e.attribute("frame"));
                let mut functions = Vec::new();
                for f in xml::elements(e) {
                    match f.tag_name().name() {
                        "function" => {
                            if let Some(fa) = function::parse_function(c, f, None) {
                                functions.push(fa);
                            }
                        }
                        "documentation" | "description" => {}
                        other => c.err(f, format!("unsupported element <{other}> in <axis>")),
                    }
                }
                a.axes.push(AxisAst { name, frame, functions, loc: c.loc(e) });
            }
            "alphalimits" => {
                let unit = e.attribute("unit").unwrap_or("RAD").to_string();
                let k = xml::unit_factor(&unit, "RAD").unwrap_or(1.0);
                let mn = xml::child(e, "min").and_then(|m| xml::parse_number(&xml::text(m))).unwrap_or(0.0);
                let mx = xml::child(e, "max").and_then(|m| xml::parse_number(&xml::text(m))).unwrap_or(0.0);
                a.alpha_limits = Some([mn * k, mx * k]);
            }
            "hysteresis_limits" => {
                let unit = e.attribute("unit").unwrap_or("RAD").to_string();
                let k = xml::unit_factor(&unit, "RAD").unwrap_or(1.0);
                let mn = xml::child(e, "min").and_then(|m| xml::parse_number(&xml::text(m))).unwrap_or(0.0);
                let mx = xml::child(e, "max").and_then(|m| xml::parse_number(&xml::text(m))).unwrap_or(0.0);
                a.hysteresis = Some([mn * k, mx * k]);
            }
            "aero_ref_pt_shift_x" => match xml::child(e, "function") {
                Some(f) => a.rp_shift = function::parse_function(c, f, None),
                None => c.err(e, "<aero_ref_pt_shift_x> needs a <function>"),
            },
            "documentation" | "description" | "limitation" => {}
            other => c.err(e, format!("unsupported element <{other}> in <aerodynamics>")),
        }
    }
    a
}
