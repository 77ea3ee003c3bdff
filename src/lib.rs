//! ftma: flight-test maneuvering agents trained on JSBSim-format aircraft.
//!
//! The library holds everything the `ftma` binary does, so tests and benchmarks use the same
//! code paths. Its modules are layers that follow the data path, each importing only from
//! those above it in this list (ARCHITECTURE.md draws them):
//!
//! - [`error`], [`rng`], [`stats`], [`host`]: the error type, counter-based and seeded random
//!   numbers, sample statistics, the machine (threads, CPU model);
//! - [`log`]: stderr messages and progress; [`store`]: atomic files and TensorBoard records;
//! - [`fdm`]: JSBSim aircraft → model IR → the batched CPU executor, trim and starts;
//! - [`task`]: the maneuver (observation, cost, ends, controls, baselines) and the [`task::World`]
//!   an executor flies;
//! - [`agent`]: the Q-network, Q(λ), the GA and ε-greedy;
//! - [`config`]: the training configuration and its layers;
//! - [`backend`]: the executors behind one [`backend::Rollout`] seam (CPU, GPU);
//! - [`train`]: set-up, trials, learning, evaluation, a whole run; [`sweep`]: many runs;
//! - [`report`]: figures and tracks; [`commands`] and [`cli`]: the binary's commands and flags.

pub mod agent;
pub mod backend;
pub mod cli;
pub mod commands;
pub mod config;
pub mod error;
pub mod fdm;
pub mod host;
pub mod log;
pub mod report;
pub mod rng;
pub mod stats;
pub mod store;
pub mod sweep;
pub mod task;
pub mod train;

pub use error::{Error, Result};
