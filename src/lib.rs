//! ftma: flight-test maneuvering agents trained on JSBSim-format aircraft.
//!
//! The library holds everything the `ftma` binary does, so tests and benchmarks use the same
//! code paths: the JSBSim aircraft loader and model IR ([`fdm`]), the batched CPU executor,
//! trim and initial conditions, and the command implementations ([`commands`]).

pub mod agent;
pub mod backend;
pub mod cli;
pub mod commands;
pub mod error;
pub mod fdm;
pub mod log;
pub mod report;
pub mod rng;
pub mod sweep;
pub mod task;
pub mod train;

pub use error::{Error, Result};
