//! CPU/GPU parity on lavapipe: the fixed kernels (random perturbations of trimmed states
//! through one frame), one frame of each aircraft the CPU executor matches to JSBSim, and
//! `ftma fly --backend gpu` against `--backend cpu`. (Every IR op on seeded random inputs is
//! checked inside the crate, `backend/gpu/tests/ops.rs`.)

#![cfg(feature = "gpu")]

use crate::common;
use crate::gpu_support;

use ftma::backend::gpu::GpuBatch;
use ftma::backend::gpu::TaskSpec;
use ftma::cli::{AircraftIc, TrimChoice};
use ftma::fdm::cpu::{Batch, Mode};
use ftma::fdm::props::b;
use ftma::rng::{Pcg32, Span};
use rand::Rng;
use std::sync::Arc;

fn ic(aircraft: &str) -> AircraftIc {
    ic_at(aircraft, 8000.0, 0.6)
}

fn ic_at(aircraft: &str, altitude_ft: f32, mach: f32) -> AircraftIc {
    common::aircraft_ic(aircraft, altitude_ft, mach)
}

/// Relative difference with a floor.
fn rel(a: f32, b: f32, floor: f32) -> f32 {
    (a - b).abs() / b.abs().max(floor)
}

/// Trimmed aircraft in `n` lanes, lane i > 0 perturbed (seeded) in attitude rates, speed and
/// controls so the fixed kernels see varied inputs.
fn perturbed(ic: &AircraftIc, n: usize, seed: u64) -> Batch {
    let aircraft = &ic.aircraft;
    let (one, _) = ftma::commands::aircraft_start::start(ic, TrimChoice::Full).unwrap_or_else(|e| panic!("{aircraft}: {e}"));
    let state = one.lane_state(0);
    let mut batch = Batch::new(one.model.clone(), n);
    let mut rng = Pcg32::new(seed, 3);
    for i in 0..n {
        batch.set_lane_state(i, &state);
        if i == 0 {
            continue;
        }
        for (s, k) in [(b::PI, 0.05), (b::QI, 0.05), (b::RI, 0.05), (b::ELEVATOR_CMD, 0.2), (b::AILERON_CMD, 0.2), (b::RUDDER_CMD, 0.2)] {
            let v = batch.get(s, i) + rng.sample(Span(-k, k));
            batch.set(s, i, v);
        }
        let f = 1.0 + rng.sample(Span(-0.05, 0.05));
        for s in [b::VN, b::VE, b::VD] {
            let v = batch.get(s, i) * f;
            batch.set(s, i, v);
        }
        let h = batch.get(b::H_SL_FT, i) + rng.sample(Span(-2000.0, 2000.0));
        batch.set(b::H_SL_FT, i, h);
    }
    batch
}

