// eom.wgsl: equations of motion (FGPropagate, FGAccelerations), twin of src/fdm/eom.rs.
// A DCM is three rows (Dcm.r0..r2), as Rust's glam `Mat3` built from its rows (`dcm_n2b`).

struct Dcm {
    r0: vec3<f32>,
    r1: vec3<f32>,
    r2: vec3<f32>,
}

fn dcm_n2b(q: vec4<f32>) -> Dcm {
    let q0 = q.x;
    let q1 = q.y;
    let q2 = q.z;
    let q3 = q.w;
    return Dcm(
        vec3<f32>(q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3, 2.0 * (q1 * q2 + q0 * q3), 2.0 * (q1 * q3 - q0 * q2)),
        vec3<f32>(2.0 * (q1 * q2 - q0 * q3), q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3, 2.0 * (q2 * q3 + q0 * q1)),
        vec3<f32>(2.0 * (q1 * q3 + q0 * q2), 2.0 * (q2 * q3 - q0 * q1), q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3),
    );
}

fn euler(c: Dcm) -> vec3<f32> {
    let phi = atan2(c.r1.z, c.r2.z);
    let theta = asin_(clamp(-c.r0.z, -1.0, 1.0));
    var psi = atan2(c.r0.y, c.r0.x);
    if psi < 0.0 {
        psi += 6.2831855;
    }
    return vec3<f32>(phi, theta, psi);
}

fn mulv(c: Dcm, v: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(
        c.r0.x * v.x + c.r0.y * v.y + c.r0.z * v.z,
        c.r1.x * v.x + c.r1.y * v.y + c.r1.z * v.z,
        c.r2.x * v.x + c.r2.y * v.y + c.r2.z * v.z,
    );
}

fn mul_t(c: Dcm, v: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(
        c.r0.x * v.x + c.r1.x * v.y + c.r2.x * v.z,
        c.r0.y * v.x + c.r1.y * v.y + c.r2.y * v.z,
        c.r0.z * v.x + c.r1.z * v.y + c.r2.z * v.z,
    );
}

fn crossv(a: vec3<f32>, b: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}

// The latitude's (sin, cos) and the body DCM of the frame's final position and attitude,
// computed once by `derived` (after `propagate`, the only writer of either) and read by the
// phases after it (auxiliary, external forces, accelerations) instead of recomputed.
var<private> frame_sc: vec2<f32>;
var<private> frame_dcm: Dcm;

fn lat_sc() -> vec2<f32> {
    let lat = g(B_LAT0) + g(B_DLAT);
    return vec2<f32>(sin(lat), cos(lat));
}

fn quat() -> vec4<f32> {
    return vec4<f32>(g(B_Q0), g(B_Q1), g(B_Q2), g(B_Q3));
}

fn transport_rate(vn: f32, ve: f32, sin_lat: f32, cos_lat: f32, h: f32) -> vec3<f32> {
    let mn = radii(sin_lat);
    let tan_lat = sin_lat / cos_lat;
    return vec3<f32>(ve / (mn.y + h), -vn / (mn.x + h), -ve * tan_lat / (mn.y + h));
}

fn position_rates(sin_lat: f32, cos_lat: f32) -> vec3<f32> {
    let h = g(B_H_SL_FT);
    let mn = radii(sin_lat);
    return vec3<f32>(g(B_VN) / (mn.x + h), g(B_VE) / ((mn.y + h) * cos_lat), -g(B_VD));
}

