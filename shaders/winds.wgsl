// winds.wgsl: FGWinds' turbulence (turb-type 3, the Dryden model in JSBSim's forward-Euler
// form) for one lane, twin of src/fdm/winds.rs: the severity table, scale lengths and
// intensities by altitude band, four counter-based normal draws per frame, the gusts along
// axes turned by last frame's wind azimuth.

const WINDS_MILSPEC: f32 = 3.0;
const WINDS_STREAM: u32 = 0x74757262u;
const POE_ALTITUDES = array<f32, 12>(500.0, 1750.0, 3750.0, 7500.0, 15000.0, 25000.0, 35000.0, 45000.0, 55000.0, 65000.0, 75000.0, 80000.0);
const POE_SIGMA = array<f32, 84>(
    3.2, 2.2, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    4.2, 3.6, 3.3, 1.6, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    6.6, 6.9, 7.4, 6.7, 4.6, 2.7, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0,
    8.6, 9.6, 10.6, 10.1, 8.0, 6.6, 5.0, 4.2, 2.7, 0.0, 0.0, 0.0,
    11.8, 13.0, 16.0, 15.1, 11.6, 9.7, 8.1, 8.2, 7.9, 4.9, 3.2, 2.1,
    15.6, 17.6, 23.0, 23.6, 22.1, 20.0, 16.0, 15.1, 12.1, 7.9, 6.2, 5.1,
    18.7, 21.5, 28.4, 30.2, 30.7, 31.0, 25.2, 23.1, 17.5, 10.7, 8.4, 7.2,
);

fn poe_sigma(row: u32, h: f32) -> f32 {
    let base = (clamp(row, 1u, 7u) - 1u) * 12u;
    var alts = POE_ALTITUDES;
    var sig = POE_SIGMA;
    if h <= alts[0] {
        return sig[base];
    }
    for (var k = 1u; k < 12u; k++) {
        if h <= alts[k] {
            return sig[base + k - 1u] + (h - alts[k - 1u]) / (alts[k] - alts[k - 1u]) * (sig[base + k] - sig[base + k - 1u]);
        }
    }
    return sig[base + 11u];
}

// (L_u, L_w, σ_u, σ_w) at altitude h for a severity row and the 20 ft wind.
fn turb_scales(h: f32, severity: u32, w20: f32) -> vec4<f32> {
    if h <= 1000.0 {
        let k = 0.177 + 0.000823 * h;
        let sw = 0.1 * w20;
        return vec4<f32>(h / pow(k, 1.2), h, sw / pow(k, 0.4), sw);
    }
    if h <= 2000.0 {
        let x = (h - 1000.0) / 1000.0;
        let l = 1000.0 + 750.0 * x;
        let s = 0.1 * w20 + x * (poe_sigma(severity, h) - 0.1 * w20);
        return vec4<f32>(l, l, s, s);
    }
    let s = poe_sigma(severity, h);
    return vec4<f32>(1750.0, 1750.0, s, s);
}

fn turb_zero() {
    put(B_TURB_N, 0.0);
    put(B_TURB_E, 0.0);
    put(B_TURB_D, 0.0);
    put(B_P_TURB, 0.0);
    put(B_Q_TURB, 0.0);
    put(B_R_TURB, 0.0);
}

