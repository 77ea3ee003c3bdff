//! FGPiston's behaviour for one engine: start and stop (spark, fuel, idle rpm), manifold
//! pressure from the throttle and airbox impedances with its lag, air and fuel flow, and
//! the power (indicated, friction and pumping losses) the propeller receives. The exhaust,
//! cylinder-head and oil temperatures feed nothing else in JSBSim and are not modelled.
//! Computed in f64 from the f32 state; units as JSBSim (Pa, K, kg/s inside, hp out).

use crate::fdm::ir::PistonParams;

/// JSBSim's constants (FGJSBBase, FGPiston).
pub const PSF_TO_PA: f64 = 47.88;
pub const INHG_TO_PA: f64 = 3386.38;
const R_AIR: f64 = 287.3;
pub const FT_TO_M: f64 = 0.3048;
/// Horsepower to ft·lbf/s.
pub const HP_TO_FTLBS: f64 = 550.0;

/// The engine's carried state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PistonState {
    /// Lagged throttle manifold pressure (Pa).
    pub tmap: f64,
    pub running: bool,
    /// Fuel flow (lbs/s), last frame's: the engine runs on any fuel flow.
    pub fuel_flow_lbs: f64,
    /// The supercharger's speed (0-based) and the air flow of the last frame (m³/s).
    pub boost_speed: f64,
    pub v_dot_air: f64,
}

/// What the engine reads this frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PistonInputs {
    /// Ambient static and total pressure (Pa), temperature (K).
    pub p_amb: f64,
    pub p_total: f64,
    pub t_amb: f64,
    pub throttle: f64,
    pub mixture: f64,
    /// Magneto switch: 0 off, 1 left, 2 right, 3 both.
    pub magnetos: f64,
    pub starter: bool,
    pub starter_gain: f64,
    pub starved: bool,
    /// Engine (crankshaft) rpm.
    pub rpm: f64,
}

/// What the engine gives out this frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PistonOutputs {
    /// Shaft power (hp).
    pub hp: f64,
    /// Manifold pressure (Pa).
    pub map_pa: f64,
}

