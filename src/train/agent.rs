//! One agent of a population: its network, GA state, generator and counters under its own
//! configuration (sweep members of one batch may differ in everything but the aircraft and
//! task), and the read-only view an executor flies it by.

use crate::agent::network::QNet;
use crate::agent::pqn::PqnState;
use crate::backend::{NetPilot, Pilots};
use crate::config::Algorithm;
use crate::config::TrainConfig;
use crate::rng::Pcg32;
use crate::task::actions::noop_index;
use crate::task::observation::N;
use crate::train::returns::Scales;
use crate::train::setup::{scales, Setup};
use std::sync::Arc;

/// One agent: its network, GA state and counters.
#[derive(Debug, Clone, PartialEq)]
pub struct Agent {
    pub index: usize,
    /// The agent's own configuration (learning, network, GA, exploration may differ between
    /// agents of one batch; the aircraft and task may not).
    pub cfg: Arc<TrainConfig>,
    /// Reward scale and terminal value under the agent's configuration.
    pub reward_scale: f64,
    pub terminal_value: f64,
    pub net: QNet,
    pub ages: Vec<u32>,
    pub rng: Pcg32,
    pub trials_done: usize,
    pub q_positive_alarms: usize,
    /// The batch learner's state (`learning.algorithm = "pqn"`; none otherwise).
    pub pqn: Option<PqnState>,
}

impl Agent {
    /// A fresh agent under the run's configuration, with its own generator (stream = index).
    pub fn new(index: usize, setup: &Setup) -> Self {
        Self::with_config(index, setup, Arc::new(setup.cfg.clone()))
    }

    /// A fresh agent under its own configuration (seeded by `cfg.seed`, stream = index).
    pub fn with_config(index: usize, setup: &Setup, cfg: Arc<TrainConfig>) -> Self {
        let c = &cfg.network;
        let mut rng = Pcg32::new(cfg.seed, index as u64 + 1);
        let mut net = QNet::new(N, c.hidden, setup.world.tableau.len(), c.p_connect as f32, c.output_bias, &mut rng);
        if let (Some(k), true) = (noop_index(&setup.world.tableau), c.output_bias) {
            net.w2[k * (c.hidden + 1) + c.hidden] += c.init_noop_bias as f32;
        }
        net.layer_norm = c.layer_norm;
        let pqn = (cfg.learning.algorithm == Algorithm::Pqn)
            .then(|| PqnState::new(&net, cfg.pqn.dueling.then_some(cfg.pqn.advantage_scale as f32)));
        let (reward_scale, terminal_value) = scales(&cfg);
        Agent { index, ages: vec![0; c.hidden], net, rng, trials_done: 0, q_positive_alarms: 0, reward_scale, terminal_value, cfg, pqn }
    }
}

impl Agent {
    /// The agent's scales.
    pub fn scales(&self) -> Scales {
        Scales { reward_scale: self.reward_scale, terminal_value: self.terminal_value, gamma: self.cfg.learning.gamma }
    }

    /// How an executor flies this agent: its network and exploration settings.
    pub fn pilot(&self) -> NetPilot<'_> {
        let p = &self.cfg.policy;
        NetPilot {
            net: &self.net,
            seed: self.cfg.seed as u32,
            index: self.index as u32,
            epsilon: p.epsilon as f32,
            eval_epsilon: p.eval_epsilon as f32,
            explore_hold: p.explore_hold,
        }
    }
}

/// `agents` as pilots: ε of training, or of evaluation when `eval`; `trial` keys the draws.
pub fn pilots(agents: &[Agent], eval: bool, trial: u32) -> Pilots<'_> {
    Pilots::Nets { nets: agents.iter().map(Agent::pilot).collect(), eval, trial }
}
