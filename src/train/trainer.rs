//! The population trainer: P independent agents fly their trials together (one aircraft
//! instance each, in one batch), then each replays its trial backward with Q(λ) and runs a
//! GA generation over its hidden nodes, agents in parallel on CPU threads. Every trial
//! restarts from the trimmed start by copying its state (no re-trim).

use crate::agent::ga::{self, FitnessSum};
use crate::agent::network::QNet;
use crate::agent::policy::{self, Action};
use crate::agent::qlambda::{self, Method};
use crate::error::Error;
use crate::fdm::cpu::{Batch, Mode, DT};
use crate::fdm::ic::{self, InitialCondition, Speed};
use crate::fdm::ir::Model;
use crate::fdm::props::b;
use crate::fdm::trim::{self, TrimMode};
use crate::rng::Pcg32;
use crate::task::baselines::{self, PGains, PilotView};
use crate::task::controls::Controls;
use crate::task::cost::{Cost, CostState};
use crate::task::observation::{Observer, N};
use crate::task::termination::{End, Envelope};
use crate::train::config::TrainConfig;
use crate::train::metrics::{mean, median, TrialMetrics};
use rayon::prelude::*;
use std::sync::Arc;

/// Everything fixed for a run: the model, the trimmed starts, the task's pieces.
pub struct Setup {
    pub cfg: TrainConfig,
    pub model: Arc<Model>,
    pub observer: Observer,
    pub controls: Controls,
    pub envelope: Envelope,
    pub tableau: Vec<Action>,
    /// Reward = −scale × cost.
    pub reward_scale: f64,
    /// Value of a crash or departure (reward units).
    pub terminal_value: f64,
    /// Trimmed start states: the nominal first, then the perturbed evaluation starts.
    pub starts: Vec<Vec<f32>>,
    /// The (altitude, Mach, heading) of each start.
    pub start_conditions: Vec<[f64; 3]>,
    /// Teacher flights (the proportional controller from perturbed starts) for lessons.
    pub teacher: Vec<Episode>,
    /// Baseline flights from every start, flown once per pilot and task (see [`baseline`]).
    pub baseline_flights: std::sync::Mutex<std::collections::HashMap<String, Arc<Vec<Episode>>>>,
}

/// Trims `model` at one start and returns the instance state.
pub fn trimmed_state(model: &Arc<Model>, cfg: &TrainConfig, alt: f64, mach: f64, heading: f64) -> Result<Vec<f32>, Error> {
    let mut one = Batch::new(model.clone(), 1);
    for (name, v) in &cfg.aircraft.init_props {
        let slots = crate::commands::controls::writable_slots(model, name)
            .map_err(|e| Error::Config(format!("aircraft.init_props.{name}: {e}")))?;
        for s in slots {
            one.set_all(s, *v as f32);
        }
    }
    let mut icond = InitialCondition::new(alt as f32, Speed::Mach(mach as f32));
    icond.heading_deg = heading as f32;
    ic::initialize(&mut one, &icond);
    ic::set_running(&mut one);
    let mode = if cfg.aircraft.trim == "longitudinal" { TrimMode::Longitudinal } else { TrimMode::Full };
    trim::trim(&mut one, 0, &icond, mode).map_err(|e| Error::Trim(format!("at {alt} ft, Mach {mach}: {e}")))?;
    one.init_histories();
    Ok(one.lane_state(0))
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
        crate::fdm::jsbsim::load(&cfg.aircraft.name, root.as_deref())
    }

    /// As [`Setup::new`] with the model already loaded (setups of one aircraft can share it,
    /// so a GPU rollout keeps its compiled batch across them).
    pub fn with_model(cfg: TrainConfig, model: Arc<Model>) -> Result<Self, Error> {
        let t = &cfg.task;
        let mut start_conditions = vec![[t.start_altitude_ft, t.start_mach, 0.0]];
        let mut rng = Pcg32::new(cfg.seed, 0x5eed_0e7a);
        for _ in 0..cfg.eval.perturbed {
            let e = &cfg.eval;
            start_conditions.push([
                t.start_altitude_ft + rng.range(-1.0, 1.0) as f64 * e.spread_altitude_ft,
                t.start_mach + rng.range(-1.0, 1.0) as f64 * e.spread_mach,
                rng.range(-1.0, 1.0) as f64 * e.spread_heading_deg,
            ]);
        }
        let starts = start_conditions.iter().map(|c| trimmed_state(&model, &cfg, c[0], c[1], c[2])).collect::<Result<Vec<_>, _>>()?;
        let observer = Observer::new(&model, &cfg.observation.ranges);
        let controls = Controls::new(&model);
        let envelope = Envelope::new(&model, &cfg.task);
        let (ss, ts) = (cfg.policy.stick_step as f32, cfg.policy.throttle_step as f32);
        let tableau = if cfg.policy.tableau == "full" { policy::full(ss, ts) } else { policy::table1(ss, ts) };
        let (reward_scale, terminal_value) = scales(&cfg);
        let mut setup = Setup {
            cfg,
            model,
            observer,
            controls,
            envelope,
            tableau,
            reward_scale,
            terminal_value,
            starts,
            start_conditions,
            teacher: vec![],
            baseline_flights: Default::default(),
        };
        if setup.cfg.learning.teacher_lessons > 0 {
            setup.teacher = teacher_flights(&setup)?;
        }
        Ok(setup)
    }
}

