//! A training trial of the batch learner (`learning.algorithm = "pqn"`): every agent flies
//! `pqn.flights` flights in one batch on the run's executor (the first greedy from the
//! nominal start, the others ε-greedy from training starts, ε on its schedule), then each
//! agent (in parallel on CPU threads) forms λ-return targets over its flights and takes
//! minibatch Adam steps (`agent::pqn`), with a GA generation over the hidden nodes when
//! `ga.enabled`.

use crate::agent::adam::AdamParams;
use crate::agent::ga::{self, FitnessSum};
use crate::agent::pqn::{self, Munchausen, Sample, TargetParams, UpdateParams};
use crate::agent::qlambda;
use crate::backend::{Episode, Flights, NetPilot, Pilots, Rollout};
use crate::error::Error;
use crate::rng::Below;
use crate::task::termination::End;
use crate::train::agent::Agent;
use crate::train::envelope::draw_target;
use crate::train::metrics::TrialMetrics;
pub use crate::train::outcome::BatchRow;
use crate::train::outcome::{TrialOutcome, TrialTiming};
use crate::train::returns::{flight_metrics, learner_metrics, q_rows, rewards};
use crate::train::setup::Setup;
use rand::Rng;
use rayon::prelude::*;

/// The flight index a pilot's ε-greedy draws are keyed on (agent's index × 4096 + flight).
fn draw_index(agent: usize, flight: usize) -> u32 {
    (agent as u32).wrapping_mul(4096).wrapping_add(flight as u32)
}

/// Flies one batch-learner trial for every agent on `rollout`, then updates each.
pub fn train_trial(setup: &Setup, agents: &mut [Agent], rollout: &mut dyn Rollout, trial: usize) -> Result<TrialOutcome, Error> {
    let t0 = std::time::Instant::now();
    let world = setup
        .train_world
        .as_ref()
        .ok_or_else(|| Error::Config("learning.algorithm = \"pqn\" needs the training starts of its setup".into()))?;
    let n_starts = world.starts.len();
    let mut flights = Flights { start_of: vec![], pilot_of: vec![], instance_of: Some(vec![]) };
    // (agent, draw index, ε, exploratory hold) of each flight.
    let mut plan: Vec<(usize, u32, f32, usize)> = vec![];
    let mut counts = Vec::with_capacity(agents.len());
    // With an envelope, every flight's own (start, targets) pair: the world flown is then
    // one start per flight.
    let enveloped = agents.iter().any(|a| a.cfg.envelope.enabled);
    let mut pairs: Vec<(usize, [f64; 2])> = vec![];
    for (ai, a) in agents.iter_mut().enumerate() {
        let c = &a.cfg.pqn;
        let eps = c.epsilon(trial, a.cfg.trials) as f32;
        for k in 0..c.flights {
            let start = if k == 0 || n_starts < 2 { 0 } else { 1 + a.rng.sample(Below(n_starts as u32 - 1)) };
            if enveloped {
                let target = if k > 0 && a.cfg.envelope.enabled {
                    draw_target(&mut a.rng, &world.starts[start], &a.cfg.envelope)
                } else {
                    world.targets[start]
                };
                pairs.push((start, target));
            }
            flights.start_of.push(start);
            flights.pilot_of.push(plan.len());
            let id = draw_index(a.index, k);
            flights.instance_of.as_mut().expect("set above").push(id & 0xff_ffff);
            let (e, hold) = if k == 0 { (a.cfg.policy.eval_epsilon as f32, 1) } else { (eps, a.cfg.policy.explore_hold) };
            plan.push((ai, id, e, hold));
        }
        counts.push(c.flights);
    }
    let pilots: Vec<NetPilot> =
        plan.iter().map(|&(ai, id, epsilon, explore_hold)| NetPilot { index: id, epsilon, explore_hold, ..agents[ai].pilot() }).collect();
    let paired;
    let world = if enveloped {
        flights.start_of = (0..pairs.len()).collect();
        let (starts, targets) = pairs.iter().map(|&(s, t)| (world.starts[s].clone(), t)).unzip();
        paired = world.with_pairs(starts, targets);
        &paired
    } else {
        world
    };
    let flown = rollout.fly(world, &Pilots::Nets { nets: pilots, eval: false, trial: trial as u32 }, &flights)?;
    let t1 = std::time::Instant::now();
    let mut per_agent: Vec<Vec<Episode>> = Vec::with_capacity(agents.len());
    let mut it = flown.episodes.into_iter();
    for &c in &counts {
        per_agent.push(it.by_ref().take(c).collect());
    }
    let epsilons: Vec<f64> = agents.iter().map(|a| a.cfg.pqn.epsilon(trial, a.cfg.trials)).collect();
    let done: Vec<(TrialMetrics, BatchRow)> = agents
        .par_iter_mut()
        .zip(per_agent.par_iter())
        .zip(epsilons.par_iter())
        .map(|((a, eps), &e)| learn(setup, a, eps, trial, e))
        .collect();
    let learn_s = t1.elapsed().as_secs_f64();
    let decisions = per_agent.iter().flatten().map(|e| e.steps.len()).sum();
    let (rows, batch): (Vec<TrialMetrics>, Vec<BatchRow>) = done.into_iter().unzip();
    let episodes = per_agent.into_iter().filter_map(|mut v| (!v.is_empty()).then(|| v.swap_remove(0))).collect();
    let timing =
        TrialTiming { rollout_s: (t1 - t0).as_secs_f64(), learn_s, decisions, transfer_s: flown.transfer_s, replay_s: learn_s, ga_s: 0.0 };
    Ok(TrialOutcome { rows, episodes, batch, timing })
}

