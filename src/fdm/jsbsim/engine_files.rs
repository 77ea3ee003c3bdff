//! The piston engine (`<piston_engine>`), turboprop (`<turboprop_engine>`) and propeller
//! (`<propeller>`) files parsed into plain numbers and tables, each number converted to the unit JSBSim reads it in; anything
//! not modelled (supercharging, unknown tables or elements) is an issue naming its element.

use super::function::{self, FunctionAst};
use super::xml::{self, Ctx, Loc};
use std::collections::BTreeMap;

/// A `<piston_engine>` as read: numbers in JSBSim's units (see [`PISTON_NUMBERS`]).
#[derive(Debug, Clone, PartialEq)]
pub struct PistonAst {
    pub name: String,
    pub numbers: BTreeMap<String, f64>,
    /// The MIXTURE table (fuel/air ratio → efficiency), when the file gives one.
    pub mixture: Option<(Vec<f64>, Vec<f64>)>,
    pub functions: Vec<FunctionAst>,
    pub loc: Loc,
}

/// A `<turboprop_engine>` as read: numbers in JSBSim's units (see [`TURBOPROP_NUMBERS`]),
/// its tables, and its functions (EnginePowerVC among them, named
/// `propulsion/engine[i]/EnginePowerVC`).
#[derive(Debug, Clone, PartialEq)]
pub struct TurbopropAst {
    pub name: String,
    pub numbers: BTreeMap<String, f64>,
    /// EnginePowerRPM_N1: power (hp) against engine rpm (rows) and N1 (columns).
    pub power_rpm_n1: Option<PropTableAst>,
    /// CombustionEfficiency_N1, when the file gives it.
    pub combustion_efficiency: Option<(Vec<f64>, Vec<f64>)>,
    pub functions: Vec<FunctionAst>,
    pub loc: Loc,
}

/// Turboprop numbers (element, the unit JSBSim reads).
pub const TURBOPROP_NUMBERS: &[(&str, Option<&str>)] = &[
    ("milthrust", Some("LBS")),
    ("idlen1", None),
    ("maxn1", None),
    ("idlen2", None),
    ("maxn2", None),
    ("maxpower", Some("HP")),
    ("psfc", Some("LBS/HR/HP")),
    ("n1idle_max_delay", None),
    ("maxstartingtime", None),
    ("startern1", None),
    ("ielumaxtorque", Some("FT*LB")),
    ("itt_delay", None),
    ("betarangeend", None),
    ("reversemaxpower", None),
    ("maxthrottle", None),
    ("minthrottle", None),
    ("idlefuelflow", None),
];

/// A `<propeller>` as read.
#[derive(Debug, Clone, PartialEq)]
pub struct PropellerAst {
    pub name: String,
    pub numbers: BTreeMap<String, f64>,
    /// `version` above 1 flips the gyroscopic moment's sense.
    pub version: f64,
    /// Tables by name (C_THRUST, C_POWER, CT_MACH, CP_MACH).
    pub tables: BTreeMap<String, PropTableAst>,
    pub loc: Loc,
}

/// A propeller table: 1-D against J, or 2-D against J (rows) and blade angle (columns).
#[derive(Debug, Clone, PartialEq)]
pub enum PropTableAst {
    D1 { keys: Vec<f64>, values: Vec<f64> },
    D2 { rows: Vec<f64>, cols: Vec<f64>, data: Vec<f64> },
}

