//! FGWinds' turbulence for one lane, as JSBSim 1.3.3 runs it (after Atmosphere, before the
//! FCS): `atmosphere/turb-type` 3, the MIL-F-8785C / MIL-HDBK-1797 Dryden model in its
//! forward-Euler form (first-order u, v, w and p, q and r from the w and v gusts), with the
//! severity's probability-of-exceedance table above 2,000 ft, the 20 ft wind below 1,000 ft
//! and a blend between. Any other type (0 none, 1 standard; 2 Culp and 4 Tustin are not
//! modelled) gives no turbulence, as 0 and 1 do in JSBSim. The gusts are expressed along
//! axes turned by the wind azimuth `atmosphere/psiw-rad` of the last frame, as JSBSim's are.
//! The four normal draws per frame are counter-based (seed, instance, frame, stream), the
//! same on every executor; JSBSim's own generator differs, so flights match JSBSim's in
//! statistics, not sample by sample. Twin of shaders/winds.wgsl (f32).

use crate::fdm::eom::{dcm_n2b, quat};
use crate::fdm::lane::Lane;
use crate::fdm::props::b;
use crate::rng;
use glam::Vec3;

/// `atmosphere/turb-type` of the Dryden model ftma flies (JSBSim's ttMilspec).
pub const MILSPEC: f32 = 3.0;
/// The first of the four counter streams of the turbulence draws ("turb").
pub const STREAM: u32 = 0x7475_7262;

/// JSBSim's probability-of-exceedance table: σ (ft/s) of severity rows 1..7 at these
/// altitudes (ft), interpolated linearly in altitude and clamped at the ends.
pub const POE_ALTITUDES: [f32; 12] =
    [500.0, 1750.0, 3750.0, 7500.0, 15000.0, 25000.0, 35000.0, 45000.0, 55000.0, 65000.0, 75000.0, 80000.0];
