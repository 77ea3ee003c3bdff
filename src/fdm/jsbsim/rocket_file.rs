//! The rocket engine (`<rocket_engine>`), nozzle (`<nozzle>`), electric engine
//! (`<electric_engine>`) and brushless DC motor (`<brushless_dc_motor>`) files parsed as
//! JSBSim 1.3.3 reads them (FGRocket, FGNozzle, FGElectric, FGBrushLessDCMotor): numbers in lbs/s, ft² and W, a solid motor's thrust table against the
//! propellant burned and its variations. An `<isp>` given as a function is an issue naming
//! its element (not modelled).

use super::engine_files::{engine_function, number, table_1d, take_number};
use super::function::FunctionAst;
use super::xml::{self, Ctx, Loc};
use std::collections::BTreeMap;

/// A `<rocket_engine>` as read: numbers in JSBSim's units (see [`ROCKET_NUMBERS`]).
#[derive(Debug, Clone, PartialEq)]
pub struct RocketAst {
    pub name: String,
    pub numbers: BTreeMap<String, f64>,
    /// A solid motor's vacuum thrust (lbf) against the propellant burned (lbs).
    pub thrust_table: Option<(Vec<f64>, Vec<f64>)>,
    /// `<variation>`: `<thrust>` and `<total_isp>` (fractions; solid motors only, default 0).
    pub thrust_variation: f64,
    pub total_isp_variation: f64,
    pub functions: Vec<FunctionAst>,
    pub loc: Loc,
}

/// Rocket numbers (element, the unit JSBSim converts it to).
pub const ROCKET_NUMBERS: &[(&str, Option<&str>)] = &[
    ("isp", None),
    ("builduptime", None),
    ("maxthrottle", None),
    ("minthrottle", None),
    ("slfuelflowmax", Some("LBS/SEC")),
    ("sloxiflowmax", Some("LBS/SEC")),
    ("propflowmax", Some("LBS/SEC")),
    ("mixtureratio", None),
];

/// Parses a `<rocket_engine>` root for engine number `index`.
pub fn parse_rocket(c: &mut Ctx, n: roxmltree::Node, index: usize) -> RocketAst {
    let mut r = RocketAst {
        name: n.attribute("name").unwrap_or("").to_string(),
        numbers: BTreeMap::new(),
        thrust_table: None,
        thrust_variation: 0.0,
        total_isp_variation: 0.0,
        functions: Vec::new(),
        loc: c.loc(n),
    };
    let mut variation = None;
    for e in xml::elements(n) {
        let tag = e.tag_name().name();
        if tag == "isp" && xml::child(e, "function").is_some() {
            c.err(e, "an <isp> given as a function is not supported (give a number)");
            continue;
        }
        if take_number(c, e, ROCKET_NUMBERS, &mut r.numbers) {
            continue;
        }
        match tag {
            "thrust_table" => r.thrust_table = r.thrust_table.take().or_else(|| table_1d(c, e)),
            "variation" => variation = variation.or(Some(e)),
            "function" => r.functions.extend(engine_function(c, e, index)),
            "documentation" | "description" => {}
            other => c.err(e, format!("unsupported element <{other}> in <rocket_engine>")),
        }
    }
    if !r.numbers.contains_key("isp") {
        c.err(n, "Specific Impulse <isp> must be specified for a rocket engine");
    }
    // JSBSim reads the variations of a solid motor only.
    if let (Some(v), Some(_)) = (variation, &r.thrust_table) {
        for e in xml::elements(v) {
            let value = number(c, e, None).unwrap_or(0.0);
            match e.tag_name().name() {
                "thrust" => r.thrust_variation = value,
                "total_isp" => r.total_isp_variation = value,
                other => c.err(e, format!("unsupported element <{other}> in <variation> (thrust or total_isp)")),
            }
        }
    }
    r
}

/// Parses a `<nozzle>` root: its exit area (ft²). JSBSim 1.3.3 reads no other element (the
/// exit pressure `<pe>` of older files is ignored).
pub fn parse_nozzle(c: &mut Ctx, n: roxmltree::Node) -> Option<f64> {
    let area = xml::child_number(c, n, "area", "FT2", "FT2");
    if area.is_none() {
        c.err(n, "Fatal Error: Nozzle exit area must be given in nozzle config file.");
    }
    area
}

/// An `<electric_engine>` as read: its rated power (W) and functions.
#[derive(Debug, Clone, PartialEq)]
pub struct ElectricAst {
    pub name: String,
    /// `<power>` (W; FGElectric's default 745.7 W when absent).
    pub power_watts: f64,
    pub functions: Vec<FunctionAst>,
    pub loc: Loc,
}

/// Parses an `<electric_engine>` root for engine number `index`.
pub fn parse_electric(c: &mut Ctx, n: roxmltree::Node, index: usize) -> ElectricAst {
    let mut el =
        ElectricAst { name: n.attribute("name").unwrap_or("").to_string(), power_watts: 745.7, functions: Vec::new(), loc: c.loc(n) };
    let mut seen = false;
    for e in xml::elements(n) {
        match e.tag_name().name() {
            // JSBSim reads the first <power> (FindElement).
            "power" if !seen => {
                seen = true;
                if let Some(w) = xml::number_in(c, e, "WATTS", "WATTS") {
                    el.power_watts = w;
                }
            }
            "power" | "documentation" | "description" => {}
            "function" => el.functions.extend(engine_function(c, e, index)),
            other => c.err(e, format!("unsupported element <{other}> in <electric_engine>")),
        }
    }
    el
}

/// A `<brushless_dc_motor>` as read: its numbers as written (V, rpm/V, Ω, A).
#[derive(Debug, Clone, PartialEq)]
pub struct BldcAst {
    pub name: String,
    pub numbers: BTreeMap<String, f64>,
    pub functions: Vec<FunctionAst>,
    pub loc: Loc,
}

/// Brushless DC motor numbers (JSBSim reads each as a plain number: its VOLTS, OHMS and
/// AMPERES are the only units it knows for them).
pub const BLDC_NUMBERS: &[(&str, Option<&str>)] =
    &[("maxvolts", None), ("velocityconstant", None), ("coilresistance", None), ("noloadcurrent", None)];

/// Parses a `<brushless_dc_motor>` root for engine number `index`; each of its four numbers
/// is mandatory, as in JSBSim 1.3.3.
pub fn parse_bldc(c: &mut Ctx, n: roxmltree::Node, index: usize) -> BldcAst {
    let mut m =
        BldcAst { name: n.attribute("name").unwrap_or("").to_string(), numbers: BTreeMap::new(), functions: Vec::new(), loc: c.loc(n) };
    for e in xml::elements(n) {
        if take_number(c, e, BLDC_NUMBERS, &mut m.numbers) {
            continue;
        }
        match e.tag_name().name() {
            "function" => m.functions.extend(engine_function(c, e, index)),
            "documentation" | "description" => {}
            other => c.err(e, format!("unsupported element <{other}> in <brushless_dc_motor>")),
        }
    }
    for need in ["maxvolts", "velocityconstant", "coilresistance", "noloadcurrent"] {
        match m.numbers.get(need) {
            Some(v) if *v > 0.0 || need == "noloadcurrent" && *v == 0.0 => {}
            Some(v) => c.err(n, format!("<{need}> {v} must be above 0")),
            None => c.err(n, format!("<{need}> is a mandatory parameter of a brushless_dc_motor")),
        }
    }
    m
}
