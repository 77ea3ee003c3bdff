//! The 1976 US Standard Atmosphere as JSBSim's FGStandardAtmosphere models it: temperature
//! by geopotential altitude in layers, pressure from the hydrostatic equation, density from
//! the gas law, plus pressure and density altitude. All in f32 (the executors' precision).
//! Units: ft, °R, psf, slug/ft³, ft/s.

/// Sea-level standard pressure (psf), JSBSim's value.
pub const P_SL: f32 = 2116.228;
/// Sea-level standard temperature (°R).
pub const T_SL: f32 = 518.67;
/// Specific gas constant of dry air, R*/M (ft·lbf/(slug·°R)).
pub const R_AIR: f32 = 1716.557;
/// Standard gravity (ft/s²).
pub const G0: f32 = 32.174_05;
/// Ratio of specific heats.
pub const GAMMA: f32 = 1.4;
/// Earth radius used for geopotential altitude (ft; 6,356,766 m).
pub const R_EARTH_GP: f32 = 20_855_531.5;
/// Sutherland's constants: β (slug/(ft·s·°R^0.5)) and S (°R).
pub const SUTHERLAND_BETA: f32 = 2.269_69e-8;
pub const SUTHERLAND_S: f32 = 198.72;

/// Layer base geopotential altitudes (ft).
const H_BASE: [f32; 8] = [0.0, 36_089.24, 65_616.8, 104_986.875, 154_199.47, 167_322.83, 232_939.63, 278_385.8];
/// Layer base temperatures (°R).
const T_BASE: [f32; 9] = [518.67, 389.97, 389.97, 411.57, 487.17, 487.17, 386.37, 336.5028, 336.5028];
/// Top of the table (ft).
const H_TOP: f32 = 298_556.44;

/// The lowest geometric altitude (ft) the model supports: JSBSim's 1976 table starts at about
/// −5,000 ft geopotential (below it the temperature is extrapolated, and clamped at −10,000).
pub const MIN_ALTITUDE_FT: f32 = -5_000.0;
/// The highest geometric altitude (ft) the model supports: the table's top (298,556 ft
/// geopotential, about 302,900 ft geometric; above it the last layer is extrapolated).
pub const MAX_ALTITUDE_FT: f32 = 302_000.0;

/// The highest altitude (ft) an initial condition of `ftma trim`/`fly` may take: above the
/// table JSBSim's standard atmosphere (and this one) goes on with the last, isothermal layer,
/// which is what an orbiting model (JSBSim's ball, at 800,000 ft) flies in.
pub const IC_MAX_ALTITUDE_FT: f32 = 1_000_000.0;

/// Whether a geometric altitude (ft) lies in the range the model supports (NaN does not).
pub fn supports(h_ft: f64) -> bool {
    (MIN_ALTITUDE_FT as f64..=MAX_ALTITUDE_FT as f64).contains(&h_ft)
}

/// Lapse rate of layer `i` (°R/ft).
fn lapse(i: usize) -> f32 {
    let top = if i + 1 < H_BASE.len() { H_BASE[i + 1] } else { H_TOP };
    (T_BASE[i + 1] - T_BASE[i]) / (top - H_BASE[i])
}

/// Layer base pressures (psf), computed once from P_SL (in f64 for accuracy).
fn p_base() -> &'static [f32; 8] {
    static P: std::sync::OnceLock<[f32; 8]> = std::sync::OnceLock::new();
    P.get_or_init(|| {
        let mut p = [0.0f32; 8];
        let mut pb = P_SL as f64;
        let g = G0 as f64;
        let r = R_AIR as f64;
        for i in 0..8 {
            p[i] = pb as f32;
            let top = if i + 1 < 8 { H_BASE[i + 1] } else { H_TOP } as f64;
            let dh = top - H_BASE[i] as f64;
            let tb = T_BASE[i] as f64;
            let l = (T_BASE[i + 1] as f64 - tb) / dh;
            pb = if l.abs() > 1e-12 { pb * (tb / (tb + l * dh)).powf(g / (r * l)) } else { pb * (-g * dh / (r * tb)).exp() };
        }
        p
    })
}

/// Geopotential altitude of a geometric altitude (ft).
#[inline]
pub fn geopotential(h: f32) -> f32 {
    h * R_EARTH_GP / (R_EARTH_GP + h)
}

/// Geometric altitude of a geopotential altitude (ft).
#[inline]
pub fn geometric(hgp: f32) -> f32 {
    hgp * R_EARTH_GP / (R_EARTH_GP - hgp)
}

fn layer(hgp: f32) -> usize {
    let mut i = 0;
    while i + 1 < H_BASE.len() && hgp >= H_BASE[i + 1] {
        i += 1;
    }
    i
}

/// Standard temperature (°R) and pressure (psf) at a geometric altitude (ft).
pub fn std_temperature_pressure(h: f32) -> (f32, f32) {
    let hgp = geopotential(h).max(-10_000.0);
    let i = layer(hgp.max(0.0));
    let l = lapse(i);
    let dh = hgp - H_BASE[i];
    let tb = T_BASE[i];
    let pb = p_base()[i];
    let t = tb + l * dh;
    let p = if l != 0.0 { pb * (tb / t).powf(G0 / (R_AIR * l)) } else { pb * (-G0 * dh / (R_AIR * tb)).exp() };
    (t, p)
}

