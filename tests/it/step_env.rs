//! The stepped task (`backend::step_env`, behind the Python environments) flies and scores a
//! flight bit for bit as the CPU trial loop does when given the same actions, and a restart
//! flies a flight again from its start as if it were new.

use ftma::backend::step_env::{Restart, StepEnv};
use ftma::backend::{cpu, Episode, Flights, Pilots};
use ftma::config::TrainConfig;
use ftma::task::actions::Action;
use ftma::train::agent::pilots;
use ftma::train::{Agent, Setup};

fn smoke_setup(sets: &[&str]) -> Setup {
    let smoke = include_str!("../../configs/smoke.toml");
    let mut all = vec!["agents=3".to_string(), "backend=cpu".to_string()];
    all.extend(sets.iter().map(|s| s.to_string()));
    let cfg = TrainConfig::resolve(Some(("configs/smoke.toml", smoke)), &all).unwrap_or_else(|e| panic!("{e}"));
    Setup::new(cfg).unwrap_or_else(|e| panic!("{e}"))
}

/// Replays `episodes` (flight `i` from start `i % starts`) through a [`StepEnv`] and checks
/// every observation, score and end against them, bit for bit. A flight that has ended is
/// restarted at each later decision.
fn replay(setup: &Setup, episodes: &[Episode], start_of: &[usize]) {
    let world = &setup.world;
    let n = episodes.len();
    let mut env = StepEnv::new(world.clone(), n);
    for (i, &s) in start_of.iter().enumerate() {
        env.restart(i, Restart { start: s, instance: i as u32 }).unwrap();
    }
    let longest = episodes.iter().map(|e| e.steps.len()).max().unwrap();
    let noop = Action { d_lat: 0.0, d_long: 0.0, d_rp: 0.0, d_thr: 0.0 };
    for k in 0..longest {
        let mut actions = vec![noop; n];
        let mut restarts = vec![None; n];
        for (i, ep) in episodes.iter().enumerate() {
            match ep.steps.get(k) {
                Some(st) => {
                    let x = env.observation(i);
                    assert_eq!(x.map(f32::to_bits), st.x.map(f32::to_bits), "flight {i}, decision {k}: observation");
                    actions[i] = world.tableau[st.action];
                }
                None => restarts[i] = Some(Restart { start: start_of[i], instance: i as u32 }),
            }
        }
        let scored = env.step(&actions, &restarts).unwrap();
        for (i, ep) in episodes.iter().enumerate() {
            let Some(st) = ep.steps.get(k) else { continue };
            let s = scored[i].expect("a flight that acted is scored");
            assert_eq!(s.cost.to_bits(), st.cost.to_bits(), "flight {i}, decision {k}: cost {} vs {}", s.cost, st.cost);
            assert_eq!(s.shaping.to_bits(), st.shaping.to_bits(), "flight {i}, decision {k}: shaping");
            assert_eq!((s.h_ft.to_bits(), s.mach.to_bits()), (st.h_ft.to_bits(), st.mach.to_bits()), "flight {i}, decision {k}");
            let last = k + 1 == ep.steps.len();
            assert_eq!(s.end, last.then_some(ep.end), "flight {i}, decision {k}: end");
            if last {
                assert_eq!(env.observation(i).map(f32::to_bits), ep.final_x.map(f32::to_bits), "flight {i}: final observation");
            }
        }
    }
}

#[test]
fn stepped_flights_score_bit_for_bit_as_the_trial_loop() {
    let setup = smoke_setup(&["cost.shaping_weight=1.0", "cost.kind=integral", "cost.capture_bonus=0.5"]);
    let agents: Vec<Agent> = (0..3).map(|i| Agent::new(i, &setup)).collect();
    // Exploring agents (varied actions, some crash) and the proportional controller from
    // both starts (long flights that move every control).
    let flown = cpu::fly(&setup.world, &pilots(&agents, false, 2), &Flights::one_each(3));
    replay(&setup, &flown, &[0, 0, 0]);
    let flights = Flights::from_each_start(setup.world.starts.len());
    let p = cpu::fly(&setup.world, &Pilots::Proportional(setup.cfg.baseline), &flights);
    assert!(p.iter().all(|e| e.steps.len() > 50), "the controller flies long flights");
    replay(&setup, &p, &flights.start_of);
}

#[test]
fn a_restarted_flight_flies_as_new_and_bad_calls_change_nothing() {
    let setup = smoke_setup(&[]);
    let world = &setup.world;
    let up = world.tableau[0];
    let mut env = StepEnv::new(world.clone(), 2);
    let fresh = env.clone();
    for _ in 0..5 {
        env.step(&[up, up], &[None, None]).unwrap();
    }
    assert_eq!(env.decisions(0), 5);
    // Refused: a wrong count, a start the world lacks; the state stays as it was.
    let before = env.batch().lane_state(0);
    assert!(env.step(&[up], &[None]).is_err());
    let bad = Restart { start: world.starts.len(), instance: 0 };
    assert!(env.step(&[up, up], &[Some(bad), None]).is_err());
    assert!(env.restart(0, bad).is_err());
    let keyless = Restart { start: 0, instance: ftma::backend::step_env::INSTANCE_LIMIT };
    assert!(env.restart(0, keyless).is_err() && env.step(&[up, up], &[None, Some(keyless)]).is_err());
    assert_eq!(env.batch().lane_state(0), before);
    assert_eq!(env.decisions(0), 5);
    // Restart flight 0 during a decision, flight 1 by a call: both fly as the fresh batch.
    env.step(&[up, up], &[Some(Restart { start: 0, instance: 0 }), None]).unwrap();
    env.restart(1, Restart { start: 0, instance: 1 }).unwrap();
    let mut again = fresh;
    for k in 0..30 {
        let a = env.step(&[up, up], &[None, None]).unwrap();
        let b = again.step(&[up, up], &[None, None]).unwrap();
        assert_eq!(a, b, "decision {k}");
    }
    for i in 0..2 {
        let bits = |e: &StepEnv| e.batch().lane_state(i).iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&env), bits(&again), "flight {i}");
    }
}
