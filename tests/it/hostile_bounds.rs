//! Hostile sizes, ranges and faults: crossed task limits, sizes beyond the machine's memory,
//! huge thread counts and altitudes outside the standard atmosphere refused up front, naming
//! the key or flag and the bound, before anything is written; a diverging `ftma fly` exits 8
//! with its CSV kept; a very long flight streams its rows; initial tank contents clamped or
//! refused, a failed trim naming its start; a failed write leaving meta.json "failed" and no
//! partial files; empty `--params-json` and a bad `--jsbsim-root` named.

use crate::common;

use std::path::PathBuf;
use std::process::Command;

const FTMA: &str = env!("CARGO_BIN_EXE_ftma");

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ftma-hostile-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Exit code and stderr.
fn run(args: &[&str]) -> (i32, String) {
    let out = Command::new(FTMA).args(args).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).to_string())
}

fn toy() -> String {
    common::repo().join("tests/data/toy/toy.xml").to_str().unwrap().to_string()
}

/// `ftma train --set KEY=VALUE --out DIR` fails with `code`, stderr holds every `expect`, and
/// DIR was never created.
fn train_refused(set: &str, code: i32, expect: &[&str]) {
    let out = tmp("train-refused");
    let (c, err) = run(&["train", "--backend", "cpu", "--set", set, "--out", out.to_str().unwrap()]);
    assert_eq!(c, code, "{set}: {err}");
    for e in expect {
        assert!(err.contains(e), "{set}: stderr lacks '{e}':\n{err}");
    }
    assert!(!out.exists(), "{set}: the run wrote {}", out.display());
}

#[test]
fn crossed_or_non_finite_task_values_are_refused_naming_the_key() {
    train_refused("task.alpha_limits_deg=[30.0, -10.0]", 3, &["task.alpha_limits_deg", "increasing"]);
    train_refused("task.mach_limits=[1.5, 0.2]", 3, &["task.mach_limits", "increasing"]);
    train_refused("task.crash_altitude_ft=30000.0", 3, &["task.crash_altitude_ft", "task.ceiling_ft"]);
    train_refused("task.ceiling_ft=nan", 3, &["task.ceiling_ft", "finite"]);
    train_refused("task.target_altitude_ft=inf", 3, &["task.target_altitude_ft", "finite"]);
}

