//! FGWinds' 1 − cosine gust for one lane (JSBSim 1.3.3's CosineGust): while
//! `atmosphere/cosine-gust/start` is non-zero the gust ramps up over its startup duration as
//! (1 − cos(π t/T₁))/2, holds for its steady duration and ramps down over its end duration;
//! its velocity is the magnitude times the unit direction `X/Y/Z-velocity-ft_sec`, taken in
//! the body (frame 1), wind (2) or local NED (3, the default) axes of the gust's first frame
//! and kept in NED from then on. When the gust ends, `start` falls back to 0 (JSBSim's
//! Running flag; JSBSim reads these properties back as 0, ftma as set). Nothing moves while
//! the integration is suspended (trim, run_ic). Twin of `cosine_gust` in shaders/winds.wgsl.

use crate::fdm::eom::{dcm_n2b, quat};
use crate::fdm::forces::wind_to_body;
use crate::fdm::lane::Lane;
use crate::fdm::props::b;
use glam::Vec3;

/// The gust's profile factor (0..1) at `t` seconds into a gust of `startup`, `steady` and
/// `end` seconds (FGWinds::CosineGustProfile).
pub fn profile(startup: f32, steady: f32, end: f32, t: f32) -> f32 {
    let pi = std::f32::consts::PI;
    if (0.0..=startup).contains(&t) {
        (1.0 - (pi * t / startup).cos()) / 2.0
    } else if t > startup && t <= startup + steady {
        1.0
    } else if t > startup + steady && t <= startup + steady + end {
        (1.0 - (pi * (1.0 - (t - (startup + steady)) / end)).cos()) / 2.0
    } else {
        0.0
    }
}

/// One frame of the gust with time step `dt` (s).
pub fn cosine_gust(l: &mut Lane, dt: f32) {
    if dt == 0.0 || l.g(b::COSGUST_START) == 0.0 {
        return;
    }
    let (t1, t2, t3) = (l.g(b::COSGUST_STARTUP), l.g(b::COSGUST_STEADY), l.g(b::COSGUST_END));
    let elapsed = l.g(b::COSGUST_ELAPSED);
    let factor = profile(t1, t2, t3, elapsed);
    let mut dir = l.v3([b::COSGUST_DIR_N, b::COSGUST_DIR_E, b::COSGUST_DIR_D]);
    if dir.length() == 0.0 {
        let v = l.v3([b::COSGUST_X, b::COSGUST_Y, b::COSGUST_Z]);
        let v = if v.length() > 0.0 { v / v.length() } else { v };
        let c = dcm_n2b(quat(l));
        dir = match l.g(b::COSGUST_FRAME) as i32 {
            1 => c.transpose() * v,
            2 => c.transpose() * wind_to_body(l.g(b::ALPHA_RAD), l.g(b::BETA_RAD), v),
            3 => v,
            _ => Vec3::ZERO,
        };
        l.set_v3([b::COSGUST_DIR_N, b::COSGUST_DIR_E, b::COSGUST_DIR_D], dir);
    }
    l.set_v3([b::COSGUST_N, b::COSGUST_E, b::COSGUST_D], factor * dir * l.g(b::COSGUST_MAG));
    let elapsed = elapsed + dt;
    if elapsed > t1 + t2 + t3 {
        l.s(b::COSGUST_START, 0.0);
        l.s(b::COSGUST_ELAPSED, 0.0);
        l.set_v3([b::COSGUST_DIR_N, b::COSGUST_DIR_E, b::COSGUST_DIR_D], Vec3::ZERO);
        l.set_v3([b::COSGUST_N, b::COSGUST_E, b::COSGUST_D], Vec3::ZERO);
    } else {
        l.s(b::COSGUST_ELAPSED, elapsed);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// JSBSim's 2/4/2 s gust: half way up at 1 s, full from 2 s to 6 s, half way down at
    /// 7 s, none after 8 s (the oracle's f16 at 8,000 ft / Mach 0.6, magnitude 10 ft/s,
    /// gave 4.99999999999999 ft/s at 1.0083 s less one frame, 10 at 2.0083 s, 5.0 at 7.0083 s).
    #[test]
    fn the_profile_ramps_holds_and_falls() {
        assert!((profile(2.0, 4.0, 2.0, 1.0) - 0.5).abs() < 1e-6);
        assert_eq!(profile(2.0, 4.0, 2.0, 3.0), 1.0);
        assert!((profile(2.0, 4.0, 2.0, 7.0) - 0.5).abs() < 1e-6);
        assert_eq!(profile(2.0, 4.0, 2.0, 8.5), 0.0);
        assert_eq!(profile(2.0, 4.0, 2.0, 0.0), 0.0);
    }
}
