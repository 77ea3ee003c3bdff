//! Component parsing: one flight-control component element (summer, gains, filters, PID,
//! actuator, switch, kinematic, sensor, navigation, ...) into a [`Component`] with its
//! clip and delay; unsupported components and bad values are issues.

use super::super::function;
use super::super::xml::{self, Ctx};
use super::conditions::parse_test;
use super::sensors::sensor;
use super::types::{Clip, Component, DelaySpec, Kind, Param};
use super::values::{number_child, output_name, param_child, param_text};
use crate::fdm::ir::IntegrationRule;
use crate::fdm::props::canonical;

/// The property an unnamed component writes (JSBSim's "fcs/" + the empty name: the node `fcs`).
pub const UNNAMED: &str = "fcs";

/// Parses one component element; unsupported ones are issues.
pub fn parse_component(c: &mut Ctx, n: roxmltree::Node) -> Option<Component> {
    let tag = n.tag_name().name();
    // JSBSim names an unnamed component "fcs/" + "", i.e. it writes the node `fcs` (which
    // nothing reads); its `<output>`s are written as usual.
    let name = match n.attribute("name") {
        Some(raw_name) => output_name(raw_name),
        None => UNNAMED.to_string(),
    };
    let outputs = xml::children(n, "output").map(|o| canonical(&xml::text(o))).collect();
    let clip = parse_clip(c, n);
    let delay = parse_delay(c, n);
    let kind = match tag {
        "summer" => {
            let mut inputs = Vec::new();
            for i in xml::children(n, "input") {
                inputs.push(param_text(c, i, &xml::text(i))?);
            }
            Kind::Summer { inputs, bias: number_child(c, n, "bias", 0.0) }
        }
        "pure_gain" => Kind::PureGain { input: single_input(c, n)?, gain: gain(c, n)? },
        "scheduled_gain" => {
            let Some(t) = xml::child(n, "table") else {
                c.err(n, "scheduled_gain needs a <table>");
                return None;
            };
            let table = function::parse_table(c, t, None)?;
            Kind::ScheduledGain { input: single_input(c, n)?, gain: gain(c, n)?, table }
        }
        "aerosurface_scale" => aerosurface_scale(c, n)?,
        "switch" => switch(c, n)?,
        "kinematic" => kinematic(c, n)?,
        "pid" | "integrator" => pid(c, n, tag)?,
        "lag_filter" => {
            let [c1] = coeffs::<1>(c, n)?;
            Kind::Lag { input: single_input(c, n)?, c1 }
        }
        "lead_lag_filter" => Kind::LeadLag { input: single_input(c, n)?, c: coeffs::<4>(c, n)? },
        "washout_filter" => {
            let [c1] = coeffs::<1>(c, n)?;
            Kind::Washout { input: single_input(c, n)?, c1 }
        }
        "second_order_filter" => Kind::SecondOrder { input: single_input(c, n)?, c: coeffs::<6>(c, n)? },
        "actuator" => actuator(c, n)?,
        "fcs_function" => fcs_function(c, n)?,
        "deadband" => {
            let width = param_child(c, n, "width")?.unwrap_or(Param::Const(0.0));
            Kind::Deadband { input: single_input(c, n)?, width, gain: number_child(c, n, "gain", 1.0) }
        }
        "waypoint_heading" | "waypoint_distance" => waypoint(c, n, tag)?,
        "angle" => angle(c, n)?,
        "sensor" | "accelerometer" | "gyro" | "magnetometer" => sensor(c, n, tag)?,
        other => {
            c.err(n, format!("unsupported flight-control component <{other}>"));
            return None;
        }
    };
    Some(Component { name, outputs, clip, delay, kind, loc: c.loc(n) })
}

/// A component's `<gain>` (1 when absent).
fn gain(c: &mut Ctx, n: roxmltree::Node) -> Option<Param> {
    Some(param_child(c, n, "gain")?.unwrap_or(Param::Const(1.0)))
}

/// `<aerosurface_scale>`: domain, range and zero centring.
fn aerosurface_scale(c: &mut Ctx, n: roxmltree::Node) -> Option<Kind> {
    let pair = |c: &mut Ctx, tag: &str, d: [f64; 2]| -> Option<[f64; 2]> {
        xml::child(n, tag).map(|r| [number_child(c, r, "min", d[0]), number_child(c, r, "max", d[1])])
    };
    let domain = pair(c, "domain", [-1.0, 1.0]).unwrap_or([-1.0, 1.0]);
    let Some(range) = pair(c, "range", [0.0, 0.0]) else {
        c.err(n, "aerosurface_scale needs a <range>");
        return None;
    };
    let zero_centered = match xml::child(n, "zero_centered") {
        Some(z) => !matches!(xml::text(z).to_ascii_lowercase().as_str(), "0" | "false"),
        None => true,
    };
    Some(Kind::AeroScale { input: single_input(c, n)?, gain: gain(c, n)?, domain, range, zero_centered })
}

