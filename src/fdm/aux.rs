//! FGAuxiliary: airspeeds, angles of attack and sideslip and their rates, dynamic
//! pressures, Mach numbers, calibrated and equivalent airspeed, pilot accelerations and the
//! reference-length ratios the aerodynamics use. α̇ and β̇ use the body accelerations of the
//! previous frame, and the pilot accelerations last frame's body acceleration, as in JSBSim.
//! The vector terms (height over span, pilot accelerations) are glam `Vec3`/`Mat3` algebra.

use crate::fdm::atmosphere::{G0, GAMMA, P_SL, R_AIR, T_SL};
use crate::fdm::eom::{dcm_n2b, quat};
use crate::fdm::ir::Metrics;
use crate::fdm::lane::Lane;
use crate::fdm::mass::structural_to_body;
use crate::fdm::outputs::Outputs;
use crate::fdm::props::b;

/// Knots per ft/s.
pub const FPS_TO_KTS: f32 = 1.0 / 1.687_809_8;
/// Standard sea-level density (slug/ft³).
pub const RHO_SL_STD: f32 = P_SL / (R_AIR * T_SL);

/// Total pressure behind a pitot at Mach `m` with static pressure `p` (isentropic below
/// Mach 1, Rayleigh pitot formula above).
pub fn pitot_total_pressure(m: f32, p: f32) -> f32 {
    if m < 1.0 {
        p * (1.0 + 0.2 * m * m).powf(3.5)
    } else {
        p * 166.921_58 * m.powi(7) / (7.0 * m * m - 1.0).powf(2.5)
    }
}

/// Mach number whose impact pressure at static pressure `p` is `qc` (inverse of the above).
pub fn mach_from_impact_pressure(qc: f32, p: f32) -> f32 {
    let ratio = qc / p + 1.0;
    let m = (5.0 * (ratio.powf(1.0 / 3.5) - 1.0)).max(0.0).sqrt();
    if m <= 1.0 {
        return m;
    }
    // Rayleigh: iterate M = 0.88128485 sqrt(ratio (1 - 1/(7M²))^2.5).
    let mut m = m;
    for _ in 0..10 {
        m = 0.881_284_85 * (ratio * (1.0 - 1.0 / (7.0 * m * m)).powf(2.5)).sqrt();
    }
    m
}

