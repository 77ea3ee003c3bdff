//! FGWinds' 1 − cosine gust against live JSBSim and between the executors: the f16 trimmed
//! (longitudinal) at 8,000 ft / Mach 0.6 flies 12 s; from 2 s `atmosphere/cosine-gust/start`
//! is 1 and a 2/4/2 s gust of 15 ft/s blows along body y (frame 1) or from below (local NED,
//! frame 3). The total wind follows JSBSim's within 1e-3 ft/s, the flight within the flight
//! tolerances (Δh 5 ft, ΔMach 0.002, Δα 0.1°, Δθ 0.1°, and Δφ, Δβ 0.1°); GPU against CPU
//! (lavapipe) within 1e-3 ft/s and the same tolerances.

use crate::common::*;
use std::path::Path;

const RECORD: &str = "atmosphere/total-wind-north-fps,atmosphere/total-wind-east-fps,atmosphere/total-wind-down-fps,position/h-sl-ft,velocities/mach,aero/alpha-deg,aero/beta-deg,attitude/theta-deg,attitude/phi-deg";
const FTMA: &str = env!("CARGO_BIN_EXE_ftma");

fn fly(program: &[&str], extra: &[&str], gust: &[&str], controls: &Path, out: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut cmd = std::process::Command::new(program[0]);
    cmd.args(&program[1..]).args(["fly", "--aircraft", "f16", "--altitude-ft", "8000", "--mach", "0.6", "--trim", "longitudinal"]);
    for g in gust {
        cmd.args(["--init-prop", g]);
    }
    let o = cmd
        .args(["--duration", "12", "--controls", controls.to_str().unwrap(), "--record", RECORD, "--out", out.to_str().unwrap()])
        .args(extra)
        .output()
        .unwrap();
    assert!(o.status.success(), "{program:?} fly with {gust:?}: {}", String::from_utf8_lossy(&o.stderr));
    read_csv(out)
}

/// Largest |Δ| of each recorded column, and the failures against the tolerances.
fn compare(label: &str, h: &[String], a: &[Vec<f64>], b: &[Vec<f64>], bad: &mut Vec<String>) {
    assert_eq!(a.len(), b.len(), "{label}: row counts");
    let mut report = vec![];
    for (k, name) in h.iter().enumerate().skip(1) {
        let m = a.iter().zip(b).map(|(x, y)| (x[k] - y[k]).abs()).fold(0.0, f64::max);
        let tol = match name.as_str() {
            n if n.starts_with("atmosphere/") => 1e-3,
            "position/h-sl-ft" => 5.0,
            "velocities/mach" => 0.002,
            _ => 0.1,
        };
        report.push(format!("{name} {m:.2e}"));
        if m > tol {
            bad.push(format!("{label}: {name} differs by {m} (tolerance {tol})"));
        }
    }
    eprintln!("{label}: 12 s max |Δ|: {}", report.join(", "));
}

#[test]
fn a_cosine_gust_blows_as_in_jsbsim() {
    let Some(py) = python_or_skip("a_cosine_gust_blows_as_in_jsbsim") else { return };
    if jsbsim_root_or_skip("a_cosine_gust_blows_as_in_jsbsim").is_none() {
        return;
    }
    let dir = std::env::temp_dir().join(format!("ftma-cosgust-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let controls = dir.join("controls.csv");
    std::fs::write(&controls, "t,atmosphere/cosine-gust/start\n2,1\n").unwrap();
    let oracle = repo().join("scripts/jsbsim_oracle.py");
    let mut bad = vec![];
    let cases: [(&str, &[&str]); 2] = [
        (
            "body y",
            &["atmosphere/cosine-gust/Y-velocity-ft_sec=1", "atmosphere/cosine-gust/magnitude-ft_sec=15", "atmosphere/cosine-gust/frame=1"],
        ),
        (
            "local up",
            &[
                "atmosphere/cosine-gust/Z-velocity-ft_sec=-1",
                "atmosphere/cosine-gust/magnitude-ft_sec=15",
                "atmosphere/cosine-gust/frame=3",
            ],
        ),
    ];
    for (label, gust) in cases {
        let tag = label.replace(' ', "-");
        let (hf, f) = fly(&[FTMA], &[], gust, &controls, &dir.join(format!("ftma-{tag}.csv")));
        let (hj, j) = fly(&[&py, oracle.to_str().unwrap()], &[], gust, &controls, &dir.join(format!("jsbsim-{tag}.csv")));
        assert_eq!(hf, hj);
        // The gust did blow: 15 ft/s at its peak.
        let peak = f.iter().map(|r| (r[1].powi(2) + r[2].powi(2) + r[3].powi(2)).sqrt()).fold(0.0, f64::max);
        assert!((peak - 15.0).abs() < 0.01, "{label}: peak gust {peak} ft/s");
        compare(&format!("{label}, ftma vs JSBSim"), &hf, &f, &j, &mut bad);
        #[cfg(feature = "gpu")]
        if crate::gpu_support::context_or_skip("a_cosine_gust_blows_as_in_jsbsim (GPU)").is_some() {
            let adapter = std::env::var("FTMA_TEST_ADAPTER").unwrap_or_else(|_| "llvmpipe".into());
            let gpu = ["--backend", "gpu", "--adapter", adapter.as_str()];
            let (hg, g) = fly(&[FTMA], &gpu, gust, &controls, &dir.join(format!("gpu-{tag}.csv")));
            assert_eq!(hf, hg);
            compare(&format!("{label}, GPU vs CPU"), &hf, &g, &f, &mut bad);
        }
    }
    std::fs::remove_dir_all(&dir).ok();
    assert!(bad.is_empty(), "{bad:#?}");
}
