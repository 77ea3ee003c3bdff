//! Everything an executor needs to fly a trial of the task, and nothing of the learner: the
//! model and its start states, what the pilot observes, the controls and action tableau, the
//! envelope that ends a flight, the cost and the shaping discount. The trainer builds one
//! from its configuration; executors (`backend`) see only this and a read-only view of the
//! pilots.

use crate::fdm::ir::Model;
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
    /// Start states (every slot of one instance); a flight names its start by index.
    pub starts: Vec<Vec<f32>>,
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
    /// The world of `task` and `cost` on `model` from `starts`, observed with `observation`'s
    /// ranges and acting through `tableau`.
    pub fn new(
        model: Arc<Model>,
        starts: Vec<Vec<f32>>,
        task: &TaskConfig,
        cost: &CostConfig,
        observation: &ObservationConfig,
        tableau: Vec<Action>,
        shaping_gamma: f64,
    ) -> Self {
        World {
            observer: Observer::new(&model, &observation.ranges),
            controls: Controls::new(&model),
            envelope: Envelope::new(&model, task),
            model,
            starts,
            tableau,
            task: task.clone(),
            cost: cost.clone(),
            shaping_gamma,
        }
    }

    /// The same world flown from other start states.
    pub fn with_starts(&self, starts: Vec<Vec<f32>>) -> Self {
        World { starts, ..self.clone() }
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
