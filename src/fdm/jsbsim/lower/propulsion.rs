//! Propulsion: the tanks' and engines' properties (defined before any read is resolved),
//! then the propulsion phase: each engine's functions evaluated and its parameters read
//! with JSBSim's defaults (turbines here, piston engines, turboprops and propellers in
//! `piston_prop`).

use super::super::aircraft::{EngineAst, EngineFileAst, TurbineAst};
use super::super::Parts;
use super::builder::{Builder, Phase};
use super::engine_names::{engine_prop, indexed};
use super::piston_prop::{
    define_piston_slots, define_propeller_slots, define_turboprop_slots, fcs_slot, piston_params, propeller_params, turboprop_params,
};
use super::rocket::{define_rocket_slots, rocket_params};
use crate::fdm::ir::{
    Bldc, Electric, Engine, EngineKind, EngineSlots, Op, Piston, PistonSlots, Propeller, PropellerSlots, Rocket, RocketSlots, Slot, Tank,
    TankInertia, Thruster, TurbineParams, Turboprop, TurbopropSlots,
};
use crate::fdm::props::b;

/// Defines each tank's properties and the total fuel.
pub(super) fn define_tanks(bld: &mut Builder, parts: &Parts) -> Vec<Tank> {
    let tanks: Vec<Tank> = parts
        .tanks
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let contents = bld.define(&format!("propulsion/{}/contents-lbs", indexed("tank", i)), t.contents);
            let cap = bld.define(&format!("propulsion/{}/capacity-lbs", indexed("tank", i)), t.capacity);
            bld.slots[cap as usize].constant = true;
            bld.define(&format!("propulsion/{}/priority", indexed("tank", i)), t.priority as f64);
            bld.define(&format!("propulsion/{}/density-lbs_per_gal", indexed("tank", i)), t.density);
            let external_flow = bld.define(&format!("propulsion/{}/external-flow-rate-pps", indexed("tank", i)), 0.0);
            Tank {
                contents,
                capacity: t.capacity as f32,
                unusable: t.unusable as f32,
                location: t.location,
                priority: t.priority,
                oxidizer: t.oxidizer,
                inertia: tank_inertia(t),
                external_flow,
            }
        })
        .collect();
    let total_fuel: f64 = parts.tanks.iter().filter(|t| !t.oxidizer).map(|t| t.contents).sum();
    bld.set_init(b::TOTAL_FUEL, total_fuel);
    tanks
}

/// A tank's own inertia law, as JSBSim's FGTank sets it up: a grain's density is its full
/// mass over its volume (slug/in³).
fn tank_inertia(t: &super::super::aircraft::TankAst) -> TankInertia {
    const LB_TO_SLUG: f64 = 1.0 / 32.174_049;
    let r2 = t.radius * t.radius;
    match &t.grain {
        Some(g) if g.cylindrical => {
            let rb = g.bore_diameter / 2.0;
            let volume = std::f64::consts::PI * g.length * (r2 - rb * rb);
            TankInertia::Cylindrical { r2: r2 as f32, length: g.length as f32, density: (t.capacity * LB_TO_SLUG / volume) as f32 }
        }
        Some(g) => {
            let volume = std::f64::consts::PI * g.length * r2;
            TankInertia::EndBurning { r2: r2 as f32, density: (t.capacity * LB_TO_SLUG / volume) as f32 }
        }
        None if t.radius > 0.0 => TankInertia::Snowball { k: (t.inertia_factor * 0.4 * r2 / 144.0) as f32 },
        None => TankInertia::None,
    }
}

/// The slots defined for one engine: the common ones, a piston's and a propeller's.
pub(super) struct DefinedEngine {
    pub slots: EngineSlots,
    pub piston: Option<PistonSlots>,
    pub turboprop: Option<TurbopropSlots>,
    pub propeller: Option<PropellerSlots>,
    pub rocket: Option<RocketSlots>,
}

