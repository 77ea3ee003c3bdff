//! `ftma bench fdm`: frames per second of the FDM on the CPU executor (in total and per
//! core, optionally against JSBSim in the same run) or on a GPU.

use crate::backend::frame_bench::FrameRun;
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
    /// The trimmed start: altitude (ft) and Mach number.
    pub altitude_ft: f32,
    pub mach: f32,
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
    /// Whether every lane flew its own stick and throttle offsets (`--perturb`).
    pub perturbed: bool,
    /// Frames per second of each timed repeat (`frames_per_second` is the best), and the
    /// frames per instance each flew.
    pub repeat_frames_per_second: Vec<f64>,
    pub repeat_frames: Vec<usize>,
    /// The read-back checks (`--verify`).
    pub verify: Option<crate::backend::frame_check::Verified>,
}

/// How `ftma bench fdm` measures (flags of the same names).
#[derive(Debug, Clone, Default)]
pub struct FdmOptions {
    /// The trimmed start's altitude (ft) and Mach number.
    pub altitude_ft: f32,
    pub mach: f32,
    pub perturb: bool,
    pub repeats: usize,
    pub min_wall_s: f64,
    pub verify: bool,
}

/// Runs JSBSim's own benchmark (the oracle script) for the same aircraft, start and duration.
pub fn jsbsim_frames_per_second(aircraft: &str, seconds: f64, altitude_ft: f32, mach: f32) -> Result<f64, Error> {
    let python = std::env::var("FTMA_PYTHON").unwrap_or_else(|_| "python3".into());
    let script = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/jsbsim_oracle.py");
    let out = std::process::Command::new(&python)
        .arg(&script)
        .args(["bench", "--aircraft", aircraft, "--seconds", &seconds.max(10.0).to_string(), "--repeat", "3"])
        .args(["--altitude-ft", &altitude_ft.to_string(), "--mach", &mach.to_string()])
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

/// Trims the aircraft at the options' altitude and Mach number and flies `instances` copies for `seconds` on
/// `backend` (`threads` CPU workers; a GPU's shader compilation and warm-up excluded).
pub fn measure(
    backend: &Backend,
    aircraft: &str,
    root: Option<&std::path::Path>,
    instances: usize,
    seconds: f64,
    threads: usize,
    o: &FdmOptions,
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
    let state = start_state(&model, &Start::trimmed(InitialCondition::new(o.altitude_ft, Speed::Mach(o.mach))))?;
    let frames = ((seconds / DT as f64).round() as usize).max(1);
    let mut batch = crate::fdm::start::replicate(model.clone(), &state, instances);
    if o.perturb {
        crate::backend::frame_check::perturb(&mut batch);
    }
    let samples: Vec<(usize, Vec<f32>)> = if o.verify {
        crate::backend::frame_check::sample_lanes(instances).into_iter().map(|i| (i, batch.lane_state(i))).collect()
    } else {
        Vec::new()
    };
    let frame0 = batch.get(crate::fdm::props::b::FRAME, 0);
    let run = FrameRun {
        frames,
        repeats: o.repeats.max(1),
        min_wall_s: o.min_wall_s,
        read_back: if o.verify { crate::backend::frame_check::READ_BACK.to_vec() } else { Vec::new() },
    };
    let t = crate::host::thread_pool(Some(threads))?.install(|| backend::frame_bench::time_frames(backend, batch, &run))?;
    let rates: Vec<f64> = t.repeats.iter().map(|(w, f)| (*f * instances) as f64 / w).collect();
    let best = t.repeats.iter().zip(&rates).max_by(|a, b| a.1.total_cmp(b.1)).map(|(r, _)| *r).unwrap_or((f64::NAN, 0));
    let verify = o.verify.then(|| crate::backend::frame_check::verify(&model, frame0, &samples, t.frames_flown, &t.read));
    let cpu = backend.is_cpu();
    let fps = (best.1 * instances) as f64 / best.0;
    Ok(FdmBench {
        aircraft: aircraft.to_string(),
        altitude_ft: o.altitude_ft,
        mach: o.mach,
        instances,
        threads: if cpu { threads } else { 0 },
        frames: best.1,
        wall_s: best.0,
        frames_per_second: fps,
        frames_per_second_per_core: if cpu { fps / threads as f64 } else { f64::NAN },
        cpu: cpu_name(),
        jsbsim_frames_per_second: None,
        ratio_per_core: None,
        backend: backend.name().into(),
        adapter: backend.adapter(),
        kernel: t.kernel,
        perturbed: o.perturb,
        repeat_frames_per_second: rates,
        repeat_frames: t.repeats.iter().map(|r| r.1).collect(),
        verify,
    })
}

/// Runs `ftma bench fdm` on the backend `--backend` names (default cpu). A failed
/// `--verify` prints the report, then fails as the GPU backend does (exit 7).
pub fn run(a: &BenchFdmArgs, device: &DeviceArgs) -> Result<String, Error> {
    let (text, failed) = report(a, device)?;
    match failed {
        None => Ok(text),
        Some(why) => {
            use std::io::Write;
            let _ = writeln!(std::io::stdout(), "{text}");
            Err(Error::Gpu(format!("bench fdm --verify failed: {why}")))
        }
    }
}

fn verify_line(v: &crate::backend::frame_check::Verified) -> String {
    let dev: Vec<String> = v.max_abs_deviation.iter().map(|(k, d)| format!("{k} {d:.2e} (≤ {})", v.tolerance[k])).collect();
    format!(
        "verify {}: frame counters {}/{} exact, {} lanes non-finite, {} diverged; lanes {:?} against the CPU: {}",
        if v.pass { "PASS" } else { "FAIL" },
        v.frame_counter_ok,
        v.lanes,
        v.non_finite,
        v.diverged,
        v.sample_lanes,
        dev.join(", ")
    )
}

/// The report, and why `--verify` failed (None: it passed or was not asked for).
fn report(a: &BenchFdmArgs, device: &DeviceArgs) -> Result<(String, Option<String>), Error> {
    if a.instances == 0 {
        return Err(Error::Usage("--instances must be at least 1".into()));
    }
    let backend = backend::from_flags(device.backend, BackendChoice::Cpu, device.adapter.name.as_deref(), !a.json)?;
    let threads = a.threads.unwrap_or_else(crate::host::available_threads);
    if a.repeat == 0 {
        return Err(Error::Usage("--repeat must be at least 1".into()));
    }
    if !(a.min_wall >= 0.0 && a.min_wall.is_finite()) {
        return Err(Error::Usage(format!("--min-wall {}: give a number of seconds, at least 0", a.min_wall)));
    }
    let o = FdmOptions {
        altitude_ft: a.altitude_ft,
        mach: a.mach,
        perturb: a.perturb,
        repeats: a.repeat,
        min_wall_s: a.min_wall,
        verify: a.verify,
    };
    let mut r = measure(&backend, &a.aircraft, a.jsbsim_root.as_deref(), a.instances, a.seconds, threads, &o)?;
    if a.jsbsim && backend.is_cpu() {
        let j = jsbsim_frames_per_second(&a.aircraft, a.seconds, a.altitude_ft, a.mach)?;
        r.jsbsim_frames_per_second = Some(j);
        r.ratio_per_core = Some(r.frames_per_second_per_core / j);
    }
    let failed = r.verify.as_ref().filter(|v| !v.pass).map(verify_line);
    if a.json {
        return Ok((super::json_line(&r)?, failed));
    }
    let verified = r.verify.as_ref().map(|v| format!("\n{}", verify_line(v))).unwrap_or_default();
    if let Some(ad) = &r.adapter {
        let k = r.kernel.clone().unwrap_or_default();
        let f = |key: &str| k[key].as_f64().unwrap_or(f64::NAN);
        return Ok((
            format!(
            "aircraft {}  instances {}  gpu {} ({}, {}, driver {} {})\nftma frames/s {:.0}  ({} frames each, {:.3} s)\ncodegen {}: state-buffer loads + stores per frame per instance {:.1} (registers {:.1}, slots {:.0}; static)",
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
            f("kernel_state_accesses_per_frame"),
            f("state_loads_per_frame") + f("state_stores_per_frame"),
            f("slots_state_loads_per_frame") + f("slots_state_stores_per_frame")
        ) + &verified,
            failed,
        ));
    }
    let mut text = format!(
        "aircraft {}  instances {}  threads {}  cpu {}\nftma frames/s {:.0}  per core {:.0}  ({} frames each, {:.3} s)",
        r.aircraft, r.instances, r.threads, r.cpu, r.frames_per_second, r.frames_per_second_per_core, r.frames, r.wall_s
    );
    if let (Some(j), Some(q)) = (r.jsbsim_frames_per_second, r.ratio_per_core) {
        text.push_str(&format!("\nJSBSim frames/s {j:.0} (one core)  ftma/JSBSim per core {q:.1}x"));
    }
    text.push_str(&verified);
    Ok((text, failed))
}
