//! JSBSim's inertial (ECI) frame, seen from ftma's local-level state: the ECI axes turn with
//! the Earth position angle (FGPropagate's `epa`, Ω·t since the initial condition: JSBSim
//! starts it at 0 and advances it by Ω·dt each frame, not while trimming). The ECEF frame is
//! the ECI frame turned by `epa` about z, so a geodetic position at longitude λ lies, in ECI
//! axes, at the ECEF position of longitude λ + epa. What this gives: the ECI velocity JSBSim
//! reports (`velocities/eci-*-fps`: the Earth-relative velocity plus Ω × r) and the
//! NED ↔ ECI rotations an `INERTIAL` external force needs (FGForce's Ti2b).

use crate::fdm::earth;
use crate::fdm::lane::Lane;
use crate::fdm::props::b;
use glam::Vec3;

/// Longitude of the vehicle in ECI axes (rad): its longitude plus the Earth position angle
/// Ω·t (`t`, the simulation time, s).
#[inline]
pub fn eci_longitude(lon_rad: f32, sim_time_s: f32) -> f32 {
    lon_rad + earth::OMEGA as f32 * sim_time_s
}

/// The local north, east and down unit vectors in ECI axes at geodetic latitude φ (its sine
/// and cosine) and ECI longitude `lon_eci` (rad).
#[inline]
pub fn ned_axes(sin_lat: f32, cos_lat: f32, lon_eci: f32) -> [Vec3; 3] {
    let (so, co) = lon_eci.sin_cos();
    [Vec3::new(-sin_lat * co, -sin_lat * so, cos_lat), Vec3::new(-so, co, 0.0), Vec3::new(-cos_lat * co, -cos_lat * so, -sin_lat)]
}

/// A NED vector in ECI axes.
#[inline]
pub fn ned_to_eci(axes: &[Vec3; 3], v: Vec3) -> Vec3 {
    axes[0] * v.x + axes[1] * v.y + axes[2] * v.z
}

/// An ECI vector in NED axes (the transpose of [`ned_to_eci`]).
#[inline]
pub fn eci_to_ned(axes: &[Vec3; 3], v: Vec3) -> Vec3 {
    Vec3::new(axes[0].dot(v), axes[1].dot(v), axes[2].dot(v))
}

/// The vehicle's position in ECI axes (ft) at geodetic latitude φ, ECI longitude `lon_eci`
/// (rad) and altitude `h` (ft) above the WGS-84 ellipsoid.
#[inline]
pub fn position(sin_lat: f32, cos_lat: f32, lon_eci: f32, h: f32) -> Vec3 {
    let (_, n) = earth::radii(sin_lat);
    let (so, co) = lon_eci.sin_cos();
    let rxy = (n + h) * cos_lat;
    Vec3::new(rxy * co, rxy * so, (n * (1.0 - earth::E2 as f32) + h) * sin_lat)
}

/// FGPropagate's inertial velocity (ft/s, ECI axes): the Earth-relative velocity `v_ned`
/// (ft/s, NED) turned into ECI axes, plus Ω × r.
#[inline]
pub fn velocity(sin_lat: f32, cos_lat: f32, lon_eci: f32, h: f32, v_ned: Vec3) -> Vec3 {
    let r = position(sin_lat, cos_lat, lon_eci, h);
    let w = earth::OMEGA as f32;
    ned_to_eci(&ned_axes(sin_lat, cos_lat, lon_eci), v_ned) + Vec3::new(-w * r.y, w * r.x, 0.0)
}

/// Writes `velocities/eci-{x,y,z}-fps` and `velocities/eci-velocity-mag-fps` of a lane
/// (after `eom::derived`, as FGPropagate computes them with the state).
pub fn velocities(l: &mut Lane) {
    let (sin_lat, cos_lat) = (l.g(b::LAT0) + l.g(b::DLAT)).sin_cos();
    let lon = eci_longitude(l.g(b::LON0) + l.g(b::DLON), l.g(b::SIM_TIME));
    let v = velocity(sin_lat, cos_lat, lon, l.g(b::H_SL_FT), l.v3([b::VN, b::VE, b::VD]));
    l.set_v3([b::ECI_VX, b::ECI_VY, b::ECI_VZ], v);
    l.s(b::ECI_VMAG, v.length());
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orbit_velocity_at_the_equator_matches_jsbsim() {
        // JSBSim 1.3.3, ball/reset00 (lat 0, lon 0, 800,000 ft, 23,869.976 ft/s east) at t = 0:
        // eci-x 0, eci-y 25,454.235 ft/s.
        let v = velocity(0.0, 1.0, 0.0, 800_000.0, Vec3::new(0.0, 23_869.976, 0.0));
        assert!(v.x.abs() < 1e-3 && (v.y - 25_454.235).abs() < 0.01 && v.z.abs() < 1e-3, "{v}");
    }

    #[test]
    fn ned_and_eci_rotations_are_inverse() {
        let axes = ned_axes(0.6_f32.sin(), 0.6_f32.cos(), 1.1);
        let v = Vec3::new(1.0, -2.0, 3.0);
        assert!((eci_to_ned(&axes, ned_to_eci(&axes, v)) - v).abs().max_element() < 1e-5);
    }
}
