//! The model IR: one aircraft compiled into flat, data-only form.
//!
//! An instance's whole state is a vector of `f32` slots. The first [`b::COUNT`] slots are
//! the built-in properties of [`crate::fdm::props`]; the aircraft's own properties, component
//! states, constants and temporaries follow. The program is a few flat lists of [`Op`]s (no
//! trait objects): the CPU executor interprets each op over a batch of instances, and the GPU
//! backend will emit one WGSL statement per op. The fixed physics (atmosphere, equations of
//! motion, turbine, mass balance, force assembly) reads the parameter structs below.

use crate::fdm::props::b;

/// A slot index.
pub type Slot = u32;

/// Single-argument functions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UnFn {
    Neg,
    Abs,
    Sqrt,
    Exp,
    Ln,
    Log2,
    Log10,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    ToRad,
    ToDeg,
    Floor,
    Ceil,
    /// Truncation toward zero (JSBSim `integer`).
    Integer,
    /// Fractional part, keeping the sign (JSBSim `fraction`).
    Fraction,
    Sign,
    /// Logical not: 1 when the argument is 0, else 0.
    Not,
}

/// Two-argument functions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinFn {
    Add,
    Sub,
    Mul,
    /// Quotient; a zero divisor gives +infinity (JSBSim's HUGE_VAL).
    Div,
    Pow,
    Atan2,
    Min,
    Max,
    /// Floating-point remainder; a zero divisor gives +infinity.
    Fmod,
    /// Integer remainder of the truncated arguments (JSBSim `mod`).
    Mod,
    /// Round `a` to the nearest multiple of `b` (JSBSim `roundmultiple`).
    RoundMultiple,
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
    And,
    Or,
}

/// Integration rule of a `pid` or `integrator` component.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IntegrationRule {
    Rect,
    Trapezoidal,
    AdamsBashforth2,
    AdamsBashforth3,
}

