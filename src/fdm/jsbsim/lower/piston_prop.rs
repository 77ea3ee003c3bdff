//! Lowering of piston engines and propellers: their properties defined (so the FCS may read
//! them), and their parameters derived from the file's numbers with JSBSim's defaults and
//! its constructor's derived constants (ISFC, airbox and throttle impedances).

use super::super::engine_files::{PistonAst, PropTableAst, PropellerAst, TurbopropAst};
use super::builder::Builder;
use super::engine_names::{engine_prop, indexed};
use crate::fdm::ir::{
    Boost, KernelTable, PistonParams, PistonSlots, PropellerParams, PropellerSlots, Slot, TurbopropParams, TurbopropSlots,
};
use crate::fdm::piston::{FT_TO_M, INHG_TO_PA, PSF_TO_PA};

/// JSBSim's unit constant (FGJSBBase); the others are the piston kernel's.
pub const IN3_TO_M3: f64 = 1.638706e-5;
/// FGPiston's standard pressure (Pa).
pub const STANDARD_PRESSURE_PA: f64 = 101_320.73;

/// JSBSim's mixture efficiency against the fuel/air ratio, when the file has no MIXTURE table.
const MIXTURE: [(f64, f64); 15] = [
    (0.05000, 0.00000),
    (0.05137, 0.00862),
    (0.05179, 0.21552),
    (0.05430, 0.48276),
    (0.05842, 0.70690),
    (0.06312, 0.83621),
    (0.06942, 0.93103),
    (0.07786, 1.00000),
    (0.08845, 1.00000),
    (0.09270, 0.98276),
    (0.10120, 0.93103),
    (0.11455, 0.72414),
    (0.12158, 0.45690),
    (0.12435, 0.23276),
    (0.12500, 0.00000),
];

/// The ambient pressure when JSBSim loads an aircraft (psf): its standard sea level.
const LOAD_PRESSURE_PSF: f64 = 2116.228;

/// Defines a piston engine's properties and state.
pub(super) fn define_piston_slots(bld: &mut Builder, i: usize, mixture: [u32; 2]) -> PistonSlots {
    let p = |w: &str| engine_prop(i, w);
    PistonSlots {
        map_pa: bld.define(&p("map-pa"), 0.0),
        map_inhg: bld.define(&p("map-inhg"), 0.0),
        // FGPiston::ResetToIC at load: the ambient pressure of JSBSim's atmosphere at load
        // time (sea level, standard day), which run_ic (dt = 0) leaves as it is; it is where
        // set-running's march to the steady state starts from.
        tmap: bld.internal("piston throttle manifold pressure (Pa)", (LOAD_PRESSURE_PSF * PSF_TO_PA) as f32),
        power_hp: bld.define(&p("power-hp"), 0.0),
        magnetos: bld.internal("piston magnetos", 0.0),
        mixture_cmd: mixture[0],
        mixture_pos: mixture[1],
        starter_gain: bld.define(&p("starter-norm"), 1.0),
        boost_speed: bld.define(&p("boost-speed"), 0.0),
        v_dot_air: bld.internal("piston air flow of the last frame (m3/s)", 0.0),
    }
}

/// Defines a turboprop's properties and state (off, fuel cut off, until started).
pub(super) fn define_turboprop_slots(bld: &mut Builder, i: usize) -> TurbopropSlots {
    let p = |w: &str| engine_prop(i, w);
    TurbopropSlots {
        phase: bld.internal("turboprop phase", 0.0),
        cutoff: bld.internal("turboprop fuel cut off", 1.0),
        reversed: bld.define(&p("reverser"), 0.0),
        power_hp: bld.define(&p("power-hp"), 0.0),
        start_time: bld.internal("turboprop start time (s)", -1.0),
        old_throttle: bld.internal("turboprop limiter's last throttle", 0.0),
        ielu_intervent: bld.define(&p("ielu_intervent"), 0.0),
        combustion_efficiency: bld.define(&p("combustion_efficiency"), 1.0),
    }
}

/// JSBSim's combustion efficiency against N1 when the file gives none.
const COMBUSTION_EFFICIENCY: [(f64, f64); 6] =
    [(60.0, 12.0 / 52.0), (82.0, 12.0 / 30.0), (96.0, 12.0 / 16.0), (100.0, 1.0), (104.0, 1.5), (110.0, 6.0)];

