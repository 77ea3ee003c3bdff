//! Equations of motion as JSBSim's FGPropagate and FGAccelerations define them, written in
//! local-level form: position as geodetic offsets and altitude, Earth-relative velocity in
//! NED axes, the body-to-NED quaternion, and body-axis inertial rates. The integrators are
//! JSBSim's defaults (rectangular Euler for attitude and rates, Adams–Bashforth 3 for position,
//! Adams–Bashforth 2 for velocity), in JSBSim's step order. Integrating in NED rather than
//! ECI changes the discretisation only at order dt²·Ω (about 1e-10 rad per frame).

use crate::fdm::earth;
use crate::fdm::lane::Lane;
use crate::fdm::props::b;

/// Body-to-NED quaternion → NED-to-body direction cosine matrix (rows: body axes).
#[inline]
pub fn dcm_n2b(q: [f32; 4]) -> [[f32; 3]; 3] {
    let [q0, q1, q2, q3] = q;
    [
        [q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3, 2.0 * (q1 * q2 + q0 * q3), 2.0 * (q1 * q3 - q0 * q2)],
        [2.0 * (q1 * q2 - q0 * q3), q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3, 2.0 * (q2 * q3 + q0 * q1)],
        [2.0 * (q1 * q3 + q0 * q2), 2.0 * (q2 * q3 - q0 * q1), q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3],
    ]
}

/// Quaternion of Euler angles (ψ, θ, φ; rad), aerospace ZYX order.
pub fn quat_from_euler(phi: f32, theta: f32, psi: f32) -> [f32; 4] {
    let (sp, cp) = (0.5 * phi).sin_cos();
    let (st, ct) = (0.5 * theta).sin_cos();
    let (ss, cs) = (0.5 * psi).sin_cos();
    [cp * ct * cs + sp * st * ss, sp * ct * cs - cp * st * ss, cp * st * cs + sp * ct * ss, cp * ct * ss - sp * st * cs]
}

/// Euler angles (φ, θ, ψ) of a DCM; ψ in [0, 2π) as JSBSim reports it.
pub fn euler(c: &[[f32; 3]; 3]) -> [f32; 3] {
    let phi = c[1][2].atan2(c[2][2]);
    let theta = (-c[0][2]).clamp(-1.0, 1.0).asin();
    let mut psi = c[0][1].atan2(c[0][0]);
    if psi < 0.0 {
        psi += std::f32::consts::TAU;
    }
    [phi, theta, psi]
}

#[inline]
pub fn mul(c: &[[f32; 3]; 3], v: [f32; 3]) -> [f32; 3] {
    [
        c[0][0] * v[0] + c[0][1] * v[1] + c[0][2] * v[2],
        c[1][0] * v[0] + c[1][1] * v[1] + c[1][2] * v[2],
        c[2][0] * v[0] + c[2][1] * v[1] + c[2][2] * v[2],
    ]
}

#[inline]
pub fn mul_t(c: &[[f32; 3]; 3], v: [f32; 3]) -> [f32; 3] {
    [
        c[0][0] * v[0] + c[1][0] * v[1] + c[2][0] * v[2],
        c[0][1] * v[0] + c[1][1] * v[1] + c[2][1] * v[2],
        c[0][2] * v[0] + c[1][2] * v[1] + c[2][2] * v[2],
    ]
}

#[inline]
pub fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

/// Geodetic latitude sine and cosine of a lane.
#[inline]
fn lat_sc(l: &Lane) -> (f32, f32) {
    (l.g(b::LAT0) + l.g(b::DLAT)).sin_cos()
}

fn quat(l: &Lane) -> [f32; 4] {
    [l.g(b::Q0), l.g(b::Q1), l.g(b::Q2), l.g(b::Q3)]
}

/// Transport rate ρ (rate of the NED frame relative to the Earth) in NED axes.
#[inline]
fn transport_rate(vn: f32, ve: f32, sin_lat: f32, cos_lat: f32, h: f32) -> [f32; 3] {
    let (m, n) = earth::radii(sin_lat);
    let tan_lat = sin_lat / cos_lat;
    [ve / (n + h), -vn / (m + h), -ve * tan_lat / (n + h)]
}