/// One step of the program. Every field named `out` is the slot written; the others are read.
/// `dt_mult` is the channel's execution rate (the component's dt is `dt_mult * frame dt`).
#[derive(Debug, Clone, PartialEq)]
pub enum Op {
    /// out = a.
    Copy { out: Slot, a: Slot },
    /// out = f(a).
    Un { out: Slot, f: UnFn, a: Slot },
    /// out = f(a, b).
    Bin { out: Slot, f: BinFn, a: Slot, b: Slot },
    /// out = if cond != 0 { a } else { b }.
    Select { out: Slot, cond: Slot, a: Slot, b: Slot },
    /// out = args[round(index)] (JSBSim `switch`); an index out of range keeps the last value.
    Switch { out: Slot, index: Slot, args: Vec<Slot> },
    /// Finds x on a breakpoint axis: `index` = interval (0..n-2), `frac` in [0, 1] (clamped
    /// at both ends; NaN gives 0, 0).
    Locate { index: Slot, frac: Slot, x: Slot, axis: u32 },
    /// out = table lookup at located breakpoints (linear, clamped at the ends).
    Table { out: Slot, table: u32 },
    /// out = piecewise-linear interpolation of x over (key, value) pairs, clamped.
    Interpolate1d { out: Slot, x: Slot, keys: Vec<Slot>, values: Vec<Slot> },
    /// out = a random number: Gaussian(mean, sd) when `gaussian`, else uniform in [-1, 1].
    Random { out: Slot, gaussian: bool, mean: f32, stddev: f32, stream: u32 },
    /// out = clamp(a, min, max); when max < min the value is not clipped (JSBSim logs an error).
    Clip { out: Slot, a: Slot, min: Slot, max: Slot },
    /// out = a wrapped into [min, max) (JSBSim `clipto type="cyclic"`).
    ClipCyclic { out: Slot, a: Slot, min: Slot, max: Slot },
    /// Aerosurface scale (see JSBSim FGGain): maps the domain onto the range, times `gain`.
    AeroScale { out: Slot, x: Slot, domain: [f32; 2], range: [f32; 2], zero_centered: bool, gain: Slot },
    /// Deadband of total `width` and slope `gain` outside it.
    Deadband { out: Slot, x: Slot, width: Slot, gain: f32 },
    /// PID (and integrator) with state slots `integral`, `x1` (last input), `x2` (the one before).
    Pid {
        out: Slot,
        x: Slot,
        kp: Slot,
        ki: Slot,
        kd: Slot,
        trigger: Option<Slot>,
        pvdot: Option<Slot>,
        rule: IntegrationRule,
        standard: bool,
        integral: Slot,
        x1: Slot,
        x2: Slot,
        dt_mult: f32,
    },
    /// First-order lag C1/(s + C1), Tustin. State: last input, last output, first-run flag.
    Lag { out: Slot, x: Slot, c1: Slot, x1: Slot, y1: Slot, started: Slot, dt_mult: f32 },
    /// Lead-lag (C1 s + C2)/(C3 s + C4), Tustin.
    LeadLag { out: Slot, x: Slot, c: [Slot; 4], x1: Slot, y1: Slot, started: Slot, dt_mult: f32 },
    /// Washout s/(s + C1), Tustin.
    Washout { out: Slot, x: Slot, c1: Slot, x1: Slot, y1: Slot, started: Slot, dt_mult: f32 },
    /// Second-order filter (C1 s² + C2 s + C3)/(C4 s² + C5 s + C6), Tustin.
    SecondOrder { out: Slot, x: Slot, c: [Slot; 6], x1: Slot, x2: Slot, y1: Slot, y2: Slot, started: Slot, dt_mult: f32 },
    /// Actuator: lag, rate limit, deadband, hysteresis, bias, then (separately) delay and clip.
    Actuator {
        out: Slot,
        x: Slot,
        lag: Option<Slot>,
        rate_incr: Option<Slot>,
        rate_decr: Option<Slot>,
        deadband: f32,
        hysteresis: f32,
        bias: Slot,
        hard_min: Slot,
        hard_max: Slot,
        fail_zero: Slot,
        fail_hardover: Slot,
        fail_stuck: Slot,
        lag_x1: Slot,
        lag_y1: Slot,
        last: Slot,
        hyst: Slot,
        started: Slot,
        dt_mult: f32,
    },
    /// Sets `saturated` to 1 when `a` is at a non-zero clip limit.
    Saturated { out: Slot, a: Slot, min: Slot, max: Slot },
    /// Kinematic: moves `out` (which holds the current position on entry) toward `x` through
    /// detents, at the rate of each segment (`positions[i]`, reached from the previous detent
    /// in `times[i]` s).
    Kinematic { out: Slot, x: Slot, positions: Vec<f32>, times: Vec<f32>, noscale: bool, dt_mult: f32 },
    /// Sensor quantisation (an ADC of `bits` over [min, max]).
    Quantize { out: Slot, a: Slot, q: Quantize },
    /// Sensor: lag, noise, drift, gain, bias (JSBSim FGSensor), in that order; delay and
    /// quantisation follow as their own ops.
    Sensor {
        out: Slot,
        x: Slot,
        lag: Option<f32>,
        noise: Option<SensorNoise>,
        drift_rate: f32,
        bias: f32,
        gain: f32,
        lag_x1: Slot,
        lag_y1: Slot,
        drift: Slot,
        started: Slot,
        stream: u32,
        dt_mult: f32,
    },
    /// Delay line of `len` frames: out = the input of `len` executions ago.
    Delay { out: Slot, a: Slot, buffer: Slot, len: u32, cursor: Slot },
    /// Great-circle initial bearing (rad, [0, 2π)) from (lat1, lon1) to (lat2, lon2), all rad;
    /// `scale` converts the result (1 for rad, 180/π for deg).
    WaypointHeading { out: Slot, lat1: Slot, lon1: Slot, lat2: Slot, lon2: Slot, scale: f32 },
    /// Great-circle distance (ft × `scale`) from (lat1, lon1) to (lat2, lon2) on a sphere of
    /// the WGS-84 radius at the source latitude.
    WaypointDistance { out: Slot, lat1: Slot, lon1: Slot, lat2: Slot, lon2: Slot, scale: f32 },
    /// Signed included angle (rad × `scale`, in (-π, π]) from angle `source` to `target` (rad).
    AngleBetween { out: Slot, source: Slot, target: Slot, scale: f32 },
    /// Keeps rad, deg (and magnitude) of a surface position consistent after a write to `from`.
    LinkSurface { rad: Slot, deg: Slot, mag: Option<Slot>, from_deg: bool },
    /// Channel gate: copies `slots` into `shadow` before a gated channel.
    GateSave { slots: Vec<Slot>, shadow: Vec<Slot> },
    /// Channel gate: where `gate` is 0, restores `slots` from `shadow` after the channel ran.
    GateRestore { gate: Slot, slots: Vec<Slot>, shadow: Vec<Slot> },
    /// gate = (cond != 0 or no cond) and (frame counter `counter` % rate == 0); advances counter.
    GateEval { gate: Slot, cond: Option<Slot>, rate: u32, counter: Slot },
}

