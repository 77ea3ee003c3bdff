//! One batch of a sweep: members whose configurations can share a batch ([`can_share`])
//! train together, one population on one rollout (one dispatch carries every member on a
//! GPU), each under its own configuration; then each is evaluated on its own. The batch's
//! state is saved periodically and when a stop is asked for.

use crate::backend::cpu::CpuRollout;
use crate::backend::Rollout;
use crate::config::{Algorithm, TrainConfig};
use crate::error::Error;
use crate::fdm::ir::Model;
use crate::stats::median;
use crate::store::{append_jsonl, write_atomic, write_json};
use crate::sweep::es_member::run_es_member;
use crate::sweep::finish::finish_member;
use crate::sweep::member::{member_dir, write_member_meta, Metrics};
use crate::sweep::options::{BatchOutcome, RunOptions};
use crate::sweep::plan::{member_json, Member};
use crate::sweep::state::{save_state, Learner, State};
use crate::train::agent::Agent;
use crate::train::meta;
use crate::train::metrics::TrialMetrics;
use crate::train::setup::{compatible, Setup};
use crate::train::trajectory::write_trajectory;
use crate::train::trial::train_trial;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use std::sync::Arc;

/// Whether two members can fly in one batch: [`compatible`], the same number of
/// trials, the same discount when a shaping term uses it, and the same teacher flights when
/// they take lessons (the batch's setup flies one set).
pub fn can_share(a: &TrainConfig, b: &TrainConfig) -> bool {
    let teacher = |c: &TrainConfig| (c.learning.teacher_lessons > 0).then_some((c.seed, c.learning.teacher_flights));
    // An evolution-strategy member is trained alone (its search is its own batch); Q(λ) and
    // batch-learner members share batches with their own kind (pqn members also with the
    // same population-based training, which acts within a batch).
    let batched = |c: &TrainConfig| matches!(c.learning.algorithm, Algorithm::QLambda | Algorithm::Pqn);
    batched(a)
        && a.learning.algorithm == b.learning.algorithm
        && a.pbt == b.pbt
        && compatible(a, b)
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
pub(crate) fn make_setup(cfg: &TrainConfig, models: &mut BTreeMap<(String, Option<String>), Arc<Model>>) -> Result<Setup, Error> {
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
                match &s.learner {
                    Learner::QLambda { ages, rng, q_positive_alarms } => {
                        (a.ages, a.rng, a.q_positive_alarms) = (ages.clone(), rng.clone(), *q_positive_alarms);
                    }
                    Learner::Pqn { ages, rng, q_positive_alarms, pqn, learning_rate, epsilon_end } => {
                        (a.ages, a.rng, a.q_positive_alarms) = (ages.clone(), rng.clone(), *q_positive_alarms);
                        a.pqn = Some((**pqn).clone());
                        let mut cfg = m.cfg.clone();
                        (cfg.pqn.learning_rate, cfg.pqn.epsilon_end) = (*learning_rate, *epsilon_end);
                        a.cfg = Arc::new(cfg);
                    }
                    Learner::Es { .. } => {}
                }
            }
            a
        })
        .collect()
}

