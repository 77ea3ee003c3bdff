//! The binary on its own: copied out of the build tree and run from a directory with no
//! repository, it trains the smoke preset on the embedded X-31A-class and F-106-class
//! aircraft exactly as from the repository; `ftma aircraft export` writes files JSBSim flies
//! like `ftma fly`; the embedded presets and aircraft are the files in `configs/`.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::Command;

const FTMA: &str = env!("CARGO_BIN_EXE_ftma");

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ftma-installed-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn train(bin: &Path, cwd: &Path, cache: &Path, config: &str, out: &Path, sets: &[&str]) -> String {
    let mut c = Command::new(bin);
    c.current_dir(cwd).env("FTMA_CACHE_DIR", cache).args(["train", "--config", config, "--out", out.to_str().unwrap()]);
    c.args(["--backend", "cpu", "--quiet"]);
    for s in sets {
        c.args(["--set", s]);
    }
    let o = c.output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(o.status.success(), "{config} {sets:?}: {err}");
    err
}

/// The installed binary (a copy outside the build tree), run where there is no `configs/`,
/// trains the smoke preset on both embedded aircraft with the metrics of a run in the
/// repository, byte for byte, and records the embedded aircraft it used.
#[test]
fn an_installed_binary_trains_the_embedded_aircraft_as_the_repository_does() {
    let d = tmp("train");
    let (bin_dir, work, cache) = (d.join("bin"), d.join("work"), d.join("cache"));
    for p in [&bin_dir, &work] {
        std::fs::create_dir_all(p).unwrap();
    }
    let bin = bin_dir.join("ftma");
    std::fs::copy(FTMA, &bin).unwrap();
    for (name, sets) in [("x31a", vec![]), ("f106", vec!["aircraft.name=f106"])] {
        let away = work.join(name);
        let err = train(&bin, &work, &cache, "smoke", &away, &sets);
        assert!(err.contains("using the embedded preset smoke"), "{err}");
        let repo_sets: Vec<String> = sets.iter().map(|_| "aircraft.name=configs/aircraft/f106/f106.xml".to_string()).collect();
        let repo_sets: Vec<&str> = repo_sets.iter().map(String::as_str).collect();
        let home = d.join(format!("repo-{name}"));
        train(Path::new(FTMA), &common::repo(), &cache, "configs/smoke.toml", &home, &repo_sets);
        let read = |dir: &Path| std::fs::read_to_string(dir.join("metrics.csv")).unwrap();
        assert_eq!(read(&away), read(&home), "{name}: metrics differ from the repository's run");
        let meta: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(away.join("meta.json")).unwrap()).unwrap();
        assert_eq!(meta["aircraft_source"]["embedded"], name, "{meta}");
        let config = std::fs::read_to_string(away.join("config.toml")).unwrap();
        assert!(config.starts_with(&format!("# aircraft: the embedded {name} (fnv1a64 ")), "{config}");
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// `ftma aircraft export x31a DIR` writes JSBSim files that JSBSim 1.3.3 flies as `ftma fly`
/// flies the embedded aircraft (30 s of the golden doublet and throttle step, the fly
/// tolerances of the JSBSim comparison).
#[test]
fn an_exported_aircraft_flies_in_jsbsim_as_in_ftma() {
    let Some(py) = common::python_or_skip("an_exported_aircraft_flies_in_jsbsim_as_in_ftma") else { return };
    let d = tmp("export");
    let o = Command::new(FTMA).args(["aircraft", "export", "x31a", d.to_str().unwrap()]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let main = d.join("x31a/x31a.xml");
    assert_eq!(
        std::fs::read_to_string(&main).unwrap(),
        std::fs::read_to_string(common::repo().join("configs/aircraft/x31a/x31a.xml")).unwrap()
    );
    let controls = common::golden("x31a-8000", "controls.csv");
    let record: Vec<&str> = common::FLY_TOL.iter().map(|(p, _)| *p).collect();
    let (jsb_csv, ours_csv) = (d.join("jsbsim.csv"), d.join("ftma.csv"));
    let common_args = ["--altitude-ft", "8000", "--mach", "0.6", "--duration", "30", "--every", "12"];
    let o = Command::new(&py)
        .arg(common::repo().join("scripts/jsbsim_oracle.py"))
        .args(["fly", "--aircraft", main.to_str().unwrap(), "--controls", controls.to_str().unwrap(), "--record", &record.join(",")])
        .args(common_args)
        .args(["--out", jsb_csv.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "JSBSim: {}", String::from_utf8_lossy(&o.stderr));
    let o = Command::new(FTMA)
        .args(["fly", "--aircraft", "x31a", "--controls", controls.to_str().unwrap(), "--record", &record.join(",")])
        .args(common_args)
        .args(["--backend", "cpu", "--out", ours_csv.to_str().unwrap()])
        .env("FTMA_CACHE_DIR", d.join("cache"))
        .output()
        .unwrap();
    assert!(o.status.success(), "ftma: {}", String::from_utf8_lossy(&o.stderr));
    let (hj, jsb) = common::read_csv(&jsb_csv);
    let (ho, ours) = common::read_csv(&ours_csv);
    assert_eq!(hj, ho);
    assert_eq!(jsb.len(), ours.len());
    for (k, (prop, tol)) in common::FLY_TOL.iter().enumerate() {
        let worst = jsb.iter().zip(&ours).map(|(a, b)| (a[k + 1] - b[k + 1]).abs()).fold(0.0, f64::max);
        eprintln!("exported x31a, JSBSim vs ftma over 30 s: max |Δ {prop}| = {worst:.3e} (tolerance {tol})");
        assert!(worst <= *tol, "{prop}: {worst} > {tol}");
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// The embedded presets are exactly the files in configs/ and configs/sweeps/, and the
/// embedded aircraft exactly the files under configs/aircraft/ (a new file must be listed).
#[test]
fn the_embedded_presets_and_aircraft_are_the_files_in_configs() {
    let configs = common::repo().join("configs");
    let mut on_disk: Vec<String> = vec![];
    for sub in ["", "sweeps"] {
        for e in std::fs::read_dir(configs.join(sub)).unwrap().flatten() {
            let p = e.path();
            if p.extension().is_some_and(|x| x == "toml") {
                on_disk.push(format!("configs/{}", p.strip_prefix(&configs).unwrap().to_str().unwrap()));
            }
        }
    }
    on_disk.sort();
    let mut embedded: Vec<String> = ftma::config::presets::PRESETS.iter().map(|p| p.path.to_string()).collect();
    embedded.sort();
    assert_eq!(embedded, on_disk);
    for p in ftma::config::presets::PRESETS {
        assert_eq!(p.text, std::fs::read_to_string(common::repo().join(p.path)).unwrap(), "{}", p.path);
    }
    let aircraft_dir = configs.join("aircraft");
    let mut files: Vec<String> = vec![];
    fn walk(dir: &Path, base: &Path, out: &mut Vec<String>) {
        for e in std::fs::read_dir(dir).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(&p, base, out);
            } else {
                out.push(p.strip_prefix(base).unwrap().to_str().unwrap().replace('\\', "/"));
            }
        }
    }
    walk(&aircraft_dir, &aircraft_dir, &mut files);
    files.sort();
    let mut listed: Vec<String> = ftma::fdm::jsbsim::embedded::AIRCRAFT
        .iter()
        .flat_map(|a| a.files.iter().map(move |(rel, _)| format!("{}/{rel}", a.name)))
        .collect();
    listed.sort();
    assert_eq!(listed, files);
}
