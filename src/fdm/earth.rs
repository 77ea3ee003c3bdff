//! The Earth as JSBSim models it: the WGS-84 ellipsoid, J2 gravitation and rotation.
//! Positions are kept as geodetic latitude/longitude offsets from a per-instance reference
//! plus altitude, so every quantity stays small enough for f32. Vectors in local NED axes
//! are glam `Vec3`s.

use glam::Vec3;

/// Semi-major axis (ft), JSBSim's value.
pub const A: f64 = 20_925_646.325_46;
/// Semi-minor axis (ft), JSBSim's value.
pub const B: f64 = 20_855_486.595_1;
/// Gravitational parameter GM (ft³/s²).
pub const GM: f64 = 14.076_441_757_2e15;
/// Second zonal harmonic.
pub const J2: f64 = 1.082_629_82e-3;
/// Earth rotation rate (rad/s).
pub const OMEGA: f64 = 7.292_115e-5;

/// First eccentricity squared.
pub const E2: f64 = 1.0 - (B * B) / (A * A);

/// Radii of curvature at geodetic latitude φ: (meridian M, prime vertical N), ft.
#[inline]
pub fn radii(sin_lat: f32) -> (f32, f32) {
    let e2 = E2 as f32;
    let d = 1.0 - e2 * sin_lat * sin_lat;
    let n = A as f32 / d.sqrt();
    (n * (1.0 - e2) / d, n)
}

/// Geocentric radius (ft) and the sine and cosine of the geocentric latitude of a
/// geodetic position.
#[inline]
pub fn geocentric_sc(sin_lat: f32, cos_lat: f32, h: f32) -> (f32, f32, f32) {
    let (_, n) = radii(sin_lat);
    let rxy = (n + h) * cos_lat;
    let z = (n * (1.0 - E2 as f32) + h) * sin_lat;
    let r = (rxy * rxy + z * z).sqrt();
    (r, z / r, rxy / r)
}

/// Geocentric radius (ft) and geocentric latitude (rad) of a geodetic position.
#[inline]
pub fn geocentric(sin_lat: f32, cos_lat: f32, h: f32) -> (f32, f32) {
    let (r, s, c) = geocentric_sc(sin_lat, cos_lat, h);
    (r, s.atan2(c))
}

/// Gravitational plus centrifugal acceleration in local NED axes (ft/s²), and the
/// gravitational magnitude alone, at geodetic latitude φ and altitude h. Gravitation is
/// JSBSim's J2 model; the centrifugal term is −Ω×(Ω×r).
pub fn gravity_ned(sin_lat: f32, cos_lat: f32, h: f32) -> (Vec3, f32) {
    let (r, sgc, cgc) = geocentric_sc(sin_lat, cos_lat, h);
    let ar = A as f32 / r;
    let k = 1.5 * J2 as f32 * ar * ar;
    let gm_r2 = GM as f32 / (r * r);
    // ECEF: g = -GM/r² [ (1 + k(1-5s²)) r̂ + 2 k s ẑ ].
    let radial = 1.0 + k * (1.0 - 5.0 * sgc * sgc);
    let polar = 2.0 * k * sgc;
    // Radial unit in NED: tilted toward the equator by δ = φ - φc from the geodetic up.
    let sd = sin_lat * cgc - cos_lat * sgc;
    let cd = cos_lat * cgc + sin_lat * sgc;
    let r_hat = Vec3::new(-sd, 0.0, -cd);
    let z_hat = Vec3::new(cos_lat, 0.0, -sin_lat);
    // Both lie in the meridian plane: only the north and down components are computed.
    let gx = -gm_r2 * (radial * r_hat.x + polar * z_hat.x);
    let gz = -gm_r2 * (radial * r_hat.z + polar * z_hat.z);
    // Centrifugal: Ω² r cosφc outward from the axis; that direction in NED is (-sinφ, 0, -cosφ).
    let om2 = (OMEGA * OMEGA) as f32;
    let c = om2 * r * cgc;
    (Vec3::new(gx - c * sin_lat, 0.0, gz - c * cos_lat), (gx * gx + gz * gz).sqrt())
}

/// Earth rotation vector in local NED axes (rad/s).
#[inline]
pub fn omega_ned(sin_lat: f32, cos_lat: f32) -> Vec3 {
    let w = OMEGA as f32;
    Vec3::new(w * cos_lat, 0.0, -w * sin_lat)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gravity_at_equator_matches_jsbsim() {
        // JSBSim 1.3.3: accelerations/gravity-ft_sec2 = 32.174164866 at lat 0, 8,000 ft.
        let (_, mag) = gravity_ned(0.0, 1.0, 8000.0);
        assert!((mag - 32.174_165).abs() < 2e-4, "{mag}");
        let (r, _) = geocentric(0.0, 1.0, 8000.0);
        assert!((r - 20_933_646.0).abs() < 4.0);
    }

    #[test]
    fn radii_at_45_degrees() {
        let s = std::f32::consts::FRAC_1_SQRT_2;
        let (m, n) = radii(s);
        assert!((m / 20_891_000.0 - 1.0).abs() < 1e-3, "{m}");
        assert!((n / 20_961_000.0 - 1.0).abs() < 1e-3, "{n}");
    }
}
