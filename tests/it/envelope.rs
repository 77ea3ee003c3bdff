//! Targets as inputs and the training envelope end to end: a batch learner that observes the
//! errors to its targets trains on drawn start/target pairs, flies the held-out grid
//! (`grid.jsonl`, the summary's grid fractions) and is served other targets by `ftma eval`;
//! inputs that cannot see the targets are refused an envelope by name; the GPU rollout flies
//! per-flight targets and error inputs like the CPU executor.

use crate::common;
use crate::gpu_support;
use std::path::PathBuf;
use std::process::Command;

const FTMA: &str = env!("CARGO_BIN_EXE_ftma");

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ftma-envelope-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// The paper's inputs with ψ and δRP replaced by the errors to the targets.
const INPUTS: &str = r#"observation.inputs=["d_long","aoa_deg","theta_deg","q_dps","u_fps","d_thr","mach","h_ft","hdot_fps","mach_err","h_err_ft","p_dps","phi_deg","beta_deg","r_dps","d_lat"]"#;

/// The smoke config as an envelope-trained batch learner (the batch learner's smoke settings
/// of the pqn tests: 2 agents × 3 trials × 4 flights of 20 s at 2 Hz) with a 2 × 2 grid.
fn sets() -> Vec<&'static str> {
    let mut v = crate::pqn::SETS.to_vec();
    v.extend([
        "cost.capture_bonus=0.01",
        INPUTS,
        "envelope.enabled=true",
        "envelope.grid_delta_altitude_ft=[-1000.0, 1000.0]",
        "envelope.grid_delta_mach=[0.0, 0.05]",
    ]);
    v
}

