//! Hostile conditions around sweeps and checkpoints: two runners on one sweep directory, an
//! existing `ftma fly --out` file, tampered or NaN saved state and checkpoints, a checkpoint
//! beside another agent's sidecar, and plans too large to expand.

use crate::common;

use std::path::PathBuf;
use std::process::{Command, Output};

const FTMA: &str = env!("CARGO_BIN_EXE_ftma");

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ftma-hostile-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn text(o: &Output) -> (i32, String, String) {
    (o.status.code().unwrap_or(-1), String::from_utf8_lossy(&o.stdout).to_string(), String::from_utf8_lossy(&o.stderr).to_string())
}

fn run(args: &[&str]) -> (i32, String, String) {
    text(&Command::new(FTMA).args(args).output().unwrap())
}

#[test]
fn fly_refuses_an_existing_out_file_unless_overwrite() {
    let toy = common::repo().join("tests/data/toy/toy.xml");
    let d = tmp("fly-out");
    let out = d.join("flight.csv");
    std::fs::write(&out, "mine\n").unwrap();
    let args = |extra: &[&str]| {
        let mut v = vec!["fly", "--aircraft", toy.to_str().unwrap(), "--mach", "0.5", "--duration", "1", "--backend", "cpu"];
        v.extend(["--out", out.to_str().unwrap()]);
        v.extend(extra.iter().copied());
        v.into_iter().map(str::to_string).collect::<Vec<_>>()
    };
    let a = args(&[]);
    let (code, _, stderr) = run(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("flight.csv") && stderr.contains("--overwrite"), "{stderr}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "mine\n", "the file is kept");
    let a = args(&["--overwrite"]);
    let (code, _, stderr) = run(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(code, 0, "{stderr}");
    assert!(std::fs::read_to_string(&out).unwrap().starts_with("t,"), "replaced with the flight");
    let _ = std::fs::remove_dir_all(&d);
}
