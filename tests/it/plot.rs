//! `ftma plot` on a training run directory and on a sweep directory writes non-empty PNG and
//! SVG figures; `ftma eval --acmi` writes a Tacview track.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::Command;

const FTMA: &str = env!("CARGO_BIN_EXE_ftma");

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ftma-plot-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(FTMA).args(args).output().unwrap();
    (o.status.code().unwrap_or(-1), String::from_utf8_lossy(&o.stdout).to_string(), String::from_utf8_lossy(&o.stderr).to_string())
}

fn smoke() -> String {
    common::repo().join("configs/smoke.toml").display().to_string()
}

/// Both files of a figure exist, are non-empty, and are a PNG and an SVG with text drawn.
fn assert_figure(dir: &Path, name: &str) {
    let png = std::fs::read(dir.join(format!("{name}.png"))).unwrap_or_else(|e| panic!("{name}.png: {e}"));
    assert!(png.len() > 10_000, "{name}.png is {} bytes", png.len());
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{name}.png is a PNG");
    let svg = std::fs::read_to_string(dir.join(format!("{name}.svg"))).unwrap();
    assert!(svg.len() > 2_000 && svg.contains("<svg") && svg.contains("<text"), "{name}.svg");
}

#[test]
fn plot_a_training_run_and_write_an_acmi_track() {
    if common::jsbsim_root_or_skip("plot_a_training_run_and_write_an_acmi_track").is_none() {
        return;
    }
    let d = tmp("run");
    let out = d.join("run");
    let (code, _, stderr) = run(&["train", "--config", &smoke(), "--out", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, 0, "{stderr}");
    let (code, stdout, stderr) = run(&["plot", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    let plots = out.join("plots");
    for name in ["learning", "train_altitude_mach", "train_controls", "eval_altitude_mach", "eval_controls"] {
        assert_figure(&plots, name);
        assert!(stdout.contains(&format!("{name}.png")) && stdout.contains(&format!("{name}.svg")), "{stdout}");
    }
    // One agent's curve, into another directory.
    let one = d.join("agent1");
    let (code, _, stderr) = run(&["plot", out.to_str().unwrap(), "--agent", "1", "--window", "3", "--out", one.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    assert_figure(&one, "learning");
    let (code, _, stderr) = run(&["plot", out.to_str().unwrap(), "--agent", "9", "--out", one.to_str().unwrap()]);
    assert_eq!(code, 2, "{stderr}");
    // A Tacview track of the evaluation flights.
    let acmi = d.join("eval.acmi");
    let ev = d.join("eval");
    let ckpt = out.join("checkpoints/agent000.safetensors");
    let (code, stdout, stderr) = run(&[
        "eval",
        "--checkpoint",
        ckpt.to_str().unwrap(),
        "--trials",
        "2",
        "--acmi",
        acmi.to_str().unwrap(),
        "--json",
        "--out",
        ev.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    serde_json::from_str::<serde_json::Value>(&stdout).expect("--json output stays one JSON object");
    let text = std::fs::read_to_string(&acmi).unwrap();
    assert!(text.starts_with("FileType=text/acmi/tacview\nFileVersion=2.1\n"), "{}", &text[..80.min(text.len())]);
    assert!(text.contains("\n#0\n") && text.contains(",Name=") && text.contains("Type=Air+FixedWing"), "{}", &text[..800.min(text.len())]);
    // Three objects (two evaluation flights and the baseline); object 101 has one sample per
    // decision of the nominal evaluation flight.
    let (header, rows) = common::read_csv(&ev.join("trajectories/eval_agent000_start0.csv"));
    let first: Vec<&str> = text.lines().filter(|l| l.starts_with("101,T=")).collect();
    assert_eq!(first.len(), rows.len());
    assert!(text.lines().any(|l| l.starts_with("103,T=")));
    let col = |n: &str| header.iter().position(|h| h == n).unwrap();
    for (line, row) in first.iter().zip(&rows) {
        let alt: f64 = line.split('|').nth(2).unwrap().parse().unwrap();
        assert!((alt - row[col("h_ft")] * 0.3048).abs() < 0.1, "altitude in metres: {alt} vs {} ft", row[col("h_ft")]);
    }
    // Heading about 0: the aircraft flies north, about Σ u·cos θ·dt.
    let dt = rows[1][0] - rows[0][0];
    let north_m: f64 = rows[..rows.len() - 1].iter().map(|r| r[col("u_fps")] * r[col("theta_deg")].to_radians().cos() * dt * 0.3048).sum();
    let lat: f64 = first[first.len() - 1].split('|').nth(1).unwrap().parse().unwrap();
    let want = (north_m / 6_378_137.0).to_degrees();
    assert!((lat - want).abs() < 0.1 * want, "dead-reckoned latitude {lat} vs about {want}");
    // Not a run directory: a usage error.
    let (code, _, _) = run(&["plot", d.to_str().unwrap()]);
    assert_eq!(code, 2);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn plot_a_sweep() {
    if common::jsbsim_root_or_skip("plot_a_sweep").is_none() {
        return;
    }
    let d = tmp("sweep");
    let spec = d.join("s.toml");
    std::fs::write(
        &spec,
        format!(
            "base = \"{}\"\nrepeats = 2\n[parameters]\n\"network.learning_rate\" = {{ values = [1e-3, 3e-3] }}\n\"learning.lambda\" = {{ values = [0.4, 0.8] }}\n",
            smoke()
        ),
    )
    .unwrap();
    let out = d.join("out");
    let (code, _, stderr) = run(&["sweep", "run", spec.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, 0, "{stderr}");
    let (code, _, stderr) = run(&["plot", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    for name in ["sweep_accuracy", "sweep_capture", "sweep_heatmap", "sweep_learning"] {
        assert_figure(&out.join("plots"), name);
    }
    // A member's directory is a training run directory too.
    let member = std::fs::read_dir(out.join("members")).unwrap().next().unwrap().unwrap().path();
    let (code, _, stderr) = run(&["plot", member.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    assert_figure(&member.join("plots"), "eval_altitude_mach");
    let _ = std::fs::remove_dir_all(&d);
}
