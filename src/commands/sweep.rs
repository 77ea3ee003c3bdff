//! `ftma sweep plan|run|collect` and `ftma bench sweep`.

use crate::cli::{BenchSweepArgs, ShardArgs, SweepCommand};
use crate::error::Error;
use crate::sweep::plan::{display, member_json, Plan};
use crate::sweep::runner::{self, RunOptions};
use crate::sweep::shard::{self, Shard};
use crate::sweep::{collect, spec::Method};
use crate::train::config::TrainConfig;
use crate::train::metrics::TrialMetrics;
use crate::train::trainer::{self, Agent, Setup};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// Exit code of a sweep stopped by a signal after saving its state (BSD's EX_TEMPFAIL: run
/// it again to continue).
pub const EXIT_INTERRUPTED: u8 = 75;

/// How a sweep command ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Done,
    /// Stopped by a signal; state saved (exit 75).
    Interrupted,
}

fn shard_of(a: &ShardArgs) -> Result<Shard, Error> {
    shard::detect(a.shard.as_deref(), a.shards, &|k| std::env::var(k).ok())
}

/// Runs a `ftma sweep` subcommand.
pub fn run(what: &SweepCommand) -> Result<(String, Status), Error> {
    match what {
        SweepCommand::Plan(a) => plan(&Plan::load(&a.spec)?, &shard_of(&a.shard)?, a.json).map(|t| (t, Status::Done)),
        SweepCommand::Run(a) => {
            // The plan (every member's config) is checked before anything runs.
            let plan = Plan::load(&a.spec)?;
            let sh = shard_of(&a.shard)?;
            let budget = a.time_budget.as_deref().map(crate::sweep::time_budget::parse).transpose()?;
            let stop = Arc::new(AtomicBool::new(false));
            // Set by a signal only: the time budget stops the run too, but a scheduler's
            // signal after it still gets the orderly stop, not the second signal's exit.
            let signalled = Arc::new(AtomicBool::new(false));
            for sig in [signal_hook::consts::SIGTERM, signal_hook::consts::SIGINT, signal_hook::consts::SIGUSR1] {
                // A second signal ends the process at once (exit 1); the first asks for a stop.
                let fail = |e| Error::io("signal handler", e);
                signal_hook::flag::register_conditional_shutdown(sig, 1, signalled.clone()).map_err(fail)?;
                signal_hook::flag::register(sig, signalled.clone()).map_err(fail)?;
                signal_hook::flag::register(sig, stop.clone()).map_err(fail)?;
            }
            if !a.quiet {
                crate::log::info(format!("shard {}/{} from {}", sh.index, sh.count, sh.source));
            }
            if let Some(b) = budget {
                crate::sweep::time_budget::arm(b, stop.clone());
            }
            let backend = crate::backend::from_flags(
                Some(&backend_of(&plan, a.device.backend.as_deref())?),
                "auto",
                a.device.adapter.name.as_deref(),
                !a.quiet,
            )?;
            let opts = RunOptions {
                shard: sh,
                checkpoint_every: a.checkpoint_every,
                max_batch: a.max_batch.unwrap_or(0),
                quiet: a.quiet,
                progress: !a.quiet && a.progress.shows(),
                tensorboard: a.tensorboard,
                stop,
                backend,
            };
            let threads = a.threads.unwrap_or_else(|| std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1));
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().map_err(|e| Error::Usage(e.to_string()))?;
            let report = pool.install(|| runner::run(&plan, &a.out, &opts))?;
            let status = if report.interrupted { Status::Interrupted } else { Status::Done };
            let collected = if report.interrupted { None } else { Some(collect::collect(&a.out, None)?) };
            if a.json {
                return Ok((serde_json::to_string(&report).unwrap_or_default(), status));
            }
            let mut text = format!(
                "shard {}: {} member(s): {} completed now, {} already complete, {} resumed from saved state; {} batch(es) in {:.1} s",
                report.shard, report.in_shard, report.completed, report.skipped, report.resumed, report.batches, report.wall_s
            );
            if report.interrupted {
                text.push_str(&format!(
                    "\ninterrupted: state of {} in-progress member(s) saved; rerun the same command to continue",
                    report.saved
                ));
            }
            if let Some((done, planned, path)) = collected {
                text.push_str(&format!("\n{} of {} planned member(s) complete; {}", done, planned, path.display()));
            }
            Ok((text, status))
        }
        SweepCommand::Collect(a) => {
            let (done, planned, path) = collect::collect(&a.dir, a.out.as_deref())?;
            Ok((format!("{done} of {planned} member(s) complete; wrote {}", path.display()), Status::Done))
        }
        SweepCommand::Status(a) => {
            let s = crate::sweep::status::status(&a.dir)?;
            let text = if a.json { serde_json::to_string(&s).unwrap_or_default() } else { crate::sweep::status::describe(&s) };
            Ok((text, Status::Done))
        }
    }
}

