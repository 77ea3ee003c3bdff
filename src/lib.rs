//! ftma: flight-test maneuvering agents trained on JSBSim-format aircraft.
//!
//! The library holds everything the `ftma` binary does, so tests and benchmarks use the same
//! code paths. Its modules are layers that follow the data path, each importing only from
//! those before it in this list (ARCHITECTURE.md draws them; `tests/it/layers.rs` checks it):
//!
//! - [`error`], [`rng`], [`stats`], [`host`]: the error type, counter-based and seeded random
//!   numbers, sample statistics, the machine (threads, CPU model);
//! - [`log`]: stderr messages and progress; [`store`]: atomic files and TensorBoard records;
//! - [`fdm`]: JSBSim aircraft → model IR → the batched CPU executor, trim and starts;
//! - [`task`]: the maneuver (observation, cost, ends, controls, baselines) and the
//!   [`task::World`] an executor flies;
//! - [`agent`]: the Q-network, Q(λ), the GA and ε-greedy;
//! - [`config`]: the training configuration and its layers;
//! - [`backend`]: the executors behind one [`backend::Rollout`] seam (CPU, GPU);
//! - [`train`]: set-up, trials, learning, evaluation, a whole run; [`sweep`]: many runs;
//! - [`report`]: figures and tracks; [`cli`] and [`commands`]: the binary's flags and commands.
//!
//! # The front door
//!
//! What a user of the crate needs is re-exported here: load an aircraft ([`load_aircraft`]),
//! fly a [`Batch`] of it frame by frame ([`Batch::run`]), start it trimmed ([`start`]),
//! resolve a [`TrainConfig`] and [`train`] it, and evaluate trained agents ([`evaluate`]).
//! The examples use the project's own X-31A-class aircraft, which needs no JSBSim install.
//!
//! Load an aircraft and fly 60 frames (0.5 s at JSBSim's 120 Hz) of two instances:
//!
//! ```
//! use std::sync::Arc;
//! let model = Arc::new(ftma::load_aircraft("configs/aircraft/x31a/x31a.xml", None)?);
//! let mut batch = ftma::Batch::new(model, 2);
//! batch.run(60, ftma::Mode::RUN);
//! assert_eq!(batch.n, 2);
//! # Ok::<(), ftma::Error>(())
//! ```
//!
//! Trim it at 8,000 ft and Mach 0.6 (the seed paper's start):
//!
//! ```
//! use ftma::{InitialCondition, Speed, Start};
//! use std::sync::Arc;
//! let model = Arc::new(ftma::load_aircraft("configs/aircraft/x31a/x31a.xml", None)?);
//! let (batch, trim) = ftma::start(model, &Start::trimmed(InitialCondition::new(8000.0, Speed::Mach(0.6))))?;
//! let trim = trim.expect("a trim was asked for");
//! assert!(trim.alpha_deg > 0.0 && trim.alpha_deg < 15.0);
//! assert!((batch.get(ftma::fdm::props::b::MACH, 0) - 0.6).abs() < 1e-3);
//! # Ok::<(), ftma::Error>(())
//! ```
//!
//! Train one agent for two short trials on the CPU executor, then evaluate it again:
//!
//! ```
//! use ftma::{Backend, Reporting, TrainConfig};
//! let sets = ["agents=1", "trials=2", "task.trial_seconds=3", "eval.perturbed=0"].map(String::from);
//! let cfg = TrainConfig::resolve(None, &sets)?;
//! let summary = ftma::train(cfg.clone(), None, &Reporting::new(true), &Backend::Cpu)?;
//! assert_eq!((summary.agents, summary.trials, summary.eval_flights), (1, 2, 1));
//!
//! let setup = ftma::Setup::new(cfg)?;
//! let agents = vec![ftma::Agent::new(0, &setup)];
//! let (rows, episodes) = ftma::evaluate(&setup, &agents, 0, Backend::Cpu.rollout().as_mut())?;
//! assert_eq!(rows.len(), episodes.len());
//! # Ok::<(), ftma::Error>(())
//! ```

pub mod agent;
pub mod backend;
pub mod cli;
pub mod commands;
pub mod config;
pub mod error;
pub mod fdm;
pub mod hash;
pub mod host;
pub mod log;
pub mod report;
pub mod rng;
pub mod stats;
pub mod store;
pub mod sweep;
pub mod task;
pub mod train;

pub use backend::{Backend, Rollout};
pub use config::TrainConfig;
pub use error::{Error, Result};
pub use fdm::cpu::{Batch, Mode, DT};
pub use fdm::ic::{InitialCondition, Speed};
pub use fdm::ir::Model;
pub use fdm::jsbsim::load as load_aircraft;
pub use fdm::start::{start, Start};
pub use fdm::trim::{TrimMode, TrimResult};
pub use train::evaluate::evaluate;
pub use train::{train, Agent, Reporting, Setup};