/// Flies the teacher (the proportional controller) from perturbed starts.
fn teacher_flights(setup: &Setup) -> Result<Vec<Episode>, Error> {
    let cfg = &setup.cfg;
    let t = &cfg.task;
    let e = &cfg.eval;
    let mut rng = Pcg32::new(cfg.seed, 0x7eac_4e75);
    let mut starts = Vec::new();
    for _ in 0..cfg.learning.teacher_flights {
        let alt = t.start_altitude_ft + rng.range(-1.0, 1.0) as f64 * e.spread_altitude_ft;
        let mach = t.start_mach + rng.range(-1.0, 1.0) as f64 * e.spread_mach;
        starts.push(trimmed_state(&setup.model, cfg, alt, mach, 0.0)?);
    }
    let mut batch = Batch::new(setup.model.clone(), starts.len());
    let refs: Vec<&[f32]> = starts.iter().map(|v| v.as_slice()).collect();
    Ok(fly(setup, &mut batch, &refs, &Pilot::Proportional(cfg.baseline), &|_| 0))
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
        && {
            let p = |c: &TrainConfig| (c.policy.tableau.clone(), c.policy.stick_step, c.policy.throttle_step);
            p(a) == p(b)
        }
}

/// One agent: its network, GA state and counters.
#[derive(Debug, Clone, PartialEq)]
pub struct Agent {
    pub index: usize,
    /// The agent's own configuration (learning, network, GA, exploration may differ between
    /// agents of one batch; the aircraft and task may not).
    pub cfg: Arc<TrainConfig>,
    /// Reward scale and terminal value under the agent's configuration.
    pub reward_scale: f64,
    pub terminal_value: f64,
    pub net: QNet,
    pub ages: Vec<u32>,
    pub rng: Pcg32,
    pub trials_done: usize,
    pub q_positive_alarms: usize,
}

impl Agent {
    /// A fresh agent under the run's configuration, with its own generator (stream = index).
    pub fn new(index: usize, setup: &Setup) -> Self {
        Self::with_config(index, setup, Arc::new(setup.cfg.clone()))
    }

    /// A fresh agent under its own configuration (seeded by `cfg.seed`, stream = index).
    pub fn with_config(index: usize, setup: &Setup, cfg: Arc<TrainConfig>) -> Self {
        let c = &cfg.network;
        let mut rng = Pcg32::new(cfg.seed, index as u64 + 1);
        let mut net = QNet::new(N, c.hidden, setup.tableau.len(), c.p_connect as f32, c.output_bias, &mut rng);
        if let (Some(k), true) = (baselines::noop_index(&setup.tableau), c.output_bias) {
            net.w2[k * (c.hidden + 1) + c.hidden] += c.init_noop_bias as f32;
        }
        let (reward_scale, terminal_value) = scales(&cfg);
        Agent { index, ages: vec![0; c.hidden], net, rng, trials_done: 0, q_positive_alarms: 0, reward_scale, terminal_value, cfg }
    }
}

/// Who flies.
pub enum Pilot<'a> {
    /// The agents' networks, ε-greedy with each agent's ε (its training ε, or its evaluation ε
    /// when `eval`) and exploratory actions held for its `explore_hold` decisions.
    Agents { agents: &'a [Agent], eval: bool, trial: u32 },
    /// Hold trim: always the no-op.
    Noop,
    /// The proportional controller using the tableau's actions.
    Proportional(PGains),
}

/// A replacement for [`fly`] for agent pilots: the GPU backend's rollout
/// (`backend::gpu::GpuRollout`) implements it. It must produce the same [`Episode`]s
/// (steps, ends, final states) that [`fly`] would, within the executors' f32 agreement.
pub trait Rollout {
    /// Flies one trial: instance `i` starts from `setup.starts[start_of[i]]` and is flown by
    /// `agents[agent_of[i]]` (ε of training, or of evaluation when `eval`; `trial` is the
    /// counter of the ε-greedy draws). Returns the episodes and the seconds spent moving the
    /// history back from the device.
    fn fly_agents(
        &mut self,
        setup: &Setup,
        agents: &[Agent],
        start_of: &[usize],
        agent_of: &[usize],
        eval: bool,
        trial: u32,
    ) -> Result<(Vec<Episode>, f64), Error>;
}

