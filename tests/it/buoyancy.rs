//! Buoyant forces (FGBuoyantForces, FGGasCell, FGBallonet) against JSBSim and between the
//! executors: the weather balloon (a hydrogen cell 2 % full, heat functions, a parachute)
//! released at 10 ft from its reset10.xml position (40° N, 112° W) climbs as JSBSim's does,
//! gas state and all; the airships Submarine_Scout (hydrogen, two ballonets with blowers)
//! and ZLT-NT (helium, two ballonets) fly 30 s untrimmed from 1,000 ft as JSBSim's do; the
//! GPU flights agree with the CPU's, also with valves open and blowers running.

use crate::common;

const FTMA: &str = env!("CARGO_BIN_EXE_ftma");

const RECORD: [&str; 8] = [
    "position/h-sl-ft",
    "buoyant_forces/gas-cell/temp-R",
    "buoyant_forces/gas-cell/pressure-psf",
    "buoyant_forces/gas-cell/volume-ft3",
    "buoyant_forces/gas-cell/buoyancy-lbs",
    "forces/fbz-buoyancy-lbs",
    "velocities/h-dot-fps",
    "inertia/cg-z-in",
];

/// (property, tolerance): 60 s of climb (about 1,270 ft), ftma's f32 state against JSBSim's
/// f64. Measured: |Δh| 0.052 ft, |ΔT| 4.5e-3 °R (at 16 s; 3.3e-4 at 60 s: the f32 temperature state), |ΔP| 3.9e-3 psf (the altitude's), |ΔV|
/// 3.1e-4 ft³, |Δlift| 1.1e-5 lbs, |Δḣ| 1e-3 ft/s.
const TOL: [(&str, f64); 7] = [
    ("position/h-sl-ft", 0.5),
    ("buoyant_forces/gas-cell/temp-R", 0.01),
    ("buoyant_forces/gas-cell/pressure-psf", 0.03),
    ("buoyant_forces/gas-cell/volume-ft3", 5e-3),
    ("buoyant_forces/gas-cell/buoyancy-lbs", 1e-3),
    ("forces/fbz-buoyancy-lbs", 1e-3),
    ("velocities/h-dot-fps", 0.01),
];

const BALLOON: [&str; 7] =
    ["--aircraft", "weather-balloon", "--altitude-ft=10", "--vt-fps=0.5", "--lat-deg=40", "--lon-deg=-112", "--trim=none"];

