//! `ftma train` and `ftma eval` end to end on configs/smoke.toml: files, schemas, summary
//! keys, meta.json, checkpoints that `ftma eval` loads, determinism (golden hash), bad
//! configs, SIGTERM; `ftma config show`.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::Command;

const FTMA: &str = env!("CARGO_BIN_EXE_ftma");

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ftma-train-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn train(out: &Path, extra: &[&str]) -> (i32, String, String) {
    let smoke = common::repo().join("configs/smoke.toml");
    let o = Command::new(FTMA)
        .args(["train", "--config", smoke.to_str().unwrap(), "--out", out.to_str().unwrap(), "--json", "--backend", "cpu"])
        .args(extra)
        .output()
        .unwrap();
    (o.status.code().unwrap_or(-1), String::from_utf8_lossy(&o.stdout).to_string(), String::from_utf8_lossy(&o.stderr).to_string())
}

/// A hash of the training metrics that must not change for a seed (the columns that depend on
/// the simulation and learning only; no timings).
fn metrics_hash(out: &Path) -> u64 {
    let text = std::fs::read_to_string(out.join("metrics.csv")).unwrap();
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x100_0000_01b3);
    }
    h
}

/// The seed in a run's resolved config.toml.
fn summary_seed(run: &Path) -> u64 {
    let cfg: toml::Table = std::fs::read_to_string(run.join("config.toml")).unwrap().parse().unwrap();
    cfg["seed"].as_integer().unwrap() as u64
}

