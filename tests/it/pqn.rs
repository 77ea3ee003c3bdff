//! The from-scratch batch learner (`learning.algorithm = "pqn"`) end to end: `ftma train`
//! writes its batch log and reports a run without a teacher; a saved layer-normalised agent
//! evaluates to what training's own evaluation flew; the GPU rollout flies a
//! layer-normalised network under the lookahead shaping potential like the CPU executor.

use crate::common;
use crate::gpu_support;
use std::path::PathBuf;
use std::process::Command;

const FTMA: &str = env!("CARGO_BIN_EXE_ftma");

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ftma-pqn-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// The smoke config as a batch learner: 2 agents × 3 trials × 4 flights of 20 s at 2 Hz.
pub const SETS: &[&str] = &[
    "learning.algorithm=\"pqn\"",
    "network.layer_norm=true",
    "network.hidden=24",
    "network.p_connect=1.0",
    "trials=3",
    "pqn.flights=4",
    "pqn.train_starts=3",
    "pqn.dueling=true",
    "pqn.advantage_scale=0.5",
    "task.decision_hz=2",
    "cost.shaping_weight=0.05",
    "cost.shaping_lookahead_s=10",
];

fn smoke_args() -> Vec<String> {
    common::smoke_args(SETS)
}

#[test]
fn pqn_train_reports_its_batches_and_no_teacher() {
    let out = tmp("train");
    let s = common::train_smoke_json(SETS, &out);
    assert_eq!(s["teacher_used"], false);
    assert_eq!(s["training_flights_per_agent"], 12, "3 trials × 4 flights");
    for k in ["eval_captured_fraction", "eval_agents_captured_fraction", "eval_task_return_mean", "baseline_pcontrol_task_return"] {
        assert!(s[k].is_number(), "{k}: {}", s[k]);
    }
    let log = std::fs::read_to_string(out.join("learning.jsonl")).unwrap();
    let rows: Vec<serde_json::Value> = log.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(rows.len(), 6, "one row per agent per trial");
    assert!(rows.iter().all(|r| r["flights"] == 4 && r["updates"].as_u64().unwrap() > 0 && r["loss"].as_f64().unwrap().is_finite()));
    // ε falls from 1 over the first half of the 3 trials (span 1.5): 1, 1 − 0.95/1.5, 0.05.
    let eps: Vec<f64> = rows.iter().filter(|r| r["agent"] == 0).map(|r| r["epsilon"].as_f64().unwrap()).collect();
    assert!((eps[0] - 1.0).abs() < 1e-12 && (eps[1] - (1.0 - 0.95 / 1.5)).abs() < 1e-12 && (eps[2] - 0.05).abs() < 1e-12, "{eps:?}");
    // The saved agent is layer-normalised, and `ftma eval` flies what training evaluated.
    let ck = out.join("checkpoints/agent000.safetensors");
    let e =
        Command::new(FTMA).args(["eval", "--checkpoint"]).arg(&ck).args(["--trials", "2", "--json", "--backend", "cpu"]).output().unwrap();
    assert!(e.status.success(), "{}", String::from_utf8_lossy(&e.stderr));
    let ev: serde_json::Value = serde_json::from_slice(&e.stdout).unwrap();
    let metrics = std::fs::read_to_string(out.join("metrics.jsonl")).unwrap();
    let trained: Vec<serde_json::Value> = metrics
        .lines()
        .map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap())
        .filter(|r| r["kind"] == "eval" && r["agent"] == 0)
        .collect();
    let mean = trained.iter().map(|r| r["mc_return"].as_f64().unwrap()).sum::<f64>() / trained.len() as f64;
    let got = ev["eval_return_mean"].as_f64().unwrap();
    assert!((got - mean).abs() < 1e-9, "eval from the checkpoint {got} vs training's evaluation {mean}");
    // Flown longer and from a lower start: served; at another target: refused by name.
    let eval_set = |sets: &[&str]| {
        let mut c = Command::new(FTMA);
        c.args(["eval", "--checkpoint"]).arg(&ck).args(["--trials", "1", "--json", "--backend", "cpu"]);
        for s in sets {
            c.args(["--set", s]);
        }
        c.output().unwrap()
    };
    let longer = eval_set(&["task.trial_seconds=30", "task.start_altitude_ft=7500"]);
    assert!(longer.status.success(), "{}", String::from_utf8_lossy(&longer.stderr));
    let v: serde_json::Value = serde_json::from_slice(&longer.stdout).unwrap();
    assert_eq!(v["eval_flights"], 1);
    let other = eval_set(&["task.target_mach=0.7"]);
    assert_eq!(other.status.code(), Some(3));
    let err = String::from_utf8_lossy(&other.stderr);
    assert!(err.contains("task.target_mach") && err.contains("absolute altitude and Mach"), "{err}");
}

