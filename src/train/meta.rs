//! `meta.json`: the provenance of a run directory (a `ftma train --out` run or a sweep
//! member): tool version and git commit, the command line, host, scheduler job ids, the
//! executor and GPU adapter, the seed and size, and the timings. Written when the run starts
//! (`status = "running"`) and rewritten when it ends (`"complete"`, with its finish time and
//! wall seconds); a rerun that resumes a member rewrites it with `resumed_from_trial`.

use crate::backend::Backend;
use crate::error::Error;
use crate::log::clock::utc_now;
use crate::store::write_json;
use serde::Serialize;
use std::path::Path;

/// The file name in a run directory.
pub const META_FILE: &str = "meta.json";

/// Scheduler variables recorded when set: SLURM, Kubernetes Indexed Jobs, AWS Batch, Google
/// Batch, SGE, PBS, LSF.
const SCHEDULER_VARS: &[&str] = &[
    "SLURM_JOB_ID",
    "SLURM_ARRAY_JOB_ID",
    "SLURM_ARRAY_TASK_ID",
    "SLURM_ARRAY_TASK_COUNT",
    "SLURM_JOB_NODELIST",
    "SLURM_RESTART_COUNT",
    "JOB_COMPLETION_INDEX",
    "AWS_BATCH_JOB_ID",
    "AWS_BATCH_JOB_ARRAY_INDEX",
    "BATCH_JOB_UID",
    "BATCH_TASK_INDEX",
    "JOB_ID",
    "SGE_TASK_ID",
    "PBS_JOBID",
    "PBS_ARRAY_INDEX",
    "LSB_JOBID",
    "LSB_JOBINDEX",
    "CUDA_VISIBLE_DEVICES",
    "WGPU_ADAPTER_NAME",
];

/// The machine a run ran on.
#[derive(Debug, Clone, Serialize)]
pub struct Host {
    pub hostname: String,
    pub os: String,
    pub arch: String,
    /// Threads the process may use (`std::thread::available_parallelism`).
    pub cpus: usize,
    /// /proc/cpuinfo's first "model name" (empty where there is none).
    pub cpu_model: String,
}

/// The contents of `meta.json`.
#[derive(Debug, Clone, Serialize)]
pub struct RunMeta {
    pub tool: &'static str,
    pub version: &'static str,
    /// Commit the binary was built from ("unknown" when built outside a git checkout).
    pub git_sha: &'static str,
    /// "true" when tracked files differed from that commit at build time ("unknown" without git).
    pub git_dirty: &'static str,
    pub build_profile: &'static str,
    pub command: Vec<String>,
    pub host: Host,
    /// The scheduler variables set in the environment (name → value).
    pub scheduler: std::collections::BTreeMap<String, String>,
    /// "cpu" or "gpu".
    pub backend: &'static str,
    /// The GPU adapter (name, API, type, driver, PCI bus) on the GPU backend.
    pub adapter: Option<crate::backend::AdapterDesc>,
    pub seed: u64,
    pub agents: usize,
    pub trials: usize,
    pub aircraft: String,
    /// Where the aircraft came from: {"file": path}, {"embedded": name, "fnv1a64": hash} or
    /// {"jsbsim": name} (see [`aircraft_source`]).
    pub aircraft_source: serde_json::Value,
    /// The sweep member id, for a member's directory.
    pub member: Option<String>,
    /// The trial a resumed member continued from (None: started from scratch).
    pub resumed_from_trial: Option<usize>,
    pub status: &'static str,
    /// UTC, RFC 3339 (seconds).
    pub started_utc: String,
    pub finished_utc: Option<String>,
    /// Wall seconds from `started_utc` to the end (this process's part of the run).
    pub wall_s: Option<f64>,
}

/// What a run is: its config and, for a sweep member, its id and resume point.
pub struct RunInfo<'a> {
    pub cfg: &'a crate::config::TrainConfig,
    pub backend: &'a Backend,
    pub member: Option<&'a str>,
    pub resumed_from_trial: Option<usize>,
}

impl RunMeta {
    /// The metadata of a run starting now.
    pub fn start(info: &RunInfo) -> RunMeta {
        RunMeta {
            tool: "ftma",
            version: env!("CARGO_PKG_VERSION"),
            git_sha: env!("FTMA_GIT_SHA"),
            git_dirty: env!("FTMA_GIT_DIRTY"),
            build_profile: if cfg!(debug_assertions) { "debug" } else { "release" },
            command: std::env::args().collect(),
            host: host(),
            scheduler: SCHEDULER_VARS.iter().filter_map(|k| std::env::var(k).ok().map(|v| (k.to_string(), v))).collect(),
            backend: info.backend.name(),
            adapter: info.backend.adapter(),
            seed: info.cfg.seed,
            agents: info.cfg.agents,
            trials: info.cfg.trials,
            aircraft: info.cfg.aircraft.name.clone(),
            aircraft_source: aircraft_source(&info.cfg.aircraft.name),
            member: info.member.map(str::to_string),
            resumed_from_trial: info.resumed_from_trial,
            status: "running",
            started_utc: utc_now(),
            finished_utc: None,
            wall_s: None,
        }
    }

