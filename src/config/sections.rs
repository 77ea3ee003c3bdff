//! The sections of the training configuration that are the trainer's own: the aircraft and
//! its start, the network, learning, acting and evaluation (the task's sections live in
//! [`crate::task::config`], the GA's in [`crate::agent::ga`], evolution strategies' in
//! [`super::es`]).

use crate::agent::qlambda::Method;
use crate::fdm::trim::TrimMode;
use crate::task::actions::Tableau;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Which aircraft, and how it is set up before the trim.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AircraftConfig {
    /// A JSBSim aircraft name or a path to its XML file (default: the project's X-31A-class
    /// aircraft, configs/aircraft/x31a/x31a.xml; paths also resolve against the project tree).
    pub name: String,
    /// JSBSim root for names and engine files (default: none: $JSBSIM_ROOT or the jsbsim
    /// Python package).
    pub jsbsim_root: Option<String>,
    /// Properties set before the trim (default: gear up, `gear/gear-cmd-norm = 0`: JSBSim's
    /// aircraft otherwise trim with the gear down).
    pub init_props: BTreeMap<String, f64>,
    /// Trim mode for the start: "full" or "longitudinal" (default: "full").
    pub trim: TrimMode,
}

impl Default for AircraftConfig {
    fn default() -> Self {
        AircraftConfig {
            name: "configs/aircraft/x31a/x31a.xml".into(),
            jsbsim_root: None,
            init_props: BTreeMap::from([("gear/gear-cmd-norm".to_string(), 0.0), ("gear/gear-pos-norm".to_string(), 0.0)]),
            trim: TrimMode::Full,
        }
    }
}

/// The Q-network (seed paper Table 2) and the choices the paper leaves open.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NetworkConfig {
    /// Hidden nodes (default: 20, as the prototype; the paper does not say).
    pub hidden: usize,
    /// Probability that a hidden node sees a given input at creation (default: 0.5).
    pub p_connect: f64,
    /// Outputs have a bias weight (default: true).
    pub output_bias: bool,
    /// Learning rate η on normalised costs (default: 0.001: stable where the paper's 0.009
    /// diverges, see prototype-findings.md).
    pub learning_rate: f64,
    /// Momentum α_m (default: 0.8, Table 2).
    pub momentum: f64,
    /// Momentum carries over from one trial's replay to the next (default: true).
    pub momentum_across_trials: bool,
    /// Replay targets: "frozen" or "fresh" (default: "frozen"); see [`Targets`].
    pub targets: Targets,
    /// Initial output bias of the no-op action over the others (reward units; default: 0).
    /// A small positive value makes a new agent hold trim until it learns otherwise.
    pub init_noop_bias: f64,
    /// Layer-normalise the hidden pre-activations (PQN's stabiliser; needs
    /// `learning.algorithm = "pqn"`; default: false).
    pub layer_norm: bool,
}

impl Default for NetworkConfig {
    fn default() -> Self {
        NetworkConfig {
            hidden: 20,
            p_connect: 0.5,
            output_bias: true,
            learning_rate: 1e-3,
            momentum: 0.8,
            momentum_across_trials: true,
            targets: Targets::Frozen,
            init_noop_bias: 0.0,
            layer_norm: false,
        }
    }
}

/// Q(λ) learning.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LearningConfig {
    /// How the weights learn: "qlambda", "es" or "pqn" (default: qlambda); see [`Algorithm`].
    pub algorithm: Algorithm,
    /// λ-return: "peng", "watkins" or "sarsa" (default: peng).
    pub method: Method,
    /// Discount γ (default: 0.99, Table 2).
    pub gamma: f64,
    /// Trace decay λ (default: 0.7, Table 2).
    pub lambda: f64,
    /// Reward = −scale × cost. Default (none): (1 − γ)/cost(start), so that |Q| is about 1.
    pub reward_scale: Option<f64>,
    /// Value of a crash or departure (in reward units). Default (none): the return of flying
    /// on forever at the largest cost anywhere in the task envelope, so that crashing is
    /// never cheaper than flying on.
    pub terminal_value: Option<f64>,
    /// Floor of |target| in the relative error ξ = |δ| / max(|target|, floor) (reward units;
    /// default: 0.001).
    pub xi_floor: f64,
    /// Backward replay passes over each trial (default: 1).
    pub replay_passes: usize,
    /// Teacher lessons replayed after each trial (Lin 1992: experience replay with teaching):
    /// flights of the proportional-controller baseline from perturbed starts, replayed with
    /// the same Q(λ) as the agent's own trial (default: 0, off; the paper has none).
    pub teacher_lessons: usize,
    /// Distinct teacher flights flown once at the start, from starts perturbed like the
    /// evaluation's (default: 8).
    pub teacher_flights: usize,
    /// Large-margin term on teacher steps (DQfD, Hester et al. 2018): an action whose Q is
    /// within this margin of the teacher's action's is trained down to that margin (reward
    /// units; default: 0, off).
    pub teacher_margin: f64,
    /// Advantage learning (Baird 1999; Bellemare et al. 2016): targets become
    /// G − α (max_b Q(s, b) − Q(s, a)), widening the action gap (default: 0, off).
    pub advantage_alpha: f64,
}

