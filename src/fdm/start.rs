//! The one trimmed-start sequence every command, the trainer and the benchmarks use: set the
//! initial properties, apply the initial condition, start the engines, trim (or not), and
//! give the integrators their histories, as JSBSim does before a run.

use crate::error::Error;
use crate::fdm::cpu::Batch;
use crate::fdm::ic::{self, InitialCondition};
use crate::fdm::ir::{Model, Slot};
use crate::fdm::magnetic;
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
/// Initial tank contents above a tank's capacity are the capacity, as JSBSim's
/// `FGTank::SetContents` makes them; negative ones are refused, naming the tank. A trim that
/// fails says the start it failed at (altitude, speed, weight).
pub fn start(model: Arc<Model>, start: &Start) -> Result<(Batch, Option<TrimResult>), Error> {
    let mut one = Batch::new(model.clone(), 1);
    for (slots, v) in &start.init_props {
        for s in slots {
            one.set_all(*s, *v);
        }
    }
    for (i, tank) in model.tanks.iter().enumerate() {
        let contents = one.get(tank.contents, 0);
        if contents < 0.0 {
            return Err(Error::invalid(
                &format!("propulsion/tank[{i}]/contents-lbs"),
                format!("initial contents {contents} lbs: a tank cannot hold less than nothing"),
            ));
        }
        if contents > tank.capacity {
            one.set_all(tank.contents, tank.capacity);
        }
    }
    ic::initialize(&mut one, &start.ic);
    magnetic::set_field(&mut one, 0);
    ic::set_running(&mut one);
    let result = match start.trim {
        Some(mode) => Some(trim::trim(&mut one, 0, &start.ic, mode).map_err(|e| match e {
            Error::Trim(m) => Error::Trim(format!("{m}; the start: {}", describe(&one, &start.ic))),
            other => other,
        })?),
        None => None,
    };
    one.init_histories();
    Ok((one, result))
}

/// A start in words: altitude, speed and weight (what a failed trim most often comes from).
fn describe(one: &Batch, ic: &InitialCondition) -> String {
    let speed = match ic.speed {
        ic::Speed::Mach(m) => format!("Mach {m}"),
        ic::Speed::VcKts(v) => format!("{v} kt calibrated"),
        ic::Speed::VtFps(v) => format!("{v} ft/s true"),
    };
    let weight = one.get(crate::fdm::props::b::WEIGHT, 0);
    let gamma = if ic.gamma_deg != 0.0 { format!(", flight-path angle {}°", ic.gamma_deg) } else { String::new() };
    format!("{} ft, {speed}{gamma}, weight {weight} lbs", ic.altitude_ft)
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