/// Noise model of a sensor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorNoise {
    /// Standard deviation (absolute) or fraction (percent = true) of the signal.
    pub variation: f32,
    /// Noise relative to the signal.
    pub percent: bool,
    /// Gaussian noise when true, else uniform.
    pub gaussian: bool,
}

/// Quantisation of a sensor (an ADC of `bits` over [min, max]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quantize {
    pub bits: u32,
    pub min: f32,
    pub max: f32,
}

/// Where an input lies on a breakpoint axis: the slots a [`Op::Locate`] wrote.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Located {
    pub index: Slot,
    pub frac: Slot,
}

/// A lookup table: linear in each dimension and clamped at the ends (JSBSim FGTable). The
/// inputs are located on their axes ([`Model::axes`]) by `Locate` ops before the lookup.
#[derive(Debug, Clone, PartialEq)]
pub enum Table {
    /// One input.
    D1 { row: Located, values: Vec<f32> },
    /// Row and column inputs; `data` is row-major, `rows × cols`.
    D2 { row: Located, col: Located, cols: u32, data: Vec<f32> },
    /// A third input selects (and blends) 2-D sub-tables at ascending breakpoints.
    D3 { page: Located, pages: Vec<Table> },
}

/// The frame an aerodynamic axis or external force is expressed in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Frame {
    Body,
    Stability,
    Wind,
    /// Local NED (external forces only).
    Local,
}

/// The force axis system of an `<aerodynamics>` section.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ForceAxes {
    /// DRAG, SIDE, LIFT: force = (-D, S, -L) in the wind frame.
    LiftDrag,
    /// X, Y, Z as given.
    BodyXyz,
    /// AXIAL, SIDE, NORMAL: force = (-A, S, -N).
    AxialNormal,
}

/// How the aerodynamic sums become body forces and moments.
#[derive(Debug, Clone, PartialEq)]
pub struct Aerodynamics {
    pub force_axes: ForceAxes,
    /// Sum slot of each force axis (in the order of `force_axes`).
    pub force: [Slot; 3],
    /// Frame of each force axis (the axis system's own frame unless `frame=` says otherwise).
    pub force_frame: [Frame; 3],
    /// Sum slot of ROLL, PITCH, YAW.
    pub moment: [Slot; 3],
    /// Frame of each moment axis (body unless `frame=` says otherwise).
    pub moment_frame: [Frame; 3],
    /// Angle-of-attack limits from `<alphalimits>` (rad), used by trim.
    pub alpha_limits: Option<[f32; 2]>,
    /// Stall hysteresis limits from `<hysteresis_limits>` (rad).
    pub hysteresis: Option<[f32; 2]>,
}

/// A point mass of `<mass_balance>`.
#[derive(Debug, Clone, PartialEq)]
pub struct PointMass {
    pub name: String,
    /// Weight slot (lbs; the property inertia/pointmass-weight-lbs[i]).
    pub weight: Slot,
    /// Location slots, structural frame (inches).
    pub location: [Slot; 3],
    /// Inertia of the mass about its own centre (slug*ft², body axes) from its `<form>`.
    pub own_inertia: [[f64; 3]; 3],
}

/// `<mass_balance>` compiled.
#[derive(Debug, Clone, PartialEq)]
pub struct MassBalance {
    /// Empty weight (lbs).
    pub empty_weight: f64,
    /// Empty-weight CG, structural frame (in).
    pub empty_cg: [f64; 3],
    /// Inertia matrix of the empty aircraft about its CG, body axes (slug*ft²), as JSBSim
    /// builds it from ixx..iyz and `negated_crossproduct_inertia`.
    pub base_inertia: [[f64; 3]; 3],
    pub point_masses: Vec<PointMass>,
}