/// Geometric altitude (ft) at which the standard pressure is `p` (psf).
pub fn pressure_altitude(p: f32) -> f32 {
    let pb = p_base();
    let mut i = 0;
    while i + 1 < 8 && p <= pb[i + 1] {
        i += 1;
    }
    let (tb, l) = (T_BASE[i], lapse(i));
    let hgp = if l != 0.0 {
        H_BASE[i] + tb / l * ((p / pb[i]).powf(-R_AIR * l / G0) - 1.0)
    } else {
        H_BASE[i] - R_AIR * tb / G0 * (p / pb[i]).ln()
    };
    geometric(hgp)
}

/// Geometric altitude (ft) at which the standard density is `rho` (slug/ft³).
pub fn density_altitude(rho: f32) -> f32 {
    let pb = p_base();
    let rho_b = |i: usize| pb[i] / (R_AIR * T_BASE[i]);
    let mut i = 0;
    while i + 1 < 8 && rho <= rho_b(i + 1) {
        i += 1;
    }
    let (tb, l) = (T_BASE[i], lapse(i));
    let hgp = if l != 0.0 {
        // rho/rho_b = (T/T_b)^-(g/(R L) + 1)
        let t = tb * (rho / rho_b(i)).powf(-1.0 / (G0 / (R_AIR * l) + 1.0));
        H_BASE[i] + (t - tb) / l
    } else {
        H_BASE[i] - R_AIR * tb / G0 * (rho / rho_b(i)).ln()
    };
    geometric(hgp)
}

/// Everything the Atmosphere model publishes for one altitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AtmosphereState {
    pub t: f32,
    pub p: f32,
    pub rho: f32,
    pub a: f32,
    pub t_sl: f32,
    pub rho_sl: f32,
    pub a_sl: f32,
    pub density_altitude: f32,
    pub pressure_altitude: f32,
    pub kinematic_viscosity: f32,
}

/// The atmosphere at geometric altitude `h` (ft) with a temperature offset `delta_t` (°R).
pub fn atmosphere(h: f32, delta_t: f32) -> AtmosphereState {
    let (t_std, p) = std_temperature_pressure(h);
    let t = t_std + delta_t;
    let rho = p / (R_AIR * t);
    let t_sl = T_SL + delta_t;
    let rho_sl = P_SL / (R_AIR * t_sl);
    let (density_altitude, pressure_altitude) = if delta_t == 0.0 { (h, h) } else { (density_altitude(rho), pressure_altitude(p)) };
    let mu = SUTHERLAND_BETA * t * t.sqrt() / (SUTHERLAND_S + t);
    AtmosphereState {
        t,
        p,
        rho,
        a: (GAMMA * R_AIR * t).sqrt(),
        t_sl,
        rho_sl,
        a_sl: (GAMMA * R_AIR * t_sl).sqrt(),
        density_altitude,
        pressure_altitude,
        kinematic_viscosity: mu / rho,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// JSBSim 1.3.3 values (jsbsim-semantics.md §1.7 and the oracle).
    #[test]
    fn matches_jsbsim_at_8000_and_10000_ft() {
        let a = atmosphere(8000.0, 0.0);
        assert!((a.t - 490.15166).abs() < 2e-3, "{}", a.t);
        assert!((a.p - 1572.0786).abs() < 0.02, "{}", a.p);
        assert!((a.rho - 0.001_868_467_4).abs() < 2e-8, "{}", a.rho);
        assert!((a.a - 1085.3215).abs() < 0.01, "{}", a.a);
        let b = atmosphere(10_000.0, 0.0);
        assert!((b.t - 483.03).abs() < 0.01);
        assert!((b.p - 1455.6).abs() < 0.1);
        assert!((b.rho - 0.0017556).abs() < 1e-7);
    }

    #[test]
    fn altitude_inversions_round_trip() {
        for h in [0.0f32, 5000.0, 30_000.0, 50_000.0, 80_000.0] {
            let (t, p) = std_temperature_pressure(h);
            let rho = p / (R_AIR * t);
            assert!((pressure_altitude(p) - h).abs() < 1.0 + h * 2e-5, "{h}: {}", pressure_altitude(p));
            assert!((density_altitude(rho) - h).abs() < 1.0 + h * 2e-5, "{h}: {}", density_altitude(rho));
        }
    }

    #[test]
    fn the_supported_range_lies_inside_the_table() {
        assert!(geopotential(MIN_ALTITUDE_FT) > -10_000.0);
        assert!(geopotential(MAX_ALTITUDE_FT) < H_TOP);
        assert!(supports(0.0) && supports(-4_999.0) && !supports(-30_000.0) && !supports(f64::NAN) && !supports(400_000.0));
    }

    #[test]
    fn isa_table_points() {
        // 1976 standard: 36,089 ft tropopause at 389.97 R, 472.68 psf.
        let (t, p) = std_temperature_pressure(geometric(36_089.24));
        assert!((t - 389.97).abs() < 0.01);
        assert!((p - 472.68).abs() < 0.2, "{p}");
    }
}
