//! Copying a JSBSim state (property values, as `scripts/jsbsim_oracle.py frames` records
//! them) into an instance, so one frame of ftma can be compared with one frame of JSBSim
//! from the same full state.
//!
//! Every public slot whose property JSBSim also reports is copied (component outputs,
//! engine spools, tank contents, auxiliary values); the equations-of-motion state is rebuilt
//! from position, NED velocity, attitude and inertial rates; integrator histories come from
//! the two previous frames; component memories (last inputs of PIDs and filters) take the
//! current values of their inputs and outputs.

use crate::fdm::cpu::Batch;
use crate::fdm::eom::{dcm_n2b, quat_from_euler, to_quat};
use crate::fdm::ir::{Lag, LeadLag, Op, Washout};
use crate::fdm::props::b;
use crate::fdm::{earth, eom};
use glam::Vec3;
use std::collections::HashMap;

/// One recorded JSBSim frame: property name → value.
pub type Frame = HashMap<String, f64>;

fn need(f: &Frame, name: &str) -> Result<f32, String> {
    f.get(name).map(|v| *v as f32).ok_or_else(|| format!("the JSBSim frame lacks '{name}'"))
}

/// NED velocity derivative of a recorded frame, from JSBSim's body-relative accelerations:
/// v̇_n = C_b2n (v̇_b + ω_nb × v_b).
fn ned_accel(f: &Frame) -> Result<Vec3, String> {
    let need3 = |names: [&str; 3]| -> Result<Vec3, String> { Ok(Vec3::new(need(f, names[0])?, need(f, names[1])?, need(f, names[2])?)) };
    let q = quat_from_euler(need(f, "attitude/phi-rad")?, need(f, "attitude/theta-rad")?, need(f, "attitude/psi-rad")?);
    let c = dcm_n2b(to_quat(q));
    let lat = need(f, "position/lat-geod-rad")?;
    let (sl, cl) = lat.sin_cos();
    let h = need(f, "position/h-sl-ft")?;
    let vn = need3(["velocities/v-north-fps", "velocities/v-east-fps", "velocities/v-down-fps"])?;
    let (m, n) = earth::radii(sl);
    let om = earth::omega_ned(sl, cl);
    let rho = Vec3::new(vn.y / (n + h), -vn.x / (m + h), -vn.y * (sl / cl) / (n + h));
    let wi = need3(["velocities/pi-rad_sec", "velocities/qi-rad_sec", "velocities/ri-rad_sec"])?;
    let w_nb = wi - c * (om + rho);
    let vbd = need3(["accelerations/udot-ft_sec2", "accelerations/vdot-ft_sec2", "accelerations/wdot-ft_sec2"])?;
    Ok(c.transpose() * (vbd + w_nb.cross(c * vn)))
}

fn position_rates(f: &Frame) -> Result<Vec3, String> {
    let lat = need(f, "position/lat-geod-rad")?;
    let (sl, cl) = lat.sin_cos();
    let h = need(f, "position/h-sl-ft")?;
    let (m, n) = earth::radii(sl);
    Ok(Vec3::new(
        need(f, "velocities/v-north-fps")? / (m + h),
        need(f, "velocities/v-east-fps")? / ((n + h) * cl),
        -need(f, "velocities/v-down-fps")?,
    ))
}

