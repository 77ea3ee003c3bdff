//! ftma's MIL-SPEC (Dryden) turbulence against JSBSim's own: the same model at the same
//! severity over 10 minutes of simulated time, different random streams. JSBSim flies the
//! f16 at 8,000 ft / Mach 0.6 with an autopilot holding airspeed and altitude
//! (scripts/jsbsim_turbulence.py; ten seeds, averaged); ftma runs its turbulence kernel
//! on 32 instances held at the trimmed airspeed and altitude (the gusts depend on those
//! two alone). One estimator (the script's) measures both: per component (north, east,
//! down) the standard deviation and the variance in four frequency bands (0–0.1, 0.1–0.5,
//! 0.5–2, 2–60 Hz), which must agree within 10% for light, moderate and severe turbulence.

use crate::common::*;
use ftma::cli::TrimChoice;
use ftma::fdm::props::b;
use std::fmt::Write;

/// (name, JSBSim's severity row, 20 ft wind in ft/s: JSBSim's reference settings).
const SEVERITIES: [(&str, u32, f64); 3] = [("light", 3, 25.3), ("moderate", 4, 50.6), ("severe", 6, 75.9)];
const SECONDS: f64 = 600.0;
const LANES: usize = 32;
/// JSBSim's seeds: ten flights of 10 minutes, averaged (the sampling error of a band's
/// variance is then about 4.5% for JSBSim, 2.5% for ftma's 32 instances).
const SEEDS: [&str; 10] = ["1", "2", "3", "4", "5", "6", "7", "8", "9", "10"];

fn stats(py: &str, args: &[&str]) -> serde_json::Value {
    let script = repo().join("scripts/jsbsim_turbulence.py");
    let o = std::process::Command::new(py).arg(&script).args(args).output().unwrap();
    assert!(o.status.success(), "jsbsim_turbulence.py {args:?}: {}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// ftma's gusts: the trimmed f16, its turbulence kernel run frame after frame on `LANES`
/// instances with the airspeed and altitude held, written as CSV `lane,u,v,w`.
fn ftma_series(severity: u32, w20: f64, path: &std::path::Path) {
    let ic = aircraft_ic("f16", 8000.0, 0.6);
    let (one, _) = ftma::commands::aircraft_start::start(&ic, TrimChoice::Full).unwrap();
    let state = one.lane_state(0);
    let mut batch = ftma::Batch::new(one.model.clone(), LANES);
    for i in 0..LANES {
        batch.set_lane_state(i, &state);
        batch.set(b::INSTANCE, i, i as f32);
    }
    batch.set_all(b::TURB_SEVERITY, severity as f32);
    batch.set_all(b::TURB_W20, w20 as f32);
    let frames = (SECONDS / ftma::DT as f64).round() as usize;
    let mut rows: Vec<Vec<[f32; 3]>> = (0..LANES).map(|_| Vec::with_capacity(frames)).collect();
    let seed = batch.seed;
    for k in 0..frames {
        batch.set_all(b::FRAME, (k + 1) as f32);
        batch.for_each_lane(|l| ftma::fdm::winds::winds(l, ftma::DT, seed));
        for (i, r) in rows.iter_mut().enumerate() {
            r.push([batch.get(b::TURB_N, i), batch.get(b::TURB_E, i), batch.get(b::TURB_D, i)]);
        }
    }
    let mut csv = String::from("lane,u,v,w\n");
    for (i, r) in rows.iter().enumerate() {
        for g in r {
            let _ = writeln!(csv, "{i},{},{},{}", g[0], g[1], g[2]);
        }
    }
    std::fs::write(path, csv).unwrap();
}

fn numbers(v: &serde_json::Value) -> Vec<f64> {
    let mut out = vec![];
    for c in 0..3 {
        out.push(v["sigma"][c].as_f64().unwrap());
        out.extend(v["band_variance"][c].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()));
    }
    out
}

#[test]
fn milspec_turbulence_has_jsbsims_statistics() {
    let Some(py) = python_or_skip("milspec_turbulence_has_jsbsims_statistics") else { return };
    if jsbsim_root_or_skip("milspec_turbulence_has_jsbsims_statistics").is_none() {
        return;
    }
    let dir = std::env::temp_dir().join(format!("ftma-turb-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let labels: Vec<String> = ["north", "east", "down"]
        .iter()
        .flat_map(|c| ["σ", "0–0.1 Hz", "0.1–0.5 Hz", "0.5–2 Hz", "2–60 Hz"].map(|k| format!("{c} {k}")))
        .collect();
    let mut bad = vec![];
    for (name, severity, w20) in SEVERITIES {
        let (sev, w) = (severity.to_string(), w20.to_string());
        let mut jsb = vec![0.0; 15];
        for seed in SEEDS {
            let j = stats(&py, &["--severity", &sev, "--w20-fps", &w, "--seconds", &SECONDS.to_string(), "--seed", seed]);
            for (acc, x) in jsb.iter_mut().zip(numbers(&j)) {
                *acc += x / SEEDS.len() as f64;
            }
        }
        let path = dir.join(format!("{name}.csv"));
        ftma_series(severity, w20, &path);
        let ours = numbers(&stats(&py, &["--series", path.to_str().unwrap()]));
        let mut report = vec![];
        for ((label, o), j) in labels.iter().zip(&ours).zip(&jsb) {
            let r = o / j - 1.0;
            report.push(format!("{label} {o:.3}/{j:.3} ({:+.1}%)", 100.0 * r));
            if r.abs() > 0.10 {
                bad.push(format!("{name}: {label}: ftma {o:.4}, JSBSim {j:.4} ({:+.1}%)", 100.0 * r));
            }
        }
        eprintln!("{name} (severity {severity}, W20 {w20} ft/s), ftma/JSBSim: {}", report.join("; "));
    }
    std::fs::remove_dir_all(&dir).ok();
    assert!(bad.is_empty(), "{bad:#?}");
}
