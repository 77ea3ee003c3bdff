//! FGPropulsion: each engine's thrust through its (direct) thruster into body forces and
//! moments about the CG, then fuel drawn from the feed tanks of the highest priority that
//! still hold usable fuel.

use crate::fdm::ir::Model;
use crate::fdm::lane::Lane;
use crate::fdm::mass::structural_to_body;
use crate::fdm::props::b;
use crate::fdm::turbine::turbine;
use glam::Vec3;

/// Runs Propulsion (after its functions) for one lane.
pub fn propulsion(l: &mut Lane, m: &Model, dt: f32, trim: bool) {
    let cg = l.v3([b::CG_X, b::CG_Y, b::CG_Z]);
    let mut f = Vec3::ZERO;
    let mut mo = Vec3::ZERO;
    for e in &m.engines {
        let thrust = turbine(l, e, dt, trim) * l.g(e.slots.reverser_angle).cos();
        let (sp, cp) = l.g(e.slots.pitch_angle).sin_cos();
        let (sy, cy) = l.g(e.slots.yaw_angle).sin_cos();
        let fe = Vec3::new(thrust * cp * cy, thrust * cp * sy, -thrust * sp);
        let loc = e.thruster.location;
        let r = structural_to_body(Vec3::new(loc[0] as f32, loc[1] as f32, loc[2] as f32), cg);
        f += fe;
        mo += r.cross(fe);
        if !trim && dt > 0.0 {
            consume_fuel(l, m, e, dt);
        }
    }
    l.set_v3([b::FBX_PROP, b::FBY_PROP, b::FBZ_PROP], f);
    l.set_v3([b::L_PROP, b::M_PROP, b::N_PROP], mo);
}

fn consume_fuel(l: &mut Lane, m: &Model, e: &crate::fdm::ir::Engine, dt: f32) {
    let s = &e.slots;
    let ff = l.g(s.fuel_flow_pph) / 3600.0;
    l.s(s.fuel_flow_pps, ff);
    // The highest priority (lowest number ≥ 1) among the feed tanks with usable fuel.
    let mut best = u32::MAX;
    for &t in &e.feeds {
        let tank = &m.tanks[t as usize];
        if tank.priority != 0 && l.g(tank.contents) > tank.unusable && tank.priority < best {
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
        tank.priority == best && l.g(tank.contents) > tank.unusable
    };
    let n = e.feeds.iter().filter(|&&t| feeds(l, t)).count() as f32;
    let burn = ff * dt;
    for &t in &e.feeds {
        if feeds(l, t) {
            let tank = &m.tanks[t as usize];
            let now = l.g(tank.contents);
            l.s(tank.contents, (now - burn / n).max(tank.unusable.min(now)).max(0.0));
        }
    }
    l.s(s.fuel_used, l.g(s.fuel_used) + burn);
}
