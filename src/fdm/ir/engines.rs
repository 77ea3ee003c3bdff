//! The piston engine and the propeller a model carries (JSBSim FGPiston, FGPropeller):
//! their parameters, the small tables the propeller looks up by advance ratio and blade
//! angle, and the slots of their state and properties. Units as JSBSim: SI inside the
//! piston model (Pa, K, m³, kg/s), horsepower out of it; ft, slug·ft², rpm and ft·lbf/s in
//! the propeller.

use super::slot::Slot;

/// A table of a propeller or piston file, looked up inside the fixed kernels (linear,
/// clamped at the ends, as FGTable).
#[derive(Debug, Clone, PartialEq)]
pub enum KernelTable {
    /// One input: ascending `keys`, their `values`.
    D1 { keys: Vec<f32>, values: Vec<f32> },
    /// Row input (advance ratio) and column input (blade angle); `data` is row-major.
    D2 { rows: Vec<f32>, cols: Vec<f32>, data: Vec<f32> },
}

impl KernelTable {
    /// The table at `row` (and `col` for a 2-D table), in f64.
    pub fn value(&self, row: f64, col: f64) -> f64 {
        match self {
            KernelTable::D1 { keys, values } => {
                let (i, f) = locate(keys, row);
                values[i] as f64 + f * (values[i + 1] as f64 - values[i] as f64)
            }
            KernelTable::D2 { rows, cols, data } => {
                let (r, fr) = locate(rows, row);
                let (c, fc) = locate(cols, col);
                let n = cols.len();
                let at = |r: usize, c: usize| data[r * n + c] as f64;
                let lo = at(r, c) + fc * (at(r, c + 1) - at(r, c));
                let hi = at(r + 1, c) + fc * (at(r + 1, c + 1) - at(r + 1, c));
                lo + fr * (hi - lo)
            }
        }
    }
}

/// The interval of `x` on ascending `keys` and the fraction within it, clamped to [0, 1]
/// (one key: its only value).
fn locate(keys: &[f32], x: f64) -> (usize, f64) {
    if keys.len() < 2 {
        return (0, 0.0);
    }
    let mut i = 0;
    while i + 2 < keys.len() && x >= keys[i + 1] as f64 {
        i += 1;
    }
    let (a, b) = (keys[i] as f64, keys[i + 1] as f64);
    (i, ((x - a) / (b - a)).clamp(0.0, 1.0))
}

/// A `<piston_engine>` (JSBSim FGPiston), unboosted; defaults are JSBSim's (a Lycoming
/// O-360, more or less).
#[derive(Debug, Clone, PartialEq)]
pub struct PistonParams {
    /// Manifold pressure at idle and at full throttle (Pa).
    pub min_map_pa: f64,
    pub max_map_pa: f64,
    /// Manifold pressure lag (s; default 1).
    pub map_lag: f64,
    /// Displacement (m³).
    pub displacement_m3: f64,
    /// Rated power (hp; default 200).
    pub max_hp: f64,
    /// Static friction (hp; default 1.5).
    pub static_friction_hp: f64,
    /// Power factor on one magneto (1 − sparkfaildrop).
    pub spark_fail_drop: f64,
    /// Strokes per cycle (default 4).
    pub cycles: f64,
    pub idle_rpm: f64,
    pub max_rpm: f64,
    /// Indicated specific fuel consumption (lbs/hp/hr), from the file or derived as JSBSim does.
    pub isfc: f64,
    pub volumetric_efficiency: f64,
    pub compression_ratio: f64,
    /// Airbox and throttle impedances (dimensionless).
    pub z_airbox: f64,
    pub z_throttle: f64,
    pub ram_air_factor: f64,
    /// Peak mean piston speed (ft/s; default 100) and stroke (in).
    pub peak_piston_speed_fps: f64,
    pub stroke_in: f64,
    /// Friction mean effective pressures (Pa; defaults 18,400 dynamic, 46,500 static).
    pub fmep_dynamic: f64,
    pub fmep_static: f64,
    /// Starter rpm and torque (defaults 2·idle rpm, 0.4·maxhp).
    pub starter_rpm: f64,
    pub starter_torque: f64,
    /// Mixture efficiency against the fuel/air ratio (the file's MIXTURE table or JSBSim's).
    pub mixture_efficiency: KernelTable,
    /// The supercharger, when the engine has one.
    pub boost: Option<Boost>,
}

/// A piston engine's supercharger (FGPiston's boost speeds), derived as its constructor does.
#[derive(Debug, Clone, PartialEq)]
pub struct Boost {
    /// Speeds in use (1 to 3).
    pub speeds: usize,
    /// The speed is set by hand (`propulsion/engine[i]/boost-speed`), else switched by
    /// ambient pressure with a hysteresis.
    pub manual: bool,
    /// No clipping of the manifold pressure to the rated (or take-off) pressure.
    pub no_clip: bool,
    /// Above 0.98 throttle the take-off manifold pressure applies.
    pub takeoff: bool,
    /// Multiplier of the power the supercharger takes (0: free).
    pub loss_factor: f64,
    /// Per speed: rated and take-off manifold pressure (Pa), pressure multiplier, rated rpm.
    pub rated_map: [f64; 3],
    pub takeoff_map: [f64; 3],
    pub mul: [f64; 3],
    pub rated_rpm: [f64; 3],
    /// Ambient pressures (Pa) of the switch to the next speed, and the hysteresis (Pa).
    pub switch_pressure: [f64; 2],
    pub hysteresis: f64,
}

