//! FGBuoyantForces for one lane: each gas cell's FGGasCell::Calculate as JSBSim 1.3.3 has it
//! (temperature from its heat functions and adiabatic work, pressure with the relief limit,
//! manual valving, its ballonets' FGBallonet::Calculate, safety valving, volume and gross
//! buoyancy), the
//! buoyancy as a force along local up at the cell's location, and the gas totals (mass,
//! moment, inertia about this frame's CG) the next frame's mass balance adds.
//!
//! State lives in f32 slots and is computed in f64; the new temperature and pressure are
//! rounded to f32 before they are used, so the ideal volume change is that of the stored
//! values (the WGSL twin computes the same terms in f32).

use crate::fdm::eom::{dcm_n2b, quat};
use crate::fdm::ir::buoyancy::{CV_AIR, M_AIR, R_GAS, SLUG_TO_LB};
use crate::fdm::ir::{Ballonet, Buoyancy, Envelope, EnvelopeSlots, GasCell};
use crate::fdm::lane::Lane;
use crate::fdm::mass::{point_inertia, structural_to_body};
use crate::fdm::props::b;
use glam::{DVec3, Vec3};

/// The air around the envelope (FGBuoyantForces' inputs).
#[derive(Debug, Clone, Copy)]
struct Air {
    /// Temperature (°R).
    t: f64,
    /// Pressure (psf).
    p: f64,
    /// Density (slug/ft³).
    rho: f64,
    /// Gravity's magnitude (ft/s²).
    g: f64,
}

/// Mass (slug), moment (lbs·in, structural) and inertia about the CG (slug·ft²: diagonal,
/// then xy, xz, yz).
#[derive(Debug, Clone, Copy, Default)]
struct MassProps {
    mass: f64,
    moment: DVec3,
    d: DVec3,
    o: DVec3,
}

impl MassProps {
    fn add(&mut self, o: MassProps) {
        self.mass += o.mass;
        self.moment += o.moment;
        self.d += o.d;
        self.o += o.o;
    }
}

fn f32r(x: f64) -> f64 {
    x as f32 as f64
}

/// The ideal volume change n R (T/P − T₀/P₀), written as n R ((T − T₀)/P − T₀ (P − P₀)/(P P₀))
/// so that f32 keeps its digits.
pub fn dvolume_ideal(n: f64, t: f64, p: f64, t0: f64, p0: f64) -> f64 {
    n * R_GAS * ((t - t0) / p - t0 * (p - p0) / (p * p0))
}

fn loc(e: &Envelope) -> Vec3 {
    Vec3::new(e.location[0] as f32, e.location[1] as f32, e.location[2] as f32)
}

/// An envelope's own and parallel-axis inertia holding `mass` (slug), about `cg` (in).
fn inertia(e: &Envelope, mass: f64, cg: Vec3) -> MassProps {
    let u = e.unit_inertia();
    let p = point_inertia(mass as f32, structural_to_body(loc(e), cg));
    MassProps {
        mass,
        moment: DVec3::from(e.location) * mass * SLUG_TO_LB,
        d: DVec3::new(u[0], u[1], u[2]) * mass + p.d.as_dvec3(),
        o: p.o.as_dvec3(),
    }
}

fn heat(l: &Lane, s: &EnvelopeSlots) -> f64 {
    s.heat.map(|h| l.g(h) as f64).unwrap_or(0.0)
}

/// FGBallonet::Calculate; returns its mass properties.
fn ballonet(l: &mut Lane, bl: &Ballonet, parent_t: f64, parent_p: f64, air: Air, dt: f64, cg: Vec3) -> MassProps {
    let (s, e) = (&bl.slots, &bl.envelope);
    let (t0, p0) = (l.g(s.temp) as f64, l.g(s.pressure) as f64);
    let mut c = l.g(s.contents) as f64;
    let du = heat(l, s);
    l.s(bl.heat_flow, du as f32);
    let t = if c > 0.0 { f32r(t0 + (du * dt - p0 * l.g(s.dvolume) as f64) / (CV_AIR * c * R_GAS)) } else { parent_t };
    let p = f32r((c * R_GAS * t / e.max_volume).max(parent_p));
    if let Some(bs) = bl.blower {
        let added = l.g(bs) as f64 * dt;
        if added > 0.0 {
            c += p * added / (R_GAS * t);
        }
    }
    let open = l.g(s.valve_open) as f64;
    let relief = p > air.p + e.max_overpressure;
    if e.valve_coefficient > 0.0 && (open > 0.0 || relief) {
        let valved = if relief { 1.0 } else { open } * e.valve_coefficient * (p - air.p) * dt;
        // JSBSim 1.3.3 keeps at least one mole (later versions clamp at ambient pressure).
        c = (c - p * valved / (R_GAS * t)).max(1.0);
    }
    l.s(s.temp, t as f32);
    l.s(s.contents, c as f32);
    l.s(s.pressure, p as f32);
    l.s(s.volume, (c * R_GAS * t / p) as f32);
    l.s(s.dvolume, dvolume_ideal(c, t, p, t0, p0) as f32);
    let mass = l.g(s.contents) as f64 * M_AIR;
    inertia(e, mass, cg)
}

