//! Running a plan (or one shard of it): members whose configs can share a batch
//! ([`trainer::compatible`], same trial count) are packed into one population batch, so one
//! rollout flies many of them; each member then gets its own evaluation, summary, metrics
//! and checkpoint in its directory.
//!
//! Nothing is lost: metrics are flushed every trial; the in-progress members' state (network,
//! GA ages, random generator, trial count) is saved every `checkpoint_every` trials and when
//! a stop is asked for (SIGTERM/SIGINT/SIGUSR1 in `ftma sweep run`); `result.json` is
//! written last, atomically. A rerun skips finished members and continues the others from
//! their saved state, truncating their metrics to it, so it ends with the results an
//! uninterrupted run gives.

use crate::backend::Backend;
use crate::error::Error;
use crate::fdm::cpu::{Batch, DT};
use crate::fdm::ir::Model;
use crate::fdm::props::b;
use crate::report::tensorboard::EventWriter;
use crate::rng::Pcg32;
use crate::sweep::plan::{member_json, Member, Plan};
use crate::sweep::shard::Shard;
use crate::train::checkpoint;
use crate::train::config::TrainConfig;
use crate::train::es::{EsSnapshot, Resume, SearchSnapshot, SearchState};
use crate::train::eval::write_trajectory;
use crate::train::meta;
use crate::train::metrics::{median, Summary, TrialMetrics, CSV_HEADER};
use crate::train::run::{evaluate_and_summarise_with, rollout_of, save_checkpoints};
use crate::train::trainer::{self, Agent, Setup};
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// How to run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    pub shard: Shard,
    /// Save in-progress state every this many trials (0: only when stopped).
    pub checkpoint_every: usize,
    /// Most members per batch (0: no limit).
    pub max_batch: usize,
    pub quiet: bool,
    /// Per-batch progress lines (`--progress never` and `--quiet` turn them off).
    pub progress: bool,
    /// TensorBoard scalars in every member's directory (`--tensorboard`).
    pub tensorboard: bool,
    /// Set (by a signal handler) to stop after the current trial.
    pub stop: Arc<AtomicBool>,
    /// The executor of the members' trials (training and evaluation; the baselines always fly
    /// on the CPU executor). On a GPU, one dispatch carries every member of a batch.
    pub backend: Backend,
}

impl RunOptions {
    /// Defaults: all members, state every 25 trials, no batch limit.
    pub fn new(shard: Shard) -> Self {
        RunOptions {
            shard,
            checkpoint_every: 25,
            max_batch: 0,
            quiet: true,
            progress: false,
            tensorboard: false,
            stop: Arc::new(AtomicBool::new(false)),
            backend: Backend::Cpu,
        }
    }
}

/// What a run did.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RunReport {
    pub planned: usize,
    pub shard: String,
    pub in_shard: usize,
    /// Already complete before this run.
    pub skipped: usize,
    /// Continued from saved state.
    pub resumed: usize,
    /// Completed by this run.
    pub completed: usize,
    pub batches: usize,
    /// Stopped early (a signal): the in-progress members' state was saved.
    pub interrupted: bool,
    pub saved: usize,
    pub wall_s: f64,
}

/// A member's directory.
pub fn member_dir(out: &Path, id: &str) -> PathBuf {
    out.join("members").join(id)
}

/// Writes `text` to `path` atomically (a temporary file beside it, then a rename).
pub fn write_atomic(path: &Path, text: &str) -> Result<(), Error> {
    let name = path.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.tmp{}", std::process::id()));
    std::fs::write(&tmp, text).map_err(|e| Error::io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| Error::io(path, e))
}

