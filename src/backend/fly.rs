//! `ftma fly`'s loop, once for both executors: one instance flown frame by frame from its
//! start, a controls schedule's rows written as they come into force, chosen properties
//! recorded every `every`-th frame and handed to a sink as they are recorded, so a flight of
//! any length holds at most one chunk of rows ([`GPU_CHUNK_ROWS`]) in memory. The loop splits
//! the flight into segments between schedule changes; an executor only writes a value and
//! runs a segment (the CPU frame by frame, a GPU in dispatches of at most one simulated
//! second). The frame benchmark of `ftma bench fdm` is `frame_bench`.

use crate::backend::Backend;
use crate::error::Error;
use crate::fdm::cpu::{Batch, Mode, DT};
use crate::fdm::inputs::Schedule;
use crate::fdm::ir::Slot;

/// Rows a GPU flight records on the device before they are read back and handed on (default
/// 4,096: with 14 recorded properties, 224 KiB of device memory whatever the duration).
pub const GPU_CHUNK_ROWS: usize = 4096;

/// What a flight did (its rows went to the sink).
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// Rows handed to the sink: t = 0, then one every `every`-th frame.
    pub rows: usize,
    /// Frames flown.
    pub frames: usize,
    /// Whether the state became non-finite.
    pub diverged: bool,
    /// The time (s) of the first row holding a non-finite value, if any.
    pub first_non_finite_t: Option<f64>,
    /// Wall time of the frames and the sink (s), set-up and compilation excluded.
    pub wall_s: f64,
}

/// Where recorded rows go: called with (t in s, the recorded values) in time order.
pub type RowSink<'a> = dyn FnMut(f64, &[f32]) -> Result<(), Error> + 'a;

/// A recorded row's values, handed on by an executor.
type Emit<'a> = dyn FnMut(&[f32]) -> Result<(), Error> + 'a;

/// One executor's part of the loop.
trait Segments {
    /// Writes `value` to `slot` of the instance.
    fn write(&mut self, slot: Slot, value: f32);
    /// Flies frames `done + 1 ..= done + n`, emitting a row after every frame whose number is
    /// a multiple of the recording interval (a GPU may hold rows back until its chunk fills).
    fn run(&mut self, done: usize, n: usize, emit: &mut Emit) -> Result<(), Error>;
    /// Emits the rows held back and says whether the state diverged.
    fn finish(self: Box<Self>, frames: usize, emit: &mut Emit) -> Result<bool, Error>;
}

/// Flies `start` (one instance) for `frames` frames on `backend` under `schedule`, handing
/// `slots`' values to `sink` at t = 0 and after every `every`-th frame. A sink error stops the
/// flight and is returned.
pub fn fly(
    backend: &Backend,
    start: Batch,
    schedule: Option<&Schedule>,
    frames: usize,
    every: usize,
    slots: &[Slot],
    sink: &mut RowSink,
) -> Result<Recording, Error> {
    let first: Vec<f32> = slots.iter().map(|s| start.get(*s, 0)).collect();
    let changes = schedule.map(|s| s.changes(frames)).unwrap_or_default();
    let mut exec: Box<dyn Segments> = match backend {
        Backend::Cpu => Box::new(CpuSegments { batch: start, slots: slots.to_vec(), every }),
        #[cfg(feature = "gpu")]
        Backend::Gpu(ctx) => Box::new(gpu::GpuSegments::new(ctx.clone(), start, slots, frames, every, GPU_CHUNK_ROWS)?),
    };
    let started = std::time::Instant::now();
    let mut rows = 0usize;
    let mut first_non_finite_t = None;
    let mut emit = |values: &[f32]| -> Result<(), Error> {
        let t = (rows * every) as f64 * DT as f64;
        if first_non_finite_t.is_none() && values.iter().any(|v| !v.is_finite()) {
            first_non_finite_t = Some(t);
        }
        rows += 1;
        sink(t, values)
    };
    emit(&first)?;
    let mut done = 0;
    let mut next = 0;
    while done < frames {
        if let (Some(s), Some(&(frame, row))) = (schedule, changes.get(next)) {
            if frame == done + 1 {
                for (cols, v) in s.columns.iter().zip(&s.rows[row].1) {
                    for slot in cols {
                        exec.write(*slot, *v);
                    }
                }
                next += 1;
            }
        }
        let until = changes.get(next).map_or(frames, |&(frame, _)| frame - 1);
        let n = until.saturating_sub(done).max(1);
        exec.run(done, n, &mut emit)?;
        done += n;
    }
    let diverged = exec.finish(frames, &mut emit)?;
    let wall_s = started.elapsed().as_secs_f64();
    Ok(Recording { rows, frames, diverged, first_non_finite_t, wall_s })
}

/// The CPU executor: frames one at a time on the batch itself, each row emitted at once.
struct CpuSegments {
    batch: Batch,
    slots: Vec<Slot>,
    /// Record every `every`-th frame.
    every: usize,
}

impl Segments for CpuSegments {
    fn write(&mut self, slot: Slot, value: f32) {
        self.batch.set_all(slot, value);
    }

