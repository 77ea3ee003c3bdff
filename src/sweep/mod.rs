//! Hyperparameter sweeps: a TOML spec ([`spec`]) expanded into members with stable ids
//! ([`plan`]), split across scheduler array tasks ([`shard`]), run with members packed into
//! shared population batches ([`runner`], [`batch`]; evolution-strategy members alone:
//! [`es_member`]) and resumable after any interruption ([`state`]; [`time_budget`] stops a
//! run like SIGTERM), each member's directory ([`member`]) ending with its evaluation
//! ([`finish`]); [`status`] says where a sweep stands and [`collect`] writes results.csv.
//! Layout of a sweep directory:
//!
//! ```text
//! DIR/sweep.toml            the spec, as run
//! DIR/members.jsonl         the plan: {position, id, agent, point, repeat, seed, overrides}
//! DIR/members/<id>/         one member (one agent): config.toml, member.json, meta.json,
//!                           metrics.jsonl, metrics.csv, trajectories/, checkpoints/,
//!                           summary.json, state.safetensors (while in progress),
//!                           result.json (written last, atomically)
//! DIR/results.csv           from `ftma sweep collect`
//! DIR/locks/<id>.lock       a member's lock, held by the runner training it (OS advisory)
//! ```

pub mod batch;
pub mod collect;
pub mod es_member;
pub mod finish;
pub mod member;
pub mod options;
pub mod plan;
pub mod runner;
pub mod shard;
pub mod spec;
pub mod state;
pub mod status;
pub mod time_budget;