impl Default for LearningConfig {
    fn default() -> Self {
        LearningConfig {
            algorithm: Algorithm::QLambda,
            method: Method::Peng,
            gamma: 0.99,
            lambda: 0.7,
            reward_scale: None,
            terminal_value: None,
            xi_floor: 1e-3,
            replay_passes: 1,
            teacher_lessons: 0,
            teacher_flights: 8,
            teacher_margin: 0.0,
            advantage_alpha: 0.0,
        }
    }
}

/// Acting.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PolicyConfig {
    /// Exploration probability in training (default: 0.1, Table 2).
    pub epsilon: f64,
    /// Exploration probability in evaluation (default: 0).
    pub eval_epsilon: f64,
    /// The action tableau: "table1" (the paper's five actions), "full" (adds lateral stick
    /// and rudder) or "fine" (adds stick and throttle rows by `fine_step_fraction` of the
    /// steps) (default: "table1").
    pub tableau: Tableau,
    /// Stick increment (normalised; default: 0.01 = 0.5% of the [-1, 1] range).
    pub stick_step: f64,
    /// Throttle increment (normalised; default: 0.005 = 0.5% of the [0, 1] range).
    pub throttle_step: f64,
    /// An exploratory action is repeated for this many decisions (default: 1, the paper's
    /// one-step ε-greedy).
    pub explore_hold: usize,
    /// The fine rows' steps as a fraction of `stick_step` and `throttle_step`, for the
    /// "fine" tableau (default: 0.1).
    pub fine_step_fraction: f64,
}

impl Default for PolicyConfig {
    fn default() -> Self {
        PolicyConfig {
            epsilon: 0.1,
            eval_epsilon: 0.0,
            tableau: Tableau::Table1,
            stick_step: 0.01,
            throttle_step: 0.005,
            explore_hold: 1,
            fine_step_fraction: 0.1,
        }
    }
}

/// Evaluation after training.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EvalConfig {
    /// Evaluation flights from perturbed starts, besides the nominal one (default: 4, so five
    /// evaluation trials as in the paper).
    pub perturbed: usize,
    /// Spread of the perturbed start altitude (ft, uniform ±; default: 300).
    pub spread_altitude_ft: f64,
    /// Spread of the perturbed start Mach (uniform ±; default: 0.02).
    pub spread_mach: f64,
    /// Spread of the perturbed start heading (deg, uniform ±; default: 0).
    pub spread_heading_deg: f64,
}

impl Default for EvalConfig {
    fn default() -> Self {
        EvalConfig { perturbed: 4, spread_altitude_ft: 300.0, spread_mach: 0.02, spread_heading_deg: 0.0 }
    }
}

/// How replay targets are formed (`network.targets`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Targets {
    /// Computed once from the Q-values recorded during the trial.
    Frozen,
    /// Recomputed with the weights as they change during the backward pass.
    Fresh,
}

/// The learning rule (`learning.algorithm`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Algorithm {
    /// The seed paper's Q(λ) with backward replay and the GA over hidden nodes.
    #[serde(rename = "qlambda")]
    QLambda,
    /// Evolution strategies on the same network's weights (settings in `[es]`).
    #[serde(rename = "es")]
    Es,
    /// From scratch: parallel Q(λ) over each agent's batch of flights, minibatch Adam on a
    /// (layer-normalised) network, optional dueling, Munchausen and advantage-learning terms
    /// (settings in `[pqn]`).
    #[serde(rename = "pqn")]
    Pqn,
}
