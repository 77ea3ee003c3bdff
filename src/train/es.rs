//! Evolution strategies on the Q-network's weights (Salimans et al. 2017, "Evolution
//! Strategies as a Scalable Alternative to Reinforcement Learning"): an alternative learning
//! rule for the same agent (network, inputs, action tableau, greedy action selection), for the
//! project's best preset. Each generation perturbs the weights with antithetic Gaussian noise,
//! flies every candidate from the same starts (one batch), ranks the discounted returns and
//! moves the weights along the rank-weighted noise with Adam. Every seed is an independent
//! search; all seeds' candidates share one batch.

use crate::agent::network::QNet;
use crate::backend::cpu;
use crate::backend::{Episode, Flights, Pilots, Rollout};
use crate::config::{EsConfig, EsFitness, TrainConfig};
use crate::error::Error;
use crate::rng::{Below, BoxMuller, Pcg32, Span};
use crate::stats::median;
use crate::task::World;
use crate::train::agent::{pilots, Agent};
use crate::train::metrics::TrialMetrics;
use crate::train::returns::{flight_metrics, rewards, Scales};
use crate::train::setup::{trimmed_state, world_of, Setup};
use rand::Rng;
use std::sync::Arc;

/// Indices of the trainable weights: the connected input weights and all output weights.
fn params(net: &QNet) -> Vec<f32> {
    let mut v: Vec<f32> = net.w1.iter().zip(&net.mask).filter(|(_, m)| **m).map(|(w, _)| *w).collect();
    v.extend_from_slice(&net.w2);
    v
}

fn set_params(net: &mut QNet, p: &[f32]) {
    let mut k = 0;
    for (w, m) in net.w1.iter_mut().zip(&net.mask) {
        if *m {
            *w = p[k];
            k += 1;
        }
    }
    net.w2.copy_from_slice(&p[k..]);
}

/// A candidate's score on one flight (higher is better); see [`EsConfig::fitness`] and
/// [`EsConfig::capture_bonus`].
fn fitness(setup: &Setup, sc: &Scales, ep: &Episode, es: &EsConfig, n_steps: usize) -> f64 {
    let m = flight_metrics(setup, sc, ep, 0, 0, "es", 0);
    let t = &setup.cfg.task;
    let inside =
        m.final_abs_dh_ft < es.capture_fraction * t.capture_altitude_ft && m.final_abs_dmach < es.capture_fraction * t.capture_mach;
    let bonus = if m.captured && inside { es.capture_bonus } else { 0.0 };
    if es.fitness == EsFitness::Return {
        return m.mc_return + bonus;
    }
    let r = rewards(sc, ep);
    let missing = n_steps.saturating_sub(r.len()) as f64;
    let crash_rate = if ep.end.terminal() { sc.terminal_value * (1.0 - sc.gamma) } else { 0.0 };
    (r.iter().sum::<f64>() + missing * crash_rate) / n_steps.max(1) as f64 + bonus
}