fn fly(cmd: &mut std::process::Command, ic: &[&str], seconds: &str, record: &[&str], out: &std::path::Path) {
    let o = cmd.args(ic).args(["--duration", seconds, "--record", &record.join(","), "--out"]).arg(out).output().unwrap();
    assert!(o.status.success(), "{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
}

#[test]
fn weather_balloon_matches_jsbsim() {
    let Some(py) = common::python_or_skip("weather_balloon_matches_jsbsim") else { return };
    if common::jsbsim_root_or_skip("weather_balloon_matches_jsbsim").is_none() {
        return;
    }
    let dir = std::env::temp_dir().join(format!("ftma-buoyancy-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (fr, jr) = compare(&py, &dir, "weather-balloon", &BALLOON, "60", &RECORD, &TOL);
    let climbed = fr.last().unwrap()[1] - fr[0][1];
    assert!(climbed > 1000.0, "the balloon climbs: {climbed} ft");
    assert_eq!(fr.len(), jr.len());
    let _ = std::fs::remove_dir_all(&dir);
}

/// Flies `ic` in ftma and in JSBSim, recording `record`, and checks each tolerance; returns
/// both records' rows.
fn compare(
    py: &str,
    dir: &std::path::Path,
    name: &str,
    ic: &[&str],
    seconds: &str,
    record: &[&str],
    tol: &[(&str, f64)],
) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let (fo, jo) = (dir.join(format!("{name}-ftma.csv")), dir.join(format!("{name}-jsbsim.csv")));
    fly(std::process::Command::new(FTMA).arg("fly"), ic, seconds, record, &fo);
    fly(std::process::Command::new(py).arg(common::repo().join("scripts/jsbsim_oracle.py")).arg("fly"), ic, seconds, record, &jo);
    let ((fh, fr), (jh, jr)) = (common::read_csv(&fo), common::read_csv(&jo));
    assert_eq!(fr.len(), jr.len());
    for &(k, tol) in tol {
        let (fi, ji) = (fh.iter().position(|h| h == k).unwrap(), jh.iter().position(|h| h == k).unwrap());
        let worst = fr.iter().zip(&jr).map(|(f, j)| (f[fi] - j[ji]).abs()).fold(0.0, f64::max);
        eprintln!("{name} {seconds} s, ftma vs JSBSim: max |Δ {k}| = {worst:.3e} (tolerance {tol:e})");
        assert!(worst <= tol, "{name} {k}: {worst} > {tol}");
    }
    (fr, jr)
}

const AIRSHIP_RECORD: [&str; 8] = [
    "position/h-sl-ft",
    "attitude/theta-deg",
    "velocities/vc-kts",
    "buoyant_forces/gas-cell/temp-R",
    "buoyant_forces/gas-cell/volume-ft3",
    "buoyant_forces/gas-cell/ballonet/volume-ft3",
    "buoyant_forces/gas-cell/ballonet/temp-R",
    "position/vrp-gc-latitude_deg",
];

/// (property, tolerance) over 30 s. Measured (Submarine_Scout / ZLT-NT): |Δh| 0.079 / 0.051 ft,
/// |Δθ| 0.018 / 0.021°, |ΔVc| 0.012 / 0.037 kt, |ΔT_gas| 3.0e-3 / 3.9e-3 °R, |ΔV_gas| 0.59 /
/// 2.0 ft³ of 66,000 / 294,000, ballonet |ΔV| 7.8e-3 / 0.32 ft³ and |ΔT| 2.5e-3 / 5.8e-3 °R,
/// |ΔVRP latitude| 1.2e-5 / 4.4e-5° (f32 degrees).
const AIRSHIP_TOL: [(&str, f64); 8] = [
    ("position/h-sl-ft", 0.5),
    ("attitude/theta-deg", 0.1),
    ("velocities/vc-kts", 0.1),
    ("buoyant_forces/gas-cell/temp-R", 0.02),
    ("buoyant_forces/gas-cell/volume-ft3", 10.0),
    ("buoyant_forces/gas-cell/ballonet/volume-ft3", 2.0),
    ("buoyant_forces/gas-cell/ballonet/temp-R", 0.03),
    ("position/vrp-gc-latitude_deg", 1e-4),
];

#[test]
fn airships_match_jsbsim() {
    let Some(py) = common::python_or_skip("airships_match_jsbsim") else { return };
    if common::jsbsim_root_or_skip("airships_match_jsbsim").is_none() {
        return;
    }
    let dir = std::env::temp_dir().join(format!("ftma-airships-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (name, vc) in [("Submarine_Scout", "--vc-kts=35"), ("ZLT-NT", "--vc-kts=50")] {
        let ic = ["--aircraft", name, "--altitude-ft=1000", vc, "--lat-deg=47", "--lon-deg=9", "--trim=none"];
        compare(&py, &dir, name, &ic, "30", &AIRSHIP_RECORD, &AIRSHIP_TOL);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// 16 balloons, the manual valve opened by steps of 2e-5 (none on lane 0) so the
/// valving runs: after 2 s the GPU's f32 gas state, lift, CG and climb agree with the CPU's
/// within 1e-4 relative (ẇ within 1e-4 g).
#[cfg(feature = "gpu")]
#[test]
fn gas_cell_gpu_matches_cpu() {
    use ftma::backend::gpu::{GpuBatch, TaskSpec};
    use ftma::cli::TrimChoice;
    use ftma::fdm::cpu::{Batch, Mode};
    use ftma::fdm::props::b;
    let Some(ctx) = crate::gpu_support::context_or_skip("gas_cell_gpu_matches_cpu") else { return };
    if common::jsbsim_root_or_skip("gas_cell_gpu_matches_cpu").is_none() {
        return;
    }
    let mut ic = common::aircraft_ic("weather-balloon", 10.0, 0.0);
    ic.mach = None;
    ic.vt_fps = Some(0.5);
    ic.lat_deg = 40.0;
    ic.lon_deg = -112.0;
    let (one, _) = ftma::commands::aircraft_start::start(&ic, TrimChoice::None).unwrap();
    let m = one.model.clone();
    let cell = &m.buoyancy.cells[0];
    let n = 16;
    let mut cpu = Batch::new(m.clone(), n);
    let state = one.lane_state(0);
    for i in 0..n {
        cpu.set_lane_state(i, &state);
        cpu.set(cell.slots.valve_open, i, 2e-5 * i as f32);
    }
    let mut gpu = GpuBatch::new(ctx, m.clone(), n, TaskSpec::none()).unwrap();
    gpu.upload(&cpu);
    gpu.run(240, Mode::RUN).unwrap();
    let x = gpu.read_state().unwrap();
    cpu.run(240, Mode::RUN);
    let s = &cell.slots;
    let slots = [s.temp, s.pressure, s.volume, s.contents, cell.buoyancy, b::FBZ_BUOY, b::WEIGHT, b::CG_Z, b::H_SL_FT, b::WDOT];
    let mut worst = (0.0f32, String::new());
    for i in 0..n {
        let (g, c) = (gpu.lane_of(&x, i), cpu.lane_state(i));
        for &sl in &slots {
            let (gv, cv) = (g[sl as usize], c[sl as usize]);
            // ẇ is the small difference of lift and weight: compared against gravity.
            let scale = if sl == b::WDOT { 32.174 } else { cv.abs().max(1.0) };
            let r = (gv - cv).abs() / scale;
            if r > worst.0 {
                worst = (r, format!("lane {i} {}: GPU {gv}, CPU {cv}", m.slots[sl as usize].name));
            }
        }
    }
    let (c0, c15) = (cpu.get(s.contents, 0), cpu.get(s.contents, n - 1));
    eprintln!(
        "weather-balloon 2 s, GPU vs CPU: worst relative difference {:.2e} ({}); contents {c0} mol shut, {c15} mol valved",
        worst.0, worst.1
    );
    assert!(c15 < 0.995 * c0, "the valve lets gas out: {c15} of {c0} mol");
    assert!(worst.0 < 1e-4, "{}", worst.1);
}

/// 16 Submarine Scouts at 1,000 ft and 35 kt, ballonet 0 holding 1 to 7 times its air (the
/// fuller ones relieve through their valves, the ballonets' blowers and crab-pot valves run
/// from the systems) and climbing at 0 to 30 ft/s: after 2 s the GPU's f32 cell and ballonet
/// states, lift, CG and pitch acceleration agree with the CPU's within 1e-4 relative.
#[cfg(feature = "gpu")]
#[test]
fn ballonets_gpu_match_cpu() {
    use ftma::backend::gpu::{GpuBatch, TaskSpec};
    use ftma::cli::TrimChoice;
    use ftma::fdm::cpu::{Batch, Mode};
    use ftma::fdm::props::b;
    let Some(ctx) = crate::gpu_support::context_or_skip("ballonets_gpu_match_cpu") else { return };
    if common::jsbsim_root_or_skip("ballonets_gpu_match_cpu").is_none() {
        return;
    }
    let mut ic = common::aircraft_ic("Submarine_Scout", 1000.0, 0.0);
    ic.mach = None;
    ic.vc_kts = Some(35.0);
    let (one, _) = ftma::commands::aircraft_start::start(&ic, TrimChoice::None).unwrap();
    let m = one.model.clone();
    let cell = &m.buoyancy.cells[0];
    let b0 = &cell.ballonets[0];
    let n = 16;
    let mut cpu = Batch::new(m.clone(), n);
    let state = one.lane_state(0);
    let air = state[b0.slots.contents as usize];
    for i in 0..n {
        cpu.set_lane_state(i, &state);
        cpu.set(b0.slots.contents, i, air * (1.0 + 0.4 * i as f32));
        cpu.set(b::VD, i, -2.0 * i as f32);
    }
    let mut gpu = GpuBatch::new(ctx, m.clone(), n, TaskSpec::none()).unwrap();
    gpu.upload(&cpu);
    gpu.run(240, Mode::RUN).unwrap();
    let x = gpu.read_state().unwrap();
    cpu.run(240, Mode::RUN);
    let mut slots = vec![cell.slots.temp, cell.slots.pressure, cell.slots.volume, cell.slots.contents, cell.buoyancy];
    for bl in &cell.ballonets {
        slots.extend([bl.slots.temp, bl.slots.pressure, bl.slots.volume, bl.slots.contents]);
    }
    slots.extend([b::FBZ_BUOY, b::M_BUOY, b::WEIGHT, b::CG_X, b::IYY, b::H_SL_FT]);
    let mut worst = (0.0f32, String::new());
    for i in 0..n {
        let (g, c) = (gpu.lane_of(&x, i), cpu.lane_state(i));
        for &sl in &slots {
            let (gv, cv) = (g[sl as usize], c[sl as usize]);
            // A moment is compared against the lift times a foot.
            let scale = if sl == b::M_BUOY { c[b::FBZ_BUOY as usize].abs() } else { cv.abs().max(1.0) };
            let r = (gv - cv).abs() / scale;
            if r > worst.0 {
                worst = (r, format!("lane {i} {}: GPU {gv}, CPU {cv}", m.slots[sl as usize].name));
            }
        }
    }
    let relieved = (0..n).filter(|&i| cpu.get(b0.slots.contents, i) < air * (1.0 + 0.4 * i as f32) * 0.999).count();
    eprintln!(
        "Submarine_Scout 2 s, GPU vs CPU: worst relative difference {:.2e} ({}); {relieved} of {n} ballonets relieved",
        worst.0, worst.1
    );
    assert!(relieved > 0, "some overfilled ballonet relieves");
    assert!(worst.0 < 1e-4, "{}", worst.1);
}