/// A piston engine's state and property slots.
#[derive(Debug, Clone, PartialEq)]
pub struct PistonSlots {
    /// propulsion/engine[i]/map-pa, map-inhg.
    pub map_pa: Slot,
    pub map_inhg: Slot,
    /// The lagged throttle manifold pressure (Pa).
    pub tmap: Slot,
    /// propulsion/engine[i]/power-hp.
    pub power_hp: Slot,
    /// Magneto switch 0..3 (propulsion/magneto_cmd sets every engine's).
    pub magnetos: Slot,
    /// fcs/mixture-cmd-norm[i] and fcs/mixture-pos-norm[i] (FGFCS copies the command to the
    /// position each frame before the channels run).
    pub mixture_cmd: Slot,
    pub mixture_pos: Slot,
    /// propulsion/engine[i]/starter-norm (the starter's gain, default 1).
    pub starter_gain: Slot,
    /// propulsion/engine[i]/boost-speed (0-based) and the air flow of the last frame (m³/s,
    /// for the supercharger's power).
    pub boost_speed: Slot,
    pub v_dot_air: Slot,
}

/// A piston engine compiled.
#[derive(Debug, Clone, PartialEq)]
pub struct Piston {
    pub p: PistonParams,
    pub s: PistonSlots,
}

/// A `<turboprop_engine>` (JSBSim FGTurboProp); defaults are JSBSim's.
#[derive(Debug, Clone, PartialEq)]
pub struct TurbopropParams {
    /// N1 at idle and maximum (%; defaults 30, 100).
    pub idle_n1: f64,
    pub max_n1: f64,
    /// Power limit (hp).
    pub max_power: f64,
    /// Power-specific fuel consumption (lbs/hr/hp).
    pub psfc: f64,
    /// N1's time constant toward idle (s; default 1).
    pub idle_max_delay: f64,
    /// Starting time limit (s; 0 or less: none) and the starter's N1 (%).
    pub max_starting_time: f64,
    pub starter_n1: f64,
    /// The limiter's torque (lbf·ft; 0 or less: no limiter).
    pub ielu_max_torque: f64,
    /// Throttle fraction that ends the beta range, and the reverse power fraction.
    pub beta_range_end: f64,
    pub reverse_max_power: f64,
    /// Power (hp) against engine rpm (rows) and N1 (columns).
    pub power_rpm_n1: KernelTable,
    /// Combustion efficiency against N1 (the file's or JSBSim's default).
    pub combustion_efficiency: KernelTable,
    /// The EnginePowerVC function's slot (a power factor).
    pub power_vc: Slot,
}

/// A turboprop's state and property slots.
#[derive(Debug, Clone, PartialEq)]
pub struct TurbopropSlots {
    /// Phase: 0 off, 1 run, 2 spin-up, 3 start, 4 trim.
    pub phase: Slot,
    /// Fuel cut off (JSBSim's default: true until started).
    pub cutoff: Slot,
    /// propulsion/engine[i]/reverser.
    pub reversed: Slot,
    /// propulsion/engine[i]/power-hp.
    pub power_hp: Slot,
    pub start_time: Slot,
    /// The limiter's last throttle and whether it intervenes (ielu_intervent).
    pub old_throttle: Slot,
    pub ielu_intervent: Slot,
    /// propulsion/engine[i]/combustion_efficiency.
    pub combustion_efficiency: Slot,
}

/// A turboprop compiled.
#[derive(Debug, Clone, PartialEq)]
pub struct Turboprop {
    pub p: TurbopropParams,
    pub s: TurbopropSlots,
}

/// A `<propeller>` thruster (JSBSim FGPropeller); defaults are JSBSim's.
#[derive(Debug, Clone, PartialEq)]
pub struct PropellerParams {
    /// Rotational inertia (slug·ft²).
    pub ixx: f64,
    /// Diameter (ft).
    pub diameter: f64,
    pub num_blades: f64,
    /// Engine rpm per propeller rpm (default 1).
    pub gear_ratio: f64,
    /// Blade angle range (deg); equal for a fixed-pitch propeller.
    pub min_pitch: f64,
    pub max_pitch: f64,
    /// Governed rpm range of a constant-speed propeller.
    pub min_rpm: f64,
    pub max_rpm: f64,
    /// Constant-speed mode (set by `<maxrpm>` or `<constspeed>`).
    pub constant_speed: bool,
    pub reverse_pitch: f64,
    pub ct_factor: f64,
    pub cp_factor: f64,
    /// Rotation sense (±1, from the thruster's `<sense>`) and the sense multiplier of the
    /// gyroscopic moment (−1 for a `version` above 1).
    pub sense: f64,
    pub sense_multiplier: f64,
    /// P-factor (in of thrust-line shift per rad of inflow angle; from `<p_factor>`).
    pub p_factor: f64,
    /// Thrust and power coefficients against J (and the blade angle for variable pitch).
    pub c_thrust: KernelTable,
    pub c_power: KernelTable,
    /// Optional factors against the helical tip Mach number.
    pub ct_mach: Option<KernelTable>,
    pub cp_mach: Option<KernelTable>,
    /// The thruster's roll orientation (rad; pitch and yaw are the engine's angle slots).
    pub roll: f64,
}