fn propagate(dt: f32) {
    let sc = lat_sc();
    let sin_lat = sc.x;
    let cos_lat = sc.y;
    let h = g(B_H_SL_FT);
    let vn = g(B_VN);
    let ve = g(B_VE);
    let vd = g(B_VD);
    let q = quat();
    let c = dcm_n2b(q);
    let om = omega_ned(sin_lat, cos_lat);
    let rho = transport_rate(vn, ve, sin_lat, cos_lat, h);
    let wn = mulv(c, vec3<f32>(om.x + rho.x, om.y + rho.y, om.z + rho.z));
    let p = g(B_PI) - wn.x;
    let qq = g(B_QI) - wn.y;
    let r = g(B_RI) - wn.z;
    let qd = vec4<f32>(
        -0.5 * (q.y * p + q.z * qq + q.w * r),
        0.5 * (q.x * p + q.z * r - q.w * qq),
        0.5 * (q.x * qq + q.w * p - q.y * r),
        0.5 * (q.x * r + q.y * qq - q.z * p),
    );
    var qn = vec4<f32>(q.x + dt * qd.x, q.y + dt * qd.y, q.z + dt * qd.z, q.w + dt * qd.w);
    let norm = sqrt(qn.x * qn.x + qn.y * qn.y + qn.z * qn.z + qn.w * qn.w);
    qn = qn / norm;
    put(B_Q0, qn.x);
    put(B_Q1, qn.y);
    put(B_Q2, qn.z);
    put(B_Q3, qn.w);
    put(B_PI, g(B_PI) + dt * g(B_PIDOT));
    put(B_QI, g(B_QI) + dt * g(B_QIDOT));
    put(B_RI, g(B_RI) + dt * g(B_RIDOT));
    let f0 = position_rates(sin_lat, cos_lat);
    let f1 = g3(B_LAT_DOT1, B_LON_DOT1, B_H_DOT1);
    let f2 = g3(B_LAT_DOT2, B_LON_DOT2, B_H_DOT2);
    let k = dt / 12.0;
    let ab3 = k * (23.0 * f0 - 16.0 * f1 + 5.0 * f2);
    put(B_DLAT, g(B_DLAT) + ab3.x);
    put(B_DLON, g(B_DLON) + ab3.y);
    put(B_H_SL_FT, g(B_H_SL_FT) + ab3.z);
    put(B_LAT_DOT2, f1.x);
    put(B_LON_DOT2, f1.y);
    put(B_H_DOT2, f1.z);
    put(B_LAT_DOT1, f0.x);
    put(B_LON_DOT1, f0.y);
    put(B_H_DOT1, f0.z);
    let a0 = g3(B_VN_DOT, B_VE_DOT, B_VD_DOT);
    let a1 = g3(B_VN_DOT1, B_VE_DOT1, B_VD_DOT1);
    put(B_VN, vn + dt * (1.5 * a0.x - 0.5 * a1.x));
    put(B_VE, ve + dt * (1.5 * a0.y - 0.5 * a1.y));
    put(B_VD, vd + dt * (1.5 * a0.z - 0.5 * a1.z));
    put(B_VN_DOT1, a0.x);
    put(B_VE_DOT1, a0.y);
    put(B_VD_DOT1, a0.z);
    put(B_SIM_TIME, g(B_SIM_TIME) + dt);
    put(B_FRAME, g(B_FRAME) + 1.0);
}

fn derived() {
    frame_sc = lat_sc();
    frame_dcm = dcm_n2b(quat());
    let sc = frame_sc;
    let sin_lat = sc.x;
    let cos_lat = sc.y;
    let h = g(B_H_SL_FT);
    let c = frame_dcm;
    let vned = g3(B_VN, B_VE, B_VD);
    let uvw = mulv(c, vned);
    put(B_U, uvw.x);
    put(B_V, uvw.y);
    put(B_W, uvw.z);
    let om_b = mulv(c, omega_ned(sin_lat, cos_lat));
    put(B_P, g(B_PI) - om_b.x);
    put(B_Q, g(B_QI) - om_b.y);
    put(B_R, g(B_RI) - om_b.z);
    let e = euler(c);
    put(B_PHI_RAD, e.x);
    put(B_THETA_RAD, e.y);
    put(B_PSI_RAD, e.z);
    put(B_PHI_DEG, to_deg(e.x));
    put(B_THETA_DEG, to_deg(e.y));
    put(B_PSI_DEG, to_deg(e.z));
    put(B_ROLL_RAD, e.x);
    put(B_PITCH_RAD, e.y);
    put(B_HEADING_RAD, e.z);
    let lat = g(B_LAT0) + g(B_DLAT);
    let lon = g(B_LON0) + g(B_DLON);
    let gc = geocentric(sin_lat, cos_lat, h);
    let rsl = geocentric_sc(sin_lat, cos_lat, 0.0).x;
    put(B_LAT_GEOD_RAD, lat);
    put(B_LAT_GEOD_DEG, to_deg(lat));
    put(B_LAT_GC_RAD, gc.y);
    put(B_LAT_GC_DEG, to_deg(gc.y));
    put(B_LON_RAD, lon);
    put(B_LON_DEG, to_deg(lon));
    put(B_RADIUS_FT, gc.x);
    let vrp_off = mul_t(c, structural_to_body(g3(B_VRP_X_IN, B_VRP_Y_IN, B_VRP_Z_IN), g3(B_CG_X, B_CG_Y, B_CG_Z)));
    put(B_VRP_LAT_GC_DEG, to_deg(gc.y + vrp_off.x / gc.x));
    put(B_VRP_LON_DEG, to_deg(lon + vrp_off.y / (gc.x * cos(gc.y))));
    put(B_SEA_LEVEL_RADIUS, rsl);
    put(B_H_SL_M, h * 0.3048);
    put(B_GEOD_ALT_FT, h);
    let agl = h - g(B_TERRAIN_FT);
    put(B_H_AGL_FT, agl);
    put(B_H_AGL_KM, agl * 0.0003048);
    put(B_H_DOT, -vned.z);
    eci_velocities(sin_lat, cos_lat, lon, h, vned);
}

