//! The stateful flight-control components of the IR, one named struct per [`super::Op`]
//! variant: PID/integrator, lag, lead-lag, washout, second-order filter, actuator, sensor
//! (with its noise and quantisation), kinematic and delay line. Every `Slot` field is read
//! unless its doc says it is written; state slots are read and written. `dt_mult` is the
//! channel's execution rate (the component's dt is `dt_mult * frame dt`).

use super::slot::Slot;

/// Integration rule of a `pid` or `integrator` component.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IntegrationRule {
    Rect,
    Trapezoidal,
    AdamsBashforth2,
    AdamsBashforth3,
}

/// PID (and integrator) with state slots `integral`, `x1` (last input), `x2` (the one before).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pid {
    /// The slot written.
    pub out: Slot,
    /// The input (the process variable or error).
    pub x: Slot,
    /// Proportional gain.
    pub kp: Slot,
    /// Integral gain (an `integrator`'s c1).
    pub ki: Slot,
    /// Derivative gain.
    pub kd: Slot,
    /// Integrator trigger: integrates while |trigger| < 1e-6, resets the integral when < 0.
    pub trigger: Option<Slot>,
    /// The input's derivative, when given (else the difference of the last two inputs / dt).
    pub pvdot: Option<Slot>,
    /// How the integral accumulates.
    pub rule: IntegrationRule,
    /// `type="standard"`: out = kp·(x + integral + kd·d); else kp·x + integral + kd·d.
    pub standard: bool,
    /// Integrator state (the property `<name>/initial-integrator-value`).
    pub integral: Slot,
    /// State: last input.
    pub x1: Slot,
    /// State: the input before that.
    pub x2: Slot,
    /// The channel's execution rate.
    pub dt_mult: f32,
}

/// First-order lag C1/(s + C1), Tustin. State: last input, last output, first-run flag.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lag {
    /// The slot written.
    pub out: Slot,
    /// The input.
    pub x: Slot,
    /// C1 (rad/s).
    pub c1: Slot,
    /// State: last input.
    pub x1: Slot,
    /// State: last output.
    pub y1: Slot,
    /// State: 1 once the filter has run (the first run outputs 0).
    pub started: Slot,
    /// The channel's execution rate.
    pub dt_mult: f32,
}

/// Lead-lag (C1 s + C2)/(C3 s + C4), Tustin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeadLag {
    /// The slot written.
    pub out: Slot,
    /// The input.
    pub x: Slot,
    /// C1..C4.
    pub c: [Slot; 4],
    /// State: last input.
    pub x1: Slot,
    /// State: last output.
    pub y1: Slot,
    /// State: 1 once the filter has run (the first run outputs 0).
    pub started: Slot,
    /// The channel's execution rate.
    pub dt_mult: f32,
}

/// Washout s/(s + C1), Tustin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Washout {
    /// The slot written.
    pub out: Slot,
    /// The input.
    pub x: Slot,
    /// C1 (rad/s).
    pub c1: Slot,
    /// State: last input.
    pub x1: Slot,
    /// State: last output.
    pub y1: Slot,
    /// State: 1 once the filter has run (the first run outputs 0).
    pub started: Slot,
    /// The channel's execution rate.
    pub dt_mult: f32,
}

/// Second-order filter (C1 s² + C2 s + C3)/(C4 s² + C5 s + C6), Tustin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SecondOrder {
    /// The slot written.
    pub out: Slot,
    /// The input.
    pub x: Slot,
    /// C1..C6.
    pub c: [Slot; 6],
    /// State: last input.
    pub x1: Slot,
    /// State: the input before that.
    pub x2: Slot,
    /// State: last output.
    pub y1: Slot,
    /// State: the output before that.
    pub y2: Slot,
    /// State: 1 once the filter has run (the first run outputs 0).
    pub started: Slot,
    /// The channel's execution rate.
    pub dt_mult: f32,
}

