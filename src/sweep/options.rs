//! How a sweep runs ([`RunOptions`]: shard, checkpoints, batch size, reporting, the stop
//! flag, the executor) and how one of its batches ended ([`BatchOutcome`]).

use crate::backend::Backend;
use crate::sweep::shard::Shard;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// How to run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    pub shard: Shard,
    /// Save in-progress state every this many trials (0: only when stopped).
    pub checkpoint_every: usize,
    /// Most members per batch (0: no limit).
    pub max_batch: usize,
    pub quiet: bool,
    /// Per-batch progress lines (`--progress never` and `--quiet` turn them off).
    pub progress: bool,
    /// TensorBoard scalars in every member's directory (`--tensorboard`).
    pub tensorboard: bool,
    /// Set (by a signal handler) to stop after the current trial.
    pub stop: Arc<AtomicBool>,
    /// The executor of the members' trials (training and evaluation; the baselines always fly
    /// on the CPU executor). On a GPU, one dispatch carries every member of a batch.
    pub backend: Backend,
}

impl RunOptions {
    /// Defaults: all members, state every 25 trials, no batch limit.
    pub fn new(shard: Shard) -> Self {
        RunOptions {
            shard,
            checkpoint_every: 25,
            max_batch: 0,
            quiet: true,
            progress: false,
            tensorboard: false,
            stop: Arc::new(AtomicBool::new(false)),
            backend: Backend::Cpu,
        }
    }
}

/// How a batch of a sweep ended.
pub enum BatchOutcome {
    /// Every member of the batch completed.
    Done,
    /// Stopped; `finished` members of the batch completed first, `saved` have their state
    /// saved to continue from.
    Stopped { finished: usize, saved: usize },
}
