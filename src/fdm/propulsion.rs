//! FGPropulsion: each engine's thrust through its thruster (direct, a rocket's nozzle, or a
//! propeller driven by a piston engine) into body forces and moments about the CG, then fuel drawn from the feed
//! tanks of the highest priority that still hold usable fuel. In a trim evaluation a piston
//! engine and its propeller are first marched to their steady state (GetSteadyState).

use crate::fdm::ir::{Engine, EngineKind, Model, Propeller};
use crate::fdm::lane::{for_lanes, Lane};
use crate::fdm::mass::structural_to_body;
use crate::fdm::piston::HP_TO_FTLBS;
use crate::fdm::prop_drive;
use crate::fdm::propeller::PropOutputs;
use crate::fdm::props::b;
use crate::fdm::rocket;
use crate::fdm::turbine::turbine;
use glam::Vec3;

/// Runs Propulsion (after its functions) for one lane with time step `dt` (s; 0 in run_ic's
/// pass and a trim evaluation's): `trimming` is JSBSim's trim status (a trim evaluation), and
/// `steady` (a trim frame) marches the propeller engines to their steady state first
/// (GetSteadyState).
pub fn propulsion(l: &mut Lane, m: &Model, dt: f32, trimming: bool, steady: bool) {
    let cg = l.v3([b::CG_X, b::CG_Y, b::CG_Z]);
    let mut f = Vec3::ZERO;
    let mut mo = Vec3::ZERO;
    for e in &m.engines {
        let (fe, me) = engine(l, m, e, cg, dt, trimming, steady);
        f += fe;
        mo += me;
    }
    finish(l, m, dt, f, mo);
}

/// [`propulsion`] on every lane of a chunk `x` of `w` lanes. An engine driving a propeller
/// outside a trim evaluation runs as [`prop_drive::prop_frames`] (every lane's engine, then
/// every lane's propeller); every other engine lane by lane. Each lane computes what
/// [`propulsion`] computes, in the same order: engine by engine, then the tanks' flows.
pub fn propulsion_chunk(x: &mut [f32], w: usize, m: &Model, dt: f32, trimming: bool, steady: bool) {
    // The executor's chunks have at most `ops::MAX_W` (64) lanes; a wider one goes lane by lane.
    const MAX_W: usize = 64;
    if trimming || w > MAX_W || !m.engines.iter().any(|e| split(e).is_some()) {
        for_lanes(x, w, |l| propulsion(l, m, dt, trimming, steady));
        return;
    }
    // Per-lane sums on the stack (this runs every frame of every chunk).
    let mut f = [Vec3::ZERO; MAX_W];
    let mut mo = [Vec3::ZERO; MAX_W];
    let mut outs = Vec::with_capacity(w);
    for e in &m.engines {
        match split(e) {
            Some((power, prop)) => {
                prop_drive::prop_frames(x, w, e, power, prop, dt as f64, &mut outs);
                for_lanes(x, w, |l| {
                    let cg = l.v3([b::CG_X, b::CG_Y, b::CG_Z]);
                    let (fe, me) = propeller_forces(e, &outs[l.i], cg);
                    f[l.i] += fe;
                    mo[l.i] += me;
                    // Outside a trim evaluation, as in `engine`.
                    consume_fuel(l, m, e, dt);
                });
            }
            None => for_lanes(x, w, |l| {
                let cg = l.v3([b::CG_X, b::CG_Y, b::CG_Z]);
                let (fe, me) = engine(l, m, e, cg, dt, trimming, steady);
                f[l.i] += fe;
                mo[l.i] += me;
            }),
        }
    }
    for_lanes(x, w, |l| {
        let (fi, moi) = (f[l.i], mo[l.i]);
        finish(l, m, dt, fi, moi);
    });
}

/// The power of an engine that drives a propeller through [`prop_drive::prop_frame`], and
/// the propeller (a turbine's output goes through the turbine kernel first: none).
fn split(e: &Engine) -> Option<(prop_drive::Power<'_>, &Propeller)> {
    let prop = e.thruster.propeller.as_ref()?;
    let power = match &e.kind {
        EngineKind::Piston(p) => prop_drive::Power::Piston(p),
        EngineKind::Turboprop(t) => prop_drive::Power::Turboprop(t),
        EngineKind::Electric(el) => prop_drive::Power::Electric(el),
        EngineKind::Bldc(m) => prop_drive::Power::Bldc(m),
        EngineKind::Turbine(_) | EngineKind::Rocket(_) => return None,
    };
    Some((power, prop))
}

/// The tanks' external flows (outside a trim) and the summed engine forces and moments.
fn finish(l: &mut Lane, m: &Model, dt: f32, f: Vec3, mo: Vec3) {
    if dt > 0.0 {
        external_flows(l, m, dt);
    }
    l.set_v3([b::FBX_PROP, b::FBY_PROP, b::FBZ_PROP], f);
    l.set_v3([b::L_PROP, b::M_PROP, b::N_PROP], mo);
}