/// Whether a member's result.json says it is complete.
pub fn is_complete(dir: &Path) -> bool {
    std::fs::read_to_string(dir.join("result.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .is_some_and(|v| v["status"] == "complete")
}

/// Parses a metrics.csv row (written with Rust's shortest round-trip float formatting, so
/// the values read back are exactly those written; JSON's NaN-as-null and float parsing are
/// not exact, so the CSV is what a resume reads).
pub fn parse_csv_row(line: &str) -> Option<TrialMetrics> {
    let c: Vec<&str> = line.split(',').collect();
    if c.len() != CSV_HEADER.split(',').count() {
        return None;
    }
    let f = |i: usize| c[i].parse::<f64>().ok();
    let u = |i: usize| c[i].parse::<usize>().ok();
    let b = |i: usize| c[i].parse::<bool>().ok();
    Some(TrialMetrics {
        agent: u(0)?,
        trial: u(1)?,
        kind: c[2].to_string(),
        start: u(3)?,
        steps: u(4)?,
        end: c[5].to_string(),
        xi_mean: f(6)?,
        xi_median: f(7)?,
        accuracy: f(8)?,
        q0: f(9)?,
        mc_return: f(10)?,
        mc_return_bootstrapped: f(11)?,
        total_cost: f(12)?,
        final_abs_dh_ft: f(13)?,
        final_abs_dmach: f(14)?,
        seconds_in_tolerance: f(15)?,
        captured: b(16)?,
        explore_fraction: f(17)?,
        q_positive: b(18)?,
        q_abs_max: f(19)?,
    })
}

/// Reads the rows of a metrics.csv (stopping at a torn or foreign line).
pub fn read_metrics(path: &Path) -> Vec<TrialMetrics> {
    let Ok(text) = std::fs::read_to_string(path) else { return vec![] };
    let mut lines = text.lines();
    if lines.next() != Some(CSV_HEADER) {
        return vec![];
    }
    lines.map_while(parse_csv_row).collect()
}

/// A member's metrics files, appended to and flushed every trial.
struct Metrics {
    jsonl: std::fs::File,
    csv: std::fs::File,
    dir: PathBuf,
    tensorboard: Option<EventWriter>,
}

impl Metrics {
    /// Starts the files afresh with `prior` (the lines kept from an earlier run, verbatim),
    /// and with `tensorboard` a new event file (a resumed member's earlier files stay).
    fn create(dir: &Path, prior_jsonl: &[String], prior_csv: &[String], tensorboard: bool) -> Result<Self, Error> {
        let mut j = prior_jsonl.join("\n");
        if !j.is_empty() {
            j.push('\n');
        }
        let mut c = format!("{CSV_HEADER}\n");
        for l in prior_csv {
            c.push_str(l);
            c.push('\n');
        }
        write_atomic(&dir.join("metrics.jsonl"), &j)?;
        write_atomic(&dir.join("metrics.csv"), &c)?;
        let open = |name: &str| {
            let p = dir.join(name);
            std::fs::OpenOptions::new().append(true).open(&p).map_err(|e| Error::io(&p, e))
        };
        let tensorboard = match tensorboard {
            true => Some(EventWriter::create(dir).map_err(|e| Error::io(dir.join("events.out.tfevents.*"), e))?),
            false => None,
        };
        Ok(Metrics { jsonl: open("metrics.jsonl")?, csv: open("metrics.csv")?, dir: dir.to_path_buf(), tensorboard })
    }

    /// Appends rows as `MetricsWriter` writes them.
    fn write(&mut self, rows: &[TrialMetrics]) -> Result<(), Error> {
        use std::io::Write;
        let (mut js, mut cs) = (String::new(), String::new());
        for r in rows {
            js.push_str(&serde_json::to_string(r).unwrap_or_default());
            js.push('\n');
            cs.push_str(&r.csv_row());
            cs.push('\n');
        }
        self.jsonl.write_all(js.as_bytes()).map_err(|e| Error::io(self.dir.join("metrics.jsonl"), e))?;
        self.csv.write_all(cs.as_bytes()).map_err(|e| Error::io(self.dir.join("metrics.csv"), e))?;
        if let Some(tb) = self.tensorboard.as_mut() {
            tb.rows(rows).map_err(|e| Error::io(tb.path(), e))?;
        }
        Ok(())
    }
}

/// A member's saved training state.
#[derive(Debug, Clone)]
struct State {
    net: crate::agent::network::QNet,
    trials_done: usize,
    /// What the learning rule carries besides the network.
    learner: Learner,
    rows: Vec<TrialMetrics>,
    /// The metrics lines of those rows, verbatim.
    jsonl: Vec<String>,
    csv: Vec<String>,
}

/// The learning rule's part of a saved state.
#[derive(Debug, Clone)]
enum Learner {
    /// Q(λ) and the GA: hidden-node ages, the agent's generator, alarms so far.
    QLambda { ages: Vec<u32>, rng: Pcg32, q_positive_alarms: usize },
    /// An evolution-strategy search (its centre weights are the network).
    Es { search: SearchState, start_rng: Pcg32 },
}

const STATE_FILE: &str = "state.safetensors";
const Q_STATE_FORMAT: &str = "ftma-sweep-state-1";
const ES_STATE_FORMAT: &str = "ftma-sweep-es-state-1";

fn json<T: serde::Serialize>(v: &T) -> String {
    serde_json::to_string(v).unwrap_or_default()
}

/// Saves an in-progress agent (one file, written atomically).
fn save_state(dir: &Path, m: &Member, a: &Agent) -> Result<(), Error> {
    let meta = BTreeMap::from([
        ("format".to_string(), Q_STATE_FORMAT.to_string()),
        ("member".to_string(), m.id.clone()),
        ("agent".to_string(), a.index.to_string()),
        ("trials_done".to_string(), a.trials_done.to_string()),
        ("q_positive_alarms".to_string(), a.q_positive_alarms.to_string()),
        ("rng".to_string(), json(&a.rng)),
    ]);
    checkpoint::save_agent(&dir.join(STATE_FILE), &a.net, &a.ages, &meta)
}

/// Saves an evolution-strategy member's search after a generation (one file, atomically).
fn save_es_state(dir: &Path, m: &Member, snap: &EsSnapshot) -> Result<(), Error> {
    let s = &snap.searches[0];
    let meta = BTreeMap::from([
        ("format".to_string(), ES_STATE_FORMAT.to_string()),
        ("member".to_string(), m.id.clone()),
        ("trials_done".to_string(), snap.generations.to_string()),
        ("adam_m".to_string(), json(&s.state.m)),
        ("adam_v".to_string(), json(&s.state.v)),
        ("adam_step".to_string(), s.state.step.to_string()),
        ("rng".to_string(), json(&s.state.rng)),
        ("start_rng".to_string(), json(&snap.start_rng)),
    ]);
    checkpoint::save_agent(&dir.join(STATE_FILE), &s.net, &vec![0; s.net.hidden], &meta)
}

/// Loads a member's saved state (either learning rule's) with its metrics rows up to it;
/// None (start afresh) when there is none or it does not fit.
fn load_state(dir: &Path, m: &Member, quiet: bool) -> Option<State> {
    let p = dir.join(STATE_FILE);
    if !p.exists() {
        return None;
    }
    let warn = |why: &str| {
        if !quiet {
            crate::log::warn(format!("member {}: {}: {why}; starting it afresh", m.id, p.display()));
        }
    };
    let (net, ages, meta) = checkpoint::load_agent(&p).map_err(|e| warn(&e.to_string())).ok()?;
    let get = |k: &str| meta.get(k).cloned().unwrap_or_default();
    let es = m.cfg.learning.algorithm == "es";
    let learner = (|| -> Option<Learner> {
        let rng = serde_json::from_str(&get("rng")).ok()?;
        Some(match get("format").as_str() {
            ES_STATE_FORMAT if es => Learner::Es {
                search: SearchState {
                    m: serde_json::from_str(&get("adam_m")).ok()?,
                    v: serde_json::from_str(&get("adam_v")).ok()?,
                    step: get("adam_step").parse().ok()?,
                    rng,
                },
                start_rng: serde_json::from_str(&get("start_rng")).ok()?,
            },
            Q_STATE_FORMAT if !es => Learner::QLambda { ages, rng, q_positive_alarms: get("q_positive_alarms").parse().unwrap_or(0) },
            _ => return None,
        })
    })();
    let trials_done: Option<usize> = get("trials_done").parse().ok();
    let (Some(learner), Some(trials_done)) = (learner, trials_done) else {
        warn("saved state belongs to another configuration");
        return None;
    };
    if get("member") != m.id || trials_done > m.cfg.trials || net.hidden != m.cfg.network.hidden {
        warn("saved state belongs to another configuration");
        return None;
    }
    // A search trains its member as the only agent of a one-agent run: agent 0.
    let agent = if es { 0 } else { m.index };
    let Some((rows, jsonl, csv)) = prior_metrics(dir, agent, trials_done) else {
        warn("metrics do not reach the saved trial");
        return None;
    };
    Some(State { net, trials_done, learner, rows, jsonl, csv })
}

/// A member's first `n` training rows (of agent `agent`) from its metrics.csv (exact), with
/// their metrics.jsonl and metrics.csv lines verbatim; None when the files do not hold them.
fn prior_metrics(dir: &Path, agent: usize, n: usize) -> Option<(Vec<TrialMetrics>, Vec<String>, Vec<String>)> {
    // The first `n` rows are the training trials (evaluation rows come last).
    let rows: Vec<TrialMetrics> = read_metrics(&dir.join("metrics.csv")).into_iter().take(n).collect();
    let jsonl: Vec<String> =
        std::fs::read_to_string(dir.join("metrics.jsonl")).unwrap_or_default().lines().take(n).map(str::to_string).collect();
    let csv: Vec<String> =
        std::fs::read_to_string(dir.join("metrics.csv")).unwrap_or_default().lines().skip(1).take(n).map(str::to_string).collect();
    let ok = rows.len() == n
        && jsonl.len() == n
        && rows.iter().enumerate().all(|(i, r)| r.trial == i && r.kind == "train" && r.agent == agent)
        && jsonl.iter().all(|l| serde_json::from_str::<serde_json::Value>(l).is_ok());
    ok.then_some((rows, jsonl, csv))
}

/// Whether two members can fly in one batch: [`trainer::compatible`], the same number of
/// trials, the same discount when a shaping term uses it, and the same teacher flights when
/// they take lessons (the batch's setup flies one set).
pub fn can_share(a: &TrainConfig, b: &TrainConfig) -> bool {
    let teacher = |c: &TrainConfig| (c.learning.teacher_lessons > 0).then_some((c.seed, c.learning.teacher_flights));
    // An evolution-strategy member is trained alone (its search is its own batch).
    let qlambda = |c: &TrainConfig| c.learning.algorithm == "qlambda";
    qlambda(a)
        && qlambda(b)
        && trainer::compatible(a, b)
        && a.trials == b.trials
        && (a.cost.shaping_weight == b.cost.shaping_weight)
        && (a.cost.shaping_weight == 0.0 || a.learning.gamma == b.learning.gamma)
        && teacher(a) == teacher(b)
}

/// Groups member positions (in plan order) into compatible groups.
pub fn groups<'a>(members: impl IntoIterator<Item = &'a Member>) -> Vec<Vec<usize>> {
    let mut groups: Vec<(TrainConfig, Vec<usize>)> = vec![];
    for m in members {
        match groups.iter_mut().find(|(c, _)| can_share(c, &m.cfg)) {
            Some((_, g)) => g.push(m.position),
            None => groups.push((m.cfg.clone(), vec![m.position])),
        }
    }
    groups.into_iter().map(|(_, g)| g).collect()
}

/// A setup for members of one group that share a seed (the seed places the perturbed
/// evaluation starts, as in a stand-alone run of the member's config). Setups of one
/// aircraft share its loaded model (`models`, by aircraft name and JSBSim root).
fn make_setup(cfg: &TrainConfig, models: &mut BTreeMap<(String, Option<String>), Arc<Model>>) -> Result<Setup, Error> {
    let key = (cfg.aircraft.name.clone(), cfg.aircraft.jsbsim_root.clone());
    let model = match models.get(&key) {
        Some(m) => m.clone(),
        None => {
            let m = Arc::new(Setup::load_model(cfg)?);
            models.insert(key, m.clone());
            m
        }
    };
    Setup::with_model(cfg.clone(), model)
}

/// Fresh or restored agents for `members`, flown by `setup`.
fn agents_for(setup: &Setup, members: &[&Member], states: &mut [Option<State>]) -> Vec<Agent> {
    members
        .iter()
        .zip(states.iter_mut())
        .map(|(m, st)| {
            let mut a = Agent::with_config(m.index, setup, Arc::new(m.cfg.clone()));
            if let Some(s) = st {
                a.net = s.net.clone();
                a.trials_done = s.trials_done;
                if let Learner::QLambda { ages, rng, q_positive_alarms } = &s.learner {
                    (a.ages, a.rng, a.q_positive_alarms) = (ages.clone(), rng.clone(), *q_positive_alarms);
                }
            }
            a
        })
        .collect()
}

/// A batch for `members`, each lane numbered by its member's index (so any random numbers
/// the model draws are the member's own, wherever it is packed).
pub fn batch_for(setup: &Setup, indices: &[usize]) -> Batch {
    let mut batch = Batch::new(setup.model.clone(), indices.len());
    for (lane, idx) in indices.iter().enumerate() {
        batch.set(b::INSTANCE, lane, (idx & 0xff_ffff) as f32);
    }
    batch
}

/// Evaluates one trained member (its config swapped into `setup` for the call, so the
/// summary, baselines and checkpoint sidecar are those of a stand-alone run of it) and, with
/// `dir`, writes its trajectories and checkpoint.
#[allow(clippy::too_many_arguments, reason = "a member, its context and the executor")]
pub fn evaluate_member(
    setup: &mut Setup,
    cfg: &TrainConfig,
    agent: &Agent,
    rows: &[Vec<TrialMetrics>],
    dir: Option<&Path>,
    wall_s: f64,
    rollout: Option<&mut dyn trainer::Rollout>,
    backend: &str,
) -> Result<(Summary, Vec<TrialMetrics>), Error> {
    let saved_cfg = std::mem::replace(&mut setup.cfg, cfg.clone());
    let saved = (setup.reward_scale, setup.terminal_value);
    (setup.reward_scale, setup.terminal_value) = trainer::scales(cfg);
    let r =
        evaluate_and_summarise_with(setup, std::slice::from_ref(agent), dir, rows, wall_s, rollout, backend).and_then(|(s, eval_rows)| {
            if let Some(d) = dir {
                save_checkpoints(&d.join("checkpoints"), setup, std::slice::from_ref(agent))?;
            }
            Ok((s, eval_rows))
        });
    setup.cfg = saved_cfg;
    (setup.reward_scale, setup.terminal_value) = saved;
    r
}

/// Runs the shard's members of `plan` into `out`.
pub fn run(plan: &Plan, out: &Path, opts: &RunOptions) -> Result<RunReport, Error> {
    let started = std::time::Instant::now();
    let say = |s: String| {
        if !opts.quiet {
            crate::log::info(s);
        }
    };
    std::fs::create_dir_all(out.join("members")).map_err(|e| Error::io(out.join("members"), e))?;
    let spec_copy = out.join("sweep.toml");
    if let Ok(old) = std::fs::read_to_string(&spec_copy) {
        if old != plan.spec_text {
            say(format!(
                "note: {} differs from {}; members are matched by id, finished ones are kept",
                spec_copy.display(),
                plan.spec_path.display()
            ));
        }
    }
    write_atomic(&spec_copy, &plan.spec_text)?;
    write_atomic(&out.join("members.jsonl"), &plan.jsonl())?;
    let mine: Vec<&Member> = plan.members.iter().filter(|m| opts.shard.takes(m.position)).collect();
    let mut report = RunReport {
        planned: plan.members.len(),
        shard: format!("{}/{} ({})", opts.shard.index, opts.shard.count, opts.shard.source),
        in_shard: mine.len(),
        skipped: 0,
        resumed: 0,
        completed: 0,
        batches: 0,
        interrupted: false,
        saved: 0,
        wall_s: 0.0,
    };
    say(format!("ftma sweep: {} member(s) planned; shard {} takes {}", plan.members.len(), report.shard, mine.len()));
    // Pending members with their saved state.
    let mut pending: Vec<(&Member, Option<State>)> = vec![];
    for m in mine {
        let dir = member_dir(out, &m.id);
        if is_complete(&dir) {
            report.skipped += 1;
            continue;
        }
        let st = load_state(&dir, m, opts.quiet);
        if st.is_some() {
            report.resumed += 1;
        }
        pending.push((m, st));
    }
    if report.skipped > 0 {
        say(format!("{} member(s) already complete, skipped", report.skipped));
    }
    // Batches: compatible members at the same trial, at most max_batch each.
    let by_pos: BTreeMap<usize, usize> = pending.iter().enumerate().map(|(k, (m, _))| (m.position, k)).collect();
    let mut batches: Vec<(usize, Vec<usize>)> = vec![];
    for (g, group) in groups(pending.iter().map(|(m, _)| *m)).into_iter().enumerate() {
        let mut by_trial: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
        for pos in group {
            let k = by_pos[&pos];
            by_trial.entry(pending[k].1.as_ref().map_or(0, |s| s.trials_done)).or_default().push(k);
        }
        for ks in by_trial.into_values() {
            let size = if opts.max_batch == 0 { ks.len() } else { opts.max_batch };
            for c in ks.chunks(size.max(1)) {
                batches.push((g, c.to_vec()));
            }
        }
    }
    let total = batches.len();
    let mut setups: BTreeMap<(usize, u64), Setup> = BTreeMap::new();
    let mut models = BTreeMap::new();
    let mut slots: Vec<Option<(&Member, Option<State>)>> = pending.into_iter().map(Some).collect();
    for (bi, (g, ks)) in batches.into_iter().enumerate() {
        if opts.stop.load(Ordering::SeqCst) {
            report.interrupted = true;
            break;
        }
        let taken: Vec<(&Member, Option<State>)> = ks.iter().map(|&k| slots[k].take().expect("each member is in one batch")).collect();
        let members: Vec<&Member> = taken.iter().map(|(m, _)| *m).collect();
        let mut states: Vec<Option<State>> = taken.into_iter().map(|(_, s)| s).collect();
        for m in &members {
            if let std::collections::btree_map::Entry::Vacant(e) = setups.entry((g, m.seed)) {
                e.insert(make_setup(&m.cfg, &mut models)?);
            }
        }
        let first = states[0].as_ref().map_or(0, |s| s.trials_done);
        let trials = members[0].cfg.trials;
        say(format!(
            "batch {}/{}: {} member(s) packed, trials {}..{} on {}",
            bi + 1,
            total,
            members.len(),
            first,
            trials,
            members[0].cfg.aircraft.name
        ));
        let outcome = run_batch(out, &members, &mut states, g, &mut setups, opts, first, trials)?;
        report.batches += 1;
        match outcome {
            BatchOutcome::Done => report.completed += members.len(),
            BatchOutcome::Stopped { finished, saved } => {
                report.interrupted = true;
                report.completed += finished;
                report.saved += saved;
                break;
            }
        }
    }
    report.wall_s = started.elapsed().as_secs_f64();
    Ok(report)
}

enum BatchOutcome {
    Done,
    /// Stopped; `finished` members of the batch completed first, `saved` have their state
    /// saved to continue from.
    Stopped {
        finished: usize,
        saved: usize,
    },
}

#[allow(clippy::too_many_arguments, reason = "one batch's context, passed once")]
fn run_batch(
    out: &Path,
    members: &[&Member],
    states: &mut [Option<State>],
    group: usize,
    setups: &mut BTreeMap<(usize, u64), Setup>,
    opts: &RunOptions,
    first: usize,
    trials: usize,
) -> Result<BatchOutcome, Error> {
    if members[0].cfg.learning.algorithm == "es" {
        return run_es_member(out, members[0], states[0].take(), group, setups, opts);
    }
    let t0 = std::time::Instant::now();
    let dirs: Vec<PathBuf> = members.iter().map(|m| member_dir(out, &m.id)).collect();
    let train_setup = &setups[&(group, members[0].seed)];
    let mut agents = agents_for(train_setup, members, states);
    let mut rows: Vec<Vec<Vec<TrialMetrics>>> = vec![];
    let mut writers = Vec::with_capacity(members.len());
    for ((m, d), st) in members.iter().zip(&dirs).zip(states.iter_mut()) {
        std::fs::create_dir_all(d.join("trajectories")).map_err(|e| Error::io(d, e))?;
        write_atomic(&d.join("config.toml"), &m.cfg.to_toml())?;
        write_atomic(&d.join("member.json"), &serde_json::to_string_pretty(&member_json(m)).unwrap_or_default())?;
        write_member_meta(d, m, &opts.backend, (first > 0).then_some(first))?;
        let st = st.take();
        let (prior_jsonl, prior_csv) = st.as_ref().map_or((&[][..], &[][..]), |s| (&s.jsonl[..], &s.csv[..]));
        writers.push(Metrics::create(d, prior_jsonl, prior_csv, opts.tensorboard)?);
        rows.push(st.map(|s| s.rows.into_iter().map(|r| vec![r]).collect()).unwrap_or_default());
    }
    let indices: Vec<usize> = members.iter().map(|m| m.index).collect();
    let mut batch = batch_for(train_setup, &indices);
    let mut rollout = rollout_of(&opts.backend);
    let dt = train_setup.cfg.frames_per_decision() as f64 * DT as f64;
    let n_actions = train_setup.tableau.len();
    let every = (trials / 10).max(1);
    for trial in first..trials {
        let (trial_rows, eps, _) = match rollout.as_mut() {
            Some(r) => trainer::train_trial_with(train_setup, &mut agents, r.as_mut(), trial)?,
            None => trainer::train_trial_timed(train_setup, &mut agents, &mut batch, trial),
        };
        for (k, r) in trial_rows.into_iter().enumerate() {
            writers[k].write(std::slice::from_ref(&r))?;
            rows[k].push(vec![r]);
        }
        if trial + 1 == trials {
            for (k, ep) in eps.iter().enumerate() {
                let p = dirs[k].join("trajectories").join(format!("train_last_agent{:03}.csv", agents[k].index));
                write_trajectory(&p, ep, dt, n_actions)?;
            }
        }
        if opts.progress && ((trial + 1).is_multiple_of(every) || trial + 1 == trials) {
            let acc = median(&rows.iter().filter_map(|r| r.last()).map(|r| r[0].accuracy).collect::<Vec<_>>());
            crate::log::progress(format!(
                "  trial {}/{}  accuracy(median) {:.3}  {:.1}s",
                trial + 1,
                trials,
                acc,
                t0.elapsed().as_secs_f64()
            ));
        }
        let stop = opts.stop.load(Ordering::SeqCst);
        // Periodically, and after the last trial (so a kill during the evaluations loses no
        // training).
        let periodic = opts.checkpoint_every > 0 && ((trial + 1).is_multiple_of(opts.checkpoint_every) || trial + 1 == trials);
        if (trial + 1 < trials && stop) || periodic {
            for ((m, a), d) in members.iter().zip(&agents).zip(&dirs) {
                save_state(d, m, a)?;
            }
            if stop && trial + 1 < trials {
                for d in &dirs {
                    meta::finish(d, "interrupted", t0.elapsed().as_secs_f64())?;
                }
                if !opts.quiet {
                    crate::log::warn(format!(
                        "stopped after trial {}: state of {} member(s) saved; rerun to continue",
                        trial + 1,
                        members.len()
                    ));
                }
                return Ok(BatchOutcome::Stopped { finished: 0, saved: members.len() });
            }
        }
    }
    let train_s = t0.elapsed().as_secs_f64();
    // Evaluation rows are appended through new handles (every write above was flushed).
    drop(writers);
    // Evaluate: members sharing a seed share a setup (used one at a time); seeds in parallel.
    let mut by_seed: BTreeMap<u64, Vec<usize>> = BTreeMap::new();
    for (k, m) in members.iter().enumerate() {
        by_seed.entry(m.seed).or_default().push(k);
    }
    let mut work: Vec<(Setup, Vec<usize>)> =
        by_seed.into_iter().map(|(seed, ks)| (setups.remove(&(group, seed)).expect("setup made for each seed"), ks)).collect();
    // A stop during the evaluations leaves the members not yet evaluated with their trained
    // state saved, so a rerun only evaluates them.
    let evaluate_all = |setup: &mut Setup, ks: &[usize], mut rollout: Option<&mut dyn trainer::Rollout>| {
        let mut out = vec![];
        for &k in ks.iter() {
            if opts.stop.load(Ordering::SeqCst) {
                let saved = save_state(&dirs[k], members[k], &agents[k]);
                out.push(saved.and_then(|_| meta::finish(&dirs[k], "interrupted", t0.elapsed().as_secs_f64())).map(|_| false));
                continue;
            }
            let t1 = std::time::Instant::now();
            let r = rollout.as_mut().map(|r| &mut **r as &mut dyn trainer::Rollout);
            out.push(finish_member(setup, members[k], &agents[k], &rows[k], &dirs[k], train_s, t1, r, opts).map(|_| true));
        }
        out
    };
    // On the CPU the seeds evaluate in parallel; one device evaluates them one after another.
    let results: Vec<Result<bool, Error>> = match rollout.as_mut() {
        Some(r) => work.iter_mut().flat_map(|(setup, ks)| evaluate_all(setup, ks, Some(r.as_mut()))).collect(),
        None => work.par_iter_mut().flat_map_iter(|(setup, ks)| evaluate_all(setup, ks, None)).collect(),
    };
    for (setup, ks) in work {
        setups.insert((group, members[ks[0]].seed), setup);
    }
    let mut finished = 0;
    for r in results {
        finished += r? as usize;
    }
    if finished < members.len() {
        if !opts.quiet {
            crate::log::warn(format!(
                "stopped during evaluation: {} member(s) complete, {} saved trained for a rerun",
                finished,
                members.len() - finished
            ));
        }
        return Ok(BatchOutcome::Stopped { finished, saved: members.len() - finished });
    }
    Ok(BatchOutcome::Done)
}

/// An evolution-strategy member (`learning.algorithm = "es"`): one search trained alone by
/// [`crate::train::es::train`] on the run's backend, then evaluated as any member. Its search
/// is saved every `checkpoint_every` generations, after the last and when stopped, and a
/// rerun continues it from there, ending with the results an uninterrupted run gives.
fn run_es_member(
    out: &Path,
    m: &Member,
    saved: Option<State>,
    group: usize,
    setups: &mut BTreeMap<(usize, u64), Setup>,
    opts: &RunOptions,
) -> Result<BatchOutcome, Error> {
    let t0 = std::time::Instant::now();
    let dir = member_dir(out, &m.id);
    std::fs::create_dir_all(dir.join("trajectories")).map_err(|e| Error::io(&dir, e))?;
    write_atomic(&dir.join("config.toml"), &m.cfg.to_toml())?;
    write_atomic(&dir.join("member.json"), &serde_json::to_string_pretty(&member_json(m)).unwrap_or_default())?;
    write_member_meta(&dir, m, &opts.backend, saved.as_ref().map(|s| s.trials_done).filter(|&g| g > 0))?;
    let (resume, prior_jsonl, prior_csv) = match saved {
        Some(State { net, trials_done, learner: Learner::Es { search, start_rng }, rows, jsonl, csv }) => {
            let snapshot = EsSnapshot { generations: trials_done, searches: vec![SearchSnapshot { net, state: search }], start_rng };
            (Some(Resume { snapshot, rows: rows.into_iter().map(|r| vec![r]).collect() }), jsonl, csv)
        }
        _ => (None, vec![], vec![]),
    };
    let mut writer = Metrics::create(&dir, &prior_jsonl, &prior_csv, opts.tensorboard)?;
    let mut cfg = m.cfg.clone();
    cfg.agents = 1;
    let setup = setups.get_mut(&(group, m.seed)).expect("setup made for each seed");
    let mut rollout = rollout_of(&opts.backend);
    let mut write_error = None;
    let on = rollout.as_mut().map(|r| &mut **r as &mut dyn trainer::Rollout);
    let (agents, rows) = crate::train::es::train(setup, &cfg, !opts.progress, on, resume, |gen, rows, snap| {
        let stop = opts.stop.load(Ordering::SeqCst);
        let periodic = opts.checkpoint_every > 0 && ((gen + 1).is_multiple_of(opts.checkpoint_every) || gen + 1 == cfg.trials);
        let written = writer.write(rows).and_then(|_| if stop || periodic { save_es_state(&dir, m, snap) } else { Ok(()) });
        if let Err(e) = written {
            write_error.get_or_insert(e);
        }
        write_error.is_none() && !stop
    })?;
    if let Some(e) = write_error {
        return Err(e);
    }
    drop(writer);
    if rows.len() < cfg.trials {
        meta::finish(&dir, "interrupted", t0.elapsed().as_secs_f64())?;
        if !opts.quiet {
            crate::log::warn(format!(
                "stopped after generation {} of {}: search of member {} saved; rerun to continue",
                rows.len(),
                cfg.trials,
                m.id
            ));
        }
        return Ok(BatchOutcome::Stopped { finished: 0, saved: 1 });
    }
    let train_s = t0.elapsed().as_secs_f64();
    let on = rollout.as_mut().map(|r| &mut **r as &mut dyn trainer::Rollout);
    finish_member(setup, m, &agents[0], &rows, &dir, train_s, std::time::Instant::now(), on, opts)?;
    Ok(BatchOutcome::Done)
}

/// Writes a member's meta.json as it starts (or resumes from trial `resumed`).
fn write_member_meta(dir: &Path, m: &Member, backend: &Backend, resumed: Option<usize>) -> Result<(), Error> {
    let info = meta::RunInfo { cfg: &m.cfg, backend, member: Some(&m.id), resumed_from_trial: resumed };
    meta::RunMeta::start(&info).write(dir)
}

/// Evaluates a member and writes its summary and, last, its result.json.
#[allow(clippy::too_many_arguments, reason = "one member's context, passed once")]
fn finish_member(
    setup: &mut Setup,
    m: &Member,
    agent: &Agent,
    rows: &[Vec<TrialMetrics>],
    dir: &Path,
    train_s: f64,
    t1: std::time::Instant,
    rollout: Option<&mut dyn trainer::Rollout>,
    opts: &RunOptions,
) -> Result<(), Error> {
    let (backend, tensorboard) = (&opts.backend, opts.tensorboard);
    let (mut summary, eval_rows) = evaluate_member(setup, &m.cfg, agent, rows, Some(dir), train_s, rollout, backend.name())?;
    summary.wall_s = train_s + t1.elapsed().as_secs_f64();
    append_metrics(dir, &eval_rows, tensorboard.then_some(m.cfg.trials))?;
    let mut summary_json = serde_json::to_value(&summary).unwrap_or_default();
    if let (Some(a), Some(obj)) = (backend.adapter(), summary_json.as_object_mut()) {
        obj.insert("adapter".into(), serde_json::to_value(a).unwrap_or_default());
    }
    write_atomic(&dir.join("summary.json"), &serde_json::to_string_pretty(&summary_json).unwrap_or_default())?;
    meta::finish(dir, "complete", summary.wall_s)?;
    let result = serde_json::json!({
        "status": "complete",
        "id": m.id,
        "agent": m.index,
        "point": m.point,
        "repeat": m.repeat,
        "seed": m.seed,
        "overrides": m.overrides,
        "trials": m.cfg.trials,
        "version": env!("CARGO_PKG_VERSION"),
        "summary": summary,
        // results.csv cells, formatted from the exact values (JSON number parsing may be off
        // by an ulp).
        "row": summary_cells(&summary),
    });
    write_atomic(&dir.join("result.json"), &serde_json::to_string_pretty(&result).unwrap_or_default())?;
    let _ = std::fs::remove_file(dir.join(STATE_FILE));
    Ok(())
}

/// A summary's fields as results.csv cells.
pub fn summary_cells(summary: &Summary) -> serde_json::Map<String, serde_json::Value> {
    match serde_json::to_value(summary) {
        Ok(serde_json::Value::Object(m)) => {
            m.into_iter().map(|(k, v)| (k, serde_json::Value::String(crate::sweep::collect::cell(&v)))).collect()
        }
        _ => serde_json::Map::new(),
    }
}

/// Appends rows to a member's metrics.jsonl and metrics.csv.
fn append_metrics(dir: &Path, rows: &[TrialMetrics], tensorboard: Option<usize>) -> Result<(), Error> {
    use std::io::Write;
    if let Some(step) = tensorboard {
        let fail = |e| Error::io(dir.join("events.out.tfevents.*"), e);
        EventWriter::create(dir).map_err(fail)?.starting_at(step as i64).rows(rows).map_err(fail)?;
    }
    let open = |name: &str| {
        let p = dir.join(name);
        std::fs::OpenOptions::new().append(true).open(&p).map_err(|e| Error::io(&p, e))
    };
    let (mut j, mut c) = (open("metrics.jsonl")?, open("metrics.csv")?);
    let mut js = String::new();
    let mut cs = String::new();
    for r in rows {
        js.push_str(&serde_json::to_string(r).unwrap_or_default());
        js.push('\n');
        cs.push_str(&r.csv_row());
        cs.push('\n');
    }
    j.write_all(js.as_bytes()).map_err(|e| Error::io(dir.join("metrics.jsonl"), e))?;
    c.write_all(cs.as_bytes()).map_err(|e| Error::io(dir.join("metrics.csv"), e))
}
