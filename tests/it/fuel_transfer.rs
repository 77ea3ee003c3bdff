//! A fuel system's transfer (`propulsion/tank[i]/external-flow-rate-pps`, FGTank::Calculate
//! after the engines draw): the Short S.23's engines feed from collector tanks 8-11, which
//! start empty and which its fuel-system.xml fills from the main tanks. Before this property
//! was applied the collectors stayed empty and every engine starved within two frames.

use crate::common;

/// CPU: after 2 s untrimmed from 3,000 ft / 253.2 ft/s TAS the collector tanks hold fuel and
/// no engine is starved. (The GPU twin is generated into every kernel with tanks; the Short
/// S.23's own kernel, 2,028 FCS ops, takes minutes to compile on lavapipe, so it is not
/// compared here.)
#[test]
fn the_short_s23s_collector_tanks_fill() {
    use ftma::cli::TrimChoice;
    use ftma::fdm::cpu::{Batch, Mode};
    if common::jsbsim_root_or_skip("the_short_s23s_collector_tanks_fill").is_none() {
        return;
    }
    let mut ic = common::aircraft_ic("Short_S23", 3000.0, 0.0);
    ic.mach = None;
    ic.vt_fps = Some(253.2);
    let (one, _) = ftma::commands::aircraft_start::start(&ic, TrimChoice::None).unwrap();
    let m = one.model.clone();
    let n = 4;
    let mut cpu = Batch::new(m.clone(), n);
    let state = one.lane_state(0);
    for i in 0..n {
        cpu.set_lane_state(i, &state);
        for e in &m.engines {
            cpu.set(e.slots.throttle_cmd, i, 0.3 + 0.2 * i as f32);
        }
    }
    cpu.run(240, Mode::RUN);
    for k in 8..12 {
        let c = cpu.get(m.tanks[k].contents, 0);
        assert!(c > 0.01, "collector tank {k} holds {c} lbs after 2 s");
    }
    for e in &m.engines {
        assert_eq!(cpu.get(e.slots.starved, 0), 0.0, "{} starved", e.name);
    }
}

/// CPU: JSBSim's run_ic sets an engine's starved flag (FGPropulsion::ConsumeFuel runs there,
/// drawing nothing), and propulsion/set-running's steady state then runs with it, so the
/// S.23 starts with its four engines out (collectors empty). JSBSim 1.3.3 from 3,000 ft /
/// Mach 0.2291 (its reset01's 253.2 ft/s TAS), after run_ic and set-running: engine 0 at
/// 2,632.23 rpm, -247.61 lbf, set-running 0; after the first 0.05 s, 901.27 hp (an in-air
/// start once the collectors hold fuel). Before this ftma started it at 3,074 rpm and
/// +1,081 lbf. Tolerances: 0.05 rpm, 0.05 lbf, 0.05 hp.
#[test]
fn the_short_s23_starts_starved_as_in_jsbsim() {
    use ftma::cli::TrimChoice;
    use ftma::fdm::cpu::{Batch, Mode};
    if common::jsbsim_root_or_skip("the_short_s23_starts_starved_as_in_jsbsim").is_none() {
        return;
    }
    let mut ic = common::aircraft_ic("Short_S23", 3000.0, 0.0);
    ic.mach = Some(0.2291);
    let (one, _) = ftma::commands::aircraft_start::start(&ic, TrimChoice::None).unwrap();
    let m = one.model.clone();
    let e0 = &m.engines[0];
    let mut cpu = Batch::new(m.clone(), 1);
    cpu.set_lane_state(0, &one.lane_state(0));
    let slot = |name: &str| m.slot(&format!("propulsion/engine[0]/{name}")).unwrap_or_else(|| panic!("no {name}"));
    let (rpm, power) = (slot("engine-rpm"), slot("power-hp"));
    let near = |what: &str, got: f32, want: f64, tol: f64| {
        assert!((got as f64 - want).abs() <= tol, "{what}: ftma {got}, JSBSim {want} (tolerance {tol})");
    };
    assert_eq!(cpu.get(e0.slots.starved, 0), 1.0, "engine 0 not starved at the start");
    assert_eq!(cpu.get(e0.slots.running, 0), 0.0, "engine 0 running at the start");
    near("rpm at the start", cpu.get(rpm, 0), 2632.2296, 0.05);
    near("thrust at the start", cpu.get(e0.slots.thrust, 0), -247.6127, 0.05);
    cpu.run(6, Mode::RUN);
    near("power after 0.05 s", cpu.get(power, 0), 901.2712, 0.05);
    assert_eq!(cpu.get(e0.slots.running, 0), 1.0, "engine 0 not restarted after 0.05 s");
}
