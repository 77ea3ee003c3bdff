//! The parsed flight-control types: parameters, switch tests, clips, delays, noise, the
//! component kinds, components, channels and blocks.

use super::super::function::{FunctionAst, PropRef, TableAst};
use super::super::xml::Loc;
use crate::fdm::ir::IntegrationRule;

/// A parameter value: a number, or a property with an optional leading '-'.
#[derive(Debug, Clone, PartialEq)]
pub enum Param {
    Const(f64),
    Prop(PropRef),
}

/// Comparison in a switch condition.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cmp {
    Eq,
    Ne,
    Lt,
    Le,
    Gt,
    Ge,
}

/// A switch test: a condition, or a group of tests joined by AND/OR.
#[derive(Debug, Clone, PartialEq)]
pub enum Test {
    Cond { a: PropRef, cmp: Cmp, b: Param },
    Group { or: bool, items: Vec<Test> },
}

/// `<clipto>`.
#[derive(Debug, Clone, PartialEq)]
pub struct Clip {
    pub min: Param,
    pub max: Param,
    pub cyclic: bool,
}

/// `<delay>`: a length in frames (`type="frames"`), or in seconds (`type="time"` or no type,
/// as in JSBSim; converted with the channel's dt, rounded down).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DelaySpec {
    pub value: f64,
    pub seconds: bool,
}

/// Sensor noise spec.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Noise {
    pub variation: f64,
    pub percent: bool,
    pub gaussian: bool,
}

/// What a sensor measures before its degradations.
#[derive(Debug, Clone, PartialEq)]
pub enum Measured {
    /// `<sensor>`: its `<input>`.
    Input(Param),
    /// `<accelerometer>`: the specific force (ft/s²) at `location` (structural frame, in),
    /// along `row` (the sensor axis in body axes).
    Accel { location: [f64; 3], row: [f64; 3] },
    /// `<gyro>`: the inertial body rates (rad/s) along `row`.
    Gyro { row: [f64; 3] },
    /// `<magnetometer>`: the Earth's magnetic field (nT) along `row`.
    Mag { row: [f64; 3] },
}

/// What a component computes.
#[derive(Debug, Clone, PartialEq)]
pub enum Kind {
    Summer {
        inputs: Vec<Param>,
        bias: f64,
    },
    PureGain {
        input: Param,
        gain: Param,
    },
    ScheduledGain {
        input: Param,
        gain: Param,
        table: TableAst,
    },
    AeroScale {
        input: Param,
        gain: Param,
        domain: [f64; 2],
        range: [f64; 2],
        zero_centered: bool,
    },
    Switch {
        default: Option<Param>,
        tests: Vec<(Test, Param)>,
    },
    Kinematic {
        input: Param,
        positions: Vec<f64>,
        times: Vec<f64>,
        noscale: bool,
    },
    Pid {
        input: Param,
        kp: Param,
        ki: Param,
        kd: Param,
        trigger: Option<Param>,
        pvdot: Option<Param>,
        rule: IntegrationRule,
        standard: bool,
    },
    Lag {
        input: Param,
        c1: Param,
    },
    LeadLag {
        input: Param,
        c: [Param; 4],
    },
    Washout {
        input: Param,
        c1: Param,
    },
    SecondOrder {
        input: Param,
        c: [Param; 6],
    },
    Actuator {
        input: Param,
        lag: Option<Param>,
        rate_incr: Option<Param>,
        rate_decr: Option<Param>,
        deadband: f64,
        hysteresis: f64,
        bias: f64,
    },
    FcsFunction {
        input: Option<Param>,
        function: FunctionAst,
    },
    Deadband {
        input: Param,
        width: Param,
        gain: f64,
    },
    /// `waypoint_heading` (heading = true) or `waypoint_distance`: inputs scaled to rad by
    /// `input_scale`, output scaled by `scale` (rad→deg or ft→m).
    Waypoint {
        heading: bool,
        target: [Param; 2],
        source: [Param; 2],
        input_scale: [f64; 4],
        scale: f64,
    },
    /// `angle`: included angle from source to target, inputs scaled to rad.
    Angle {
        source: Param,
        target: Param,
        input_scale: [f64; 2],
        scale: f64,
    },
    Sensor {
        measured: Measured,
        lag: Option<f64>,
        noise: Option<Noise>,
        drift_rate: f64,
        bias: f64,
        gain: f64,
        quantize: Option<(u32, f64, f64)>,
    },
}

/// One component.
#[derive(Debug, Clone, PartialEq)]
pub struct Component {
    /// The property it writes (canonical).
    pub name: String,
    /// Further `<output>` properties.
    pub outputs: Vec<String>,
    pub clip: Option<Clip>,
    pub delay: Option<DelaySpec>,
    pub kind: Kind,
    pub loc: Loc,
}

/// A channel.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    pub name: String,
    pub rate: u32,
    pub execute: Option<PropRef>,
    pub components: Vec<Component>,
    pub loc: Loc,
}

/// A declared property with its initial value.
#[derive(Debug, Clone, PartialEq)]
pub struct Declared {
    pub name: String,
    pub value: f64,
    pub loc: Loc,
}

/// One `<system>`, `<autopilot>` or `<flight_control>` block.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Block {
    pub declared: Vec<Declared>,
    pub functions: Vec<FunctionAst>,
    pub channels: Vec<Channel>,
}
