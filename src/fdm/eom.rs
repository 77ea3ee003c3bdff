//! Equations of motion as JSBSim's FGPropagate and FGAccelerations define them, written in
//! local-level form: position as geodetic offsets and altitude, Earth-relative velocity in
//! NED axes, the body-to-NED quaternion, and body-axis inertial rates. The integrators are
//! JSBSim's defaults (rectangular Euler for attitude and rates, Adams–Bashforth 3 for position,
//! Adams–Bashforth 2 for velocity), in JSBSim's step order. Integrating in NED rather than
//! ECI changes the discretisation only at order dt²·Ω (about 1e-10 rad per frame). The
//! algebra is glam's f32 `Vec3`, `Mat3` and `Quat` (the attitude is a `Quat`, the DCM a
//! `Mat3`), as the WGSL twin's is `vec3`/`vec4` and its `Dcm`.

use crate::fdm::earth;
use crate::fdm::lane::Lane;
use crate::fdm::outputs::Outputs;
use crate::fdm::props::b;
use glam::{Mat3, Quat, Vec3};

/// Body-to-NED (unit) quaternion → NED-to-body direction cosine matrix: `c * v_ned` is
/// `v_ned` in body axes, `c.transpose() * v_body` the reverse. Built from its rows (the body
/// axes in NED), as WGSL's `Dcm(r0, r1, r2)`.
#[inline]
pub fn dcm_n2b(q: Quat) -> Mat3 {
    let (q0, q1, q2, q3) = (q.w, q.x, q.y, q.z);
    Mat3::from_rows(
        Vec3::new(q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3, 2.0 * (q1 * q2 + q0 * q3), 2.0 * (q1 * q3 - q0 * q2)),
        Vec3::new(2.0 * (q1 * q2 - q0 * q3), q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3, 2.0 * (q2 * q3 + q0 * q1)),
        Vec3::new(2.0 * (q1 * q3 + q0 * q2), 2.0 * (q2 * q3 - q0 * q1), q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3),
    )
}

/// Quaternion of Euler angles (ψ, θ, φ; rad), aerospace ZYX order, in slot order
/// `[Q0, Q1, Q2, Q3]` (scalar first); [`to_quat`] makes it a glam `Quat`.
pub fn quat_from_euler(phi: f32, theta: f32, psi: f32) -> [f32; 4] {
    let (sp, cp) = (0.5 * phi).sin_cos();
    let (st, ct) = (0.5 * theta).sin_cos();
    let (ss, cs) = (0.5 * psi).sin_cos();
    [cp * ct * cs + sp * st * ss, sp * ct * cs - cp * st * ss, cp * st * cs + sp * ct * ss, cp * ct * ss - sp * st * cs]
}

/// A quaternion in slot order `[Q0, Q1, Q2, Q3]` (scalar first) as a glam `Quat`.
#[inline]
pub fn to_quat(q: [f32; 4]) -> Quat {
    Quat::from_xyzw(q[1], q[2], q[3], q[0])
}

/// Euler angles (φ, θ, ψ) of a DCM; ψ in [0, 2π) as JSBSim reports it.
pub fn euler(c: &Mat3) -> Vec3 {
    let (r0, r1, r2) = (c.row(0), c.row(1), c.row(2));
    let phi = r1.z.atan2(r2.z);
    let theta = (-r0.z).clamp(-1.0, 1.0).asin();
    let mut psi = r0.y.atan2(r0.x);
    if psi < 0.0 {
        psi += std::f32::consts::TAU;
    }
    Vec3::new(phi, theta, psi)
}

/// Geodetic latitude sine and cosine of a lane.
#[inline]
fn lat_sc(l: &Lane) -> (f32, f32) {
    (l.g(b::LAT0) + l.g(b::DLAT)).sin_cos()
}

/// The body-to-NED quaternion of a lane.
#[inline]
pub fn quat(l: &Lane) -> Quat {
    Quat::from_xyzw(l.g(b::Q1), l.g(b::Q2), l.g(b::Q3), l.g(b::Q0))
}

