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
