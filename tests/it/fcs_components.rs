//! Flight-control components against hand-computed values, through the whole path (XML →
//! IR → CPU executor), on the project's own toy aircraft (tests/data/toy).

use ftma::fdm::cpu::{Batch, Mode, DT};
use std::sync::Arc;

fn toy() -> Batch {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/toy/toy.xml");
    let model = ftma::fdm::jsbsim::load(path, None).unwrap_or_else(|e| panic!("{e}"));
    let mut b = Batch::new(Arc::new(model), 2);
    let ic = ftma::fdm::ic::InitialCondition::new(8000.0, ftma::fdm::ic::Speed::Mach(0.5));
    for i in 0..2 {
        ftma::fdm::ic::apply(&mut b, i, &ic);
    }
    b
}

fn get(b: &Batch, name: &str) -> f64 {
    b.get(b.model.slot(name).unwrap_or_else(|| panic!("no {name}")), 0) as f64
}

fn set(b: &mut Batch, name: &str, v: f32) {
    let s = b.model.slot(name).unwrap();
    b.set_all(s, v);
}

#[test]
fn pid_integrates_with_rect_rule_while_triggered_off() {
    let mut b = toy();
    let dt = DT as f64;
    b.run(10, Mode::RUN);
    // kp·x + ki·Σ x·dt with x = 0.5 over 10 frames.
    let expect = 2.0 * 0.5 + 3.0 * 0.5 * dt * 10.0;
    assert!((get(&b, "test/pid") - expect).abs() < 1e-6, "{} vs {expect}", get(&b, "test/pid"));
    // A non-zero trigger freezes the integral; a negative one resets it.
    set(&mut b, "test/trigger", 1.0);
    b.run(5, Mode::RUN);
    assert!((get(&b, "test/pid") - expect).abs() < 1e-6);
    set(&mut b, "test/trigger", -1.0);
    b.run(1, Mode::RUN);
    assert!((get(&b, "test/pid") - 1.0).abs() < 1e-6);
}

#[test]
fn lag_filter_is_tustin_starting_from_zero() {
    let mut b = toy();
    let (dt, c1, x) = (DT as f64, 4.0, 0.5);
    let ca = dt * c1 / (2.0 + dt * c1);
    let cb = (2.0 - dt * c1) / (2.0 + dt * c1);
    // JSBSim's first run outputs the stored (zero) input and seeds the history with it.
    let (mut y, mut x1) = (0.0, 0.0);
    b.run(1, Mode::RUN);
    assert_eq!(get(&b, "test/lag"), 0.0);
    for _ in 0..120 {
        y = (x + x1) * ca + y * cb;
        x1 = x;
        b.run(1, Mode::RUN);
        assert!((get(&b, "test/lag") - y).abs() < 1e-6);
    }
    // One second of a lag with bandwidth 4/s: 1 - e^-4 of the step (Tustin ≈ continuous).
    assert!((y - x * (1.0 - (-4.0f64 * (1.0 - dt)).exp())).abs() < 2e-3, "{y}");
}

#[test]
fn actuator_rate_limit_ramps_at_its_rate() {
    let mut b = toy();
    set(&mut b, "test/input", 0.0);
    b.run(1, Mode::RUN);
    set(&mut b, "test/input", 0.5);
    for k in 1..=12 {
        b.run(1, Mode::RUN);
        let expect = (6.0 * DT as f64 * k as f64).min(0.5);
        assert!((get(&b, "test/actuator") - expect).abs() < 1e-6, "frame {k}: {}", get(&b, "test/actuator"));
    }
}

#[test]
fn deadband_switch_and_kinematic() {
    let mut b = toy();
    b.run(1, Mode::RUN);
    assert!((get(&b, "test/deadband") - 0.3).abs() < 1e-6);
    assert_eq!(get(&b, "test/switch"), 2.0);
    set(&mut b, "test/input", 0.8);
    b.run(1, Mode::RUN);
    assert!((get(&b, "test/switch") - 0.8).abs() < 1e-6);
    set(&mut b, "test/input", 0.1);
    b.run(1, Mode::RUN);
    assert_eq!(get(&b, "test/switch"), -1.0);
    assert_eq!(get(&b, "test/deadband"), 0.0);
    // Kinematic 0 → 1 in 2 s moves at 0.5/s toward its input.
    let mut b = toy();
    b.run(60, Mode::RUN);
    assert!((get(&b, "test/kinematic") - 0.25).abs() < 1e-5, "{}", get(&b, "test/kinematic"));
    b.run(120, Mode::RUN);
    assert!((get(&b, "test/kinematic") - 0.5).abs() < 1e-6);
}

#[test]
fn washout_and_integrator() {
    let mut b = toy();
    let dt = DT as f64;
    b.run(1, Mode::RUN);
    assert_eq!(get(&b, "test/washout"), 0.0);
    let (mut y, mut x1) = (0.0, 0.0);
    let mut integ = 0.5 * dt * 0.5; // trapezoid from x_prev = 0 on the first frame
    for _ in 0..60 {
        b.run(1, Mode::RUN);
        y = (0.5 - x1) * 2.0 / (2.0 + dt * 2.0) + y * (2.0 - dt * 2.0) / (2.0 + dt * 2.0);
        x1 = 0.5;
        integ += dt * 0.5;
        assert!((get(&b, "test/washout") - y).abs() < 1e-6);
    }
    assert!((get(&b, "test/integrator") - integ).abs() < 1e-5, "{} vs {integ}", get(&b, "test/integrator"));
}

#[test]
fn toy_aircraft_trims_and_flies_level() {
    let mut b = toy();
    let ic = ftma::fdm::ic::InitialCondition::new(8000.0, ftma::fdm::ic::Speed::Mach(0.5));
    ftma::fdm::ic::initialize(&mut b, &ic);
    ftma::fdm::ic::set_running(&mut b);
    let r = ftma::fdm::trim::trim(&mut b, 0, &ic, ftma::fdm::trim::TrimMode::Full).unwrap_or_else(|e| panic!("{e}"));
    assert!(r.alpha_deg > 0.0 && r.alpha_deg < 10.0, "{r:?}");
    b.init_histories();
    b.run(1200, Mode::RUN);
    let h = get(&b, "position/h-sl-ft");
    assert!((h - 8000.0).abs() < 30.0, "altitude after 10 s from trim: {h}");
}

#[test]
fn one_diverged_instance_does_not_stop_the_others() {
    let mut b = toy();
    b.run(1, Mode::INIT);
    let vn = b.model.slot("velocities/v-north-fps").unwrap();
    b.set(vn, 1, f32::NAN);
    b.run(120, Mode::RUN);
    assert_eq!(b.diverged(), vec![1]);
    assert!(get(&b, "position/h-sl-ft").is_finite());
}
