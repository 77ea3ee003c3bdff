// aux.wgsl: FGAuxiliary, twin of src/fdm/aux.rs. AUX_WING_INCIDENCE comes from the prelude.

const FPS_TO_KTS: f32 = 1.0 / 1.6878098;

fn pitot_total_pressure(m: f32, p: f32) -> f32 {
    if m < 1.0 {
        return p * pow(1.0 + 0.2 * m * m, 3.5);
    }
    return p * 166.92158 * pow(m, 7.0) / pow(7.0 * m * m - 1.0, 2.5);
}

fn mach_from_impact_pressure(qc: f32, p: f32) -> f32 {
    let ratio = qc / p + 1.0;
    var m = sqrt(max(5.0 * (pow(ratio, 1.0 / 3.5) - 1.0), 0.0));
    if m <= 1.0 {
        return m;
    }
    for (var i = 0; i < 10; i++) {
        m = 0.88128485 * sqrt(ratio * pow(1.0 - 1.0 / (7.0 * m * m), 2.5));
    }
    return m;
}

fn auxiliary() {
    // Air-relative velocities and rates: the body velocity less the total wind (steady, gust
    // and turbulence, NED) in body axes; the rates less the turbulence's.
    let steady = g3(B_WIND_N, B_WIND_E, B_WIND_D);
    let wind = steady + g3(B_GUST_N, B_GUST_E, B_GUST_D) + g3(B_COSGUST_N, B_COSGUST_E, B_COSGUST_D) + g3(B_TURB_N, B_TURB_E, B_TURB_D);
    put(B_TOTAL_WIND_N, wind.x);
    put(B_TOTAL_WIND_E, wind.y);
    put(B_TOTAL_WIND_D, wind.z);
    put(B_WIND_MAG, length(steady));
    // JSBSim updates the azimuth only while the north component is not zero.
    if steady.x != 0.0 {
        var psiw = atan2(steady.y, steady.x);
        if psiw < 0.0 {
            psiw += 6.2831855;
        }
        put(B_PSIW, psiw);
    }
    let aero = g3(B_U, B_V, B_W) - mulv(frame_dcm, wind);
    let u = aero.x;
    let v = aero.y;
    let w = aero.z;
    let p = g(B_P);
    let q = g(B_Q);
    let r = g(B_R);
    put(B_U_AERO, u);
    put(B_V_AERO, v);
    put(B_W_AERO, w);
    put(B_P_AERO, p - g(B_P_TURB));
    put(B_Q_AERO, q - g(B_Q_TURB));
    put(B_R_AERO, r - g(B_R_TURB));
    let sphi = sin(g(B_PHI_RAD));
    let cphi = cos(g(B_PHI_RAD));
    let st = sin(g(B_THETA_RAD));
    let ct = cos(g(B_THETA_RAD));
    if abs(ct) > 1e-6 {
        put(B_PHIDOT, p + (q * sphi + r * cphi) * st / ct);
        put(B_PSIDOT, (q * sphi + r * cphi) / ct);
    }
    put(B_THETADOT, q * cphi - r * sphi);
    let vned = g3(B_VN, B_VE, B_VD);
    let vg = sqrt(vned.x * vned.x + vned.y * vned.y);
    put(B_VG, vg);
    put(B_NED_VEL_MAG, sqrt(vg * vg + vned.z * vned.z));
    var psi_gt = atan2(vned.y, vned.x);
    if psi_gt < 0.0 {
        psi_gt += 6.2831855;
    }
    put(B_PSI_GT_RAD, psi_gt);
    var gamma = 0.0;
    if vg > 0.0 || vned.z != 0.0 {
        gamma = atan2(-vned.z, vg);
    }
    put(B_GAMMA_RAD, gamma);
    put(B_GAMMA_DEG, to_deg(gamma));
    let vt = sqrt(u * u + v * v + w * w);
    let muw = u * u + w * w;
    var alpha = 0.0;
    var beta = 0.0;
    var adot = 0.0;
    var bdot = 0.0;
    if vt > 0.001 {
        beta = atan2(v, sqrt(muw));
        if muw >= 1.0e-6 {
            alpha = atan2(w, u);
            let ud = g(B_UDOT);
            let vd = g(B_VDOT);
            let wd = g(B_WDOT);
            adot = (u * wd - w * ud) / muw;
            bdot = (vd * muw - v * (u * ud + w * wd)) / (vt * vt * sqrt(muw));
        }
    }
    put(B_VT, vt);
    put(B_VTRUE_FPS, vt);
    put(B_VTRUE_KTS, vt * FPS_TO_KTS);
    put(B_ALPHA_RAD, alpha);
    put(B_ALPHA_DEG, to_deg(alpha));
    put(B_BETA_RAD, beta);
    put(B_BETA_DEG, to_deg(beta));
    put(B_MAG_BETA_RAD, abs(beta));
    put(B_MAG_BETA_DEG, to_deg(abs(beta)));
    put(B_ALPHADOT_RAD, adot);
    put(B_ALPHADOT_DEG, to_deg(adot));
    put(B_BETADOT_RAD, bdot);
    put(B_BETADOT_DEG, to_deg(bdot));
    put(B_ALPHA_WING, alpha + AUX_WING_INCIDENCE);
    let rho = g(B_RHO);
    let qbar = 0.5 * rho * vt * vt;
    put(B_QBAR, qbar);
    put(B_QBAR_UW, 0.5 * rho * muw);
    put(B_QBAR_UV, 0.5 * rho * (u * u + v * v));
    let sw = g(B_SW);
    put(B_QBAR_AREA, qbar * sw);
    if vt > 0.0 {
        put(B_BI2VEL, g(B_BW) / (2.0 * vt));
        put(B_CI2VEL, g(B_CBARW) / (2.0 * vt));
    }
    let a = g(B_A_FPS);
    let mach = vt / a;
    put(B_MACH, mach);
    put(B_MACH_U, u / a);
    let ps = g(B_P_PSF);
    let pt = pitot_total_pressure(mach, ps);
    let qc = pt - ps;
    let a_sl = sqrt(ATM_GAMMA * ATM_R_AIR * ATM_T_SL);
    var vc = 0.0;
    if vt > 0.0 {
        vc = mach_from_impact_pressure(qc, ATM_P_SL) * a_sl;
    }
    put(B_VC_FPS, vc);
    put(B_VC_KTS, vc * FPS_TO_KTS);
    let ve = vt * sqrt(rho / AUX_RHO_SL_STD);
    put(B_VE_FPS, ve);
    put(B_VE_KTS, ve * FPS_TO_KTS);
    let t = g(B_T_R);
    let tat = t * (1.0 + 0.2 * mach * mach);
    put(B_TAT_R, tat);
    put(B_TAT_C, (tat - 491.67) / 1.8);
    put(B_PT_PSF, pt);
    let nu = g(B_KIN_VISC);
    if nu > 0.0 {
        put(B_REYNOLDS, vt * g(B_CBARW) / nu);
    }
    let cg = g3(B_CG_X, B_CG_Y, B_CG_Z);
    let rp = structural_to_body(g3(B_ARP_X, B_ARP_Y, B_ARP_Z), cg);
    let c = frame_dcm;
    let rp_down = c.r0.z * rp.x + c.r1.z * rp.y + c.r2.z * rp.z;
    let agl = g(B_H_AGL_FT);
    let span = g(B_BW);
    if span > 0.0 {
        put(B_H_B_CG, agl / span);
        put(B_H_B_MAC, (agl - rp_down) / span);
    }
    let acc = g3(B_BODY_AX, B_BODY_AY, B_BODY_AZ);
    let eye = structural_to_body(g3(B_EYE_X, B_EYE_Y, B_EYE_Z), cg);
    let wi = g3(B_PI, B_QI, B_RI);
    let wd = g3(B_PIDOT, B_QIDOT, B_RIDOT);
    let t1 = crossv(wd, eye);
    let t2 = crossv(wi, crossv(wi, eye));
    let ap = vec3<f32>(acc.x + t1.x + t2.x, acc.y + t1.y + t2.y, acc.z + t1.z + t2.z);
    put(B_A_PILOT_X, ap.x);
    put(B_A_PILOT_Y, ap.y);
    put(B_A_PILOT_Z, ap.z);
    put(B_N_PILOT_X, ap.x / ATM_G0);
    put(B_N_PILOT_Y, ap.y / ATM_G0);
    put(B_N_PILOT_Z, ap.z / ATM_G0);
    put(B_NX, acc.x / ATM_G0);
    put(B_NY, acc.y / ATM_G0);
    put(B_NZ, -acc.z / ATM_G0);
}
