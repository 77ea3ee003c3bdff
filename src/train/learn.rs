//! The learner of one agent after its trial: backward Q(λ) replay of the trial (and of any
//! teacher lessons, with the optional large-margin term), then a GA generation over the
//! hidden nodes with fitness from the trial's Bellman errors.

use crate::agent::ga::{self, FitnessSum};
use crate::agent::policy;
use crate::agent::qlambda::{self, Method};
use crate::backend::Episode;
use crate::config::Targets;
use crate::train::agent::Agent;
use crate::train::returns::{q_rows, rewards};

/// Thread-time spent in [`learn`] and in its GA generation (ns), for the time split.
pub(crate) static LEARN_NS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
pub(crate) static GA_NS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

/// Backward replay of one flight (the agent's own trial or a teacher lesson): λ-return
/// targets from `q` (Q-values per step and of the final state, as valued when the replay
/// starts, unless fresh targets are configured), then per-sample gradient steps from the last
/// step to the first.
fn replay(agent: &mut Agent, ep: &Episode, r: &[f64], q: &[Vec<f64>], end_value: Option<f64>) {
    let cfg = agent.cfg.clone();
    let (gamma, lambda) = (cfg.learning.gamma, cfg.learning.lambda);
    let actions: Vec<usize> = ep.steps.iter().map(|s| s.action).collect();
    let (eta, mom) = (cfg.network.learning_rate as f32, cfg.network.momentum as f32);
    let alpha = cfg.learning.advantage_alpha;
    let gap = |q: &[f64], a: usize| q.iter().copied().fold(f64::NEG_INFINITY, f64::max) - q[a];
    let t_len = ep.steps.len();
    for _ in 0..cfg.learning.replay_passes {
        if cfg.network.targets == Targets::Fresh {
            let max = |v: &[f32]| v.iter().copied().fold(f32::NEG_INFINITY, f32::max) as f64;
            let mut g_next = 0.0;
            for t in (0..t_len).rev() {
                let g = if t + 1 == t_len {
                    r[t] + gamma * end_value.unwrap_or_else(|| max(&agent.net.forward(&ep.final_x).q))
                } else {
                    let qn = agent.net.forward(&ep.steps[t + 1].x).q;
                    let (lam, v) = match cfg.learning.method {
                        Method::Peng => (lambda, max(&qn)),
                        Method::Watkins => (if actions[t + 1] == policy::greedy(&qn) { lambda } else { 0.0 }, max(&qn)),
                        Method::Sarsa => (lambda, qn[actions[t + 1]] as f64),
                    };
                    r[t] + gamma * ((1.0 - lam) * v + lam * g_next)
                };
                let target = if alpha > 0.0 {
                    let qt: Vec<f64> = agent.net.forward(&ep.steps[t].x).q.iter().map(|v| *v as f64).collect();
                    g - alpha * gap(&qt, actions[t])
                } else {
                    g
                };
                agent.net.train(&ep.steps[t].x, actions[t], target as f32, eta, mom);
                g_next = g;
            }
        } else {
            let g = qlambda::targets(cfg.learning.method, gamma, lambda, r, &actions, q, end_value);
            for t in (0..t_len).rev() {
                let target = if alpha > 0.0 { g[t] - alpha * gap(&q[t], actions[t]) } else { g[t] };
                agent.net.train(&ep.steps[t].x, actions[t], target as f32, eta, mom);
            }
        }
    }
}

/// Replays an agent's trial backward with Q(λ) (and any teacher lessons), then runs a GA
/// generation. Returns the ξ of every step (with the Q-values of the trial).
pub fn learn(agent: &mut Agent, ep: &Episode, trial: usize, teacher: &[Episode]) -> Vec<f64> {
    let started = std::time::Instant::now();
    let xi = learn_inner(agent, ep, trial, teacher);
    LEARN_NS.fetch_add(started.elapsed().as_nanos() as u64, std::sync::atomic::Ordering::Relaxed);
    xi
}

fn learn_inner(agent: &mut Agent, ep: &Episode, trial: usize, teacher: &[Episode]) -> Vec<f64> {
    let cfg = agent.cfg.clone();
    let gamma = cfg.learning.gamma;
    let r = rewards(&agent.scales(), ep);
    let actions: Vec<usize> = ep.steps.iter().map(|s| s.action).collect();
    let q = q_rows(ep);
    let end_value = ep.end.terminal().then_some(agent.terminal_value);
    let (_, xi) = qlambda::bellman_errors(gamma, &r, &actions, &q, end_value, cfg.learning.xi_floor);
    let mut fit = FitnessSum::new(agent.net.hidden);
    for (s, x) in ep.steps.iter().zip(&xi) {
        fit.add(&s.hidden, *x);
    }
    if !cfg.network.momentum_across_trials {
        agent.net.reset_momentum();
    }
    replay(agent, ep, &r, &q, end_value);
    if cfg.learning.teacher_lessons > 0 && !teacher.is_empty() {
        for j in 0..cfg.learning.teacher_lessons {
            let lesson = &teacher[(trial * cfg.learning.teacher_lessons + j) % teacher.len()];
            let lr = rewards(&agent.scales(), lesson);
            // The teacher's states valued by the agent's network as it is now.
            let lq: Vec<Vec<f64>> = lesson
                .steps
                .iter()
                .map(|s| &s.x)
                .chain(std::iter::once(&lesson.final_x))
                .map(|x| agent.net.forward(x).q.iter().map(|v| *v as f64).collect())
                .collect();
            let lend = lesson.end.terminal().then_some(agent.terminal_value);
            replay(agent, lesson, &lr, &lq, lend);
            let m = cfg.learning.teacher_margin as f32;
            if m > 0.0 {
                let (eta, mom) = (cfg.network.learning_rate as f32, cfg.network.momentum as f32);
                for s in lesson.steps.iter().rev() {
                    let q = agent.net.forward(&s.x).q;
                    for (a, qa) in q.iter().enumerate() {
                        if a != s.action && *qa > q[s.action] - m {
                            agent.net.train(&s.x, a, q[s.action] - m, eta, mom);
                        }
                    }
                }
            }
        }
    }
    agent.trials_done = trial + 1;
    if cfg.ga.enabled && cfg.ga.every_trials > 0 && (trial + 1).is_multiple_of(cfg.ga.every_trials as usize) {
        let ga_started = std::time::Instant::now();
        let fitness = fit.fitness(&agent.net);
        let mut rng = agent.rng.clone();
        ga::generation(&mut agent.net, &fitness, &mut agent.ages, &cfg.ga, &mut rng);
        agent.rng = rng;
        GA_NS.fetch_add(ga_started.elapsed().as_nanos() as u64, std::sync::atomic::Ordering::Relaxed);
    }
    xi
}
