//! The program of the model IR: the [`Op`] enum (one step, slot indices only), the
//! functions of `Un`/`Bin`, and the named structs of the larger stateless ops
//! ([`Interpolate1d`], [`Random`], [`AeroScale`], [`Waypoint`]). The stateful components
//! (filters, PID, actuator, sensor, kinematic, delay) are in [`super::filters`].

use super::filters::{Actuator, Delay, Kinematic, Lag, LeadLag, Pid, Quantize, SecondOrder, Sensor, Washout};
use super::measure::Measure;
use super::slot::Slot;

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
    Interpolate1d(Interpolate1d),
    /// out = a random number: Gaussian(mean, sd) when `gaussian`, else uniform in [-1, 1].
    Random(Random),
    /// out = clamp(a, min, max); when max < min the value is not clipped (JSBSim logs an error).
    Clip { out: Slot, a: Slot, min: Slot, max: Slot },
    /// out = a wrapped into [min, max) (JSBSim `clipto type="cyclic"`).
    ClipCyclic { out: Slot, a: Slot, min: Slot, max: Slot },
    /// Aerosurface scale (see JSBSim FGGain): maps the domain onto the range, times `gain`.
    AeroScale(AeroScale),
    /// Deadband of total `width` and slope `gain` outside it.
    Deadband { out: Slot, x: Slot, width: Slot, gain: f32 },
    /// PID (and integrator) with state slots `integral`, `x1` (last input), `x2` (the one before).
    Pid(Pid),
    /// First-order lag C1/(s + C1), Tustin. State: last input, last output, first-run flag.
    Lag(Lag),
    /// Lead-lag (C1 s + C2)/(C3 s + C4), Tustin.
    LeadLag(LeadLag),
    /// Washout s/(s + C1), Tustin.
    Washout(Washout),
    /// Second-order filter (C1 s² + C2 s + C3)/(C4 s² + C5 s + C6), Tustin.
    SecondOrder(SecondOrder),
    /// Actuator: lag, rate limit, deadband, hysteresis, bias, then (separately) delay and clip.
    Actuator(Actuator),
    /// Sets `saturated` to 1 when `a` is at a non-zero clip limit.
    Saturated { out: Slot, a: Slot, min: Slot, max: Slot },
    /// Kinematic: moves `out` (which holds the current position on entry) toward `x` through
    /// detents, at the rate of each segment.
    Kinematic(Kinematic),
    /// Sensor quantisation (an ADC of `bits` over [min, max]).
    Quantize { out: Slot, a: Slot, q: Quantize },
    /// Sensor: lag, noise, drift, gain, bias (JSBSim FGSensor), in that order; delay and
    /// quantisation follow as their own ops.
    Sensor(Sensor),
    /// A dedicated sensor's measurement: one axis of a body vector (accelerometer, gyro,
    /// magnetometer), the input of its [`Op::Sensor`].
    Measure(Measure),
    /// Delay line of `len` frames: out = the input of `len` executions ago.
    Delay(Delay),
    /// Great-circle initial bearing (rad, [0, 2π)) from (lat1, lon1) to (lat2, lon2), all rad;
    /// `scale` converts the result (1 for rad, 180/π for deg).
    WaypointHeading(Waypoint),
    /// Great-circle distance (ft × `scale`) from (lat1, lon1) to (lat2, lon2) on a sphere of
    /// the WGS-84 radius at the source latitude.
    WaypointDistance(Waypoint),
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

/// [`Op::Interpolate1d`]: piecewise-linear interpolation of `x` over (key, value) pairs,
/// clamped at both ends (JSBSim `interpolate1d`).
#[derive(Debug, Clone, PartialEq)]
pub struct Interpolate1d {
    /// The slot written.
    pub out: Slot,
    /// The input.
    pub x: Slot,
    /// Breakpoint slots, ascending at run time.
    pub keys: Vec<Slot>,
    /// Value slots, one per key.
    pub values: Vec<Slot>,
}

/// [`Op::Random`]: a counter-based random number (per instance, frame and stream).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Random {
    /// The slot written.
    pub out: Slot,
    /// Gaussian(mean, stddev) when true, else uniform in [-1, 1].
    pub gaussian: bool,
    /// Mean of the Gaussian.
    pub mean: f32,
    /// Standard deviation of the Gaussian.
    pub stddev: f32,
    /// The stream of this draw (one per random function or noisy sensor of the model).
    pub stream: u32,
}

/// [`Op::AeroScale`]: aerosurface scale (see JSBSim FGGain): maps the domain onto the
/// range, times `gain`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AeroScale {
    /// The slot written.
    pub out: Slot,
    /// The input.
    pub x: Slot,
    /// Input domain [min, max].
    pub domain: [f32; 2],
    /// Output range [min, max].
    pub range: [f32; 2],
    /// Zero maps to zero: each half of the domain scales onto its half of the range.
    pub zero_centered: bool,
    /// Gain slot (multiplies the scaled value).
    pub gain: Slot,
}

/// [`Op::WaypointHeading`] and [`Op::WaypointDistance`]: from the source (lat1, lon1) to
/// the target (lat2, lon2), all in rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Waypoint {
    /// The slot written.
    pub out: Slot,
    /// Source latitude (rad).
    pub lat1: Slot,
    /// Source longitude (rad).
    pub lon1: Slot,
    /// Target latitude (rad).
    pub lat2: Slot,
    /// Target longitude (rad).
    pub lon2: Slot,
    /// Converts the result: bearing 1 for rad, 180/π for deg; distance 1 for ft, 0.3048 for m.
    pub scale: f32,
}
