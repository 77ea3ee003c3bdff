//! Evaluation: trained agents (ε = the evaluation ε) from every start, on the run's
//! executor, and the baselines (hold trim, the proportional controller) from the same
//! starts on the CPU executor, flown once per setup and task and reused.

use crate::agent::qlambda;
use crate::backend::cpu;
use crate::backend::{Episode, Flights, Pilots, Rollout};
use crate::error::Error;
use crate::train::agent::{pilots, Agent};
use crate::train::metrics::TrialMetrics;
use crate::train::returns::{flight_metrics, learner_metrics, q_rows, rewards};
use crate::train::setup::Setup;
use std::sync::Arc;

/// Evaluates agents (ε = eval ε) from every start on `rollout`: returns metrics rows and
/// episodes, in the order (start, agent).
pub fn evaluate(
    setup: &Setup,
    agents: &[Agent],
    trial: usize,
    rollout: &mut dyn Rollout,
) -> Result<(Vec<TrialMetrics>, Vec<Episode>), Error> {
    let flights = Flights::every_start(agents.len(), setup.world.starts.len());
    let flown = rollout.fly(&setup.world, &pilots(agents, true, 0x8000_0000 | trial as u32), &flights)?;
    Ok(evaluation_metrics(setup, agents, trial, flown.episodes))
}

/// The metrics rows of evaluation flights (in the order (start, agent)).
fn evaluation_metrics(setup: &Setup, agents: &[Agent], trial: usize, eps: Vec<Episode>) -> (Vec<TrialMetrics>, Vec<Episode>) {
    let p = agents.len();
    let rows = eps
        .iter()
        .enumerate()
        .map(|(i, ep)| {
            let a = &agents[i % p];
            let sc = a.scales();
            let mut m = flight_metrics(setup, &sc, ep, a.index, trial, "eval", i / p);
            let r = rewards(&sc, ep);
            let actions: Vec<usize> = ep.steps.iter().map(|s| s.action).collect();
            let end_value = ep.end.terminal().then_some(a.terminal_value);
            let (_, xi) = qlambda::bellman_errors(sc.gamma, &r, &actions, &q_rows(ep), end_value, a.cfg.learning.xi_floor);
            learner_metrics(&mut m, &xi, &r, ep, trial);
            m
        })
        .collect();
    (rows, eps)
}

/// Flies a baseline from every start. The flights of a hold-trim or proportional pilot depend
/// only on the starts, the task, the cost, the tableau and γ (shaping), so they are flown once
/// per setup and those settings and reused (an evaluation per sweep member asks again and
/// again); the metrics are recomputed under the setup's current reward scale.
pub fn baseline(setup: &Setup, pilots: &Pilots, name: &str) -> (Vec<TrialMetrics>, Vec<Episode>) {
    let c = &setup.cfg;
    let key = match pilots {
        Pilots::HoldTrim => Some("noop".to_string()),
        Pilots::Proportional(g) => Some(format!("p {g:?}")),
        Pilots::Nets { .. } => None,
    }
    .map(|p| format!("{name}|{p}|{:?}|{:?}|{:?}|{}", c.task, c.cost, c.policy, c.learning.gamma));
    let cached = key.as_ref().and_then(|k| setup.baseline_flights.lock().ok()?.get(k).cloned());
    let eps: Vec<Episode> = match cached {
        Some(eps) => eps.as_ref().clone(),
        None => {
            let eps = cpu::fly(&setup.world, pilots, &Flights::from_each_start(setup.world.starts.len()));
            if let (Some(k), Ok(mut m)) = (key, setup.baseline_flights.lock()) {
                m.insert(k, Arc::new(eps.clone()));
            }
            eps
        }
    };
    let sc = setup.scales();
    let rows = eps.iter().enumerate().map(|(i, ep)| flight_metrics(setup, &sc, ep, 0, 0, name, i)).collect();
    (rows, eps)
}
