//! `ftma bench sweep`: the same sweep members trained packed into one batch and one after
//! another, with each member's evaluation, on the chosen executor; checks that both ways
//! give the same per-member metrics.

use crate::backend::{BackendChoice, Rollout};
use crate::cli::BenchSweepArgs;
use crate::config::TrainConfig;
use crate::error::Error;
use crate::sweep::finish::evaluate_member;
use crate::train::metrics::TrialMetrics;
use crate::train::trial::train_trial;
use crate::train::{Agent, Setup};
use std::sync::Arc;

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
    let mut base = super::config::layers_of(&a.layers).resolve(&[])?;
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
    let threads = a.threads.unwrap_or_else(crate::host::available_threads);
    let pool = crate::host::thread_pool(Some(threads))?;
    let cpu = super::bench::cpu_name();
    let backend = crate::backend::from_flags(a.device.backend, BackendChoice::Auto, a.device.adapter.name.as_deref(), !a.json)?;
    let device =
        backend.adapter().map_or_else(|| format!("CPU executor ({cpu}, {threads} threads)"), |d| format!("{} ({})", d.name, d.driver));
    let (packed, sequential, same, lane_use) = pool.install(|| -> Result<_, Error> {
        let mut setup = Setup::new(base.clone())?;
        // Trains members `idx` in one batch; also returns the decisions flown and the members
        // times each trial's longest flight (the lane-steps a batch that never shrank would fly).
        type Trained = (Vec<Agent>, Vec<Vec<Vec<TrialMetrics>>>, usize, usize);
        let train = |setup: &Setup, idx: &[usize], rollout: &mut dyn Rollout| -> Result<Trained, Error> {
            let mut agents: Vec<Agent> = idx.iter().map(|&i| Agent::with_config(i, setup, Arc::new(cfgs[i].clone()))).collect();
            let mut rows = vec![vec![]; idx.len()];
            let (mut flown, mut lanes) = (0, 0);
            for t in 0..a.trials {
                let r = train_trial(setup, &mut agents, rollout, t)?.rows;
                flown += r.iter().map(|m| m.steps).sum::<usize>();
                lanes += r.len() * r.iter().map(|m| m.steps).max().unwrap_or(0);
                for (k, m) in r.into_iter().enumerate() {
                    rows[k].push(vec![m]);
                }
            }
            Ok((agents, rows, flown, lanes))
        };
        let mut rollout = backend.rollout();
        let on = backend.name();
        let all: Vec<usize> = (0..a.members).collect();
        // Packed: one batch of every member, then each member's evaluation.
        let t0 = std::time::Instant::now();
        let (agents, rows_p, flown, lanes) = train(&setup, &all, rollout.as_mut())?;
        let train_p = t0.elapsed().as_secs_f64();
        for (k, ag) in agents.iter().enumerate() {
            evaluate_member(&mut setup, &cfgs[k], ag, &rows_p[k], None, 0.0, rollout.as_mut(), on)?;
        }
        let total_p = t0.elapsed().as_secs_f64();
        // Sequential: each member alone in its own one-instance batch, one after another.
        let t1 = std::time::Instant::now();
        let mut train_s = 0.0;
        let mut rows_s = vec![];
        for (i, cfg) in cfgs.iter().enumerate() {
            let ti = std::time::Instant::now();
            let (ag, r, _, _) = train(&setup, &[i], rollout.as_mut())?;
            train_s += ti.elapsed().as_secs_f64();
            evaluate_member(&mut setup, cfg, &ag[0], &r[0], None, 0.0, rollout.as_mut(), on)?;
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
        return super::json_line(&serde_json::json!({
            "aircraft": base.aircraft.name, "cpu": cpu, "threads": threads, "backend": backend.name(), "device": device,
            "packed": packed, "sequential": sequential, "identical_results": same, "packed_lane_use": lane_use,
            "speedup": packed.members_per_second / sequential.members_per_second,
        }));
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
            if backend.is_cpu() {
                "; the trainer splits a batch per thread and compacts it as flights end, so ended flights cost little"
            } else {
                "; one dispatch carries every member of the batch"
            }
        ),
    ]
    .join("\n"))
}
