//! The training configuration ([`TrainConfig`]): every value documented with its unit and
//! default, resolved in one layer order (defaults < TOML file < `--params-json` < `--set`,
//! see [`layers`]), checked by serde (unknown keys, enum values, types: the error names the
//! key and lists what is allowed) and by [`TrainConfig::validate`] (ranges), and saved next
//! to a run's outputs. Below this layer nothing reads a `TrainConfig`: the task, agent and
//! executors take their own sections or parameter structs.

pub mod envelope;
pub mod es;
pub mod layers;
pub mod memory;
pub mod params_json;
pub mod pbt;
pub mod pqn;
pub mod presets;
pub mod provenance;
mod sections;
mod serves;
mod train_config;

pub use envelope::EnvelopeConfig;
pub use es::{EsConfig, EsFitness};
pub use layers::{Layers, DEFAULT_CONFIG, DEFAULT_PRESET};
pub use pbt::PbtConfig;
pub use pqn::PqnConfig;
pub use sections::{AircraftConfig, Algorithm, EvalConfig, LearningConfig, NetworkConfig, PolicyConfig, Targets};
pub use serves::policy_serves;
pub use train_config::{BackendChoice, TrainConfig};

pub use crate::task::config::{CostConfig, CostKind, ObservationConfig, TaskConfig};
