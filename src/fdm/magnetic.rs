//! The Earth's magnetic field as JSBSim's FGMagnetometer computes it (SimGear's `calc_magvar`):
//! the World Magnetic Model 2005 (degree and order 12, linear secular variation from
//! 2005-01-01, extrapolated to the date) at a geodetic position, in nT north, east and down.
//! The date is today's (UTC), as JSBSim takes it from the clock when the sensor is built,
//! with JSBSim's zero-based month. [`set_field`] writes it for an instance at its position.

use crate::fdm::cpu::Batch;
use crate::fdm::ir::MAG_FIELD;
use crate::fdm::props::b;

/// WGS-84 semi-major and semi-minor axes and the model's reference radius (km).
const A_KM: f64 = 6378.137;
const B_KM: f64 = 6356.7523142;
const R0_KM: f64 = 6371.2;
/// Feet to metres (JSBSim's `fttom`).
const FT_TO_M: f64 = 0.3048;

/// WMM2005 Gauss coefficients (nT) and their rates (nT/yr): (n, m, g, h, ġ, ḣ).
#[rustfmt::skip]
const WMM2005: [(usize, usize, f64, f64, f64, f64); 90] = [
    (1, 0, -29556.8, 0.0, 8.0, 0.0),
    (1, 1, -1671.7, 5079.8, 10.6, -20.9),
    (2, 0, -2340.6, 0.0, -15.1, 0.0),
    (2, 1, 3046.9, -2594.7, -7.8, -23.2),
    (2, 2, 1657.0, -516.7, -0.8, -14.6),
    (3, 0, 1335.4, 0.0, 0.4, 0.0),
    (3, 1, -2305.1, -199.9, -2.6, 5.0),
    (3, 2, 1246.7, 269.3, -1.2, -7.0),
    (3, 3, 674.0, -524.2, -6.5, -0.6),
    (4, 0, 919.8, 0.0, -2.5, 0.0),
    (4, 1, 798.1, 281.5, 2.8, 2.2),
    (4, 2, 211.3, -226.0, -7.0, 1.6),
    (4, 3, -379.4, 145.8, 6.2, 5.8),
    (4, 4, 100.0, -304.7, -3.8, 0.1),
    (5, 0, -227.4, 0.0, -2.8, 0.0),
    (5, 1, 354.6, 42.4, 0.7, 0.0),
    (5, 2, 208.7, 179.8, -3.2, 1.7),
    (5, 3, -136.5, -123.0, -1.1, 2.1),
    (5, 4, -168.3, -19.5, 0.1, 4.8),
    (5, 5, -14.1, 103.6, -0.8, -1.1),
    (6, 0, 73.2, 0.0, -0.7, 0.0),
    (6, 1, 69.7, -20.3, 0.4, -0.6),
    (6, 2, 76.7, 54.7, -0.3, -1.9),
    (6, 3, -151.2, 63.6, 2.3, -0.4),
    (6, 4, -14.9, -63.4, -2.1, -0.5),
    (6, 5, 14.6, -0.1, -0.6, -0.3),
    (6, 6, -86.3, 50.4, 1.4, 0.7),
    (7, 0, 80.1, 0.0, 0.2, 0.0),
    (7, 1, -74.5, -61.5, -0.1, 0.6),
    (7, 2, -1.4, -22.4, -0.3, 0.4),
    (7, 3, 38.5, 7.2, 1.1, 0.2),
    (7, 4, 12.4, 25.4, 0.6, 0.3),
    (7, 5, 9.5, 11.0, 0.5, -0.8),
    (7, 6, 5.7, -26.4, -0.4, -0.2),
    (7, 7, 1.8, -5.1, 0.6, 0.1),
    (8, 0, 24.9, 0.0, 0.1, 0.0),
    (8, 1, 7.7, 11.2, 0.3, -0.2),
    (8, 2, -11.6, -21.0, -0.4, 0.1),
    (8, 3, -6.9, 9.6, 0.3, 0.3),
    (8, 4, -18.2, -19.8, -0.3, 0.4),
    (8, 5, 10.0, 16.1, 0.2, 0.1),
    (8, 6, 9.2, 7.7, 0.4, -0.2),
    (8, 7, -11.6, -12.9, -0.7, 0.4),
    (8, 8, -5.2, -0.2, 0.4, 0.4),
    (9, 0, 5.6, 0.0, 0.0, 0.0),
    (9, 1, 9.9, -20.1, 0.0, 0.0),
    (9, 2, 3.5, 12.9, 0.0, 0.0),
    (9, 3, -7.0, 12.6, 0.0, 0.0),
    (9, 4, 5.1, -6.7, 0.0, 0.0),
    (9, 5, -10.8, -8.1, 0.0, 0.0),
    (9, 6, -1.3, 8.0, 0.0, 0.0),
    (9, 7, 8.8, 2.9, 0.0, 0.0),
    (9, 8, -6.7, -7.9, 0.0, 0.0),
    (9, 9, -9.1, 6.0, 0.0, 0.0),
    (10, 0, -2.3, 0.0, 0.0, 0.0),
    (10, 1, -6.3, 2.4, 0.0, 0.0),
    (10, 2, 1.6, 0.2, 0.0, 0.0),
    (10, 3, -2.6, 4.4, 0.0, 0.0),
    (10, 4, 0.0, 4.8, 0.0, 0.0),
    (10, 5, 3.1, -6.5, 0.0, 0.0),
    (10, 6, 0.4, -1.1, 0.0, 0.0),
    (10, 7, 2.1, -3.4, 0.0, 0.0),
    (10, 8, 3.9, -0.8, 0.0, 0.0),
    (10, 9, -0.1, -2.3, 0.0, 0.0),
    (10, 10, -2.3, -7.9, 0.0, 0.0),
    (11, 0, 2.8, 0.0, 0.0, 0.0),
    (11, 1, -1.6, 0.3, 0.0, 0.0),
    (11, 2, -1.7, 1.2, 0.0, 0.0),
    (11, 3, 1.7, -0.8, 0.0, 0.0),
    (11, 4, -0.1, -2.5, 0.0, 0.0),
    (11, 5, 0.1, 0.9, 0.0, 0.0),
    (11, 6, -0.7, -0.6, 0.0, 0.0),
    (11, 7, 0.7, -2.7, 0.0, 0.0),
    (11, 8, 1.8, -0.9, 0.0, 0.0),
    (11, 9, 0.0, -1.3, 0.0, 0.0),
    (11, 10, 1.1, -2.0, 0.0, 0.0),
    (11, 11, 4.1, -1.2, 0.0, 0.0),
    (12, 0, -2.4, 0.0, 0.0, 0.0),
    (12, 1, -0.4, -0.4, 0.0, 0.0),
    (12, 2, 0.2, 0.3, 0.0, 0.0),
    (12, 3, 0.8, 2.4, 0.0, 0.0),
    (12, 4, -0.3, -2.6, 0.0, 0.0),
    (12, 5, 1.1, 0.6, 0.0, 0.0),
    (12, 6, -0.5, 0.3, 0.0, 0.0),
    (12, 7, 0.4, 0.0, 0.0, 0.0),
    (12, 8, -0.3, 0.0, 0.0, 0.0),
    (12, 9, -0.3, 0.3, 0.0, 0.0),
    (12, 10, -0.1, -0.9, 0.0, 0.0),
    (12, 11, -0.3, -0.4, 0.0, 0.0),
    (12, 12, -0.1, 0.8, 0.0, 0.0),
];