/// `<switch>`: a default and tests with their values (the first test that holds wins).
fn switch(c: &mut Ctx, n: roxmltree::Node) -> Option<Kind> {
    let default = match xml::child(n, "default") {
        Some(d) => match d.attribute("value") {
            Some(v) => Some(param_text(c, d, v)?),
            None => {
                c.err(d, "<default> needs a value attribute");
                return None;
            }
        },
        None => None,
    };
    let mut tests = Vec::new();
    for t in xml::children(n, "test") {
        let Some(v) = t.attribute("value") else {
            c.err(t, "<test> needs a value attribute");
            return None;
        };
        let value = param_text(c, t, v)?;
        tests.push((parse_test(c, t)?, value));
    }
    Some(Kind::Switch { default, tests })
}

/// `<kinematic>`: the traverse's detents and times.
fn kinematic(c: &mut Ctx, n: roxmltree::Node) -> Option<Kind> {
    let Some(tr) = xml::child(n, "traverse") else {
        c.err(n, "kinematic needs a <traverse>");
        return None;
    };
    let mut positions = Vec::new();
    let mut times = Vec::new();
    for s in xml::children(tr, "setting") {
        positions.push(number_child(c, s, "position", 0.0));
        times.push(number_child(c, s, "time", 0.0));
    }
    // JSBSim refuses one setting only; a repeated position is a segment of zero width,
    // which the motion passes through (the Concorde's flaps).
    if positions.len() < 2 || positions.windows(2).any(|w| w[1] < w[0]) {
        c.err(tr, "a traverse needs at least two settings with non-descending positions");
        return None;
    }
    Some(Kind::Kinematic { input: single_input(c, n)?, positions, times, noscale: xml::child(n, "noscale").is_some() })
}

/// `<pid>` and `<integrator>` (an integrator is a PID with only ki = c1).
fn pid(c: &mut Ctx, n: roxmltree::Node, tag: &str) -> Option<Kind> {
    let input = single_input(c, n)?;
    let trigger = param_child(c, n, "trigger")?;
    Some(if tag == "pid" {
        let kp = param_child(c, n, "kp")?.unwrap_or(Param::Const(0.0));
        let ki = param_child(c, n, "ki")?.unwrap_or(Param::Const(0.0));
        let kd = param_child(c, n, "kd")?.unwrap_or(Param::Const(0.0));
        let rule = parse_rule(c, xml::child(n, "ki"), IntegrationRule::AdamsBashforth2);
        let pvdot = param_child(c, n, "pvdot")?;
        let standard = n.attribute("type").is_some_and(|t| t == "standard");
        Kind::Pid { input, kp, ki, kd, trigger, pvdot, rule, standard }
    } else {
        let ki = param_child(c, n, "c1")?.unwrap_or(Param::Const(1.0));
        let rule = parse_rule(c, Some(n), IntegrationRule::Trapezoidal);
        Kind::Pid { input, kp: Param::Const(0.0), ki, kd: Param::Const(0.0), trigger, pvdot: None, rule, standard: false }
    })
}

/// `<actuator>`: lag, rate limits, deadband, hysteresis, bias.
fn actuator(c: &mut Ctx, n: roxmltree::Node) -> Option<Kind> {
    let input = single_input(c, n)?;
    let lag = param_child(c, n, "lag")?;
    let (mut rate_incr, mut rate_decr) = (None, None);
    for r in xml::children(n, "rate_limit") {
        let p = param_text(c, r, &xml::text(r))?;
        match r.attribute("sense") {
            None => {
                rate_incr = Some(p.clone());
                rate_decr = Some(p);
            }
            Some(s) if s.starts_with("incr") => rate_incr = Some(p),
            Some(s) if s.starts_with("decr") => rate_decr = Some(p),
            Some(s) => c.err(r, format!("rate_limit sense must be incr or decr, found '{s}'")),
        }
    }
    Some(Kind::Actuator {
        input,
        lag,
        rate_incr,
        rate_decr,
        deadband: number_child(c, n, "deadband_width", 0.0),
        hysteresis: number_child(c, n, "hysteresis_width", 0.0),
        bias: number_child(c, n, "bias", 0.0),
    })
}

/// `<fcs_function>`: a function, times an optional input.
fn fcs_function(c: &mut Ctx, n: roxmltree::Node) -> Option<Kind> {
    let Some(f) = xml::child(n, "function") else {
        c.err(n, "fcs_function needs a <function>");
        return None;
    };
    let input = match xml::child(n, "input") {
        Some(i) => Some(param_text(c, i, &xml::text(i))?),
        None => None,
    };
    Some(Kind::FcsFunction { input, function: function::parse_function(c, f, None)? })
}

