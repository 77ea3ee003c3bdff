//! Initial conditions (JSBSim FGInitialCondition): position, speed, attitude and rates of an
//! instance, set consistently; and starting the engines (`propulsion/set-running`).

use crate::fdm::atmosphere;
use crate::fdm::aux::{mach_from_impact_pressure, pitot_total_pressure};
use crate::fdm::cpu::{Batch, Mode};
use crate::fdm::earth;
use crate::fdm::eom::{dcm_n2b, quat_from_euler, to_quat};
use crate::fdm::ir::EngineKind;
use crate::fdm::props::b;
use glam::Vec3;

/// How the initial speed is given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Speed {
    Mach(f32),
    /// Calibrated airspeed (kt).
    VcKts(f32),
    /// True airspeed (ft/s).
    VtFps(f32),
}

/// An initial condition. Defaults follow JSBSim's: latitude, longitude, heading and
/// flight-path angle 0, wings level, no sideslip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialCondition {
    /// Geodetic latitude (deg; default 0).
    pub lat_deg: f32,
    /// Longitude (deg; default 0).
    pub lon_deg: f32,
    /// Altitude above sea level (ft).
    pub altitude_ft: f32,
    pub speed: Speed,
    /// True heading (deg; default 0).
    pub heading_deg: f32,
    /// Flight-path angle (deg; default 0).
    pub gamma_deg: f32,
    /// Angle of attack (rad; default 0; trim solves for it).
    pub alpha: f32,
    /// Sideslip (rad; default 0).
    pub beta: f32,
    /// Bank angle (rad; default 0).
    pub phi: f32,
}

impl InitialCondition {
    /// Level flight at `altitude_ft` and `speed`, JSBSim's other defaults.
    pub fn new(altitude_ft: f32, speed: Speed) -> Self {
        InitialCondition {
            lat_deg: 0.0,
            lon_deg: 0.0,
            altitude_ft,
            speed,
            heading_deg: 0.0,
            gamma_deg: 0.0,
            alpha: 0.0,
            beta: 0.0,
            phi: 0.0,
        }
    }

    /// True airspeed (ft/s) of the speed at the IC altitude.
    pub fn true_airspeed(&self, delta_t: f32) -> f32 {
        let atm = atmosphere::atmosphere(self.altitude_ft, delta_t);
        match self.speed {
            Speed::Mach(m) => m * atm.a,
            Speed::VtFps(v) => v,
            Speed::VcKts(vc) => {
                let a_sl = (atmosphere::GAMMA * atmosphere::R_AIR * atmosphere::T_SL).sqrt();
                let mc = vc * 1.687_81 / a_sl;
                let qc = pitot_total_pressure(mc, atmosphere::P_SL) - atmosphere::P_SL;
                mach_from_impact_pressure(qc, atm.p) * atm.a
            }
        }
    }

    /// Pitch angle that gives the flight-path angle γ at α, β, φ (JSBSim's IC relation
    /// sin γ = cosα cosβ sinθ − (sinφ sinβ + cosφ sinα cosβ) cosθ).
    pub fn theta(&self) -> f32 {
        let (sa, ca) = self.alpha.sin_cos();
        let (sb, cb) = self.beta.sin_cos();
        let (sp, cp) = self.phi.sin_cos();
        let a = ca * cb;
        let bb = sp * sb + cp * sa * cb;
        let r = (a * a + bb * bb).sqrt();
        bb.atan2(a) + (self.gamma_deg.to_radians().sin() / r).clamp(-1.0, 1.0).asin()
    }
}

/// Sets one instance's position, velocity, attitude and (zero Earth-relative) rates.
pub fn apply(batch: &mut Batch, inst: usize, ic: &InitialCondition) {
    let vt = ic.true_airspeed(batch.get(b::DELTA_T, inst));
    let lat = ic.lat_deg.to_radians();
    batch.set(b::LAT0, inst, lat);
    batch.set(b::LON0, inst, ic.lon_deg.to_radians());
    batch.set(b::DLAT, inst, 0.0);
    batch.set(b::DLON, inst, 0.0);
    batch.set(b::H_SL_FT, inst, ic.altitude_ft);
    set_attitude_velocity(batch, inst, ic, vt);
}

