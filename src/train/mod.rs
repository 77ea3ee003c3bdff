//! Training a population: the configuration ([`config`]), the trainer that flies P agents'
//! trials together and replays them ([`trainer`]), per-trial metrics ([`metrics`]),
//! checkpoints ([`checkpoint`]), evaluation ([`eval`]) and the evolution-strategy
//! alternative to Q(λ) ([`es`]).

pub mod checkpoint;
pub mod config;
pub mod es;
pub mod eval;
pub mod imitate;
pub mod meta;
pub mod metrics;
pub mod out_dir;
pub mod params_json;
pub mod progress;
pub mod run;
pub mod trainer;
