//! `ftma bench train` and `ftma bench sweep` on configs/smoke.toml: their JSON schemas, the
//! time split adding up, and the learner/rollout ratio the GPU issue reads.

use crate::common;

use std::process::Command;

const FTMA: &str = env!("CARGO_BIN_EXE_ftma");

fn bench(args: &[&str]) -> serde_json::Value {
    let smoke = common::repo().join("configs/smoke.toml");
    let o = Command::new(FTMA).arg("bench").args(args).args(["--config", smoke.to_str().unwrap(), "--json"]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn bench_train_reports_the_time_split_per_population() {
    if common::jsbsim_root_or_skip("bench_train_reports_the_time_split_per_population").is_none() {
        return;
    }
    let v = bench(&["train", "--agents", "1,4", "--trials", "2", "--paper-trials", "3"]);
    assert_eq!(v["paper_experiment"]["trials"], 3);
    let pops = v["populations"].as_array().unwrap();
    assert_eq!(pops.iter().map(|p| p["agents"].as_u64().unwrap()).collect::<Vec<_>>(), vec![1, 4]);
    for p in pops {
        let f = |k: &str| p[k].as_f64().unwrap_or_else(|| panic!("{k} missing: {p}"));
        assert_eq!(p["backend"], "cpu");
        assert!(f("rollout_s") > 0.0 && f("learn_s") > 0.0);
        assert!(f("rollout_s") + f("learn_s") <= f("wall_s") * 1.05 + 1e-3, "{p}");
        assert!((f("learn_over_rollout") - f("learn_s") / f("rollout_s")).abs() < 1e-9);
        assert!((f("replay_s") + f("ga_s") - f("learn_s")).abs() <= 0.05 * f("learn_s") + 1e-3, "{p}");
        assert!((f("agent_trials_per_second") * f("wall_s") - f("agents") * 2.0).abs() < 1e-6);
    }
}

#[test]
fn bench_sweep_compares_packed_and_sequential_members() {
    if common::jsbsim_root_or_skip("bench_sweep_compares_packed_and_sequential_members").is_none() {
        return;
    }
    let v = bench(&["sweep", "--members", "3", "--trials", "1", "--backend", "cpu"]);
    assert_eq!(v["identical_results"], true, "packing must not change any member's metrics: {v}");
    for mode in ["packed", "sequential"] {
        assert_eq!(v[mode]["members"], 3, "{v}");
        assert_eq!(v[mode]["mode"], mode);
    }
    let mps = |m: &str| v[m]["members_per_second"].as_f64().unwrap();
    assert!((v["speedup"].as_f64().unwrap() - mps("packed") / mps("sequential")).abs() < 1e-9, "{v}");
    assert!(v["device"].as_str().unwrap().contains("CPU executor"), "the device is named: {v}");
}
