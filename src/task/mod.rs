//! The maneuver: its parameters ([`config`]), what the agent observes ([`observation`]), what
//! it pays ([`cost`]) decision by decision ([`decision`]), when a trial ends ([`termination`]), the controls it moves
//! ([`controls`]) through the action tableau ([`actions`]), the reference policies every
//! result is shown beside ([`baselines`]), and all an executor needs of it ([`world`]).

pub mod actions;
pub mod baselines;
pub mod config;
pub mod controls;
pub mod cost;
pub mod decision;
pub mod observation;
pub mod termination;
pub mod world;

pub use world::World;