/// Thread-time spent in [`learn`] and in its GA generation (ns), for the time split.
static LEARN_NS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
static GA_NS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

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
    pub action: usize,
    pub explored: bool,
    /// Raw cost of the state the decision led to.
    pub cost: f64,
    /// Shaping term γΦ(s') − Φ(s) (reward units before scaling by nothing: added as is).
    pub shaping: f64,
    /// Altitude and Mach after the decision.
    pub h_ft: f32,
    pub mach: f32,
}

/// One flight.
#[derive(Debug, Clone, PartialEq)]
pub struct Episode {
    pub steps: Vec<Step>,
    pub end: End,
    /// Scaled observation and Q-values of the final state.
    pub final_x: [f32; N],
    pub final_q: Vec<f32>,
}

/// Flies one trial on every instance of `batch`: instance `i` starts from `starts[i]` and is
/// flown by agent `agent_of(i)` (for agent pilots). With several worker threads the
/// instances are split into one serial batch per thread ([`Batch::compacted`]), each
/// flying its whole trial (decisions and frames) without waiting for the others; an
/// instance computes the same in any batch, so the split changes no result. `batch` is
/// left holding the instances' start states.
pub fn fly(setup: &Setup, batch: &mut Batch, starts: &[&[f32]], pilot: &Pilot, agent_of: &(dyn Fn(usize) -> usize + Sync)) -> Vec<Episode> {
    let n = batch.n;
    for (i, s) in starts.iter().enumerate() {
        batch.set_lane_state(i, s);
    }
    let threads = rayon::current_num_threads();
    if !batch.parallel || threads < 2 || n < 2 {
        return fly_serial(setup, batch, starts, pilot, agent_of);
    }
    let size = n.div_ceil(threads.min(n));
    let groups: Vec<std::ops::Range<usize>> = (0..n).step_by(size).map(|a| a..(a + size).min(n)).collect();
    let batch = &*batch;
    let flown: Vec<Vec<Episode>> = groups
        .par_iter()
        .map(|r| {
            let mut part = batch.compacted(&r.clone().collect::<Vec<_>>(), false);
            let off = r.start;
            fly_serial(setup, &mut part, &starts[r.clone()], pilot, &|i| agent_of(off + i))
        })
        .collect();
    flown.into_iter().flatten().collect()
}