#[test]
fn an_envelope_run_flies_the_grid_and_its_policy_is_served_other_targets() {
    let out = tmp("train");
    let s = common::train_smoke_json(&sets(), &out);
    assert_eq!(s["eval_grid_pairs"], 4);
    let grid = std::fs::read_to_string(out.join("grid.jsonl")).unwrap();
    let rows: Vec<serde_json::Value> = grid.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(rows.len(), 4 * 2 + 4, "2 agents and the controller on every pair");
    let start_h = 8000.0;
    for r in &rows {
        let dh = r["delta_altitude_ft"].as_f64().unwrap();
        assert!(dh == -1000.0 || dh == 1000.0, "{r}");
        assert!((r["target_altitude_ft"].as_f64().unwrap() - (start_h + dh)).abs() < 1e-9, "{r}");
        // The final errors are to the flight's own targets.
        assert!(r["final_abs_dh_ft"].as_f64().unwrap() >= 0.0);
    }
    let frac = |pilot: &dyn Fn(&str) -> bool| {
        let sel: Vec<&serde_json::Value> = rows.iter().filter(|r| pilot(r["pilot"].as_str().unwrap())).collect();
        sel.iter().filter(|r| r["captured"] == true).count() as f64 / sel.len() as f64
    };
    assert_eq!(s["eval_grid_captured_fraction"].as_f64().unwrap(), frac(&|p| p != "pcontrol"));
    assert_eq!(s["baseline_pcontrol_grid_captured_fraction"].as_f64().unwrap(), frac(&|p| p == "pcontrol"));
    // `ftma plot` draws the grid.
    let p = Command::new(FTMA).arg("plot").arg(&out).arg("--out").arg(out.join("plots")).output().unwrap();
    assert!(p.status.success(), "{}", String::from_utf8_lossy(&p.stderr));
    assert!(out.join("plots/grid.png").is_file() && out.join("plots/grid.svg").is_file());
    // The policy sees its targets, so `ftma eval` may fly it to others.
    let ck = out.join("checkpoints/agent000.safetensors");
    let e = Command::new(FTMA)
        .args(["eval", "--checkpoint"])
        .arg(&ck)
        .args(["--trials", "1", "--json", "--backend", "cpu", "--set", "task.target_mach=0.62", "--set", "task.target_altitude_ft=7000"])
        .output()
        .unwrap();
    assert!(e.status.success(), "{}", String::from_utf8_lossy(&e.stderr));
    // Other inputs than the trained ones are refused by name.
    let e = Command::new(FTMA)
        .args(["eval", "--checkpoint"])
        .arg(&ck)
        .args(["--trials", "1", "--backend", "cpu", "--set", r#"observation.inputs=["d_long","aoa_deg","theta_deg","q_dps","u_fps","d_thr","mach","h_ft","hdot_fps","d_lat","p_dps","phi_deg","beta_deg","psi_deg","r_dps","d_rp"]"#])
        .output()
        .unwrap();
    assert_eq!(e.status.code(), Some(3));
    assert!(String::from_utf8_lossy(&e.stderr).contains("observation.inputs"));
}

#[test]
fn bad_inputs_and_an_envelope_that_cannot_see_its_targets_are_refused_by_name() {
    let run = |sets: &[&str]| {
        Command::new(FTMA).arg("train").args(common::smoke_args(sets)).args(["--quiet", "--backend", "cpu"]).output().unwrap()
    };
    let blind: Vec<&str> = sets().into_iter().filter(|s| !s.starts_with("observation.inputs")).collect();
    let o = run(&blind);
    assert_eq!(o.status.code(), Some(3));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("envelope.enabled") && err.contains("h_err_ft"), "{err}");
    for (bad, says) in [
        (r#"observation.inputs=["d_long"]"#, "exactly 16"),
        (
            r#"observation.inputs=["d_long","aoa_deg","theta_deg","q_dps","u_fps","d_thr","mach","h_ft","hdot_fps","mach_err","h_err_ft","p_dps","phi_deg","beta_deg","r_dps","wind"]"#,
            "unknown input \"wind\"",
        ),
        (
            r#"observation.inputs=["d_long","aoa_deg","theta_deg","q_dps","u_fps","d_thr","mach","h_ft","hdot_fps","mach_err","h_err_ft","p_dps","phi_deg","beta_deg","r_dps","mach"]"#,
            "named twice",
        ),
    ] {
        let mut sets: Vec<&str> = self::sets();
        sets.push(bad);
        let o = run(&sets);
        assert_eq!(o.status.code(), Some(3), "{bad}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("observation.inputs") && err.contains(says), "{bad}: {err}");
    }
}

#[cfg(feature = "gpu")]
#[test]
fn gpu_rollout_flies_per_flight_targets_and_error_inputs_like_the_cpu() {
    use ftma::backend::{cpu, Flights, Rollout};
    use ftma::train::agent::pilots;
    use ftma::train::{Agent, Setup};
    let Some(ctx) = gpu_support::context_or_skip("gpu_rollout_flies_per_flight_targets_and_error_inputs_like_the_cpu") else { return };
    let text = std::fs::read_to_string(common::repo().join("configs/smoke.toml")).unwrap();
    let sets: Vec<String> = self::sets().iter().map(|s| s.to_string()).collect();
    let mut cfg = ftma::config::TrainConfig::resolve(Some(("smoke.toml", &text)), &sets).unwrap();
    cfg.agents = 4;
    let setup = Setup::new(cfg).unwrap();
    let agents: Vec<Agent> = (0..4).map(|i| Agent::new(i, &setup)).collect();
    // Four flights from the nominal start to four different targets, the last the start's
    // own (inside the capture tolerances from the first decision: the capture bonus).
    let targets = vec![[7000.0, 0.55], [9000.0, 0.6], [10_000.0, 0.65], [8000.0, 0.6]];
    let world = setup.world.with_pairs(vec![setup.world.starts[0].clone(); 4], targets.clone());
    let flights = Flights { start_of: vec![0, 1, 2, 3], pilot_of: vec![0, 1, 2, 3], instance_of: None };
    let cpu = cpu::fly(&world, &pilots(&agents, false, 5), &flights);
    let mut r = ftma::backend::gpu::GpuRollout::new(ctx);
    let gpu = r.fly(&world, &pilots(&agents, false, 5), &flights).unwrap().episodes;
    let (mut same, mut total, mut dx, mut dc, mut ds) = (0usize, 0usize, 0.0f32, 0.0f64, 0.0f64);
    for (k, (c, g)) in cpu.iter().zip(&gpu).enumerate() {
        assert_eq!(c.target, targets[k]);
        assert_eq!(g.target, targets[k]);
        // The first decision's error inputs: (M − M*) and (H − H*) of the start, scaled.
        let s0 = &c.steps[0];
        let mach_err = s0.raw[9];
        assert!((mach_err - (0.6 - targets[k][1] as f32)).abs() < 1e-3, "flight {k}: mach_err {mach_err}");
        assert!((s0.raw[10] - (8000.0 - targets[k][0] as f32)).abs() < 1.0, "flight {k}: h_err {}", s0.raw[10]);
        total += c.steps.len();
        for (a, b) in c.steps.iter().zip(&g.steps) {
            if a.action != b.action {
                break;
            }
            same += 1;
            dx = a.x.iter().zip(&b.x).map(|(p, q)| (p - q).abs()).fold(dx, f32::max);
            // Relative, floored at 10 cost units: one f32 ulp of Mach 0.6 (6e-8) is 1e-3
            // of Table 3's cost (16 per 0.001 Mach), so near a target absolute costs differ by that.
            dc = dc.max((a.cost - b.cost).abs() / a.cost.abs().max(10.0));
            ds = ds.max((a.shaping - b.shaping).abs());
        }
    }
    eprintln!(
        "per-flight targets, GPU vs CPU: {same}/{total} decisions identical before any divergence; max |Δx| {dx:.2e}, max relative |Δcost| {dc:.2e}, max |Δshaping| {ds:.2e}"
    );
    // The flight to its own start was paid the bonus on its first decision, on both.
    assert!(cpu[3].steps[0].shaping > 0.005 && gpu[3].steps[0].shaping > 0.005, "{} {}", cpu[3].steps[0].shaping, gpu[3].steps[0].shaping);
    assert!(same as f64 >= 0.9 * total as f64, "{same}/{total}");
    assert!(dx < 1e-3, "inputs differ by {dx}");
    assert!(dc < 1e-3, "costs differ by {dc}");
    assert!(ds < 1e-3, "shaping terms differ by {ds}");
}
