//! `ftma bench fdm`: frames per second of the FDM on the CPU executor (in total and per
//! core, optionally against JSBSim in the same run) or on a GPU.

use crate::backend::{self, Backend, BackendChoice};
use crate::cli::{BenchFdmArgs, DeviceArgs};
use crate::error::Error;
use crate::fdm::cpu::DT;
use crate::fdm::ic::{InitialCondition, Speed};
use crate::fdm::start::{start_state, Start};
use std::sync::Arc;

/// Result of one FDM benchmark.
#[derive(Debug, Clone, serde::Serialize)]
pub struct FdmBench {
    pub aircraft: String,
    pub instances: usize,
    pub threads: usize,
    pub frames: usize,
    pub wall_s: f64,
    pub frames_per_second: f64,
    pub frames_per_second_per_core: f64,
    pub cpu: String,
    /// JSBSim's frames per second (one core), measured in the same run, when asked.
    pub jsbsim_frames_per_second: Option<f64>,
    /// ftma's frames per second per core over JSBSim's.
    pub ratio_per_core: Option<f64>,
    /// "cpu" or "gpu", and the GPU adapter.
    pub backend: String,
    pub adapter: Option<crate::backend::AdapterDesc>,
    /// On a GPU: the kernel's generator (`codegen`) and its static figures.
    pub kernel: Option<serde_json::Value>,
}

/// Runs JSBSim's own benchmark (the oracle script) for the same aircraft and duration.
pub fn jsbsim_frames_per_second(aircraft: &str, seconds: f64) -> Result<f64, Error> {
    let python = std::env::var("FTMA_PYTHON").unwrap_or_else(|_| "python3".into());
    let script = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/jsbsim_oracle.py");
    let out = std::process::Command::new(&python)
        .arg(&script)
        .args(["bench", "--aircraft", aircraft, "--seconds", &seconds.max(10.0).to_string(), "--repeat", "3"])
        .output()
        .map_err(|e| Error::Usage(format!("cannot run {python} {}: {e}", script.display())))?;
    if !out.status.success() {
        return Err(Error::Usage(format!("JSBSim bench failed: {}", String::from_utf8_lossy(&out.stderr).trim())));
    }
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).map_err(|e| Error::Usage(format!("JSBSim bench output: {e}")))?;
    v["frames_per_second"].as_f64().ok_or_else(|| Error::Usage("JSBSim bench output lacks frames_per_second".into()))
}

/// The CPU model name (Linux), for labelling results.
pub fn cpu_name() -> String {
    crate::host::cpu_model().unwrap_or_else(|| "unknown".into())
}

/// Trims the aircraft at 8,000 ft / Mach 0.6 and flies `instances` copies for `seconds` on
/// `backend` (`threads` CPU workers; a GPU's shader compilation and warm-up excluded).
pub fn measure(
    backend: &Backend,
    aircraft: &str,
    root: Option<&std::path::Path>,
    instances: usize,
    seconds: f64,
    threads: usize,
) -> Result<FdmBench, Error> {
    let model = Arc::new(crate::fdm::jsbsim::load(aircraft, root)?);
    // A GPU holds the whole state in one storage buffer: say so before allocating it.
    if let Some(max) = backend.max_instances(&model).filter(|m| instances as u64 > *m) {
        let need = instances as u64 * model.n_slots() as u64 * 4;
        return Err(Error::Gpu(format!(
            "--instances {instances}: {} needs {} MiB of state ({} slots per instance), more than the adapter allows per storage buffer: at most {max} instances",
            model.name,
            need >> 20,
            model.n_slots(),
        )));
    }
    let state = start_state(&model, &Start::trimmed(InitialCondition::new(8000.0, Speed::Mach(0.6))))?;
    let frames = (seconds / DT as f64).round() as usize;
    let (wall_s, kernel) =
        crate::host::thread_pool(Some(threads))?.install(|| backend::fly::time_frames(backend, model, &state, instances, frames))?;
    let total = (frames * instances) as f64;
    let cpu = backend.is_cpu();
    Ok(FdmBench {
        aircraft: aircraft.to_string(),
        instances,
        threads: if cpu { threads } else { 0 },
        frames,
        wall_s,
        frames_per_second: total / wall_s,
        frames_per_second_per_core: if cpu { total / wall_s / threads as f64 } else { f64::NAN },
        cpu: cpu_name(),
        jsbsim_frames_per_second: None,
        ratio_per_core: None,
        backend: backend.name().into(),
        adapter: backend.adapter(),
        kernel,
    })
}

/// Runs `ftma bench fdm` on the backend `--backend` names (default cpu).
pub fn run(a: &BenchFdmArgs, device: &DeviceArgs) -> Result<String, Error> {
    if a.instances == 0 {
        return Err(Error::Usage("--instances must be at least 1".into()));
    }
    let backend = backend::from_flags(device.backend, BackendChoice::Cpu, device.adapter.name.as_deref(), !a.json)?;
    let threads = a.threads.unwrap_or_else(crate::host::available_threads);
    let mut r = measure(&backend, &a.aircraft, a.jsbsim_root.as_deref(), a.instances, a.seconds, threads)?;
    if a.jsbsim && backend.is_cpu() {
        let j = jsbsim_frames_per_second(&a.aircraft, a.seconds)?;
        r.jsbsim_frames_per_second = Some(j);
        r.ratio_per_core = Some(r.frames_per_second_per_core / j);
    }
    if a.json {
        return super::json_line(&r);
    }
    if let Some(ad) = &r.adapter {
        let k = r.kernel.clone().unwrap_or_default();
        let f = |key: &str| k[key].as_f64().unwrap_or(f64::NAN);
        return Ok(format!(
            "aircraft {}  instances {}  gpu {} ({}, {}, driver {} {})\nftma frames/s {:.0}  ({} frames each, {:.3} s)\ncodegen {}: state loads + stores per frame {:.1} (slots generator {:.0}), {} private variables",
            r.aircraft,
            r.instances,
            ad.name,
            ad.backend,
            ad.device_type,
            ad.driver,
            ad.driver_info,
            r.frames_per_second,
            r.frames,
            r.wall_s,
            k["codegen"].as_str().unwrap_or("?"),
            f("state_loads_per_frame") + f("state_stores_per_frame"),
            f("slots_state_loads_per_frame") + f("slots_state_stores_per_frame"),
            f("private_variables")
        ));
    }
    let mut text = format!(
        "aircraft {}  instances {}  threads {}  cpu {}\nftma frames/s {:.0}  per core {:.0}  ({} frames each, {:.3} s)",
        r.aircraft, r.instances, r.threads, r.cpu, r.frames_per_second, r.frames_per_second_per_core, r.frames, r.wall_s
    );
    if let (Some(j), Some(q)) = (r.jsbsim_frames_per_second, r.ratio_per_core) {
        text.push_str(&format!("\nJSBSim frames/s {j:.0} (one core)  ftma/JSBSim per core {q:.1}x"));
    }
    Ok(text)
}
