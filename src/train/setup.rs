//! Everything fixed for a training run: the configuration, the task's [`World`] (the loaded
//! aircraft, its trimmed starts, observation, controls, envelope, tableau, cost), the
//! reward scale and terminal value, and the teacher flights of lessons. Every trial restarts
//! from a trimmed start by copying its state (no re-trim).

use crate::backend::cpu;
use crate::backend::{Episode, Flights, Pilots};
use crate::config::TrainConfig;
use crate::error::Error;
use crate::fdm::ic::{InitialCondition, Speed};
use crate::fdm::inputs::writable_slots;
use crate::fdm::ir::Model;
use crate::fdm::start::{start_state, Start};
use crate::rng::{Pcg32, Span};
use crate::task::cost::Cost;
use crate::task::World;
use rand::Rng;
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

/// Everything fixed for a run.
pub struct Setup {
    pub cfg: TrainConfig,
    /// The task on the run's aircraft, from the nominal start (first) and the perturbed
    /// evaluation starts.
    pub world: World,
    /// Reward = −scale × cost.
    pub reward_scale: f64,
    /// Value of a crash or departure (reward units).
    pub terminal_value: f64,
    /// The (altitude ft, Mach, heading deg) of each start.
    pub start_conditions: Vec<[f64; 3]>,
    /// The batch learner's training world (`learning.algorithm = "pqn"`): the nominal start
    /// first, then `pqn.train_starts` perturbed ones drawn apart from the evaluation's.
    pub train_world: Option<World>,
    /// Teacher flights (the proportional controller from perturbed starts) for lessons.
    pub teacher: Vec<Episode>,
    /// Baseline flights from every start, flown once per pilot and task (see
    /// `evaluate::baseline`).
    pub baseline_flights: Mutex<HashMap<String, Arc<Vec<Episode>>>>,
}

/// The trimmed state of `model` at (`alt` ft, Mach `mach`, heading `heading` deg) under the
/// configuration's initial properties and trim mode.
pub fn trimmed_state(model: &Arc<Model>, cfg: &TrainConfig, alt: f64, mach: f64, heading: f64) -> Result<Vec<f32>, Error> {
    let init_props = cfg
        .aircraft
        .init_props
        .iter()
        .map(|(name, v)| {
            let slots = writable_slots(model, name).map_err(|e| Error::Config(format!("aircraft.init_props.{name}: {e}")))?;
            if !(*v as f32).is_finite() {
                return Err(Error::invalid(&format!("aircraft.init_props.{name}"), format!("{v} is beyond f32's range")));
            }
            Ok((slots, *v as f32))
        })
        .collect::<Result<Vec<_>, Error>>()?;
    let mut ic = InitialCondition::new(alt as f32, Speed::Mach(mach as f32));
    ic.heading_deg = heading as f32;
    let start = Start { ic, init_props, trim: Some(cfg.aircraft.trim) };
    start_state(model, &start).map_err(|e| match e {
        Error::Trim(_) => Error::Trim(format!("at {alt} ft, Mach {mach}: {e}")),
        other => other,
    })
}

impl Setup {
    /// Loads the aircraft, trims the nominal and perturbed starts, and derives the reward
    /// scale and terminal value.
    pub fn new(cfg: TrainConfig) -> Result<Self, Error> {
        let model = Arc::new(Self::load_model(&cfg)?);
        Self::with_model(cfg, model)
    }

    /// The model `cfg.aircraft` names (name or path, under its JSBSim root).
    pub fn load_model(cfg: &TrainConfig) -> Result<Model, Error> {
        let root = cfg.aircraft.jsbsim_root.as_ref().map(std::path::PathBuf::from);
        let host: Vec<String> = cfg.aircraft.init_props.keys().cloned().collect();
        crate::fdm::jsbsim::load_with_host(&cfg.aircraft.name, root.as_deref(), &host)
    }

    /// As [`Setup::new`] with the model already loaded (setups of one aircraft can share it,
    /// so a GPU rollout keeps its compiled batch across them).
    pub fn with_model(cfg: TrainConfig, model: Arc<Model>) -> Result<Self, Error> {
        let start_conditions = start_conditions(&cfg);
        let starts = trimmed_states(&model, &cfg, &start_conditions)?;
        let world = world_of(&cfg, model, starts);
        let (reward_scale, terminal_value) = scales(&cfg);
        let mut setup = Setup {
            cfg,
            world,
            reward_scale,
            terminal_value,
            start_conditions,
            train_world: None,
            teacher: vec![],
            baseline_flights: Default::default(),
        };
        if setup.cfg.learning.teacher_lessons > 0 {
            setup.teacher = teacher_flights(&setup)?;
        }
        if setup.cfg.learning.algorithm == crate::config::Algorithm::Pqn {
            setup.train_world = Some(training_world(&setup)?);
        }
        Ok(setup)
    }
}