pub const POE_SIGMA: [[f32; 12]; 7] = [
    [3.2, 2.2, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [4.2, 3.6, 3.3, 1.6, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [6.6, 6.9, 7.4, 6.7, 4.6, 2.7, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0],
    [8.6, 9.6, 10.6, 10.1, 8.0, 6.6, 5.0, 4.2, 2.7, 0.0, 0.0, 0.0],
    [11.8, 13.0, 16.0, 15.1, 11.6, 9.7, 8.1, 8.2, 7.9, 4.9, 3.2, 2.1],
    [15.6, 17.6, 23.0, 23.6, 22.1, 20.0, 16.0, 15.1, 12.1, 7.9, 6.2, 5.1],
    [18.7, 21.5, 28.4, 30.2, 30.7, 31.0, 25.2, 23.1, 17.5, 10.7, 8.4, 7.2],
];

/// σ (ft/s) of severity `row` (1..7) at altitude `h` (ft) from the table.
pub fn poe_sigma(row: usize, h: f32) -> f32 {
    let t = &POE_SIGMA[row.clamp(1, 7) - 1];
    let a = &POE_ALTITUDES;
    if h <= a[0] {
        return t[0];
    }
    for k in 1..a.len() {
        if h <= a[k] {
            return t[k - 1] + (h - a[k - 1]) / (a[k] - a[k - 1]) * (t[k] - t[k - 1]);
        }
    }
    t[a.len() - 1]
}

/// Scale lengths L_u, L_w (ft) and intensities σ_u, σ_w (ft/s) at altitude `h` (ft) for a
/// severity row and a 20 ft wind `w20` (ft/s).
pub fn scales(h: f32, severity: usize, w20: f32) -> (f32, f32, f32, f32) {
    if h <= 1000.0 {
        let k = 0.177 + 0.000823 * h;
        let sw = 0.1 * w20;
        (h / k.powf(1.2), h, sw / k.powf(0.4), sw)
    } else if h <= 2000.0 {
        let x = (h - 1000.0) / 1000.0;
        let l = 1000.0 + 750.0 * x;
        let s = 0.1 * w20 + x * (poe_sigma(severity, h) - 0.1 * w20);
        (l, l, s, s)
    } else {
        let s = poe_sigma(severity, h);
        (1750.0, 1750.0, s, s)
    }
}

fn zero(l: &mut Lane) {
    l.set_v3([b::TURB_N, b::TURB_E, b::TURB_D], Vec3::ZERO);
    l.set_v3([b::P_TURB, b::Q_TURB, b::R_TURB], Vec3::ZERO);
}

/// Runs the turbulence for one lane with time step `dt` (s) and the batch's `seed`.
pub fn winds(l: &mut Lane, dt: f32, seed: u32) {
    let severity = l.g(b::TURB_SEVERITY);
    // Off (the usual case) before any of the frame's work.
    if l.g(b::TURB_TYPE) != MILSPEC || severity == 0.0 {
        zero(l);
        return;
    }
    let c = dcm_n2b(quat(l));
    let wind = l.v3([b::WIND_N, b::WIND_E, b::WIND_D]) + l.v3([b::GUST_N, b::GUST_E, b::GUST_D]);
    let v = (l.v3([b::U, b::V, b::W]) - c * wind).length();
    if v == 0.0 {
        zero(l);
        return;
    }
    let h = l.g(b::H_SL_FT).max(10.0);
    let span = if l.g(b::BW) > 0.0 { l.g(b::BW) } else { 30.0 };
    let (lu, lw, su, sw) = scales(h, severity as usize, l.g(b::TURB_W20));
    let sp = 1.9 * sw / (lw * span).sqrt();
    let lp = (lw * span).sqrt() / 2.6;
    let pi = std::f32::consts::PI;
    let (tu, tw, tp, tq, tr) = (lu / v, lw / v, lp / v, 4.0 * span / (pi * v), 3.0 * span / (pi * v));
    let (inst, frame) = (l.g(b::INSTANCE) as u32, l.g(b::FRAME) as u32);
    let nu = |k: u32| rng::gaussian(seed, inst, frame, STREAM.wrapping_add(k));
    let t = dt;
    let (xv0, xw0) = (l.g(b::XI_V), l.g(b::XI_W));
    let xu = (1.0 - t / tu) * l.g(b::XI_U) + su * (2.0 * t / tu).sqrt() * nu(0);
    let xv = (1.0 - 2.0 * t / tu) * xv0 + su * (4.0 * t / tu).sqrt() * nu(1);
    let xw = (1.0 - 2.0 * t / tw) * xw0 + sw * (4.0 * t / tw).sqrt() * nu(2);
    let xp = (1.0 - t / tp) * l.g(b::XI_P) + sp * (2.0 * t / tp).sqrt() * nu(3);
    let xq = (1.0 - t / tq) * l.g(b::XI_Q) + pi / (4.0 * span) * (xw - xw0);
    let xr = (1.0 - t / tr) * l.g(b::XI_R) + pi / (3.0 * span) * (xv - xv0);
    for (s, x) in [(b::XI_U, xu), (b::XI_V, xv), (b::XI_W, xw), (b::XI_P, xp), (b::XI_Q, xq), (b::XI_R, xr)] {
        l.s(s, x);
    }
    let (sn, cs) = l.g(b::PSIW).sin_cos();
    l.set_v3([b::TURB_N, b::TURB_E, b::TURB_D], Vec3::new(cs * xu + sn * xv, -sn * xu + cs * xv, xw));
    l.set_v3([b::P_TURB, b::Q_TURB, b::R_TURB], c * Vec3::new(cs * xp + sn * xq, -sn * xp + cs * xq, xr));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_interpolates_in_altitude_and_clamps() {
        // JSBSim at 8,000 ft: rows 3 / 4 / 6 give 6.56 / 9.96 / 23.50 ft/s.
        for (row, want) in [(3, 6.56), (4, 9.96), (6, 23.5)] {
            assert!((poe_sigma(row, 8000.0) - want).abs() < 1e-4, "{row}: {}", poe_sigma(row, 8000.0));
        }
        assert_eq!(poe_sigma(7, 85000.0), 7.2);
        assert_eq!(poe_sigma(4, 100.0), 8.6);
    }

    #[test]
    fn scales_are_continuous_at_the_band_edges() {
        for h in [1000.0f32, 2000.0] {
            let (a, b) = (scales(h - 0.01, 4, 50.0), scales(h + 0.01, 4, 50.0));
            assert!(
                (a.0 - b.0).abs() < 0.1 && (a.1 - b.1).abs() < 0.1 && (a.2 - b.2).abs() < 0.01 && (a.3 - b.3).abs() < 0.01,
                "{h}: {a:?} {b:?}"
            );
        }
    }
}