/// Piston numbers: (element, the unit JSBSim converts it to, that unit's default when the
/// element has no `unit`).
pub const PISTON_NUMBERS: &[(&str, Option<&str>)] = &[
    ("minmp", Some("INHG")),
    ("maxmp", Some("INHG")),
    ("man-press-lag", None),
    ("displacement", Some("IN3")),
    ("maxhp", Some("HP")),
    ("static-friction", Some("HP")),
    ("sparkfaildrop", None),
    ("cycles", None),
    ("idlerpm", None),
    ("maxrpm", None),
    ("maxthrottle", None),
    ("minthrottle", None),
    ("bsfc", Some("LBS/HP*HR")),
    ("volumetric-efficiency", None),
    ("compression-ratio", None),
    ("bore", Some("IN")),
    ("stroke", Some("IN")),
    ("cylinders", None),
    ("cylinder-head-mass", Some("KG")),
    ("air-intake-impedance-factor", None),
    ("ram-air-factor", None),
    ("cooling-factor", None),
    ("starter-rpm", None),
    ("starter-torque", None),
    ("dynamic-fmep", Some("PA")),
    ("static-fmep", Some("PA")),
    ("peak-piston-speed", None),
    ("oil-pressure-relief-valve-psi", None),
    ("design-oil-temp-degK", None),
    ("oil-pressure-rpm-max", None),
    ("oil-viscosity-index", None),
    ("injected", None),
    // Supercharging: speeds, their rated boost (psi), power (hp), rpm and altitude (ft).
    ("numboostspeeds", None),
    ("boostoverride", None),
    ("boostmanual", None),
    ("takeoffboost", Some("PSI")),
    ("boost-loss-factor", None),
    ("ratedboost1", Some("PSI")),
    ("ratedboost2", Some("PSI")),
    ("ratedboost3", Some("PSI")),
    ("ratedpower1", Some("HP")),
    ("ratedpower2", Some("HP")),
    ("ratedpower3", Some("HP")),
    ("ratedrpm1", None),
    ("ratedrpm2", None),
    ("ratedrpm3", None),
    ("ratedaltitude1", Some("FT")),
    ("ratedaltitude2", Some("FT")),
    ("ratedaltitude3", Some("FT")),
];

/// Propeller numbers (element, target unit).
pub const PROPELLER_NUMBERS: &[(&str, Option<&str>)] = &[
    ("ixx", Some("SLUG*FT2")),
    ("diameter", Some("FT")),
    ("numblades", None),
    ("gearratio", None),
    ("minpitch", None),
    ("maxpitch", None),
    ("minrpm", None),
    ("maxrpm", None),
    ("constspeed", None),
    ("reversepitch", None),
    ("ct_factor", None),
    ("cp_factor", None),
];

/// Number elements whose `unit` attribute JSBSim ignores: FGPiston reads `<starter-torque>`
/// with FindElementValueAsNumber, which takes the text as a plain number (lb·ft) whatever
/// the unit says (eng_PegasusXc writes `unit="LB*FT"`). ftma reads it the same way.
const UNIT_IGNORED: &[&str] = &["starter-torque"];

/// A number element converted to `target` (None: as written; `unit` must then be absent,
/// except on the elements of [`UNIT_IGNORED`]).
pub(super) fn number(c: &mut Ctx, e: roxmltree::Node, target: Option<&str>) -> Option<f64> {
    match target {
        Some(t) => xml::number_in(c, e, t, t),
        None => {
            if let Some(u) = e.attribute("unit").filter(|_| !UNIT_IGNORED.contains(&e.tag_name().name())) {
                c.err(e, format!("unit '{u}' is not read on <{}> (JSBSim reads it as a plain number)", e.tag_name().name()));
                return None;
            }
            let s = xml::text(e);
            let v = xml::parse_number(&s);
            if v.is_none() {
                c.err(e, format!("expected a number, found '{s}'"));
            }
            v
        }
    }
}

/// An engine file's number element `e`, when `table` lists its tag: converted and stored
/// (the first of a repeated tag, as JSBSim reads it).
pub(super) fn take_number(c: &mut Ctx, e: roxmltree::Node, table: &[(&str, Option<&str>)], numbers: &mut BTreeMap<String, f64>) -> bool {
    let tag = e.tag_name().name();
    let Some((_, target)) = table.iter().find(|(t, _)| *t == tag) else { return false };
    if let Some(v) = number(c, e, *target) {
        // JSBSim reads the first element of a name (FindElement); a repeated one is ignored.
        numbers.entry(tag.to_string()).or_insert(v);
    }
    true
}

