//! What a flight leaves behind, the learner's only input from an executor: one [`Step`] per
//! decision and the [`Episode`] they make, produced alike by the CPU trial loop
//! ([`super::cpu`]) and the GPU rollout (`gpu::rollout`, within the executors' f32
//! agreement).

use crate::task::observation::N;
use crate::task::termination::End;

/// One decision.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// Scaled observation.
    pub x: [f32; N],
    /// Observation in its units.
    pub raw: [f32; N],
    /// Q-values (empty for a baseline).
    pub q: Vec<f32>,
    /// Hidden activations (empty for a baseline).
    pub hidden: Vec<f32>,
    /// The action taken (an index into the tableau).
    pub action: usize,
    /// Whether the action was an exploratory draw.
    pub explored: bool,
    /// Raw cost of the state the decision led to.
    pub cost: f64,
    /// Shaping term γΦ(s') − Φ(s) plus any capture bonus of s' (reward units, added to the
    /// reward as is; outside the task's return).
    pub shaping: f64,
    /// Altitude after the decision (ft).
    pub h_ft: f32,
    /// Mach after the decision.
    pub mach: f32,
}

/// One flight.
#[derive(Debug, Clone, PartialEq)]
pub struct Episode {
    pub steps: Vec<Step>,
    pub end: End,
    /// Scaled observation of the final state.
    pub final_x: [f32; N],
    /// Q-values of the final state (empty for a baseline).
    pub final_q: Vec<f32>,
    /// The flight's targets (altitude ft, Mach).
    pub target: [f64; 2],
}
