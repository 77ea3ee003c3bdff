//! The GPU rollout against the CPU trainer's `fly` (same episodes within f32 agreement),
//! `ftma train --backend gpu` against `--backend cpu` on configs/smoke.toml (same schema,
//! comparable learning over a few seeds), and the CPU fallback with no Vulkan driver at all.

use crate::common;
use crate::gpu_support;

use std::path::{Path, PathBuf};
use std::process::Command;

const FTMA: &str = env!("CARGO_BIN_EXE_ftma");

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ftma-gpu-train-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn adapter() -> String {
    std::env::var("FTMA_TEST_ADAPTER").unwrap_or_else(|_| "llvmpipe".into())
}

/// The set-up of configs/smoke.toml for 8 agents, and the agents.
#[cfg(feature = "gpu")]
fn smoke_population() -> (ftma::train::Setup, Vec<ftma::train::Agent>) {
    let text = std::fs::read_to_string(common::repo().join("configs/smoke.toml")).unwrap();
    let mut cfg = ftma::config::TrainConfig::resolve(Some(("smoke.toml", &text)), &[]).unwrap();
    cfg.agents = 8;
    let setup = ftma::train::Setup::new(cfg).unwrap();
    let agents = (0..8).map(|i| ftma::train::Agent::new(i, &setup)).collect();
    (setup, agents)
}

#[cfg(feature = "gpu")]
#[test]
fn a_double_buffered_history_gives_the_episodes_of_one_chunk() {
    use ftma::backend::{Flights, Rollout};
    use ftma::train::agent::pilots;
    let Some(ctx) = gpu_support::context_or_skip("a_double_buffered_history_gives_the_episodes_of_one_chunk") else { return };
    let (setup, agents) = smoke_population();
    let fly = |budget: usize| {
        let mut r = ftma::backend::gpu::GpuRollout::new(ctx.clone());
        r.decisions_per_dispatch = 7;
        r.history_budget = budget;
        let eps = r.fly(&setup.world, &pilots(&agents, false, 3), &Flights::one_each(8)).unwrap().episodes;
        (eps, r.last_chunk_decisions)
    };
    let (whole, all) = fly(256 << 20);
    let (chunked, chunk) = fly(64 << 10);
    assert_eq!(all, setup.cfg.steps_per_trial(), "one chunk holds the trial");
    assert!(chunk * 3 <= all, "the budget forces at least three chunks, so both halves are reused: {chunk} of {all}");
    for (a, b) in whole.iter().zip(&chunked) {
        assert_eq!(a.steps.len(), b.steps.len());
        assert_eq!(a.end, b.end);
        for (x, y) in a.steps.iter().zip(&b.steps) {
            assert!(x.x == y.x && x.q == y.q && x.action == y.action && x.cost == y.cost && x.hidden == y.hidden, "a step differs");
        }
        assert_eq!(a.final_q, b.final_q);
    }
}

#[cfg(feature = "gpu")]
#[test]
fn rows_without_hidden_activations_give_the_same_episodes() {
    use ftma::backend::{Flights, Rollout};
    use ftma::train::agent::pilots;
    let Some(ctx) = gpu_support::context_or_skip("rows_without_hidden_activations_give_the_same_episodes") else { return };
    let (setup, agents) = smoke_population();
    let fly = |recompute: bool| {
        let mut r = ftma::backend::gpu::GpuRollout::new(ctx.clone());
        r.recompute_hidden = recompute;
        r.fly(&setup.world, &pilots(&agents, false, 3), &Flights::one_each(8)).unwrap().episodes
    };
    let (rows, recomputed) = (fly(false), fly(true));
    let mut worst = 0.0f32;
    for (a, b) in rows.iter().zip(&recomputed) {
        assert_eq!((a.steps.len(), a.end), (b.steps.len(), b.end));
        for (x, y) in a.steps.iter().zip(&b.steps) {
            assert!(x.x == y.x && x.q == y.q && x.action == y.action && x.cost == y.cost, "only the hidden activations may differ");
            assert_eq!(x.hidden.len(), y.hidden.len());
            worst = x.hidden.iter().zip(&y.hidden).map(|(p, q)| (p - q).abs()).fold(worst, f32::max);
        }
    }
    eprintln!("hidden activations, device rows against host recomputation: max |Δ| {worst:.2e}");
    assert!(worst <= 1e-5, "{worst}");
}