/// One agent's update from its batch `eps` (the greedy flight first).
fn learn(setup: &Setup, a: &mut Agent, eps: &[Episode], trial: usize, epsilon: f64) -> (TrialMetrics, BatchRow) {
    let cfg = a.cfg.clone();
    let c = &cfg.pqn;
    let sc = a.scales();
    let tp = TargetParams {
        gamma: cfg.learning.gamma,
        lambda: cfg.learning.lambda,
        munchausen: (c.munchausen_alpha > 0.0).then_some(Munchausen {
            alpha: c.munchausen_alpha,
            tau: c.munchausen_tau,
            clip: c.munchausen_clip,
        }),
        advantage_alpha: cfg.learning.advantage_alpha,
    };
    let mut fit = FitnessSum::new(a.net.hidden);
    let mut samples: Vec<Sample> = Vec::with_capacity(eps.iter().map(|e| e.steps.len()).sum());
    let mut row = None;
    let mut spread = (0.0, 0usize);
    for (k, ep) in eps.iter().enumerate() {
        let r = rewards(&sc, ep);
        let actions: Vec<usize> = ep.steps.iter().map(|s| s.action).collect();
        // The executor's Q-values are the network's as it is now (it has not changed since).
        let q: Vec<Vec<f32>> = ep.steps.iter().map(|s| s.q.clone()).chain(std::iter::once(ep.final_q.clone())).collect();
        let end_value = ep.end.terminal().then_some(a.terminal_value);
        let g = pqn::targets(&tp, &q, &actions, &r, end_value);
        if k == 0 || cfg.ga.enabled {
            let (_, xi) = qlambda::bellman_errors(sc.gamma, &r, &actions, &q_rows(ep), end_value, cfg.learning.xi_floor);
            if k == 0 {
                let mut m = flight_metrics(setup, &sc, ep, a.index, trial, "train", 0);
                learner_metrics(&mut m, &xi, &r, ep, trial);
                row = Some(m);
            }
            for (s, x) in ep.steps.iter().zip(&xi) {
                fit.add(&s.hidden, *x);
            }
        }
        for (s, t) in ep.steps.iter().zip(&g) {
            let hi = s.q.iter().copied().fold(f32::NEG_INFINITY, f32::max);
            let lo = s.q.iter().copied().fold(f32::INFINITY, f32::min);
            spread = (spread.0 + (hi - lo) as f64, spread.1 + 1);
            samples.push(Sample { x: &s.x, action: s.action, target: *t as f32 });
        }
    }
    let up = UpdateParams {
        epochs: c.epochs,
        minibatch: c.minibatch,
        adam: AdamParams::new(c.learning_rate_at(trial, cfg.trials) as f32),
        max_grad_norm: c.max_grad_norm as f32,
    };
    let mut rng = a.rng.clone();
    let state = a.pqn.get_or_insert_with(|| pqn::PqnState::new(&a.net, c.dueling.then_some(c.advantage_scale as f32)));
    let stats = pqn::update(&mut a.net, state, &samples, &up, &mut rng);
    if cfg.ga.enabled && cfg.ga.every_trials > 0 && (trial + 1).is_multiple_of(cfg.ga.every_trials as usize) {
        let fitness = fit.fitness(&a.net);
        for j in ga::generation(&mut a.net, &fitness, &mut a.ages, &cfg.ga, &mut rng) {
            state.node_replaced(&a.net, j);
        }
        if let Some(h) = &state.head {
            h.fold(&mut a.net);
        }
    }
    a.rng = rng;
    a.trials_done = trial + 1;
    let mut row = row.unwrap_or_else(|| flight_metrics(setup, &sc, &eps[0], a.index, trial, "train", 0));
    if row.q_positive {
        a.q_positive_alarms += 1;
    }
    row.explore_fraction = epsilon;
    let explore: Vec<TrialMetrics> = eps.iter().skip(1).map(|ep| flight_metrics(setup, &sc, ep, a.index, trial, "train", 0)).collect();
    let nf = explore.len().max(1) as f64;
    let batch = BatchRow {
        agent: a.index,
        trial,
        flights: eps.len(),
        epsilon,
        explore_captured_fraction: explore.iter().filter(|m| m.captured).count() as f64 / nf,
        explore_crash_fraction: eps.iter().skip(1).filter(|e| e.end != End::TimeLimit).count() as f64 / nf,
        explore_return_mean: explore.iter().map(|m| m.mc_return).sum::<f64>() / nf,
        greedy_return: row.mc_return,
        greedy_captured: row.captured,
        loss: stats.loss,
        grad_norm: stats.grad_norm,
        updates: stats.steps,
        q_spread_mean: spread.0 / spread.1.max(1) as f64,
    };
    (row, batch)
}