#[test]
fn sizes_beyond_the_memory_limit_are_refused_before_anything_is_written() {
    for set in ["agents=1000000000", "network.hidden=100000000", "task.trial_seconds=1e12"] {
        train_refused(set, 3, &["GiB of memory", "but the limit is"]);
    }
    let (c, err) = run(&["bench", "train", "--agents", "1000000000", "--trials", "1", "--paper-trials", "0", "--backend", "cpu"]);
    assert_eq!(c, 3, "{err}");
    assert!(err.contains("agents = 1000000000") && err.contains("but the limit is"), "{err}");
    // An explicit limit: the smoke config fits in 1 GiB and not in 100 KiB.
    let smoke = common::repo().join("configs/smoke.toml");
    let o = Command::new(FTMA)
        .args(["config", "show", "--config", smoke.to_str().unwrap()])
        .env("FTMA_MEMORY_LIMIT_GIB", "0.0001")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(err.contains("FTMA_MEMORY_LIMIT_GIB"), "{err}");
    let o = Command::new(FTMA)
        .args(["config", "show", "--config", smoke.to_str().unwrap()])
        .env("FTMA_MEMORY_LIMIT_GIB", "1")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn eval_with_a_billion_trials_is_refused_before_meta_json() {
    let run_dir = tmp("eval-run");
    let smoke = common::repo().join("configs/smoke.toml");
    let (c, err) = run(&[
        "train",
        "--config",
        smoke.to_str().unwrap(),
        "--backend",
        "cpu",
        "--set",
        "trials=1",
        "--out",
        run_dir.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(c, 0, "{err}");
    let eval_dir = run_dir.join("eval-huge");
    let ckpt = run_dir.join("checkpoints/agent000.safetensors");
    let (c, err) = run(&[
        "eval",
        "--backend",
        "cpu",
        "--checkpoint",
        ckpt.to_str().unwrap(),
        "--trials",
        "1000000000",
        "--out",
        eval_dir.to_str().unwrap(),
    ]);
    assert_eq!(c, 3, "{err}");
    assert!(err.contains("GiB of memory") && err.contains("eval.perturbed = 999999999"), "{err}");
    assert!(!eval_dir.join("meta.json").exists(), "meta.json was written");
    let _ = std::fs::remove_dir_all(&run_dir);
}

#[test]
fn a_huge_thread_count_is_a_usage_error_naming_the_bound() {
    let (c, err) = run(&["bench", "fdm", "--aircraft", &toy(), "--threads", "100000", "--backend", "cpu"]);
    assert_eq!(c, 2, "{err}");
    assert!(err.contains("--threads 100000") && err.contains("at most 4 ×"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn altitudes_outside_the_standard_atmosphere_are_refused() {
    let out = tmp("low-fly").with_extension("csv");
    for args in [
        vec!["trim", "--aircraft", &toy(), "--altitude-ft=-30000"],
        vec!["fly", "--aircraft", &toy(), "--altitude-ft=-30000", "--duration", "1", "--backend", "cpu", "--out", out.to_str().unwrap()],
        // Above the 1976 table the atmosphere extends its last layer, as JSBSim does, up to
        // 1,000,000 ft (a start in orbit); beyond that the start is refused.
        vec!["trim", "--aircraft", &toy(), "--altitude-ft=2000000"],
    ] {
        let (c, err) = run(&args);
        assert_eq!(c, 2, "{args:?}: {err}");
        assert!(err.contains("--altitude-ft") && err.contains("standard atmosphere"), "{err}");
    }
    assert!(!out.exists());
    train_refused("task.start_altitude_ft=-30000.0", 3, &["task.start_altitude_ft", "standard atmosphere"]);
}

/// The toy aircraft with a pitch inertia so small that the first frames overflow.
fn diverging_toy() -> PathBuf {
    let edit = |text: String| {
        let edited = text.replace("<iyy unit=\"SLUG*FT2\"> 20000 </iyy>", "<iyy unit=\"SLUG*FT2\"> 1e-30 </iyy>");
        assert_ne!(text, edited);
        edited
    };
    common::copy_toy(&tmp("diverging-toy"), edit)
}

#[test]
fn a_diverging_fly_exits_8_and_keeps_its_csv() {
    let model = diverging_toy();
    let out = tmp("diverged").with_extension("csv");
    let (c, err) = run(&[
        "fly",
        "--aircraft",
        model.to_str().unwrap(),
        "--trim",
        "none",
        "--duration",
        "1",
        "--backend",
        "cpu",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(c, 8, "{err}");
    assert!(err.contains("diverged") && err.contains(out.to_str().unwrap()), "{err}");
    let csv = std::fs::read_to_string(&out).unwrap();
    assert!(csv.starts_with("t,position/h-sl-ft"), "{csv}");
    assert!(csv.lines().count() > 2 && csv.contains("NaN"), "{csv}");
    // The healthy toy flies and exits 0.
    let (c, err) =
        run(&["fly", "--aircraft", &toy(), "--duration", "1", "--backend", "cpu", "--out", out.to_str().unwrap(), "--overwrite"]);
    assert_eq!(c, 0, "{err}");
    let _ = std::fs::remove_file(&out);
}

#[test]
fn an_empty_params_json_and_a_bad_jsbsim_root_are_named() {
    let (c, err) = run(&["train", "--params-json", ""]);
    assert_eq!(c, 3, "{err}");
    assert!(err.contains("--params-json: the argument is empty"), "{err}");
    assert!(!err.contains("No such file"), "{err}");
    let (c, err) = run(&["aircraft", "list", "--jsbsim-root", "/nonexistent/jsbsim-root"]);
    assert_eq!(c, 4, "{err}");
    assert!(err.contains("/nonexistent/jsbsim-root"), "{err}");
    let empty = tmp("empty-root");
    std::fs::create_dir_all(&empty).unwrap();
    let (c, err) = run(&["aircraft", "list", "--jsbsim-root", empty.to_str().unwrap()]);
    assert_eq!(c, 4, "{err}");
    assert!(err.contains(empty.to_str().unwrap()) && err.contains("no aircraft"), "{err}");
}

/// `ftma fly --duration 1e9` streams its rows to the file as they are recorded (it used to
/// hold every row in memory and write nothing until the end): the CSV grows while the flight
/// runs, in time order, and the process holds little memory.
#[test]
fn a_very_long_fly_streams_rows_to_its_file() {
    let out = tmp("long-fly").with_extension("csv");
    let mut child = Command::new(FTMA)
        .args(["fly", "--aircraft", &toy(), "--mach", "0.5", "--duration", "1e9", "--every", "12", "--backend", "cpu"])
        .args(["--record", "simulation/sim-time-sec", "--out", out.to_str().unwrap()])
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    while std::fs::metadata(&out).map_or(0, |m| m.len()) < 256 * 1024 {
        assert!(started.elapsed().as_secs() < 60, "no 256 KiB of rows within 60 s");
        assert!(child.try_wait().unwrap().is_none(), "fly ended early");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let rss_kib: u64 = std::fs::read_to_string(format!("/proc/{}/status", child.id()))
        .unwrap()
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:").map(|v| v.trim().trim_end_matches("kB").trim().parse().unwrap()))
        .unwrap();
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(rss_kib < 256 * 1024, "fly holds {rss_kib} KiB while streaming");
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,simulation/sim-time-sec"));
    let rows: Vec<Vec<f64>> =
        lines.filter(|l| l.split(',').count() == 2).map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect();
    assert!(rows.len() > 1000, "{} rows", rows.len());
    for w in rows.windows(2) {
        assert!(w[1][0] > w[0][0], "rows out of order: {:?}", w);
    }
    let _ = std::fs::remove_file(&out);
}

/// Initial tank contents beyond the capacity are the capacity (JSBSim's `FGTank::SetContents`
/// clamps them; the trim used to fail with a singular Jacobian), negative contents are refused
/// naming the tank, and a trim that fails says the start it failed at.
#[test]
fn initial_tank_contents_are_clamped_or_refused_and_a_failed_trim_names_its_start() {
    let out = tmp("tank-clamp").with_extension("csv");
    let (c, err) = run(&[
        "fly",
        "--aircraft",
        &toy(),
        "--mach",
        "0.5",
        "--init-prop",
        "propulsion/tank/contents-lbs=1e30",
        "--duration",
        "0",
        "--record",
        "propulsion/tank/contents-lbs",
        "--backend",
        "cpu",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(c, 0, "{err}");
    let csv = std::fs::read_to_string(&out).unwrap();
    assert_eq!(csv.lines().nth(1), Some("0,2000"), "the toy's tank holds 2,000 lbs at most: {csv}");
    let _ = std::fs::remove_file(&out);
    let (c, err) = run(&["trim", "--aircraft", &toy(), "--mach", "0.5", "--init-prop", "propulsion/tank/contents-lbs=-5"]);
    assert_eq!(c, 3, "{err}");
    assert!(err.contains("propulsion/tank[0]/contents-lbs") && err.contains("-5 lbs"), "{err}");
    let (c, err) = run(&["trim", "--aircraft", &toy(), "--mach", "0.05"]);
    assert_eq!(c, 5, "{err}");
    assert!(err.contains("the start: 8000 ft, Mach 0.05, weight"), "{err}");
}

/// Every file under `dir`, recursively.
fn files_under(dir: &std::path::Path) -> Vec<PathBuf> {
    let mut out = vec![];
    for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let p = e.path();
        if p.is_dir() {
            out.extend(files_under(&p));
        } else {
            out.push(p);
        }
    }
    out
}

/// A write that fails (here a file-size limit of 8 KiB, which fails writes as a full disk
/// does, without needing one) ends `ftma train` with the file named (exit 1), meta.json
/// "failed" rather than "running", no temporary files and no partial trajectory CSV.
#[test]
fn a_failed_write_leaves_meta_failed_and_no_partial_files() {
    if common::jsbsim_root_or_skip("a_failed_write_leaves_meta_failed_and_no_partial_files").is_none() {
        return;
    }
    let out = tmp("full-disk");
    let smoke = common::repo().join("configs/smoke.toml");
    let cmd = format!(
        "trap '' XFSZ; ulimit -f 8; exec '{FTMA}' train --config '{}' --out '{}' --backend cpu --quiet",
        smoke.display(),
        out.display()
    );
    let o = Command::new("bash").args(["-c", &cmd]).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("File too large") && err.contains(out.to_str().unwrap()), "{err}");
    let meta: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("meta.json")).unwrap()).unwrap();
    assert_eq!(meta["status"], "failed");
    for f in files_under(&out) {
        let name = f.file_name().unwrap().to_string_lossy().to_string();
        assert!(!name.contains(".tmp"), "temporary file left: {}", f.display());
        if f.parent().unwrap().ends_with("trajectories") {
            let text = std::fs::read_to_string(&f).unwrap();
            assert!(text.ends_with('\n') && text.lines().count() > 100, "partial trajectory {}", f.display());
        }
    }
    let _ = std::fs::remove_dir_all(&out);
}