/// Days of the Julian calendar count JSBSim's `yymmdd_to_julian_days` gives (two-digit or
/// years-since-1900 `yy`, month `mm`, day `dd`; C integer division).
pub fn julian_days(yy: i64, mm: i64, dd: i64) -> i64 {
    let yy = if yy < 50 { 2000 + yy } else { 1900 + yy };
    let a = (mm - 14) / 12;
    let mut jd = dd - 32075 + 1461 * (yy + 4800 + a) / 4;
    jd += 367 * (mm - 2 - a * 12) / 12;
    jd - 3 * ((yy + 4900 + a) / 100) / 4
}

/// Today's date (UTC) as FGMagnetometer passes it: years since 1900, the zero-based month
/// and the day of the month.
pub fn today_days() -> i64 {
    let secs = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs() as i64);
    let (y, m, d) = civil_from_days(secs.div_euclid(86_400));
    julian_days(y - 1900, m - 1, d)
}

/// (year, month 1-12, day) of a count of days since 1970-01-01 (proleptic Gregorian).
fn civil_from_days(z: i64) -> (i64, i64, i64) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    (yoe + era * 400 + i64::from(m <= 2), m, d)
}

/// The field (nT; north, east, down) at geodetic latitude `lat` and longitude `lon` (rad),
/// height `h_km` (km) on Julian day `days`.
pub fn field(lat: f64, lon: f64, h_km: f64, days: i64) -> [f64; 3] {
    let years = (days - julian_days(5, 1, 1)) as f64 / 365.25;
    let (sl, cl) = lat.sin_cos();
    let (a2, b2) = (A_KM * A_KM, B_KM * B_KM);
    // Geodetic to geocentric: co-latitude θ and radius r.
    let sr = (a2 * cl * cl + b2 * sl * sl).sqrt();
    let theta = (cl * (h_km * sr + a2)).atan2(sl * (h_km * sr + b2));
    let r = (h_km * h_km + 2.0 * h_km * sr + (a2 * a2 - (a2 * a2 - b2 * b2) * sl * sl) / (a2 - (a2 - b2) * sl * sl)).sqrt();
    let (s, c) = theta.sin_cos();
    let inv_s = 1.0 / (s + if s == 0.0 { 1e-8 } else { 0.0 });
    // Schmidt semi-normalised associated Legendre functions P[n][m] and their θ-derivatives.
    let mut p = [[0.0f64; 13]; 13];
    let mut dp = [[0.0f64; 13]; 13];
    p[0][0] = 1.0;
    p[1][1] = s;
    dp[1][1] = c;
    p[1][0] = c;
    dp[1][0] = -s;
    for n in 2..=12 {
        let k = ((2 * n - 1) as f64 / (2 * n) as f64).sqrt();
        p[n][n] = p[n - 1][n - 1] * s * k;
        dp[n][n] = (dp[n - 1][n - 1] * s + p[n - 1][n - 1] * c) * k;
    }
    for m in 0..=12usize {
        for n in (m + 1).max(2)..=12 {
            let mm = (m * m) as f64;
            let k1 = (((n - 1) * (n - 1)) as f64 - mm).sqrt();
            let k2 = 1.0 / ((n * n) as f64 - mm).sqrt();
            let t = (2 * n - 1) as f64;
            p[n][m] = (p[n - 1][m] * c * t - p[n - 2][m] * k1) * k2;
            dp[n][m] = ((dp[n - 1][m] * c - p[n - 1][m] * s) * t - dp[n - 2][m] * k1) * k2;
        }
    }
    let ratio = R0_KM / r;
    let (mut br, mut bt, mut bp) = (0.0, 0.0, 0.0);
    let mut terms = [[0.0f64; 3]; 13];
    for &(n, m, g0, h0, gd, hd) in &WMM2005 {
        let (g, h) = (g0 + years * gd, h0 + years * hd);
        let (sm, cm) = (m as f64 * lon).sin_cos();
        let t = g * cm + h * sm;
        terms[n][0] += t * p[n][m];
        terms[n][1] += t * dp[n][m];
        terms[n][2] += m as f64 * (g * sm - h * cm) * p[n][m];
    }
    for (n, t) in terms.iter().enumerate().skip(1) {
        let f = ratio.powi(n as i32 + 2);
        br += (n + 1) as f64 * t[0] * f;
        bt -= t[1] * f;
        bp += t[2] * f * inv_s;
    }
    // Spherical (r, θ, φ) to the local geodetic north, east, down.
    let psi = theta - (std::f64::consts::FRAC_PI_2 - lat);
    let (sp, cp) = psi.sin_cos();
    [-bt * cp - br * sp, bp, bt * sp - br * cp]
}

