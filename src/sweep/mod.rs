//! Hyperparameter sweeps: a TOML spec ([`spec`]) expanded into members with stable ids
//! ([`plan`]), split across scheduler array tasks ([`shard`]), run with members packed into
//! shared population batches and resumable after any interruption ([`runner`]), and
//! collected into results.csv ([`collect`]). Layout of a sweep directory:
//!
//! ```text
//! DIR/sweep.toml            the spec, as run
//! DIR/members.jsonl         the plan: {position, id, agent, point, repeat, seed, overrides}
//! DIR/members/<id>/         one member (one agent): config.toml, member.json, meta.json,
//!                           metrics.jsonl, metrics.csv, trajectories/, checkpoints/,
//!                           summary.json, state.safetensors (while in progress),
//!                           result.json (written last, atomically)
//! DIR/results.csv           from `ftma sweep collect`
//! ```

pub mod collect;
pub mod plan;
pub mod runner;
pub mod shard;
pub mod spec;
pub mod status;
pub mod time_budget;