#[cfg(feature = "gpu")]
#[test]
fn gpu_rollout_reproduces_the_cpu_episodes() {
    use ftma::backend::{cpu, Flights, Rollout};
    use ftma::train::agent::pilots;
    use ftma::train::{Agent, Setup};
    let Some(ctx) = gpu_support::context_or_skip("gpu_rollout_reproduces_the_cpu_episodes") else { return };
    let text = std::fs::read_to_string(common::repo().join("configs/smoke.toml")).unwrap();
    let mut cfg = ftma::config::TrainConfig::resolve(Some(("smoke.toml", &text)), &[]).unwrap();
    cfg.agents = 8;
    let setup = Setup::new(cfg).unwrap();
    let agents: Vec<Agent> = (0..8).map(|i| Agent::new(i, &setup)).collect();
    let cpu = cpu::fly(&setup.world, &pilots(&agents, false, 3), &Flights::one_each(8));
    let mut r = ftma::backend::gpu::GpuRollout::new(ctx);
    r.decisions_per_dispatch = 7;
    r.history_budget = 64 << 10; // force several history chunks
    let gpu = r.fly(&setup.world, &pilots(&agents, false, 3), &Flights::one_each(8)).unwrap().episodes;
    assert!(r.last_chunk_decisions < setup.cfg.steps_per_trial(), "the budget should force chunks");
    let (mut same_prefix, mut total, mut dq, mut dx, mut dc, mut ends) = (0usize, 0usize, 0.0f32, 0.0f32, 0.0f64, 0);
    for (c, g) in cpu.iter().zip(&gpu) {
        total += c.steps.len();
        ends += (c.end == g.end && c.steps.len() == g.steps.len()) as usize;
        for (a, b) in c.steps.iter().zip(&g.steps) {
            if a.action != b.action || a.explored != b.explored {
                break;
            }
            same_prefix += 1;
            dq = a.q.iter().zip(&b.q).map(|(p, q)| (p - q).abs()).fold(dq, f32::max);
            dx = a.x.iter().zip(&b.x).map(|(p, q)| (p - q).abs()).fold(dx, f32::max);
            dc = dc.max((a.cost - b.cost).abs() / a.cost.abs().max(1.0));
            assert_eq!(a.hidden.len(), b.hidden.len());
        }
    }
    eprintln!(
        "GPU rollout vs CPU fly, 8 agents: {same_prefix}/{total} decisions identical in action and exploration before any divergence; \
         max |Δq| {dq:.2e}, max |Δx| {dx:.2e}, max rel. Δcost {dc:.2e}; {ends}/8 same end and length"
    );
    assert!(same_prefix as f64 >= 0.9 * total as f64, "{same_prefix}/{total}");
    assert!(dq < 1e-3 && dx < 1e-3 && dc < 1e-3);
    assert!(ends >= 7);
}

fn train(backend: &str, out: &Path, seed: u64) -> (i32, serde_json::Value, String) {
    let smoke = common::repo().join("configs/smoke.toml");
    let o = Command::new(FTMA)
        .args(["train", "--config", smoke.to_str().unwrap(), "--out", out.to_str().unwrap(), "--json", "--backend", backend])
        .args(["--adapter", &adapter(), "--set", &format!("seed={seed}")])
        .output()
        .unwrap();
    let v = serde_json::from_slice(&o.stdout).unwrap_or(serde_json::Value::Null);
    (o.status.code().unwrap_or(-1), v, String::from_utf8_lossy(&o.stderr).to_string())
}

#[test]
fn train_backend_gpu_learns_like_the_cpu() {
    if gpu_support::context_or_skip("train_backend_gpu_learns_like_the_cpu").is_none() {
        return;
    }
    let mut diffs = vec![];
    for seed in [7u64, 8, 9] {
        let (a, b) = (tmp(&format!("cpu{seed}")), tmp(&format!("gpu{seed}")));
        let (cc, cs, ce) = train("cpu", &a, seed);
        let (gc, gs, ge) = train("gpu", &b, seed);
        assert_eq!(cc, 0, "{ce}");
        assert_eq!(gc, 0, "{ge}");
        assert_eq!(gs["backend"], "gpu");
        let keys = |v: &serde_json::Value| v.as_object().unwrap().keys().cloned().collect::<Vec<_>>();
        assert_eq!(keys(&cs), keys(&gs), "summary schema");
        let ca = std::fs::read_to_string(a.join("metrics.csv")).unwrap();
        let ga = std::fs::read_to_string(b.join("metrics.csv")).unwrap();
        assert_eq!(ca.lines().next(), ga.lines().next(), "metrics header");
        assert_eq!(ca.lines().count(), ga.lines().count(), "metrics rows");
        let side: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(b.join("summary.json")).unwrap()).unwrap();
        assert!(side["adapter"]["name"].as_str().is_some_and(|n| !n.is_empty()), "summary.json names the adapter");
        assert!(side["adapter"]["driver"].is_string());
        let f = |v: &serde_json::Value, k: &str| v[k].as_f64().unwrap_or(f64::NAN);
        for k in ["accuracy_first50_mean", "accuracy_last50_mean", "accuracy_last50_median", "steps_last50_mean"] {
            eprintln!("seed {seed}: {k:28} cpu {:>9.4}  gpu {:>9.4}", f(&cs, k), f(&gs, k));
        }
        diffs.push((f(&cs, "accuracy_last50_median") - f(&gs, "accuracy_last50_median")).abs());
    }
    let mean = diffs.iter().sum::<f64>() / diffs.len() as f64;
    eprintln!("mean |Δ accuracy_last50_median| over 3 seeds: {mean:.4}");
    assert!(mean < 0.1, "{diffs:?}");
}

