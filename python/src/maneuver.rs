//! `ftma._ftma.Maneuver`: ftma's maneuvering task (`ftma train`'s, configured by the same
//! TOML keys) as `n` environments stepped one decision at a time from Python, the engine of
//! the Gymnasium environments in `ftma.envs`. Each step applies one action per environment
//! (a Table 1 index, or continuous stick and throttle rates), flies one decision's frames of
//! every aircraft without the GIL, and returns the scaled observations, rewards (from the
//! configured cost and scales, with the terminal value on a crash or departure), ends and
//! errors to the targets as numpy arrays. A restart copies a trimmed start state (no
//! re-trim).

use crate::arrays::{finite_rows, integers, matrix};
use crate::errors::py_err;
use crate::pool;
use ftma::backend::step_env::{Restart, StepEnv};
use ftma::config::{Layers, TrainConfig};
use ftma::task::actions::Action;
use ftma::task::observation::N;
use ftma::task::termination::End;
use ftma::train::returns::Scales;
use ftma::train::setup::{start_conditions, trimmed_states, world_of};
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::path::PathBuf;
use std::sync::Arc;

/// The code of an end in `step`'s `end` array: 0 none, else 1 + its place in [`End::ALL`].
fn end_code(e: Option<End>) -> i8 {
    e.and_then(|e| End::ALL.iter().position(|&x| x == e)).map_or(0, |k| k as i8 + 1)
}

/// How actions are given.
#[derive(Debug, Clone, Copy, PartialEq)]
enum ActionKind {
    /// An index into the configured tableau (Table 1 by default).
    Discrete,
    /// Longitudinal stick and throttle rates in [−1, 1], as fractions of the tableau's
    /// steps (`policy.stick_step`, `policy.throttle_step`) per decision.
    Continuous,
}

/// `n` environments of the maneuvering task.
#[pyclass(module = "ftma._ftma")]
pub struct Maneuver {
    env: StepEnv,
    cfg: TrainConfig,
    scales: Scales,
    kind: ActionKind,
    starts: Vec<[f64; 3]>,
}

/// The resolved configuration: `config_toml` (a configuration's text, e.g. a checkpoint's)
/// or the file or preset `config` names (default: the embedded default preset), under the
/// built-in defaults, then the `key=value` overrides `set`.
fn resolve(config: Option<PathBuf>, config_toml: Option<String>, set: Vec<String>) -> Result<TrainConfig, ftma::Error> {
    // A preset named where no file is: its text, without the command line's log line
    // saying so (an environment per worker would print one each).
    let preset = config.as_deref().filter(|p| !p.exists()).and_then(ftma::config::presets::find);
    match (config_toml, preset) {
        (Some(text), _) => TrainConfig::resolve(Some(("config_toml", &text)), &set),
        (None, Some(p)) => TrainConfig::resolve(Some((&p.label(), p.text)), &set),
        (None, None) => Layers { file: config, params_json: None, set }.resolve(&[]),
    }
}

impl Maneuver {
    fn n(&self) -> usize {
        self.env.n()
    }

    /// The actions of `actions` (an `(n,)` integer array of tableau indices, or an `(n, 2)`
    /// float array of rates), checked.
    fn actions(&self, actions: &Bound<'_, PyAny>) -> PyResult<Vec<Action>> {
        let n = self.n();
        let tableau = &self.env.world().tableau;
        match self.kind {
            ActionKind::Discrete => integers("actions", actions, n)?
                .into_iter()
                .enumerate()
                .map(|(i, a)| {
                    usize::try_from(a).ok().and_then(|a| tableau.get(a).copied()).ok_or_else(|| {
                        PyValueError::new_err(format!("actions: action {a} of environment {i} is not in 0..{}", tableau.len()))
                    })
                })
                .collect(),
            ActionKind::Continuous => {
                let (s, t) = (self.cfg.policy.stick_step as f32, self.cfg.policy.throttle_step as f32);
                let v = finite_rows("actions", actions, n, 2)?;
                Ok(v.chunks_exact(2)
                    .map(|r| Action { d_lat: 0.0, d_long: r[0].clamp(-1.0, 1.0) * s, d_rp: 0.0, d_thr: r[1].clamp(-1.0, 1.0) * t })
                    .collect())
            }
        }
    }

