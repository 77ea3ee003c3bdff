//! Buoyant forces (FGBuoyantForces, FGGasCell) against JSBSim and between the executors:
//! the weather balloon (a hydrogen cell 2 % full, heat functions, a parachute) released at
//! 10 ft from its reset10.xml position (40° N, 112° W) climbs as JSBSim's does, gas state
//! and all; its GPU flight agrees with the CPU's, also with the manual valve open.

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

fn fly(cmd: &mut std::process::Command, out: &std::path::Path) {
    let ic = ["--aircraft", "weather-balloon", "--altitude-ft=10", "--vt-fps=0.5", "--lat-deg=40", "--lon-deg=-112", "--trim=none"];
    let o = cmd.args(ic).args(["--duration", "60", "--record", &RECORD.join(","), "--out"]).arg(out).output().unwrap();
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
    let (fo, jo) = (dir.join("ftma.csv"), dir.join("jsbsim.csv"));
    fly(std::process::Command::new(FTMA).arg("fly"), &fo);
    fly(std::process::Command::new(&py).arg(common::repo().join("scripts/jsbsim_oracle.py")).arg("fly"), &jo);
    let ((fh, fr), (jh, jr)) = (common::read_csv(&fo), common::read_csv(&jo));
    assert_eq!(fr.len(), jr.len());
    let climbed = fr.last().unwrap()[1] - fr[0][1];
    assert!(climbed > 1000.0, "the balloon climbs: {climbed} ft");
    for (k, tol) in TOL {
        let (fi, ji) = (fh.iter().position(|h| h == k).unwrap(), jh.iter().position(|h| h == k).unwrap());
        let worst = fr.iter().zip(&jr).map(|(f, j)| (f[fi] - j[ji]).abs()).fold(0.0, f64::max);
        eprintln!("weather-balloon 60 s, ftma vs JSBSim: max |Δ {k}| = {worst:.3e} (tolerance {tol:e})");
        assert!(worst <= tol, "{k}: {worst} > {tol}");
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