/// Transport rate ρ (rate of the NED frame relative to the Earth) in NED axes.
#[inline]
fn transport_rate(vn: f32, ve: f32, sin_lat: f32, cos_lat: f32, h: f32) -> Vec3 {
    let (m, n) = earth::radii(sin_lat);
    let tan_lat = sin_lat / cos_lat;
    Vec3::new(ve / (n + h), -vn / (m + h), -ve * tan_lat / (n + h))
}

/// Geodetic position rates (dlat/dt, dlon/dt, dh/dt).
#[inline]
fn position_rates(l: &Lane, sin_lat: f32, cos_lat: f32) -> Vec3 {
    let h = l.g(b::H_SL_FT);
    let (m, n) = earth::radii(sin_lat);
    Vec3::new(l.g(b::VN) / (m + h), l.g(b::VE) / ((n + h) * cos_lat), -l.g(b::VD))
}

/// Writes the body-to-NED quaternion of a lane.
#[inline]
fn set_quat(l: &mut Lane, q: Quat) {
    for (s, v) in [(b::Q0, q.w), (b::Q1, q.x), (b::Q2, q.y), (b::Q3, q.z)] {
        l.s(s, v);
    }
}

/// Sets the integrator histories to the current derivatives (JSBSim does this after an
/// initial condition or trim).
pub fn init_histories(l: &mut Lane) {
    let (s, c) = lat_sc(l);
    let r = position_rates(l, s, c);
    l.set_v3([b::LAT_DOT1, b::LON_DOT1, b::H_DOT1], r);
    l.set_v3([b::LAT_DOT2, b::LON_DOT2, b::H_DOT2], r);
    l.set_v3([b::VN_DOT1, b::VE_DOT1, b::VD_DOT1], l.v3([b::VN_DOT, b::VE_DOT, b::VD_DOT]));
}

/// FGPropagate's integration step over `dt` seconds.
pub fn propagate(l: &mut Lane, dt: f32) {
    let (sin_lat, cos_lat) = lat_sc(l);
    let h = l.g(b::H_SL_FT);
    let v = l.v3([b::VN, b::VE, b::VD]);
    let q = quat(l);
    let c = dcm_n2b(q);
    // Attitude: body rate relative to NED = inertial rate − (Ω + ρ) in body axes, and
    // q̇ = ½ q ⊗ (ω, 0); rectangular Euler, then renormalised.
    let om = earth::omega_ned(sin_lat, cos_lat);
    let rho = transport_rate(v.x, v.y, sin_lat, cos_lat, h);
    let w = l.v3([b::PI, b::QI, b::RI]) - c * (om + rho);
    let qd = q * Quat::from_xyzw(w.x, w.y, w.z, 0.0) * 0.5;
    set_quat(l, (q + qd * dt).normalize());
    // Inertial body rates: rectangular Euler.
    l.set_v3([b::PI, b::QI, b::RI], l.v3([b::PI, b::QI, b::RI]) + dt * l.v3([b::PIDOT, b::QIDOT, b::RIDOT]));
    // Position: Adams–Bashforth 3 on the current velocity.
    let f0 = position_rates(l, sin_lat, cos_lat);
    let f1 = l.v3([b::LAT_DOT1, b::LON_DOT1, b::H_DOT1]);
    let f2 = l.v3([b::LAT_DOT2, b::LON_DOT2, b::H_DOT2]);
    let ab3 = dt / 12.0 * (23.0 * f0 - 16.0 * f1 + 5.0 * f2);
    l.set_v3([b::DLAT, b::DLON, b::H_SL_FT], l.v3([b::DLAT, b::DLON, b::H_SL_FT]) + ab3);
    l.set_v3([b::LAT_DOT2, b::LON_DOT2, b::H_DOT2], f1);
    l.set_v3([b::LAT_DOT1, b::LON_DOT1, b::H_DOT1], f0);
    // Velocity: Adams–Bashforth 2.
    let a0 = l.v3([b::VN_DOT, b::VE_DOT, b::VD_DOT]);
    let a1 = l.v3([b::VN_DOT1, b::VE_DOT1, b::VD_DOT1]);
    l.set_v3([b::VN, b::VE, b::VD], v + dt * (1.5 * a0 - 0.5 * a1));
    l.set_v3([b::VN_DOT1, b::VE_DOT1, b::VD_DOT1], a0);
    l.s(b::SIM_TIME, l.g(b::SIM_TIME) + dt);
    l.s(b::FRAME, l.g(b::FRAME) + 1.0);
}