/// Defines each engine's properties and state slots.
pub(super) fn define_engine_slots(bld: &mut Builder, parts: &Parts) -> Vec<DefinedEngine> {
    let mut engine_slots = Vec::new();
    for (i, ast) in parts.engines.iter().enumerate() {
        let p = |w: &str| engine_prop(i, w);
        let s = EngineSlots {
            thrust: bld.define(&p("thrust-lbs"), 0.0),
            n1: bld.define(&p("n1"), 0.0),
            n2: bld.define(&p("n2"), 0.0),
            fuel_flow_pph: bld.define(&p("fuel-flow-rate-pph"), 0.0),
            fuel_flow_pps: bld.define(&p("fuel-flow-rate-pps"), 0.0),
            fuel_used: bld.define(&p("fuel-used-lbs"), 0.0),
            running: bld.define(&p("set-running"), 0.0),
            starved: bld.define(&p("starved"), 0.0),
            augmentation: bld.define(&p("augmentation"), 0.0),
            injection_cmd: bld.define(&p("injection_cmd"), 0.0),
            injection_timer: bld.define(&p("InjectionTimer"), 0.0),
            epr: bld.define(&p("EPR"), 1.0),
            cutoff: bld.define(&p("cutoff_cmd"), 0.0),
            starter: bld.define(&p("starter_cmd"), 0.0),
            spooled: bld.internal("spooled", 0.0),
            throttle_cmd: bld.define(&indexed("fcs/throttle-cmd-norm", i), 0.0),
            throttle_pos: bld.define(&indexed("fcs/throttle-pos-norm", i), 0.0),
            reverser_angle: bld.define(&p("reverser-angle-rad"), 0.0),
            pitch_angle: bld.define(&p("pitch-angle-rad"), parts.engines[i].thruster_orient[1]),
            yaw_angle: bld.define(&p("yaw-angle-rad"), parts.engines[i].thruster_orient[2]),
        };
        let mut pair = |what: &str| [fcs_slot(bld, &format!("{what}-cmd-norm"), i), fcs_slot(bld, &format!("{what}-pos-norm"), i)];
        let (mixture, advance, feather) = (pair("mixture"), pair("advance"), pair("feather"));
        let piston = matches!(ast.file, EngineFileAst::Piston(_)).then(|| define_piston_slots(bld, i, mixture));
        let propeller = ast.propeller.as_ref().map(|p| define_propeller_slots(bld, i, p, advance, feather));
        let turboprop = matches!(ast.file, EngineFileAst::Turboprop(_)).then(|| define_turboprop_slots(bld, i));
        let rocket = match &ast.file {
            EngineFileAst::Rocket(r) => Some(define_rocket_slots(bld, i, r)),
            _ => None,
        };
        engine_slots.push(DefinedEngine { slots: s, piston, turboprop, propeller, rocket });
    }
    engine_slots
}

/// Lowers the propulsion phase: every engine's functions and parameters. Returns the engines
/// and the phase's ops.
pub(super) fn lower_engines(bld: &mut Builder, parts: &Parts, engine_slots: &[DefinedEngine], tanks: &[Tank]) -> (Vec<Engine>, Vec<Op>) {
    bld.memo.clear();
    bld.located.clear();
    bld.cse.clear();
    bld.cse_on = true;
    let mut engines = Vec::new();
    for (i, e) in parts.engines.iter().enumerate() {
        let fn_slot = |bld: &mut Builder, base: &str| -> Option<Slot> {
            let name = engine_prop(i, base);
            bld.functions.contains_key(&name).then(|| bld.eval_function(&name, Phase::Propulsion))
        };
        for f in e.file.functions() {
            if let Some(n) = &f.name {
                bld.eval_function(n, Phase::Propulsion);
            }
        }
        let defined = &engine_slots[i];
        let propeller = match (&e.propeller, &defined.propeller) {
            (Some(p), Some(s)) => Some(Propeller { p: propeller_params(p, e.sense, e.p_factor, e.thruster_orient[0]), s: s.clone() }),
            _ => None,
        };
        let kind = match &e.file {
            EngineFileAst::Turbine(t) => EngineKind::Turbine(lower_turbine(bld, e, t, &fn_slot)),
            EngineFileAst::Piston(p) => {
                EngineKind::Piston(Piston { p: piston_params(p), s: defined.piston.clone().expect("defined with the engine") })
            }
            EngineFileAst::Turboprop(t) => {
                let power_vc = fn_slot(bld, "EnginePowerVC").unwrap_or_else(|| bld.konst(1.0));
                EngineKind::Turboprop(Turboprop {
                    p: turboprop_params(t, power_vc),
                    s: defined.turboprop.clone().expect("defined with the engine"),
                })
            }
            EngineFileAst::Electric(el) => {
                EngineKind::Electric(Electric { power_watts: el.power_watts, power_hp: bld.define(&engine_prop(i, "power-hp"), 0.0) })
            }
            EngineFileAst::Bldc(m) => {
                let n = |k: &str, d: f64| m.numbers.get(k).copied().unwrap_or(d);
                EngineKind::Bldc(Bldc {
                    max_volts: n("maxvolts", 1.0),
                    velocity_constant: n("velocityconstant", 1.0),
                    coil_resistance: n("coilresistance", 1.0),
                    no_load_current: n("noloadcurrent", 0.0),
                    power_hp: bld.define(&engine_prop(i, "power-hp"), 0.0),
                    current: bld.define(&engine_prop(i, "current-amperes"), 0.0),
                })
            }
            EngineFileAst::Rocket(r) => EngineKind::Rocket(Rocket {
                p: rocket_params(r, e.nozzle_area.unwrap_or(0.0)),
                s: defined.rocket.clone().expect("defined with the engine"),
            }),
        };
        engines.push(Engine {
            name: e.file.name().to_string(),
            kind,
            thruster: Thruster { location: e.thruster_location, orient: e.thruster_orient, propeller },
            // JSBSim warns of a feed tank that does not exist and leaves it out.
            feeds: e.feeds.iter().copied().filter(|&f| (f as usize) < tanks.len()).collect(),
            slots: defined.slots.clone(),
        });
    }
    (engines, std::mem::take(&mut bld.ops))
}

