//! FGRocket and its FGNozzle for one engine and one lane (JSBSim 1.3.3), and the propellant
//! it draws (FGPropulsion::ConsumeFuel for a rocket).
//!
//! A frame's vacuum thrust comes from the propellant drawn in the frame before it: a liquid
//! rocket's is Isp × (fuel + oxidizer drawn) / dt, so its thrust follows the throttle one
//! frame late; a solid motor's comes from its table of the propellant burned (lit when the
//! throttle reaches 1, then burning to the end), ramped up by a sine over its build-up
//! time. The nozzle subtracts the ambient pressure on its exit area. While the integration
//! is suspended (run_ic, and every trim evaluation, its steady state included) JSBSim's
//! rocket does not run: its thrust stays what it was, zero on a fresh start, so a rocket
//! cannot trim on its own thrust.

use crate::fdm::ir::{Engine, EngineSlots, KernelTable, Model, Rocket};
use crate::fdm::lane::Lane;
use crate::fdm::props::b;

/// One frame of the rocket: returns the nozzle's thrust (lbf, before the reverser). With
/// `suspended` (dt = 0) nothing changes and the last thrust is returned.
pub fn rocket(l: &mut Lane, r: &Rocket, s: &EngineSlots, dt: f32, suspended: bool) -> f32 {
    if suspended {
        return l.g(s.thrust);
    }
    let (p, rs) = (&r.p, &r.s);
    let drawn = l.g(rs.fuel_expended) + l.g(rs.oxi_expended);
    let flow = drawn / dt;
    l.s(rs.total_expended, l.g(rs.total_expended) + drawn);
    let throttle = l.g(s.throttle_pos);
    let starved = l.g(s.starved) != 0.0;
    let vacuum = match &p.thrust_table {
        Some(table) => {
            let burn_time = l.g(rs.burn_time);
            if (throttle == 1.0 || burn_time > 0.0) && !starved {
                let mut v =
                    solid_thrust(table, l.g(rs.total_expended)) * (1.0 + l.g(rs.thrust_variation)) * (1.0 + l.g(rs.total_isp_variation));
                if burn_time <= p.buildup_time && p.buildup_time > 0.0 {
                    v *= (burn_time / p.buildup_time * std::f32::consts::FRAC_PI_2).sin();
                }
                l.s(rs.burn_time, burn_time + dt);
                v
            } else {
                0.0
            }
        }
        None => {
            if throttle < p.min_throttle || starved {
                l.s(rs.pct_power, 0.0);
                0.0
            } else {
                l.s(rs.pct_power, throttle);
                l.g(rs.isp) * flow
            }
        }
    };
    l.s(rs.vacuum_thrust, vacuum);
    let thrust = if vacuum > 0.0 { (vacuum - l.g(b::P_PSF) * p.nozzle_area).max(0.0) } else { 0.0 };
    l.s(s.thrust, thrust);
    l.s(rs.total_impulse, l.g(rs.total_impulse) + thrust * dt);
    l.s(rs.total_vac_impulse, l.g(rs.total_vac_impulse) + vacuum * dt);
    thrust
}

/// A solid motor's vacuum thrust (lbf) after `burned` lbs of propellant.
fn solid_thrust(table: &KernelTable, burned: f32) -> f32 {
    table.value(burned as f64, 0.0) as f32
}

/// Draws the rocket's propellant after its frame (not while suspended): fuel from the FUEL
/// feed tanks of the highest priority holding usable fuel, oxidizer likewise from the
/// OXIDIZER ones. Starved (and nothing drawn, the last draw kept) when there is no fuel, or
/// oxidizer tanks exist but none holds any.
pub fn consume_propellant(l: &mut Lane, m: &Model, e: &Engine, r: &Rocket, dt: f32) {
    let (p, rs) = (&r.p, &r.s);
    let usable = |l: &Lane, t: u32| {
        let tank = &m.tanks[t as usize];
        tank.priority != 0 && l.g(tank.contents) > tank.unusable
    };
    let best = |l: &Lane, oxidizer: bool| {
        e.feeds.iter().filter(|&&t| m.tanks[t as usize].oxidizer == oxidizer && usable(l, t)).map(|&t| m.tanks[t as usize].priority).min()
    };
    let fuel_priority = best(l, false);
    let oxi_priority = best(l, true);
    let has_oxi_tanks = e.feeds.iter().any(|&t| m.tanks[t as usize].oxidizer && m.tanks[t as usize].priority != 0);
    // JSBSim finds oxidizer only alongside fuel.
    let oxi_starved = oxi_priority.is_none() || fuel_priority.is_none();
    let starved = fuel_priority.is_none() || (has_oxi_tanks && oxi_starved);
    l.s(e.slots.starved, if starved { 1.0 } else { 0.0 });
    if starved {
        return;
    }
    let mixture = l.g(rs.mixture_ratio);
    let pct = l.g(rs.pct_power);
    let fuel_rate = match p.thrust_table {
        Some(_) => l.g(rs.vacuum_thrust) / l.g(rs.isp) / (1.0 + l.g(rs.total_isp_variation)),
        None => p.prop_flow_max / (1.0 + mixture) * pct,
    };
    let oxi_rate = p.prop_flow_max * mixture / (1.0 + mixture) * pct;
    l.s(e.slots.fuel_flow_pps, fuel_rate);
    l.s(rs.oxi_flow_rate, oxi_rate);
    let (fuel, oxi) = (fuel_rate * dt, oxi_rate * dt);
    l.s(rs.fuel_expended, fuel);
    l.s(rs.oxi_expended, oxi);
    for (priority, oxidizer, amount) in [(fuel_priority, false, fuel), (oxi_priority, true, oxi)] {
        let Some(priority) = priority else { continue };
        let feeds = |l: &Lane, t: u32| {
            let tank = &m.tanks[t as usize];
            tank.oxidizer == oxidizer && tank.priority == priority && usable(l, t)
        };
        let picked: Vec<u32> = e.feeds.iter().copied().filter(|&t| feeds(l, t)).collect();
        let n = picked.len() as f32;
        for t in picked {
            crate::fdm::mass::drain(l, &m.tanks[t as usize], amount / n);
        }
    }
}