/// [`fly`] on the calling thread (the batch's own `parallel` setting aside). Once half the
/// flights or more have ended, the unfinished ones move into a compacted batch, so ended
/// flights stop costing frames; `batch` is left holding the states at that point.
fn fly_serial(setup: &Setup, batch: &mut Batch, starts: &[&[f32]], pilot: &Pilot, agent_of: &dyn Fn(usize) -> usize) -> Vec<Episode> {
    let n = batch.n;
    let cfg = &setup.cfg;
    for (i, s) in starts.iter().enumerate() {
        batch.set_lane_state(i, s);
    }
    let frames = cfg.frames_per_decision();
    let dt = frames as f64 * DT as f64;
    let steps_total = cfg.steps_per_trial();
    let mut costs: Vec<Cost> = (0..n).map(|_| Cost::new(&cfg.cost, &cfg.task)).collect();
    let mut steps: Vec<Vec<Step>> = (0..n).map(|_| Vec::with_capacity(steps_total)).collect();
    let mut ends: Vec<Option<End>> = vec![None; n];
    let mut hold: Vec<(usize, usize)> = vec![(0, 0); n];
    let mut prev_mach: Vec<f32> = (0..n).map(|i| batch.get(b::MACH, i)).collect();
    let mut mach_dot = vec![0.0f32; n];
    let noop = baselines::noop_index(&setup.tableau).unwrap_or(0);
    // The final observation and Q-values of flight `i`, at `lane` of `batch`.
    let final_of = |batch: &Batch, lane: usize, i: usize| -> ([f32; N], Vec<f32>) {
        let raw = setup.observer.raw(batch, lane);
        let x = setup.observer.scale(&raw);
        let q = match pilot {
            Pilot::Agents { agents, .. } => agents[agent_of(i)].net.forward(&x).q,
            _ => vec![],
        };
        (x, q)
    };
    let mut finals: Vec<Option<([f32; N], Vec<f32>)>> = vec![None; n];
    let cost_state = |batch: &Batch, i: usize, md: f32, t: f32| CostState {
        h_ft: batch.get(b::H_SL_FT, i),
        mach: batch.get(b::MACH, i),
        hdot_fps: batch.get(b::H_DOT, i),
        mach_dot: md,
        vt_fps: batch.get(b::VT, i),
        t,
    };
    // The lane of each flight in the batch being flown: the caller's until most flights
    // have ended, then a compacted copy of the unfinished ones.
    let mut lane: Vec<usize> = (0..n).collect();
    let mut compact: Option<Batch> = None;
    for k in 0..steps_total {
        let cur: &mut Batch = match compact.as_mut() {
            Some(c) => c,
            None => &mut *batch,
        };
        for i in 0..n {
            if ends[i].is_some() {
                continue;
            }
            let raw = setup.observer.raw(cur, lane[i]);
            let x = setup.observer.scale(&raw);
            let (q, hidden, action, explored) = match pilot {
                Pilot::Agents { agents, eval, trial } => {
                    let a = &agents[agent_of(i)];
                    let p = &a.cfg.policy;
                    let (epsilon, h) = if *eval { (p.eval_epsilon as f32, 1) } else { (p.epsilon as f32, p.explore_hold) };
                    let f = a.net.forward(&x);
                    let (act, explored) = if hold[i].0 > 0 {
                        hold[i].0 -= 1;
                        (hold[i].1, true)
                    } else {
                        let (act, ex) = policy::epsilon_greedy(&f.q, epsilon, a.cfg.seed as u32, a.index as u32, *trial, k as u32);
                        if ex && h > 1 {
                            hold[i] = (h - 1, act);
                        }
                        (act, ex)
                    };
                    (f.q, f.hidden, act, explored)
                }
                Pilot::Noop => (vec![], vec![], noop, false),
                Pilot::Proportional(g) => {
                    let view =
                        PilotView { h_ft: raw[7], hdot_fps: raw[8], mach: raw[6], mach_dot: mach_dot[i], q_dps: raw[3], stick: raw[0] };
                    let act =
                        baselines::proportional(&setup.tableau, &view, cfg.task.target_altitude_ft as f32, cfg.task.target_mach as f32, g);
                    (vec![], vec![], act, false)
                }
            };
            let before = cost_state(cur, lane[i], mach_dot[i], (k as f64 * dt) as f32);
            let phi0 = costs[i].potential(&before);
            setup.controls.apply(cur, lane[i], &setup.tableau[action]);
            steps[i].push(Step { x, raw, q, hidden, action, explored, cost: 0.0, shaping: phi0, h_ft: 0.0, mach: 0.0 });
        }
        if ends.iter().all(|e| e.is_some()) {
            break;
        }
        cur.run(frames, Mode::RUN);
        for i in 0..n {
            if ends[i].is_some() {
                continue;
            }
            let m = cur.get(b::MACH, lane[i]);
            mach_dot[i] = ((m - prev_mach[i]) as f64 / dt) as f32;
            prev_mach[i] = m;
            let after = cost_state(cur, lane[i], mach_dot[i], ((k + 1) as f64 * dt) as f32);
            let c = costs[i].step(&after, dt);
            let phi1 = costs[i].potential(&after);
            let st = steps[i].last_mut().expect("a step was pushed");
            st.cost = if c.is_finite() { c } else { 0.0 };
            st.shaping = cfg.learning.gamma * phi1 - st.shaping;
            st.h_ft = after.h_ft;
            st.mach = after.mach;
            if let Some(e) = setup.envelope.check(cur, lane[i]) {
                ends[i] = Some(e);
            } else if k + 1 == steps_total {
                ends[i] = Some(End::TimeLimit);
            }
            if ends[i].is_some() {
                finals[i] = Some(final_of(cur, lane[i], i));
                // Park the finished instance at its start so it flies benignly (a crashed
                // aircraft diving supersonic costs more to integrate) until the others end.
                cur.set_lane_state(lane[i], starts[i]);
            }
        }
        let active: Vec<usize> = (0..n).filter(|&i| ends[i].is_none()).collect();
        if !active.is_empty() && cur.n > 1 && active.len() * 2 <= cur.n {
            let smaller = cur.compacted(&active.iter().map(|&i| lane[i]).collect::<Vec<_>>(), cur.parallel);
            for (j, &i) in active.iter().enumerate() {
                lane[i] = j;
            }
            compact = Some(smaller);
        }
    }
    let cur: &Batch = compact.as_ref().unwrap_or(batch);
    (0..n)
        .map(|i| {
            let (final_x, final_q) = finals[i].take().unwrap_or_else(|| final_of(cur, lane[i], i));
            Episode { steps: std::mem::take(&mut steps[i]), end: ends[i].unwrap_or(End::TimeLimit), final_x, final_q }
        })
        .collect()
}

/// How rewards and returns are measured: reward scale, terminal value, discount.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scales {
    pub reward_scale: f64,
    pub terminal_value: f64,
    pub gamma: f64,
}