/// A propeller's state and property slots (propulsion/engine[i]/…).
#[derive(Debug, Clone, PartialEq)]
pub struct PropellerSlots {
    /// propeller-rpm (the state) and engine-rpm (× gear ratio).
    pub rpm: Slot,
    pub engine_rpm: Slot,
    pub advance_ratio: Slot,
    /// blade-angle (deg; the state of a variable-pitch propeller).
    pub blade_angle: Slot,
    pub thrust_coefficient: Slot,
    pub helical_tip_mach: Slot,
    pub induced_velocity: Slot,
    /// propeller-power-ftlbps (the power the propeller absorbs).
    pub power_required: Slot,
    /// propeller-torque-ftlb.
    pub torque: Slot,
    /// fcs/advance-cmd-norm[i] → fcs/advance-pos-norm[i] and fcs/feather-cmd-norm[i] →
    /// fcs/feather-pos-norm[i] (copied by FGFCS each frame).
    pub advance_cmd: Slot,
    pub advance_pos: Slot,
    pub feather_cmd: Slot,
    pub feather_pos: Slot,
}

/// A propeller compiled.
#[derive(Debug, Clone, PartialEq)]
pub struct Propeller {
    pub p: PropellerParams,
    pub s: PropellerSlots,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_interpolate_and_clamp() {
        let t = KernelTable::D1 { keys: vec![0.0, 1.0, 2.0], values: vec![0.0, 10.0, 30.0] };
        assert_eq!(t.value(0.5, 0.0), 5.0);
        assert_eq!(t.value(1.5, 0.0), 20.0);
        assert_eq!(t.value(-1.0, 0.0), 0.0);
        assert_eq!(t.value(9.0, 0.0), 30.0);
        let t = KernelTable::D2 { rows: vec![0.0, 1.0], cols: vec![10.0, 20.0], data: vec![1.0, 2.0, 3.0, 4.0] };
        assert_eq!(t.value(0.5, 15.0), 2.5);
        assert_eq!(t.value(1.0, 20.0), 4.0);
    }
}

/// An `<electric_engine>` (JSBSim FGElectric): shaft power = rated power × throttle, no fuel.
#[derive(Debug, Clone, PartialEq)]
pub struct Electric {
    /// Rated power (W; `<power>`, default 745.7 W = 1 hp).
    pub power_watts: f64,
    /// propulsion/engine[i]/power-hp.
    pub power_hp: Slot,
}

/// A `<brushless_dc_motor>` (JSBSim 1.3.3's FGBrushLessDCMotor, Drela's three-constant
/// motor) driving a propeller: the voltage follows the throttle, the current the back EMF of
/// the propeller's rpm, the torque the current above the no-load current. Units as JSBSim
/// (V, rpm/V, Ω, A; power in ft·lbf/s).
#[derive(Debug, Clone, PartialEq)]
pub struct Bldc {
    /// Battery voltage at full throttle (V; `<maxvolts>`).
    pub max_volts: f64,
    /// Speed constant Kv (rpm/V; `<velocityconstant>`).
    pub velocity_constant: f64,
    /// Coil resistance (Ω; `<coilresistance>`).
    pub coil_resistance: f64,
    /// Current at no load, which the torque deadband opposes (A; `<noloadcurrent>`).
    pub no_load_current: f64,
    /// propulsion/engine[i]/power-hp and current-amperes.
    pub power_hp: Slot,
    pub current: Slot,
}

impl Bldc {
    /// N·m per ft·lbf as FGBrushLessDCMotor writes it.
    pub const NM_TO_FTLB: f64 = 1.3558;

    /// The shaft power (ft·lbf/s, JSBSim's `EnginePower`), the current (A) and the power
    /// JSBSim reports (hp) at propeller `rpm` and `throttle` (0..1).
    pub fn shaft_power(&self, rpm: f64, throttle: f64) -> (f64, f64, f64) {
        let kv = self.velocity_constant;
        let current = (self.max_volts * throttle - rpm / kv) / self.coil_resistance;
        let per_amp = 60.0 / (2.0 * std::f64::consts::PI * Self::NM_TO_FTLB) / kv;
        let i0 = self.no_load_current;
        let torque = if current >= i0 {
            (current - i0) * per_amp
        } else if current <= -i0 {
            (current + i0) * per_amp
        } else {
            0.0
        };
        let power = 2.0 * std::f64::consts::PI * rpm.max(1e-4) * torque / 60.0;
        (power, current, power / 745.7 * Self::NM_TO_FTLB)
    }
}
