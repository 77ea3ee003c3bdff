//! [`TrainConfig`], the whole training configuration: its sections, built-in defaults and
//! range checks (serde checks keys and enum values as it reads a file).

use super::envelope::EnvelopeConfig;
use super::es::EsConfig;
use super::pbt::PbtConfig;
use super::pqn::PqnConfig;
use super::sections::{AircraftConfig, Algorithm, EvalConfig, LearningConfig, NetworkConfig, PolicyConfig};
use crate::agent::ga::GaParams;
use crate::error::Error;
use crate::task::config::{CostConfig, ObservationConfig, TaskConfig};
use serde::{Deserialize, Serialize};

/// The whole training configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrainConfig {
    /// Master seed of weights, GA, exploration and evaluation starts (default: 1).
    pub seed: u64,
    /// Independent agents trained together, one aircraft instance each (default: 8).
    pub agents: usize,
    /// Training trials per agent (default: 1495, the seed paper's).
    pub trials: usize,
    /// Executor: "auto", "cpu" or "gpu" (default: "auto"); see [`BackendChoice`].
    pub backend: BackendChoice,
    pub aircraft: AircraftConfig,
    pub task: TaskConfig,
    pub cost: CostConfig,
    pub observation: ObservationConfig,
    pub network: NetworkConfig,
    pub learning: LearningConfig,
    pub ga: GaParams,
    pub policy: PolicyConfig,
    pub eval: EvalConfig,
    /// The proportional-controller baseline's gains.
    pub baseline: crate::task::baselines::PGains,
    /// Evolution-strategy settings (used when `learning.algorithm = "es"`).
    pub es: EsConfig,
    /// Batch-learner settings (used when `learning.algorithm = "pqn"`).
    pub pqn: PqnConfig,
    /// Population-based training of a batch-learner population (off by default).
    pub pbt: PbtConfig,
    /// Training start/target pairs drawn from ranges, and the held-out grid.
    pub envelope: EnvelopeConfig,
}

/// Which executor runs the trials (`backend`, `--backend`): `auto` takes a hardware GPU when
/// one is found and the CPU executor otherwise; `gpu` insists on an adapter (a software one
/// too); `cpu` never touches wgpu.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum BackendChoice {
    Auto,
    Cpu,
    Gpu,
}

impl BackendChoice {
    /// The value's name in a config file and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            BackendChoice::Auto => "auto",
            BackendChoice::Cpu => "cpu",
            BackendChoice::Gpu => "gpu",
        }
    }
}

impl Default for TrainConfig {
    fn default() -> Self {
        TrainConfig {
            seed: 1,
            agents: 8,
            trials: 1495,
            backend: BackendChoice::Auto,
            aircraft: AircraftConfig::default(),
            task: TaskConfig::default(),
            cost: CostConfig::default(),
            observation: ObservationConfig::default(),
            network: NetworkConfig::default(),
            learning: LearningConfig::default(),
            ga: GaParams::default(),
            policy: PolicyConfig::default(),
            eval: EvalConfig::default(),
            baseline: crate::task::baselines::PGains::default(),
            es: EsConfig::default(),
            pqn: PqnConfig::default(),
            pbt: PbtConfig::default(),
            envelope: EnvelopeConfig::default(),
        }
    }
}

impl TrainConfig {
    /// Flights an agent learns from per trial: one for Q(λ); the search's candidates × starts
    /// for evolution strategies; `pqn.flights` for the batch learner.
    pub fn flights_per_trial(&self) -> usize {
        match self.learning.algorithm {
            Algorithm::QLambda => 1,
            Algorithm::Es => 2 * self.es.pairs * self.es.starts.max(1),
            Algorithm::Pqn => self.pqn.flights,
        }
    }

    /// Whether training is shown the proportional controller: teacher lessons (Q(λ)) or the
    /// imitation before a search (ES).
    pub fn teacher_used(&self) -> bool {
        match self.learning.algorithm {
            Algorithm::QLambda => self.learning.teacher_lessons > 0,
            Algorithm::Es => self.es.imitate_rounds > 0,
            Algorithm::Pqn => false,
        }
    }

