//! `ftma bench fdm`: frames per second of the batched CPU executor, in total and per core.

use crate::cli::BenchFdmArgs;
use crate::error::Error;
use crate::fdm::cpu::{Batch, Mode, DT};
use crate::fdm::ic::{self, InitialCondition, Speed};
use crate::fdm::trim::{self, TrimMode};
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
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| s.lines().find(|l| l.starts_with("model name")).map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string()))
        .unwrap_or_else(|| "unknown".into())
}

/// Trims the aircraft at 8,000 ft / Mach 0.6 and flies `instances` copies for `seconds`.
pub fn measure(aircraft: &str, root: Option<&std::path::Path>, instances: usize, seconds: f64, threads: usize) -> Result<FdmBench, Error> {
    let model = Arc::new(crate::fdm::jsbsim::load(aircraft, root)?);
    let ic = InitialCondition::new(8000.0, Speed::Mach(0.6));
    let mut one = Batch::new(model.clone(), 1);
    ic::initialize(&mut one, &ic);
    ic::set_running(&mut one);
    trim::trim(&mut one, 0, &ic, TrimMode::Full)?;
    one.init_histories();
    let state = one.lane_state(0);
    let mut batch = Batch::new(model, instances);
    for i in 0..instances {
        batch.set_lane_state(i, &state);
    }
    let frames = (seconds / DT as f64).round() as usize;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().map_err(|e| Error::Usage(e.to_string()))?;
    let started = std::time::Instant::now();
    pool.install(|| batch.run(frames, Mode::RUN));
    let wall_s = started.elapsed().as_secs_f64();
    let total = (frames * instances) as f64;
    Ok(FdmBench {
        aircraft: aircraft.to_string(),
        instances,
        threads,
        frames,
        wall_s,
        frames_per_second: total / wall_s,
        frames_per_second_per_core: total / wall_s / threads as f64,
        cpu: cpu_name(),
        jsbsim_frames_per_second: None,
        ratio_per_core: None,
        backend: "cpu".into(),
        adapter: None,
    })
}

/// As [`measure`], on a GPU: the trimmed state copied to `instances` lanes, frames run in
/// dispatches of one simulated second (shader compilation and a warm-up second excluded).
#[cfg(feature = "gpu")]
pub fn measure_gpu(
    ctx: std::sync::Arc<crate::backend::gpu::GpuContext>,
    aircraft: &str,
    root: Option<&std::path::Path>,
    instances: usize,
    seconds: f64,
) -> Result<FdmBench, Error> {
    use crate::backend::gpu::{codegen::TaskSpec, GpuBatch};
    let model = Arc::new(crate::fdm::jsbsim::load(aircraft, root)?);
    // The whole state is one storage buffer: say so before allocating it here and there.
    let need = instances as u64 * model.n_slots() as u64 * 4;
    let max = ctx.limits.max_storage_buffer_binding_size;
    if need > max {
        return Err(Error::Gpu(format!(
            "--instances {instances}: {} needs {} MiB of state ({} slots per instance), more than the adapter's {} MiB per storage buffer: at most {} instances",
            model.name,
            need >> 20,
            model.n_slots(),
            max >> 20,
            max / (model.n_slots() as u64 * 4)
        )));
    }
    let ic = InitialCondition::new(8000.0, Speed::Mach(0.6));
    let mut one = Batch::new(model.clone(), 1);
    ic::initialize(&mut one, &ic);
    ic::set_running(&mut one);
    trim::trim(&mut one, 0, &ic, TrimMode::Full)?;
    one.init_histories();
    let state = one.lane_state(0);
    let mut cpu = Batch::new(model.clone(), instances);
    for i in 0..instances {
        cpu.set_lane_state(i, &state);
    }
    let mut gpu = GpuBatch::new(ctx.clone(), model, instances, TaskSpec::none())?;
    gpu.upload(&cpu);
    gpu.run(120, Mode::RUN)?;
    gpu.wait()?;
    let frames = (seconds / DT as f64).round() as usize;
    let started = std::time::Instant::now();
    let mut done = 0;
    while done < frames {
        let k = (frames - done).min(120);
        gpu.run(k, Mode::RUN)?;
        done += k;
    }
    gpu.wait()?;
    let wall_s = started.elapsed().as_secs_f64();
    let total = (frames * instances) as f64;
    Ok(FdmBench {
        aircraft: aircraft.to_string(),
        instances,
        threads: 0,
        frames,
        wall_s,
        frames_per_second: total / wall_s,
        frames_per_second_per_core: f64::NAN,
        cpu: cpu_name(),
        jsbsim_frames_per_second: None,
        ratio_per_core: None,
        backend: "gpu".into(),
        adapter: Some(ctx.desc.clone()),
    })
}

/// Runs `ftma bench fdm` on the backend `--backend` names (default cpu).
pub fn run_fdm_with(a: &BenchFdmArgs, device: &crate::cli::DeviceArgs) -> Result<String, Error> {
    let backend = crate::backend::from_flags(device.backend.as_deref(), "cpu", device.adapter.name.as_deref(), !a.json)?;
    match backend {
        crate::backend::Backend::Cpu => run_fdm(a),
        #[cfg(feature = "gpu")]
        crate::backend::Backend::Gpu(ctx) => {
            if a.instances == 0 {
                return Err(Error::Usage("--instances must be at least 1".into()));
            }
            let r = measure_gpu(ctx, &a.aircraft, a.jsbsim_root.as_deref(), a.instances, a.seconds)?;
            if a.json {
                return serde_json::to_string(&r).map_err(|e| Error::Usage(e.to_string()));
            }
            let ad = r.adapter.clone().unwrap_or_default();
            Ok(format!(
                "aircraft {}  instances {}  gpu {} ({}, {}, driver {} {})\nftma frames/s {:.0}  ({} frames each, {:.3} s)",
                r.aircraft,
                r.instances,
                ad.name,
                ad.backend,
                ad.device_type,
                ad.driver,
                ad.driver_info,
                r.frames_per_second,
                r.frames,
                r.wall_s
            ))
        }
    }
}

/// Runs `ftma bench fdm`.
pub fn run_fdm(a: &BenchFdmArgs) -> Result<String, Error> {
    if a.instances == 0 {
        return Err(Error::Usage("--instances must be at least 1".into()));
    }
    let threads = a.threads.unwrap_or_else(|| std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1));
    let mut r = measure(&a.aircraft, a.jsbsim_root.as_deref(), a.instances, a.seconds, threads)?;
    if a.jsbsim {
        let j = jsbsim_frames_per_second(&a.aircraft, a.seconds)?;
        r.jsbsim_frames_per_second = Some(j);
        r.ratio_per_core = Some(r.frames_per_second_per_core / j);
    }
    if a.json {
        return serde_json::to_string(&r).map_err(|e| Error::Usage(e.to_string()));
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