/// `ftma sweep run --backend gpu`: members packed into one GPU batch give the results they
/// give in batches of two (byte-identical results.csv), with the CPU's schema, and each
/// member's summary.json names the adapter.
#[test]
fn a_gpu_sweep_packs_members_without_changing_their_results() {
    if gpu_support::context_or_skip("a_gpu_sweep_packs_members_without_changing_their_results").is_none() {
        return;
    }
    let d = tmp("sweep");
    std::fs::create_dir_all(&d).unwrap();
    let smoke = common::repo().join("configs/smoke.toml");
    let spec = d.join("spec.toml");
    std::fs::write(
        &spec,
        format!(
            "base = {:?}\nmethod = \"grid\"\nrepeats = 2\nseed = 3\n[parameters]\n\"network.learning_rate\" = {{ values = [3e-4, 1e-3, 3e-3] }}\n",
            smoke.to_str().unwrap()
        ),
    )
    .unwrap();
    let sweep = |out: &Path, extra: &[&str]| {
        let o = Command::new(FTMA)
            .args(["sweep", "run", spec.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"])
            .args(extra)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read_to_string(out.join("results.csv")).unwrap()
    };
    let a = adapter();
    let packed = sweep(&d.join("packed"), &["--backend", "gpu", "--adapter", &a]);
    let pairs = sweep(&d.join("pairs"), &["--backend", "gpu", "--adapter", &a, "--max-batch", "2"]);
    let cpu = sweep(&d.join("cpu"), &["--backend", "cpu"]);
    assert_eq!(packed.lines().count(), 7, "6 members and a header");
    assert_eq!(packed, pairs, "packing changed a GPU member's results");
    assert_eq!(packed.lines().next(), cpu.lines().next(), "same results.csv columns as the CPU");
    // Each member evaluates from its own seed's starts, as on the CPU: the final altitude
    // errors agree (f32 differences may part a flight or two).
    let col = |name: &str| packed.lines().next().unwrap().split(',').position(|c| c == name).unwrap();
    let dh = col("eval_final_abs_dh_ft_median");
    let value = |l: &str| l.split(',').nth(dh).unwrap().parse::<f64>().unwrap();
    let agree = packed.lines().skip(1).zip(cpu.lines().skip(1)).filter(|(g, c)| (value(g) - value(c)).abs() < 1.0).count();
    assert!(agree >= 5, "only {agree} of 6 members end their evaluation as on the CPU:\n{packed}\n{cpu}");
    let backend_col = col("backend");
    assert!(packed.lines().skip(1).all(|l| l.split(',').nth(backend_col) == Some("gpu")));
    let member = std::fs::read_dir(d.join("packed/members")).unwrap().next().unwrap().unwrap().path();
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(member.join("summary.json")).unwrap()).unwrap();
    assert!(summary["adapter"]["name"].as_str().is_some_and(|n| !n.is_empty()), "summary.json names the adapter");
    let _ = std::fs::remove_dir_all(&d);
}

/// No Vulkan driver at all (the loader pointed at none): every command runs on the CPU
/// executor, `auto` says so, and `gpu` is a clear error with exit code 7.
#[test]
fn without_any_driver_commands_use_the_cpu() {
    let no_driver = |c: &mut Command| {
        c.env("VK_ICD_FILENAMES", "/nonexistent/icd.json").env("VK_DRIVER_FILES", "/nonexistent/icd.json").env_remove("WGPU_ADAPTER_NAME");
    };
    let mut c = Command::new(FTMA);
    c.args(["devices"]);
    no_driver(&mut c);
    let o = c.output().unwrap();
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout).contains("CPU executor"), "{}", String::from_utf8_lossy(&o.stdout));
    let smoke = common::repo().join("configs/smoke.toml");
    let out = tmp("nodriver");
    let mut c = Command::new(FTMA);
    c.args(["train", "--config", smoke.to_str().unwrap(), "--out", out.to_str().unwrap(), "--json", "--backend", "gpu"]);
    no_driver(&mut c);
    let o = c.output().unwrap();
    assert_eq!(o.status.code(), Some(7), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no GPU adapter"), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!out.join("metrics.csv").exists());
    if common::jsbsim_root_or_skip("without_any_driver_commands_use_the_cpu").is_none() {
        return;
    }
    let mut c = Command::new(FTMA);
    c.args([
        "train",
        "--config",
        smoke.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--json",
        "--set",
        "trials=2",
        "--backend",
        "auto",
    ]);
    no_driver(&mut c);
    let o = c.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("backend auto: CPU executor"), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["backend"], "cpu");
    let controls = common::golden("f16", "controls.csv");
    let mut c = Command::new(FTMA);
    c.args([
        "fly",
        "--aircraft",
        "f16",
        "--duration",
        "2",
        "--controls",
        controls.to_str().unwrap(),
        "--out",
        out.join("f.csv").to_str().unwrap(),
    ]);
    no_driver(&mut c);
    assert!(c.output().unwrap().status.success());
    let mut c = Command::new(FTMA);
    c.args(["fly", "--aircraft", "f16", "--duration", "2", "--out", out.join("f.csv").to_str().unwrap(), "--backend", "gpu"]);
    no_driver(&mut c);
    assert_eq!(c.output().unwrap().status.code(), Some(7));
}

