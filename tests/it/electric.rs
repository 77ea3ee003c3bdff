//! Electric engines (JSBSim FGElectric): the Pterosaur's motor through a direct thruster,
//! whose shaft power in ft·lbf/s becomes the thrust in lbf, as in JSBSim. Neither program
//! trims the Pterosaur (its rudder has no effect), so the executors are compared from the
//! same untrimmed start.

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
