//! FGPropulsion: each engine's thrust through its (direct) thruster into body forces and
//! moments about the CG, then fuel drawn from the feed tanks of the highest priority that
//! still hold usable fuel.

use crate::fdm::eom::cross;
use crate::fdm::ir::Model;
use crate::fdm::lane::Lane;
use crate::fdm::mass::structural_to_body;
use crate::fdm::props::b;
use crate::fdm::turbine::turbine;

/// Runs Propulsion (after its functions) for one lane.
pub fn propulsion(l: &mut Lane, m: &Model, dt: f32, trim: bool) {
    let cg = [l.g(b::CG_X), l.g(b::CG_Y), l.g(b::CG_Z)];
    let mut f = [0.0f32; 3];
    let mut mo = [0.0f32; 3];
    for e in &m.engines {
        let thrust = turbine(l, e, dt, trim) * l.g(e.slots.reverser_angle).cos();
        let (sp, cp) = l.g(e.slots.pitch_angle).sin_cos();
        let (sy, cy) = l.g(e.slots.yaw_angle).sin_cos();
        let fe = [thrust * cp * cy, thrust * cp * sy, -thrust * sp];
        let loc = e.thruster.location;
        let r = structural_to_body([loc[0] as f32, loc[1] as f32, loc[2] as f32], cg);
        let me = cross(r, fe);
        for k in 0..3 {
            f[k] += fe[k];
            mo[k] += me[k];
        }
        if !trim && dt > 0.0 {
            consume_fuel(l, m, e, dt);
        }
    }
    l.s(b::FBX_PROP, f[0]);
    l.s(b::FBY_PROP, f[1]);
    l.s(b::FBZ_PROP, f[2]);
    l.s(b::L_PROP, mo[0]);
    l.s(b::M_PROP, mo[1]);
    l.s(b::N_PROP, mo[2]);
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
