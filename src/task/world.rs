//! Everything an executor needs to fly a trial of the task, and nothing of the learner: the
//! model and its start states, what the pilot observes, the controls and action tableau, the
//! envelope that ends a flight, the cost and the shaping discount. The trainer builds one
//! from its configuration; executors (`backend`) see only this and a read-only view of the
//! pilots.

use crate::fdm::ir::Model;
use crate::fdm::props::b;
use crate::task::actions::Action;
use crate::task::config::{CostConfig, ObservationConfig, TaskConfig};
use crate::task::controls::Controls;
use crate::task::observation::Observer;
use crate::task::termination::Envelope;
use std::sync::Arc;

/// One task on one aircraft.
#[derive(Debug, Clone)]
pub struct World {
    pub model: Arc<Model>,
    /// Start states (every slot of one instance); a flight names its start by index. Each
    /// carries its targets in the `ftma/task/target-*` slots.
    pub starts: Vec<Vec<f32>>,
    /// The (altitude ft, Mach) targets of each start (what its target slots hold, in f64 for
    /// the CPU's cost).
    pub targets: Vec<[f64; 2]>,
    pub observer: Observer,
    pub controls: Controls,
    pub envelope: Envelope,
    pub tableau: Vec<Action>,
    pub task: TaskConfig,
    pub cost: CostConfig,
    /// Discount γ of the shaping term γΦ(s') − Φ(s) (the learner's; unused at zero shaping
    /// weight).
    pub shaping_gamma: f64,
}

impl World {
    /// The world of `task` and `cost` on `model` from `starts` (to the task's targets),
    /// observed with `observation`'s inputs and ranges and acting through `tableau`.
    pub fn new(
        model: Arc<Model>,
        starts: Vec<Vec<f32>>,
        task: &TaskConfig,
        cost: &CostConfig,
        observation: &ObservationConfig,
        tableau: Vec<Action>,
        shaping_gamma: f64,
    ) -> Self {
        let targets = vec![[task.target_altitude_ft, task.target_mach]; starts.len()];
        World {
            observer: Observer::new(&model, &observation.inputs, &observation.ranges),
            controls: Controls::new(&model),
            envelope: Envelope::new(&model, task),
            model,
            starts: stamped(starts, &targets),
            targets,
            tableau,
            task: task.clone(),
            cost: cost.clone(),
            shaping_gamma,
        }
    }

    /// The same world flown from other start states, to the task's targets.
    pub fn with_starts(&self, starts: Vec<Vec<f32>>) -> Self {
        let targets = vec![[self.task.target_altitude_ft, self.task.target_mach]; starts.len()];
        self.with_pairs(starts, targets)
    }

    /// The same world flown from other start states, start `i` to `targets[i]` (altitude ft,
    /// Mach).
    pub fn with_pairs(&self, starts: Vec<Vec<f32>>, targets: Vec<[f64; 2]>) -> Self {
        World { starts: stamped(starts, &targets), targets, ..self.clone() }
    }

    /// Frames per decision at 120 Hz.
    pub fn frames_per_decision(&self) -> usize {
        self.task.frames_per_decision()
    }

    /// Decisions per trial.
    pub fn steps_per_trial(&self) -> usize {
        self.task.steps_per_trial()
    }

    /// Seconds per decision.
    pub fn decision_dt(&self) -> f64 {
        self.task.decision_dt()
    }
}

/// `starts` with each one's target slots set to its target.
fn stamped(mut starts: Vec<Vec<f32>>, targets: &[[f64; 2]]) -> Vec<Vec<f32>> {
    for (s, t) in starts.iter_mut().zip(targets) {
        s[b::TARGET_H as usize] = t[0] as f32;
        s[b::TARGET_M as usize] = t[1] as f32;
    }
    starts
}