    fn run(&mut self, done: usize, n: usize, emit: &mut Emit) -> Result<(), Error> {
        let mut row = Vec::with_capacity(self.slots.len());
        for k in done + 1..=done + n {
            self.batch.run(1, Mode::RUN);
            if k % self.every == 0 {
                row.clear();
                row.extend(self.slots.iter().map(|s| self.batch.get(*s, 0)));
                emit(&row)?;
            }
        }
        Ok(())
    }

    fn finish(self: Box<Self>, _frames: usize, _emit: &mut Emit) -> Result<bool, Error> {
        Ok(!self.batch.diverged().is_empty())
    }
}

#[cfg(feature = "gpu")]
mod gpu {
    //! The GPU executor's part of the fly loop: the instance on the device, rows recorded
    //! into a history buffer of one chunk by `run_recorded`, read back when the chunk fills.

    use super::{Emit, Segments};
    use crate::backend::gpu::batch::{bind, FRAMES_PER_DISPATCH};
    use crate::backend::gpu::codegen::{Keep, KernelOptions};
    use crate::backend::gpu::TaskSpec;
    use crate::backend::gpu::{GpuBatch, GpuContext};
    use crate::error::Error;
    use crate::fdm::cpu::Batch;
    use crate::fdm::ir::Slot;
    use crate::fdm::props::b;
    use std::sync::Arc;

    pub struct GpuSegments {
        gpu: GpuBatch,
        n_slots: usize,
        /// Record every `every`-th frame.
        every: usize,
        /// Rows the device's history holds (one chunk).
        chunk_rows: usize,
        /// The recorded row (0-based, after t = 0) the history's first row is.
        row0: usize,
        /// The start's frame counter (the device's must advance by the frames flown).
        frame0: f32,
    }

    impl GpuSegments {
        /// The instance `start` on the device, recording `slots` every `every`-th of `frames`
        /// frames into a history of at most `chunk_rows` rows.
        pub fn new(
            ctx: Arc<GpuContext>,
            start: Batch,
            slots: &[Slot],
            frames: usize,
            every: usize,
            chunk_rows: usize,
        ) -> Result<Self, Error> {
            // Frame numbers go to the device relative to the chunk's start, as u32.
            let chunk_rows = chunk_rows.min(frames / every).min(((u32::MAX / 2) as usize / every).max(1)).max(1);
            // The host reads the divergence flag and the frame counter back; rows are
            // recorded on the device.
            let keep = Keep::Only([b::DIVERGED, b::FRAME].into_iter().collect());
            let options = KernelOptions { recorded: Some(slots.to_vec()), keep, ..KernelOptions::default() };
            let mut gpu = GpuBatch::build(ctx, start.model.clone(), 1, TaskSpec::none(), options)?;
            gpu.upload(&start);
            gpu.set_record(slots, chunk_rows)?;
            Ok(GpuSegments { gpu, n_slots: slots.len(), every, chunk_rows, row0: 0, frame0: start.get(b::FRAME, 0) })
        }

        /// Reads the history's first `rows` rows back and emits them; the next chunk starts
        /// after them.
        fn flush(&mut self, rows: usize, emit: &mut Emit) -> Result<(), Error> {
            if rows == 0 {
                return Ok(());
            }
            self.gpu.wait()?;
            let words = self.gpu.read_words(bind::HIST, 0, rows * self.n_slots)?;
            let mut row = Vec::with_capacity(self.n_slots);
            for r in 0..rows {
                row.clear();
                row.extend(words[r * self.n_slots..(r + 1) * self.n_slots].iter().map(|w| f32::from_bits(*w)));
                emit(&row)?;
            }
            self.row0 += rows;
            Ok(())
        }
    }

    impl Segments for GpuSegments {
        fn write(&mut self, slot: Slot, value: f32) {
            self.gpu.set(slot, 0, value);
        }

        fn run(&mut self, done: usize, n: usize, emit: &mut Emit) -> Result<(), Error> {
            let every = self.every;
            // One simulated second per dispatch at most (see FRAMES_PER_DISPATCH), and no
            // dispatch past the frame that fills the chunk.
            let mut k = done;
            while k < done + n {
                let chunk_start = self.row0 * every;
                let chunk_end = chunk_start + self.chunk_rows * every;
                let seg = (done + n - k).min(FRAMES_PER_DISPATCH).min(chunk_end - k);
                self.gpu.run_recorded(seg as u32, (k - chunk_start) as u32, every as u32, self.n_slots as u32)?;
                k += seg;
                if k == chunk_end {
                    self.flush(self.chunk_rows, emit)?;
                }
            }
            Ok(())
        }

        fn finish(mut self: Box<Self>, frames: usize, emit: &mut Emit) -> Result<bool, Error> {
            self.flush(frames / self.every - self.row0, emit)?;
            self.gpu.wait()?;
            let diverged = self.gpu.get(b::DIVERGED, 0)? != 0.0;
            // The f32 frame counter counts exactly below 2^24 frames (39 simulated hours).
            let flown = self.gpu.get(b::FRAME, 0)? - self.frame0;
            if (self.frame0 as f64 + frames as f64) < 16_777_216.0 && flown.round() as usize != frames {
                return Err(Error::Gpu(format!("the device flew {flown} of {frames} frames (a dispatch was stopped early)")));
            }
            Ok(diverged)
        }
    }
}
