//! Command implementations, as library calls the binary and the tests share.

pub mod bench;
pub mod bench_train;
pub mod check;
pub mod config;
pub mod controls;
pub mod devices;
pub mod fly;
pub mod plot;
pub mod setup;
pub mod sweep;
pub mod train;
pub mod trim;
