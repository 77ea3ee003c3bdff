//! Helpers shared by the integration tests: finding JSBSim (aircraft data and the Python
//! oracle), honouring FTMA_REQUIRE_JSBSIM, reading golden vectors.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// The six aircraft the flight-dynamics issue names.
pub const AIRCRAFT: &[&str] = &["f16", "A4", "F4N", "T38", "737", "global5000"];

/// Every JSBSim comparison case: (golden directory, aircraft name or path, altitude ft, Mach).
/// The project's own aircraft are compared at the task's start and goal conditions. A golden
/// controls file's bare `fcs/throttle-cmd-norm` is engine 0's throttle alone, as in JSBSim.
pub const CASES: &[(&str, &str, f32, f32)] = &[
    ("f16", "f16", 8000.0, 0.6),
    ("A4", "A4", 8000.0, 0.6),
    ("F4N", "F4N", 8000.0, 0.6),
    ("T38", "T38", 8000.0, 0.6),
    ("737", "737", 8000.0, 0.6),
    ("global5000", "global5000", 8000.0, 0.6),
    // Four turbines with an aerodynamic reference point that moves aft with Mach
    // (`aero_ref_pt_shift_x`) and a flap traverse with a repeated detent.
    ("Concorde", "Concorde", 8000.0, 0.6),
    // Engine 0's throttle (the bare name, as in JSBSim) to 0.95, engine 1's kept at trim.
    ("global5000-asym", "global5000", 8000.0, 0.6),
    // A piston engine and fixed-pitch propeller, level at its reset01.xml altitude and 90 kt.
    ("c172p-2000", "c172p", 2000.0, 0.141),
    // Two turboprops (PT6A-27) and constant-speed propellers at the survey's stated cruise;
    // engine 0's throttle steps alone.
    ("DHC6-10000", "DHC6", 10000.0, 0.25),
    ("x31a-8000", "configs/aircraft/x31a/x31a.xml", 8000.0, 0.6),
    ("x31a-10000", "configs/aircraft/x31a/x31a.xml", 10000.0, 0.65),
    ("f106-8000", "configs/aircraft/f106/f106.xml", 8000.0, 0.6),
    ("f106-10000", "configs/aircraft/f106/f106.xml", 10000.0, 0.65),
];

/// The command line's initial condition for `aircraft` (a name under the JSBSim root) level
/// at `altitude_ft` and `mach`, heading north at 0°/0°, no init props.
pub fn aircraft_ic(aircraft: &str, altitude_ft: f32, mach: f32) -> ftma::cli::AircraftIc {
    ftma::cli::AircraftIc::level(aircraft, altitude_ft, mach)
}

/// `--config configs/smoke.toml` with `--set` for each of `sets`.
pub fn smoke_args(sets: &[&str]) -> Vec<String> {
    let mut v = vec!["--config".to_string(), repo().join("configs/smoke.toml").display().to_string()];
    for s in sets {
        v.push("--set".into());
        v.push(s.to_string());
    }
    v
}

