//! One training trial of a population: every agent flies from the nominal start on the
//! run's executor (one batch, one dispatch on a GPU), then each replays its own trial and
//! runs a GA generation, agents in parallel on CPU threads; with where the time went. A
//! batch-learner population (`learning.algorithm = "pqn"`) goes to `train::pqn` instead.

use crate::backend::{Episode, Flights, Rollout};
use crate::config::Algorithm;
use crate::error::Error;
use crate::train::agent::{pilots, Agent};
use crate::train::learn::{learn, GA_NS, LEARN_NS};
use crate::train::metrics::TrialMetrics;
use crate::train::returns::{flight_metrics, learner_metrics, rewards};
use crate::train::setup::Setup;
use rayon::prelude::*;

pub use crate::train::outcome::{TrialOutcome, TrialTiming};

/// Flies one training trial for every agent on `rollout`, then replays and evolves each.
/// Each flight's model random numbers are keyed on its agent's index (so a sweep member
/// draws its own wherever it is packed).
pub fn train_trial(setup: &Setup, agents: &mut [Agent], rollout: &mut dyn Rollout, trial: usize) -> Result<TrialOutcome, Error> {
    if agents.first().is_some_and(|a| a.cfg.learning.algorithm == Algorithm::Pqn) {
        return crate::train::pqn::train_trial(setup, agents, rollout, trial);
    }
    let t0 = std::time::Instant::now();
    let mut flights = Flights::one_each(agents.len());
    flights.instance_of = Some(agents.iter().map(|a| (a.index & 0xff_ffff) as u32).collect());
    let flown = rollout.fly(&setup.world, &pilots(agents, false, trial as u32), &flights)?;
    Ok(learn_population(setup, agents, flown.episodes, trial, t0, flown.transfer_s))
}

/// Replays and evolves every agent on its episode (after the rollout that began at `t0`).
fn learn_population(
    setup: &Setup,
    agents: &mut [Agent],
    episodes: Vec<Episode>,
    trial: usize,
    t0: std::time::Instant,
    transfer_s: f64,
) -> TrialOutcome {
    use std::sync::atomic::Ordering;
    let t1 = std::time::Instant::now();
    let (learn0, ga0) = (LEARN_NS.load(Ordering::Relaxed), GA_NS.load(Ordering::Relaxed));
    let rows: Vec<TrialMetrics> = agents
        .par_iter_mut()
        .zip(episodes.par_iter())
        .map(|(a, ep)| {
            let sc = a.scales();
            let mut m = flight_metrics(setup, &sc, ep, a.index, trial, "train", 0);
            let xi = learn(a, ep, trial, &setup.teacher);
            learner_metrics(&mut m, &xi, &rewards(&sc, ep), ep, trial);
            if m.q_positive {
                a.q_positive_alarms += 1;
            }
            m
        })
        .collect();
    let learn_s = t1.elapsed().as_secs_f64();
    let (learn_ns, ga_ns) = (LEARN_NS.load(Ordering::Relaxed) - learn0, GA_NS.load(Ordering::Relaxed) - ga0);
    let ga_s = if learn_ns > 0 { learn_s * ga_ns as f64 / learn_ns as f64 } else { 0.0 };
    let timing = TrialTiming {
        rollout_s: (t1 - t0).as_secs_f64(),
        learn_s,
        decisions: episodes.iter().map(|e| e.steps.len()).sum(),
        transfer_s,
        replay_s: learn_s - ga_s,
        ga_s,
    };
    TrialOutcome { rows, episodes, batch: vec![], timing }
}