/// Sets instance `inst` to JSBSim's state after frame `now`; `prev` and `prev2` are the two
/// frames before it (for the integrator histories).
pub fn copy_state(batch: &mut Batch, inst: usize, now: &Frame, prev: &Frame, prev2: &Frame) -> Result<(), String> {
    let model = batch.model.clone();
    for (s, info) in model.slots.iter().enumerate() {
        if !info.public || info.constant {
            continue;
        }
        if let Some(v) = now.get(&info.name) {
            batch.set(s as u32, inst, *v as f32);
        }
    }
    let lat = need(now, "position/lat-geod-rad")?;
    batch.set(b::LAT0, inst, lat);
    batch.set(b::LON0, inst, need(now, "position/long-gc-rad")?);
    batch.set(b::DLAT, inst, 0.0);
    batch.set(b::DLON, inst, 0.0);
    let q = quat_from_euler(need(now, "attitude/phi-rad")?, need(now, "attitude/theta-rad")?, need(now, "attitude/psi-rad")?);
    for (s, v) in [b::Q0, b::Q1, b::Q2, b::Q3].into_iter().zip(q) {
        batch.set(s, inst, v);
    }
    let mass = need(now, "inertia/mass-slugs")?;
    for (s, name) in [(b::BODY_AX, "forces/fbx-total-lbs"), (b::BODY_AY, "forces/fby-total-lbs"), (b::BODY_AZ, "forces/fbz-total-lbs")] {
        batch.set(s, inst, need(now, name)? / mass);
    }
    let a0 = ned_accel(now)?;
    let a1 = ned_accel(prev)?;
    for (k, (s0, s1)) in [(b::VN_DOT, b::VN_DOT1), (b::VE_DOT, b::VE_DOT1), (b::VD_DOT, b::VD_DOT1)].into_iter().enumerate() {
        batch.set(s0, inst, a0[k]);
        batch.set(s1, inst, a1[k]);
    }
    let r1 = position_rates(prev)?;
    let r2 = position_rates(prev2)?;
    for (k, (s1, s2)) in [(b::LAT_DOT1, b::LAT_DOT2), (b::LON_DOT1, b::LON_DOT2), (b::H_DOT1, b::H_DOT2)].into_iter().enumerate() {
        batch.set(s1, inst, r1[k]);
        batch.set(s2, inst, r2[k]);
    }
    for e in &model.engines {
        batch.set(e.slots.running, inst, 1.0);
        batch.set(e.slots.spooled, inst, 1.0);
        // A mid-flight turboprop is past its trim phase, running on fuel (JSBSim does not
        // expose the phase).
        if let crate::fdm::ir::EngineKind::Turboprop(t) = &e.kind {
            batch.set(t.s.phase, inst, crate::fdm::turboprop::RUN as f32);
            batch.set(t.s.cutoff, inst, 0.0);
        }
        // A piston's lagged throttle pressure is not exposed: it is the manifold pressure
        // (map-pa) less the supercharger's boost at this rpm (exact below the rated pressure).
        if let (crate::fdm::ir::EngineKind::Piston(p), Some(pr)) = (&e.kind, &e.thruster.propeller) {
            let map = batch.get(p.s.map_pa, inst) as f64;
            let factor = p.p.boost.as_ref().map_or(1.0, |bo| {
                let k = (batch.get(p.s.boost_speed, inst) as usize).min(bo.speeds - 1);
                let rpm = batch.get(pr.s.rpm, inst) as f64 * pr.p.gear_ratio;
                (bo.mul[k] - 1.0) / bo.rated_rpm[k] * rpm + 1.0
            });
            batch.set(p.s.tmap, inst, (map / factor) as f32);
        }
        let pps_name = &model.slots[e.slots.fuel_flow_pps as usize].name;
        if let Some(pps) = now.get(pps_name) {
            batch.set(e.slots.fuel_flow_pph, inst, (*pps * 3600.0) as f32);
        }
    }
    // Component memories: last inputs and outputs are the current ones.
    for op in model.all_ops() {
        let g = |batch: &Batch, s| batch.get(s, inst);
        match op {
            Op::Pid(p) => {
                let v = g(batch, p.x);
                batch.set(p.x1, inst, v);
                batch.set(p.x2, inst, v);
            }
            Op::Lag(Lag { out, x, x1, y1, started, .. })
            | Op::LeadLag(LeadLag { out, x, x1, y1, started, .. })
            | Op::Washout(Washout { out, x, x1, y1, started, .. }) => {
                let (xv, yv) = (g(batch, *x), g(batch, *out));
                batch.set(*x1, inst, xv);
                batch.set(*y1, inst, yv);
                batch.set(*started, inst, 1.0);
            }
            Op::SecondOrder(p) => {
                let (xv, yv) = (g(batch, p.x), g(batch, p.out));
                for (s, v) in [(p.x1, xv), (p.x2, xv), (p.y1, yv), (p.y2, yv), (p.started, 1.0)] {
                    batch.set(s, inst, v);
                }
            }
            Op::Actuator(p) => {
                let (xv, yv) = (g(batch, p.x), g(batch, p.out));
                for (s, v) in [(p.lag_x1, xv), (p.lag_y1, yv), (p.last, yv), (p.hyst, yv), (p.started, 1.0)] {
                    batch.set(s, inst, v);
                }
            }
            _ => {}
        }
    }
    // Rebuild the derived kinematics from the copied state.
    let w = batch.w;
    let (c, i) = (inst / w, inst % w);
    let mut lane = crate::fdm::lane::Lane { x: &mut batch.chunks[c].x, w, i };
    eom::derived(&mut lane);
    Ok(())
}

/// Relative error of an acceleration vector: |a − b| / max(|b|, floor).
pub fn relative_error(a: [f64; 3], b: [f64; 3], floor: f64) -> f64 {
    let d = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
    let nb = (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]).sqrt();
    d / nb.max(floor)
}
