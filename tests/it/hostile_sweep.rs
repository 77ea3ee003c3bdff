//! Hostile conditions around sweeps and checkpoints: two runners on one sweep directory, an
//! existing `ftma fly --out` file, tampered or NaN saved state and checkpoints, a checkpoint
//! beside another agent's sidecar, plans too large to expand, member ids of an earlier
//! version, bad members.jsonl lines, a corrupt result.json and a member resumed over segments.

use crate::common;
use crate::common::member_files;

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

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

/// A sweep of 2 λ × 2 seeds (`repeats` seeds) over configs/smoke.toml with `trials` trials.
fn lambda_sweep(d: &Path, trials: usize, repeats: usize, lambdas: &str) -> PathBuf {
    let base = std::fs::read_to_string(smoke()).unwrap().replace("trials = 6", &format!("trials = {trials}"));
    std::fs::write(d.join("base.toml"), base).unwrap();
    let s = d.join("sweep.toml");
    std::fs::write(
        &s,
        format!("base = \"base.toml\"\nrepeats = {repeats}\nseed = 11\n[parameters]\n\"learning.lambda\" = {{ values = [{lambdas}] }}\n"),
    )
    .unwrap();
    s
}

fn sweep_cmd(spec: &Path, out: &Path, extra: &[&str]) -> Command {
    let mut c = Command::new(FTMA);
    c.args(["sweep", "run", spec.to_str().unwrap(), "--out", out.to_str().unwrap(), "--backend", "cpu", "--progress", "never"])
        .args(extra)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    c
}