#[test]
fn config_show_prints_the_resolved_config_with_sources() {
    let smoke = common::repo().join("configs/smoke.toml");
    let show = |extra: &[&str]| {
        let o = Command::new(FTMA).args(["config", "show", "--config", smoke.to_str().unwrap()]).args(extra).output().unwrap();
        (o.status.code(), String::from_utf8_lossy(&o.stdout).to_string(), String::from_utf8_lossy(&o.stderr).to_string())
    };
    let (code, text, err) = show(&["--set", "learning.lambda=0.5"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(text.lines().any(|l| l.starts_with("learning.lambda = 0.5") && l.ends_with("# --set (default 0.7)")), "{text}");
    assert!(text.lines().any(|l| l.starts_with("trials = 6") && l.contains("smoke.toml")), "{text}");
    let direct = ftma::config::TrainConfig::resolve(
        Some(("smoke", &std::fs::read_to_string(&smoke).unwrap())),
        &["learning.lambda=0.5".to_string()],
    )
    .unwrap();
    let again = ftma::config::TrainConfig::resolve(Some(("shown", &text)), &[]).unwrap();
    assert_eq!(again, direct);
    // --params-json (Optuna's `ask` output as it is) sits between the file and --set.
    let asked = r#"{"number": 0, "params": {"learning.lambda": 0.4, "network.hidden": 12}}"#;
    let (code, text, err) = show(&["--params-json", asked, "--set", "network.hidden=14"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(text.lines().any(|l| l.starts_with("learning.lambda = 0.4") && l.contains("# --params-json")), "{text}");
    assert!(text.lines().any(|l| l.starts_with("network.hidden = 14") && l.contains("# --set")), "{text}");
    let (code, _, err) = show(&["--params-json", "{\"learning.lambda\": null}"]);
    assert_eq!(code, Some(3), "{err}");
    assert!(err.contains("--params-json") && err.contains("learning.lambda"), "{err}");
    let (code, json, _) = show(&["--json"]);
    assert_eq!(code, Some(0));
    let rows: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert!(rows.as_array().unwrap().iter().any(|r| r["key"] == "agents" && r["default"] == 8), "{json}");
    let (code, _, err) = show(&["--set", "learning.lamda=0.5"]);
    assert_eq!(code, Some(3), "{err}");
    assert!(err.contains("lamda"), "{err}");
}

#[test]
fn progress_is_lines_off_a_terminal_and_never_hides_it() {
    if common::jsbsim_root_or_skip("progress_is_lines_off_a_terminal_and_never_hides_it").is_none() {
        return;
    }
    let smoke = common::repo().join("configs/smoke.toml");
    let stderr = |progress: &str| {
        let o = Command::new(FTMA)
            .args(["train", "--config", smoke.to_str().unwrap(), "--backend", "cpu", "--progress", progress])
            .output()
            .unwrap();
        assert!(o.status.success());
        String::from_utf8_lossy(&o.stderr).to_string()
    };
    // stderr is a pipe here: auto gives plain lines, no carriage returns.
    let auto = stderr("auto");
    assert!(auto.lines().any(|l| l.starts_with("trial 6/6")) && !auto.contains('\r'), "{auto}");
    assert!(stderr("bar").contains("\rtrial 6/6"));
    let never = stderr("never");
    assert!(!never.contains("trial "), "{never}");
    assert!(never.contains("ftma train:"), "other messages stay: {never}");
}

#[test]
fn tensorboard_scalars_are_the_metrics_population_statistics() {
    if common::jsbsim_root_or_skip("tensorboard_scalars_are_the_metrics_population_statistics").is_none() {
        return;
    }
    let out = tmp("tb");
    let (code, _, stderr) = train(&out, &["--tensorboard"]);
    assert_eq!(code, 0, "{stderr}");
    let files: Vec<PathBuf> = std::fs::read_dir(&out)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.file_name().unwrap().to_string_lossy().starts_with("events.out.tfevents."))
        .collect();
    assert_eq!(files.len(), 1, "one event file");
    let events = ftma::store::tensorboard::read_scalars(&files[0]).unwrap();
    let value = |step: i64, tag: &str| {
        events.iter().filter(|(s, _)| *s == step).flat_map(|(_, v)| v.iter()).find(|(t, _)| t == tag).map(|(_, x)| *x)
    };
    // Per trial: the median over agents of the accuracy in metrics.csv, as f32.
    let csv = std::fs::read_to_string(out.join("metrics.csv")).unwrap();
    for trial in 0..6 {
        let acc: Vec<f64> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').collect::<Vec<_>>())
            .filter(|c| c[2] == "train" && c[1] == trial.to_string())
            .map(|c| c[8].parse().unwrap())
            .collect();
        assert_eq!(acc.len(), 2);
        let want = ftma::stats::median(&acc) as f32;
        assert_eq!(value(trial, "train/accuracy_median"), Some(want), "trial {trial}");
    }
    // The evaluation and the baselines one step past the last trial.
    for tag in ["eval/return_mean", "eval/captured_fraction", "pcontrol/return_mean"] {
        assert!(value(6, tag).is_some_and(f32::is_finite), "{tag} at step 6");
    }
    // Without a run directory there is nowhere to write it.
    let o = Command::new(FTMA).args(["train", "--tensorboard"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--out"));
}

#[test]
fn json_logs_are_one_object_per_line() {
    if common::jsbsim_root_or_skip("json_logs_are_one_object_per_line").is_none() {
        return;
    }
    let smoke = common::repo().join("configs/smoke.toml");
    let o = Command::new(FTMA)
        .args(["--log-format", "json", "train", "--config", smoke.to_str().unwrap(), "--backend", "cpu", "--progress", "bar"])
        .output()
        .unwrap();
    assert!(o.status.success());
    let stderr = String::from_utf8_lossy(&o.stderr);
    let lines: Vec<serde_json::Value> = stderr.lines().map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{l}: {e}"))).collect();
    assert!(lines.iter().all(|l| l["ts"].as_str().is_some_and(|t| t.ends_with('Z')) && l["msg"].is_string()), "{stderr}");
    // Progress comes as lines, never refreshed in place, even when a bar is asked for.
    assert!(lines.iter().any(|l| l["level"] == "progress" && l["msg"].as_str().unwrap().starts_with("trial 6/6")), "{stderr}");
    assert!(!stderr.contains('\r'));
    // An error is a JSON line too, with its exit code kept (the environment variable works
    // as the flag does).
    let o = Command::new(FTMA).args(["train", "--set", "learning.lamda=1"]).env("FTMA_LOG_FORMAT", "json").output().unwrap();
    assert_eq!(o.status.code(), Some(3));
    let e: serde_json::Value = serde_json::from_str(String::from_utf8_lossy(&o.stderr).trim()).unwrap();
    assert_eq!(e["level"], "error");
    assert!(e["msg"].as_str().unwrap().contains("lamda"));
}

#[test]
fn smoke_run_writes_everything_and_is_deterministic() {
    if common::jsbsim_root_or_skip("smoke_run_writes_everything_and_is_deterministic").is_none() {
        return;
    }
    let a = tmp("a");
    let (code, stdout, stderr) = train(&a, &[]);
    assert_eq!(code, 0, "{stderr}");
    let summary: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    for k in [
        "agents",
        "trials",
        "wall_s",
        "accuracy_first50_mean",
        "accuracy_last50_mean",
        "eval_full_duration_fraction",
        "eval_final_abs_dh_ft_median",
        "eval_final_abs_dmach_median",
        "eval_return_mean",
        "baseline_pcontrol_return",
        "baseline_noop_return",
    ] {
        assert!(summary.get(k).is_some(), "summary lacks {k}: {stdout}");
    }
    assert_eq!(summary["agents"], 2);
    for f in [
        "config.toml",
        "metrics.jsonl",
        "metrics.csv",
        "summary.json",
        "checkpoints/agent000.safetensors",
        "checkpoints/agent000.json",
        "trajectories/eval_agent000_start0.csv",
        "trajectories/pcontrol_start0.csv",
        "trajectories/train_last_agent000.csv",
    ] {
        assert!(a.join(f).is_file(), "missing {f}");
    }
    let csv = std::fs::read_to_string(a.join("metrics.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert_eq!(header, ftma::train::metrics::CSV_HEADER);
    // 2 agents × 6 trials of training, then 2 × 2 evaluations and 2 starts × 2 baselines.
    assert_eq!(csv.lines().count(), 1 + 12 + 4 + 4);
    let traj = std::fs::read_to_string(a.join("trajectories/eval_agent000_start0.csv")).unwrap();
    assert!(traj.starts_with("t,d_long,aoa_deg,theta_deg,q_dps,u_fps,d_thr,mach,h_ft,hdot_fps,d_lat,p_dps,phi_deg,beta_deg,psi_deg,r_dps,d_rp,action,explored,q0,q1,q2,q3,q4,cost"));
    // Provenance: meta.json ends complete, with the seed, size and executor of the run.
    let meta: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(a.join("meta.json")).unwrap()).unwrap();
    assert_eq!(meta["status"], "complete", "{meta}");
    assert_eq!(meta["backend"], "cpu");
    assert_eq!(meta["agents"], 2);
    assert_eq!(meta["trials"], 6);
    assert_eq!(meta["seed"], summary_seed(&a));
    assert!(meta["wall_s"].as_f64().is_some_and(|w| w > 0.0), "{meta}");
    assert!(meta["command"].as_array().is_some_and(|c| c.iter().any(|x| x == "train")), "{meta}");
    // The resolved config can be trained from again.
    let cfg = std::fs::read_to_string(a.join("config.toml")).unwrap();
    assert!(cfg.contains("trials = 6"));
    // Same seed, same metrics.
    let b = tmp("b");
    assert_eq!(train(&b, &[]).0, 0);
    assert_eq!(metrics_hash(&a), metrics_hash(&b), "two runs with the same seed differ");
    // Golden hash (x86_64 Linux; regenerate with FTMA_PRINT_GOLDEN=1 when the trainer changes on purpose).
    let h = metrics_hash(&a);
    if std::env::var("FTMA_PRINT_GOLDEN").is_ok() {
        eprintln!("golden metrics hash: {h:#018x}");
    }
    let golden = std::fs::read_to_string(common::repo().join("tests/golden/smoke-metrics-hash.txt")).unwrap();
    assert_eq!(format!("{h:#018x}"), golden.trim(), "metrics of configs/smoke.toml changed");
    // Training into a directory that holds a run is refused (exit 2, nothing touched) unless
    // --overwrite, which replaces it.
    let before = std::fs::read_to_string(a.join("metrics.csv")).unwrap();
    let (code, _, stderr) = train(&a, &["--set", "seed=9"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("already holds a run") && stderr.contains("--overwrite"), "{stderr}");
    assert_eq!(std::fs::read_to_string(a.join("metrics.csv")).unwrap(), before);
    let (code, _, stderr) = train(&a, &["--overwrite"]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(metrics_hash(&a), h, "the replaced run is the same run");
    // A different seed gives different metrics.
    let c = tmp("c");
    assert_eq!(train(&c, &["--set", "seed=8"]).0, 0);
    assert_ne!(metrics_hash(&a), metrics_hash(&c));
    // The checkpoint evaluates.
    let o = Command::new(FTMA)
        .args([
            "eval",
            "--checkpoint",
            a.join("checkpoints/agent001.safetensors").to_str().unwrap(),
            "--trials",
            "2",
            "--out",
            a.join("eval").to_str().unwrap(),
            "--json",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let ev: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(ev["eval_flights"], 2);
    assert!(a.join("eval/trajectories/eval_agent001_start1.csv").is_file());
    let eval_meta: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(a.join("eval/meta.json")).unwrap()).unwrap();
    assert_eq!(eval_meta["status"], "complete");
    assert!(eval_meta["command"].as_array().unwrap().iter().any(|c| c == "eval"));
    let again = Command::new(FTMA)
        .args([
            "eval",
            "--checkpoint",
            a.join("checkpoints/agent001.safetensors").to_str().unwrap(),
            "--out",
            a.join("eval").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert_eq!(again.status.code(), Some(2), "an evaluation is not overwritten by accident");
    // A missing checkpoint, or one without its sidecar, is named (exit 2).
    let lone = a.join("lone.safetensors");
    std::fs::copy(a.join("checkpoints/agent001.safetensors"), &lone).unwrap();
    for (path, names) in [(a.join("checkpoints/agent999.safetensors"), "agent999.safetensors"), (lone, "lone.json")] {
        let o = Command::new(FTMA).args(["eval", "--checkpoint", path.to_str().unwrap()]).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(names), "{err}");
    }
}

#[test]
fn bad_configs_fail_before_flying_and_name_the_key() {
    let cases: &[(&[&str], &str)] = &[
        (&["--set", "learning.lambda=1.2"], "learning.lambda"),
        (&["--set", "policy.epsilon=2"], "policy.epsilon"),
        (&["--set", "network.learning_rate=-1"], "network.learning_rate"),
        (&["--set", "policy.tableau=empty"], "policy.tableau"),
        (&["--set", "learning.lambdda=0.3"], "lambdda"),
        (&["--set", "aircraft.name=/no/such/plane.xml"], "/no/such/plane.xml"),
    ];
    for (args, key) in cases {
        let out = tmp("bad");
        let smoke = common::repo().join("configs/smoke.toml");
        let o = Command::new(FTMA)
            .args(["train", "--config", smoke.to_str().unwrap(), "--out", out.to_str().unwrap()])
            .args(*args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?} should fail");
        assert!(err.contains(key), "{args:?}: stderr lacks '{key}': {err}");
        assert!(!out.join("metrics.csv").exists(), "{args:?}: flew before failing");
    }
    // An unknown key in a file.
    let d = tmp("badfile");
    std::fs::create_dir_all(&d).unwrap();
    let f = d.join("c.toml");
    std::fs::write(&f, "trials = 2\n[policy]\nepsilonn = 0.1\n").unwrap();
    let o = Command::new(FTMA).args(["train", "--config", f.to_str().unwrap()]).output().unwrap();
    assert_eq!(o.status.code(), Some(3));
    assert!(String::from_utf8_lossy(&o.stderr).contains("epsilonn"));
}

/// `learning.algorithm = "es"` (the best presets' method) imitates the controller, then
/// searches: one metrics row per agent and generation, the imitation counted, the same
/// metrics from the same seed, and no accuracy (the outputs are not Q-values).
#[test]
fn the_evolution_strategy_path_imitates_then_searches_deterministically() {
    if common::jsbsim_root_or_skip("the_evolution_strategy_path_imitates_then_searches_deterministically").is_none() {
        return;
    }
    let es = ["--set", "learning.algorithm=es", "--set", "es.pairs=2", "--set", "es.imitate_rounds=2", "--set", "trials=3"];
    let (a, b) = (tmp("es-a"), tmp("es-b"));
    let (code, stdout, stderr) = train(&a, &es);
    assert_eq!(code, 0, "{stderr}");
    let summary: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(summary["trials"], 3);
    assert!(summary["accuracy_last50_mean"].is_null(), "{summary}");
    let rows = std::fs::read_to_string(a.join("metrics.jsonl")).unwrap();
    let train_rows = rows.lines().filter(|l| l.contains("\"kind\":\"train\"")).count();
    assert_eq!(train_rows, 2 * 3, "one row per agent and generation");
    let (code, _, stderr) = train(&b, &es);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(metrics_hash(&a), metrics_hash(&b), "same seed, same metrics");
    let c = tmp("es-c");
    let mut no_imitation = es.to_vec();
    no_imitation[5] = "es.imitate_rounds=0";
    let (code, _, stderr) = train(&c, &no_imitation);
    assert_eq!(code, 0, "{stderr}");
    assert_ne!(metrics_hash(&a), metrics_hash(&c), "the imitation changes where the search starts");
    for d in [a, b, c] {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// SIGTERM stops `ftma train` like a sweep (it used to leave meta.json "running"): after the
/// trial in flight the agents as trained so far are saved as checkpoints `ftma eval` reads,
/// meta.json says "interrupted", and the exit code is 75.
#[test]
fn sigterm_stops_train_with_its_agents_saved_and_exit_75() {
    if common::jsbsim_root_or_skip("sigterm_stops_train_with_its_agents_saved_and_exit_75").is_none() {
        return;
    }
    let out = tmp("sigterm");
    let smoke = common::repo().join("configs/smoke.toml");
    let child = Command::new(FTMA)
        .args(["train", "--config", smoke.to_str().unwrap(), "--out", out.to_str().unwrap(), "--backend", "cpu", "--set", "trials=100000"])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    while std::fs::read_to_string(out.join("metrics.csv")).map_or(0, |t| t.lines().count()) < 5 {
        assert!(started.elapsed().as_secs() < 60, "no trials within 60 s");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let killed = Command::new("kill").args(["-TERM", &child.id().to_string()]).status().unwrap();
    assert!(killed.success());
    let o = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(75), "{stderr}");
    assert!(stderr.contains("stopped after trial") && stderr.contains("checkpoints"), "{stderr}");
    let meta: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("meta.json")).unwrap()).unwrap();
    assert_eq!(meta["status"], "interrupted");
    let side: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("checkpoints/agent000.json")).unwrap()).unwrap();
    let done = side["trials"].as_u64().unwrap();
    // Five lines of metrics.csv: the header and two trials of the two agents.
    assert!((2..100_000).contains(&done), "{done} trials");
    let ckpt = out.join("checkpoints/agent000.safetensors");
    let e = Command::new(FTMA)
        .args(["eval", "--checkpoint", ckpt.to_str().unwrap(), "--trials", "1", "--backend", "cpu", "--json"])
        .output()
        .unwrap();
    assert!(e.status.success(), "{}", String::from_utf8_lossy(&e.stderr));
    let _ = std::fs::remove_dir_all(&out);
}