/// The backend a sweep runs on: `--backend`, else the members' `backend` key (which must then
/// be the same for every member: one process drives one executor).
fn backend_of(plan: &Plan, flag: Option<&str>) -> Result<String, Error> {
    if let Some(b) = flag {
        return Ok(b.to_string());
    }
    let named: std::collections::BTreeSet<&str> = plan.members.iter().map(|m| m.cfg.backend.as_str()).collect();
    match named.len() {
        0 => Ok("auto".into()),
        1 => Ok(named.into_iter().next().unwrap_or("auto").to_string()),
        _ => Err(Error::Config(format!(
            "{}: members name different backends ({}); one sweep process runs on one: pass --backend",
            plan.spec_path.display(),
            named.into_iter().collect::<Vec<_>>().join(", ")
        ))),
    }
}

/// `ftma sweep plan`: the member list and count.
fn plan(p: &Plan, sh: &Shard, json: bool) -> Result<String, Error> {
    let mine: Vec<_> = p.members.iter().filter(|m| sh.takes(m.position)).collect();
    if json {
        return Ok(mine.iter().map(|m| member_json(m).to_string()).collect::<Vec<_>>().join("\n"));
    }
    let points = p.members.iter().map(|m| m.point).max().map_or(0, |x| x + 1);
    let method = match p.spec.method {
        Method::Grid => "grid".to_string(),
        Method::Random => format!("random, {} sample(s)", p.spec.samples),
    };
    let mut lines = vec![format!(
        "sweep {} ({method}) on {}: {points} point(s) × {} repeat(s) = {} member(s){}",
        p.spec_path.display(),
        p.base_name,
        p.spec.repeats,
        p.members.len(),
        if p.duplicates > 0 { format!(" ({} repeated random point(s) dropped)", p.duplicates) } else { String::new() }
    )];
    let groups = runner::groups(p.members.iter());
    lines.push(format!("{} batch group(s) of compatible members (one population batch each)", groups.len()));
    if sh.count > 1 {
        lines.push(format!("shard {}/{} ({}): {} member(s)", sh.index, sh.count, sh.source, mine.len()));
    }
    let mut table = vec![["position", "id", "seed"].iter().map(|s| s.to_string()).chain(p.keys.iter().cloned()).collect::<Vec<_>>()];
    for m in &mine {
        let mut row = vec![m.position.to_string(), m.id.clone(), m.seed.to_string()];
        row.extend(p.keys.iter().map(|k| m.overrides.get(k).map(display).unwrap_or_default()));
        table.push(row);
    }
    let widths: Vec<usize> = (0..table[0].len()).map(|c| table.iter().map(|r| r[c].chars().count()).max().unwrap_or(0)).collect();
    for r in &table {
        lines.push(r.iter().zip(&widths).map(|(c, w)| format!("{c:<w$}")).collect::<Vec<_>>().join("  ").trim_end().to_string());
    }
    lines.push(format!("{} member(s)", mine.len()));
    Ok(lines.join("\n"))
}

/// One bench measurement.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SweepBench {
    pub mode: String,
    pub members: usize,
    pub trials: usize,
    pub train_s: f64,
    pub total_s: f64,
    pub members_per_second_train: f64,
    pub members_per_second: f64,
}