/// A turboprop's parameters with JSBSim's defaults; `power_vc` is its EnginePowerVC slot.
pub(super) fn turboprop_params(t: &TurbopropAst, power_vc: Slot) -> TurbopropParams {
    let n = |k: &str, d: f64| *t.numbers.get(k).unwrap_or(&d);
    let f = |v: &[f64]| v.iter().map(|x| *x as f32).collect::<Vec<f32>>();
    let combustion_efficiency = match &t.combustion_efficiency {
        Some((k, v)) => KernelTable::D1 { keys: f(k), values: f(v) },
        None => KernelTable::D1 {
            keys: COMBUSTION_EFFICIENCY.iter().map(|r| r.0 as f32).collect(),
            values: COMBUSTION_EFFICIENCY.iter().map(|r| r.1 as f32).collect(),
        },
    };
    TurbopropParams {
        idle_n1: n("idlen1", 30.0),
        max_n1: n("maxn1", 100.0),
        max_power: n("maxpower", 0.0),
        psfc: n("psfc", 0.0),
        idle_max_delay: n("n1idle_max_delay", 1.0),
        max_starting_time: n("maxstartingtime", 999_999.0),
        starter_n1: n("startern1", 0.0),
        ielu_max_torque: n("ielumaxtorque", -1.0),
        beta_range_end: (n("betarangeend", 0.0) / 100.0).clamp(0.0, 0.99999),
        reverse_max_power: n("reversemaxpower", 0.0) / 100.0,
        power_rpm_n1: t.power_rpm_n1.as_ref().map(kernel_table).unwrap_or(KernelTable::D1 { keys: vec![0.0], values: vec![0.0] }),
        combustion_efficiency,
        power_vc,
    }
}

/// Defines a propeller's properties and state.
pub(super) fn define_propeller_slots(
    bld: &mut Builder,
    i: usize,
    prop: &PropellerAst,
    advance: [u32; 2],
    feather: [u32; 2],
) -> PropellerSlots {
    let p = |w: &str| engine_prop(i, w);
    let min_pitch = *prop.numbers.get("minpitch").unwrap_or(&0.0);
    PropellerSlots {
        rpm: bld.define(&p("propeller-rpm"), 0.0),
        engine_rpm: bld.define(&p("engine-rpm"), 0.0),
        advance_ratio: bld.define(&p("advance-ratio"), 0.0),
        blade_angle: bld.define(&p("blade-angle"), min_pitch),
        thrust_coefficient: bld.define(&p("thrust-coefficient"), 0.0),
        helical_tip_mach: bld.define(&p("helical-tip-Mach"), 0.0),
        induced_velocity: bld.define(&p("prop-induced-velocity_fps"), 0.0),
        power_required: bld.define(&p("propeller-power-ftlbps"), 0.0),
        torque: bld.define(&p("propeller-torque-ftlb"), 0.0),
        advance_cmd: advance[0],
        advance_pos: advance[1],
        feather_cmd: feather[0],
        feather_pos: feather[1],
    }
}

/// The slots of `fcs/<what>[i]`, defined by `define_engine_slots`.
pub(super) fn fcs_slot(bld: &mut Builder, what: &str, i: usize) -> u32 {
    bld.define(&indexed(&format!("fcs/{what}"), i), if what.starts_with("mixture") { 1.0 } else { 0.0 })
}