/// A fuel (or oxidizer) tank.
#[derive(Debug, Clone, PartialEq)]
pub struct Tank {
    /// Contents slot (lbs; propulsion/tank[i]/contents-lbs).
    pub contents: Slot,
    /// Capacity (lbs).
    pub capacity: f32,
    /// Unusable fuel (lbs) that stays in the tank.
    pub unusable: f32,
    /// Location, structural frame (in).
    pub location: [f64; 3],
    /// Feed priority (0 = not fed from; 1 is highest).
    pub priority: u32,
}

/// Parameters of a `turbine_engine` (JSBSim FGTurbine); units as in JSBSim (lbf, %, pph).
#[derive(Debug, Clone, PartialEq)]
pub struct TurbineParams {
    pub mil_thrust: f32,
    pub max_thrust: f32,
    pub bypass_ratio: f32,
    pub bleed: f32,
    pub tsfc: f32,
    pub atsfc: f32,
    pub idle_n1: f32,
    pub idle_n2: f32,
    pub max_n1: f32,
    pub max_n2: f32,
    pub augmented: bool,
    pub aug_method: u32,
    pub injected: bool,
    pub injection_time: f32,
    pub injection_n1_inc: f32,
    pub injection_n2_inc: f32,
    pub disable_windmill: bool,
    /// Idle fuel flow, MilThrust^0.2·107 (pph).
    pub idle_fuel_flow: f32,
    /// Slots of the engine's table functions, when given.
    pub idle_thrust_fn: Option<Slot>,
    pub mil_thrust_fn: Option<Slot>,
    pub aug_thrust_fn: Option<Slot>,
    pub injection_fn: Option<Slot>,
    pub n1_spool_up_fn: Option<Slot>,
    pub n1_spool_down_fn: Option<Slot>,
    pub n2_spool_up_fn: Option<Slot>,
    pub n2_spool_down_fn: Option<Slot>,
    /// `tsfc`/`atsfc` given as functions (then used as is, without the N2/temperature law).
    pub tsfc_fn: Option<Slot>,
    pub atsfc_fn: Option<Slot>,
}

/// Per-engine state and output slots.
#[derive(Debug, Clone, PartialEq)]
pub struct EngineSlots {
    pub thrust: Slot,
    pub n1: Slot,
    pub n2: Slot,
    pub fuel_flow_pph: Slot,
    pub fuel_flow_pps: Slot,
    pub fuel_used: Slot,
    pub running: Slot,
    pub starved: Slot,
    pub augmentation: Slot,
    pub injection_cmd: Slot,
    pub injection_timer: Slot,
    pub epr: Slot,
    pub cutoff: Slot,
    pub starter: Slot,
    /// 1 after the first frame with dt > 0 following a trim (JSBSim snaps the spools then).
    pub spooled: Slot,
    pub throttle_cmd: Slot,
    pub throttle_pos: Slot,
    pub reverser_angle: Slot,
    pub pitch_angle: Slot,
    pub yaw_angle: Slot,
}

/// A thruster (only `direct` is supported).
#[derive(Debug, Clone, PartialEq)]
pub struct Thruster {
    /// Location, structural frame (in).
    pub location: [f64; 3],
    /// Orientation roll, pitch, yaw (rad), the initial values of the angle slots.
    pub orient: [f64; 3],
}

/// An engine with its thruster and feed tanks.
#[derive(Debug, Clone, PartialEq)]
pub struct Engine {
    pub name: String,
    pub turbine: TurbineParams,
    pub thruster: Thruster,
    pub feeds: Vec<u32>,
    pub slots: EngineSlots,
}

/// An `<external_reactions>` force: magnitude times a unit direction, at a location.
#[derive(Debug, Clone, PartialEq)]
pub struct ExternalForce {
    pub name: String,
    pub frame: Frame,
    /// Location, structural frame (in).
    pub location: [f64; 3],
    /// Direction slots (normalised at use).
    pub direction: [Slot; 3],
    pub magnitude: Slot,
}

/// Reference geometry from `<metrics>` (ft, ft²; locations in structural inches).
#[derive(Debug, Clone, PartialEq)]
pub struct Metrics {
    pub wing_area: f64,
    pub wing_span: f64,
    pub chord: f64,
    pub wing_incidence: f64,
    pub htail_area: f64,
    pub htail_arm: f64,
    pub vtail_area: f64,
    pub vtail_arm: f64,
    pub aero_rp: [f64; 3],
    pub eyepoint: [f64; 3],
    pub vrp: [f64; 3],
}