#[test]
fn two_runners_on_one_sweep_directory_share_the_work() {
    if common::jsbsim_root_or_skip("two_runners_on_one_sweep_directory_share_the_work").is_none() {
        return;
    }
    let d = tmp("two-runners");
    let s = lambda_sweep(&d, 6, 2, "0.5, 0.9");
    let alone = d.join("alone");
    let (code, _, stderr) = text(&sweep_cmd(&s, &alone, &["--quiet"]).output().unwrap());
    assert_eq!(code, 0, "{stderr}");
    // Two runners at once on one directory (one batch per member, so they can split them).
    let both = d.join("both");
    let a = sweep_cmd(&s, &both, &["--json", "--max-batch", "1"]).spawn().unwrap();
    let b = sweep_cmd(&s, &both, &["--json", "--max-batch", "1"]).spawn().unwrap();
    let (a, b) = (a.wait_with_output().unwrap(), b.wait_with_output().unwrap());
    let mut completed = 0;
    let mut locked = 0;
    let mut said = false;
    let mut held = 0;
    for o in [&a, &b] {
        let (code, stdout, stderr) = text(o);
        assert_eq!(code, 0, "{stderr}");
        let report: serde_json::Value = serde_json::from_str(&stdout).unwrap_or_else(|e| panic!("{e}: {stdout}"));
        completed += report["completed"].as_u64().unwrap();
        locked += report["locked"].as_u64().unwrap_or(0) + report["skipped"].as_u64().unwrap();
        held += report["locked"].as_u64().unwrap_or(0);
        said |= stderr.contains("another runner holds");
    }
    assert_eq!(completed, 4, "each member trained once, by one runner: {:?} {:?}", a, b);
    assert_eq!(locked, 4, "the other runner skipped each member");
    assert!(said || held == 0, "a runner that skipped a locked member says so");
    assert_eq!(std::fs::read_to_string(both.join("results.csv")).unwrap(), std::fs::read_to_string(alone.join("results.csv")).unwrap());
    assert_eq!(member_files(&both, "metrics.csv"), member_files(&alone, "metrics.csv"), "no duplicated metrics rows");
    // A lock dies with its process: a runner SIGKILLed mid-run blocks no rerun.
    let killed = d.join("killed");
    let long = lambda_sweep(&d, 3000, 1, "0.5");
    let mut child = sweep_cmd(&long, &killed, &["--quiet"]).spawn().unwrap();
    let t0 = std::time::Instant::now();
    while !member_files(&killed, "metrics.csv").iter().any(|(_, m)| m.lines().count() > 2) {
        assert!(t0.elapsed().as_secs() < 120, "no trials appeared");
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap();
    let _ = child.wait();
    let (code, stdout, stderr) = text(&sweep_cmd(&long, &killed, &["--json", "--time-budget", "2s"]).output().unwrap());
    assert_eq!(code, 75, "{stderr}");
    let report: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(report["locked"], 0, "{report}");
    assert_eq!(report["batches"], 1, "the rerun trained the member: {report}");
    let _ = std::fs::remove_dir_all(&d);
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

/// Edits a safetensors file's metadata entry `key` with `edit` (the checksum left as it was).
fn edit_meta(path: &Path, key: &str, edit: impl Fn(&str) -> String) {
    let bytes = std::fs::read(path).unwrap();
    let n = u64::from_le_bytes(bytes[..8].try_into().unwrap()) as usize;
    let mut header: serde_json::Value = serde_json::from_slice(&bytes[8..8 + n]).unwrap();
    let old = header["__metadata__"][key].as_str().unwrap().to_string();
    header["__metadata__"][key] = edit(&old).into();
    let mut h = serde_json::to_vec(&header).unwrap();
    while !h.len().is_multiple_of(8) {
        h.push(b' ');
    }
    let mut out = (h.len() as u64).to_le_bytes().to_vec();
    out.extend_from_slice(&h);
    out.extend_from_slice(&bytes[8 + n..]);
    std::fs::write(path, out).unwrap();
}

/// Sets weight `index` of tensor `name` to NaN, written back with a matching checksum.
fn nan_weight(path: &Path, name: &str, index: usize) {
    use ftma::train::checkpoint::{read_safetensors, write_safetensors};
    let (mut t, m) = read_safetensors(path).unwrap();
    t.get_mut(name).unwrap().1[index] = f32::NAN;
    write_safetensors(path, &t, &m).unwrap();
}

/// A way to tamper with a state file.
type Tamper = Box<dyn Fn(&Path)>;

/// Flips one bit of the last tensor byte.
fn flip_last_byte(path: &Path) {
    let mut bytes = std::fs::read(path).unwrap();
    let last = bytes.len() - 1;
    bytes[last] ^= 0x10;
    std::fs::write(path, bytes).unwrap();
}

#[test]
fn tampered_or_nan_sweep_state_is_named_and_the_member_starts_afresh() {
    if common::jsbsim_root_or_skip("tampered_or_nan_sweep_state_is_named_and_the_member_starts_afresh").is_none() {
        return;
    }
    let d = tmp("state");
    let s = lambda_sweep(&d, 3000, 1, "0.5");
    let out = d.join("out");
    // Each run stops after a second with the member's state saved (exit 75).
    let stop = |what: &str| -> (serde_json::Value, String) {
        let (code, stdout, stderr) =
            text(&sweep_cmd(&s, &out, &["--json", "--time-budget", "2s", "--checkpoint-every", "0"]).output().unwrap());
        assert_eq!(code, 75, "{what}: {stderr}");
        (serde_json::from_str(&stdout).unwrap(), stderr)
    };
    let (first, _) = stop("first run");
    assert_eq!(first["resumed"], 0);
    let state = || -> PathBuf {
        let (id, _) = member_files(&out, "member.json").remove(0);
        out.join("members").join(id).join("state.safetensors")
    };
    assert!(state().is_file(), "state saved");
    // An untouched state resumes.
    let (again, stderr) = stop("untouched");
    assert_eq!(again["resumed"], 1, "{stderr}");
    let tampers: Vec<(&str, Tamper, &str)> = vec![
        ("a NaN weight", Box::new(|p| nan_weight(p, "w1", 2)), "non-finite"),
        ("a changed byte", Box::new(flip_last_byte), "checksum mismatch"),
        (
            "an edited trial count",
            Box::new(|p| edit_meta(p, "trials_done", |n| (n.parse::<u64>().unwrap() + 1).to_string())),
            "checksum mismatch",
        ),
        (
            "an edited generator",
            Box::new(|p| {
                edit_meta(p, "rng", |r| {
                    let mut v: serde_json::Value = serde_json::from_str(r).unwrap();
                    v["state"] = (v["state"].as_u64().unwrap() ^ 4).into();
                    v.to_string()
                })
            }),
            "checksum mismatch",
        ),
    ];
    for (what, tamper, why) in tampers {
        let p = state();
        let before = std::fs::read(&p).unwrap();
        tamper(&p);
        assert_ne!(std::fs::read(&p).unwrap(), before, "{what}: the file changed");
        let (report, stderr) = stop(what);
        assert_eq!(report["resumed"], 0, "{what}: not resumed from garbage: {stderr}");
        assert!(stderr.contains("state.safetensors") && stderr.contains(why) && stderr.contains("afresh"), "{what}: {stderr}");
        let (_, meta) = member_files(&out, "meta.json").remove(0);
        let meta: serde_json::Value = serde_json::from_str(&meta).unwrap();
        assert!(meta["resumed_from_trial"].is_null(), "{what}: {meta}");
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn eval_refuses_foreign_tampered_or_nan_checkpoints() {
    if common::jsbsim_root_or_skip("eval_refuses_foreign_tampered_or_nan_checkpoints").is_none() {
        return;
    }
    let d = tmp("eval");
    let run_dir = d.join("run");
    let (code, _, stderr) = run(&["train", "--config", &smoke(), "--out", run_dir.to_str().unwrap(), "--quiet", "--backend", "cpu"]);
    assert_eq!(code, 0, "{stderr}");
    let ck = run_dir.join("checkpoints");
    let eval = |p: &Path| run(&["eval", "--checkpoint", p.to_str().unwrap(), "--trials", "1", "--backend", "cpu", "--json"]);
    let (code, _, stderr) = eval(&ck.join("agent000.safetensors"));
    assert_eq!(code, 0, "a checkpoint and its own sidecar evaluate: {stderr}");
    let (_, meta) = ftma::train::checkpoint::read_safetensors(&ck.join("agent000.safetensors")).unwrap();
    for k in ["aircraft", "inputs", "hidden", "outputs", "tableau", "checksum"] {
        assert!(meta.contains_key(k), "identity key {k} in {meta:?}");
    }
    // A copy of agent 0's weights under `name`, beside `sidecar` (edited by `edit`).
    let case = |name: &str, sidecar: &str, edit: &dyn Fn(String) -> String| -> PathBuf {
        let p = d.join(format!("{name}.safetensors"));
        std::fs::copy(ck.join("agent000.safetensors"), &p).unwrap();
        std::fs::write(p.with_extension("json"), edit(std::fs::read_to_string(ck.join(sidecar)).unwrap())).unwrap();
        p
    };
    let same = |t: String| t;
    let swapped = case("swapped", "agent001.json", &same);
    let nan = case("nan", "agent000.json", &same);
    nan_weight(&nan, "w2", 0);
    let flipped = case("flipped", "agent000.json", &same);
    flip_last_byte(&flipped);
    let hidden = case("hidden", "agent000.json", &|t| {
        let mut v: serde_json::Value = serde_json::from_str(&t).unwrap();
        let h = v["config"]["network"]["hidden"].as_u64().unwrap();
        v["config"]["network"]["hidden"] = (h + 1).into();
        v.to_string()
    });
    let aircraft = case("aircraft", "agent000.json", &|t| {
        let mut v: serde_json::Value = serde_json::from_str(&t).unwrap();
        v["config"]["aircraft"]["name"] = "configs/aircraft/f106/f106.xml".into();
        v["aircraft"] = "configs/aircraft/f106/f106.xml".into();
        v.to_string()
    });
    for (p, why) in [(swapped, "agent"), (nan, "non-finite"), (flipped, "checksum mismatch"), (hidden, "hidden"), (aircraft, "aircraft")] {
        let (code, _, stderr) = eval(&p);
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        assert_eq!(code, 3, "{name}: refused (exit 3): {stderr}");
        assert!(stderr.contains(&name) && stderr.contains(why), "{name}: names the checkpoint and '{why}': {stderr}");
    }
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

fn json_file(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))).unwrap()
}

/// The one member directory of a finished one-member sweep in `out`.
fn only_member(out: &Path) -> PathBuf {
    let dirs: Vec<PathBuf> = std::fs::read_dir(out.join("members")).unwrap().map(|e| e.unwrap().path()).collect();
    assert_eq!(dirs.len(), 1, "{dirs:?}");
    dirs[0].clone()
}

/// Member ids are 64 bits (16 hex digits; 40-bit ids collided past about 10⁶ members), and a
/// sweep directory of an earlier version (10-digit ids) is adopted: nothing is retrained.
#[test]
fn member_ids_are_64_bits_and_earlier_directories_are_adopted() {
    if common::jsbsim_root_or_skip("member_ids_are_64_bits_and_earlier_directories_are_adopted").is_none() {
        return;
    }
    let d = tmp("legacy-ids");
    let s = lambda_sweep(&d, 6, 2, "0.5, 0.9");
    let out = d.join("out");
    let (code, _, stderr) = text(&sweep_cmd(&s, &out, &["--quiet"]).output().unwrap());
    assert_eq!(code, 0, "{stderr}");
    let results = std::fs::read_to_string(out.join("results.csv")).unwrap();
    // Turn it into an earlier version's directory: 10-digit ids in the plan and the names.
    let plan = std::fs::read_to_string(out.join("members.jsonl")).unwrap();
    let mut legacy_plan = plan.clone();
    for line in plan.lines() {
        let id = serde_json::from_str::<serde_json::Value>(line).unwrap()["id"].as_str().unwrap().to_string();
        assert_eq!(id.len(), 16, "{id}");
        std::fs::rename(out.join("members").join(&id), out.join("members").join(&id[..10])).unwrap();
        legacy_plan = legacy_plan.replace(&id, &id[..10]);
    }
    std::fs::write(out.join("members.jsonl"), legacy_plan).unwrap();
    let (code, stdout, stderr) = text(&sweep_cmd(&s, &out, &["--json"]).output().unwrap());
    assert_eq!(code, 0, "{stderr}");
    let report: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!((report["skipped"].as_u64(), report["completed"].as_u64()), (Some(4), Some(0)), "{report}");
    assert!(stderr.contains("adopted its directory of an earlier version"), "{stderr}");
    assert_eq!(std::fs::read_to_string(out.join("members.jsonl")).unwrap(), plan);
    assert_eq!(std::fs::read_to_string(out.join("results.csv")).unwrap(), results);
    let _ = std::fs::remove_dir_all(&d);
}

/// A members.jsonl line that is not a member is named with its own line number (every line
/// used to be "line 1"), and an id that could name a path is refused.
#[test]
fn a_bad_members_jsonl_line_is_named_by_its_number() {
    let d = tmp("plan-lines");
    let good = r#"{"position":0,"id":"00ff00ff00ff00ff","agent":1,"point":0,"repeat":0,"seed":1,"overrides":{}}"#;
    for (bad, expect) in [
        ("{\"id\": ", "line 3: EOF while parsing"),
        (
            r#"{"position":1,"id":"../../etc","agent":1,"point":0,"repeat":0,"seed":1,"overrides":{}}"#,
            "line 3: 'id' must be 1 to 16 hex digits",
        ),
        (r#"{"position":1,"id":"0a","agent":1,"repeat":0,"seed":1,"overrides":{}}"#, "line 3: 'point' must be a non-negative integer"),
    ] {
        std::fs::write(d.join("members.jsonl"), format!("{good}\n\n{bad}\n{good}\n")).unwrap();
        for cmd in ["status", "collect"] {
            let (code, _, stderr) = run(&["sweep", cmd, d.to_str().unwrap()]);
            assert_eq!(code, 3, "sweep {cmd}: {stderr}");
            assert!(stderr.contains("members.jsonl") && stderr.contains(expect), "sweep {cmd}: {stderr}");
        }
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// A complete member whose result.json is corrupt is named, its directory kept aside, and
/// trained again (it used to be retrained without a word); `sweep status` says "corrupt".
#[test]
fn a_corrupt_result_json_is_named_and_its_directory_kept() {
    if common::jsbsim_root_or_skip("a_corrupt_result_json_is_named_and_its_directory_kept").is_none() {
        return;
    }
    let d = tmp("corrupt-result");
    let s = lambda_sweep(&d, 6, 1, "0.5");
    let out = d.join("out");
    let (code, _, stderr) = text(&sweep_cmd(&s, &out, &["--quiet"]).output().unwrap());
    assert_eq!(code, 0, "{stderr}");
    let member = only_member(&out);
    let result = std::fs::read_to_string(member.join("result.json")).unwrap();
    std::fs::write(member.join("result.json"), &result[..result.len() / 2]).unwrap();
    let (code, stdout, _) = run(&["sweep", "status", out.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0);
    assert!(stdout.contains("\"corrupt\""), "{stdout}");
    let (code, stdout, stderr) = text(&sweep_cmd(&s, &out, &["--json"]).output().unwrap());
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("result.json cannot be read") && stderr.contains(".corrupt-1"), "{stderr}");
    let report: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(report["completed"], 1, "{report}");
    let aside = member.with_file_name(format!("{}.corrupt-1", member.file_name().unwrap().to_str().unwrap()));
    assert!(aside.join("metrics.csv").exists(), "the corrupt member's files are kept");
    assert_eq!(json_file(&member.join("result.json"))["status"], "complete");
    let _ = std::fs::remove_dir_all(&d);
}

/// A member trained over two segments (stopped by its time budget, then rerun) reports the
/// wall time of both, not only the last.
#[test]
fn a_resumed_member_reports_the_wall_time_of_every_segment() {
    if common::jsbsim_root_or_skip("a_resumed_member_reports_the_wall_time_of_every_segment").is_none() {
        return;
    }
    let d = tmp("resumed-wall");
    let s = lambda_sweep(&d, 2500, 1, "0.5");
    let out = d.join("out");
    let (code, _, stderr) = text(&sweep_cmd(&s, &out, &["--quiet", "--time-budget", "1s"]).output().unwrap());
    assert_eq!(code, 75, "{stderr}");
    let member = only_member(&out);
    let first = json_file(&member.join("meta.json"))["wall_s"].as_f64().unwrap();
    assert!(first >= 0.5, "first segment {first} s");
    let (code, stdout, stderr) = text(&sweep_cmd(&s, &out, &["--json"]).output().unwrap());
    assert_eq!(code, 0, "{stderr}");
    let second = serde_json::from_str::<serde_json::Value>(&stdout).unwrap()["wall_s"].as_f64().unwrap();
    let total = json_file(&member.join("summary.json"))["wall_s"].as_f64().unwrap();
    assert!(total >= first + 0.5 * second && total <= first + second + 0.5, "total {total} s, segments {first} s and {second} s");
    assert_eq!(json_file(&member.join("meta.json"))["wall_s"].as_f64().unwrap(), total);
    let _ = std::fs::remove_dir_all(&d);
}
