//! The task's own parameters: the maneuver and its ends ([`TaskConfig`]), the immediate
//! cost ([`CostConfig`]) and the observation scaling ([`ObservationConfig`]). They are
//! sections of the training configuration (`[task]`, `[cost]`, `[observation]`) but belong
//! here, below it, so the task reads no training setting.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The maneuver (seed paper §3) and when a trial ends.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TaskConfig {
    /// Start altitude (ft; default: 8,000).
    pub start_altitude_ft: f64,
    /// Start Mach number (default: 0.6).
    pub start_mach: f64,
    /// Target altitude H* (ft; default: 10,000).
    pub target_altitude_ft: f64,
    /// Target Mach number M* (default: 0.65).
    pub target_mach: f64,
    /// Trial length (s; default: 120).
    pub trial_seconds: f64,
    /// Decisions per second (Hz; default: 10, i.e. 12 frames at 120 Hz per decision).
    pub decision_hz: f64,
    /// A trial ends as a crash below this altitude (ft; default: 1,000, well before any part
    /// of the aircraft can touch the ground, so the terminal cost comes from flight).
    pub crash_altitude_ft: f64,
    /// A trial ends as a departure above this altitude (ft; default: 30,000).
    pub ceiling_ft: f64,
    /// Angle-of-attack limits (deg), intersected with the aerodynamic tables' range
    /// (default: [-10, 30]).
    pub alpha_limits_deg: [f64; 2],
    /// Sideslip limit |β| (deg; default: 20).
    pub beta_limit_deg: f64,
    /// Mach limits, intersected with the tables' range (default: [0.2, 1.5]).
    pub mach_limits: [f64; 2],
    /// Capture tolerance on altitude for the "within tolerance" metrics (ft; default: 100).
    pub capture_altitude_ft: f64,
    /// Capture tolerance on Mach (default: 0.005).
    pub capture_mach: f64,
}

impl Default for TaskConfig {
    fn default() -> Self {
        TaskConfig {
            start_altitude_ft: 8000.0,
            start_mach: 0.6,
            target_altitude_ft: 10_000.0,
            target_mach: 0.65,
            trial_seconds: 120.0,
            decision_hz: 10.0,
            crash_altitude_ft: 1000.0,
            ceiling_ft: 30_000.0,
            alpha_limits_deg: [-10.0, 30.0],
            beta_limit_deg: 20.0,
            mach_limits: [0.2, 1.5],
            capture_altitude_ft: 100.0,
            capture_mach: 0.005,
        }
    }
}

/// The immediate cost (seed paper Table 3, both terms as cost) and its options.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CostConfig {
    /// Which cost (default: "table3"); see [`CostKind`].
    pub kind: CostKind,
    /// Altitude gain G_H (default: 8, Table 3).
    pub g_h: f64,
    /// Altitude tolerance H_tol (ft; default: 100, Table 3).
    pub h_tol_ft: f64,
    /// Mach gain |G_M| (default: 16, Table 3's −16 taken as a cost).
    pub g_m: f64,
    /// Mach tolerance M_tol (default: 0.001, Table 3).
    pub m_tol: f64,
    /// Lookahead of the momentum cost (s; default: 10).
    pub lookahead_s: f64,
    /// Weight of the integral term (1/s; default: 0.05).
    pub integral_gain: f64,
    /// Time for the waypoint target to move from start to goal (s; default: 60).
    pub waypoint_seconds: f64,
    /// Potential-based shaping γΦ(s') − Φ(s) with Φ = −`shaping_weight` × the normalised
    /// distance to the goal in altitude and energy height (Ng, Harada & Russell 1999; leaves
    /// the optimal policy unchanged) (default: 0, off).
    pub shaping_weight: f64,
    /// Lookahead τ of the shaping potential (s; default: 0, the distances of the state
    /// itself): with τ > 0, Φ measures the distances of the state predicted τ ahead from its
    /// altitude and energy rates, so a control input that turns the rates toward the goal is
    /// rewarded at once (still potential-based: the optimal policy is unchanged).
    pub shaping_lookahead_s: f64,
    /// Weight of a Mach term in the shaping potential, per `m_tol` of (predicted) Mach error
    /// against the altitude and energy terms' per `h_tol_ft` (default: 0, none: the energy
    /// term alone carries the speed, so a state low and fast by the same energy looks
    /// finished).
    pub shaping_mach_weight: f64,
    /// Reward (in reward units, not cost) added for each decision that ends inside the
    /// capture tolerances of both targets (`task.capture_altitude_ft`, `task.capture_mach`);
    /// not potential-based, so it may change the optimal policy (toward the evaluation's
    /// own success criterion). Carried with the shaping term, outside the task's return
    /// (default: 0, none).
    pub capture_bonus: f64,
    /// The capture bonus is paid inside this fraction of the capture tolerances (default:
    /// 1, the tolerances themselves; below 1 it asks for a margin inside them).
    pub capture_bonus_fraction: f64,
}