impl Setup {
    /// The run configuration's scales (used for the baselines).
    pub fn scales(&self) -> Scales {
        Scales { reward_scale: self.reward_scale, terminal_value: self.terminal_value, gamma: self.cfg.learning.gamma }
    }
}

impl Agent {
    /// The agent's scales.
    pub fn scales(&self) -> Scales {
        Scales { reward_scale: self.reward_scale, terminal_value: self.terminal_value, gamma: self.cfg.learning.gamma }
    }
}

/// The rewards of an episode (reward units).
pub fn rewards(sc: &Scales, ep: &Episode) -> Vec<f64> {
    ep.steps.iter().map(|s| -sc.reward_scale * s.cost + s.shaping).collect()
}

/// Metrics of a flight that do not depend on the learner.
pub fn flight_metrics(setup: &Setup, sc: &Scales, ep: &Episode, agent: usize, trial: usize, kind: &str, start: usize) -> TrialMetrics {
    let cfg = &setup.cfg;
    let gamma = sc.gamma;
    let r = rewards(sc, ep);
    let mut mc = 0.0;
    let mut disc = 1.0;
    for v in &r {
        mc += disc * v;
        disc *= gamma;
    }
    let end_value = if ep.end.terminal() { sc.terminal_value } else { 0.0 };
    let mc_return = mc + disc * end_value;
    let boot = if ep.end.terminal() { sc.terminal_value } else { ep.final_q.iter().copied().fold(f32::NEG_INFINITY, f32::max) as f64 };
    let mc_return_bootstrapped = mc + disc * if boot.is_finite() { boot } else { 0.0 };
    let t = &cfg.task;
    let dt = cfg.frames_per_decision() as f64 * DT as f64;
    let within = |s: &Step| {
        ((s.h_ft as f64 - t.target_altitude_ft).abs() < t.capture_altitude_ft) && ((s.mach as f64 - t.target_mach).abs() < t.capture_mach)
    };
    let last = ep.steps.last();
    let final_abs_dh_ft = last.map_or(f64::NAN, |s| (s.h_ft as f64 - t.target_altitude_ft).abs());
    let final_abs_dmach = last.map_or(f64::NAN, |s| (s.mach as f64 - t.target_mach).abs());
    let captured = ep.end == End::TimeLimit && last.is_some_and(within);
    let q_abs_max = ep.steps.iter().flat_map(|s| s.q.iter()).map(|v| v.abs() as f64).fold(0.0, f64::max);
    TrialMetrics {
        agent,
        trial,
        kind: kind.into(),
        start,
        steps: ep.steps.len(),
        end: ep.end.name().into(),
        xi_mean: f64::NAN,
        xi_median: f64::NAN,
        accuracy: f64::NAN,
        q0: ep.steps.first().map_or(f64::NAN, |s| s.q.iter().copied().fold(f32::NEG_INFINITY, f32::max) as f64),
        mc_return,
        mc_return_bootstrapped,
        total_cost: ep.steps.iter().map(|s| s.cost).sum(),
        final_abs_dh_ft,
        final_abs_dmach,
        seconds_in_tolerance: ep.steps.iter().filter(|s| within(s)).count() as f64 * dt,
        captured,
        explore_fraction: ep.steps.iter().filter(|s| s.explored).count() as f64 / ep.steps.len().max(1) as f64,
        q_positive: false,
        q_abs_max,
    }
}

/// Trials before the Q > 0 alarm is armed: freshly initialised weights give Q-values
/// scattered around 0.
pub const ALARM_WARMUP_TRIALS: usize = 10;

/// The agent-side statistics of an episode: ξ and the Q > 0 alarm (armed after the
/// warm-up trials).
fn learner_metrics(m: &mut TrialMetrics, xi: &[f64], rewards: &[f64], ep: &Episode, trial: usize) {
    m.xi_mean = mean(xi);
    m.xi_median = median(xi);
    m.accuracy = 1.0 - m.xi_mean;
    let all_negative = rewards.iter().all(|r| *r < 0.0);
    m.q_positive = trial >= ALARM_WARMUP_TRIALS && all_negative && ep.steps.iter().any(|s| s.q.iter().any(|q| *q > 0.0));
}

/// Q-value rows (f64) of an episode: one per step plus the final state.
fn q_rows(ep: &Episode) -> Vec<Vec<f64>> {
    ep.steps
        .iter()
        .map(|s| s.q.iter().map(|v| *v as f64).collect())
        .chain(std::iter::once(ep.final_q.iter().map(|v| *v as f64).collect()))
        .collect()
}