/// Runs Auxiliary for one lane, with only the groups of output-only built-ins in `o`
/// ([`crate::fdm::outputs`]).
pub fn auxiliary(l: &mut Lane, m: &Metrics, o: Outputs) {
    // Air-relative velocities and rates: the body velocity less the total wind (steady, gust
    // and turbulence, NED) in body axes; the rates less the turbulence's.
    let steady = l.v3([b::WIND_N, b::WIND_E, b::WIND_D]);
    let wind = steady
        + l.v3([b::GUST_N, b::GUST_E, b::GUST_D])
        + l.v3([b::COSGUST_N, b::COSGUST_E, b::COSGUST_D])
        + l.v3([b::TURB_N, b::TURB_E, b::TURB_D]);
    l.set_v3([b::TOTAL_WIND_N, b::TOTAL_WIND_E, b::TOTAL_WIND_D], wind);
    l.s(b::WIND_MAG, steady.length());
    // JSBSim updates the azimuth only while the north component is not zero.
    if steady.x != 0.0 {
        let mut psiw = steady.y.atan2(steady.x);
        if psiw < 0.0 {
            psiw += std::f32::consts::TAU;
        }
        l.s(b::PSIW, psiw);
    }
    let c = dcm_n2b(quat(l));
    let aero = l.v3([b::U, b::V, b::W]) - c * wind;
    let (u, v, w) = (aero.x, aero.y, aero.z);
    let (p, q, r) = (l.g(b::P), l.g(b::Q), l.g(b::R));
    let turb_pqr = l.v3([b::P_TURB, b::Q_TURB, b::R_TURB]);
    for (s, x) in [
        (b::U_AERO, u),
        (b::V_AERO, v),
        (b::W_AERO, w),
        (b::P_AERO, p - turb_pqr.x),
        (b::Q_AERO, q - turb_pqr.y),
        (b::R_AERO, r - turb_pqr.z),
    ] {
        l.s(s, x);
    }
    // Euler angle rates.
    let (sphi, cphi) = l.g(b::PHI_RAD).sin_cos();
    let (st, ct) = l.g(b::THETA_RAD).sin_cos();
    if ct.abs() > 1e-6 {
        l.s(b::PHIDOT, p + (q * sphi + r * cphi) * st / ct);
        l.s(b::PSIDOT, (q * sphi + r * cphi) / ct);
    }
    l.s(b::THETADOT, q * cphi - r * sphi);
    // Ground speed, track and flight-path angle.
    let vned = l.v3([b::VN, b::VE, b::VD]);
    if o.flight_path {
        let vg = (vned.x * vned.x + vned.y * vned.y).sqrt();
        l.s(b::VG, vg);
        l.s(b::NED_VEL_MAG, (vg * vg + vned.z * vned.z).sqrt());
        let gamma = if vg > 0.0 || vned.z != 0.0 { (-vned.z).atan2(vg) } else { 0.0 };
        l.s(b::GAMMA_RAD, gamma);
        l.s(b::GAMMA_DEG, gamma.to_degrees());
    }
    if o.track {
        let mut psi_gt = vned.y.atan2(vned.x);
        if psi_gt < 0.0 {
            psi_gt += std::f32::consts::TAU;
        }
        l.s(b::PSI_GT_RAD, psi_gt);
    }
    let vt = (u * u + v * v + w * w).sqrt();
    let muw = u * u + w * w;
    let (mut alpha, mut beta, mut adot, mut bdot) = (0.0, 0.0, 0.0, 0.0);
    if vt > 0.001 {
        beta = v.atan2(muw.sqrt());
        if muw >= 1.0e-6 {
            alpha = w.atan2(u);
            let (ud, vd, wd) = (l.g(b::UDOT), l.g(b::VDOT), l.g(b::WDOT));
            adot = (u * wd - w * ud) / muw;
            bdot = (vd * muw - v * (u * ud + w * wd)) / (vt * vt * muw.sqrt());
        }
    }
    l.s(b::VT, vt);
    l.s(b::VTRUE_FPS, vt);
    l.s(b::VTRUE_KTS, vt * FPS_TO_KTS);
    l.s(b::ALPHA_RAD, alpha);
    l.s(b::ALPHA_DEG, alpha.to_degrees());
    l.s(b::BETA_RAD, beta);
    l.s(b::BETA_DEG, beta.to_degrees());
    l.s(b::MAG_BETA_RAD, beta.abs());
    l.s(b::MAG_BETA_DEG, beta.abs().to_degrees());
    l.s(b::ALPHADOT_RAD, adot);
    l.s(b::ALPHADOT_DEG, adot.to_degrees());
    l.s(b::BETADOT_RAD, bdot);
    l.s(b::BETADOT_DEG, bdot.to_degrees());
    l.s(b::ALPHA_WING, alpha + m.wing_incidence as f32);
    let rho = l.g(b::RHO);
    let qbar = 0.5 * rho * vt * vt;
    l.s(b::QBAR, qbar);
    l.s(b::QBAR_UW, 0.5 * rho * muw);
    l.s(b::QBAR_UV, 0.5 * rho * (u * u + v * v));
    let sw = l.g(b::SW);
    l.s(b::QBAR_AREA, qbar * sw);
    if vt > 0.0 {
        l.s(b::BI2VEL, l.g(b::BW) / (2.0 * vt));
        l.s(b::CI2VEL, l.g(b::CBARW) / (2.0 * vt));
    }
    let a = l.g(b::A_FPS);
    let mach = vt / a;
    l.s(b::MACH, mach);
    l.s(b::MACH_U, u / a);
    let p = l.g(b::P_PSF);
    let pt = pitot_total_pressure(mach, p);
    if o.airspeeds {
        let qc = pt - p;
        let a_sl = (GAMMA * R_AIR * T_SL).sqrt();
        let vc = if vt > 0.0 { mach_from_impact_pressure(qc, P_SL) * a_sl } else { 0.0 };
        l.s(b::VC_FPS, vc);
        l.s(b::VC_KTS, vc * FPS_TO_KTS);
        let ve = vt * (rho / RHO_SL_STD).sqrt();
        l.s(b::VE_FPS, ve);
        l.s(b::VE_KTS, ve * FPS_TO_KTS);
        let t = l.g(b::T_R);
        let tat = t * (1.0 + 0.2 * mach * mach);
        l.s(b::TAT_R, tat);
        l.s(b::TAT_C, (tat - 491.67) / 1.8);
    }
    l.s(b::PT_PSF, pt);
    let nu = l.g(b::KIN_VISC);
    if nu > 0.0 {
        l.s(b::REYNOLDS, vt * l.g(b::CBARW) / nu);
    }
    // Height over span: the aerodynamic reference point's height above the CG.
    let cg = l.v3([b::CG_X, b::CG_Y, b::CG_Z]);
    let rp = structural_to_body(l.v3([b::ARP_X, b::ARP_Y, b::ARP_Z]), cg);
    let rp_down = (c.transpose() * rp).z;
    let agl = l.g(b::H_AGL_FT);
    let span = l.g(b::BW);
    if span > 0.0 {
        l.s(b::H_B_CG, agl / span);
        l.s(b::H_B_MAC, (agl - rp_down) / span);
    }
    if o.pilot {
        pilot(l, cg);
    }
}

/// Pilot accelerations: last frame's body acceleration plus rotation terms at the eye.
fn pilot(l: &mut Lane, cg: glam::Vec3) {
    let acc = l.v3([b::BODY_AX, b::BODY_AY, b::BODY_AZ]);
    let eye = structural_to_body(l.v3([b::EYE_X, b::EYE_Y, b::EYE_Z]), cg);
    let wi = l.v3([b::PI, b::QI, b::RI]);
    let wd = l.v3([b::PIDOT, b::QIDOT, b::RIDOT]);
    let ap = acc + wd.cross(eye) + wi.cross(wi.cross(eye));
    l.set_v3([b::A_PILOT_X, b::A_PILOT_Y, b::A_PILOT_Z], ap);
    l.set_v3([b::N_PILOT_X, b::N_PILOT_Y, b::N_PILOT_Z], ap / G0);
    l.s(b::NX, acc.x / G0);
    l.s(b::NY, acc.y / G0);
    l.s(b::NZ, -acc.z / G0);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn calibrated_airspeed_at_8000_ft() {
        // JSBSim: M 0.6 at 8,000 ft (P 1572.0786 psf) → Vc 345.746 kt.
        let p = 1572.0786;
        let qc = pitot_total_pressure(0.6, p) - p;
        let a_sl = (GAMMA * R_AIR * T_SL).sqrt();
        let vc = mach_from_impact_pressure(qc, P_SL) * a_sl * FPS_TO_KTS;
        assert!((vc - 345.746).abs() < 0.01, "{vc}");
    }

    #[test]
    fn supersonic_pitot_round_trip() {
        let p = 1000.0;
        for m in [1.2f32, 1.8, 2.5] {
            let qc = pitot_total_pressure(m, p) - p;
            assert!((mach_from_impact_pressure(qc, p) - m).abs() < 1e-4);
        }
    }
}
