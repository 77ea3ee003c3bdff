//! The wgpu backend: WGSL generated from the model IR (`codegen`, with the layouts Rust owns
//! in `layout`; both crate-internal) plus the fixed shaders
//! of `shaders/`, one invocation per aircraft instance. [`batch::GpuBatch`] holds the
//! instances' state on the device and runs frames (fly, bench, parity tests);
//! [`rollout::GpuRollout`] flies whole trials of agent pilots (observation, Q-network,
//! ε-greedy, 12 frames per decision, cost, termination) and brings the history back once
//! per trial, or per chunk under a memory budget.

pub mod batch;
pub(crate) mod builtins;
pub(crate) mod codegen;
pub mod context;
pub(crate) mod layout;
mod readback;
pub mod rollout;
#[cfg(test)]
mod tests;

pub use batch::GpuBatch;
pub use codegen::TaskSpec;
pub use context::GpuContext;
pub use rollout::GpuRollout;