    /// The restarts given as starts (`-1`: none) and instance numbers (their ranges are
    /// `StepEnv`'s to check).
    fn restarts(&self, starts: &Bound<'_, PyAny>, instances: &Bound<'_, PyAny>) -> PyResult<Vec<Option<Restart>>> {
        let n = self.n();
        let (s, k) = (integers("restart_starts", starts, n)?, integers("restart_instances", instances, n)?);
        s.iter()
            .zip(&k)
            .enumerate()
            .map(|(i, (&s, &k))| match (usize::try_from(s), u32::try_from(k)) {
                _ if s < 0 => Ok(None),
                (Ok(start), Ok(instance)) => Ok(Some(Restart { start, instance })),
                _ => Err(PyValueError::new_err(format!("restart_instances: {k} of environment {i} is not an instance number"))),
            })
            .collect()
    }

    /// Every environment's scaled observation, `(n, 16)` float32 (a non-finite value, of a
    /// diverged state, as 0, so the observation stays in its space).
    fn observations<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let flat: Vec<f32> = (0..self.n()).flat_map(|i| self.env.observation(i)).map(|x| if x.is_finite() { x } else { 0.0 }).collect();
        matrix(py, flat, self.n(), N)
    }

    /// Altitude and Mach errors to each environment's targets (ft, Mach).
    fn errors(&self) -> (Vec<f64>, Vec<f64>) {
        let b = self.env.batch();
        (0..self.n())
            .map(|i| {
                let t = self.env.target(i);
                let h = b.get(ftma::fdm::props::b::H_SL_FT, i) as f64 - t[0];
                let m = b.get(ftma::fdm::props::b::MACH, i) as f64 - t[1];
                (h, m)
            })
            .unzip()
    }
}

type StepOut<'py> = (
    Bound<'py, PyArray2<f32>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<i8>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
);

#[pymethods]
impl Maneuver {
    /// `Maneuver(n, config=None, config_toml=None, set=None, starts="nominal",
    /// action="discrete")`: `n` environments of the task `config` configures (a TOML file
    /// or a preset's name, as `ftma train --config`; default the embedded default preset) or
    /// the configuration text `config_toml`, with `set` (`key=value` strings, as `--set`)
    /// laid over it. `starts` "nominal" flies every episode from the task's start; "eval"
    /// also trims the evaluation's `eval.perturbed` perturbed starts, for `restart` to pick
    /// from. `action` "discrete" (tableau indices) or "continuous" (stick and throttle rates
    /// in [−1, 1]). Every environment begins at start 0.
    #[new]
    #[pyo3(signature = (n, config=None, config_toml=None, set=None, starts="nominal", action="discrete"))]
    fn new(
        py: Python<'_>,
        n: usize,
        config: Option<PathBuf>,
        config_toml: Option<String>,
        set: Option<Vec<String>>,
        starts: &str,
        action: &str,
    ) -> PyResult<Self> {
        if n == 0 {
            return Err(PyValueError::new_err("n must be at least 1"));
        }
        if config.is_some() && config_toml.is_some() {
            return Err(PyValueError::new_err("give config or config_toml, not both"));
        }
        let kind = match action {
            "discrete" => ActionKind::Discrete,
            "continuous" => ActionKind::Continuous,
            other => return Err(PyValueError::new_err(format!("action {other:?}: expected \"discrete\" or \"continuous\""))),
        };
        let eval_starts = match starts {
            "nominal" => false,
            "eval" => true,
            other => return Err(PyValueError::new_err(format!("starts {other:?}: expected \"nominal\" or \"eval\""))),
        };
        let cfg = resolve(config, config_toml, set.unwrap_or_default()).map_err(py_err)?;
        let built = py.allow_threads(|| {
            pool::run(|| -> Result<_, ftma::Error> {
                let model = Arc::new(ftma::train::Setup::load_model(&cfg)?);
                let mut conditions = start_conditions(&cfg);
                if !eval_starts {
                    conditions.truncate(1);
                }
                let states = trimmed_states(&model, &cfg, &conditions)?;
                let world = world_of(&cfg, model, states);
                Ok((StepEnv::new(world, n), conditions))
            })
        })?;
        let (env, conditions) = built.map_err(py_err)?;
        let scales = Scales::of(&cfg);
        Ok(Maneuver { env, cfg, scales, kind, starts: conditions })
    }