/// The (altitude ft, Mach, heading deg) of a configuration's evaluation starts: the nominal
/// start, then `eval.perturbed` starts spread by the evaluation's spreads (drawn from the
/// run's seed, so every run and `ftma eval` of a configuration flies the same ones).
pub fn start_conditions(cfg: &TrainConfig) -> Vec<[f64; 3]> {
    let t = &cfg.task;
    let mut out = vec![[t.start_altitude_ft, t.start_mach, 0.0]];
    out.extend(perturbed_conditions(cfg, 0x5eed_0e7a, cfg.eval.perturbed, true));
    out
}

/// `n` starts (altitude ft, Mach, heading deg) about the nominal one, spread by the
/// evaluation's spreads with the random numbers of `stream` under the run's seed; headings
/// are drawn too if `with_heading` (else 0, and not drawn).
fn perturbed_conditions(cfg: &TrainConfig, stream: u64, n: usize, with_heading: bool) -> Vec<[f64; 3]> {
    let (t, e) = (&cfg.task, &cfg.eval);
    let mut rng = Pcg32::new(cfg.seed, stream);
    (0..n)
        .map(|_| {
            let alt = t.start_altitude_ft + rng.sample(Span(-1.0, 1.0)) as f64 * e.spread_altitude_ft;
            let mach = t.start_mach + rng.sample(Span(-1.0, 1.0)) as f64 * e.spread_mach;
            let heading = if with_heading { rng.sample(Span(-1.0, 1.0)) as f64 * e.spread_heading_deg } else { 0.0 };
            [alt, mach, heading]
        })
        .collect()
}

/// The trimmed start state of each of `conditions` (altitude ft, Mach, heading deg).
pub fn trimmed_states(model: &Arc<Model>, cfg: &TrainConfig, conditions: &[[f64; 3]]) -> Result<Vec<Vec<f32>>, Error> {
    conditions.iter().map(|c| trimmed_state(model, cfg, c[0], c[1], c[2])).collect()
}

/// The action tableau `cfg.policy` configures.
pub fn tableau_of(cfg: &TrainConfig) -> Vec<crate::task::actions::Action> {
    let p = &cfg.policy;
    p.tableau.actions(p.stick_step as f32, p.throttle_step as f32, p.fine_step_fraction as f32)
}

/// The task's world under `cfg` on `model` from `starts`.
pub fn world_of(cfg: &TrainConfig, model: Arc<Model>, starts: Vec<Vec<f32>>) -> World {
    World::new(model, starts, &cfg.task, &cfg.cost, &cfg.observation, tableau_of(cfg), cfg.learning.gamma)
}

/// The batch learner's training world: the nominal start, then `pqn.train_starts` starts
/// perturbed by the evaluation's spreads with their own random numbers.
fn training_world(setup: &Setup) -> Result<World, Error> {
    let cfg = &setup.cfg;
    let conditions = perturbed_conditions(cfg, 0x7a1_57a7, cfg.pqn.train_starts, true);
    let mut starts = vec![setup.world.starts[0].clone()];
    starts.extend(trimmed_states(&setup.world.model, cfg, &conditions)?);
    Ok(setup.world.with_starts(starts))
}

/// Flies the teacher (the proportional controller) from perturbed starts.
fn teacher_flights(setup: &Setup) -> Result<Vec<Episode>, Error> {
    let cfg = &setup.cfg;
    let conditions = perturbed_conditions(cfg, 0x7eac_4e75, cfg.learning.teacher_flights, false);
    let starts = trimmed_states(&setup.world.model, cfg, &conditions)?;
    let n = starts.len();
    let world = setup.world.with_starts(starts);
    Ok(cpu::fly(&world, &Pilots::Proportional(cfg.baseline), &Flights::from_each_start(n)))
}

/// The reward scale and terminal value of a configuration: given, or by default
/// (1 − γ)/cost(start) and the return of flying on forever at the envelope's largest cost.
pub fn scales(cfg: &TrainConfig) -> (f64, f64) {
    let t = &cfg.task;
    let cost = Cost::new(&cfg.cost, t);
    let start_cost = cost.distance(t.start_altitude_ft, t.start_mach, t.target_altitude_ft, t.target_mach).max(1e-9);
    let gamma = cfg.learning.gamma;
    let reward_scale = cfg.learning.reward_scale.unwrap_or((1.0 - gamma).max(1e-6) / start_cost);
    let terminal_value = cfg.learning.terminal_value.unwrap_or(-reward_scale * cost.envelope_max(t) / (1.0 - gamma).max(1e-6));
    (reward_scale, terminal_value)
}

/// Whether two configurations can share one batch: the same aircraft, starts, task, cost,
/// observation and tableau (learning settings, network size and seeds may differ).
pub fn compatible(a: &TrainConfig, b: &TrainConfig) -> bool {
    a.aircraft == b.aircraft
        && a.task == b.task
        && a.cost == b.cost
        && a.observation == b.observation
        && a.eval == b.eval
        && a.baseline == b.baseline
        && a.envelope == b.envelope
        && {
            let p = |c: &TrainConfig| (c.policy.tableau, c.policy.stick_step, c.policy.throttle_step);
            p(a) == p(b)
        }
}