/// Backward replay of one flight (the agent's own trial or a teacher lesson): λ-return
/// targets from `q` (Q-values per step and of the final state, as valued when the replay
/// starts, unless fresh targets are configured), then per-sample gradient steps from the last
/// step to the first.
fn replay(agent: &mut Agent, ep: &Episode, r: &[f64], q: &[Vec<f64>], end_value: Option<f64>) {
    let cfg = agent.cfg.clone();
    let (gamma, lambda) = (cfg.learning.gamma, cfg.learning.lambda);
    let actions: Vec<usize> = ep.steps.iter().map(|s| s.action).collect();
    let (eta, mom) = (cfg.network.learning_rate as f32, cfg.network.momentum as f32);
    let alpha = cfg.learning.advantage_alpha;
    let gap = |q: &[f64], a: usize| q.iter().copied().fold(f64::NEG_INFINITY, f64::max) - q[a];
    let t_len = ep.steps.len();
    for _ in 0..cfg.learning.replay_passes {
        if cfg.network.targets == "fresh" {
            let max = |v: &[f32]| v.iter().copied().fold(f32::NEG_INFINITY, f32::max) as f64;
            let mut g_next = 0.0;
            for t in (0..t_len).rev() {
                let g = if t + 1 == t_len {
                    r[t] + gamma * end_value.unwrap_or_else(|| max(&agent.net.forward(&ep.final_x).q))
                } else {
                    let qn = agent.net.forward(&ep.steps[t + 1].x).q;
                    let (lam, v) = match cfg.learning.method {
                        Method::Peng => (lambda, max(&qn)),
                        Method::Watkins => (if actions[t + 1] == policy::greedy(&qn) { lambda } else { 0.0 }, max(&qn)),
                        Method::Sarsa => (lambda, qn[actions[t + 1]] as f64),
                    };
                    r[t] + gamma * ((1.0 - lam) * v + lam * g_next)
                };
                let target = if alpha > 0.0 {
                    let qt: Vec<f64> = agent.net.forward(&ep.steps[t].x).q.iter().map(|v| *v as f64).collect();
                    g - alpha * gap(&qt, actions[t])
                } else {
                    g
                };
                agent.net.train(&ep.steps[t].x, actions[t], target as f32, eta, mom);
                g_next = g;
            }
        } else {
            let g = qlambda::targets(cfg.learning.method, gamma, lambda, r, &actions, q, end_value);
            for t in (0..t_len).rev() {
                let target = if alpha > 0.0 { g[t] - alpha * gap(&q[t], actions[t]) } else { g[t] };
                agent.net.train(&ep.steps[t].x, actions[t], target as f32, eta, mom);
            }
        }
    }
}

/// Replays an agent's trial backward with Q(λ) (and any teacher lessons), then runs a GA
/// generation. Returns the ξ of every step (with the Q-values of the trial).
pub fn learn(agent: &mut Agent, ep: &Episode, trial: usize, teacher: &[Episode]) -> Vec<f64> {
    let started = std::time::Instant::now();
    let xi = learn_inner(agent, ep, trial, teacher);
    LEARN_NS.fetch_add(started.elapsed().as_nanos() as u64, std::sync::atomic::Ordering::Relaxed);
    xi
}

fn learn_inner(agent: &mut Agent, ep: &Episode, trial: usize, teacher: &[Episode]) -> Vec<f64> {
    let cfg = agent.cfg.clone();
    let gamma = cfg.learning.gamma;
    let r = rewards(&agent.scales(), ep);
    let actions: Vec<usize> = ep.steps.iter().map(|s| s.action).collect();
    let q = q_rows(ep);
    let end_value = ep.end.terminal().then_some(agent.terminal_value);
    let (_, xi) = qlambda::bellman_errors(gamma, &r, &actions, &q, end_value, cfg.learning.xi_floor);
    let mut fit = FitnessSum::new(agent.net.hidden);
    for (s, x) in ep.steps.iter().zip(&xi) {
        fit.add(&s.hidden, *x);
    }
    if !cfg.network.momentum_across_trials {
        agent.net.reset_momentum();
    }
    replay(agent, ep, &r, &q, end_value);
    if cfg.learning.teacher_lessons > 0 && !teacher.is_empty() {
        for j in 0..cfg.learning.teacher_lessons {
            let lesson = &teacher[(trial * cfg.learning.teacher_lessons + j) % teacher.len()];
            let lr = rewards(&agent.scales(), lesson);
            // The teacher's states valued by the agent's network as it is now.
            let lq: Vec<Vec<f64>> = lesson
                .steps
                .iter()
                .map(|s| &s.x)
                .chain(std::iter::once(&lesson.final_x))
                .map(|x| agent.net.forward(x).q.iter().map(|v| *v as f64).collect())
                .collect();
            let lend = lesson.end.terminal().then_some(agent.terminal_value);
            replay(agent, lesson, &lr, &lq, lend);
            let m = cfg.learning.teacher_margin as f32;
            if m > 0.0 {
                let (eta, mom) = (cfg.network.learning_rate as f32, cfg.network.momentum as f32);
                for s in lesson.steps.iter().rev() {
                    let q = agent.net.forward(&s.x).q;
                    for (a, qa) in q.iter().enumerate() {
                        if a != s.action && *qa > q[s.action] - m {
                            agent.net.train(&s.x, a, q[s.action] - m, eta, mom);
                        }
                    }
                }
            }
        }
    }
    agent.trials_done = trial + 1;
    if cfg.ga.enabled && cfg.ga.every_trials > 0 && (trial + 1).is_multiple_of(cfg.ga.every_trials as usize) {
        let ga_started = std::time::Instant::now();
        let fitness = fit.fitness(&agent.net);
        let mut rng = agent.rng.clone();
        ga::generation(&mut agent.net, &fitness, &mut agent.ages, &cfg.ga, &mut rng);
        agent.rng = rng;
        GA_NS.fetch_add(ga_started.elapsed().as_nanos() as u64, std::sync::atomic::Ordering::Relaxed);
    }
    xi
}