/// Quantities FGPropagate derives from the state after integrating: body velocities and
/// rates, Euler angles, position properties, the ECI velocity. (Air-relative velocities and rates, Euler
/// rates and the ground track are FGAuxiliary's, computed later in the frame.)
pub fn derived(l: &mut Lane) {
    derived_with(l, Outputs::ALL);
}

/// [`derived`], with only the groups of output-only built-ins in `o`
/// ([`crate::fdm::outputs`]).
pub fn derived_with(l: &mut Lane, o: Outputs) {
    let (sin_lat, cos_lat) = lat_sc(l);
    let h = l.g(b::H_SL_FT);
    let c = dcm_n2b(quat(l));
    let vned = l.v3([b::VN, b::VE, b::VD]);
    l.set_v3([b::U, b::V, b::W], c * vned);
    let om_b = c * earth::omega_ned(sin_lat, cos_lat);
    l.set_v3([b::P, b::Q, b::R], l.v3([b::PI, b::QI, b::RI]) - om_b);
    let e = euler(&c);
    l.set_v3([b::PHI_RAD, b::THETA_RAD, b::PSI_RAD], e);
    l.set_v3([b::PHI_DEG, b::THETA_DEG, b::PSI_DEG], Vec3::new(e.x.to_degrees(), e.y.to_degrees(), e.z.to_degrees()));
    l.set_v3([b::ROLL_RAD, b::PITCH_RAD, b::HEADING_RAD], e);
    let agl = h - l.g(b::TERRAIN_FT);
    l.s(b::H_AGL_FT, agl);
    l.s(b::H_DOT, -vned.z);
    if o.position {
        position(l, sin_lat, cos_lat, h, &c, agl);
    }
    if o.eci {
        crate::fdm::eci::velocities(l);
    }
}

/// The position properties of [`crate::fdm::outputs::POSITION`].
fn position(l: &mut Lane, sin_lat: f32, cos_lat: f32, h: f32, c: &Mat3, agl: f32) {
    let lat = l.g(b::LAT0) + l.g(b::DLAT);
    let lon = l.g(b::LON0) + l.g(b::DLON);
    let (radius, lat_gc) = earth::geocentric(sin_lat, cos_lat, h);
    let (rsl, _, _) = earth::geocentric_sc(sin_lat, cos_lat, 0.0);
    l.s(b::LAT_GEOD_RAD, lat);
    l.s(b::LAT_GEOD_DEG, lat.to_degrees());
    l.s(b::LAT_GC_RAD, lat_gc);
    l.s(b::LAT_GC_DEG, lat_gc.to_degrees());
    l.s(b::LON_RAD, lon);
    l.s(b::LON_DEG, lon.to_degrees());
    l.s(b::RADIUS_FT, radius);
    // The visual reference point: its offset from last frame's CG, turned to NED, moves the
    // geocentric latitude by north / r and the longitude by east / (r cos φc).
    let off = c.transpose()
        * crate::fdm::mass::structural_to_body(l.v3([b::VRP_X_IN, b::VRP_Y_IN, b::VRP_Z_IN]), l.v3([b::CG_X, b::CG_Y, b::CG_Z]));
    l.s(b::VRP_LAT_GC_DEG, (lat_gc + off.x / radius).to_degrees());
    l.s(b::VRP_LON_DEG, (lon + off.y / (radius * lat_gc.cos())).to_degrees());
    l.s(b::SEA_LEVEL_RADIUS, rsl);
    l.s(b::H_SL_M, h * 0.3048);
    l.s(b::GEOD_ALT_FT, h);
    l.s(b::H_AGL_KM, agl * 0.000_304_8);
}

