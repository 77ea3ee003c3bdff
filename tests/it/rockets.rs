//! Rocket engines (FGRocket with its nozzle; liquid, the X-15's XLR-99) against JSBSim and
//! between the executors. JSBSim's rocket does not run while a trim suspends the
//! integration, so neither program can trim the X-15 on its thrust: both fly it from the
//! same untrimmed start (its reset01.xml's 40,000 ft, Mach 0.78), tanks filled, engine 0's
//! throttle at 0.8, the survey's elevator doublet and a throttle step to 0.9 at 15 s.

use crate::common;

const FTMA: &str = env!("CARGO_BIN_EXE_ftma");

/// The X-15's tanks filled (oxidizer 9,470 lbs, fuel 8,236 lbs; the file starts them empty).
const FILLED: [&str; 2] = ["propulsion/tank/contents-lbs=9470", "propulsion/tank[1]/contents-lbs=8236"];

/// `scripts/compare_jsbsim.py --trim none` on the X-15: every flight tolerance of the
/// survey holds (Δh 5 ft, ΔMach 0.002, Δα 0.1°, Δθ 0.1° over 30 s), with the weight (the
/// propellant drawn, f32 tanks against JSBSim's f64) within 2 lbs of 32,266.
#[test]
fn x15_burn_matches_jsbsim() {
    let Some(py) = common::python_or_skip("x15_burn_matches_jsbsim") else { return };
    if common::jsbsim_root_or_skip("x15_burn_matches_jsbsim").is_none() {
        return;
    }
    let script = common::repo().join("scripts/compare_jsbsim.py");
    let mut cmd = std::process::Command::new(&py);
    cmd.arg(&script).args(["--aircraft", "X15", "--altitude-ft", "40000", "--mach", "0.78", "--trim", "none", "--throttle", "0.8"]);
    for p in FILLED {
        cmd.arg(format!("--init-prop={p}"));
    }
    let o = cmd.args(["--ftma", FTMA, "--python", &py]).output().unwrap();
    let out: serde_json::Value = serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|e| panic!("compare_jsbsim: {e}: {}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr)));
    let fly = &out["fly"];
    for k in [
        "position/h-sl-ft",
        "velocities/mach",
        "aero/alpha-deg",
        "attitude/theta-deg",
        "propulsion/engine/thrust-lbs",
        "inertia/weight-lbs",
    ] {
        eprintln!("X15 burn, ftma vs JSBSim: max |Δ {k}| = {:.3e}", fly[k]["max_abs_diff"].as_f64().unwrap_or(f64::NAN));
    }
    assert_eq!(out["pass"], true, "{out}");
    assert!(fly["inertia/weight-lbs"]["max_abs_diff"].as_f64().unwrap() < 2.0, "{out}");
    // The rocket did burn: its thrust is in the record and JSBSim's own run is compared.
    assert!(fly["propulsion/engine/thrust-lbs"]["max_abs_diff"].as_f64().unwrap() < 5.0, "{out}");
}

/// GPU against CPU (lavapipe) through a burn of 16 lanes whose throttles differ (one below
/// the XLR-99's minimum of 0.4: it flames out), from the untrimmed X-15 start: the nozzle
/// thrust, the tanks drawn, the weight, the tank-driven inertia and the body accelerations
/// agree within 1e-4 relative after 2 s.
#[cfg(feature = "gpu")]
#[test]
fn rocket_gpu_matches_cpu() {
    use ftma::backend::gpu::{GpuBatch, TaskSpec};
    use ftma::cli::TrimChoice;
    use ftma::fdm::cpu::{Batch, Mode};
    use ftma::fdm::props::b;
    let Some(ctx) = crate::gpu_support::context_or_skip("rocket_gpu_matches_cpu") else { return };
    if common::jsbsim_root_or_skip("rocket_gpu_matches_cpu").is_none() {
        return;
    }
    let mut ic = common::aircraft_ic("X15", 40000.0, 0.78);
    ic.init_prop = FILLED.iter().map(|s| s.to_string()).collect();
    let (one, _) = ftma::commands::aircraft_start::start(&ic, TrimChoice::None).unwrap();
    let n = 16;
    let mut cpu = Batch::new(one.model.clone(), n);
    let state = one.lane_state(0);
    let e = &one.model.engines[0];
    let tanks: Vec<u32> = one.model.tanks.iter().map(|t| t.contents).collect();
    for i in 0..n {
        cpu.set_lane_state(i, &state);
        let throttle = if i == 0 { 0.3 } else { 0.4 + 0.6 * (i - 1) as f32 / (n - 2) as f32 };
        cpu.set(e.slots.throttle_cmd, i, throttle);
    }
    let mut gpu = GpuBatch::new(ctx, cpu.model.clone(), n, TaskSpec::none()).unwrap();
    gpu.upload(&cpu);
    gpu.run(240, Mode::RUN).unwrap();
    let x = gpu.read_state().unwrap();
    cpu.run(240, Mode::RUN);
    let mut worst = (0.0f32, String::new());
    for i in 0..n {
        let g = gpu.lane_of(&x, i);
        let c = cpu.lane_state(i);
        let slots = [e.slots.thrust, b::WEIGHT, b::IYY, b::CG_X, b::UDOT, b::WDOT, b::QDOT].into_iter().chain(tanks.iter().copied());
        for s in slots {
            let (gv, cv) = (g[s as usize], c[s as usize]);
            let r = (gv - cv).abs() / cv.abs().max(1.0);
            if r > worst.0 {
                worst = (r, format!("lane {i} {}: GPU {gv}, CPU {cv}", cpu.model.slots[s as usize].name));
            }
        }
    }
    let lit = (0..n).filter(|&i| cpu.get(e.slots.thrust, i) > 1000.0).count();
    eprintln!("X15 burn, 2 s, GPU vs CPU: worst relative difference {:.2e} ({}); {lit} of {n} lanes burning", worst.0, worst.1);
    assert!(worst.0 < 1e-4, "{}", worst.1);
    assert_eq!(lit, n - 1, "every lane but the one below the minimum throttle burns");
}