/// Starts every search from a network that imitates the proportional controller (DAgger
/// from the training starts), printing the agreement and captures of each round.
fn imitate_teacher(
    setup: &Setup,
    cfg: &TrainConfig,
    searches: &mut [Search],
    pool: &World,
    rollout: &mut dyn Rollout,
    quiet: bool,
) -> Result<(), Error> {
    use crate::train::imitate::{self, Fit};
    use rayon::prelude::*;
    let es = &cfg.es;
    let teacher = cpu::fly(pool, &Pilots::Proportional(cfg.baseline), &Flights::from_each_start(pool.starts.len()));
    let base: Vec<imitate::Example> = teacher.iter().flat_map(|ep| imitate::label(setup, ep)).collect();
    let mut data: Vec<Vec<imitate::Example>> = vec![base; searches.len()];
    let settings = Fit { epochs: es.imitate_epochs, learning_rate: es.imitate_learning_rate as f32, temperature: 0.1, minibatch: 64 };
    let n = pool.starts.len();
    for round in 0..es.imitate_rounds {
        searches.par_iter_mut().zip(&data).for_each(|(s, d)| {
            imitate::fit(&mut s.agent.net, d, &settings, &mut s.state.rng);
        });
        let agents: Vec<Agent> = searches.iter().map(|s| s.agent.clone()).collect();
        let start_of: Vec<usize> = (0..agents.len() * n).map(|i| i % n).collect();
        let agent_of: Vec<usize> = (0..agents.len() * n).map(|i| i / n).collect();
        let flights = fly_greedy(rollout, pool, &agents, Flights { start_of, pilot_of: agent_of, instance_of: None }, 0)?;
        let mut agree = Vec::new();
        let mut captured = 0;
        for (i, ep) in flights.iter().enumerate() {
            let labelled = imitate::label(setup, ep);
            agree.push(imitate::agreement(&agents[i / n].net, &labelled));
            captured += flight_metrics(setup, &agents[i / n].scales(), ep, 0, 0, "imitate", 0).captured as usize;
            data[i / n].extend(labelled);
        }
        if !quiet {
            crate::log::progress(format!(
                "imitation round {}/{}: agreement with the controller on own flights (median) {:.3}, captured {}/{}",
                round + 1,
                es.imitate_rounds,
                median(&agree),
                captured,
                flights.len()
            ));
        }
    }
    for s in searches.iter_mut() {
        s.theta = params(&s.agent.net);
    }
    Ok(())
}

/// Flies `agents` greedily on `rollout`: flight `i` from `pool.starts[start_of[i]]` by
/// `agents[pilot_of[i]]`, with `trial` keying the (unused at ε = 0) draws.
fn fly_greedy(rollout: &mut dyn Rollout, pool: &World, agents: &[Agent], flights: Flights, trial: u32) -> Result<Vec<Episode>, Error> {
    Ok(rollout.fly(pool, &pilots(agents, true, trial), &flights)?.episodes)
}

/// The state of every search after a generation: all a resume needs to go on exactly as
/// an uninterrupted run would (the training starts are drawn again from the seed; the
/// imitation is not rerun).
#[derive(Debug, Clone, PartialEq)]
pub struct EsSnapshot {
    /// Generations done.
    pub generations: usize,
    pub searches: Vec<SearchSnapshot>,
    /// The generator of each generation's training starts.
    pub start_rng: Pcg32,
}

/// One seed's search after a generation: the centre weights (in the network) and the rest
/// of its state.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchSnapshot {
    pub net: QNet,
    pub state: SearchState,
}

/// What a search carries besides its weights: Adam moments and step, noise generator.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchState {
    pub m: Vec<f32>,
    pub v: Vec<f32>,
    pub step: i32,
    pub rng: Pcg32,
}

/// A search to continue: its snapshot and the metrics rows of the generations it holds.
pub struct Resume {
    pub snapshot: EsSnapshot,
    pub rows: Vec<Vec<TrialMetrics>>,
}

/// One seed's search.
struct Search {
    agent: Agent,
    /// The centre weights, as [`params`] of the agent's network.
    theta: Vec<f32>,
    state: SearchState,
}