/// One engine of one lane: its body force and moment about the CG `cg`, its fuel drawn (and
/// its starved flag set) in every frame but a trim evaluation's, a rocket's propellant in
/// every frame with a time step.
fn engine(l: &mut Lane, m: &Model, e: &Engine, cg: Vec3, dt: f32, trimming: bool, steady: bool) -> (Vec3, Vec3) {
    let trim = dt == 0.0;
    let (fe, me) = if let Some((power, prop)) = split(e) {
        drive_propeller(l, e, power, prop, steady, dt, cg)
    } else {
        match (&e.kind, &e.thruster.propeller) {
            (EngineKind::Turbine(t), None) => {
                let thrust = turbine(l, t, &e.slots, dt, trim);
                direct(l, e, thrust, cg)
            }
            (EngineKind::Rocket(r), None) => {
                let thrust = rocket::rocket(l, r, &e.slots, dt, trim);
                if !trim {
                    rocket::consume_propellant(l, m, e, r, dt);
                }
                return direct(l, e, thrust, cg);
            }
            (EngineKind::Turbine(t), Some(prop)) => {
                let value = turbine(l, t, &e.slots, dt, trim);
                drive_propeller(l, e, prop_drive::Power::Turbine(value as f64), prop, steady, dt, cg)
            }
            // FGElectric through a direct thruster: the shaft power's ft·lbf/s become lbf.
            (EngineKind::Electric(el), None) => {
                let hp = el.power_watts * l.g(e.slots.throttle_pos) as f64 / prop_drive::WATTS_PER_HP;
                l.s(el.power_hp, hp as f32);
                let thrust = (hp * HP_TO_FTLBS) as f32;
                l.s(e.slots.thrust, thrust * l.g(e.slots.reverser_angle).cos());
                direct(l, e, thrust, cg)
            }
            (EngineKind::Piston(_) | EngineKind::Turboprop(_) | EngineKind::Bldc(_), None) => {
                unreachable!("the loader gives a piston, turboprop or brushless DC engine a propeller")
            }
            (EngineKind::Rocket(_), Some(_)) => unreachable!("the loader refuses a rocket driving a propeller"),
            (_, Some(_)) => unreachable!("split gives the power of every other engine driving a propeller"),
        }
    };
    // FGPropulsion::ConsumeFuel runs in every frame but a trim evaluation's (JSBSim skips it
    // under trim status), run_ic's included: there it draws nothing (dt 0) but sets the
    // engine's starved flag, which the steady-state march of propulsion/set-running then
    // reads (an aircraft whose feed tanks start empty starts with its engines out).
    if !trimming {
        consume_fuel(l, m, e, dt);
    }
    (fe, me)
}

/// FGTank::Calculate's transfer: each tank's `external-flow-rate-pps` drains it (negative)
/// down to its unusable fuel or fills it (positive) up to its capacity, after the engines.
fn external_flows(l: &mut Lane, m: &Model, dt: f32) {
    for t in &m.tanks {
        let flow = l.g(t.external_flow);
        if flow < 0.0 {
            crate::fdm::mass::drain(l, t, -flow * dt);
        } else if flow > 0.0 {
            l.s(t.contents, (l.g(t.contents) + flow * dt).min(t.capacity));
        }
    }
}

/// A direct (or nozzle) thruster's body force and moment about the CG: `thrust` (lbf) times
/// the cosine of the reverser angle, along the thruster's pitch and yaw.
fn direct(l: &Lane, e: &Engine, thrust: f32, cg: Vec3) -> (Vec3, Vec3) {
    let loc = e.thruster.location;
    let thrust = thrust * l.g(e.slots.reverser_angle).cos();
    let (sp, cp) = l.g(e.slots.pitch_angle).sin_cos();
    let (sy, cy) = l.g(e.slots.yaw_angle).sin_cos();
    let fe = Vec3::new(thrust * cp * cy, thrust * cp * sy, -thrust * sp);
    let r = structural_to_body(Vec3::new(loc[0] as f32, loc[1] as f32, loc[2] as f32), cg);
    (fe, r.cross(fe))
}

/// One frame of a propeller and what drives it (marched to its steady state first in a trim
/// evaluation): its body force and its moment about the CG, reaction torque and gyroscopic
/// moment plus the thrust acting at the hub shifted by the P-factor.
fn drive_propeller(l: &mut Lane, e: &Engine, power: prop_drive::Power, prop: &Propeller, steady: bool, dt: f32, cg: Vec3) -> (Vec3, Vec3) {
    if steady {
        prop_drive::steady_state(l, e, power, prop);
    }
    let out = prop_drive::prop_frame(l, e, power, prop, dt as f64);
    propeller_forces(e, &out, cg)
}

/// A propeller's body force and its moment about the CG `cg` from its outputs.
fn propeller_forces(e: &Engine, out: &PropOutputs, cg: Vec3) -> (Vec3, Vec3) {
    let loc = e.thruster.location;
    let fe = out.force.as_vec3();
    let acting = Vec3::new(loc[0] as f32, (loc[1] + out.acting_shift[0]) as f32, (loc[2] + out.acting_shift[1]) as f32);
    (fe, out.moment.as_vec3() + structural_to_body(acting, cg).cross(fe))
}

fn consume_fuel(l: &mut Lane, m: &Model, e: &crate::fdm::ir::Engine, dt: f32) {
    let s = &e.slots;
    let ff = l.g(s.fuel_flow_pph) / 3600.0;
    l.s(s.fuel_flow_pps, ff);
    // The highest priority (lowest number ≥ 1) among the feed tanks with usable fuel.
    let mut best = u32::MAX;
    for &t in &e.feeds {
        let tank = &m.tanks[t as usize];
        if !tank.oxidizer && tank.priority != 0 && l.g(tank.contents) > tank.unusable && tank.priority < best {
            best = tank.priority;
        }
    }
    if best == u32::MAX {
        l.s(s.starved, 1.0);
        return;
    }
    l.s(s.starved, 0.0);
    let feeds = |l: &Lane, t: u32| {
        let tank = &m.tanks[t as usize];
        !tank.oxidizer && tank.priority == best && l.g(tank.contents) > tank.unusable
    };
    let n = e.feeds.iter().filter(|&&t| feeds(l, t)).count() as f32;
    let burn = ff * dt;
    for &t in &e.feeds {
        if feeds(l, t) {
            crate::fdm::mass::drain(l, &m.tanks[t as usize], burn / n);
        }
    }
    l.s(s.fuel_used, l.g(s.fuel_used) + burn);
}