/// A piston engine's parameters, derived as FGPiston's constructor does.
pub(super) fn piston_params(p: &PistonAst) -> PistonParams {
    let n = |k: &str, d: f64| *p.numbers.get(k).unwrap_or(&d);
    let min_mp_inhg = n("minmp", 6.5);
    let mut max_mp_inhg = n("maxmp", 28.5);
    let displacement_in3 = n("displacement", 360.0);
    let max_hp = n("maxhp", 200.0);
    let static_friction_hp = n("static-friction", 1.5);
    let spark_fail_drop = p.numbers.get("sparkfaildrop").map_or(1.0, |v| (1.0 - v).clamp(0.0, 1.0));
    let cycles = n("cycles", 4.0);
    let idle_rpm = n("idlerpm", 600.0);
    let max_rpm = n("maxrpm", 2800.0);
    let volumetric_efficiency = n("volumetric-efficiency", 0.85);
    let compression_ratio = n("compression-ratio", 8.5);
    let stroke_in = n("stroke", 4.375);
    let peak_piston_speed_fps = n("peak-piston-speed", 100.0);
    let fmep_dynamic = n("dynamic-fmep", 18400.0);
    let fmep_static = n("static-fmep", 46500.0);
    let displacement_m3 = displacement_in3 * IN3_TO_M3;
    let rated_piston_speed = max_rpm * stroke_in / 360.0;
    let isfc = match p.numbers.get("bsfc") {
        Some(v) => *v,
        None => {
            let pmep = (29.92 - max_mp_inhg) * INHG_TO_PA * volumetric_efficiency;
            let fmep = fmep_dynamic * rated_piston_speed * FT_TO_M + fmep_static;
            let hp_loss = (pmep + fmep) * displacement_m3 * max_rpm / (cycles * 22371.0);
            1.1 * displacement_in3 * max_rpm * volumetric_efficiency * (max_mp_inhg / 29.92)
                / (9411.0 * (max_hp + hp_loss - static_friction_hp))
        }
    };
    if max_mp_inhg > 29.9 {
        max_mp_inhg = 29.9;
    }
    let min_map_pa = min_mp_inhg * INHG_TO_PA;
    let max_map_pa = max_mp_inhg * INHG_TO_PA;
    let z_airbox = match p.numbers.get("air-intake-impedance-factor") {
        Some(v) if *v >= 0.0 => *v,
        _ => {
            let ze = peak_piston_speed_fps / rated_piston_speed;
            STANDARD_PRESSURE_PA * ze / max_map_pa - ze
        }
    };
    let z_throttle = (peak_piston_speed_fps / (idle_rpm * stroke_in / 360.0)) * (STANDARD_PRESSURE_PA / min_map_pa - 1.0) - z_airbox;
    let mixture = match &p.mixture {
        Some((k, v)) => KernelTable::D1 { keys: k.iter().map(|x| *x as f32).collect(), values: v.iter().map(|x| *x as f32).collect() },
        None => {
            KernelTable::D1 { keys: MIXTURE.iter().map(|r| r.0 as f32).collect(), values: MIXTURE.iter().map(|r| r.1 as f32).collect() }
        }
    };
    PistonParams {
        min_map_pa,
        max_map_pa,
        map_lag: n("man-press-lag", 1.0),
        displacement_m3,
        max_hp,
        static_friction_hp,
        spark_fail_drop,
        cycles,
        idle_rpm,
        max_rpm,
        isfc,
        volumetric_efficiency,
        compression_ratio,
        z_airbox,
        z_throttle,
        ram_air_factor: n("ram-air-factor", 1.0),
        peak_piston_speed_fps,
        stroke_in,
        fmep_dynamic,
        fmep_static,
        starter_rpm: p.numbers.get("starter-rpm").copied().filter(|v| *v >= 0.0).unwrap_or(2.0 * idle_rpm),
        starter_torque: p.numbers.get("starter-torque").copied().filter(|v| *v >= 0.0).unwrap_or(0.4 * max_hp),
        mixture_efficiency: mixture,
        boost: boost(p),
    }
}

/// FGPiston's standard pressure (psf) at `altitude` (ft), its polynomial up to 100,000 ft.
pub fn std_pressure_100k(altitude: f64) -> f64 {
    let a = altitude.min(100_000.0);
    let c = [2116.217, -7.648932746e-2, 1.0925498604e-6, -7.1135726027e-12, 1.7470331356e-17];
    c.iter().rev().fold(0.0, |acc, k| acc * a + k)
}