impl Default for CostConfig {
    fn default() -> Self {
        CostConfig {
            kind: CostKind::Table3,
            g_h: 8.0,
            h_tol_ft: 100.0,
            g_m: 16.0,
            m_tol: 0.001,
            lookahead_s: 10.0,
            integral_gain: 0.05,
            waypoint_seconds: 60.0,
            shaping_weight: 0.0,
            shaping_lookahead_s: 0.0,
            shaping_mach_weight: 0.0,
            capture_bonus: 0.0,
            capture_bonus_fraction: 1.0,
        }
    }
}

/// The policy's 16 inputs and their scaling to [-1, 1]: ranges per variable (defaults in
/// [`crate::task::observation::VARIABLES`] and `TARGET_VARIABLES`), overridable per aircraft.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ObservationConfig {
    /// The 16 inputs by name, in order (default: the seed paper's 16 variables). Besides
    /// those: `h_err_ft` (H − H*, ft), `mach_err` (M − M*), `h_target_ft`, `mach_target`.
    pub inputs: Vec<String>,
    /// Range overrides, by variable name (e.g. `h_ft = [0, 20000]`).
    pub ranges: BTreeMap<String, [f64; 2]>,
}

impl Default for ObservationConfig {
    fn default() -> Self {
        ObservationConfig { inputs: crate::task::observation::paper_inputs(), ranges: BTreeMap::new() }
    }
}

impl ObservationConfig {
    /// Whether the inputs include the targets' errors or the targets (a policy that can fly
    /// other targets than it trained on).
    pub fn sees_targets(&self) -> bool {
        self.inputs.iter().any(|n| crate::task::observation::TARGET_VARIABLES.iter().any(|v| v.name == n))
    }
}

/// The immediate cost's form (`cost.kind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CostKind {
    /// The seed paper's Table 3: the distance to the target.
    Table3,
    /// The distance of the state predicted `lookahead_s` ahead from its rates (the paper's §5
    /// suggestion).
    Momentum,
    /// Table 3 plus the time-integral of the normalised errors.
    Integral,
    /// The distance to a target moving from the start to the goal over `waypoint_seconds`.
    Waypoints,
}

impl TaskConfig {
    /// Frames per decision at 120 Hz (`task.decision_hz` must divide 120 Hz: checked by the
    /// configuration's validation).
    pub fn frames_per_decision(&self) -> usize {
        (120.0 / self.decision_hz).round() as usize
    }

    /// Decisions per trial.
    pub fn steps_per_trial(&self) -> usize {
        (self.trial_seconds * self.decision_hz).round() as usize
    }

    /// Seconds per decision (frames per decision × the 120 Hz frame).
    pub fn decision_dt(&self) -> f64 {
        self.frames_per_decision() as f64 * crate::fdm::cpu::DT as f64
    }
}