/// `auto` never takes a software adapter (lavapipe): with only lavapipe it is the CPU.
#[test]
fn auto_does_not_pick_a_software_adapter() {
    let all = ftma::backend::list_adapters();
    if all.iter().any(|a| !a.is_software()) {
        eprintln!("auto_does_not_pick_a_software_adapter: skipped, a hardware GPU is present");
        return;
    }
    let b = ftma::backend::select(ftma::backend::BackendChoice::Auto, None, false).unwrap();
    assert_eq!(b.name(), "cpu");
    let b = ftma::backend::select(ftma::backend::BackendChoice::Auto, Some("llvmpipe"), false).unwrap();
    assert_eq!(b.name(), "cpu");
}

/// A population larger than the adapter's storage-buffer limit is a clear error (exit 7)
/// naming the flag and the largest that fits, before anything is allocated.
#[test]
fn too_many_gpu_instances_is_a_clear_error() {
    if gpu_support::context_or_skip("too_many_gpu_instances_is_a_clear_error").is_none() {
        return;
    }
    let x31a = common::repo().join("configs/aircraft/x31a/x31a.xml");
    let o = Command::new(FTMA)
        .args(["bench", "fdm", "--aircraft", x31a.to_str().unwrap(), "--instances", "4000000000", "--seconds", "0.1"])
        .args(["--backend", "gpu", "--adapter", &adapter()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(7), "{err}");
    assert!(err.contains("--instances 4000000000") && err.contains("at most"), "{err}");
}

/// The evolution-strategy preset flies its imitation rounds and candidates on the GPU when
/// asked: the same schema, and each generation's centre return as on the CPU.
#[test]
fn evolution_strategies_fly_on_the_gpu_like_the_cpu() {
    if gpu_support::context_or_skip("evolution_strategies_fly_on_the_gpu_like_the_cpu").is_none() {
        return;
    }
    let best = common::repo().join("configs/best-x31a.toml");
    let run = |backend: &str, out: &Path| {
        let o = Command::new(FTMA)
            .args(["train", "--config", best.to_str().unwrap(), "--out", out.to_str().unwrap(), "--json", "--backend", backend])
            .args(["--adapter", &adapter()])
            .args(["--set", "trials=2", "--set", "agents=1", "--set", "es.pairs=2", "--set", "es.imitate_rounds=1"])
            .args(["--set", "eval.perturbed=1"])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let returns: Vec<f64> = std::fs::read_to_string(out.join("metrics.csv"))
            .unwrap()
            .lines()
            .skip(1)
            .filter(|l| l.contains(",train,"))
            .map(|l| l.split(',').nth(10).unwrap().parse().unwrap())
            .collect();
        (v, returns)
    };
    let (cpu, cpu_returns) = run("cpu", &tmp("es-cpu"));
    let (gpu, gpu_returns) = run("gpu", &tmp("es-gpu"));
    assert_eq!(gpu["backend"], "gpu");
    let keys = |v: &serde_json::Value| v.as_object().unwrap().keys().cloned().collect::<Vec<_>>();
    assert_eq!(keys(&cpu), keys(&gpu), "summary schema");
    assert_eq!(cpu_returns.len(), 2);
    assert_eq!(cpu_returns.len(), gpu_returns.len());
    for (c, g) in cpu_returns.iter().zip(&gpu_returns) {
        eprintln!("centre return per generation: cpu {c:.6}  gpu {g:.6}");
        assert!((c - g).abs() < 0.01, "cpu {c} gpu {g}");
    }
}