/// Sets attitude and velocity for α, β, φ, γ, heading and true airspeed `vt`, keeping the
/// position (used by trim for each candidate). The airspeed is relative to the air mass:
/// the ground velocity is the air-relative one plus the instance's steady wind
/// (`atmosphere/wind-*-fps`), as JSBSim's run time has it (its initial condition takes the
/// wind with the opposite sign; scripts/jsbsim_oracle.py sets it up so both agree).
pub fn set_attitude_velocity(batch: &mut Batch, inst: usize, ic: &InitialCondition, vt: f32) {
    let q = quat_from_euler(ic.phi, ic.theta(), ic.heading_deg.to_radians());
    for (s, v) in [b::Q0, b::Q1, b::Q2, b::Q3].into_iter().zip(q) {
        batch.set(s, inst, v);
    }
    let c = dcm_n2b(to_quat(q));
    let (sa, ca) = ic.alpha.sin_cos();
    let (sb, cb) = ic.beta.sin_cos();
    let uvw = Vec3::new(vt * ca * cb, vt * sb, vt * sa * cb);
    let wind = Vec3::new(batch.get(b::WIND_N, inst), batch.get(b::WIND_E, inst), batch.get(b::WIND_D, inst));
    let vn = c.transpose() * uvw + wind;
    batch.set(b::VN, inst, vn.x);
    batch.set(b::VE, inst, vn.y);
    batch.set(b::VD, inst, vn.z);
    let lat = batch.get(b::LAT0, inst) + batch.get(b::DLAT, inst);
    let (sl, cl) = lat.sin_cos();
    let om_b = c * earth::omega_ned(sl, cl);
    batch.set(b::PI, inst, om_b.x);
    batch.set(b::QI, inst, om_b.y);
    batch.set(b::RI, inst, om_b.z);
}

/// Starts every engine of every instance (`propulsion/set-running = -1`): JSBSim's
/// InitRunning puts a turbine in its run phase at full rpm, and a piston engine running with
/// both magnetos, full throttle and its propeller at its steady state.
pub fn set_running(batch: &mut Batch) {
    let m = batch.model.clone();
    for e in &m.engines {
        match &e.kind {
            EngineKind::Turbine(t) if e.thruster.propeller.is_some() => {
                let pr = e.thruster.propeller.as_ref().expect("matched a propeller");
                batch.for_each_lane(|l| crate::fdm::prop_drive::init_running_turbine(l, e, t, pr));
            }
            EngineKind::Turbine(t) => {
                batch.set_all(e.slots.running, 1.0);
                batch.set_all(e.slots.n1, t.max_n1);
                batch.set_all(e.slots.n2, t.max_n2);
                batch.set_all(e.slots.spooled, 1.0);
            }
            EngineKind::Piston(p) => {
                let pr = e.thruster.propeller.as_ref().expect("the loader gives a piston engine a propeller");
                batch.for_each_lane(|l| crate::fdm::prop_drive::init_running(l, e, p, pr));
            }
            EngineKind::Turboprop(t) => {
                let pr = e.thruster.propeller.as_ref().expect("the loader gives a turboprop a propeller");
                batch.for_each_lane(|l| crate::fdm::prop_drive::init_running_turboprop(l, e, t, pr));
            }
            // FGRocket has no InitRunning of its own. (JSBSim's steady-state march that
            // follows can light a solid motor when it runs outside a suspended
            // integration; ftma leaves a rocket as it is.)
            EngineKind::Rocket(_) => {}
            EngineKind::Electric(el) => {
                if let Some(pr) = e.thruster.propeller.as_ref() {
                    batch.for_each_lane(|l| {
                        crate::fdm::prop_drive::init_running_electric(l, e, crate::fdm::prop_drive::Power::Electric(el), pr)
                    });
                }
            }
            EngineKind::Bldc(m) => {
                let pr = e.thruster.propeller.as_ref().expect("the loader gives a brushless DC motor a propeller");
                batch.for_each_lane(|l| crate::fdm::prop_drive::init_running_electric(l, e, crate::fdm::prop_drive::Power::Bldc(m), pr));
            }
        }
    }
}

/// Applies an IC to every instance and runs JSBSim's run_ic pass. An aircraft with gas cells
/// runs it twice: JSBSim's RunIC runs the models once in `Initialize` and once more, and a
/// gas cell's state (its temperature follows the last pass's ideal volume change) keeps both.
pub fn initialize(batch: &mut Batch, ic: &InitialCondition) {
    for i in 0..batch.n {
        apply(batch, i, ic);
    }
    let passes = if batch.model.buoyancy.totals.is_some() { 2 } else { 1 };
    batch.run(passes, Mode::INIT);
}