/// One frame of 16 perturbed lanes on the GPU and the CPU: the largest relative errors of
/// the body accelerations (translational floor 1 ft/s², rotational `rot_floor` rad/s²), and
/// of the propulsion moments (floor 1 lbf·ft), or why not.
fn one_frame_errors(ctx: &Arc<ftma::backend::gpu::GpuContext>, ic: &AircraftIc, rot_floor: f32) -> Option<String> {
    let ac = &ic.aircraft;
    let n = 16;
    let mut cpu = perturbed(ic, n, 11);
    let t = std::time::Instant::now();
    let mut gpu = GpuBatch::new(ctx.clone(), cpu.model.clone(), n, TaskSpec::none()).unwrap_or_else(|e| panic!("{ac}: {e}"));
    gpu.upload(&cpu);
    gpu.run(1, Mode::RUN).unwrap();
    let x = gpu.read_state().unwrap();
    let compile_s = t.elapsed().as_secs_f64();
    cpu.run(1, Mode::RUN);
    let (mut tr, mut rot, mut prop, mut worst) = (0.0f32, 0.0f32, 0.0f32, (0.0f32, String::new()));
    for i in 0..n {
        let g = gpu.lane_of(&x, i);
        let c = cpu.lane_state(i);
        let acc = |v: &[f32], s: [u32; 3]| s.map(|k| v[k as usize]);
        let norm = |a: [f32; 3]| (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        let d3 = |a: [f32; 3], bb: [f32; 3]| norm([a[0] - bb[0], a[1] - bb[1], a[2] - bb[2]]);
        let (gt, ct) = (acc(&g, [b::UDOT, b::VDOT, b::WDOT]), acc(&c, [b::UDOT, b::VDOT, b::WDOT]));
        let (gr, cr) = (acc(&g, [b::PDOT, b::QDOT, b::RDOT]), acc(&c, [b::PDOT, b::QDOT, b::RDOT]));
        tr = tr.max(d3(gt, ct) / norm(ct).max(1.0));
        rot = rot.max(d3(gr, cr) / norm(cr).max(rot_floor));
        let (gp, cp) = (acc(&g, [b::L_PROP, b::M_PROP, b::N_PROP]), acc(&c, [b::L_PROP, b::M_PROP, b::N_PROP]));
        prop = prop.max(d3(gp, cp) / norm(cp).max(1.0));
        for s in 0..c.len() {
            if s as u32 == b::INSTANCE || !c[s].is_finite() {
                continue;
            }
            let r = rel(g[s], c[s], 1.0);
            if r > worst.0 {
                worst = (r, cpu.model.slots[s].name.clone());
            }
        }
    }
    eprintln!(
        "{ac}: one frame GPU vs CPU, {n} lanes: rel. error translational {tr:.2e}, rotational {rot:.2e}, propulsion moments {prop:.2e}; worst slot {} {:.2e} ({} ops, {compile_s:.1} s incl. compile)",
        worst.1, worst.0, gpu.generated.ops
    );
    (tr > 1e-3 || rot > 1e-3 || prop > 1e-5)
        .then(|| format!("{ac}: translational {tr:.2e}, rotational {rot:.2e}, propulsion moments {prop:.2e}"))
}

#[test]
fn one_frame_of_every_matched_aircraft() {
    let Some(ctx) = gpu_support::context_or_skip("one_frame_of_every_matched_aircraft") else { return };
    if common::jsbsim_root_or_skip("one_frame_of_every_matched_aircraft").is_none() {
        return;
    }
    let bad: Vec<String> = common::AIRCRAFT.iter().filter_map(|ac| one_frame_errors(&ctx, &ic(ac), 0.01)).collect();
    assert!(bad.is_empty(), "{bad:#?}");
}

/// The piston engine, turboprop and propeller kernels (fixed pitch: c172p; constant speed on
/// two piston engines: c310; two turboprops: DHC6; four supercharged engines: Boeing314), one
/// frame of perturbed lanes at a condition each can fly. The propulsion
/// moments agree within 1e-5; the rotational floor is 0.05 rad/s², not the jets' 0.01: the
/// aerodynamic pitching moment differs by f32 rounding (about 1e-6 of q̄Sc̄ on every
/// aircraft: 0.02 lbf·ft on the c172p, 2.7 on the global5000), which a light aircraft's
/// small inertia turns into 1.5e-5 rad/s², 1.5e-3 of the 0.01 floor.
#[test]
fn one_frame_of_propeller_aircraft() {
    let Some(ctx) = gpu_support::context_or_skip("one_frame_of_propeller_aircraft") else { return };
    if common::jsbsim_root_or_skip("one_frame_of_propeller_aircraft").is_none() {
        return;
    }
    let bad: Vec<String> =
        [ic_at("c172p", 2000.0, 0.141), ic_at("c310", 4000.0, 0.15), ic_at("DHC6", 10000.0, 0.25), ic_at("Boeing314", 4000.0, 0.15)]
            .iter()
            .filter_map(|ic| one_frame_errors(&ctx, ic, 0.05))
            .collect();
    assert!(bad.is_empty(), "{bad:#?}");
}

const FTMA: &str = env!("CARGO_BIN_EXE_ftma");

/// `ftma fly` of a golden case (its aircraft, condition and controls) on `backend`.
fn fly_cli(case: (&str, &str, f32, f32), extra: &[&str], backend: &str, out: &std::path::Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let (dir, aircraft, alt, mach) = case;
    let controls = common::golden(dir, "controls.csv");
    let (alt, mach) = (alt.to_string(), mach.to_string());
    let o = std::process::Command::new(FTMA)
        .args([
            "fly",
            "--aircraft",
            aircraft,
            "--altitude-ft",
            &alt,
            "--mach",
            &mach,
            "--duration",
            "30",
            "--controls",
            controls.to_str().unwrap(),
        ])
        .args(["--out", out.to_str().unwrap()])
        .args(extra)
        .args(["--backend", backend, "--adapter", &std::env::var("FTMA_TEST_ADAPTER").unwrap_or_else(|_| "llvmpipe".into())])
        .output()
        .unwrap();
    assert!(o.status.success(), "fly --backend {backend}: {}", String::from_utf8_lossy(&o.stderr));
    common::read_csv(out)
}

#[test]
fn fly_gpu_matches_fly_cpu_over_30_s() {
    if gpu_support::context_or_skip("fly_gpu_matches_fly_cpu_over_30_s").is_none()
        || common::jsbsim_root_or_skip("fly_gpu_matches_fly_cpu_over_30_s").is_none()
    {
        return;
    }
    let dir = std::env::temp_dir().join(format!("ftma-gpu-fly-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut bad = vec![];
    // The F-16 (turbine; also in a 50 ft/s crosswind) and the c172p (piston engine and
    // propeller), golden controls.
    let wind: &[&str] = &["--init-prop", "atmosphere/wind-east-fps=50"];
    for (label, case, extra) in [
        ("f16", ("f16", "f16", 8000.0, 0.6), &[][..]),
        ("f16 in wind", ("f16", "f16", 8000.0, 0.6), wind),
        ("c172p", ("c172p-2000", "c172p", 2000.0, 0.141), &[][..]),
    ] {
        let tag = label.replace(' ', "-");
        let (hc, cpu) = fly_cli(case, extra, "cpu", &dir.join(format!("{tag}-cpu.csv")));
        let (hg, gpu) = fly_cli(case, extra, "gpu", &dir.join(format!("{tag}-gpu.csv")));
        assert_eq!(hc, hg);
        assert_eq!(cpu.len(), gpu.len());
        for (prop, tol) in common::FLY_TOL {
            let k = hc.iter().position(|h| h == prop).unwrap_or_else(|| panic!("{prop} not recorded"));
            let d = cpu.iter().zip(&gpu).map(|(a, b)| (a[k] - b[k]).abs()).fold(0.0, f64::max);
            eprintln!("fly {label} 30 s, GPU vs CPU: max |Δ {prop}| = {d:.3e} (tolerance {tol})");
            if d > *tol {
                bad.push(format!("{label}: {prop}: {d}"));
            }
        }
    }
    assert!(bad.is_empty(), "{bad:?}");
}

/// Long runs are split into dispatches of at most one simulated second (lavapipe stops an
/// invocation after 65,535 loop iterations): every frame of a 20 s run is flown.
#[test]
fn long_runs_fly_every_frame() {
    let Some(ctx) = gpu_support::context_or_skip("long_runs_fly_every_frame") else { return };
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/toy/toy.xml");
    let model = Arc::new(ftma::fdm::jsbsim::load(p.to_str().unwrap(), None).unwrap());
    let mut gpu = GpuBatch::new(ctx, model, 8, TaskSpec::none()).unwrap();
    gpu.run(2400, Mode::RUN).unwrap();
    assert_eq!(gpu.get(b::FRAME, 7).unwrap(), 2400.0);
}

/// A GPU flight longer than one history chunk (`GPU_CHUNK_ROWS` rows) streams every row in
/// order: as many rows as the CPU's, the same times (each row's recorded simulation time is
/// its own), values within the fly tolerances.
#[test]
fn a_gpu_flight_longer_than_one_history_chunk_streams_every_row() {
    let Some(ctx) = gpu_support::context_or_skip("a_gpu_flight_longer_than_one_history_chunk_streams_every_row") else { return };
    let toy = common::repo().join("tests/data/toy/toy.xml");
    let frames = ftma::backend::fly::GPU_CHUNK_ROWS * 2 + 300;
    let args = ftma::cli::FlyArgs {
        ic: AircraftIc { aircraft: toy.to_str().unwrap().into(), mach: Some(0.5), ..ic("toy") },
        trim: TrimChoice::Full,
        duration: frames as f64 * ftma::fdm::cpu::DT as f64,
        controls: None,
        record: vec!["position/h-sl-ft".into(), "velocities/mach".into(), "simulation/sim-time-sec".into()],
        every: 2,
        out: std::path::PathBuf::new(),
        overwrite: false,
    };
    let cpu = ftma::commands::fly::simulate(&args, &ftma::backend::Backend::Cpu).unwrap();
    let gpu = ftma::commands::fly::simulate(&args, &ftma::backend::Backend::Gpu(ctx)).unwrap();
    assert_eq!(cpu.rows.len(), frames / 2 + 1);
    assert_eq!(gpu.rows.len(), cpu.rows.len());
    // The simulation time (f32) is each row's own time: rows in order, none repeated.
    let tol = [5.0, 0.002, 1e-3];
    for ((tc, c), (tg, g)) in cpu.rows.iter().zip(&gpu.rows) {
        assert_eq!(tc, tg);
        assert!((g[2] as f64 - tg).abs() < 1e-3 * tg.max(1.0), "GPU row at t = {tg} holds sim time {}", g[2]);
        for k in 0..3 {
            assert!((c[k] - g[k]).abs() as f64 <= tol[k], "t = {tc}: {} CPU {} GPU {}", args.record[k], c[k], g[k]);
        }
    }
}

/// A batch too big for the adapter's storage buffers is a size to change (exit 3, naming the
/// buffer, the sizes and the remedy), not a broken GPU (exit 7).
#[test]
fn a_batch_beyond_the_adapters_buffers_names_the_size_and_the_remedy() {
    let Some(ctx) = gpu_support::context_or_skip("a_batch_beyond_the_adapters_buffers_names_the_size_and_the_remedy") else { return };
    let p = common::repo().join("tests/data/toy/toy.xml");
    let model = Arc::new(ftma::fdm::jsbsim::load(p.to_str().unwrap(), None).unwrap());
    let max = ctx.limits.max_storage_buffer_binding_size as usize;
    let n = max / (4 * model.n_slots()) + 1;
    let e = GpuBatch::new(ctx, model, n, TaskSpec::none()).err().expect("a state buffer beyond the limit is refused");
    assert_eq!(e.exit_code(), 3, "{e}");
    let m = e.to_string();
    assert!(m.contains("the state buffer") && m.contains("MiB per storage buffer") && m.contains("fewer instances"), "{m}");
}