#[test]
fn layer_norm_needs_the_batch_learner() {
    // The smoke config is the paper's learner (the built-in defaults).
    let o =
        Command::new(FTMA).arg("train").args(common::smoke_args(&["network.layer_norm=true", "trials=1"])).arg("--quiet").output().unwrap();
    assert_eq!(o.status.code(), Some(3), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("network.layer_norm"));
}

#[cfg(feature = "gpu")]
#[test]
fn gpu_rollout_flies_a_layer_normalised_net_like_the_cpu() {
    use ftma::backend::{cpu, Flights, Rollout};
    use ftma::train::agent::pilots;
    use ftma::train::{Agent, Setup};
    let Some(ctx) = gpu_support::context_or_skip("gpu_rollout_flies_a_layer_normalised_net_like_the_cpu") else { return };
    let text = std::fs::read_to_string(common::repo().join("configs/smoke.toml")).unwrap();
    let sets: Vec<String> = SETS.iter().map(|s| s.to_string()).collect();
    let mut cfg = ftma::config::TrainConfig::resolve(Some(("smoke.toml", &text)), &sets).unwrap();
    cfg.agents = 6;
    let setup = Setup::new(cfg).unwrap();
    let agents: Vec<Agent> = (0..6).map(|i| Agent::new(i, &setup)).collect();
    assert!(agents[0].net.layer_norm);
    let cpu = cpu::fly(&setup.world, &pilots(&agents, false, 5), &Flights::one_each(6));
    let mut r = ftma::backend::gpu::GpuRollout::new(ctx);
    let gpu = r.fly(&setup.world, &pilots(&agents, false, 5), &Flights::one_each(6)).unwrap().episodes;
    let (mut same, mut total, mut dq, mut ds) = (0usize, 0usize, 0.0f32, 0.0f64);
    for (c, g) in cpu.iter().zip(&gpu) {
        total += c.steps.len();
        for (a, b) in c.steps.iter().zip(&g.steps) {
            if a.action != b.action {
                break;
            }
            same += 1;
            dq = a.q.iter().zip(&b.q).map(|(p, q)| (p - q).abs()).fold(dq, f32::max);
            ds = ds.max((a.shaping - b.shaping).abs());
        }
    }
    eprintln!("layer-normalised nets, GPU vs CPU: {same}/{total} decisions identical before any divergence; max |Δq| {dq:.2e}, max |Δshaping| {ds:.2e}");
    assert!(same as f64 >= 0.9 * total as f64, "{same}/{total}");
    assert!(dq < 1e-3, "Q-values differ by {dq}");
    assert!(ds < 1e-3, "shaping terms differ by {ds}");
}

