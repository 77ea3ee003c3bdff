//! FGPropagate's orbital elements (`orbital/*`) of the inertial state: angular momentum,
//! inclination, right ascension of the ascending node, eccentricity, argument of perigee,
//! true anomaly, apoapsis and periapsis radii and period, from the ECI position and
//! velocity (src/fdm/eci.rs) and the Earth's GM, as JSBSim's ComputeOrbitalParameters. A
//! model computes them only when it reads one (`Model::orbital`).

use crate::fdm::earth;
use crate::fdm::eci;
use crate::fdm::lane::Lane;
use crate::fdm::props::b;
use glam::DVec3;

/// The nine elements from ECI position `r` (ft) and velocity `v` (ft/s), in the order of the
/// `ORB_*` slots: h (ft²/s), inclination, right ascension (deg), eccentricity, argument of
/// perigee, true anomaly (deg), apoapsis and periapsis radius (ft), period (s; 0 unless
/// the orbit is closed). JSBSim keeps the last right ascension and argument of perigee when
/// they are undefined; these start from 0.
pub fn elements(r: DVec3, v: DVec3, gm: f64) -> [f64; 9] {
    let hv = r.cross(v);
    let h = hv.length();
    let inclination = (hv.z / h).acos().to_degrees();
    let (mut raan, mut perigee) = (0.0, 0.0);
    let node = if inclination.abs() > 1e-8 {
        let n = DVec3::Z.cross(hv);
        raan = n.y.atan2(n.x).to_degrees();
        n.normalize()
    } else {
        DVec3::X
    };
    let rn = r.normalize();
    let vr = rn.dot(v);
    let mut e = v.cross(hv) / gm - rn;
    let ecc = e.length();
    if ecc > 1e-8 {
        e /= ecc;
        if inclination.abs() > 1e-8 {
            perigee = node.dot(e).acos().to_degrees();
            if e.z < 0.0 {
                perigee = 360.0 - perigee;
            }
        }
    } else {
        e = DVec3::X;
    }
    let mut anomaly = e.dot(rn).clamp(-1.0, 1.0).acos().to_degrees();
    if vr < 0.0 {
        anomaly = 360.0 - anomaly;
    }
    let apo = h * h / (gm * (1.0 - ecc));
    let peri = h * h / (gm * (1.0 + ecc));
    let period = if ecc < 1.0 { std::f64::consts::TAU * (0.5 * (apo + peri)).powf(1.5) / gm.sqrt() } else { 0.0 };
    [h, inclination, raan, ecc, perigee, anomaly, apo, peri, period]
}

/// Slots of the elements, in [`elements`]' order.
pub const SLOTS: [u32; 9] = [
    b::ORB_H,
    b::ORB_INCLINATION,
    b::ORB_RAAN,
    b::ORB_ECCENTRICITY,
    b::ORB_PERIGEE_ARG,
    b::ORB_TRUE_ANOMALY,
    b::ORB_APOAPSIS,
    b::ORB_PERIAPSIS,
    b::ORB_PERIOD,
];

/// Writes a lane's orbital elements (after `eom::derived`, which writes its ECI velocity).
pub fn orbital(l: &mut Lane) {
    let (sin_lat, cos_lat) = (l.g(b::LAT0) + l.g(b::DLAT)).sin_cos();
    let lon = eci::eci_longitude(l.g(b::LON0) + l.g(b::DLON), l.g(b::SIM_TIME));
    let r = eci::position(sin_lat, cos_lat, lon, l.g(b::H_SL_FT)).as_dvec3();
    let v = l.v3([b::ECI_VX, b::ECI_VY, b::ECI_VZ]).as_dvec3();
    for (s, x) in SLOTS.into_iter().zip(elements(r, v, earth::GM)) {
        l.s(s, x as f32);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A circular equatorial orbit: eccentricity 0, both radii the orbit's, the period
    /// 2π√(r³/GM); a polar one has an inclination of 90°.
    #[test]
    fn circular_orbits_have_their_textbook_elements() {
        let r = 2.2e7;
        let v = (earth::GM / r).sqrt();
        let el = elements(DVec3::new(r, 0.0, 0.0), DVec3::new(0.0, v, 0.0), earth::GM);
        assert!(el[3] < 1e-9, "eccentricity {}", el[3]);
        assert!((el[6] - r).abs() < 1e-3 * r && (el[7] - r).abs() < 1e-3 * r);
        let period = std::f64::consts::TAU * (r * r * r / earth::GM).sqrt();
        assert!((el[8] - period).abs() < 1e-6 * period, "{} vs {period}", el[8]);
        assert!(el[1].abs() < 1e-6);
        let polar = elements(DVec3::new(r, 0.0, 0.0), DVec3::new(0.0, 0.0, v), earth::GM);
        assert!((polar[1] - 90.0).abs() < 1e-9);
    }
}