/// Geodetic position rates (dlat/dt, dlon/dt, dh/dt).
#[inline]
fn position_rates(l: &Lane, sin_lat: f32, cos_lat: f32) -> [f32; 3] {
    let h = l.g(b::H_SL_FT);
    let (m, n) = earth::radii(sin_lat);
    [l.g(b::VN) / (m + h), l.g(b::VE) / ((n + h) * cos_lat), -l.g(b::VD)]
}

/// Sets the integrator histories to the current derivatives (JSBSim does this after an
/// initial condition or trim).
pub fn init_histories(l: &mut Lane) {
    let (s, c) = lat_sc(l);
    let r = position_rates(l, s, c);
    for (k, v) in [(b::LAT_DOT1, r[0]), (b::LON_DOT1, r[1]), (b::H_DOT1, r[2]), (b::LAT_DOT2, r[0]), (b::LON_DOT2, r[1]), (b::H_DOT2, r[2])]
    {
        l.s(k, v);
    }
    l.s(b::VN_DOT1, l.g(b::VN_DOT));
    l.s(b::VE_DOT1, l.g(b::VE_DOT));
    l.s(b::VD_DOT1, l.g(b::VD_DOT));
}

/// FGPropagate's integration step over `dt` seconds.
pub fn propagate(l: &mut Lane, dt: f32) {
    let (sin_lat, cos_lat) = lat_sc(l);
    let h = l.g(b::H_SL_FT);
    let (vn, ve, vd) = (l.g(b::VN), l.g(b::VE), l.g(b::VD));
    let q = quat(l);
    let c = dcm_n2b(q);
    // Attitude: body rate relative to NED = inertial rate − (Ω + ρ) in body axes.
    let om = earth::omega_ned(sin_lat, cos_lat);
    let rho = transport_rate(vn, ve, sin_lat, cos_lat, h);
    let wn = mul(&c, [om[0] + rho[0], om[1] + rho[1], om[2] + rho[2]]);
    let (p, qq, r) = (l.g(b::PI) - wn[0], l.g(b::QI) - wn[1], l.g(b::RI) - wn[2]);
    let qd = [
        -0.5 * (q[1] * p + q[2] * qq + q[3] * r),
        0.5 * (q[0] * p + q[2] * r - q[3] * qq),
        0.5 * (q[0] * qq + q[3] * p - q[1] * r),
        0.5 * (q[0] * r + q[1] * qq - q[2] * p),
    ];
    let mut qn = [q[0] + dt * qd[0], q[1] + dt * qd[1], q[2] + dt * qd[2], q[3] + dt * qd[3]];
    let norm = (qn[0] * qn[0] + qn[1] * qn[1] + qn[2] * qn[2] + qn[3] * qn[3]).sqrt();
    for v in qn.iter_mut() {
        *v /= norm;
    }
    for (s, v) in [b::Q0, b::Q1, b::Q2, b::Q3].into_iter().zip(qn) {
        l.s(s, v);
    }
    // Inertial body rates: rectangular Euler.
    l.s(b::PI, l.g(b::PI) + dt * l.g(b::PIDOT));
    l.s(b::QI, l.g(b::QI) + dt * l.g(b::QIDOT));
    l.s(b::RI, l.g(b::RI) + dt * l.g(b::RIDOT));
    // Position: Adams–Bashforth 3 on the current velocity.
    let f0 = position_rates(l, sin_lat, cos_lat);
    let f1 = [l.g(b::LAT_DOT1), l.g(b::LON_DOT1), l.g(b::H_DOT1)];
    let f2 = [l.g(b::LAT_DOT2), l.g(b::LON_DOT2), l.g(b::H_DOT2)];
    let k = dt / 12.0;
    let step = |i: usize| k * (23.0 * f0[i] - 16.0 * f1[i] + 5.0 * f2[i]);
    l.s(b::DLAT, l.g(b::DLAT) + step(0));
    l.s(b::DLON, l.g(b::DLON) + step(1));
    l.s(b::H_SL_FT, l.g(b::H_SL_FT) + step(2));
    l.s(b::LAT_DOT2, f1[0]);
    l.s(b::LON_DOT2, f1[1]);
    l.s(b::H_DOT2, f1[2]);
    l.s(b::LAT_DOT1, f0[0]);
    l.s(b::LON_DOT1, f0[1]);
    l.s(b::H_DOT1, f0[2]);
    // Velocity: Adams–Bashforth 2.
    let a0 = [l.g(b::VN_DOT), l.g(b::VE_DOT), l.g(b::VD_DOT)];
    let a1 = [l.g(b::VN_DOT1), l.g(b::VE_DOT1), l.g(b::VD_DOT1)];
    l.s(b::VN, vn + dt * (1.5 * a0[0] - 0.5 * a1[0]));
    l.s(b::VE, ve + dt * (1.5 * a0[1] - 0.5 * a1[1]));
    l.s(b::VD, vd + dt * (1.5 * a0[2] - 0.5 * a1[2]));
    l.s(b::VN_DOT1, a0[0]);
    l.s(b::VE_DOT1, a0[1]);
    l.s(b::VD_DOT1, a0[2]);
    l.s(b::SIM_TIME, l.g(b::SIM_TIME) + dt);
    l.s(b::FRAME, l.g(b::FRAME) + 1.0);
}