#[test]
fn pbt_logs_its_copies_and_plots_the_lineage() {
    let out = tmp("pbt");
    let o = Command::new(FTMA)
        .arg("train")
        .args(smoke_args())
        .args(["--set", "agents=4", "--set", "pbt.every_trials=1", "--set", "pbt.fraction=0.25", "--backend", "cpu", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let log = std::fs::read_to_string(out.join("pbt.jsonl")).unwrap();
    let events: Vec<serde_json::Value> = log.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    // After trials 0 and 1 (not after the last): one of 4 agents copies each time.
    assert_eq!(events.len(), 2, "{log}");
    for e in &events {
        assert_ne!(e["agent"], e["copied_from"]);
        assert!(e["score"].as_f64().unwrap() <= e["source_score"].as_f64().unwrap());
        let lr = e["learning_rate"].as_f64().unwrap();
        // 3e-4 (the default) times one factor, or two when the source had been perturbed.
        let ok = [0.8, 1.25, 0.64, 1.0, 1.5625].iter().any(|f| (lr - 3e-4 * f).abs() < 1e-12);
        assert!(ok, "not the default 3e-4 perturbed by 0.8 or 1.25: {lr}");
    }
    let p = Command::new(FTMA).arg("plot").arg(&out).arg("--out").arg(out.join("plots")).output().unwrap();
    assert!(p.status.success(), "{}", String::from_utf8_lossy(&p.stderr));
    for f in ["capture.png", "lineage.png", "capture.svg", "lineage.svg"] {
        assert!(out.join("plots").join(f).exists(), "{f}");
    }
}

/// A sweep of four pqn members (two learning rates × two repeats) in one batch with
/// population-based training every 2 trials: stopped by SIGTERM mid-training (exit 75) and
/// rerun, it ends with the results, metrics, batch logs and copies of an uninterrupted run.
#[test]
fn a_pbt_sweep_stopped_and_rerun_matches_an_uninterrupted_run() {
    use std::time::{Duration, Instant};
    let d = tmp("pbt-sweep");
    std::fs::create_dir_all(&d).unwrap();
    let mut base = std::fs::read_to_string(common::repo().join("configs/smoke.toml")).unwrap().replace("trials = 6", "trials = 10");
    base.push_str("\n[learning]\nalgorithm = \"pqn\"\n[network]\nlayer_norm = true\nhidden = 24\np_connect = 1.0\n");
    base.push_str("[pqn]\nflights = 3\ntrain_starts = 2\n[pbt]\nevery_trials = 2\nfraction = 0.25\n");
    std::fs::write(d.join("base.toml"), base).unwrap();
    let spec = d.join("sweep.toml");
    std::fs::write(
        &spec,
        "base = \"base.toml\"\nrepeats = 2\nseed = 5\n[parameters]\n\"pqn.learning_rate\" = { values = [0.0003, 0.001] }\n",
    )
    .unwrap();
    let sweep = |out: &std::path::Path, extra: &[&str]| {
        Command::new(FTMA)
            .args(["sweep", "run", spec.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet", "--backend", "cpu"])
            .args(extra)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap()
    };
    let a = d.join("a");
    let o = sweep(&a, &[]).wait_with_output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let copies: usize = common::member_files(&a, "pbt.jsonl").iter().map(|(_, t)| t.lines().count()).sum();
    assert_eq!(copies, 4, "one copy after each of trials 2, 4, 6 and 8 (not after the last)");
    let b = d.join("b");
    let mut child = sweep(&b, &["--checkpoint-every", "0"]);
    let t0 = Instant::now();
    loop {
        assert!(t0.elapsed() < Duration::from_secs(120), "no batch rows appeared");
        assert!(child.try_wait().unwrap().is_none(), "the sweep ended before the signal");
        if common::member_files(&b, "learning.jsonl").iter().any(|(_, m)| m.lines().count() >= 3) {
            break;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    assert!(Command::new("kill").args(["-TERM", &child.id().to_string()]).status().unwrap().success());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(75), "{}", String::from_utf8_lossy(&o.stderr));
    let o = sweep(&b, &[]).wait_with_output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let read = |p: &std::path::Path| std::fs::read_to_string(p.join("results.csv")).unwrap();
    assert_eq!(read(&b), read(&a), "results.csv after a stop and rerun equals the uninterrupted run's");
    for f in ["metrics.csv", "learning.jsonl", "pbt.jsonl"] {
        assert_eq!(common::member_files(&b, f), common::member_files(&a, f), "{f}");
    }
    let _ = std::fs::remove_dir_all(&d);
}