/// `ftma bench sweep`: the same members trained packed into one batch and one after another.
pub fn bench(a: &BenchSweepArgs) -> Result<String, Error> {
    if a.members == 0 || a.trials == 0 {
        return Err(Error::Usage("--members and --trials must be at least 1".into()));
    }
    let mut base = super::train::resolve_layers(&a.layers, None)?;
    base.trials = a.trials;
    base.agents = 1;
    // Members: learning rates log-spaced over 1e-4..1e-2, λ cycling 0.3, 0.6, 0.9, one seed each.
    let cfgs: Vec<TrainConfig> = (0..a.members)
        .map(|i| {
            let mut c = base.clone();
            let f = if a.members > 1 { i as f64 / (a.members - 1) as f64 } else { 0.5 };
            c.network.learning_rate = 1e-4 * 100f64.powf(f);
            c.learning.lambda = [0.3, 0.6, 0.9][i % 3];
            c.seed = base.seed + i as u64;
            c
        })
        .collect();
    let threads = a.threads.unwrap_or_else(|| std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1));
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().map_err(|e| Error::Usage(e.to_string()))?;
    let cpu = super::bench::cpu_name();
    let backend = crate::backend::from_flags(a.device.backend.as_deref(), "auto", a.device.adapter.name.as_deref(), !a.json)?;
    let device =
        backend.adapter().map_or_else(|| format!("CPU executor ({cpu}, {threads} threads)"), |d| format!("{} ({})", d.name, d.driver));
    let (packed, sequential, same, lane_use) = pool.install(|| -> Result<_, Error> {
        let mut setup = Setup::new(base.clone())?;
        // Trains members `idx` in one batch; also returns the decisions flown and the members
        // times each trial's longest flight (the lane-steps a batch that never shrank would fly).
        type Trained = (Vec<Agent>, Vec<Vec<Vec<TrialMetrics>>>, usize, usize);
        let train = |setup: &Setup, idx: &[usize], rollout: &mut Option<Box<dyn trainer::Rollout>>| -> Result<Trained, Error> {
            let mut agents: Vec<Agent> = idx.iter().map(|&i| Agent::with_config(i, setup, Arc::new(cfgs[i].clone()))).collect();
            let mut batch = runner::batch_for(setup, idx);
            let mut rows = vec![vec![]; idx.len()];
            let (mut flown, mut lanes) = (0, 0);
            for t in 0..a.trials {
                let (r, _, _) = match rollout.as_mut() {
                    Some(ro) => trainer::train_trial_with(setup, &mut agents, ro.as_mut(), t)?,
                    None => trainer::train_trial_timed(setup, &mut agents, &mut batch, t),
                };
                flown += r.iter().map(|m| m.steps).sum::<usize>();
                lanes += r.len() * r.iter().map(|m| m.steps).max().unwrap_or(0);
                for (k, m) in r.into_iter().enumerate() {
                    rows[k].push(vec![m]);
                }
            }
            Ok((agents, rows, flown, lanes))
        };
        let mut rollout = crate::train::run::rollout_of(&backend);
        let on = backend.name();
        let all: Vec<usize> = (0..a.members).collect();
        // Packed: one batch of every member, then each member's evaluation.
        let t0 = std::time::Instant::now();
        let (agents, rows_p, flown, lanes) = train(&setup, &all, &mut rollout)?;
        let train_p = t0.elapsed().as_secs_f64();
        for (k, ag) in agents.iter().enumerate() {
            let ro = rollout.as_mut().map(|r| &mut **r as &mut dyn trainer::Rollout);
            runner::evaluate_member(&mut setup, &cfgs[k], ag, &rows_p[k], None, 0.0, ro, on)?;
        }
        let total_p = t0.elapsed().as_secs_f64();
        // Sequential: each member alone in its own one-instance batch, one after another.
        let t1 = std::time::Instant::now();
        let mut train_s = 0.0;
        let mut rows_s = vec![];
        for (i, cfg) in cfgs.iter().enumerate() {
            let ti = std::time::Instant::now();
            let (ag, r, _, _) = train(&setup, &[i], &mut rollout)?;
            train_s += ti.elapsed().as_secs_f64();
            let ro = rollout.as_mut().map(|r| &mut **r as &mut dyn trainer::Rollout);
            runner::evaluate_member(&mut setup, cfg, &ag[0], &r[0], None, 0.0, ro, on)?;
            rows_s.push(r.into_iter().next().unwrap_or_default());
        }
        let total_s = t1.elapsed().as_secs_f64();
        let mk = |mode: &str, tr: f64, tot: f64| SweepBench {
            mode: mode.into(),
            members: a.members,
            trials: a.trials,
            train_s: tr,
            total_s: tot,
            members_per_second_train: a.members as f64 / tr,
            members_per_second: a.members as f64 / tot,
        };
        Ok((mk("packed", train_p, total_p), mk("sequential", train_s, total_s), rows_p == rows_s, flown as f64 / lanes.max(1) as f64))
    })?;
    if a.json {
        return Ok(serde_json::json!({
            "aircraft": base.aircraft.name, "cpu": cpu, "threads": threads, "backend": backend.name(), "device": device,
            "packed": packed, "sequential": sequential, "identical_results": same, "packed_lane_use": lane_use,
            "speedup": packed.members_per_second / sequential.members_per_second,
        })
        .to_string());
    }
    let line = |r: &SweepBench| {
        format!(
            "{:<10}  {:>9.2}  {:>9.2}  {:>16.2}  {:>18.2}",
            r.mode, r.train_s, r.total_s, r.members_per_second_train, r.members_per_second
        )
    };
    Ok([
        format!(
            "aircraft {}  on {}; {} members × {} trials of {} s, each its own learning rate and λ",
            base.aircraft.name, device, a.members, a.trials, base.task.trial_seconds
        ),
        "mode         train s    total s  members/s (train)  members/s (+ eval)".into(),
        line(&packed),
        line(&sequential),
        format!(
            "packed is {:.2}× as fast (training alone {:.2}×); per-member metrics identical both ways: {}",
            packed.members_per_second / sequential.members_per_second,
            packed.members_per_second_train / sequential.members_per_second_train,
            if same { "yes" } else { "NO" }
        ),
        format!(
            "flight-length fill {:.0}%: decisions flown / (members x each trial's longest flight){}",
            100.0 * lane_use,
            if backend.name() == "cpu" {
                "; the trainer splits a batch per thread and compacts it as flights end, so ended flights cost little"
            } else {
                "; one dispatch carries every member of the batch"
            }
        ),
    ]
    .join("\n"))
}
