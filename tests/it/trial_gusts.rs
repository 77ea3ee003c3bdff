//! Turbulence in training: each training trial flies its own gusts (the models' random
//! numbers are keyed on a seed from the trial counter, `backend::model_seed`), while every
//! evaluation flies the same air (seed 0), on the CPU and the GPU alike. configs/smoke.toml
//! in moderate MIL-SPEC turbulence (severity 4), greedy agents (ε 0), so only the air can
//! tell two trials apart.

use crate::common;
use ftma::backend::{cpu, Flights, Pilots};
use ftma::train::agent::pilots;
use ftma::train::{Agent, Setup};

const SEVERITY: &str = "aircraft.init_props.atmosphere/turbulence/milspec/severity=4";

fn population(sets: &[&str]) -> (Setup, Vec<Agent>) {
    let text = std::fs::read_to_string(common::repo().join("configs/smoke.toml")).unwrap();
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).chain(["agents=2".to_string()]).collect();
    let cfg = ftma::config::TrainConfig::resolve(Some(("smoke.toml", &text)), &sets).unwrap();
    let setup = Setup::new(cfg).unwrap();
    let agents = (0..2).map(|i| Agent::new(i, &setup)).collect();
    (setup, agents)
}

/// The agents' pilots with no exploration, so a trial's flights depend on the air alone.
fn greedy<'a>(agents: &'a [Agent], eval: bool, trial: u32) -> Pilots<'a> {
    match pilots(agents, eval, trial) {
        Pilots::Nets { mut nets, eval, trial } => {
            for n in &mut nets {
                n.epsilon = 0.0;
                n.eval_epsilon = 0.0;
            }
            Pilots::Nets { nets, eval, trial }
        }
        other => other,
    }
}

#[test]
fn each_training_trial_flies_its_own_gusts_and_evaluation_the_same() {
    let (setup, agents) = population(&[SEVERITY]);
    let fly = |eval: bool, trial: u32| cpu::fly(&setup.world, &greedy(&agents, eval, trial), &Flights::one_each(2));
    let (t0, t1) = (fly(false, 0), fly(false, 1));
    assert!(t0[0].steps.len() > 10, "the smoke flights last");
    assert!(t0 != t1, "training trials 0 and 1 flew the same air");
    assert!(fly(false, 1) == t1, "a training trial's air is reproducible");
    assert!(fly(true, 0) == fly(true, 7), "evaluations flew different air");
    // In calm air the same greedy agents fly trials 0 and 1 alike: the difference above is
    // the gusts'.
    let (calm, calm_agents) = population(&[]);
    let calm_fly = |trial: u32| cpu::fly(&calm.world, &greedy(&calm_agents, false, trial), &Flights::one_each(2));
    assert!(calm_fly(0) == calm_fly(1), "calm trials differ without gusts");
}

/// The GPU rollout keys its gusts as the CPU does: a training trial in turbulence gives the
/// CPU's episodes within f32 agreement (gpu_train's tolerances).
#[cfg(feature = "gpu")]
#[test]
fn the_gpu_rollout_flies_a_training_trials_gusts_as_the_cpu() {
    use ftma::backend::Rollout;
    let Some(ctx) = crate::gpu_support::context_or_skip("the_gpu_rollout_flies_a_training_trials_gusts_as_the_cpu") else { return };
    let (setup, agents) = population(&[SEVERITY]);
    let trial = 5;
    let c = cpu::fly(&setup.world, &greedy(&agents, false, trial), &Flights::one_each(2));
    let other = cpu::fly(&setup.world, &greedy(&agents, false, trial + 1), &Flights::one_each(2));
    let mut r = ftma::backend::gpu::GpuRollout::new(ctx);
    let g = r.fly(&setup.world, &greedy(&agents, false, trial), &Flights::one_each(2)).unwrap().episodes;
    let dx = |a: &[ftma::backend::Episode], b: &[ftma::backend::Episode]| {
        a.iter()
            .zip(b)
            .flat_map(|(p, q)| p.steps.iter().zip(&q.steps))
            .flat_map(|(s, t)| s.x.iter().zip(&t.x))
            .map(|(u, v)| (u - v).abs())
            .fold(0.0f32, f32::max)
    };
    let (same, next) = (dx(&c, &g), dx(&other, &g));
    eprintln!("GPU vs CPU, trial {trial} in turbulence: max |Δx| {same:.2e}; against the CPU's trial {}: {next:.2e}", trial + 1);
    assert!(same < 1e-3, "GPU and CPU differ by {same} in a trial's observations");
    assert!(next > 10.0 * same.max(1e-6), "the next trial's air is not told apart ({next})");
}