fn accelerations() {
    let f = vec3<f32>(
        g(B_FBX_AERO) + g(B_FBX_PROP) + g(B_FBX_EXT) + g(B_FBX_GEAR) + g(B_FBX_BUOY),
        g(B_FBY_AERO) + g(B_FBY_PROP) + g(B_FBY_EXT) + g(B_FBY_GEAR) + g(B_FBY_BUOY),
        g(B_FBZ_AERO) + g(B_FBZ_PROP) + g(B_FBZ_EXT) + g(B_FBZ_GEAR) + g(B_FBZ_BUOY),
    );
    let m = vec3<f32>(
        g(B_L_AERO) + g(B_L_PROP) + g(B_L_EXT) + g(B_L_GEAR) + g(B_L_BUOY),
        g(B_M_AERO) + g(B_M_PROP) + g(B_M_EXT) + g(B_M_GEAR) + g(B_M_BUOY),
        g(B_N_AERO) + g(B_N_PROP) + g(B_N_EXT) + g(B_N_GEAR) + g(B_N_BUOY),
    );
    put(B_FBX_TOTAL, f.x);
    put(B_FBY_TOTAL, f.y);
    put(B_FBZ_TOTAL, f.z);
    put(B_L_TOTAL, m.x);
    put(B_M_TOTAL, m.y);
    put(B_N_TOTAL, m.z);
    let mass = g(B_MASS);
    let acc = vec3<f32>(f.x / mass, f.y / mass, f.z / mass);
    put(B_BODY_AX, acc.x);
    put(B_BODY_AY, acc.y);
    put(B_BODY_AZ, acc.z);
    let j = Dcm(g3(B_IXX, B_IXY, B_IXZ), g3(B_IXY, B_IYY, B_IYZ), g3(B_IXZ, B_IYZ, B_IZZ));
    let wi = g3(B_PI, B_QI, B_RI);
    let hh = mulv(j, wi);
    let gyro = crossv(wi, hh);
    let rhs = m - gyro;
    let jinv = Dcm(g3(B_JINV_XX, B_JINV_XY, B_JINV_XZ), g3(B_JINV_XY, B_JINV_YY, B_JINV_YZ), g3(B_JINV_XZ, B_JINV_YZ, B_JINV_ZZ));
    let wdot = mulv(jinv, rhs);
    put(B_PIDOT, wdot.x);
    put(B_QIDOT, wdot.y);
    put(B_RIDOT, wdot.z);
    let sc = frame_sc;
    let sin_lat = sc.x;
    let cos_lat = sc.y;
    let hgt = g(B_H_SL_FT);
    let c = frame_dcm;
    let gr = gravity_ned(sin_lat, cos_lat, hgt);
    put(B_GRAVITY, gr.mag);
    let v = g3(B_VN, B_VE, B_VD);
    let om = omega_ned(sin_lat, cos_lat);
    let rho = transport_rate(v.x, v.y, sin_lat, cos_lat, hgt);
    let fn_ = mul_t(c, acc);
    let cor = crossv(vec3<f32>(2.0 * om.x + rho.x, 2.0 * om.y + rho.y, 2.0 * om.z + rho.z), v);
    put(B_VN_DOT, fn_.x + gr.g.x - cor.x);
    put(B_VE_DOT, fn_.y + gr.g.y - cor.y);
    put(B_VD_DOT, fn_.z + gr.g.z - cor.z);
    let gb = mulv(c, gr.g);
    let om_b = mulv(c, om);
    let pqr = g3(B_P, B_Q, B_R);
    let uvw = g3(B_U, B_V, B_W);
    let cb = crossv(vec3<f32>(pqr.x + 2.0 * om_b.x, pqr.y + 2.0 * om_b.y, pqr.z + 2.0 * om_b.z), uvw);
    put(B_UDOT, acc.x + gb.x - cb.x);
    put(B_VDOT, acc.y + gb.y - cb.y);
    put(B_WDOT, acc.z + gb.z - cb.z);
    let wc = crossv(wi, om_b);
    put(B_PDOT, wdot.x - wc.x);
    put(B_QDOT, wdot.y - wc.y);
    put(B_RDOT, wdot.z - wc.z);
}