/// `<waypoint_heading>` and `<waypoint_distance>`: inputs scaled to rad, the output to the unit asked for.
fn waypoint(c: &mut Ctx, n: roxmltree::Node, tag: &str) -> Option<Kind> {
    let heading = tag == "waypoint_heading";
    let get = |c: &mut Ctx, t: &str| -> Option<(Param, f64)> {
        let Some(e) = xml::child(n, t) else {
            c.err(n, format!("<{tag}> needs <{t}>"));
            return None;
        };
        let k = xml::unit_factor(e.attribute("unit").unwrap_or("RAD"), "RAD").unwrap_or(1.0);
        Some((param_text(c, e, &xml::text(e))?, k))
    };
    let (tla, k0) = get(c, "target_latitude")?;
    let (tlo, k1) = get(c, "target_longitude")?;
    let (sla, k2) = get(c, "source_latitude")?;
    let (slo, k3) = get(c, "source_longitude")?;
    let unit = n.attribute("unit").unwrap_or(if heading { "RAD" } else { "FT" });
    let scale = match (heading, unit.to_ascii_uppercase().as_str()) {
        (true, "DEG") => 180.0 / std::f64::consts::PI,
        (true, _) => 1.0,
        (false, "M") => 0.3048,
        (false, _) => 1.0,
    };
    Some(Kind::Waypoint { heading, target: [tla, tlo], source: [sla, slo], input_scale: [k0, k1, k2, k3], scale })
}

/// `<angle>`: the included angle from source to target, inputs scaled to rad.
fn angle(c: &mut Ctx, n: roxmltree::Node) -> Option<Kind> {
    let get = |c: &mut Ctx, t: &str| -> Option<(Param, f64)> {
        let Some(e) = xml::child(n, t) else {
            c.err(n, format!("<angle> needs <{t}>"));
            return None;
        };
        let k = xml::unit_factor(e.attribute("unit").unwrap_or("RAD"), "RAD").unwrap_or(1.0);
        Some((param_text(c, e, &xml::text(e))?, k))
    };
    let (source, k0) = get(c, "source_angle")?;
    let (target, k1) = get(c, "target_angle")?;
    let scale = if n.attribute("unit").is_some_and(|u| u.eq_ignore_ascii_case("DEG")) { 180.0 / std::f64::consts::PI } else { 1.0 };
    Some(Kind::Angle { source, target, input_scale: [k0, k1], scale })
}

fn single_input(c: &mut Ctx, n: roxmltree::Node) -> Option<Param> {
    let inputs: Vec<_> = xml::children(n, "input").collect();
    if inputs.len() != 1 {
        c.err(n, format!("expected exactly one <input>, found {}", inputs.len()));
        return None;
    }
    param_text(c, inputs[0], &xml::text(inputs[0]))
}

fn parse_clip(c: &mut Ctx, n: roxmltree::Node) -> Option<Clip> {
    let cl = xml::child(n, "clipto")?;
    let (Some(mn), Some(mx)) = (xml::child(cl, "min"), xml::child(cl, "max")) else {
        // JSBSim ignores a clipto without both limits.
        return None;
    };
    let min = param_text(c, mn, &xml::text(mn))?;
    let max = param_text(c, mx, &xml::text(mx))?;
    let cyclic = cl.attribute("type").is_some_and(|t| t.eq_ignore_ascii_case("cyclic"));
    Some(Clip { min, max, cyclic })
}

fn parse_delay(c: &mut Ctx, n: roxmltree::Node) -> Option<DelaySpec> {
    let d = xml::child(n, "delay")?;
    let t = xml::text(d);
    let Some(value) = xml::parse_number(&t) else {
        c.err(d, format!("expected a number, found '{t}'"));
        return None;
    };
    // FGFCSComponent: a `<delay>` without a type is in seconds (JSBSim 1.3.3 turns `<delay> 2
    // </delay>` into 2 s of frames, as the global5000's and c172x's autopilot sensors use it).
    let seconds = match d.attribute("type") {
        Some("frames") => false,
        None | Some("time") => true,
        Some(other) => {
            c.err(d, format!("delay type must be 'time' or 'frames', found '{other}'"));
            false
        }
    };
    Some(DelaySpec { value, seconds })
}

fn parse_rule(c: &mut Ctx, n: Option<roxmltree::Node>, default: IntegrationRule) -> IntegrationRule {
    let Some(n) = n else { return default };
    match n.attribute("type") {
        None => default,
        Some("rect") => IntegrationRule::Rect,
        Some("trap") => IntegrationRule::Trapezoidal,
        Some("ab2") => IntegrationRule::AdamsBashforth2,
        Some("ab3") => IntegrationRule::AdamsBashforth3,
        Some(other) => {
            c.err(n, format!("integration type must be rect, trap, ab2 or ab3, found '{other}'"));
            default
        }
    }
}

fn coeffs<const N: usize>(c: &mut Ctx, n: roxmltree::Node) -> Option<[Param; N]> {
    let mut out: Vec<Param> = Vec::new();
    for i in 1..=N {
        let tag = format!("c{i}");
        match xml::child(n, &tag) {
            Some(ch) => out.push(param_text(c, ch, &xml::text(ch))?),
            None => out.push(Param::Const(0.0)),
        }
    }
    out.try_into().ok()
}
