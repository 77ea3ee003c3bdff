//! A rocket engine lowered: its properties defined with JSBSim's names (a liquid rocket's
//! `isp`, `mixture-ratio` and `oxi-flow-rate-pps`; a solid motor's thrust and Isp
//! variations; both `vacuum-thrust_lbs`, `total-impulse`, `total-vac-impulse`) and its
//! parameters with FGRocket's defaults.

use super::super::rocket_file::RocketAst;
use super::builder::Builder;
use super::engine_names::engine_prop;
use crate::fdm::ir::{KernelTable, RocketParams, RocketSlots};

/// The mixture ratio (oxidizer/fuel) and full-throttle propellant flow (lbs/s), as FGRocket
/// derives them: from the fuel and oxidizer flows when `slfuelflowmax` is given, else from
/// `propflowmax` and `mixtureratio`.
fn flows(r: &RocketAst) -> (f64, f64) {
    let n = |k: &str| r.numbers.get(k).copied();
    match n("slfuelflowmax") {
        Some(fuel) => {
            let oxi = n("sloxiflowmax").unwrap_or(0.0);
            (oxi / fuel, oxi + fuel)
        }
        None => (n("mixtureratio").unwrap_or(0.0), n("propflowmax").unwrap_or(0.0)),
    }
}

/// Defines engine `i`'s rocket slots.
pub(super) fn define_rocket_slots(bld: &mut Builder, i: usize, r: &RocketAst) -> RocketSlots {
    let p = |w: &str| engine_prop(i, w);
    let solid = r.thrust_table.is_some();
    let isp = r.numbers.get("isp").copied().unwrap_or(0.0);
    let (mixture_ratio, _) = flows(r);
    let named = |bld: &mut Builder, name: &str, what: &str, init: f64, public: bool| {
        if public {
            bld.define(&p(name), init)
        } else {
            bld.internal(what, init as f32)
        }
    };
    RocketSlots {
        isp: named(bld, "isp", "rocket isp (s)", isp, !solid),
        mixture_ratio: named(bld, "mixture-ratio", "rocket mixture ratio", mixture_ratio, !solid),
        oxi_flow_rate: named(bld, "oxi-flow-rate-pps", "rocket oxidizer flow (lbs/s)", 0.0, !solid),
        thrust_variation: named(bld, "thrust-variation_pct", "rocket thrust variation", r.thrust_variation, solid),
        total_isp_variation: named(bld, "total-isp-variation_pct", "rocket total isp variation", r.total_isp_variation, solid),
        vacuum_thrust: bld.define(&p("vacuum-thrust_lbs"), 0.0),
        total_impulse: bld.define(&p("total-impulse"), 0.0),
        total_vac_impulse: bld.define(&p("total-vac-impulse"), 0.0),
        fuel_expended: bld.internal("rocket fuel expended (lbs)", 0.0),
        oxi_expended: bld.internal("rocket oxidizer expended (lbs)", 0.0),
        total_expended: bld.internal("rocket propellant expended (lbs)", 0.0),
        burn_time: bld.internal("rocket burn time (s)", 0.0),
        pct_power: bld.internal("rocket power fraction", 0.0),
    }
}

/// A rocket's parameters with FGRocket's defaults; `nozzle_area` is its nozzle's exit area
/// (ft²; 0 for a direct thruster).
pub(super) fn rocket_params(r: &RocketAst, nozzle_area: f64) -> RocketParams {
    let n = |k: &str, d: f64| r.numbers.get(k).copied().unwrap_or(d) as f32;
    let (_, prop_flow_max) = flows(r);
    let f = |v: &[f64]| v.iter().map(|x| *x as f32).collect::<Vec<f32>>();
    RocketParams {
        min_throttle: n("minthrottle", 0.0),
        max_throttle: n("maxthrottle", 1.0),
        prop_flow_max: prop_flow_max as f32,
        buildup_time: n("builduptime", 0.0),
        thrust_table: r.thrust_table.as_ref().map(|(k, v)| KernelTable::D1 { keys: f(k), values: f(v) }),
        nozzle_area: nozzle_area as f32,
    }
}