    /// Every environment's observation scaled to [−1, 1] (clamped), `(n, 16)` float32.
    fn observe<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        self.observations(py)
    }

    /// Every environment's observation in its units (`inputs`' variables), `(n, 16)` float32.
    fn raw<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let flat: Vec<f32> = (0..self.n()).flat_map(|i| self.env.raw(i)).collect();
        matrix(py, flat, self.n(), N)
    }

    /// JSBSim property `prop` of every environment's aircraft, float64 `(n,)`.
    fn get<'py>(&self, py: Python<'py>, prop: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let b = self.env.batch();
        let s = b.model.slot(prop).ok_or_else(|| pyo3::exceptions::PyKeyError::new_err(format!("unknown property: {prop}")))?;
        Ok(PyArray1::from_vec(py, (0..self.n()).map(|i| b.get(s, i) as f64).collect()))
    }

    /// Altitude and Mach errors to the targets (ft, Mach), two float64 `(n,)` arrays.
    fn target_errors<'py>(&self, py: Python<'py>) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
        let (h, m) = self.errors();
        (PyArray1::from_vec(py, h), PyArray1::from_vec(py, m))
    }

    /// Puts environment `i` at start `start` (an index into `start_conditions`) with its
    /// model random numbers keyed on `instance` (0 ≤ instance < 2^24).
    fn restart(&mut self, i: usize, start: usize, instance: u32) -> PyResult<()> {
        self.env.restart(i, Restart { start, instance }).map_err(py_err)
    }

    /// One decision of every environment. `actions`: an `(n,)` integer array of tableau
    /// indices (discrete) or an `(n, 2)` float array of stick and throttle rates in [−1, 1]
    /// (continuous; clipped). `restart_starts` and `restart_instances` (`(n,)` integer
    /// arrays): environment `i` with `restart_starts[i] ≥ 0` is restarted there instead of
    /// acting (reward 0, not ended). Returns `(obs (n, 16) float32, reward float64,
    /// terminated bool, truncated bool, cost float64, end int8, h_err_ft float64, mach_err
    /// float64)`; `end` indexes `END_NAMES`. Bad input raises and changes nothing.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: &Bound<'py, PyAny>,
        restart_starts: &Bound<'py, PyAny>,
        restart_instances: &Bound<'py, PyAny>,
    ) -> PyResult<StepOut<'py>> {
        let actions = self.actions(actions)?;
        let restarts = self.restarts(restart_starts, restart_instances)?;
        let env = &mut self.env;
        let scored = py.allow_threads(|| pool::run(|| env.step(&actions, &restarts)))?.map_err(py_err)?;
        let sc = self.scales;
        let n = self.n();
        let (mut reward, mut terminated, mut truncated) = (vec![0.0; n], vec![false; n], vec![false; n]);
        let (mut cost, mut end) = (vec![0.0; n], vec![0i8; n]);
        for (i, s) in scored.iter().enumerate() {
            let Some(s) = s else { continue };
            // A non-finite state (it ends the episode as diverged) can leave the shaping
            // term NaN; the environments give 0 there, as the trial loop gives the cost.
            let shaping = if s.shaping.is_finite() { s.shaping } else { 0.0 };
            reward[i] = sc.reward(s.cost, shaping);
            if let Some(e) = s.end {
                // The value of the state it ended in, one decision on, so the discounted
                // sum of rewards is ftma's Monte-Carlo return (`mc_return`).
                reward[i] += sc.gamma * sc.end_value(e);
                terminated[i] = e.terminal();
                truncated[i] = !e.terminal();
            }
            cost[i] = s.cost;
            end[i] = end_code(s.end);
        }
        let (h, m) = self.errors();
        Ok((
            self.observations(py)?,
            PyArray1::from_vec(py, reward),
            PyArray1::from_vec(py, terminated),
            PyArray1::from_vec(py, truncated),
            PyArray1::from_vec(py, cost),
            PyArray1::from_vec(py, end),
            PyArray1::from_vec(py, h),
            PyArray1::from_vec(py, m),
        ))
    }

    /// The number of environments.
    #[getter]
    fn n_envs(&self) -> usize {
        self.n()
    }

    /// The names of `step`'s end codes (index = code; 0 is "").
    #[getter]
    fn end_names(&self) -> Vec<&'static str> {
        std::iter::once("").chain(End::ALL.iter().map(|e| e.name())).collect()
    }

    /// The tableau's no-op (the hold-trim action), if it has one.
    #[getter]
    fn noop(&self) -> Option<usize> {
        ftma::task::actions::noop_index(&self.env.world().tableau)
    }

    /// The observation's length (16).
    #[getter]
    fn obs_dim(&self) -> usize {
        N
    }

    /// The observation's variables (`observation.inputs`), in order.
    #[getter]
    fn inputs(&self) -> Vec<String> {
        self.cfg.observation.inputs.clone()
    }

    /// The actions of the tableau, each (d_lat, d_long, d_rp, d_thr) in normalised control
    /// units per decision.
    #[getter]
    fn tableau(&self) -> Vec<(f32, f32, f32, f32)> {
        self.env.world().tableau.iter().map(|a| (a.d_lat, a.d_long, a.d_rp, a.d_thr)).collect()
    }

    /// "discrete" or "continuous".
    #[getter]
    fn action(&self) -> &'static str {
        match self.kind {
            ActionKind::Discrete => "discrete",
            ActionKind::Continuous => "continuous",
        }
    }

    /// (altitude ft, Mach, heading deg) of each start.
    #[getter]
    fn start_conditions(&self) -> Vec<(f64, f64, f64)> {
        self.starts.iter().map(|c| (c[0], c[1], c[2])).collect()
    }

    /// The targets (altitude ft, Mach).
    #[getter]
    fn targets(&self) -> (f64, f64) {
        let t = &self.cfg.task;
        (t.target_altitude_ft, t.target_mach)
    }

    /// The capture tolerances (ft, Mach).
    #[getter]
    fn capture_tolerances(&self) -> (f64, f64) {
        (self.cfg.task.capture_altitude_ft, self.cfg.task.capture_mach)
    }

    /// Decisions per episode (the time limit).
    #[getter]
    fn steps_per_trial(&self) -> usize {
        self.cfg.task.steps_per_trial()
    }

    /// Seconds per decision.
    #[getter]
    fn decision_dt(&self) -> f64 {
        self.cfg.task.decision_dt()
    }

    /// Reward per unit of cost (reward = −reward_scale × cost + shaping).
    #[getter]
    fn reward_scale(&self) -> f64 {
        self.scales.reward_scale
    }

    /// The value of a crash, departure or divergence (reward units; `gamma` × it is added to
    /// the last reward of a terminated episode).
    #[getter]
    fn terminal_value(&self) -> f64 {
        self.scales.terminal_value
    }

    /// The task's discount (`learning.gamma`).
    #[getter]
    fn gamma(&self) -> f64 {
        self.scales.gamma
    }

    /// The aircraft (`aircraft.name`).
    #[getter]
    fn aircraft(&self) -> String {
        self.cfg.aircraft.name.clone()
    }

    /// The resolved configuration as TOML.
    #[getter]
    fn config_toml(&self) -> PyResult<String> {
        self.cfg.to_toml().map_err(py_err)
    }

    fn __len__(&self) -> usize {
        self.n()
    }

    fn __repr__(&self) -> String {
        format!("Maneuver({:?}, n={}, action={:?})", self.cfg.aircraft.name, self.n(), self.action())
    }
}
