//! Which slots an op writes ([`for_each_write`]): used by lowering to find what a gated
//! channel must save and restore, and by the op parity test to compare every output.

use crate::fdm::ir::{Op, Slot};

/// Calls `f` with every slot an op writes.
pub fn for_each_write(op: &Op, mut f: impl FnMut(Slot)) {
    match op {
        Op::Copy { out, .. }
        | Op::Un { out, .. }
        | Op::Bin { out, .. }
        | Op::Select { out, .. }
        | Op::Switch { out, .. }
        | Op::Table { out, .. }
        | Op::Clip { out, .. }
        | Op::ClipCyclic { out, .. }
        | Op::Deadband { out, .. }
        | Op::Saturated { out, .. }
        | Op::AngleBetween { out, .. }
        | Op::Quantize { out, .. } => f(*out),
        Op::Interpolate1d(p) => f(p.out),
        Op::Measure(p) => f(p.out),
        Op::Random(p) => f(p.out),
        Op::AeroScale(p) => f(p.out),
        Op::Kinematic(p) => f(p.out),
        Op::WaypointHeading(p) | Op::WaypointDistance(p) => f(p.out),
        Op::Locate { index, frac, .. } => {
            f(*index);
            f(*frac);
        }
        Op::Pid(p) => [p.out, p.integral, p.x1, p.x2].into_iter().for_each(f),
        Op::Lag(p) => [p.out, p.x1, p.y1, p.started].into_iter().for_each(f),
        Op::LeadLag(p) => [p.out, p.x1, p.y1, p.started].into_iter().for_each(f),
        Op::Washout(p) => [p.out, p.x1, p.y1, p.started].into_iter().for_each(f),
        Op::SecondOrder(p) => [p.out, p.x1, p.x2, p.y1, p.y2, p.started].into_iter().for_each(f),
        Op::Actuator(p) => [p.out, p.lag_x1, p.lag_y1, p.last, p.hyst, p.started].into_iter().for_each(f),
        Op::Sensor(p) => [p.out, p.lag_x1, p.lag_y1, p.drift, p.started].into_iter().for_each(f),
        Op::Delay(p) => {
            f(p.out);
            f(p.cursor);
            (0..p.len).for_each(|k| f(p.buffer + k));
        }
        Op::LinkSurface { rad, deg, mag, .. } => {
            f(*rad);
            f(*deg);
            if let Some(m) = mag {
                f(*m);
            }
        }
        Op::GateEval { gate, counter, .. } => {
            f(*gate);
            f(*counter);
        }
        Op::GateSave { shadow, .. } => shadow.iter().copied().for_each(f),
        Op::GateRestore { slots, .. } => slots.iter().copied().for_each(f),
    }
}