/// Writes the field at lane `i`'s position (today) into the model's field slots, when the
/// model has a magnetometer. JSBSim refreshes it every 1000 runs of the sensor; here it is
/// the start's.
pub fn set_field(batch: &mut Batch, i: usize) {
    let slots: Vec<_> = MAG_FIELD.iter().filter_map(|n| batch.model.slot(n)).collect();
    if slots.len() != 3 {
        return;
    }
    let lat = batch.get(b::LAT0, i) as f64 + batch.get(b::DLAT, i) as f64;
    let lon = batch.get(b::LON0, i) as f64 + batch.get(b::DLON, i) as f64;
    let h_km = batch.get(b::H_SL_FT, i) as f64 * FT_TO_M * 0.001;
    let f = field(lat, lon, h_km, today_days());
    for (s, v) in slots.iter().zip(f) {
        batch.set(*s, i, v as f32);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn julian_days_match_the_known_epoch() {
        // 2000-01-01 is Julian day 2,451,545.
        assert_eq!(julian_days(0, 1, 1), 2_451_545);
        assert_eq!(civil_from_days(0), (1970, 1, 1));
        assert_eq!(civil_from_days(11_016), (2000, 2, 29));
    }

    #[test]
    fn field_at_the_equator_points_north_and_up() {
        // At 0°N 0°E the field is some 30,000 nT, northward and pointing up (south of the
        // magnetic equator).
        let f = field(0.0, 0.0, 0.0, julian_days(5, 1, 1));
        let mag = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
        assert!((25_000.0..40_000.0).contains(&mag) && f[0] > 20_000.0 && f[2] < 0.0, "{f:?}");
    }
}
