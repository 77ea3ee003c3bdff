//! What every op sees besides the slots ([`OpCtx`]: time step, trim flag, axes and tables,
//! the random seed), the widest chunk ([`MAX_W`]) and a lane's random-number counters.

use crate::fdm::ir::Table;
use crate::fdm::props::b;

/// Widest chunk the executor uses (lanes per chunk).
pub const MAX_W: usize = 64;

/// What every op may need besides the slots.
pub struct OpCtx<'a> {
    /// The components' time step (s).
    pub dt: f32,
    /// True while trimming: filters and actuators are "perfect" (steady state), kinematics
    /// jump, and integrators hold (JSBSim's trim would accumulate them over its iterations).
    pub trim: bool,
    pub axes: &'a [Vec<f32>],
    pub tables: &'a [Table],
    /// Seed of the counter-based random numbers.
    pub seed: u32,
}

/// The counters of lane `i`'s random numbers: (instance, frame).
#[inline]
pub(super) fn lane_counters(x: &[f32], w: usize, i: usize) -> (u32, u32) {
    (x[b::INSTANCE as usize * w + i] as u32, x[b::FRAME as usize * w + i] as u32)
}
