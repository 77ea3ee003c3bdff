//! Electric engines: FGElectric (the Pterosaur's motor through a direct thruster, whose
//! shaft power in ft·lbf/s becomes the thrust in lbf, as in JSBSim) and the brushless DC
//! motors of the F450 quadcopter (FGBrushLessDCMotor). Neither program trims either
//! aircraft, so they are compared from the same untrimmed start.

use crate::common;

/// GPU against CPU (lavapipe): 8 lanes whose throttles differ fly 1 s from the untrimmed
/// Pterosaur start (1,000 ft, 25 kt CAS), its 0 W dummy motor given 2 kW; the motor's power
/// and thrust, the weight and the body accelerations agree within 1e-4 relative, and the
/// thrust is the power × 550.
#[cfg(feature = "gpu")]
#[test]
fn electric_direct_thruster_gpu_matches_cpu() {
    use ftma::backend::gpu::{GpuBatch, TaskSpec};
    use ftma::cli::TrimChoice;
    use ftma::fdm::cpu::{Batch, Mode};
    use ftma::fdm::ir::EngineKind;
    use ftma::fdm::props::b;
    let Some(ctx) = crate::gpu_support::context_or_skip("electric_direct_thruster_gpu_matches_cpu") else { return };
    if common::jsbsim_root_or_skip("electric_direct_thruster_gpu_matches_cpu").is_none() {
        return;
    }
    let mut ic = common::aircraft_ic("Pterosaur", 1000.0, 0.0);
    ic.mach = None;
    ic.vc_kts = Some(25.0);
    ic.init_prop = vec!["/controls/flight/wing-fold=0".into()];
    let (one, _) = ftma::commands::aircraft_start::start(&ic, TrimChoice::None).unwrap();
    // The file's motor is a 0 W dummy: give it 2 kW so the power and thrust are exercised.
    let mut model = (*one.model).clone();
    let EngineKind::Electric(el) = &mut model.engines[0].kind else { panic!("the Pterosaur's engine is electric") };
    el.power_watts = 2000.0;
    let model = std::sync::Arc::new(model);
    let e = &model.engines[0];
    let EngineKind::Electric(el) = &e.kind else { unreachable!() };
    let n = 8;
    let mut cpu = Batch::new(model.clone(), n);
    let state = one.lane_state(0);
    for i in 0..n {
        cpu.set_lane_state(i, &state);
        cpu.set(e.slots.throttle_cmd, i, i as f32 / (n - 1) as f32);
    }
    let mut gpu = GpuBatch::new(ctx, cpu.model.clone(), n, TaskSpec::none()).unwrap();
    gpu.upload(&cpu);
    gpu.run(120, Mode::RUN).unwrap();
    let x = gpu.read_state().unwrap();
    cpu.run(120, Mode::RUN);
    let mut worst = (0.0f32, String::new());
    for i in 0..n {
        let (g, c) = (gpu.lane_of(&x, i), cpu.lane_state(i));
        for s in [el.power_hp, e.slots.thrust, b::WEIGHT, b::UDOT, b::WDOT, b::QDOT] {
            let (gv, cv) = (g[s as usize], c[s as usize]);
            let r = (gv - cv).abs() / cv.abs().max(1.0);
            if r > worst.0 {
                worst = (r, format!("lane {i} {}: GPU {gv}, CPU {cv}", cpu.model.slots[s as usize].name));
            }
        }
        let (hp, thrust) = (c[el.power_hp as usize], c[e.slots.thrust as usize]);
        assert!((thrust - hp * 550.0).abs() <= 1e-3 * thrust.abs().max(1.0), "lane {i}: thrust {thrust} lbf, power {hp} hp");
    }
    eprintln!("Pterosaur, 1 s, GPU vs CPU: worst relative difference {:.2e} ({})", worst.0, worst.1);
    assert!(worst.0 < 1e-4, "{}", worst.1);
    assert!(cpu.get(e.slots.thrust, n - 1) > 0.0, "full throttle gives thrust");
}