    /// Checks every value's range; the error names the key. (Negated comparisons reject NaN.)
    #[allow(clippy::neg_cmp_op_on_partial_ord, reason = "a negated comparison also rejects NaN")]
    pub fn validate(&self) -> Result<(), Error> {
        let bad = |key: &str, why: String| Err(Error::invalid(key, why));
        let unit = |key: &str, v: f64| if (0.0..=1.0).contains(&v) { Ok(()) } else { bad(key, format!("{v} is outside [0, 1]")) };
        unit("learning.lambda", self.learning.lambda)?;
        unit("policy.epsilon", self.policy.epsilon)?;
        unit("policy.eval_epsilon", self.policy.eval_epsilon)?;
        unit("network.momentum", self.network.momentum)?;
        unit("network.p_connect", self.network.p_connect)?;
        unit("ga.replace_fraction", self.ga.replace_fraction as f64)?;
        unit("ga.crossover", self.ga.crossover as f64)?;
        unit("ga.mutation", self.ga.mutation as f64)?;
        if !(self.learning.gamma > 0.0 && self.learning.gamma <= 1.0) {
            return bad("learning.gamma", format!("{} is outside (0, 1]", self.learning.gamma));
        }
        if !(self.network.learning_rate > 0.0 && self.network.learning_rate.is_finite()) {
            return bad("network.learning_rate", format!("{} must be > 0", self.network.learning_rate));
        }
        if self.agents == 0 {
            return bad("agents", "must be at least 1".into());
        }
        if self.trials == 0 {
            return bad("trials", "must be at least 1".into());
        }
        if self.network.hidden == 0 {
            return bad("network.hidden", "must be at least 1".into());
        }
        if self.learning.algorithm == Algorithm::Es {
            self.es.validate()?;
        }
        self.validate_inputs()?;
        self.envelope.validate()?;
        if self.envelope.enabled && self.learning.algorithm != Algorithm::Pqn {
            return bad("envelope.enabled", "a training envelope needs learning.algorithm = \"pqn\"".into());
        }
        if self.envelope.enabled && !self.observation.sees_targets() {
            return bad(
                "envelope.enabled",
                "the policy's inputs do not see the targets: name h_err_ft and mach_err (or the targets) in observation.inputs".into(),
            );
        }
        if self.learning.algorithm == Algorithm::Pqn {
            self.pqn.validate()?;
            self.pbt.validate()?;
        } else if self.pbt.every_trials > 0 {
            return bad("pbt.every_trials", "population-based training needs learning.algorithm = \"pqn\"".into());
        } else if self.network.layer_norm {
            return bad("network.layer_norm", "a layer-normalised network needs learning.algorithm = \"pqn\" (the per-sample Q(λ) and ES learners train the paper's network)".into());
        }
        if !(self.policy.stick_step > 0.0 || self.policy.throttle_step > 0.0) {
            return bad("policy.stick_step", "the tableau's steps are all zero: it has no actions".into());
        }
        if !(self.policy.fine_step_fraction > 0.0 && self.policy.fine_step_fraction < 1.0) {
            return bad(
                "policy.fine_step_fraction",
                format!("{} is not in (0, 1): the fine rows must be finer than the steps", self.policy.fine_step_fraction),
            );
        }
        let frames = 120.0 / self.task.decision_hz;
        if !(frames >= 1.0 && (frames - frames.round()).abs() < 1e-9) {
            return bad("task.decision_hz", format!("{} does not divide 120 Hz into whole frames", self.task.decision_hz));
        }
        if !(self.task.trial_seconds > 0.0) {
            return bad("task.trial_seconds", "must be > 0".into());
        }
        self.validate_task()?;
        if !(self.cost.shaping_mach_weight >= 0.0 && self.cost.shaping_mach_weight.is_finite()) {
            return bad("cost.shaping_mach_weight", format!("{} must be a finite number >= 0", self.cost.shaping_mach_weight));
        }
        if !(self.cost.shaping_lookahead_s >= 0.0 && self.cost.shaping_lookahead_s.is_finite()) {
            return bad("cost.shaping_lookahead_s", format!("{} must be a finite number >= 0", self.cost.shaping_lookahead_s));
        }
        if !self.cost.capture_bonus.is_finite() {
            return bad("cost.capture_bonus", format!("{} must be a finite number", self.cost.capture_bonus));
        }
        if !(self.cost.capture_bonus_fraction > 0.0 && self.cost.capture_bonus_fraction <= 1.0) {
            return bad("cost.capture_bonus_fraction", format!("{} is outside (0, 1]", self.cost.capture_bonus_fraction));
        }
        if self.cost.h_tol_ft <= 0.0 || self.cost.m_tol <= 0.0 {
            return bad("cost.h_tol_ft", "tolerances must be > 0".into());
        }
        if let Some(s) = self.learning.reward_scale {
            if !(s > 0.0) {
                return bad("learning.reward_scale", format!("{s} must be > 0"));
            }
        }
        unit("learning.advantage_alpha", self.learning.advantage_alpha)?;
        if self.learning.teacher_margin < 0.0 {
            return bad("learning.teacher_margin", "must be >= 0".into());
        }
        if self.learning.teacher_lessons > 0 && self.learning.teacher_flights == 0 {
            return bad("learning.teacher_flights", "teacher lessons need at least one teacher flight".into());
        }
        if self.learning.replay_passes == 0 {
            return bad("learning.replay_passes", "must be at least 1".into());
        }
        if self.policy.explore_hold == 0 {
            return bad("policy.explore_hold", "must be at least 1".into());
        }
        for (k, r) in &self.observation.ranges {
            if crate::task::observation::variable(k).is_none() {
                return bad(&format!("observation.ranges.{k}"), "unknown variable".into());
            }
            if !(r[1] > r[0]) {
                return bad(&format!("observation.ranges.{k}"), format!("{r:?} is not an increasing range"));
            }
        }
        Ok(())
    }