/// Actuator: lag, rate limit, deadband, hysteresis, bias, then (separately) delay and clip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuator {
    /// The slot written.
    pub out: Slot,
    /// The input (the command).
    pub x: Slot,
    /// Lag C1 (rad/s), when given; 0 means no lag.
    pub lag: Option<Slot>,
    /// Rate limit when increasing (units/s), when given.
    pub rate_incr: Option<Slot>,
    /// Rate limit when decreasing (units/s), when given.
    pub rate_decr: Option<Slot>,
    /// Deadband width (0: none).
    pub deadband: f32,
    /// Hysteresis width (0: none).
    pub hysteresis: f32,
    /// Bias added last (a constant slot).
    pub bias: Slot,
    /// Hard-over position when the input is negative (the clip minimum, else -1).
    pub hard_min: Slot,
    /// Hard-over position otherwise (the clip maximum, else 1).
    pub hard_max: Slot,
    /// Malfunction `<name>/malfunction/fail_zero`: the input is taken as 0.
    pub fail_zero: Slot,
    /// Malfunction `<name>/malfunction/fail_hardover`: the input goes to a hard-over limit.
    pub fail_hardover: Slot,
    /// Malfunction `<name>/malfunction/fail_stuck`: the output holds its last value.
    pub fail_stuck: Slot,
    /// State: the lag's last input.
    pub lag_x1: Slot,
    /// State: the lag's last output.
    pub lag_y1: Slot,
    /// State: last output (for the rate limit and a stuck actuator).
    pub last: Slot,
    /// State: the hysteresis output.
    pub hyst: Slot,
    /// State: 1 once the actuator has run (the first run skips lag, rate limit, hysteresis).
    pub started: Slot,
    /// The channel's execution rate.
    pub dt_mult: f32,
}

/// Kinematic: moves `out` (which holds the current position on entry) toward `x` through
/// detents, at the rate of each segment (`positions[i]`, reached from the previous detent
/// in `times[i]` s).
#[derive(Debug, Clone, PartialEq)]
pub struct Kinematic {
    /// The position: read as the current one, then written.
    pub out: Slot,
    /// The command (normalised unless `noscale`).
    pub x: Slot,
    /// Detent positions, ascending.
    pub positions: Vec<f32>,
    /// Time (s) to reach each detent from the previous one (`times[0]` is unused).
    pub times: Vec<f32>,
    /// The command is a position (else it is scaled by the last detent).
    pub noscale: bool,
    /// The channel's execution rate.
    pub dt_mult: f32,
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

/// Sensor: lag, noise, drift, gain, bias (JSBSim FGSensor), in that order; delay and
/// quantisation follow as their own ops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sensor {
    /// The slot written.
    pub out: Slot,
    /// The input (the measured property).
    pub x: Slot,
    /// Lag C1 (rad/s), when given.
    pub lag: Option<f32>,
    /// Noise, when given.
    pub noise: Option<SensorNoise>,
    /// Drift rate (units/s; 0: none).
    pub drift_rate: f32,
    /// Bias added last.
    pub bias: f32,
    /// Gain (applied before the bias).
    pub gain: f32,
    /// State: the lag's last input.
    pub lag_x1: Slot,
    /// State: the lag's last output.
    pub lag_y1: Slot,
    /// State: the accumulated drift.
    pub drift: Slot,
    /// State: 1 once the sensor has run (the first run skips the lag).
    pub started: Slot,
    /// Random stream of the noise.
    pub stream: u32,
    /// The channel's execution rate.
    pub dt_mult: f32,
}

/// Delay line of `len` frames: out = the input of `len` executions ago.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Delay {
    /// The slot written.
    pub out: Slot,
    /// The input.
    pub a: Slot,
    /// State: the first of `len` consecutive buffer slots.
    pub buffer: Slot,
    /// Length of the line (executions, ≥ 1).
    pub len: u32,
    /// State: the buffer position written next.
    pub cursor: Slot,
}
