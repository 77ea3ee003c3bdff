//! The task's rules: the default terminal value makes crashing never cheaper than flying on,
//! costs per Table 3, and the ends of a trial (crash, departure, time limit).

use crate::common;

use ftma::backend::{cpu, Flights, Pilots};
use ftma::config::TrainConfig;
use ftma::fdm::props::b;
use ftma::task::cost::Cost;
use ftma::task::termination::End;
use ftma::train::agent::pilots;
use ftma::train::evaluate::baseline;
use ftma::train::returns::rewards;
use ftma::train::{Agent, Setup};

fn setup(sets: &[&str]) -> Option<Setup> {
    common::jsbsim_root_or_skip("task_rules")?;
    let mut s: Vec<String> = vec!["agents=1".into(), "eval.perturbed=0".into()];
    s.extend(sets.iter().map(|x| x.to_string()));
    Some(Setup::new(TrainConfig::resolve(None, &s).unwrap()).unwrap())
}

#[test]
fn crashing_is_never_cheaper_than_flying_on() {
    let Some(st) = setup(&[]) else { return };
    let c = Cost::new(&st.cfg.cost, &st.cfg.task);
    let t = &st.cfg.task;
    let g = st.cfg.learning.gamma;
    // Flying on forever from any state in the envelope, at that state's cost, returns more
    // than the terminal value; so does any finite flight followed by such a state.
    for i in 0..=50 {
        for j in 0..=50 {
            let h = t.crash_altitude_ft + (t.ceiling_ft - t.crash_altitude_ft) * i as f64 / 50.0;
            let m = t.mach_limits[0] + (t.mach_limits[1] - t.mach_limits[0]) * j as f64 / 50.0;
            let fly_on = -st.reward_scale * c.distance(h, m, t.target_altitude_ft, t.target_mach) / (1.0 - g);
            assert!(fly_on >= st.terminal_value, "at {h} ft, Mach {m}: flying on {fly_on} < crash {}", st.terminal_value);
        }
    }
    // The default scale makes a hold-trim flight's return about -1.
    let (rows, _) = baseline(&st, &Pilots::HoldTrim, "noop");
    assert!((rows[0].mc_return + 1.0).abs() < 0.2, "{}", rows[0].mc_return);
}

#[test]
fn trial_ends_crash_departure_and_time_limit() {
    let Some(st) = setup(&["task.trial_seconds=2"]) else { return };
    let mut starts = vec![st.world.starts[0].clone(); 3];
    // Instance 1 starts below the crash floor; instance 2 at an angle of attack beyond the limit.
    let h = b::H_SL_FT as usize;
    starts[1][h] = st.cfg.task.crash_altitude_ft as f32 - 10.0;
    let agents = vec![Agent::new(0, &st)];
    let flights = Flights { start_of: vec![0, 1, 2], pilot_of: vec![0; 3], instance_of: None };
    let mut eps = cpu::fly(&st.world.with_starts(starts), &pilots(&agents, true, 0), &flights);
    assert_eq!(eps[0].end, End::TimeLimit);
    assert_eq!(eps[0].steps.len(), 20);
    assert_eq!(eps[1].end, End::Crash);
    assert_eq!(eps[1].steps.len(), 1);
    assert!(End::Crash.terminal() && !End::TimeLimit.terminal());
    // Departure: put the aircraft in a 60° climb with its nose far above the flight path.
    let mut s = st.world.starts[0].clone();
    let q = ftma::fdm::eom::quat_from_euler(0.0, 60f32.to_radians(), 0.0);
    for (k, v) in [b::Q0, b::Q1, b::Q2, b::Q3].into_iter().zip(q) {
        s[k as usize] = v;
    }
    eps = cpu::fly(&st.world.with_starts(vec![s; 3]), &Pilots::HoldTrim, &Flights::from_each_start(3));
    assert_eq!(eps[0].end, End::Departure);
}

#[test]
fn table3_costs_and_rewards() {
    let Some(st) = setup(&[]) else { return };
    let c = Cost::new(&st.cfg.cost, &st.cfg.task);
    assert!((c.distance(8000.0, 0.6, 10_000.0, 0.65) - 960.0).abs() < 1e-9);
    assert!((st.reward_scale - 0.01 / 960.0).abs() < 1e-15);
    let (rows, eps) = baseline(&st, &Pilots::HoldTrim, "noop");
    // Reward is −scale × cost, every step.
    let r = rewards(&st.scales(), &eps[0]);
    for (s, rv) in eps[0].steps.iter().zip(&r) {
        assert!((rv + st.reward_scale * s.cost).abs() < 1e-12);
    }
    assert_eq!(rows[0].end, "time_limit");
}