/// The supercharger of a piston file, as FGPiston's constructor sets it up: a speed with a
/// missing or non-positive rated boost or power, or a rated altitude below the previous
/// speed's, is dropped with the ones after it.
fn boost(p: &PistonAst) -> Option<Boost> {
    const PSI_TO_PA: f64 = 6895.0;
    let n = |k: &str, d: f64| *p.numbers.get(k).unwrap_or(&d);
    let mut speeds = (n("numboostspeeds", 0.0) as usize).min(3);
    let rated_boost: Vec<f64> = (1..=3).map(|i| n(&format!("ratedboost{i}"), 0.0)).collect();
    let rated_power: Vec<f64> = (1..=3).map(|i| n(&format!("ratedpower{i}"), 0.0)).collect();
    let rated_rpm: Vec<f64> = (1..=3).map(|i| n(&format!("ratedrpm{i}"), 2500.0)).collect();
    let rated_alt: Vec<f64> = (1..=3).map(|i| n(&format!("ratedaltitude{i}"), 0.0)).collect();
    let takeoff_boost = n("takeoffboost", 0.0);
    let mut b = Boost {
        speeds: 0,
        manual: n("boostmanual", 0.0) as i64 == 1,
        no_clip: n("boostoverride", 0.0) as i64 == 1,
        takeoff: takeoff_boost > rated_boost[0],
        loss_factor: n("boost-loss-factor", 0.0),
        rated_map: [100_000.0; 3],
        takeoff_map: [100_000.0; 3],
        mul: [1.0; 3],
        rated_rpm: [rated_rpm[0], rated_rpm[1], rated_rpm[2]],
        switch_pressure: [0.0; 2],
        hysteresis: 0.0,
    };
    for i in 0..speeds {
        if rated_boost[i] <= 0.0 || rated_power[i] <= 0.0 || rated_alt[i] < 0.0 || (i > 0 && rated_alt[i] < rated_alt[i - 1]) {
            speeds -= 1;
            break;
        }
        if i + 1 < speeds {
            // No switch altitude is read from the file: JSBSim puts it 1,000 ft above the rating.
            b.switch_pressure[i] = std_pressure_100k(rated_alt[i] + 1000.0) * PSF_TO_PA;
            b.hysteresis = 1000.0;
        }
        b.rated_map[i] = STANDARD_PRESSURE_PA + rated_boost[i] * PSI_TO_PA;
        b.takeoff_map[i] = if b.takeoff { b.rated_map[i] + (takeoff_boost - rated_boost[0]) * PSI_TO_PA } else { b.rated_map[i] };
        b.mul[i] = b.rated_map[i] / (std_pressure_100k(rated_alt[i]) * PSF_TO_PA);
    }
    b.speeds = speeds;
    (speeds > 0).then_some(b)
}

fn kernel_table(t: &PropTableAst) -> KernelTable {
    let f = |v: &[f64]| v.iter().map(|x| *x as f32).collect();
    match t {
        PropTableAst::D1 { keys, values } => KernelTable::D1 { keys: f(keys), values: f(values) },
        PropTableAst::D2 { rows, cols, data } => KernelTable::D2 { rows: f(rows), cols: f(cols), data: f(data) },
    }
}

/// A propeller's parameters; `sense`, `p_factor` and `roll` come from the aircraft's thruster.
pub(super) fn propeller_params(p: &PropellerAst, sense: f64, p_factor: f64, roll: f64) -> PropellerParams {
    let n = |k: &str, d: f64| *p.numbers.get(k).unwrap_or(&d);
    let empty = KernelTable::D1 { keys: vec![0.0], values: vec![0.0] };
    let table = |name: &str| p.tables.get(name).map(kernel_table);
    let max_rpm = p.numbers.get("maxrpm").copied();
    let constant_speed = match p.numbers.get("constspeed") {
        Some(v) => *v as i64 != 0,
        None => max_rpm.is_some(),
    };
    PropellerParams {
        ixx: n("ixx", 0.0),
        diameter: n("diameter", 0.0),
        num_blades: n("numblades", 0.0),
        gear_ratio: n("gearratio", 1.0),
        min_pitch: n("minpitch", 0.0),
        max_pitch: n("maxpitch", 0.0),
        min_rpm: n("minrpm", 0.0),
        max_rpm: max_rpm.unwrap_or(0.0),
        constant_speed,
        reverse_pitch: n("reversepitch", 0.0),
        ct_factor: n("ct_factor", 1.0),
        cp_factor: n("cp_factor", 1.0),
        sense,
        sense_multiplier: if p.version > 1.0 { -1.0 } else { 1.0 },
        p_factor,
        c_thrust: table("C_THRUST").unwrap_or_else(|| empty.clone()),
        c_power: table("C_POWER").unwrap_or(empty),
        ct_mach: table("CT_MACH"),
        cp_mach: table("CP_MACH"),
        roll,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_standard_pressure_polynomial() {
        assert_eq!(std_pressure_100k(0.0), 2116.217);
        // The 1976 atmosphere gives 1760.9 psf at 5,000 ft; the polynomial is FGPiston's.
        assert!((std_pressure_100k(5000.0) - 1760.9).abs() < 1.0, "{}", std_pressure_100k(5000.0));
    }
}
