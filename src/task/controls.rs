//! The cockpit controls the agent moves: longitudinal and lateral stick, rudder pedals and
//! throttle (every engine), as JSBSim's normalised commands, kept in their ranges.

use crate::fdm::cpu::Batch;
use crate::fdm::ir::{Model, Slot};
use crate::fdm::props::b;
use crate::task::actions::Action;

/// Slots of the four controls.
#[derive(Debug, Clone, PartialEq)]
pub struct Controls {
    pub elevator: Slot,
    pub aileron: Slot,
    pub rudder: Slot,
    pub throttles: Vec<Slot>,
}

impl Controls {
    pub fn new(model: &Model) -> Self {
        Controls {
            elevator: b::ELEVATOR_CMD,
            aileron: b::AILERON_CMD,
            rudder: b::RUDDER_CMD,
            throttles: model.engines.iter().map(|e| e.slots.throttle_cmd).collect(),
        }
    }

    /// Applies an action's increments to instance `inst`: sticks and pedals in [-1, 1],
    /// throttle in [0, 1].
    pub fn apply(&self, batch: &mut Batch, inst: usize, a: &Action) {
        let step = |batch: &mut Batch, s: Slot, d: f32, lo: f32, hi: f32| {
            if d != 0.0 {
                let v = (batch.get(s, inst) + d).clamp(lo, hi);
                batch.set(s, inst, v);
            }
        };
        step(batch, self.elevator, a.d_long, -1.0, 1.0);
        step(batch, self.aileron, a.d_lat, -1.0, 1.0);
        step(batch, self.rudder, a.d_rp, -1.0, 1.0);
        for &t in &self.throttles {
            step(batch, t, a.d_thr, 0.0, 1.0);
        }
    }
}