/// `ftma train` of the smoke config with `sets` on the CPU executor into `out`: its JSON
/// summary (panics with stderr when the run fails).
pub fn train_smoke_json(sets: &[&str], out: &Path) -> serde_json::Value {
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_ftma"))
        .arg("train")
        .args(smoke_args(sets))
        .args(["--backend", "cpu", "--json", "--quiet", "--out"])
        .arg(out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// Repository root.
pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Whether a missing JSBSim must fail the test rather than skip it.
pub fn require_jsbsim() -> bool {
    std::env::var("FTMA_REQUIRE_JSBSIM").is_ok_and(|v| v == "1")
}

/// The JSBSim root holding the aircraft files, or None (skip) — panics when required.
pub fn jsbsim_root_or_skip(test: &str) -> Option<PathBuf> {
    match ftma::fdm::jsbsim::root::jsbsim_root(None) {
        Some(r) if r.join("aircraft").is_dir() => Some(r),
        _ => {
            assert!(
                !require_jsbsim(),
                "{test}: FTMA_REQUIRE_JSBSIM=1 but no JSBSim root (set JSBSIM_ROOT or FTMA_PYTHON, or pip install jsbsim==1.3.3)"
            );
            eprintln!("{test}: skipped, no JSBSim aircraft data (set JSBSIM_ROOT or install jsbsim)");
            None
        }
    }
}

/// The Python that has `jsbsim` installed, or None (skip) — panics when required.
pub fn python_or_skip(test: &str) -> Option<String> {
    let py = std::env::var("FTMA_PYTHON").unwrap_or_else(|_| "python3".into());
    let ok = std::process::Command::new(&py).args(["-c", "import jsbsim"]).output().is_ok_and(|o| o.status.success());
    if ok {
        Some(py)
    } else {
        assert!(!require_jsbsim(), "{test}: FTMA_REQUIRE_JSBSIM=1 but `{py} -c 'import jsbsim'` fails");
        eprintln!("{test}: skipped, no Python jsbsim ({py})");
        None
    }
}

/// Reads a golden file of an aircraft.
pub fn golden(aircraft: &str, file: &str) -> PathBuf {
    repo().join("tests").join("golden").join(aircraft).join(file)
}

/// Reads a CSV into (header, rows).
pub fn read_csv(path: &Path) -> Csv {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(str::to_string).collect();
    let rows = lines.filter(|l| !l.is_empty()).map(|l| l.split(',').map(|c| c.parse::<f64>().unwrap()).collect()).collect();
    (header, rows)
}

/// Smallest difference between two angles in degrees.
pub fn angle_diff_deg(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    d.min(360.0 - d)
}

/// A CSV file read by [`read_csv`]: its header and rows.
pub type Csv = (Vec<String>, Vec<Vec<f64>>);

/// `ftma fly ARGS --out DIR/ftma.csv` and the oracle's `fly ARGS --out DIR/jsbsim.csv`
/// (scripts/jsbsim_oracle.py under `python`), each asserted to succeed: their (header, rows).
pub fn fly_both(python: &str, args: &[&str], dir: &Path) -> (Csv, Csv) {
    let oracle = repo().join("scripts/jsbsim_oracle.py");
    let run = |program: &[&str], out: PathBuf| {
        let o = std::process::Command::new(program[0])
            .args(&program[1..])
            .arg("fly")
            .args(args)
            .args(["--out", out.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(o.status.success(), "{program:?} fly {args:?}: {}", String::from_utf8_lossy(&o.stderr));
        read_csv(&out)
    };
    (run(&[env!("CARGO_BIN_EXE_ftma")], dir.join("ftma.csv")), run(&[python, oracle.to_str().unwrap()], dir.join("jsbsim.csv")))
}

/// Flight-dynamics tolerances of the issue (property, tolerance).
pub const FLY_TOL: &[(&str, f64)] =
    &[("position/h-sl-ft", 5.0), ("velocities/mach", 0.002), ("aero/alpha-deg", 0.1), ("attitude/theta-deg", 0.1)];

/// Copies the toy aircraft (tests/data/toy) into `dir` with `edit` applied to its main file;
/// returns the copy's toy.xml.
pub fn copy_toy(dir: &Path, edit: impl Fn(String) -> String) -> PathBuf {
    let src = repo().join("tests/data/toy");
    for sub in ["Engines", "Systems"] {
        std::fs::create_dir_all(dir.join(sub)).unwrap();
        for f in std::fs::read_dir(src.join(sub)).unwrap() {
            let f = f.unwrap();
            std::fs::copy(f.path(), dir.join(sub).join(f.file_name())).unwrap();
        }
    }
    let text = std::fs::read_to_string(src.join("toy.xml")).unwrap();
    let file = dir.join("toy.xml");
    std::fs::write(&file, edit(text)).unwrap();
    file
}

/// (member id, the contents of its `file`), sorted by id.
pub fn member_files(out: &Path, file: &str) -> Vec<(String, String)> {
    let Ok(dir) = std::fs::read_dir(out.join("members")) else { return vec![] };
    let mut v: Vec<(String, String)> = dir
        .filter_map(|e| e.ok())
        .map(|e| (e.file_name().to_string_lossy().to_string(), std::fs::read_to_string(e.path().join(file)).unwrap_or_default()))
        .collect();
    v.sort();
    v
}