/// FGGasCell::Calculate up to its ballonets: temperature, pressure and manual valving.
fn cell_first(l: &mut Lane, gc: &GasCell, air: Air, dt: f64) {
    let (s, e) = (&gc.slots, &gc.envelope);
    let (t0, p0) = (l.g(s.temp) as f64, l.g(s.pressure) as f64);
    l.s(s.old_temp, t0 as f32);
    l.s(s.old_pressure, p0 as f32);
    let mut c = l.g(s.contents) as f64;
    let bv: f64 = gc.ballonets.iter().map(|bl| l.g(bl.slots.volume) as f64).sum();
    let bheat: f64 = gc.ballonets.iter().map(|bl| l.g(bl.heat_flow) as f64).sum();
    let t = match s.heat {
        Some(h) if c > 0.0 => f32r(t0 + (l.g(h) as f64 * dt - p0 * l.g(s.dvolume) as f64 - bheat) / (gc.cv * c * R_GAS)),
        _ => air.t,
    };
    let ideal = c * R_GAS * t / (e.max_volume - bv);
    let p = f32r(if ideal > air.p + e.max_overpressure { air.p + e.max_overpressure } else { ideal.max(air.p) });
    let open = l.g(s.valve_open) as f64;
    if e.valve_coefficient > 0.0 && open > 0.0 {
        // JSBSim 1.3.3: the whole cell's height, whatever its fullness, and no floor on the
        // pressure difference (later versions scale the height and clamp at zero).
        let height = 2.0 * e.radius[2] + e.width[2];
        let gas_rho = gc.molar_mass * p / (R_GAS * t);
        let dp = p + height * air.g * (air.rho - gas_rho) - air.p;
        let valved = open * e.valve_coefficient * dp * dt;
        c = (c - p * valved / (R_GAS * t)).max(0.0);
    }
    l.s(s.temp, t as f32);
    l.s(s.pressure, p as f32);
    l.s(s.contents, c as f32);
}

/// The rest of FGGasCell::Calculate: the ballonets, safety valving, volume and buoyancy;
/// returns the buoyancy (lbs) and the cell's mass properties.
fn cell_finish(l: &mut Lane, gc: &GasCell, air: Air, dt: f64, cg: Vec3) -> (f64, MassProps) {
    let (s, e) = (&gc.slots, &gc.envelope);
    let (t0, p0) = (l.g(s.old_temp) as f64, l.g(s.old_pressure) as f64);
    let (t, p) = (l.g(s.temp) as f64, l.g(s.pressure) as f64);
    let mut c = l.g(s.contents) as f64;
    let mut mp = MassProps::default();
    let mut bv = 0.0;
    for bl in &gc.ballonets {
        mp.add(ballonet(l, bl, t, p, air, dt, cg));
        bv += l.g(bl.slots.volume) as f64;
    }
    if c * R_GAS * t / (e.max_volume - bv) > air.p + e.max_overpressure {
        c = (air.p + e.max_overpressure) * (e.max_volume - bv) / (R_GAS * t);
    }
    // An empty cell (JSBSim 1.3.3 has no case of its own) holds its ballonets' volume.
    l.s(s.contents, c as f32);
    let c = l.g(s.contents) as f64;
    let volume = c * R_GAS * t / p + bv;
    l.s(s.volume, volume as f32);
    l.s(s.dvolume, dvolume_ideal(c, t, p, t0, p0) as f32);
    let lift = volume * air.rho * air.g;
    l.s(gc.buoyancy, lift as f32);
    let mut own = inertia(e, c * gc.molar_mass, cg);
    own.add(mp);
    (lift, own)
}

fn air(l: &Lane) -> Air {
    let (sin_lat, cos_lat) = (l.g(b::LAT0) + l.g(b::DLAT)).sin_cos();
    let g = crate::fdm::earth::gravity_ned(sin_lat, cos_lat, l.g(b::H_SL_FT)).1;
    Air { t: l.g(b::T_R) as f64, p: l.g(b::P_PSF) as f64, rho: l.g(b::RHO) as f64, g: g as f64 }
}

/// The first half of FGBuoyantForces for one lane (after the external reactions, as in
/// JSBSim): each cell's temperature, pressure and manual valving. The ballonets' functions
/// run next, then [`buoyant_forces_finish`]. dt 0 (an initial-condition pass or a trim)
/// integrates nothing.
pub fn buoyant_forces_first(l: &mut Lane, bu: &Buoyancy, dt: f32) {
    if bu.totals.is_none() {
        return;
    }
    let air = air(l);
    for gc in &bu.cells {
        cell_first(l, gc, air, dt as f64);
    }
}

/// The second half of FGBuoyantForces for one lane: the ballonets, the cells' volume and
/// buoyancy, the force and moment built-ins and the gas totals.
pub fn buoyant_forces_finish(l: &mut Lane, bu: &Buoyancy, dt: f32) {
    let Some(tot) = bu.totals else { return };
    let air = air(l);
    let cg = l.v3([b::CG_X, b::CG_Y, b::CG_Z]);
    let c = dcm_n2b(quat(l));
    let (mut f, mut mo) = (Vec3::ZERO, Vec3::ZERO);
    let mut mp = MassProps::default();
    for gc in &bu.cells {
        let (lift, m) = cell_finish(l, gc, air, dt as f64, cg);
        mp.add(m);
        let fb = c * Vec3::new(0.0, 0.0, -(lift as f32));
        f += fb;
        mo += structural_to_body(loc(&gc.envelope), cg).cross(fb);
    }
    l.set_v3([b::FBX_BUOY, b::FBY_BUOY, b::FBZ_BUOY], f);
    l.set_v3([b::L_BUOY, b::M_BUOY, b::N_BUOY], mo);
    l.s(tot.mass, mp.mass as f32);
    l.set_v3(tot.moment, mp.moment.as_vec3());
    l.set_v3([tot.inertia[0], tot.inertia[1], tot.inertia[2]], mp.d.as_vec3());
    l.set_v3([tot.inertia[3], tot.inertia[4], tot.inertia[5]], mp.o.as_vec3());
}