    /// `observation.inputs`: 16 known, distinct names; inputs other than the paper's only for
    /// the batch learner (the paper's learners, its teacher and the evolution strategies read
    /// the paper's variables by position).
    fn validate_inputs(&self) -> Result<(), Error> {
        use crate::task::observation::{paper_inputs, variable, N};
        let bad = |key: &str, why: String| Err(Error::invalid(key, why));
        let inputs = &self.observation.inputs;
        if inputs.len() != N {
            return bad("observation.inputs", format!("names {} inputs; the network takes exactly {N}", inputs.len()));
        }
        for (i, name) in inputs.iter().enumerate() {
            if variable(name).is_none() {
                return bad(
                    "observation.inputs",
                    format!("unknown input {name:?} (the paper's variables, h_err_ft, mach_err, h_target_ft, mach_target)"),
                );
            }
            if inputs[..i].contains(name) {
                return bad("observation.inputs", format!("{name:?} is named twice"));
            }
        }
        if *inputs != paper_inputs() && self.learning.algorithm != Algorithm::Pqn {
            return bad("observation.inputs", "inputs other than the paper's need learning.algorithm = \"pqn\"".into());
        }
        Ok(())
    }

    /// The task's values: finite, limits as increasing ranges, the crash altitude below the
    /// ceiling, the start (± the evaluation's altitude spread) inside the standard
    /// atmosphere's range.
    #[allow(clippy::neg_cmp_op_on_partial_ord, reason = "a negated comparison also rejects NaN")]
    fn validate_task(&self) -> Result<(), Error> {
        let t = &self.task;
        let bad = |key: &str, why: String| Err(Error::invalid(key, why));
        let values = [
            ("task.start_altitude_ft", t.start_altitude_ft),
            ("task.start_mach", t.start_mach),
            ("task.target_altitude_ft", t.target_altitude_ft),
            ("task.target_mach", t.target_mach),
            ("task.trial_seconds", t.trial_seconds),
            ("task.decision_hz", t.decision_hz),
            ("task.crash_altitude_ft", t.crash_altitude_ft),
            ("task.ceiling_ft", t.ceiling_ft),
            ("task.alpha_limits_deg", t.alpha_limits_deg[0]),
            ("task.alpha_limits_deg", t.alpha_limits_deg[1]),
            ("task.beta_limit_deg", t.beta_limit_deg),
            ("task.mach_limits", t.mach_limits[0]),
            ("task.mach_limits", t.mach_limits[1]),
            ("task.capture_altitude_ft", t.capture_altitude_ft),
            ("task.capture_mach", t.capture_mach),
            ("eval.spread_altitude_ft", self.eval.spread_altitude_ft),
            ("eval.spread_mach", self.eval.spread_mach),
            ("eval.spread_heading_deg", self.eval.spread_heading_deg),
        ];
        for (key, v) in values {
            if !v.is_finite() {
                return bad(key, format!("{v} is not a finite number"));
            }
        }
        for (key, [lo, hi]) in [("task.alpha_limits_deg", t.alpha_limits_deg), ("task.mach_limits", t.mach_limits)] {
            if !(hi > lo) {
                return bad(key, format!("[{lo}, {hi}] is not an increasing range (min < max)"));
            }
        }
        if !(t.crash_altitude_ft < t.ceiling_ft) {
            return bad("task.crash_altitude_ft", format!("{} must be below task.ceiling_ft ({})", t.crash_altitude_ft, t.ceiling_ft));
        }
        if !(t.start_mach > 0.0) {
            return bad("task.start_mach", format!("{} must be > 0", t.start_mach));
        }
        if !(t.beta_limit_deg > 0.0) {
            return bad("task.beta_limit_deg", format!("{} must be > 0", t.beta_limit_deg));
        }
        let (lo, hi) = (crate::fdm::atmosphere::MIN_ALTITUDE_FT, crate::fdm::atmosphere::MAX_ALTITUDE_FT);
        let spread = self.eval.spread_altitude_ft.abs();
        for (key, h) in [("task.start_altitude_ft", t.start_altitude_ft - spread), ("task.start_altitude_ft", t.start_altitude_ft + spread)]
        {
            if !crate::fdm::atmosphere::supports(h) {
                return bad(
                    key,
                    format!(
                        "{} (± eval.spread_altitude_ft {spread}) is outside the standard atmosphere's range [{lo}, {hi}] ft",
                        t.start_altitude_ft
                    ),
                );
            }
        }
        Ok(())
    }

