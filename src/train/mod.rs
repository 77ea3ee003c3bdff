//! Training a population, from a resolved configuration to a run directory: the fixed
//! set-up of a run ([`setup`]: configuration, the task's world, scales, teacher flights), the
//! agents ([`agent`]), a training trial ([`trial`]: fly on the run's executor, then
//! [`learn`]: Q(λ) replay and the GA), evaluation and baselines ([`evaluate`]), scoring
//! ([`returns`], [`metrics`], TensorBoard [`scalars`]), the whole run ([`run`]) with its
//! progress, checkpoints, provenance (`meta.json`), output directory and trajectory CSVs,
//! and the evolution-strategy alternative to Q(λ) ([`es`], started by [`imitate`]).

pub mod agent;
pub mod checkpoint;
pub mod envelope;
pub mod es;
pub mod evaluate;
pub mod grid;
pub mod imitate;
pub mod learn;
pub mod meta;
pub mod metrics;
pub mod metrics_writer;
pub mod out_dir;
pub mod outcome;
pub mod pbt;
pub mod pqn;
pub mod progress;
pub mod returns;
pub mod run;
pub mod scalars;
pub mod setup;
pub mod trajectory;
pub mod trial;

pub use agent::Agent;
pub use run::{train, Reporting};
pub use setup::Setup;
