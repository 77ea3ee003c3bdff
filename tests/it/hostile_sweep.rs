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

fn smoke() -> String {
    common::repo().join("configs/smoke.toml").display().to_string().replace('\\', "/")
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

#[test]
fn a_plan_over_the_member_cap_is_refused_before_it_is_expanded() {
    let d = tmp("cap");
    let spec = |name: &str, body: &str| {
        let p = d.join(name);
        std::fs::write(&p, format!("base = \"{}\"\n{body}", smoke())).unwrap();
        p
    };
    let grid = spec("grid.toml", "repeats = 100000000\n[parameters]\n\"learning.lambda\" = { values = [0.5, 0.9] }\n");
    let random = spec(
        "random.toml",
        "method = \"random\"\nsamples = 100000000\n[parameters]\n\"learning.lambda\" = { distribution = \"uniform\", min = 0.1, max = 0.9 }\n",
    );
    let t0 = std::time::Instant::now();
    for (p, count) in [(&grid, "200000000"), (&random, "100000000")] {
        let (code, _, stderr) = run(&["sweep", "plan", p.to_str().unwrap()]);
        assert_eq!(code, 3, "{stderr}");
        assert!(stderr.contains(count) && stderr.contains("100000") && stderr.contains("FTMA_MAX_MEMBERS"), "{stderr}");
        let out = d.join("out");
        let (code, _, stderr) = run(&["sweep", "run", p.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        assert_eq!(code, 3, "{stderr}");
        assert!(!out.exists(), "nothing written");
    }
    assert!(t0.elapsed().as_secs() < 30, "refused without expanding: {:?}", t0.elapsed());
    // The cap is FTMA_MAX_MEMBERS: 4 members pass under a cap of 4 and fail under 3.
    let small = spec("small.toml", "repeats = 2\n[parameters]\n\"learning.lambda\" = { values = [0.5, 0.9] }\n");
    for (cap, ok) in [("4", true), ("3", false)] {
        let o = Command::new(FTMA).args(["sweep", "plan", small.to_str().unwrap()]).env("FTMA_MAX_MEMBERS", cap).output().unwrap();
        let (code, _, stderr) = text(&o);
        assert_eq!(code == 0, ok, "cap {cap}: {stderr}");
        if !ok {
            assert_eq!(code, 3);
            assert!(stderr.contains("4 members") && stderr.contains("cap of 3"), "{stderr}");
        }
    }
    let _ = std::fs::remove_dir_all(&d);
}
