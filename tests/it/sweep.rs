//! Sweeps: plan expansion and stable ids, shard partitions (with faked scheduler variables),
//! bad specs rejected before anything runs, and runs killed (SIGKILL) or stopped (SIGTERM)
//! and rerun ending with the results of an uninterrupted run.

use crate::common;
use crate::common::member_files;

use ftma::sweep::plan::Plan;
use ftma::sweep::shard::{self, Shard};
use std::collections::{BTreeSet, HashMap};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const FTMA: &str = env!("CARGO_BIN_EXE_ftma");

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ftma-sweep-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn smoke() -> String {
    common::repo().join("configs/smoke.toml").display().to_string().replace('\\', "/")
}

/// Writes a spec (its `base` the smoke config) into `dir`.
fn spec(dir: &Path, name: &str, body: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, format!("base = \"{}\"\n{body}", smoke())).unwrap();
    p
}

const GRID: &str = r#"
method = "grid"
repeats = 2
seed = 7
[parameters]
"network.learning_rate" = { values = [3e-4, 1e-3] }
"learning.lambda" = { values = [0.4, 0.8] }
"#;

fn ids(p: &Plan) -> Vec<String> {
    p.members.iter().map(|m| m.id.clone()).collect()
}

#[test]
fn plan_expands_the_grid_with_stable_ids() {
    let d = tmp("plan");
    let a = Plan::load(&spec(&d, "a.toml", GRID)).unwrap();
    assert_eq!(a.members.len(), 8);
    assert_eq!(a.keys, vec!["learning.lambda".to_string(), "network.learning_rate".to_string()]);
    assert_eq!(ids(&a).iter().collect::<BTreeSet<_>>().len(), 8, "ids are unique");
    assert!(a.members.iter().all(|m| m.id.len() == 16 && m.id.chars().all(|c| c.is_ascii_hexdigit())));
    // Seeds are the sweep seed plus the repeat; every member's config carries its own values.
    for m in &a.members {
        assert_eq!(m.seed, 7 + m.repeat as u64);
        assert_eq!(m.cfg.seed, m.seed);
        assert_eq!(m.cfg.trials, 6, "the base (smoke) config is used");
        assert_eq!(toml::Value::Float(m.cfg.learning.lambda), m.overrides["learning.lambda"]);
        assert_eq!(toml::Value::Float(m.cfg.network.learning_rate), m.overrides["network.learning_rate"]);
    }
    // The id hashes the canonical overrides and seed: a fixed value for a fixed member.
    let first = &a.members[0];
    assert_eq!((first.seed, first.cfg.learning.lambda, first.cfg.network.learning_rate), (7, 0.4, 3e-4));
    assert_eq!(first.id, "3cdd34603f772f5d", "member ids must not change between builds");
    // The 10-digit id of versions before ids were widened is its first 10 digits.
    assert!(ftma::sweep::plan::same_member("3cdd34603f", &first.id));
    // Re-planning gives the same ids; so does the same spec written differently.
    let again = Plan::load(&spec(&d, "a.toml", GRID)).unwrap();
    assert_eq!(ids(&again), ids(&a));
    let reordered = spec(
        &d,
        "b.toml",
        "seed = 7\nrepeats = 2\n[parameters.learning]\nlambda = { values = [0.4, 0.8] }\n[parameters.network]\nlearning_rate = { values = [0.0003, 0.001] }\n",
    );
    assert_eq!(ids(&Plan::load(&reordered).unwrap()).iter().collect::<BTreeSet<_>>(), ids(&a).iter().collect::<BTreeSet<_>>());
    // Changing one value changes exactly the ids of the members that have it.
    let changed = Plan::load(&spec(&d, "c.toml", &GRID.replace("0.8]", "0.9]"))).unwrap();
    for (x, y) in a.members.iter().zip(&changed.members) {
        assert_eq!(x.id == y.id, x.cfg.learning.lambda == 0.4, "{} vs {}", x.id, y.id);
        // The agent index (random streams) follows the id, not the position.
        assert_eq!(x.index == y.index, x.id == y.id);
    }
    // A subset of the values keeps the ids and agent indices of the members it still has.
    let subset = Plan::load(&spec(&d, "d.toml", &GRID.replace("[3e-4, 1e-3]", "[1e-3]"))).unwrap();
    assert_eq!(subset.members.len(), 4);
    for m in &subset.members {
        let same = a.members.iter().find(|x| x.id == m.id).expect("a member of the full plan");
        assert_eq!((same.index, &same.overrides, same.seed), (m.index, &m.overrides, m.seed));
        assert_ne!(same.position, m.position);
    }
    // Another sweep seed: new seeds, new ids.
    let reseeded = Plan::load(&spec(&d, "e.toml", &GRID.replace("seed = 7", "seed = 8"))).unwrap();
    assert_eq!(reseeded.members.iter().filter(|m| ids(&a).contains(&m.id)).count(), 4, "seeds 8 are shared, seeds 7/9 are not");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn random_plans_are_reproducible_and_in_range() {
    let d = tmp("random");
    let body = r#"
method = "random"
samples = 12
repeats = 2
seed = 3
[parameters]
"network.learning_rate" = { distribution = "log_uniform", min = 1e-4, max = 1e-2 }
"learning.lambda" = { distribution = "uniform", min = 0.2, max = 0.9 }
"network.hidden" = { distribution = "uniform", min = 8, max = 24 }
"learning.method" = { values = ["peng", "watkins"] }
"#;
    let a = Plan::load(&spec(&d, "r.toml", body)).unwrap();
    assert_eq!(a.members.len(), 24);
    assert_eq!(ids(&a), ids(&Plan::load(&spec(&d, "r.toml", body)).unwrap()));
    for m in &a.members {
        assert!((1e-4..=1e-2).contains(&m.cfg.network.learning_rate));
        assert!((0.2..=0.9).contains(&m.cfg.learning.lambda));
        assert!((8..=24).contains(&m.cfg.network.hidden));
        assert!(matches!(m.overrides["network.hidden"], toml::Value::Integer(_)), "integer bounds draw integers");
    }
    let lrs: BTreeSet<String> = a.members.iter().map(|m| format!("{}", m.cfg.network.learning_rate)).collect();
    assert_eq!(lrs.len(), 12, "each sample draws its own learning rate");
    let logs: Vec<f64> = a.members.iter().map(|m| m.cfg.network.learning_rate.log10()).collect();
    assert!(logs.iter().any(|x| *x < -3.0) && logs.iter().any(|x| *x > -3.0), "log-uniform covers both decades");
    let _ = std::fs::remove_dir_all(&d);
}

/// A fake environment.
fn env(vars: &[(&str, &str)]) -> impl Fn(&str) -> Option<String> {
    let m: HashMap<String, String> = vars.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
    move |k: &str| m.get(k).cloned()
}

/// Checks that the shards of `n` tasks partition `members` plan positions.
fn assert_partition(shards: &[Shard], members: usize) {
    let mut seen = vec![0usize; members];
    for s in shards {
        for p in s.positions(members) {
            assert!(s.takes(p));
            seen[p] += 1;
        }
    }
    assert!(seen.iter().all(|&c| c == 1), "every member in exactly one shard: {seen:?}");
}

#[test]
fn shards_partition_the_plan_from_every_source() {
    for members in [1, 7, 8, 24] {
        for n in 1..=10 {
            let explicit: Vec<Shard> = (0..n).map(|i| shard::detect(Some(&format!("{i}/{n}")), None, &env(&[])).unwrap()).collect();
            assert_partition(&explicit, members);
            // SLURM, `--array=1-N` (MIN 1), `--array=0-(2N-2):2` (STEP 2) and `--array=5-..:3`.
            for (min, step) in [(0, 1), (1, 1), (0, 2), (5, 3)] {
                let slurm: Vec<Shard> = (0..n)
                    .map(|i| {
                        let id = (min + i * step).to_string();
                        let (min, step, count) = (min.to_string(), step.to_string(), n.to_string());
                        let e = env(&[
                            ("SLURM_ARRAY_TASK_ID", &id),
                            ("SLURM_ARRAY_TASK_MIN", &min),
                            ("SLURM_ARRAY_TASK_STEP", &step),
                            ("SLURM_ARRAY_TASK_COUNT", &count),
                        ]);
                        let s = shard::detect(None, None, &e).unwrap();
                        assert!(s.source.contains("SLURM_ARRAY_TASK_ID"), "{}", s.source);
                        s
                    })
                    .collect();
                assert_eq!(slurm.iter().map(|s| s.index).collect::<Vec<_>>(), (0..n).collect::<Vec<_>>());
                assert_partition(&slurm, members);
            }
            // Kubernetes Indexed Job: the index from the environment, the count from --shards.
            let k8s: Vec<Shard> = (0..n)
                .map(|i| {
                    let s = shard::detect(None, Some(n), &env(&[("JOB_COMPLETION_INDEX", &i.to_string())])).unwrap();
                    assert!(s.source.contains("JOB_COMPLETION_INDEX"));
                    s
                })
                .collect();
            assert_partition(&k8s, members);
        }
    }
    // SLURM's count from MAX when COUNT is absent; AWS Batch; SGE (1-based).
    let s = shard::detect(
        None,
        None,
        &env(&[
            ("SLURM_ARRAY_TASK_ID", "7"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_STEP", "3"),
            ("SLURM_ARRAY_TASK_MAX", "10"),
        ]),
    )
    .unwrap();
    assert_eq!((s.index, s.count), (2, 4));
    let s = shard::detect(None, None, &env(&[("AWS_BATCH_JOB_ARRAY_INDEX", "3"), ("AWS_BATCH_JOB_ARRAY_SIZE", "5")])).unwrap();
    assert_eq!((s.index, s.count), (3, 5));
    let s = shard::detect(
        None,
        None,
        &env(&[("SGE_TASK_ID", "1"), ("SGE_TASK_FIRST", "1"), ("SGE_TASK_LAST", "4"), ("SGE_TASK_STEPSIZE", "1")]),
    )
    .unwrap();
    assert_eq!((s.index, s.count), (0, 4));
    // --shard wins over the environment; no source means the whole plan.
    let s = shard::detect(Some("1/3"), None, &env(&[("SLURM_ARRAY_TASK_ID", "0"), ("SLURM_ARRAY_TASK_COUNT", "2")])).unwrap();
    assert_eq!((s.index, s.count, s.source.as_str()), (1, 3, "--shard 1/3"));
    assert_eq!(shard::detect(None, None, &env(&[])).unwrap(), Shard::all());
    // Errors: out of range, no count, a bad --shard, an id off the step.
    for (explicit, count, vars) in [
        (Some("3/3"), None, vec![]),
        (Some("x"), None, vec![]),
        (None, None, vec![("JOB_COMPLETION_INDEX", "2")]),
        (None, Some(2), vec![("JOB_COMPLETION_INDEX", "2")]),
        (
            None,
            None,
            vec![
                ("SLURM_ARRAY_TASK_ID", "4"),
                ("SLURM_ARRAY_TASK_MIN", "1"),
                ("SLURM_ARRAY_TASK_STEP", "2"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
            ],
        ),
        (None, Some(4), vec![]),
    ] {
        assert!(shard::detect(explicit, count, &env(&vars)).is_err(), "{explicit:?} {count:?} {vars:?}");
    }
}

/// The ids `ftma sweep plan --json` prints under an environment.
fn plan_ids(spec: &Path, vars: &[(&str, String)], args: &[&str]) -> Vec<String> {
    let mut c = Command::new(FTMA);
    c.args(["sweep", "plan", spec.to_str().unwrap(), "--json"]).args(args);
    for k in [
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_MIN",
        "SLURM_ARRAY_TASK_STEP",
        "SLURM_ARRAY_TASK_COUNT",
        "SLURM_ARRAY_TASK_MAX",
        "JOB_COMPLETION_INDEX",
        "FTMA_SHARDS",
        "AWS_BATCH_JOB_ARRAY_INDEX",
        "BATCH_TASK_INDEX",
        "SGE_TASK_ID",
    ] {
        c.env_remove(k);
    }
    for (k, v) in vars {
        c.env(k, v);
    }
    let o = c.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout)
        .lines()
        .filter(|l| !l.is_empty())
        .map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap()["id"].as_str().unwrap().to_string())
        .collect()
}

#[test]
fn the_binary_shards_by_scheduler_variables() {
    let d = tmp("cli-shards");
    let s = spec(&d, "grid.toml", GRID);
    let all = plan_ids(&s, &[], &[]);
    assert_eq!(all.len(), 8);
    // SLURM --array=1-3 and a Kubernetes Indexed Job of 3 completions.
    let mut union = vec![];
    for i in 0..3 {
        union.extend(plan_ids(
            &s,
            &[
                ("SLURM_ARRAY_TASK_ID", (1 + i).to_string()),
                ("SLURM_ARRAY_TASK_MIN", "1".into()),
                ("SLURM_ARRAY_TASK_STEP", "1".into()),
                ("SLURM_ARRAY_TASK_COUNT", "3".into()),
            ],
            &[],
        ));
    }
    union.sort();
    let mut want = all.clone();
    want.sort();
    assert_eq!(union, want);
    let mut union: Vec<String> =
        (0..3).flat_map(|i| plan_ids(&s, &[("JOB_COMPLETION_INDEX", i.to_string()), ("FTMA_SHARDS", "3".into())], &[])).collect();
    union.sort();
    assert_eq!(union, want);
    // An array larger than the plan: the extra shards are empty, not errors.
    assert!(plan_ids(&s, &[], &["--shard", "9/10"]).is_empty());
    let _ = std::fs::remove_dir_all(&d);
}

fn run(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(FTMA).args(args).output().unwrap();
    (o.status.code().unwrap_or(-1), String::from_utf8_lossy(&o.stdout).to_string(), String::from_utf8_lossy(&o.stderr).to_string())
}

#[test]
fn bad_specs_fail_before_anything_runs_and_name_the_key() {
    let d = tmp("bad");
    let cases: &[(&str, &str)] = &[
        ("[parameters]\n\"network.hiden\" = { values = [4, 8] }\n", "hiden"),
        ("[parameters]\n\"learning.lambda\" = { values = [] }\n", "learning.lambda"),
        ("[parameters]\n\"learning.lambda\" = { values = [0.5, 1.5] }\n", "learning.lambda"),
        (
            "method = \"random\"\n[parameters]\n\"learning.lambda\" = { distribution = \"uniform\", min = 0.9, max = 0.1 }\n",
            "learning.lambda",
        ),
        (
            "method = \"random\"\n[parameters]\n\"network.learning_rate\" = { distribution = \"log_uniform\", min = 0.0, max = 0.1 }\n",
            "network.learning_rate",
        ),
        (
            "method = \"random\"\n[parameters]\n\"network.learning_rate\" = { distribution = \"normal\", min = 0.1, max = 0.2 }\n",
            "network.learning_rate",
        ),
        ("[parameters]\n\"network.learning_rate\" = { distribution = \"uniform\", min = 0.001, max = 0.01 }\n", "network.learning_rate"),
        ("[parameters]\n\"learning.lambda\" = { value = [0.5] }\n", "learning.lambda"),
        ("repeat = 3\n", "repeat"),
        ("repeats = 0\n", "repeats"),
    ];
    for (i, (body, key)) in cases.iter().enumerate() {
        let s = spec(&d, &format!("bad{i}.toml"), body);
        let out = d.join(format!("out{i}"));
        let (code, _, stderr) = run(&["sweep", "run", s.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        assert_eq!(code, 3, "case {i} ({body}): exit 3 (config), got {code}: {stderr}");
        assert!(stderr.contains(key), "case {i}: the error names '{key}': {stderr}");
        assert!(!out.exists(), "case {i}: nothing was written before the error");
        let (code, _, _) = run(&["sweep", "plan", s.to_str().unwrap()]);
        assert_eq!(code, 3, "case {i}: plan fails the same way");
    }
    // Members on different backends: one process drives one executor.
    let s = spec(&d, "backends.toml", "[parameters]\n\"backend\" = { values = [\"cpu\", \"auto\"] }\n");
    let out = d.join("out-backends");
    let (code, _, stderr) = run(&["sweep", "run", s.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(code, 3, "{stderr}");
    assert!(stderr.contains("backend"), "{stderr}");
    assert!(!out.exists(), "nothing was written before the error");
    let (code, _, stderr) = run(&["sweep", "plan", d.join("missing.toml").to_str().unwrap()]);
    assert_eq!(code, 1, "{stderr}");
    let _ = std::fs::remove_dir_all(&d);
}

/// A sweep of 2 λ × 2 seeds over configs/smoke.toml lengthened to `trials` trials, written
/// into `d` (base.toml and sweep.toml); returns the spec's path.
fn lambda_sweep(d: &Path, trials: usize) -> PathBuf {
    let base = std::fs::read_to_string(smoke()).unwrap().replace("trials = 6", &format!("trials = {trials}"));
    std::fs::write(d.join("base.toml"), base).unwrap();
    let s = d.join("sweep.toml");
    std::fs::write(&s, "base = \"base.toml\"\nrepeats = 2\nseed = 11\n[parameters]\n\"learning.lambda\" = { values = [0.5, 0.9] }\n")
        .unwrap();
    s
}

/// How many members of the sweep in `out` have a saved in-progress state.
fn saved_states(out: &Path) -> usize {
    std::fs::read_dir(out.join("members"))
        .map(|r| r.filter_map(|e| e.ok()).filter(|e| e.path().join("state.safetensors").exists()).count())
        .unwrap_or(0)
}

/// Every member's directory that has a result.json.
fn complete(out: &Path) -> usize {
    std::fs::read_dir(out.join("members"))
        .map(|r| r.filter_map(|e| e.ok()).filter(|e| e.path().join("result.json").exists()).count())
        .unwrap_or(0)
}

fn results(out: &Path) -> String {
    std::fs::read_to_string(out.join("results.csv")).unwrap()
}

fn sweep_run(spec: &Path, out: &Path, extra: &[&str]) -> std::process::Child {
    Command::new(FTMA)
        .args(["sweep", "run", spec.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"])
        .args(extra)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

#[test]
fn a_sweep_killed_and_rerun_matches_an_uninterrupted_run() {
    if common::jsbsim_root_or_skip("a_sweep_killed_and_rerun_matches_an_uninterrupted_run").is_none() {
        return;
    }
    let d = tmp("kill");
    let s = spec(&d, "grid.toml", GRID);
    // Uninterrupted, all eight members in one batch.
    let a = d.join("a");
    let o = sweep_run(&s, &a, &[]).wait_with_output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(complete(&a), 8);
    let rows = results(&a);
    assert_eq!(rows.lines().count(), 9, "a header and eight members");
    assert!(rows.lines().next().unwrap().starts_with("id,point,repeat,seed,learning.lambda,network.learning_rate,"));
    // Two members per batch, state every 2 trials; SIGKILL once the first member is done.
    let b = d.join("b");
    // (with TensorBoard scalars, which must not change any result)
    let mut child = sweep_run(&s, &b, &["--max-batch", "2", "--checkpoint-every", "2", "--tensorboard"]);
    let t0 = Instant::now();
    while complete(&b) == 0 {
        assert!(t0.elapsed() < Duration::from_secs(120), "no member finished");
        if let Some(st) = child.try_wait().unwrap() {
            panic!("the sweep ended ({st}) before it could be killed");
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    child.kill().unwrap();
    let _ = child.wait();
    let done = complete(&b);
    assert!(done < 8, "killed mid-run ({done} of 8 complete)");
    // The rerun (other packing: everything left in one batch) finishes the rest.
    let o = sweep_run(&s, &b, &["--json", "--tensorboard"]).wait_with_output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let report: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(report["skipped"].as_u64().unwrap() as usize, done);
    // Every member's event files, read together, hold every training trial and the evaluation.
    let trials = ftma::sweep::plan::Plan::load(&s).unwrap().members[0].cfg.trials as i64;
    for e in std::fs::read_dir(b.join("members")).unwrap().filter_map(|e| e.ok()) {
        let mut steps = BTreeSet::new();
        let mut eval = false;
        for f in std::fs::read_dir(e.path()).unwrap().filter_map(|f| f.ok()) {
            if !f.file_name().to_string_lossy().starts_with("events.out.tfevents.") {
                continue;
            }
            for (step, values) in ftma::store::tensorboard::read_scalars(&f.path()).unwrap() {
                if values.iter().any(|(t, _)| t == "train/accuracy_median") {
                    steps.insert(step);
                }
                eval |= step == trials && values.iter().any(|(t, _)| t == "eval/return_mean");
            }
        }
        assert_eq!(steps, (0..trials).collect::<BTreeSet<_>>(), "{:?}", e.path());
        assert!(eval, "{:?}: evaluation scalars", e.path());
    }
    assert_eq!(complete(&b), 8);
    assert_eq!(results(&b), rows, "results.csv after kill + rerun equals the uninterrupted run's");
    assert_eq!(member_files(&b, "metrics.csv"), member_files(&a, "metrics.csv"), "per-member metrics too");
    // A third run has nothing to do; `sweep collect` rewrites the same table.
    let o = sweep_run(&s, &b, &["--json"]).wait_with_output().unwrap();
    let report: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!((report["skipped"].as_u64(), report["completed"].as_u64()), (Some(8), Some(0)));
    std::fs::remove_file(b.join("results.csv")).unwrap();
    let (code, _, stderr) = run(&["sweep", "collect", b.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(results(&b), rows);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn sigterm_saves_state_exits_75_and_the_rerun_continues() {
    if common::jsbsim_root_or_skip("sigterm_saves_state_exits_75_and_the_rerun_continues").is_none() {
        return;
    }
    let d = tmp("term");
    // Longer training (40 trials), so the signal lands mid-training.
    let s = lambda_sweep(&d, 40);
    let a = d.join("a");
    let o = sweep_run(&s, &a, &[]).wait_with_output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let b = d.join("b");
    let mut child = sweep_run(&s, &b, &["--max-batch", "2", "--checkpoint-every", "0"]);
    // Wait until a member has a few trials in its metrics, then ask it to stop.
    let t0 = Instant::now();
    loop {
        assert!(t0.elapsed() < Duration::from_secs(120), "no metrics appeared");
        assert!(child.try_wait().unwrap().is_none(), "the sweep ended before the signal");
        if member_files(&b, "metrics.jsonl").iter().any(|(_, m)| m.lines().count() >= 3) {
            break;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    let st = Command::new("kill").args(["-TERM", &child.id().to_string()]).status().unwrap();
    assert!(st.success());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(75), "interrupted: exit 75; {}", String::from_utf8_lossy(&o.stderr));
    let states = saved_states(&b);
    assert!(states >= 1, "the in-progress members' state was saved");
    let statuses = |dir: &Path| -> Vec<String> {
        member_files(dir, "meta.json")
            .iter()
            .filter(|(_, t)| !t.is_empty())
            .map(|(_, t)| serde_json::from_str::<serde_json::Value>(t).unwrap()["status"].to_string())
            .collect()
    };
    assert!(statuses(&b).iter().any(|s| s == "\"interrupted\""), "{:?}", statuses(&b));
    // `sweep status` reads the same from the directory.
    let standing = |dir: &Path| -> serde_json::Value {
        let (code, text, stderr) = run(&["sweep", "status", dir.to_str().unwrap(), "--json"]);
        assert_eq!(code, 0, "{stderr}");
        serde_json::from_str(&text).unwrap()
    };
    let st = standing(&b);
    assert_eq!(st["planned"], 4);
    let count = |st: &serde_json::Value, k: &str| st["counts"][k].as_u64().unwrap_or(0);
    assert!(count(&st, "interrupted") >= 1, "{st}");
    assert_eq!(count(&st, "interrupted") + count(&st, "complete") + count(&st, "pending"), 4, "{st}");
    let stopped = st["members"].as_array().unwrap().iter().find(|m| m["status"] == "interrupted").unwrap();
    assert_eq!(stopped["state_saved"], true);
    assert!(stopped["trials_done"].as_u64().unwrap() >= 3 && stopped["trials"] == 40, "{stopped}");
    let (_, text, _) = run(&["sweep", "status", b.to_str().unwrap()]);
    assert!(text.starts_with(&format!("{} of 4 planned member(s) complete", count(&st, "complete"))), "{text}");
    let o = sweep_run(&s, &b, &["--json"]).wait_with_output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let report: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(report["resumed"].as_u64().unwrap() >= 1, "{report}");
    assert_eq!(results(&b), results(&a), "stop + continue equals the uninterrupted run");
    assert_eq!(member_files(&b, "metrics.jsonl"), member_files(&a, "metrics.jsonl"));
    let left = saved_states(&b);
    assert_eq!(left, 0, "no state is left once complete");
    let done = statuses(&b);
    assert!(done.len() == 4 && done.iter().all(|s| s == "\"complete\""), "{done:?}");
    assert_eq!(count(&standing(&b), "complete"), 4);
    let resumed = member_files(&b, "meta.json")
        .iter()
        .filter(|(_, t)| serde_json::from_str::<serde_json::Value>(t).unwrap()["resumed_from_trial"].as_u64().is_some_and(|n| n > 0))
        .count();
    assert!(resumed >= 1, "a resumed member records the trial it continued from");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_time_budget_stops_like_sigterm_and_bad_budgets_are_usage_errors() {
    if common::jsbsim_root_or_skip("a_time_budget_stops_like_sigterm_and_bad_budgets_are_usage_errors").is_none() {
        return;
    }
    let d = tmp("budget");
    // Far more training than the budget allows (400 trials x 4 members).
    let s = lambda_sweep(&d, 400);
    let out = d.join("out");
    for bad in ["3600", "5x", "0s"] {
        let (code, _, stderr) = run(&["sweep", "run", s.to_str().unwrap(), "--out", out.to_str().unwrap(), "--time-budget", bad]);
        assert_eq!(code, 2, "{bad}: usage error; {stderr}");
        assert!(stderr.contains("--time-budget") && stderr.contains("forms:"), "the error names the flag and its forms: {stderr}");
        assert!(!out.exists(), "nothing was written before the error");
    }
    let t0 = Instant::now();
    let o = sweep_run(&s, &out, &["--time-budget", "1s", "--checkpoint-every", "0"]).wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(75), "{stderr}");
    assert!(stderr.contains("time budget"), "{stderr}");
    assert!(t0.elapsed() < Duration::from_secs(30), "stopped soon after the budget: {:?}", t0.elapsed());
    assert_eq!(complete(&out), 0, "the budget ended the run before any member finished");
    let saved = saved_states(&out);
    assert!(saved >= 1, "in-progress state saved");
    let _ = std::fs::remove_dir_all(&d);
}

/// Evolution-strategy members (the best presets' method) run one by one and end with what a
/// stand-alone `ftma train` of their config.toml (one agent) gives.
#[test]
fn evolution_strategy_members_match_stand_alone_runs() {
    let d = tmp("es");
    let best = common::repo().join("configs/best-x31a.toml");
    let s = d.join("es.toml");
    std::fs::write(
        &s,
        format!(
            "base = {:?}\nmethod = \"grid\"\nrepeats = 1\nseed = 5\n[parameters]\n\"trials\" = {{ values = [2] }}\n\"es.pairs\" = {{ values = [2] }}\n\"es.imitate_rounds\" = {{ values = [1] }}\n\"eval.perturbed\" = {{ values = [1] }}\n\"es.learning_rate\" = {{ values = [0.005, 0.05] }}\n",
            best.to_str().unwrap()
        ),
    )
    .unwrap();
    let out = d.join("out");
    let (code, _, stderr) = run(&["sweep", "run", s.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet", "--backend", "cpu"]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(complete(&out), 2);
    let mut returns = vec![];
    for (id, text) in member_files(&out, "result.json") {
        let result: serde_json::Value = serde_json::from_str(&text).unwrap();
        let cfg = out.join("members").join(&id).join("config.toml");
        let (code, stdout, stderr) = run(&["train", "--config", cfg.to_str().unwrap(), "--set", "agents=1", "--backend", "cpu", "--json"]);
        assert_eq!(code, 0, "{stderr}");
        let alone: serde_json::Value = serde_json::from_str(&stdout).unwrap();
        for k in ["eval_return_mean", "eval_final_abs_dh_ft_median", "eval_final_abs_dmach_median", "steps_last50_mean"] {
            assert_eq!(result["summary"][k], alone[k], "member {id}: {k}");
        }
        returns.push(alone["eval_return_mean"].as_f64().unwrap());
    }
    assert_ne!(returns[0], returns[1], "the two learning rates should train differently");
    let _ = std::fs::remove_dir_all(&d);
}

/// An evolution-strategy member stopped between generations saves its search; the rerun
/// continues it and ends exactly where an uninterrupted run ends.
#[test]
fn an_evolution_strategy_member_stopped_mid_search_continues_exactly() {
    let d = tmp("es-stop");
    let best = common::repo().join("configs/best-x31a.toml");
    let s = d.join("es.toml");
    std::fs::write(
        &s,
        format!(
            "base = {:?}\nrepeats = 1\nseed = 5\n[parameters]\n\"trials\" = {{ values = [14] }}\n\"es.pairs\" = {{ values = [2] }}\n\"es.imitate_rounds\" = {{ values = [1] }}\n\"eval.perturbed\" = {{ values = [1] }}\n",
            best.to_str().unwrap()
        ),
    )
    .unwrap();
    let a = d.join("a");
    let o = sweep_run(&s, &a, &["--backend", "cpu"]).wait_with_output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let b = d.join("b");
    let mut child = sweep_run(&s, &b, &["--backend", "cpu", "--checkpoint-every", "0"]);
    let t0 = Instant::now();
    loop {
        assert!(t0.elapsed() < Duration::from_secs(120), "no generations appeared");
        assert!(child.try_wait().unwrap().is_none(), "the search ended before the signal");
        if member_files(&b, "metrics.csv").iter().any(|(_, m)| m.lines().count() > 3) {
            break;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    assert!(Command::new("kill").args(["-TERM", &child.id().to_string()]).status().unwrap().success());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(75), "{}", String::from_utf8_lossy(&o.stderr));
    let done_before: Vec<usize> = member_files(&b, "metrics.csv").iter().map(|(_, m)| m.lines().count() - 1).collect();
    assert!(done_before[0] < 14, "stopped mid-search ({done_before:?} generations)");
    let o = sweep_run(&s, &b, &["--backend", "cpu", "--json"]).wait_with_output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let report: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(report["resumed"], 1, "{report}");
    assert_eq!(results(&b), results(&a), "stop + continue equals the uninterrupted search");
    assert_eq!(member_files(&b, "metrics.csv"), member_files(&a, "metrics.csv"));
    let (_, meta) = &member_files(&b, "meta.json")[0];
    let meta: serde_json::Value = serde_json::from_str(meta).unwrap();
    assert_eq!(meta["resumed_from_trial"].as_u64(), Some(done_before[0] as u64), "{meta}");
    let _ = std::fs::remove_dir_all(&d);
}