/// Quantities FGPropagate derives from the state after integrating: body velocities and
/// rates, Euler angles, position properties. (Air-relative velocities and rates, Euler
/// rates and the ground track are FGAuxiliary's, computed later in the frame.)
pub fn derived(l: &mut Lane) {
    let (sin_lat, cos_lat) = lat_sc(l);
    let h = l.g(b::H_SL_FT);
    let c = dcm_n2b(quat(l));
    let vned = [l.g(b::VN), l.g(b::VE), l.g(b::VD)];
    let uvw = mul(&c, vned);
    for (s, v) in [(b::U, uvw[0]), (b::V, uvw[1]), (b::W, uvw[2])] {
        l.s(s, v);
    }
    let om_b = mul(&c, earth::omega_ned(sin_lat, cos_lat));
    let pqr = [l.g(b::PI) - om_b[0], l.g(b::QI) - om_b[1], l.g(b::RI) - om_b[2]];
    for (s, v) in [(b::P, pqr[0]), (b::Q, pqr[1]), (b::R, pqr[2])] {
        l.s(s, v);
    }
    let [phi, theta, psi] = euler(&c);
    l.s(b::PHI_RAD, phi);
    l.s(b::THETA_RAD, theta);
    l.s(b::PSI_RAD, psi);
    l.s(b::PHI_DEG, phi.to_degrees());
    l.s(b::THETA_DEG, theta.to_degrees());
    l.s(b::PSI_DEG, psi.to_degrees());
    l.s(b::ROLL_RAD, phi);
    l.s(b::PITCH_RAD, theta);
    l.s(b::HEADING_RAD, psi);
    // Position.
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
    l.s(b::SEA_LEVEL_RADIUS, rsl);
    l.s(b::H_SL_M, h * 0.3048);
    l.s(b::GEOD_ALT_FT, h);
    let agl = h - l.g(b::TERRAIN_FT);
    l.s(b::H_AGL_FT, agl);
    l.s(b::H_AGL_KM, agl * 0.000_304_8);
    l.s(b::H_DOT, -vned[2]);
}