/// An engine file's `<function>`, its bare name made `propulsion/engine[i]/NAME`.
pub(super) fn engine_function(c: &mut Ctx, e: roxmltree::Node, index: usize) -> Option<FunctionAst> {
    let mut f = function::parse_function(c, e, Some(index))?;
    let base = f.name.clone().unwrap_or_default();
    if !base.contains('/') {
        f.name = Some(format!("{}/{base}", engine_prefix(index)));
    }
    Some(f)
}

/// `propulsion/engine` (index 0) or `propulsion/engine[i]`.
fn engine_prefix(index: usize) -> String {
    if index == 0 {
        "propulsion/engine".to_string()
    } else {
        format!("propulsion/engine[{index}]")
    }
}

/// Parses a `<piston_engine>` root for engine number `index`.
pub fn parse_piston(c: &mut Ctx, n: roxmltree::Node, index: usize) -> PistonAst {
    let mut p = PistonAst {
        name: n.attribute("name").unwrap_or("").to_string(),
        numbers: BTreeMap::new(),
        mixture: None,
        functions: Vec::new(),
        loc: c.loc(n),
    };
    for e in xml::elements(n) {
        let tag = e.tag_name().name();
        if take_number(c, e, PISTON_NUMBERS, &mut p.numbers) {
            continue;
        }
        match tag {
            "table" => match e.attribute("name").unwrap_or("") {
                "MIXTURE" => p.mixture = table_1d(c, e),
                // Combustion efficiency feeds only the exhaust gas temperature, not modelled.
                "COMBUSTION" => {}
                other => c.err(e, format!("unknown table '{other}' in a piston engine (MIXTURE or COMBUSTION)")),
            },
            "function" => p.functions.extend(engine_function(c, e, index)),
            "documentation" | "description" => {}
            other => c.err(e, format!("unsupported element <{other}> in <piston_engine>")),
        }
    }
    p
}

/// Parses a `<turboprop_engine>` root for engine number `index`.
pub fn parse_turboprop(c: &mut Ctx, n: roxmltree::Node, index: usize) -> TurbopropAst {
    let mut t = TurbopropAst {
        name: n.attribute("name").unwrap_or("").to_string(),
        numbers: BTreeMap::new(),
        power_rpm_n1: None,
        combustion_efficiency: None,
        functions: Vec::new(),
        loc: c.loc(n),
    };
    for e in xml::elements(n) {
        let tag = e.tag_name().name();
        if take_number(c, e, TURBOPROP_NUMBERS, &mut t.numbers) {
            continue;
        }
        match tag {
            "table" => match e.attribute("name").unwrap_or("") {
                "EnginePowerRPM_N1" => t.power_rpm_n1 = prop_table(c, e),
                "CombustionEfficiency_N1" => t.combustion_efficiency = table_1d(c, e),
                // Inter-turbine temperature feeds nothing else in JSBSim; not modelled.
                "ITT_N1" => {}
                // The deprecated form: a table of properties outside a <function>.
                "EnginePowerVC" => {
                    if let Some(table) = function::parse_table(c, e, Some(index)) {
                        t.functions.push(FunctionAst {
                            name: Some(format!("{}/EnginePowerVC", engine_prefix(index))),
                            expr: function::Expr::Table(Box::new(table)),
                            loc: c.loc(e),
                        });
                    }
                }
                other => c.err(
                    e,
                    format!(
                        "unknown table '{other}' in a turboprop engine (EnginePowerRPM_N1, EnginePowerVC, ITT_N1, CombustionEfficiency_N1)"
                    ),
                ),
            },
            "function" => t.functions.extend(engine_function(c, e, index)),
            "documentation" | "description" => {}
            other => c.err(e, format!("unsupported element <{other}> in <turboprop_engine>")),
        }
    }
    if t.power_rpm_n1.is_none() {
        c.err(n, "a turboprop engine needs an EnginePowerRPM_N1 table");
    }
    if !t.functions.iter().any(|f| f.name.as_deref() == Some(&format!("{}/EnginePowerVC", engine_prefix(index)))) {
        c.err(n, "a turboprop engine needs an EnginePowerVC function or table");
    }
    t
}

