//! `ftma bench fdm`'s frame loop on either executor: a batch flown in blocks of `frames`
//! frames, each repeat running blocks until it has lasted `min_wall_s` (so a fast device
//! still measures ≥ 2 s of work), every repeat timed on its own; afterwards chosen slots of
//! every instance are read back (the divergence flag, the frame counter, a few states) so
//! the caller can check that every lane ran every frame and stayed finite. On a GPU the
//! shader compilation and a warm-up second ([`WARM_UP_FRAMES`]) come before the timing, and
//! the kernel's generator and static figures come back with the times.

use crate::backend::Backend;
use crate::error::Error;
use crate::fdm::cpu::{Batch, Mode};
use crate::fdm::ir::Slot;

/// Frames flown before the timing on a GPU (one simulated second).
pub const WARM_UP_FRAMES: usize = 120;

/// What to fly and read back.
#[derive(Debug, Clone)]
pub struct FrameRun {
    /// Frames per block.
    pub frames: usize,
    /// Timed repeats (at least 1).
    pub repeats: usize,
    /// Each repeat runs blocks until it has lasted this long (s; 0: one block).
    pub min_wall_s: f64,
    /// Slots read back from every instance after the last repeat.
    pub read_back: Vec<Slot>,
}

/// The times and what was read back.
#[derive(Debug, Clone, Default)]
pub struct Timed {
    /// Per repeat: wall time (s) and frames flown per instance.
    pub repeats: Vec<(f64, usize)>,
    /// Frames flown per instance in all (warm-up included).
    pub frames_flown: usize,
    /// One row of n values per `read_back` slot.
    pub read: Vec<Vec<f32>>,
    /// On a GPU: the kernel's generator and static figures.
    pub kernel: Option<serde_json::Value>,
}

/// Flies `batch` as `run` says on `backend`.
pub fn time_frames(backend: &Backend, batch: Batch, run: &FrameRun) -> Result<Timed, Error> {
    match backend {
        Backend::Cpu => {
            let mut batch = batch;
            let mut t = Timed::default();
            repeat(run, &mut t, |frames| {
                batch.run(frames, Mode::RUN);
                Ok(())
            })?;
            t.read = run.read_back.iter().map(|&s| (0..batch.n).map(|i| batch.get(s, i)).collect()).collect();
            Ok(t)
        }
        #[cfg(feature = "gpu")]
        Backend::Gpu(ctx) => gpu::time_frames(ctx.clone(), &batch, run),
    }
}

/// The repeats of `run`, each of blocks of `fly(frames)` until `min_wall_s`.
fn repeat(run: &FrameRun, t: &mut Timed, mut fly: impl FnMut(usize) -> Result<(), Error>) -> Result<(), Error> {
    for _ in 0..run.repeats.max(1) {
        let started = std::time::Instant::now();
        let mut flown = 0;
        loop {
            fly(run.frames)?;
            flown += run.frames;
            if started.elapsed().as_secs_f64() >= run.min_wall_s {
                break;
            }
        }
        t.repeats.push((started.elapsed().as_secs_f64(), flown));
        t.frames_flown += flown;
    }
    Ok(())
}

#[cfg(feature = "gpu")]
mod gpu {
    //! The frame benchmark on a device: one kernel of the process-wide generator, storing
    //! the carried state and the slots read back.

    use super::{repeat, FrameRun, Timed, WARM_UP_FRAMES};
    use crate::backend::gpu::batch::bind;
    use crate::backend::gpu::codegen::{figures_json, Keep, KernelOptions};
    use crate::backend::gpu::{GpuBatch, GpuContext, TaskSpec};
    use crate::error::Error;
    use crate::fdm::cpu::{Batch, Mode};
    use std::sync::Arc;

    pub fn time_frames(ctx: Arc<GpuContext>, batch: &Batch, run: &FrameRun) -> Result<Timed, Error> {
        let mut options = KernelOptions::flying();
        if let Keep::Only(keep) = &mut options.keep {
            keep.extend(run.read_back.iter().copied());
        }
        let mut gpu = GpuBatch::build(ctx, batch.model.clone(), batch.n, TaskSpec::none(), options)?;
        gpu.upload(batch);
        gpu.run(WARM_UP_FRAMES, Mode::RUN)?;
        gpu.wait()?;
        let mut t = Timed { frames_flown: WARM_UP_FRAMES, ..Timed::default() };
        repeat(run, &mut t, |frames| {
            gpu.run(frames, Mode::RUN)?;
            gpu.wait()
        })?;
        for &s in &run.read_back {
            let words = gpu.read_words(bind::X, s as usize * gpu.n, gpu.n)?;
            t.read.push(words.into_iter().map(f32::from_bits).collect());
        }
        t.kernel = Some(figures_json(&gpu.generated));
        Ok(t)
    }
}