#[allow(clippy::too_many_arguments, reason = "one batch's context, passed once")]
pub(crate) fn run_batch(
    out: &Path,
    members: &[&Member],
    states: &mut [Option<State>],
    group: usize,
    setups: &mut BTreeMap<(usize, u64), Setup>,
    opts: &RunOptions,
    first: usize,
    trials: usize,
) -> Result<BatchOutcome, Error> {
    if members[0].cfg.learning.algorithm == Algorithm::Es {
        return run_es_member(out, members[0], states[0].take(), group, setups, opts);
    }
    let t0 = std::time::Instant::now();
    let dirs: Vec<PathBuf> = members.iter().map(|m| member_dir(out, &m.id)).collect();
    let train_setup = &setups[&(group, members[0].seed)];
    // Each member's wall time before this segment (s), so a resumed member's covers them all.
    let prior_wall: Vec<f64> = states.iter().map(|s| s.as_ref().map_or(0.0, |s| s.wall_s)).collect();
    let mut agents = agents_for(train_setup, members, states);
    let mut rows: Vec<Vec<Vec<TrialMetrics>>> = vec![];
    let mut writers = Vec::with_capacity(members.len());
    let pqn = members[0].cfg.learning.algorithm == Algorithm::Pqn;
    let mut batch_logs = Vec::new();
    for ((m, d), st) in members.iter().zip(&dirs).zip(states.iter_mut()) {
        std::fs::create_dir_all(d.join("trajectories")).map_err(|e| Error::io(d, e))?;
        write_atomic(&d.join("config.toml"), &crate::train::meta::config_toml(&m.cfg)?)?;
        write_json(&d.join("member.json"), &member_json(m))?;
        write_member_meta(d, m, &opts.backend, (first > 0).then_some(first))?;
        let st = st.take();
        if pqn {
            let (b, p) = st.as_ref().map_or((&[][..], &[][..]), |s| (&s.batch_jsonl[..], &s.pbt_jsonl[..]));
            batch_logs.push(BatchLogs::create(d, b, p, members[0].cfg.pbt.every_trials > 0)?);
        }
        let (prior_jsonl, prior_csv) = st.as_ref().map_or((&[][..], &[][..]), |s| (&s.jsonl[..], &s.csv[..]));
        writers.push(Metrics::create(d, prior_jsonl, prior_csv, opts.tensorboard)?);
        rows.push(st.map(|s| s.rows.into_iter().map(|r| vec![r]).collect()).unwrap_or_default());
    }
    let mut rollout = opts.backend.rollout();
    let dt = train_setup.world.decision_dt();
    let n_actions = train_setup.world.tableau.len();
    let every = (trials / 10).max(1);
    let pbt = members[0].cfg.pbt.clone();
    // Population-based training's scores: each member's greedy returns since the last step
    // (after a resume, from its learning.jsonl).
    let mut scores = crate::train::pbt::Scores::resumed(batch_logs.iter().map(|l| l.score_since_last_step(&pbt, first)).collect());
    for trial in first..trials {
        let done = train_trial(train_setup, &mut agents, rollout.as_mut(), trial)?;
        if pqn {
            for (log, b) in batch_logs.iter_mut().zip(&done.batch) {
                log.write_batch(b)?;
            }
            scores.add(crate::train::pbt::greedy_returns(&done.batch));
            for e in scores.step_if_due(&mut agents, &pbt, members[0].seed, trial, trials) {
                let k = agents.iter().position(|a| a.index == e.agent).expect("an event names a member of the batch");
                batch_logs[k].write_event(&e)?;
            }
        }
        let (trial_rows, eps) = (done.rows, done.episodes);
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
            for (k, ((m, a), d)) in members.iter().zip(&agents).zip(&dirs).enumerate() {
                save_state(d, m, a, prior_wall[k] + t0.elapsed().as_secs_f64())?;
            }
            if stop && trial + 1 < trials {
                for (k, d) in dirs.iter().enumerate() {
                    meta::finish(d, "interrupted", prior_wall[k] + t0.elapsed().as_secs_f64())?;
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
    let evaluate_all = |setup: &mut Setup, ks: &[usize], rollout: &mut dyn Rollout| {
        let mut out = vec![];
        for &k in ks.iter() {
            if opts.stop.load(Ordering::SeqCst) {
                let wall_s = prior_wall[k] + t0.elapsed().as_secs_f64();
                let saved = save_state(&dirs[k], members[k], &agents[k], wall_s);
                out.push(saved.and_then(|_| meta::finish(&dirs[k], "interrupted", wall_s)).map(|_| false));
                continue;
            }
            let t1 = std::time::Instant::now();
            let trained_s = prior_wall[k] + train_s;
            out.push(finish_member(setup, members[k], &agents[k], &rows[k], &dirs[k], trained_s, t1, rollout, opts).map(|_| true));
        }
        out
    };
    // On the CPU the seeds evaluate in parallel; one device evaluates them one after another.
    let results: Vec<Result<bool, Error>> = if opts.backend.is_cpu() {
        work.par_iter_mut().flat_map_iter(|(setup, ks)| evaluate_all(setup, ks, &mut CpuRollout)).collect()
    } else {
        work.iter_mut().flat_map(|(setup, ks)| evaluate_all(setup, ks, rollout.as_mut())).collect()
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

/// A pqn member's learning.jsonl (one row per trial) and, with population-based training,
/// pbt.jsonl (the copies into it), started afresh with the lines kept from an earlier run.
struct BatchLogs {
    learning: std::fs::File,
    pbt: Option<std::fs::File>,
    dir: PathBuf,
    prior: Vec<String>,
}

impl BatchLogs {
    fn create(dir: &Path, learning: &[String], pbt: &[String], with_pbt: bool) -> Result<Self, Error> {
        let text = |lines: &[String]| lines.iter().map(|l| format!("{l}\n")).collect::<String>();
        write_atomic(&dir.join("learning.jsonl"), &text(learning))?;
        if with_pbt {
            write_atomic(&dir.join("pbt.jsonl"), &text(pbt))?;
        }
        let open = |name: &str| {
            let p = dir.join(name);
            std::fs::OpenOptions::new().append(true).open(&p).map_err(|e| Error::io(&p, e))
        };
        Ok(BatchLogs {
            learning: open("learning.jsonl")?,
            pbt: if with_pbt { Some(open("pbt.jsonl")?) } else { None },
            dir: dir.to_path_buf(),
            prior: learning.to_vec(),
        })
    }

    /// The sum and count of greedy returns after the last exploit-and-explore step before
    /// trial `first`, from the kept learning.jsonl lines.
    fn score_since_last_step(&self, p: &crate::config::PbtConfig, first: usize) -> (f64, usize) {
        let last_step = (0..first).rev().find(|&t| p.every_trials > 0 && (t + 1).is_multiple_of(p.every_trials));
        self.prior
            .iter()
            .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
            .filter(|v| v["trial"].as_u64().is_some_and(|t| last_step.is_none_or(|s| t as usize > s)))
            .fold((0.0, 0), |(s, n), v| (s + v["greedy_return"].as_f64().unwrap_or(0.0), n + 1))
    }

    fn write_batch(&mut self, b: &crate::train::outcome::BatchRow) -> Result<(), Error> {
        append_jsonl(&mut self.learning, std::slice::from_ref(b), &self.dir.join("learning.jsonl"))
    }

    fn write_event(&mut self, e: &crate::train::pbt::PbtEvent) -> Result<(), Error> {
        match self.pbt.as_mut() {
            Some(f) => append_jsonl(f, std::slice::from_ref(e), &self.dir.join("pbt.jsonl")),
            None => Ok(()),
        }
    }
}