/// A turbine's parameters with JSBSim's defaults, its functions evaluated.
fn lower_turbine(bld: &mut Builder, e: &EngineAst, t: &TurbineAst, fn_slot: &dyn Fn(&mut Builder, &str) -> Option<Slot>) -> TurbineParams {
    let turbine = TurbineParams {
        mil_thrust: turbine_number(t, "milthrust", 10000.0),
        max_thrust: turbine_number(t, "maxthrust", 10000.0),
        bypass_ratio: turbine_number(t, "bypassratio", 0.0),
        bleed: turbine_number(t, "bleed", 0.0),
        tsfc: turbine_number(t, "tsfc", 0.8),
        atsfc: turbine_number(t, "atsfc", 1.7),
        idle_n1: turbine_number(t, "idlen1", 30.0),
        idle_n2: turbine_number(t, "idlen2", 60.0),
        max_n1: turbine_number(t, "maxn1", 100.0),
        max_n2: turbine_number(t, "maxn2", 100.0),
        augmented: turbine_number(t, "augmented", 0.0) != 0.0,
        aug_method: turbine_number(t, "augmethod", 0.0) as u32,
        injected: turbine_number(t, "injected", 0.0) != 0.0,
        injection_time: turbine_number(t, "injection-time", 30.0),
        injection_n1_inc: turbine_number(t, "injection-N1-inc", 0.0),
        injection_n2_inc: turbine_number(t, "injection-N2-inc", 0.0),
        disable_windmill: turbine_number(t, "disable-windmill", 0.0) != 0.0,
        idle_fuel_flow: turbine_number(t, "milthrust", 10000.0).powf(0.2) * 107.0,
        idle_thrust_fn: fn_slot(bld, "IdleThrust"),
        mil_thrust_fn: fn_slot(bld, "MilThrust"),
        aug_thrust_fn: fn_slot(bld, "AugThrust"),
        injection_fn: fn_slot(bld, "Injection"),
        n1_spool_up_fn: fn_slot(bld, "N1SpoolUp"),
        n1_spool_down_fn: fn_slot(bld, "N1SpoolDown"),
        n2_spool_up_fn: fn_slot(bld, "N2SpoolUp"),
        n2_spool_down_fn: fn_slot(bld, "N2SpoolDown"),
        tsfc_fn: t.tsfc_fn.as_ref().and_then(|f| f.name.clone()).map(|n| bld.eval_function(&n, Phase::Propulsion)),
        atsfc_fn: t.atsfc_fn.as_ref().and_then(|f| f.name.clone()).map(|n| bld.eval_function(&n, Phase::Propulsion)),
    };
    if turbine.idle_thrust_fn.is_none() || turbine.mil_thrust_fn.is_none() {
        bld.issue(&e.loc, "turbine_engine needs IdleThrust and MilThrust functions");
    }
    if turbine.augmented && turbine.aug_thrust_fn.is_none() {
        bld.issue(&e.loc, "an augmented turbine_engine needs an AugThrust function");
    }
    if turbine.augmented && turbine.aug_method > 2 {
        bld.issue(&e.loc, format!("augmethod {} is not 0, 1 or 2", turbine.aug_method));
    }
    turbine
}

/// JSBSim's turbine defaults for an element absent from the file.
pub(super) fn turbine_number(t: &TurbineAst, key: &str, default: f64) -> f32 {
    *t.numbers.get(key).unwrap_or(&default) as f32
}
