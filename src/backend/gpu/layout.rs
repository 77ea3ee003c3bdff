//! Every struct the GPU reads or writes, owned by Rust: `#[repr(C)]` Pod structs of f32 and
//! u32 fields only, mirrored by the structs of `shaders/common.wgsl` (backend/gpu/tests/layout.rs
//! checks sizes and field offsets with naga), and the history row layout.

use bytemuck::{Pod, Zeroable};

/// Invocations per workgroup of every entry point (`WORKGROUP_SIZE` in common.wgsl).
pub const WORKGROUP_SIZE: u32 = 64;

/// A slot index meaning "none" (`NONE` in common.wgsl).
pub const NONE: u32 = u32::MAX;

/// The uniform block of every dispatch.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, Pod, Zeroable)]
pub struct Params {
    /// Instances (lanes) in the state buffer.
    pub n: u32,
    /// Slots per instance.
    pub n_slots: u32,
    /// Frames per dispatch (`frames_main`) or per decision (`rollout_main`).
    pub frames: u32,
    /// 1 while trimming (filters at steady state).
    pub trimming: u32,
    /// Integration time step (s).
    pub dt: f32,
    /// The flight-control components' time step (s).
    pub fcs_dt: f32,
    /// Seed of the models' random numbers (`Batch::seed`).
    pub seed: u32,
    /// First decision of this dispatch (rollout) or frames flown before it (fly).
    pub k0: u32,
    /// One past the last decision of this dispatch.
    pub k1: u32,
    /// Decisions in a trial.
    pub steps_total: u32,
    /// First decision held in the history buffer (the chunk's start).
    pub chunk_k0: u32,
    /// Recorded slots per row (fly).
    pub n_rec: u32,
    /// Record every N-th frame (fly).
    pub rec_every: u32,
    /// Word offset in HIST of the chunk's first row (rollout: the half of the double buffer
    /// this dispatch writes).
    pub hist_base: u32,
    /// 1 in evaluation (ε = the evaluation ε, no held exploration).
    pub eval: u32,
    /// Trial counter of the ε-greedy draws.
    pub trial: u32,
    /// +∞, −∞ and NaN (WGSL has no non-finite literals).
    pub pos_inf: f32,
    pub neg_inf: f32,
    pub nan: f32,
    /// Duration of one decision (s).
    pub decision_dt: f32,
    /// Discount of the shaping term.
    pub gamma: f32,
    /// f32 words per history row.
    pub hist_stride: u32,
    /// Offset of the final-state rows in the history buffer.
    pub final_base: u32,
    /// Start states in STARTS.
    pub n_starts: u32,
}

impl Params {
    /// Parameters for `n` instances of `n_slots` slots, normal frames, non-finite values set.
    pub fn new(n: u32, n_slots: u32) -> Self {
        Params {
            n,
            n_slots,
            dt: crate::fdm::cpu::DT,
            fcs_dt: crate::fdm::cpu::DT,
            rec_every: 1,
            pos_inf: f32::INFINITY,
            neg_inf: f32::NEG_INFINITY,
            nan: f32::NAN,
            ..Default::default()
        }
    }
}

/// One agent's network and exploration settings.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, Pod, Zeroable)]
pub struct AgentParams {
    /// Offset of the first input weight in NET (HMAX × 17 of them, masks folded in, one
    /// every `stride` words: weights are interleaved across agents).
    pub w1_off: u32,
    /// Offset of the first output weight (outputs × (HMAX + 1), the bias in column HMAX).
    pub w2_off: u32,
    /// Words between an agent's consecutive weights (the number of agents).
    pub stride: u32,
    pub hidden: u32,
    pub outputs: u32,
    pub output_bias: u32,
    /// The agent's seed (its config's, as u32) and index: ε-greedy counters.
    pub seed: u32,
    pub index: u32,
    pub epsilon: f32,
    pub eval_epsilon: f32,
    pub explore_hold: u32,
    /// 1 when the hidden pre-activations are layer-normalised (`QNet::layer_norm`).
    pub layer_norm: u32,
}

/// One instance's rollout state between dispatches.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, Pod, Zeroable)]
pub struct RollState {
    /// Which agent flies it, from which start.
    pub agent: u32,
    pub start: u32,
    /// 0 while flying, else the end code (1 time limit, 2 crash, 3 departure, 4 diverged).
    pub ended: u32,
    /// Decisions taken.
    pub steps: u32,
    /// Held exploratory action: decisions left and the action.
    pub hold_left: u32,
    pub hold_action: u32,
    /// Mach at the last decision and its rate.
    pub prev_mach: f32,
    pub mach_dot: f32,
    /// The integral cost's running term.
    pub integral: f32,
    pub _pad0: u32,
    pub _pad1: u32,
    pub _pad2: u32,
}

/// Where each field lies in a history row (f32 words; u32 values stored as f32).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HistLayout {
    pub actions: u32,
    /// Hidden activations per row (the largest hidden layer, or 0 when the host
    /// recomputes them).
    pub hidden_max: u32,
}

impl HistLayout {
    pub const X: u32 = 0;
    pub const RAW: u32 = 16;
    pub const Q: u32 = 32;
    pub fn hidden(&self) -> u32 {
        Self::Q + self.actions
    }
    pub fn action(&self) -> u32 {
        self.hidden() + self.hidden_max
    }
    pub fn explored(&self) -> u32 {
        self.action() + 1
    }
    pub fn cost(&self) -> u32 {
        self.action() + 2
    }
    pub fn shaping(&self) -> u32 {
        self.action() + 3
    }
    pub fn h(&self) -> u32 {
        self.action() + 4
    }
    pub fn mach(&self) -> u32 {
        self.action() + 5
    }
    pub fn valid(&self) -> u32 {
        self.action() + 6
    }
    /// Words per row.
    pub fn stride(&self) -> u32 {
        self.action() + 7
    }
    /// Words per final-state row (scaled observation and Q-values).
    pub fn final_stride(&self) -> u32 {
        16 + self.actions
    }
}

/// End codes of `RollState::ended` (termination.wgsl).
pub fn end_of_code(c: u32) -> crate::task::termination::End {
    use crate::task::termination::End;
    match c {
        2 => End::Crash,
        3 => End::Departure,
        4 => End::Diverged,
        _ => End::TimeLimit,
    }
}

/// Frames per `frames_main` dispatch at most, for callers that split long runs: one
/// simulated second. Lavapipe silently stops an invocation after 65,535 loop iterations
/// (about 960 F-16 frames); real GPUs have no such limit but gain nothing from longer ones.
pub const FRAMES_PER_DISPATCH: usize = 120;

/// Frames per dispatch of `GpuBatch::run` (the frame benchmark): FRAMES_PER_DISPATCH, or
/// `FTMA_GPU_FRAMES_PER_DISPATCH` (1 to 100,000) for the device check's ablation.
pub fn frames_per_dispatch() -> usize {
    std::env::var("FTMA_GPU_FRAMES_PER_DISPATCH")
        .ok()
        .and_then(|v| v.trim().parse::<usize>().ok())
        .filter(|v| (1..=100_000).contains(v))
        .unwrap_or(FRAMES_PER_DISPATCH)
}