fn winds(dt: f32) {
    let severity = g(B_TURB_SEVERITY);
    // Off (the usual case) before any of the frame's work.
    if g(B_TURB_TYPE) != WINDS_MILSPEC || severity == 0.0 {
        turb_zero();
        return;
    }
    let c = frame_dcm;
    let wind = g3(B_WIND_N, B_WIND_E, B_WIND_D) + g3(B_GUST_N, B_GUST_E, B_GUST_D);
    let v = length(g3(B_U, B_V, B_W) - mulv(c, wind));
    if v == 0.0 {
        turb_zero();
        return;
    }
    let h = max(g(B_H_SL_FT), 10.0);
    var span = 30.0;
    if g(B_BW) > 0.0 {
        span = g(B_BW);
    }
    let sc = turb_scales(h, u32(severity), g(B_TURB_W20));
    let lu = sc.x;
    let lw = sc.y;
    let su = sc.z;
    let sw = sc.w;
    let sp = 1.9 * sw / sqrt(lw * span);
    let lp = sqrt(lw * span) / 2.6;
    let pi = 3.14159265358979;
    let tu = lu / v;
    let tw = lw / v;
    let tp = lp / v;
    let tq = 4.0 * span / (pi * v);
    let tr = 3.0 * span / (pi * v);
    let cn = lane_counters();
    let t = dt;
    let xv0 = g(B_XI_V);
    let xw0 = g(B_XI_W);
    let xu = (1.0 - t / tu) * g(B_XI_U) + su * sqrt(2.0 * t / tu) * rng_gaussian(P.seed, cn.x, cn.y, WINDS_STREAM);
    let xv = (1.0 - 2.0 * t / tu) * xv0 + su * sqrt(4.0 * t / tu) * rng_gaussian(P.seed, cn.x, cn.y, WINDS_STREAM + 1u);
    let xw = (1.0 - 2.0 * t / tw) * xw0 + sw * sqrt(4.0 * t / tw) * rng_gaussian(P.seed, cn.x, cn.y, WINDS_STREAM + 2u);
    let xp = (1.0 - t / tp) * g(B_XI_P) + sp * sqrt(2.0 * t / tp) * rng_gaussian(P.seed, cn.x, cn.y, WINDS_STREAM + 3u);
    let xq = (1.0 - t / tq) * g(B_XI_Q) + pi / (4.0 * span) * (xw - xw0);
    let xr = (1.0 - t / tr) * g(B_XI_R) + pi / (3.0 * span) * (xv - xv0);
    put(B_XI_U, xu);
    put(B_XI_V, xv);
    put(B_XI_W, xw);
    put(B_XI_P, xp);
    put(B_XI_Q, xq);
    put(B_XI_R, xr);
    let sn = sin(g(B_PSIW));
    let cs = cos(g(B_PSIW));
    put(B_TURB_N, cs * xu + sn * xv);
    put(B_TURB_E, -sn * xu + cs * xv);
    put(B_TURB_D, xw);
    let rot = mulv(c, vec3<f32>(cs * xp + sn * xq, -sn * xp + cs * xq, xr));
    put(B_P_TURB, rot.x);
    put(B_Q_TURB, rot.y);
    put(B_R_TURB, rot.z);
}

// FGWinds' 1 - cosine gust, twin of src/fdm/cosine_gust.rs.
fn cosine_gust_profile(t1: f32, t2: f32, t3: f32, t: f32) -> f32 {
    if t >= 0.0 && t <= t1 {
        return (1.0 - cos(3.14159265 * t / t1)) / 2.0;
    }
    if t > t1 && t <= t1 + t2 {
        return 1.0;
    }
    if t > t1 + t2 && t <= t1 + t2 + t3 {
        return (1.0 - cos(3.14159265 * (1.0 - (t - (t1 + t2)) / t3))) / 2.0;
    }
    return 0.0;
}

fn cosine_gust(dt: f32) {
    if dt == 0.0 || g(B_COSGUST_START) == 0.0 {
        return;
    }
    let t1 = g(B_COSGUST_STARTUP);
    let t2 = g(B_COSGUST_STEADY);
    let t3 = g(B_COSGUST_END);
    let elapsed = g(B_COSGUST_ELAPSED);
    let factor = cosine_gust_profile(t1, t2, t3, elapsed);
    var dir = g3(B_COSGUST_DIR_N, B_COSGUST_DIR_E, B_COSGUST_DIR_D);
    if length(dir) == 0.0 {
        var v = g3(B_COSGUST_X, B_COSGUST_Y, B_COSGUST_Z);
        if length(v) > 0.0 {
            v = v / length(v);
        }
        let frame = i32(g(B_COSGUST_FRAME));
        dir = vec3<f32>(0.0);
        if frame == 1 {
            dir = mul_t(frame_dcm, v);
        } else if frame == 2 {
            dir = mul_t(frame_dcm, wind_to_body(alpha_beta(g(B_ALPHA_RAD), g(B_BETA_RAD)), v));
        } else if frame == 3 {
            dir = v;
        }
        put(B_COSGUST_DIR_N, dir.x);
        put(B_COSGUST_DIR_E, dir.y);
        put(B_COSGUST_DIR_D, dir.z);
    }
    let gust = factor * dir * g(B_COSGUST_MAG);
    let e2 = elapsed + dt;
    if e2 > t1 + t2 + t3 {
        put(B_COSGUST_START, 0.0);
        put(B_COSGUST_ELAPSED, 0.0);
        put(B_COSGUST_DIR_N, 0.0);
        put(B_COSGUST_DIR_E, 0.0);
        put(B_COSGUST_DIR_D, 0.0);
        put(B_COSGUST_N, 0.0);
        put(B_COSGUST_E, 0.0);
        put(B_COSGUST_D, 0.0);
    } else {
        put(B_COSGUST_ELAPSED, e2);
        put(B_COSGUST_N, gust.x);
        put(B_COSGUST_E, gust.y);
        put(B_COSGUST_D, gust.z);
    }
}