/// FGAccelerations: sums the forces and moments and writes the derivatives the next
/// Propagate integrates, plus the body-relative accelerations JSBSim reports.
pub fn accelerations(l: &mut Lane) {
    let f = [
        l.g(b::FBX_AERO) + l.g(b::FBX_PROP) + l.g(b::FBX_EXT) + l.g(b::FBX_GEAR),
        l.g(b::FBY_AERO) + l.g(b::FBY_PROP) + l.g(b::FBY_EXT) + l.g(b::FBY_GEAR),
        l.g(b::FBZ_AERO) + l.g(b::FBZ_PROP) + l.g(b::FBZ_EXT) + l.g(b::FBZ_GEAR),
    ];
    let m = [
        l.g(b::L_AERO) + l.g(b::L_PROP) + l.g(b::L_EXT) + l.g(b::L_GEAR),
        l.g(b::M_AERO) + l.g(b::M_PROP) + l.g(b::M_EXT) + l.g(b::M_GEAR),
        l.g(b::N_AERO) + l.g(b::N_PROP) + l.g(b::N_EXT) + l.g(b::N_GEAR),
    ];
    l.s(b::FBX_TOTAL, f[0]);
    l.s(b::FBY_TOTAL, f[1]);
    l.s(b::FBZ_TOTAL, f[2]);
    l.s(b::L_TOTAL, m[0]);
    l.s(b::M_TOTAL, m[1]);
    l.s(b::N_TOTAL, m[2]);
    let mass = l.g(b::MASS);
    let acc = [f[0] / mass, f[1] / mass, f[2] / mass];
    l.s(b::BODY_AX, acc[0]);
    l.s(b::BODY_AY, acc[1]);
    l.s(b::BODY_AZ, acc[2]);
    // Rotation: J ω̇ = M − ω × (J ω).
    let j = [[l.g(b::IXX), l.g(b::IXY), l.g(b::IXZ)], [l.g(b::IXY), l.g(b::IYY), l.g(b::IYZ)], [l.g(b::IXZ), l.g(b::IYZ), l.g(b::IZZ)]];
    let wi = [l.g(b::PI), l.g(b::QI), l.g(b::RI)];
    let h = mul(&j, wi);
    let gyro = cross(wi, h);
    let rhs = [m[0] - gyro[0], m[1] - gyro[1], m[2] - gyro[2]];
    let jinv = [
        [l.g(b::JINV_XX), l.g(b::JINV_XY), l.g(b::JINV_XZ)],
        [l.g(b::JINV_XY), l.g(b::JINV_YY), l.g(b::JINV_YZ)],
        [l.g(b::JINV_XZ), l.g(b::JINV_YZ), l.g(b::JINV_ZZ)],
    ];
    let wdot = mul(&jinv, rhs);
    l.s(b::PIDOT, wdot[0]);
    l.s(b::QIDOT, wdot[1]);
    l.s(b::RIDOT, wdot[2]);
    // Translation in NED.
    let (sin_lat, cos_lat) = lat_sc(l);
    let hgt = l.g(b::H_SL_FT);
    let c = dcm_n2b(quat(l));
    let (g, gmag) = earth::gravity_ned(sin_lat, cos_lat, hgt);
    l.s(b::GRAVITY, gmag);
    let v = [l.g(b::VN), l.g(b::VE), l.g(b::VD)];
    let om = earth::omega_ned(sin_lat, cos_lat);
    let rho = transport_rate(v[0], v[1], sin_lat, cos_lat, hgt);
    let fn_ = mul_t(&c, acc);
    let cor = cross([2.0 * om[0] + rho[0], 2.0 * om[1] + rho[1], 2.0 * om[2] + rho[2]], v);
    l.s(b::VN_DOT, fn_[0] + g[0] - cor[0]);
    l.s(b::VE_DOT, fn_[1] + g[1] - cor[1]);
    l.s(b::VD_DOT, fn_[2] + g[2] - cor[2]);
    // Body-relative accelerations, as JSBSim reports them.
    let gb = mul(&c, g);
    let om_b = mul(&c, om);
    let pqr = [l.g(b::P), l.g(b::Q), l.g(b::R)];
    let uvw = [l.g(b::U), l.g(b::V), l.g(b::W)];
    let cb = cross([pqr[0] + 2.0 * om_b[0], pqr[1] + 2.0 * om_b[1], pqr[2] + 2.0 * om_b[2]], uvw);
    l.s(b::UDOT, acc[0] + gb[0] - cb[0]);
    l.s(b::VDOT, acc[1] + gb[1] - cb[1]);
    l.s(b::WDOT, acc[2] + gb[2] - cb[2]);
    let wc = cross(wi, om_b);
    l.s(b::PDOT, wdot[0] - wc[0]);
    l.s(b::QDOT, wdot[1] - wc[1]);
    l.s(b::RDOT, wdot[2] - wc[2]);
}
