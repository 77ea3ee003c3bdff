//! Navigation and angle ops: great-circle bearing and distance (`waypoint_heading`,
//! `waypoint_distance`) and the signed included angle (`angle`); twin of
//! shaders/ops_navigation.wgsl (`bearing`, `great_circle_distance`, `included_angle`).

use super::columns::{at, map2};
use crate::fdm::ir::{Slot, Waypoint};

/// Initial great-circle bearing (rad, [0, 2π)) from (lat1, lon1) to (lat2, lon2).
pub fn bearing(lat1: f32, lon1: f32, lat2: f32, lon2: f32) -> f32 {
    let dl = lon2 - lon1;
    let y = dl.sin() * lat2.cos();
    let xx = lat1.cos() * lat2.sin() - lat1.sin() * lat2.cos() * dl.cos();
    let h = y.atan2(xx);
    if h < 0.0 {
        h + std::f32::consts::TAU
    } else {
        h
    }
}

/// Great-circle (haversine) distance (ft) on a sphere of the WGS-84 radius at `lat1`.
pub fn great_circle_distance(lat1: f32, lon1: f32, lat2: f32, lon2: f32) -> f32 {
    let (s, c) = lat1.sin_cos();
    let (r, _) = crate::fdm::earth::geocentric(s, c, 0.0);
    let h = ((lat2 - lat1) * 0.5).sin().powi(2) + lat1.cos() * lat2.cos() * ((lon2 - lon1) * 0.5).sin().powi(2);
    2.0 * r * h.sqrt().min(1.0).asin()
}

/// Signed included angle (rad, (-π, π]) from `a` to `t`.
pub fn included_angle(a: f32, t: f32) -> f32 {
    let (ya, xa) = a.sin_cos();
    let (yt, xt) = t.sin_cos();
    let cross = xa * yt - xt * ya;
    let dot = (xa * xt + ya * yt).clamp(-1.0, 1.0);
    let ang = dot.acos();
    if cross < 0.0 {
        -ang
    } else {
        ang
    }
}

/// [`crate::fdm::ir::Op::WaypointHeading`]: bearing × scale.
pub(super) fn op_waypoint_heading(p: &Waypoint, x: &mut [f32], w: usize) {
    for i in 0..w {
        let g = |s: Slot| x[at(s, w) + i];
        x[at(p.out, w) + i] = bearing(g(p.lat1), g(p.lon1), g(p.lat2), g(p.lon2)) * p.scale;
    }
}

/// [`crate::fdm::ir::Op::WaypointDistance`]: distance × scale.
pub(super) fn op_waypoint_distance(p: &Waypoint, x: &mut [f32], w: usize) {
    for i in 0..w {
        let g = |s: Slot| x[at(s, w) + i];
        x[at(p.out, w) + i] = great_circle_distance(g(p.lat1), g(p.lon1), g(p.lat2), g(p.lon2)) * p.scale;
    }
}

/// [`crate::fdm::ir::Op::AngleBetween`]: included angle × scale.
pub(super) fn op_angle_between(out: Slot, source: Slot, target: Slot, scale: f32, x: &mut [f32], w: usize) {
    let sc = scale;
    map2(x, w, out, source, target, |a, t| included_angle(a, t) * sc);
}