    /// Frames per decision.
    pub fn frames_per_decision(&self) -> usize {
        self.task.frames_per_decision()
    }

    /// Decisions per trial.
    pub fn steps_per_trial(&self) -> usize {
        self.task.steps_per_trial()
    }

    /// The resolved configuration as TOML.
    pub fn to_toml(&self) -> Result<String, Error> {
        toml::to_string(self).map_err(|e| Error::Serialize { what: "the training configuration".into(), message: e.to_string() })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate_and_set_overrides() {
        let c =
            TrainConfig::resolve(None, &["learning.lambda=0.5".into(), "network.hidden=12".into(), "aircraft.name=T38".into()]).unwrap();
        assert_eq!(c.learning.lambda, 0.5);
        assert_eq!(c.network.hidden, 12);
        assert_eq!(c.aircraft.name, "T38");
        assert_eq!(c.frames_per_decision(), 12);
        assert_eq!(c.steps_per_trial(), 1200);
    }

    #[test]
    fn bad_configs_name_the_key() {
        let e =
            |sets: &[&str]| TrainConfig::resolve(None, &sets.iter().map(|s| s.to_string()).collect::<Vec<_>>()).unwrap_err().to_string();
        assert!(e(&["learning.lambda=1.5"]).contains("learning.lambda"));
        assert!(e(&["policy.epsilon=-0.1"]).contains("policy.epsilon"));
        assert!(e(&["network.learning_rate=0"]).contains("network.learning_rate"));
        assert!(e(&["policy.tableau=none"]).contains("policy.tableau"));
        assert!(e(&["network.hiden=3"]).contains("hiden"));
        assert!(e(&["learning.algorithm=ppo"]).contains("learning.algorithm"));
        assert!(e(&["learning.algorithm=es", "es.sigma=0"]).contains("es.sigma"));
        assert!(e(&["learning.algorithm=es", "es.fitness=speed"]).contains("es.fitness"));
        let f = TrainConfig::resolve(Some(("x.toml", "[learning]\nlamda = 0.3\n")), &[]).unwrap_err().to_string();
        assert!(f.contains("lamda"), "{f}");
    }

    #[test]
    fn bad_task_values_name_the_key() {
        let e = |sets: &[&str]| match TrainConfig::resolve(None, &sets.iter().map(|s| s.to_string()).collect::<Vec<_>>()) {
            Err(Error::InvalidValue { key, message }) => format!("{key}: {message}"),
            other => panic!("{sets:?}: {other:?}"),
        };
        assert!(e(&["task.alpha_limits_deg=[30.0, -10.0]"]).starts_with("task.alpha_limits_deg: [30, -10] is not an increasing"));
        assert!(e(&["task.alpha_limits_deg=[5.0, 5.0]"]).starts_with("task.alpha_limits_deg"));
        assert!(e(&["task.mach_limits=[1.5, 0.2]"]).starts_with("task.mach_limits"));
        assert!(e(&["task.crash_altitude_ft=30000.0"]).starts_with("task.crash_altitude_ft"));
        assert!(e(&["task.ceiling_ft=500.0"]).starts_with("task.crash_altitude_ft"));
        assert!(e(&["task.target_mach=nan"]).starts_with("task.target_mach: NaN is not a finite"));
        assert!(e(&["task.ceiling_ft=inf"]).starts_with("task.ceiling_ft"));
        assert!(e(&["task.alpha_limits_deg=[-10.0, inf]"]).starts_with("task.alpha_limits_deg"));
        assert!(e(&["task.start_altitude_ft=-30000.0"]).contains("standard atmosphere"));
        assert!(e(&["task.start_altitude_ft=-4900.0"]).starts_with("task.start_altitude_ft"), "the evaluation's spread goes below");
        assert!(TrainConfig::resolve(None, &["task.start_altitude_ft=-4000.0".into()]).is_ok());
    }

    #[test]
    fn the_default_file_lists_the_built_in_defaults() {
        let text = include_str!("../../configs/default.toml");
        let from_file = TrainConfig::resolve(Some(("configs/default.toml", text)), &[]).unwrap();
        assert_eq!(from_file, TrainConfig::default());
        // Every key is written out (the commented-out optional ones aside).
        let value: toml::Value = toml::from_str(text).unwrap();
        let full = toml::Value::try_from(TrainConfig::default()).unwrap();
        for (section, body) in full.as_table().unwrap() {
            match body.as_table() {
                Some(t) => {
                    for key in t.keys() {
                        let present = value.get(section).and_then(|s| s.get(key)).is_some();
                        assert!(present, "configs/default.toml lacks {section}.{key}");
                    }
                }
                None => assert!(value.get(section).is_some(), "configs/default.toml lacks {section}"),
            }
        }
    }
}