    /// Writes it into `dir` (atomically).
    pub fn write(&self, dir: &Path) -> Result<(), Error> {
        write_json(&dir.join(META_FILE), self)
    }
}

/// Marks `dir`'s meta.json as ended with `status` after `wall_s` seconds (a missing or
/// unreadable file is left alone: the metadata never fails a run that computed its results).
/// When the atomic write fails (a full disk has no room for a second copy), the file is
/// rewritten in place, into the room its old content frees, so it does not stay "running".
pub fn finish(dir: &Path, status: &str, wall_s: f64) -> Result<(), Error> {
    let path = dir.join(META_FILE);
    let Some(mut v) = std::fs::read_to_string(&path).ok().and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok()) else {
        return Ok(());
    };
    if let Some(o) = v.as_object_mut() {
        o.insert("status".into(), status.into());
        o.insert("finished_utc".into(), utc_now().into());
        o.insert("wall_s".into(), serde_json::json!(wall_s));
    }
    write_json(&path, &v).or_else(|e| {
        let text = serde_json::to_string_pretty(&v).unwrap_or_default();
        std::fs::write(&path, text).map_err(|_| e)
    })
}

/// Where the aircraft `name` resolves from, as [`crate::fdm::jsbsim::root::resolve_aircraft`]
/// resolves it: a file on disk, one of the embedded aircraft (with its content hash), or a
/// name under the JSBSim root.
pub fn aircraft_source(name: &str) -> serde_json::Value {
    use crate::fdm::jsbsim::root::{source_of, AircraftSource};
    match source_of(name) {
        AircraftSource::File(_) => serde_json::json!({ "file": name }),
        AircraftSource::Embedded(a) => serde_json::json!({ "embedded": a.name, "fnv1a64": a.content_hash() }),
        AircraftSource::Jsbsim => serde_json::json!({ "jsbsim": name }),
    }
}

/// A run's config.toml: a first comment saying where its aircraft came from (an embedded
/// aircraft by name and content hash), then the resolved configuration.
pub fn config_toml(cfg: &crate::config::TrainConfig) -> Result<String, Error> {
    let source = aircraft_source(&cfg.aircraft.name);
    let line = match (source["embedded"].as_str(), source["fnv1a64"].as_str()) {
        (Some(n), Some(h)) => format!("# aircraft: the embedded {n} (fnv1a64 {h}; `ftma aircraft export {n} DIR` writes its files)\n"),
        _ => String::new(),
    };
    Ok(line + &cfg.to_toml()?)
}

fn host() -> Host {
    Host {
        hostname: crate::host::hostname(),
        os: std::env::consts::OS.to_string(),
        arch: std::env::consts::ARCH.to_string(),
        cpus: crate::host::available_threads(),
        cpu_model: crate::host::cpu_model().unwrap_or_default(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn start_then_finish_records_status_and_timing() {
        let dir = std::env::temp_dir().join(format!("ftma-meta-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let cfg = crate::config::TrainConfig::default();
        let m = RunMeta::start(&RunInfo { cfg: &cfg, backend: &Backend::Cpu, member: Some("abc"), resumed_from_trial: Some(25) });
        m.write(&dir).unwrap();
        let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join(META_FILE)).unwrap()).unwrap();
        assert_eq!(v["status"], "running");
        assert_eq!(v["member"], "abc");
        assert_eq!(v["resumed_from_trial"], 25);
        assert_eq!(v["backend"], "cpu");
        assert!(v["adapter"].is_null());
        assert_eq!(v["seed"], cfg.seed);
        assert!(v["git_sha"].as_str().is_some_and(|s| s == "unknown" || s.len() == 40), "{}", v["git_sha"]);
        finish(&dir, "complete", 1.5).unwrap();
        let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join(META_FILE)).unwrap()).unwrap();
        assert_eq!(v["status"], "complete");
        assert_eq!(v["wall_s"], 1.5);
        assert!(v["finished_utc"].as_str().is_some_and(|s| s.ends_with('Z') && s.len() == 20));
        std::fs::remove_dir_all(&dir).ok();
    }
}