/// Parses a `<propeller>` root.
pub fn parse_propeller(c: &mut Ctx, n: roxmltree::Node) -> PropellerAst {
    let mut p = PropellerAst {
        name: n.attribute("name").unwrap_or("").to_string(),
        numbers: BTreeMap::new(),
        version: n.attribute("version").and_then(xml::parse_number).unwrap_or(1.0),
        tables: BTreeMap::new(),
        loc: c.loc(n),
    };
    for e in xml::elements(n) {
        let tag = e.tag_name().name();
        if take_number(c, e, PROPELLER_NUMBERS, &mut p.numbers) {
            continue;
        }
        match tag {
            "table" => {
                let name = e.attribute("name").unwrap_or("").to_string();
                if !["C_THRUST", "C_POWER", "CT_MACH", "CP_MACH"].contains(&name.as_str()) {
                    c.err(e, format!("unsupported propeller table '{name}' (C_THRUST, C_POWER, CT_MACH, CP_MACH)"));
                    continue;
                }
                if let Some(t) = prop_table(c, e) {
                    p.tables.insert(name, t);
                }
            }
            // Read by JSBSim from the aircraft's <thruster>, not from the propeller file.
            "p_factor" | "sense" | "documentation" | "description" => {}
            other => c.err(e, format!("unsupported element <{other}> in <propeller>")),
        }
    }
    for need in ["C_THRUST", "C_POWER"] {
        if !p.tables.contains_key(need) {
            c.err(n, format!("a propeller needs a {need} table"));
        }
    }
    if !p.numbers.contains_key("diameter") {
        c.err(n, "<diameter> is a mandatory parameter of a propeller");
    }
    p
}

/// The rows of a `<tableData>` as numbers, or an issue.
fn rows_of(c: &mut Ctx, e: roxmltree::Node) -> Option<Vec<Vec<f64>>> {
    let Some(d) = xml::child(e, "tableData") else {
        c.err(e, "table without <tableData>");
        return None;
    };
    let mut rows = Vec::new();
    for line in xml::text(d).lines().map(str::trim).filter(|l| !l.is_empty()) {
        let mut row = Vec::new();
        for tok in line.split_whitespace() {
            match xml::parse_number(tok) {
                Some(v) => row.push(v),
                None => {
                    c.err(d, format!("expected a number in table data, found '{tok}'"));
                    return None;
                }
            }
        }
        rows.push(row);
    }
    Some(rows)
}

fn ascending(v: &[f64]) -> bool {
    v.windows(2).all(|w| w[1] > w[0])
}

pub(super) fn table_1d(c: &mut Ctx, e: roxmltree::Node) -> Option<(Vec<f64>, Vec<f64>)> {
    let rows = rows_of(c, e)?;
    if rows.len() < 2 || rows.iter().any(|r| r.len() != 2) {
        c.err(e, "1-D table data must be lines of (key value)");
        return None;
    }
    let keys: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    if !ascending(&keys) {
        c.err(e, "table keys are not in ascending order");
        return None;
    }
    Some((keys, rows.iter().map(|r| r[1]).collect()))
}

/// A propeller table: 2-D when its first line holds the column keys (one number fewer than
/// the lines below it), else 1-D.
fn prop_table(c: &mut Ctx, e: roxmltree::Node) -> Option<PropTableAst> {
    let rows = rows_of(c, e)?;
    let two_d = rows.len() >= 2 && rows[1].len() >= 3 && rows[0].len() + 1 == rows[1].len();
    if !two_d {
        return table_1d(c, e).map(|(keys, values)| PropTableAst::D1 { keys, values });
    }
    let cols = rows[0].clone();
    let mut keys = Vec::new();
    let mut data = Vec::new();
    for (i, r) in rows[1..].iter().enumerate() {
        if r.len() != cols.len() + 1 {
            c.err(e, format!("table row {} has {} numbers, expected a key and {} values", i + 1, r.len(), cols.len()));
            return None;
        }
        keys.push(r[0]);
        data.extend_from_slice(&r[1..]);
    }
    if !ascending(&keys) || !ascending(&cols) {
        c.err(e, "table keys are not in ascending order");
        return None;
    }
    Some(PropTableAst::D2 { rows: keys, cols, data })
}