/// Where a training trial's time went.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct TrialTiming {
    /// Flying the trial (observations, network forward passes, actions, the FDM).
    pub rollout_s: f64,
    /// Backward Q(λ) replay and the GA, all agents.
    pub learn_s: f64,
    /// Decisions flown, all agents.
    pub decisions: usize,
    /// Of the rollout: moving the history back from the device (0 on the CPU executor).
    pub transfer_s: f64,
    /// Of learning: the Q(λ) replay and the GA generation (wall time, split in the
    /// proportion of their thread time).
    pub replay_s: f64,
    pub ga_s: f64,
}

/// Flies one training trial for every agent, then replays and evolves each; returns the
/// trial's metrics rows and episodes.
pub fn train_trial(setup: &Setup, agents: &mut [Agent], batch: &mut Batch, trial: usize) -> (Vec<TrialMetrics>, Vec<Episode>) {
    let (rows, eps, _) = train_trial_timed(setup, agents, batch, trial);
    (rows, eps)
}

/// As [`train_trial`], with the time split.
pub fn train_trial_timed(
    setup: &Setup,
    agents: &mut [Agent],
    batch: &mut Batch,
    trial: usize,
) -> (Vec<TrialMetrics>, Vec<Episode>, TrialTiming) {
    let t0 = std::time::Instant::now();
    let starts: Vec<&[f32]> = (0..agents.len()).map(|_| setup.starts[0].as_slice()).collect();
    let pilot = Pilot::Agents { agents, eval: false, trial: trial as u32 };
    let episodes = fly(setup, batch, &starts, &pilot, &|i| i);
    learn_population(setup, agents, episodes, trial, t0, 0.0)
}

/// As [`train_trial_timed`], flown by `rollout` (e.g. the GPU backend) instead of [`fly`].
pub fn train_trial_with(
    setup: &Setup,
    agents: &mut [Agent],
    rollout: &mut dyn Rollout,
    trial: usize,
) -> Result<(Vec<TrialMetrics>, Vec<Episode>, TrialTiming), Error> {
    let t0 = std::time::Instant::now();
    let n = agents.len();
    let agent_of: Vec<usize> = (0..n).collect();
    let (episodes, transfer_s) = rollout.fly_agents(setup, agents, &vec![0; n], &agent_of, false, trial as u32)?;
    Ok(learn_population(setup, agents, episodes, trial, t0, transfer_s))
}

/// Replays and evolves every agent on its episode (after the rollout that began at `t0`).
fn learn_population(
    setup: &Setup,
    agents: &mut [Agent],
    episodes: Vec<Episode>,
    trial: usize,
    t0: std::time::Instant,
    transfer_s: f64,
) -> (Vec<TrialMetrics>, Vec<Episode>, TrialTiming) {
    use std::sync::atomic::Ordering;
    let t1 = std::time::Instant::now();
    let (learn0, ga0) = (LEARN_NS.load(Ordering::Relaxed), GA_NS.load(Ordering::Relaxed));
    let rows: Vec<TrialMetrics> = agents
        .par_iter_mut()
        .zip(episodes.par_iter())
        .map(|(a, ep)| {
            let sc = a.scales();
            let mut m = flight_metrics(setup, &sc, ep, a.index, trial, "train", 0);
            let xi = learn(a, ep, trial, &setup.teacher);
            learner_metrics(&mut m, &xi, &rewards(&sc, ep), ep, trial);
            if m.q_positive {
                a.q_positive_alarms += 1;
            }
            m
        })
        .collect();
    let learn_s = t1.elapsed().as_secs_f64();
    let (learn_ns, ga_ns) = (LEARN_NS.load(Ordering::Relaxed) - learn0, GA_NS.load(Ordering::Relaxed) - ga0);
    let ga_s = if learn_ns > 0 { learn_s * ga_ns as f64 / learn_ns as f64 } else { 0.0 };
    let timing = TrialTiming {
        rollout_s: (t1 - t0).as_secs_f64(),
        learn_s,
        decisions: episodes.iter().map(|e| e.steps.len()).sum(),
        transfer_s,
        replay_s: learn_s - ga_s,
        ga_s,
    };
    (rows, episodes, timing)
}