/// The F450 quadcopter's four brushless DC motors (FGBrushLessDCMotor) and propellers
/// against JSBSim, flown untrimmed (neither program trims it) from 1,000 ft, 20 kt CAS,
/// engine 0's throttle at 0.6: `scripts/compare_jsbsim.py --trim none` over 10 s within
/// the flight tolerances (Δh 5 ft, ΔMach 0.002, Δα 0.1°, Δθ 0.1°), thrust within 0.1 lbf.
#[test]
fn f450_brushless_motors_match_jsbsim() {
    let Some(py) = common::python_or_skip("f450_brushless_motors_match_jsbsim") else { return };
    if common::jsbsim_root_or_skip("f450_brushless_motors_match_jsbsim").is_none() {
        return;
    }
    let script = common::repo().join("scripts/compare_jsbsim.py");
    let o = std::process::Command::new(&py)
        .arg(&script)
        .args(["--aircraft", "F450", "--altitude-ft", "1000", "--vc-kts", "20", "--trim", "none", "--throttle", "0.6", "--duration", "10"])
        .args(["--ftma", env!("CARGO_BIN_EXE_ftma"), "--python", &py])
        .output()
        .unwrap();
    let out: serde_json::Value = serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|e| panic!("compare_jsbsim: {e}: {}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr)));
    let fly = &out["fly"];
    for k in ["position/h-sl-ft", "aero/alpha-deg", "propulsion/engine/thrust-lbs"] {
        eprintln!("F450, ftma vs JSBSim: max |Δ {k}| = {:.3e}", fly[k]["max_abs_diff"].as_f64().unwrap_or(f64::NAN));
    }
    assert_eq!(out["pass"], true, "{out}");
    assert!(fly["propulsion/engine/thrust-lbs"]["max_abs_diff"].as_f64().unwrap() < 0.1, "{out}");
}

/// GPU against CPU (lavapipe): the F450's brushless motors, 8 lanes whose throttles differ,
/// 1 s from the untrimmed start: motor power, current, thrust and accelerations within 1e-4
/// relative.
#[cfg(feature = "gpu")]
#[test]
fn brushless_motors_gpu_match_cpu() {
    use ftma::backend::gpu::{GpuBatch, TaskSpec};
    use ftma::cli::TrimChoice;
    use ftma::fdm::cpu::{Batch, Mode};
    use ftma::fdm::ir::EngineKind;
    use ftma::fdm::props::b;
    let Some(ctx) = crate::gpu_support::context_or_skip("brushless_motors_gpu_match_cpu") else { return };
    if common::jsbsim_root_or_skip("brushless_motors_gpu_match_cpu").is_none() {
        return;
    }
    let mut ic = common::aircraft_ic("F450", 1000.0, 0.0);
    ic.mach = None;
    ic.vc_kts = Some(20.0);
    let (one, _) = ftma::commands::aircraft_start::start(&ic, TrimChoice::None).unwrap();
    let n = 8;
    let mut cpu = Batch::new(one.model.clone(), n);
    let state = one.lane_state(0);
    for i in 0..n {
        cpu.set_lane_state(i, &state);
        for (k, e) in one.model.engines.iter().enumerate() {
            cpu.set(e.slots.throttle_cmd, i, ((i + k) % n) as f32 / (n - 1) as f32);
        }
    }
    let mut gpu = GpuBatch::new(ctx, cpu.model.clone(), n, TaskSpec::none()).unwrap();
    gpu.upload(&cpu);
    gpu.run(120, Mode::RUN).unwrap();
    let x = gpu.read_state().unwrap();
    cpu.run(120, Mode::RUN);
    let mut slots = vec![b::UDOT, b::WDOT, b::PDOT, b::QDOT, b::RDOT];
    for e in &one.model.engines {
        let EngineKind::Bldc(m) = &e.kind else { panic!("the F450's engines are brushless DC motors") };
        slots.extend([m.power_hp, m.current, e.slots.thrust]);
    }
    let mut worst = (0.0f32, String::new());
    for i in 0..n {
        let (g, c) = (gpu.lane_of(&x, i), cpu.lane_state(i));
        for &s in &slots {
            let (gv, cv) = (g[s as usize], c[s as usize]);
            let r = (gv - cv).abs() / cv.abs().max(1.0);
            if r > worst.0 {
                worst = (r, format!("lane {i} {}: GPU {gv}, CPU {cv}", cpu.model.slots[s as usize].name));
            }
        }
    }
    eprintln!("F450, 1 s, GPU vs CPU: worst relative difference {:.2e} ({})", worst.0, worst.1);
    assert!(worst.0 < 1e-4, "{}", worst.1);
}