/// Trains every agent (seed) by evolution strategies for `cfg.trials` generations; returns
/// the trained agents and a metrics row per agent and generation (the centre weights flown
/// greedily from the nominal start).
/// The flights fly on `rollout` (the run's executor).
/// `on_generation` gets each generation's rows and the state after it, and returns whether
/// to go on: false stops after that generation (fewer rows than `cfg.trials` come back).
/// `resume` continues a search from a snapshot (its rows come back first).
pub fn train(
    setup: &Setup,
    cfg: &TrainConfig,
    quiet: bool,
    rollout: &mut dyn Rollout,
    resume: Option<Resume>,
    mut on_generation: impl FnMut(usize, &[TrialMetrics], &EsSnapshot) -> bool,
) -> Result<(Vec<Agent>, Vec<Vec<TrialMetrics>>), Error> {
    let es = &cfg.es;
    es.validate()?;
    let n_steps = cfg.steps_per_trial();
    let mut searches: Vec<Search> = (0..cfg.agents)
        .map(|i| {
            let agent = Agent::with_config(i, setup, Arc::new(cfg.clone()));
            let theta = params(&agent.net);
            let n = theta.len();
            let state = SearchState { m: vec![0.0; n], v: vec![0.0; n], step: 0, rng: Pcg32::new(cfg.seed, 0xe5 + i as u64) };
            Search { agent, theta, state }
        })
        .collect();
    let n_cand = 2 * es.pairs;
    let n_starts = es.starts;
    let mut start_rng = Pcg32::new(cfg.seed, 0x57a7);
    let t = &cfg.task;
    let mut rows_all = Vec::with_capacity(cfg.trials);
    // Perturbed training starts, trimmed once.
    let mut pool = vec![setup.world.starts[0].clone()];
    for _ in 0..8 {
        let alt = t.start_altitude_ft + start_rng.sample(Span(-1.0, 1.0)) as f64 * cfg.eval.spread_altitude_ft;
        let mach = t.start_mach + start_rng.sample(Span(-1.0, 1.0)) as f64 * cfg.eval.spread_mach;
        pool.push(trimmed_state(&setup.world.model, cfg, alt, mach, 0.0)?);
    }
    // The task with the training starts in place of the evaluation ones (same model).
    let pool_world = world_of(cfg, setup.world.model.clone(), pool);
    let pool = &pool_world;
    let first = match resume {
        Some(r) => {
            if r.snapshot.searches.len() != searches.len() || r.rows.len() != r.snapshot.generations {
                return Err(Error::Config("evolution-strategy resume: the snapshot does not fit this configuration".into()));
            }
            for (s, snap) in searches.iter_mut().zip(r.snapshot.searches) {
                if snap.net.w1.len() != s.agent.net.w1.len() || snap.net.w2.len() != s.agent.net.w2.len() {
                    return Err(Error::Config("evolution-strategy resume: the saved network has another shape".into()));
                }
                s.agent.net = snap.net;
                s.theta = params(&s.agent.net);
                s.state = snap.state;
                s.agent.trials_done = r.snapshot.generations;
            }
            start_rng = r.snapshot.start_rng;
            rows_all = r.rows;
            rows_all.len()
        }
        None => {
            if es.imitate_rounds > 0 {
                imitate_teacher(setup, cfg, &mut searches, pool, rollout, quiet)?;
            }
            0
        }
    };
    let total = cfg.agents * n_cand * n_starts;
    let started = std::time::Instant::now();
    for gen in first..cfg.trials {
        // This generation's starts: the nominal one, then random ones from the pool.
        let starts: Vec<usize> = (0..n_starts).map(|k| if k == 0 { 0 } else { 1 + start_rng.sample(Below(8)) }).collect();
        let mut noises: Vec<Vec<Vec<f32>>> = Vec::new();
        let mut cands: Vec<Agent> = Vec::with_capacity(cfg.agents * n_cand);
        for s in &mut searches {
            let n = s.theta.len();
            let mut eps = Vec::with_capacity(es.pairs);
            for _ in 0..es.pairs {
                let e: Vec<f32> = (0..n).map(|_| s.state.rng.sample(BoxMuller)).collect();
                for sign in [1.0f32, -1.0] {
                    let p: Vec<f32> = s.theta.iter().zip(&e).map(|(t, e)| t + sign * es.sigma as f32 * e).collect();
                    let mut a = s.agent.clone();
                    set_params(&mut a.net, &p);
                    cands.push(a);
                }
                eps.push(e);
            }
            noises.push(eps);
        }
        let start_of: Vec<usize> = (0..total).map(|i| starts[i % n_starts]).collect();
        let agent_of: Vec<usize> = (0..total).map(|i| i / n_starts).collect();
        let episodes = fly_greedy(rollout, pool, &cands, Flights { start_of, pilot_of: agent_of, instance_of: None }, gen as u32)?;
        for (si, s) in searches.iter_mut().enumerate() {
            let sc = s.agent.scales();
            let fit: Vec<f64> = (0..n_cand)
                .map(|c| {
                    let base = (si * n_cand + c) * n_starts;
                    (0..n_starts).map(|k| fitness(setup, &sc, &episodes[base + k], es, n_steps)).sum::<f64>() / n_starts as f64
                })
                .collect();
            // Centred ranks in [-0.5, 0.5].
            let mut order: Vec<usize> = (0..n_cand).collect();
            order.sort_by(|&a, &b| fit[a].total_cmp(&fit[b]));
            let mut rank = vec![0.0f32; n_cand];
            for (r, &c) in order.iter().enumerate() {
                rank[c] = r as f32 / (n_cand - 1).max(1) as f32 - 0.5;
            }
            let n = s.theta.len();
            let mut grad = vec![0.0f32; n];
            for (p, e) in noises[si].iter().enumerate() {
                let w = rank[2 * p] - rank[2 * p + 1];
                for (g, ei) in grad.iter_mut().zip(e) {
                    *g += w * ei;
                }
            }
            let scale = 1.0 / (n_cand as f32 * es.sigma as f32);
            s.state.step += 1;
            let (b1, b2, lr) = (0.9f32, 0.999f32, es.learning_rate as f32);
            let (c1, c2) = (1.0 - b1.powi(s.state.step), 1.0 - b2.powi(s.state.step));
            for (((g, t), m), v) in grad.iter().zip(s.theta.iter_mut()).zip(s.state.m.iter_mut()).zip(s.state.v.iter_mut()) {
                let g = g * scale - es.weight_decay as f32 * *t;
                *m = b1 * *m + (1.0 - b1) * g;
                *v = b2 * *v + (1.0 - b2) * g * g;
                *t += lr * (*m / c1) / ((*v / c2).sqrt() + 1e-8);
            }
            set_params(&mut s.agent.net, &s.theta);
            s.agent.trials_done = gen + 1;
        }
        // The centre weights, flown greedily from the nominal start.
        let agents: Vec<Agent> = searches.iter().map(|s| s.agent.clone()).collect();
        let eps = fly_greedy(rollout, pool, &agents, Flights::one_each(cfg.agents), gen as u32)?;
        let rows: Vec<TrialMetrics> = agents
            .iter()
            .zip(&eps)
            .map(|(a, ep)| {
                let mut m = flight_metrics(setup, &a.scales(), ep, a.index, gen, "train", 0);
                m.explore_fraction = 0.0;
                m
            })
            .collect();
        if !quiet && (gen + 1) % (cfg.trials / 20).max(1) == 0 {
            let med = |f: &dyn Fn(&TrialMetrics) -> f64| median(&rows.iter().map(f).collect::<Vec<_>>());
            crate::log::progress(format!(
                "es generation {}/{}: centre return (median) {:.3}, final |dH| {:.0} ft, |dM| {:.4}, {:.0}s",
                gen + 1,
                cfg.trials,
                med(&|m| m.mc_return),
                med(&|m| m.final_abs_dh_ft),
                med(&|m| m.final_abs_dmach),
                started.elapsed().as_secs_f64()
            ));
        }
        let snapshot = EsSnapshot {
            generations: gen + 1,
            searches: searches.iter().map(|s| SearchSnapshot { net: s.agent.net.clone(), state: s.state.clone() }).collect(),
            start_rng: start_rng.clone(),
        };
        let go_on = on_generation(gen, &rows, &snapshot);
        rows_all.push(rows);
        if !go_on {
            break;
        }
    }
    Ok((searches.into_iter().map(|s| s.agent).collect(), rows_all))
}