/// Evaluates agents (ε = eval ε) from every start: returns metrics rows and episodes, in the
/// order (start, agent).
pub fn evaluate(setup: &Setup, agents: &[Agent], trial: usize) -> (Vec<TrialMetrics>, Vec<Episode>) {
    let p = agents.len();
    let s = setup.starts.len();
    let mut batch = Batch::new(setup.model.clone(), p * s);
    let starts: Vec<&[f32]> = (0..p * s).map(|i| setup.starts[i / p].as_slice()).collect();
    let pilot = Pilot::Agents { agents, eval: true, trial: 0x8000_0000 | trial as u32 };
    let eps = fly(setup, &mut batch, &starts, &pilot, &|i| i % p);
    evaluation_metrics(setup, agents, trial, eps)
}

/// As [`evaluate`], flown by `rollout` (e.g. the GPU backend) instead of [`fly`].
pub fn evaluate_with(
    setup: &Setup,
    agents: &[Agent],
    trial: usize,
    rollout: &mut dyn Rollout,
) -> Result<(Vec<TrialMetrics>, Vec<Episode>), Error> {
    let p = agents.len();
    let s = setup.starts.len();
    let start_of: Vec<usize> = (0..p * s).map(|i| i / p).collect();
    let agent_of: Vec<usize> = (0..p * s).map(|i| i % p).collect();
    let (eps, _) = rollout.fly_agents(setup, agents, &start_of, &agent_of, true, 0x8000_0000 | trial as u32)?;
    Ok(evaluation_metrics(setup, agents, trial, eps))
}

/// The metrics rows of evaluation flights (in the order (start, agent)).
fn evaluation_metrics(setup: &Setup, agents: &[Agent], trial: usize, eps: Vec<Episode>) -> (Vec<TrialMetrics>, Vec<Episode>) {
    let p = agents.len();
    let rows = eps
        .iter()
        .enumerate()
        .map(|(i, ep)| {
            let a = &agents[i % p];
            let sc = a.scales();
            let mut m = flight_metrics(setup, &sc, ep, a.index, trial, "eval", i / p);
            let r = rewards(&sc, ep);
            let actions: Vec<usize> = ep.steps.iter().map(|s| s.action).collect();
            let end_value = ep.end.terminal().then_some(a.terminal_value);
            let (_, xi) = qlambda::bellman_errors(sc.gamma, &r, &actions, &q_rows(ep), end_value, a.cfg.learning.xi_floor);
            learner_metrics(&mut m, &xi, &r, ep, trial);
            m
        })
        .collect();
    (rows, eps)
}

/// Flies a baseline from every start. The flights of a hold-trim or proportional pilot depend
/// only on the starts, the task, the cost, the tableau and γ (shaping), so they are flown once
/// per setup and those settings and reused (an evaluation per sweep member asks again and
/// again); the metrics are recomputed under the setup's current reward scale.
pub fn baseline(setup: &Setup, pilot: &Pilot, name: &str) -> (Vec<TrialMetrics>, Vec<Episode>) {
    let c = &setup.cfg;
    let key = match pilot {
        Pilot::Noop => Some("noop".to_string()),
        Pilot::Proportional(g) => Some(format!("p {g:?}")),
        Pilot::Agents { .. } => None,
    }
    .map(|p| format!("{name}|{p}|{:?}|{:?}|{:?}|{}", c.task, c.cost, c.policy, c.learning.gamma));
    let cached = key.as_ref().and_then(|k| setup.baseline_flights.lock().ok()?.get(k).cloned());
    let eps: Vec<Episode> = match cached {
        Some(eps) => eps.as_ref().clone(),
        None => {
            let mut batch = Batch::new(setup.model.clone(), setup.starts.len());
            let starts: Vec<&[f32]> = setup.starts.iter().map(|v| v.as_slice()).collect();
            let eps = fly(setup, &mut batch, &starts, pilot, &|_| 0);
            if let (Some(k), Ok(mut m)) = (key, setup.baseline_flights.lock()) {
                m.insert(k, Arc::new(eps.clone()));
            }
            eps
        }
    };
    let sc = setup.scales();
    let rows = eps.iter().enumerate().map(|(i, ep)| flight_metrics(setup, &sc, ep, 0, 0, name, i)).collect();
    (rows, eps)
}
