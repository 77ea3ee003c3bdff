//! FGPropeller's behaviour for one propeller: the local inflow (aero velocity plus the
//! rotation's share at the hub), advance ratio, helical tip Mach, the constant-speed
//! governor's blade angle, power absorbed, thrust, induced velocity (momentum theory),
//! P-factor as a shift of the thrust line, reaction torque and gyroscopic moment, and the
//! rpm from the excess torque. Computed in f64 from the f32 state.

use crate::fdm::ir::PropellerParams;
use glam::{DMat3, DVec3};

/// The propeller's carried state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PropState {
    /// Propeller rpm.
    pub rpm: f64,
    /// Blade angle (deg).
    pub pitch: f64,
}

/// The air and body state a propeller reads (body axes; ft, ft/s, rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PropInputs {
    pub aero_uvw: DVec3,
    pub aero_pqr: DVec3,
    /// Inertial body rates.
    pub pqr_i: DVec3,
    /// Air density (slug/ft³) and speed of sound (ft/s).
    pub rho: f64,
    pub sound_speed: f64,
    /// The hub relative to the CG and the thruster frame (body axes, ft).
    pub hub: DVec3,
    /// Thruster to body rotation (FGForce's custom transform).
    pub transform: DMat3,
    /// The governor's setting (fcs/advance-pos-norm) and feathering.
    pub advance: f64,
    pub feathered: bool,
    /// Reversed (a turboprop's reverser), and then the reverse coefficient (its throttle).
    pub reversed: bool,
    pub reverse_coef: f64,
}

/// What the propeller gives out this frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PropOutputs {
    pub thrust: f64,
    /// Body-axis force (lbf) and the moment about the CG from the reaction torque and
    /// gyroscopic effect (lbf·ft), before the thrust's own lever arm.
    pub force: DVec3,
    pub moment: DVec3,
    /// The thrust line's shift from the hub (structural in, y and z) by the P-factor.
    pub acting_shift: [f64; 2],
    pub advance_ratio: f64,
    pub thrust_coefficient: f64,
    pub helical_tip_mach: f64,
    pub induced_velocity: f64,
    pub power_required: f64,
    pub torque: f64,
}

/// FGForce's custom transform for a thruster oriented (roll, pitch, yaw) to the body.
pub fn thruster_transform(roll: f64, pitch: f64, yaw: f64) -> DMat3 {
    if roll == 0.0 && pitch == 0.0 && yaw == 0.0 {
        // The same matrix the general form gives, without six sines and cosines per frame.
        return DMat3::IDENTITY;
    }
    let (sp, cp) = pitch.sin_cos();
    let (sr, cr) = roll.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    DMat3::from_cols(
        DVec3::new(cp * cy, cp * sy, -sp),
        DVec3::new(sr * sp * cy - cr * sy, sr * sp * sy + cr * cy, sr * cp),
        DVec3::new(cr * cy * sp + sr * sy, cr * sy * sp - sr * cy, cr * cp),
    )
}

