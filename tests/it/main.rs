//! The integration tests, one crate so the suite links once: the CLI end to end, the JSBSim
//! oracle comparisons, CPU/GPU parity on lavapipe, sweeps, plots, the task's rules and
//! property tests of the parsers on hostile input.

mod common;
mod gpu_support;

mod bad_input;
mod batch_compaction;
mod bench_cli;
mod buoyancy;
mod completions;
mod cosine_gust;
mod electric;
mod envelope;
mod external_reactions;
mod fcs_components;
mod fuel_transfer;
mod gpu_kernels;
mod gpu_parity;
mod gpu_train;
mod hostile_bounds;
mod hostile_parse;
mod hostile_sweep;
mod installed;
mod jsbsim_match;
mod layers;
mod orbital;
mod plot;
mod pqn;
mod property_meaning;
mod proptest_parsers;
mod rockets;
mod sensors;
mod step_env;
mod sweep;
mod task_rules;
mod train_cli;
mod trial_gusts;
mod turbulence;
mod winds;