/// Per-slot description.
#[derive(Debug, Clone, PartialEq)]
pub struct SlotInfo {
    /// Property name (canonical), or an internal description.
    pub name: String,
    /// Value at load.
    pub init: f32,
    /// A property that controls files and `--record` may address.
    pub public: bool,
    /// A constant (never written after load).
    pub constant: bool,
}

/// One aircraft compiled.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// The aircraft's name (`fdm_config name`).
    pub name: String,
    /// The main file and every engine and system file read.
    pub files: Vec<std::path::PathBuf>,
    pub slots: Vec<SlotInfo>,
    /// Breakpoint axes (ascending keys), shared by tables with the same keys.
    pub axes: Vec<Vec<f32>>,
    pub tables: Vec<Table>,
    /// Systems, autopilot and flight_control channels, in JSBSim's order.
    pub fcs: Vec<Op>,
    /// Functions run by Propulsion before the engines (engine table functions).
    pub propulsion_fns: Vec<Op>,
    /// Aerodynamic functions (pre-functions, then each axis).
    pub aero_fns: Vec<Op>,
    pub aero: Aerodynamics,
    pub mass: MassBalance,
    pub metrics: Metrics,
    pub engines: Vec<Engine>,
    pub tanks: Vec<Tank>,
    pub external: Vec<ExternalForce>,
    /// Sections read but not simulated (e.g. ground reactions), for the user.
    pub notes: Vec<String>,
}

impl Model {
    /// Number of slots per instance.
    pub fn n_slots(&self) -> usize {
        self.slots.len()
    }

    /// The slot of a public property, by name (canonical form accepted).
    pub fn slot(&self, name: &str) -> Option<Slot> {
        let c = crate::fdm::props::canonical(name);
        self.slots.iter().position(|s| s.public && s.name == c).map(|i| i as Slot)
    }

    /// Initial values of all slots (one instance).
    pub fn initial_state(&self) -> Vec<f32> {
        self.slots.iter().map(|s| s.init).collect()
    }

    /// Every slot the fixed kernels read or write through model parameters (engines, tanks,
    /// point masses, external forces, aerodynamic sums), besides the built-ins.
    pub fn kernel_slots(&self) -> Vec<Slot> {
        let mut v: Vec<Slot> = Vec::new();
        v.extend(self.aero.force);
        v.extend(self.aero.moment);
        for pm in &self.mass.point_masses {
            v.push(pm.weight);
            v.extend(pm.location);
        }
        v.extend(self.tanks.iter().map(|t| t.contents));
        for x in &self.external {
            v.push(x.magnitude);
            v.extend(x.direction);
        }
        for e in &self.engines {
            let s = &e.slots;
            v.extend([
                s.thrust,
                s.n1,
                s.n2,
                s.fuel_flow_pph,
                s.fuel_flow_pps,
                s.fuel_used,
                s.running,
                s.starved,
                s.augmentation,
                s.injection_cmd,
                s.injection_timer,
                s.epr,
                s.cutoff,
                s.starter,
                s.spooled,
                s.throttle_cmd,
                s.throttle_pos,
                s.reverser_angle,
                s.pitch_angle,
                s.yaw_angle,
            ]);
            let t = &e.turbine;
            v.extend(
                [
                    t.idle_thrust_fn,
                    t.mil_thrust_fn,
                    t.aug_thrust_fn,
                    t.injection_fn,
                    t.n1_spool_up_fn,
                    t.n1_spool_down_fn,
                    t.n2_spool_up_fn,
                    t.n2_spool_down_fn,
                    t.tsfc_fn,
                    t.atsfc_fn,
                ]
                .into_iter()
                .flatten(),
            );
        }
        v
    }

    /// All ops in execution order (FCS, propulsion functions, aerodynamics functions).
    pub fn all_ops(&self) -> impl Iterator<Item = &Op> {
        self.fcs.iter().chain(self.propulsion_fns.iter()).chain(self.aero_fns.iter())
    }
}

/// Slots every model has at fixed places.
pub const BUILTIN_SLOTS: u32 = b::COUNT;