/// One frame of the propeller given the engine's shaft power (ft·lbf/s), time step `dt`.
pub fn propeller(p: &PropellerParams, st: &mut PropState, i: &PropInputs, engine_power: f64, dt: f64) -> PropOutputs {
    use std::f64::consts::PI;
    let m_t = i.transform;
    let local = m_t.transpose() * (i.aero_uvw + i.aero_pqr.cross(i.hub));
    let vel = local.x;
    let rps = st.rpm / 60.0;
    let d = p.diameter;
    let area = 0.25 * d * d * PI;
    let v_tip = rps * d * PI;
    let helical_tip_mach = (v_tip * v_tip + vel * vel).sqrt() / i.sound_speed;
    let j = if rps > 0.01 { vel / (d * rps) } else { vel / d };
    // Power required (the governor moves the blade angle first).
    let fixed = p.max_pitch == p.min_pitch;
    let mut cp = if fixed {
        p.c_power.value(j, 0.0)
    } else {
        if p.constant_speed {
            if !i.feathered && !i.reversed {
                let rpm_req = p.min_rpm + (p.max_rpm - p.min_rpm) * i.advance;
                if st.rpm > 200.0 {
                    st.pitch -= (rpm_req - st.rpm) * dt;
                }
                st.pitch = st.pitch.clamp(p.min_pitch, p.max_pitch);
            } else if !i.feathered {
                let pitch_req = p.min_pitch - (p.min_pitch - p.reverse_pitch) * i.reverse_coef;
                if st.rpm > 200.0 {
                    st.pitch += (pitch_req - st.pitch) / 200.0;
                }
                if st.rpm > p.max_rpm {
                    st.pitch += (p.max_rpm - st.rpm) / 50.0;
                    st.pitch = st.pitch.clamp(p.reverse_pitch, p.max_pitch);
                }
            } else {
                st.pitch += (p.max_pitch - st.pitch) / 300.0;
            }
        }
        p.c_power.value(j, st.pitch)
    };
    cp *= p.cp_factor;
    if let Some(t) = &p.cp_mach {
        cp *= t.value(helical_tip_mach, 0.0);
    }
    let local_rps = rps.max(0.01);
    let power_required = cp * local_rps.powi(3) * d.powi(5) * i.rho;
    let power_available = engine_power - power_required;
    // Thrust.
    let mut ct = if fixed { p.c_thrust.value(j, 0.0) } else { p.c_thrust.value(j, st.pitch) };
    ct *= p.ct_factor;
    if let Some(t) = &p.ct_mach {
        ct *= t.value(helical_tip_mach, 0.0);
    }
    let thrust = ct * rps * rps * d.powi(4) * i.rho;
    let vel2sum = vel * vel.abs() + 2.0 * thrust / (i.rho * area);
    let induced_velocity = if vel2sum > 0.0 { 0.5 * (-vel + vel2sum.sqrt()) } else { 0.5 * (-vel - (-vel2sum).sqrt()) };
    // P-factor: the thrust line moves with the inflow angle.
    let mut acting_shift = [0.0, 0.0];
    if p.p_factor > 0.0001 {
        let tangential = (local.y * local.y + local.z * local.z).sqrt();
        if tangential > 0.0001 {
            let angle = tangential.atan2(vel + induced_velocity);
            let factor = p.sense * p.p_factor * angle / tangential;
            acting_shift = [factor * local.z, factor * local.y];
        }
    }
    let omega = rps * 2.0 * PI;
    let torque = -p.sense * engine_power / omega.max(0.01);
    let h = DVec3::new(p.ixx * omega * p.sense * p.sense_multiplier, 0.0, 0.0);
    let excess_torque = if omega > 0.01 { power_available / omega } else { power_available };
    st.rpm = ((rps + excess_torque / p.ixx / (2.0 * PI) * dt) * 60.0).max(0.0);
    let moment = i.pqr_i.cross(m_t * h) + m_t * DVec3::new(torque, 0.0, 0.0);
    PropOutputs {
        thrust,
        force: m_t * DVec3::new(thrust, 0.0, 0.0),
        moment,
        acting_shift,
        advance_ratio: j,
        thrust_coefficient: ct,
        helical_tip_mach,
        induced_velocity,
        power_required,
        torque,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fdm::ir::KernelTable;

    fn fixed_pitch() -> PropellerParams {
        PropellerParams {
            ixx: 1.67,
            diameter: 75.0 / 12.0,
            num_blades: 2.0,
            gear_ratio: 1.0,
            min_pitch: 22.0,
            max_pitch: 22.0,
            min_rpm: 0.0,
            max_rpm: 0.0,
            constant_speed: false,
            reverse_pitch: 0.0,
            ct_factor: 1.0,
            cp_factor: 1.0,
            sense: 1.0,
            sense_multiplier: 1.0,
            p_factor: 0.0,
            c_thrust: KernelTable::D1 { keys: vec![0.0, 1.0, 2.0], values: vec![0.07, 0.02, -0.06] },
            c_power: KernelTable::D1 { keys: vec![0.0, 1.0, 2.0], values: vec![0.06, 0.02, -0.05] },
            ct_mach: None,
            cp_mach: None,
            roll: 0.0,
        }
    }

    fn air(u: f64) -> PropInputs {
        PropInputs {
            aero_uvw: DVec3::new(u, 0.0, 0.0),
            aero_pqr: DVec3::ZERO,
            pqr_i: DVec3::ZERO,
            rho: 0.0023769,
            sound_speed: 1116.4,
            hub: DVec3::new(5.0, 0.0, 0.5),
            transform: thruster_transform(0.0, 0.0, 0.0),
            advance: 0.0,
            feathered: false,
            reversed: false,
            reverse_coef: 0.0,
        }
    }

    #[test]
    fn rpm_settles_where_the_engine_power_meets_the_propeller_demand() {
        let p = fixed_pitch();
        let mut st = PropState { rpm: 1000.0, pitch: 22.0 };
        let power = 100.0 * 550.0;
        let mut out = propeller(&p, &mut st, &air(150.0), power, 0.05);
        for _ in 0..4000 {
            out = propeller(&p, &mut st, &air(150.0), power, 0.05);
        }
        assert!((out.power_required - power).abs() < 1.0, "{} {}", out.power_required, power);
        assert!(out.thrust > 0.0 && out.force.x == out.thrust);
        // Reaction torque opposes the engine's.
        assert!(out.torque < 0.0);
    }

    #[test]
    fn the_transform_points_the_thrust_along_the_pitched_axis() {
        let t = thruster_transform(0.0, 0.1, 0.0);
        let f = t * DVec3::new(100.0, 0.0, 0.0);
        assert!((f.x - 100.0 * 0.1f64.cos()).abs() < 1e-12 && (f.z + 100.0 * 0.1f64.sin()).abs() < 1e-12);
    }
}