/// FGAccelerations: sums the forces and moments and writes the derivatives the next
/// Propagate integrates, plus the body-relative accelerations JSBSim reports.
pub fn accelerations(l: &mut Lane) {
    let f = l.v3([b::FBX_AERO, b::FBY_AERO, b::FBZ_AERO])
        + l.v3([b::FBX_PROP, b::FBY_PROP, b::FBZ_PROP])
        + l.v3([b::FBX_EXT, b::FBY_EXT, b::FBZ_EXT])
        + l.v3([b::FBX_GEAR, b::FBY_GEAR, b::FBZ_GEAR])
        + l.v3([b::FBX_BUOY, b::FBY_BUOY, b::FBZ_BUOY]);
    let m = l.v3([b::L_AERO, b::M_AERO, b::N_AERO])
        + l.v3([b::L_PROP, b::M_PROP, b::N_PROP])
        + l.v3([b::L_EXT, b::M_EXT, b::N_EXT])
        + l.v3([b::L_GEAR, b::M_GEAR, b::N_GEAR])
        + l.v3([b::L_BUOY, b::M_BUOY, b::N_BUOY]);
    l.set_v3([b::FBX_TOTAL, b::FBY_TOTAL, b::FBZ_TOTAL], f);
    l.set_v3([b::L_TOTAL, b::M_TOTAL, b::N_TOTAL], m);
    let acc = f / l.g(b::MASS);
    l.set_v3([b::BODY_AX, b::BODY_AY, b::BODY_AZ], acc);
    // Rotation: J ω̇ = M − ω × (J ω), with the (symmetric) inertia and its inverse.
    let j = Mat3::from_cols(l.v3([b::IXX, b::IXY, b::IXZ]), l.v3([b::IXY, b::IYY, b::IYZ]), l.v3([b::IXZ, b::IYZ, b::IZZ]));
    let jinv = Mat3::from_cols(
        l.v3([b::JINV_XX, b::JINV_XY, b::JINV_XZ]),
        l.v3([b::JINV_XY, b::JINV_YY, b::JINV_YZ]),
        l.v3([b::JINV_XZ, b::JINV_YZ, b::JINV_ZZ]),
    );
    let wi = l.v3([b::PI, b::QI, b::RI]);
    let wdot = jinv * (m - wi.cross(j * wi));
    l.set_v3([b::PIDOT, b::QIDOT, b::RIDOT], wdot);
    // Translation in NED: specific force, gravity (with the centrifugal term) and Coriolis.
    let (sin_lat, cos_lat) = lat_sc(l);
    let hgt = l.g(b::H_SL_FT);
    let c = dcm_n2b(quat(l));
    let (g, gmag) = earth::gravity_ned(sin_lat, cos_lat, hgt);
    l.s(b::GRAVITY, gmag);
    let v = l.v3([b::VN, b::VE, b::VD]);
    let om = earth::omega_ned(sin_lat, cos_lat);
    let rho = transport_rate(v.x, v.y, sin_lat, cos_lat, hgt);
    l.set_v3([b::VN_DOT, b::VE_DOT, b::VD_DOT], c.transpose() * acc + g - (2.0 * om + rho).cross(v));
    // Body-relative accelerations, as JSBSim reports them.
    let om_b = c * om;
    let pqr = l.v3([b::P, b::Q, b::R]);
    let uvw = l.v3([b::U, b::V, b::W]);
    l.set_v3([b::UDOT, b::VDOT, b::WDOT], acc + c * g - (pqr + 2.0 * om_b).cross(uvw));
    l.set_v3([b::PDOT, b::QDOT, b::RDOT], wdot - wi.cross(om_b));
}
