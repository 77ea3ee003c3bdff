//! The flight-test maneuvering agent: the GA-shaped Q-network ([`network`]), Q(λ) targets
//! for backward replay ([`qlambda`]), the genetic algorithm over hidden nodes ([`ga`]), and
//! ε-greedy action selection over an action tableau ([`policy`]); and the from-scratch batch
//! learner ([`pqn`]: minibatch gradients [`backprop`], the [`adam`] optimiser).

pub mod adam;
pub mod backprop;
pub mod ga;
pub mod network;
pub mod policy;
pub mod pqn;
pub mod qlambda;