/// One frame of the engine with time step `dt` (s); updates `st`.
pub fn piston(p: &PistonParams, st: &mut PistonState, i: &PistonInputs, dt: f64) -> PistonOutputs {
    let p_ram = (i.p_total - i.p_amb) * p.ram_air_factor + i.p_amb;
    let rpm = i.rpm;
    let piston_speed = rpm * p.stroke_in / 360.0;
    // Start or stop.
    let spark = i.magnetos != 0.0;
    let fuel = st.fuel_flow_lbs > 0.0;
    if st.running {
        if !spark || !fuel || rpm < p.idle_rpm * 0.8 {
            st.running = false;
        }
    } else if spark && fuel && rpm > p.idle_rpm * 0.8 {
        st.running = true;
    }
    // Manifold pressure.
    let zt = (1.0 - i.throttle) * (1.0 - i.throttle) * p.z_throttle;
    let ze = if piston_speed > 0.0 { p.peak_piston_speed_fps / piston_speed } else { 999_999.0 };
    let map_coefficient = ze / (ze + p.z_airbox + zt);
    let mut dmap = st.tmap - p_ram * map_coefficient;
    if p.map_lag > dt {
        dmap *= dt / p.map_lag;
    }
    st.tmap -= dmap;
    let pmep = (st.tmap - i.p_amb) * p.volumetric_efficiency;
    let mut map = st.tmap;
    let mut boost_loss_hp = 0.0;
    if let Some(bo) = &p.boost {
        // The speed: set by hand (clamped), or switched by the ambient pressure.
        let top = (bo.speeds - 1) as f64;
        if bo.manual {
            st.boost_speed = st.boost_speed.clamp(0.0, top);
        } else {
            if st.boost_speed < top && i.p_amb < bo.switch_pressure[st.boost_speed as usize] - bo.hysteresis {
                st.boost_speed += 1.0;
            }
            if st.boost_speed > 0.0 && i.p_amb > bo.switch_pressure[st.boost_speed as usize - 1] + bo.hysteresis {
                st.boost_speed -= 1.0;
            }
        }
        let k = st.boost_speed as usize;
        map = st.tmap * ((bo.mul[k] - 1.0) / bo.rated_rpm[k] * rpm + 1.0);
        if !bo.no_clip {
            let limit = if bo.takeoff && i.throttle > 0.98 { bo.takeoff_map[k] } else { bo.rated_map[k] };
            map = map.min(limit);
        }
        if bo.loss_factor > 0.0 {
            let gamma = 1.414;
            boost_loss_hp =
                st.tmap * st.v_dot_air * gamma / (gamma - 1.0) * ((map / st.tmap).powf((gamma - 1.0) / gamma) - 1.0) * bo.loss_factor
                    / 745.7;
        }
    }
    // Air flow.
    let gamma = 1.3;
    let cr = p.compression_ratio;
    let mratio = if map < 1.0 { cr } else { (i.p_amb / map).min(cr) };
    let ve = (gamma - 1.0) / gamma + (cr - mratio) / (gamma * (cr - 1.0));
    let swept_volume = p.displacement_m3 * (rpm / 60.0) / 2.0;
    let v_dot_air = swept_volume * p.volumetric_efficiency * ve;
    st.v_dot_air = v_dot_air;
    let m_dot_air = v_dot_air * map / (R_AIR * i.t_amb);
    // Fuel flow.
    let mut equivalence_ratio = 1.3 * i.mixture * 101_325.0 / i.p_amb;
    let mut m_dot_fuel = m_dot_air * equivalence_ratio / 14.7;
    let mut fuel_flow = m_dot_fuel * 2.2046;
    if i.starved {
        equivalence_ratio = 0.0;
        fuel_flow = 0.0;
        m_dot_fuel = 0.0;
    }
    let _ = equivalence_ratio;
    st.fuel_flow_lbs = fuel_flow;
    let fuel_flow_pph = fuel_flow * 3600.0;
    // Power.
    let mut indicated_hp = -p.static_friction_hp;
    let mut fmep = 0.0;
    if st.running {
        let me = p.mixture_efficiency.value(m_dot_fuel / m_dot_air, 0.0);
        fmep = -p.fmep_dynamic * piston_speed * FT_TO_M - p.fmep_static;
        let spark_factor = if i.magnetos != 3.0 { p.spark_fail_drop } else { 1.0 };
        indicated_hp = fuel_flow_pph / p.isfc * me * spark_factor - p.static_friction_hp;
    } else if i.starter {
        let k = if rpm < p.starter_rpm { 1.0 - rpm / p.starter_rpm } else { 0.0 };
        indicated_hp = p.starter_torque * k * i.starter_gain * rpm.max(1.0) / 5252.0;
    }
    let pumping_hp = (pmep + fmep) * p.displacement_m3 * rpm / (p.cycles * 22371.0);
    if indicated_hp < 0.125 {
        st.running = false;
    }
    PistonOutputs { hp: indicated_hp + pumping_hp - boost_loss_hp, map_pa: map }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fdm::ir::KernelTable;

    fn io320() -> PistonParams {
        // eng_io320 as FGPiston derives it (bsfc given, default bore and stroke).
        let stroke: f64 = 4.375;
        let (idle, max_rpm) = (550.0, 2700.0);
        let (min_map, max_map) = (10.0 * INHG_TO_PA, 28.5 * INHG_TO_PA);
        let ze = 100.0 / (max_rpm * stroke / 360.0);
        let z_airbox = 101_320.73 * ze / max_map - ze;
        PistonParams {
            min_map_pa: min_map,
            max_map_pa: max_map,
            map_lag: 1.0,
            displacement_m3: 320.0 * 1.638706e-5,
            max_hp: 160.0,
            static_friction_hp: 1.5,
            spark_fail_drop: 0.9,
            cycles: 4.0,
            idle_rpm: idle,
            max_rpm,
            isfc: 0.32,
            volumetric_efficiency: 0.85,
            compression_ratio: 8.5,
            z_airbox,
            z_throttle: (100.0 / (idle * stroke / 360.0)) * (101_320.73 / min_map - 1.0) - z_airbox,
            ram_air_factor: 1.0,
            peak_piston_speed_fps: 100.0,
            stroke_in: stroke,
            fmep_dynamic: 18400.0,
            fmep_static: 46500.0,
            starter_rpm: 2.0 * idle,
            starter_torque: 64.0,
            mixture_efficiency: KernelTable::D1 { keys: vec![0.05, 0.07786, 0.08845, 0.125], values: vec![0.0, 1.0, 1.0, 0.0] },
            boost: None,
        }
    }

    /// Full throttle and a normal mixture in a standard sea-level atmosphere.
    fn sea_level(magnetos: f64, rpm: f64) -> PistonInputs {
        PistonInputs {
            p_amb: 101_325.0,
            p_total: 101_325.0,
            t_amb: 288.15,
            throttle: 1.0,
            mixture: 0.87,
            magnetos,
            starter: false,
            starter_gain: 1.0,
            starved: false,
            rpm,
        }
    }

    #[test]
    fn full_throttle_at_sea_level_gives_about_rated_power() {
        let p = io320();
        let i = sea_level(3.0, 2700.0);
        let mut st = PistonState { tmap: 101_325.0, running: true, fuel_flow_lbs: 0.01, boost_speed: 0.0, v_dot_air: 0.0 };
        let mut out = piston(&p, &mut st, &i, 0.5);
        for _ in 0..40 {
            out = piston(&p, &mut st, &i, 0.5);
        }
        assert!(st.running);
        // The manifold settles at the airbox's share of ambient pressure: maxmp (28.5 inHg).
        assert!((out.map_pa / INHG_TO_PA - 28.5).abs() < 0.05, "{}", out.map_pa / INHG_TO_PA);
        assert!(out.hp > 120.0 && out.hp < 180.0, "{}", out.hp);
    }

    #[test]
    fn a_supercharger_raises_the_manifold_pressure_up_to_its_rating() {
        let mut p = io320();
        let rated = 150_000.0;
        p.boost = Some(crate::fdm::ir::Boost {
            speeds: 1,
            manual: true,
            no_clip: false,
            takeoff: false,
            loss_factor: 0.0,
            rated_map: [rated; 3],
            takeoff_map: [rated; 3],
            mul: [2.0, 1.0, 1.0],
            rated_rpm: [2700.0; 3],
            switch_pressure: [0.0; 2],
            hysteresis: 0.0,
        });
        let i = PistonInputs {
            p_amb: 70_000.0,
            p_total: 70_000.0,
            t_amb: 270.0,
            throttle: 1.0,
            mixture: 0.87,
            magnetos: 3.0,
            starter: false,
            starter_gain: 1.0,
            starved: false,
            rpm: 1350.0,
        };
        let mut st = PistonState { tmap: 60_000.0, running: true, fuel_flow_lbs: 0.01, boost_speed: 5.0, v_dot_air: 0.0 };
        let out = piston(&p, &mut st, &i, 0.0);
        // Half the rated rpm: half the multiplier's rise (×1.5), below the rating; the
        // speed set by hand is clamped to the one there is.
        assert!((out.map_pa - 90_000.0).abs() < 1e-6 && st.boost_speed == 0.0, "{} {}", out.map_pa, st.boost_speed);
        st.tmap = 120_000.0;
        assert_eq!(piston(&p, &mut st, &i, 0.0).map_pa, rated);
    }

    #[test]
    fn no_spark_stops_the_engine() {
        let p = io320();
        let i = sea_level(0.0, 2000.0);
        let mut st = PistonState { tmap: 101_325.0, running: true, fuel_flow_lbs: 0.01, boost_speed: 0.0, v_dot_air: 0.0 };
        let out = piston(&p, &mut st, &i, 1.0 / 120.0);
        assert!(!st.running);
        assert!(out.hp < 0.0, "{}", out.hp);
    }
}
