//! The one trimmed-start sequence every command, the trainer and the benchmarks use: set the
//! initial properties, apply the initial condition, start the engines, trim (or not), and
//! give the integrators their histories, as JSBSim does before a run.

use crate::error::Error;
use crate::fdm::cpu::Batch;
use crate::fdm::ic::{self, InitialCondition};
use crate::fdm::ir::{Model, Slot};
use crate::fdm::trim::{self, TrimMode, TrimResult};
use std::sync::Arc;

/// How an aircraft starts.
#[derive(Debug, Clone, PartialEq)]
pub struct Start {
    /// The initial condition (altitude, speed, attitude, position).
    pub ic: InitialCondition,
    /// Values written before anything runs, each to every slot a property reaches (see
    /// [`crate::fdm::inputs::writable_slots`]; default: none).
    pub init_props: Vec<(Vec<Slot>, f32)>,
    /// The trim, or none to fly from the initialised state (default: full trim).
    pub trim: Option<TrimMode>,
}

impl Start {
    /// A full trim at `ic` with no initial properties.
    pub fn trimmed(ic: InitialCondition) -> Self {
        Start { ic, init_props: vec![], trim: Some(TrimMode::Full) }
    }
}

/// A one-instance batch of `model` at `start`, and the trim's result (None untrimmed).
pub fn start(model: Arc<Model>, start: &Start) -> Result<(Batch, Option<TrimResult>), Error> {
    let mut one = Batch::new(model, 1);
    for (slots, v) in &start.init_props {
        for s in slots {
            one.set_all(*s, *v);
        }
    }
    ic::initialize(&mut one, &start.ic);
    ic::set_running(&mut one);
    let result = match start.trim {
        Some(mode) => Some(trim::trim(&mut one, 0, &start.ic, mode)?),
        None => None,
    };
    one.init_histories();
    Ok((one, result))
}

/// The instance state (every slot) of `model` at `start`.
pub fn start_state(model: &Arc<Model>, s: &Start) -> Result<Vec<f32>, Error> {
    Ok(start(model.clone(), s)?.0.lane_state(0))
}

/// `n` instances of `model`, each at the same state `state`.
pub fn replicate(model: Arc<Model>, state: &[f32], n: usize) -> Batch {
    let mut batch = Batch::new(model, n);
    for i in 0..n {
        batch.set_lane_state(i, state);
    }
    batch
}
