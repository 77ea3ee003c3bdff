//! `ftma fly`'s loop, once for both executors: one instance flown frame by frame from its
//! start, a controls schedule's rows written as they come into force, chosen properties
//! recorded every `every`-th frame. The loop splits the flight into segments between
//! schedule changes; an executor only writes a value and runs a segment (the CPU frame by
//! frame, a GPU in dispatches of at most one simulated second). [`time_frames`] is the
//! frame benchmark of `ftma bench fdm` on either.

use crate::backend::Backend;
use crate::error::Error;
use crate::fdm::cpu::{Batch, Mode, DT};
use crate::fdm::inputs::Schedule;
use crate::fdm::ir::{Model, Slot};
use std::sync::Arc;

/// What was recorded.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// (t, values) rows: t = 0, then every `every`-th frame.
    pub rows: Vec<(f64, Vec<f32>)>,
    /// Frames flown.
    pub frames: usize,
    /// Whether the state became non-finite.
    pub diverged: bool,
    /// Wall time of the frames (s), set-up and compilation excluded.
    pub wall_s: f64,
}

/// Flies `instances` copies of `state` (every slot of one instance of `model`) for `frames`
/// frames on `backend`, with no schedule and nothing recorded; returns the wall time of the
/// frames (s). The CPU executor runs on the current rayon pool; on a GPU, shader compilation
/// and a warm-up second are excluded, and frames go in dispatches of one simulated second.
pub fn time_frames(backend: &Backend, model: Arc<Model>, state: &[f32], instances: usize, frames: usize) -> Result<f64, Error> {
    let batch = crate::fdm::start::replicate(model, state, instances);
    match backend {
        Backend::Cpu => {
            let mut batch = batch;
            let started = std::time::Instant::now();
            batch.run(frames, Mode::RUN);
            Ok(started.elapsed().as_secs_f64())
        }
        #[cfg(feature = "gpu")]
        Backend::Gpu(ctx) => gpu::time_frames(ctx.clone(), &batch, frames),
    }
}

/// One executor's part of the loop.
trait Segments {
    /// Writes `value` to `slot` of the instance.
    fn write(&mut self, slot: Slot, value: f32);
    /// Flies frames `done + 1 ..= done + n`, recording after every frame whose number is a
    /// multiple of `every`.
    fn run(&mut self, done: usize, n: usize, every: usize) -> Result<(), Error>;
    /// The rows recorded (without t) and whether the state diverged.
    fn finish(self: Box<Self>, frames: usize) -> Result<(Vec<Vec<f32>>, bool), Error>;
}

/// Flies `start` (one instance) for `frames` frames on `backend` under `schedule`, recording
/// `slots` at t = 0 and after every `every`-th frame.
pub fn fly(
    backend: &Backend,
    start: Batch,
    schedule: Option<&Schedule>,
    frames: usize,
    every: usize,
    slots: &[Slot],
) -> Result<Recording, Error> {
    let first: Vec<f32> = slots.iter().map(|s| start.get(*s, 0)).collect();
    let changes = schedule.map(|s| s.changes(frames)).unwrap_or_default();
    let mut exec: Box<dyn Segments> = match backend {
        Backend::Cpu => Box::new(CpuSegments { batch: start, slots: slots.to_vec(), rows: vec![] }),
        #[cfg(feature = "gpu")]
        Backend::Gpu(ctx) => Box::new(gpu::GpuSegments::new(ctx.clone(), start, slots, frames / every)?),
    };
    let started = std::time::Instant::now();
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
        exec.run(done, n, every)?;
        done += n;
    }
    let (recorded, diverged) = exec.finish(frames)?;
    let wall_s = started.elapsed().as_secs_f64();
    let mut rows = vec![(0.0, first)];
    rows.extend(recorded.into_iter().enumerate().map(|(r, v)| (((r + 1) * every) as f64 * DT as f64, v)));
    Ok(Recording { rows, frames, diverged, wall_s })
}

/// The CPU executor: frames one at a time on the batch itself.
struct CpuSegments {
    batch: Batch,
    slots: Vec<Slot>,
    rows: Vec<Vec<f32>>,
}

impl Segments for CpuSegments {
    fn write(&mut self, slot: Slot, value: f32) {
        self.batch.set_all(slot, value);
    }

    fn run(&mut self, done: usize, n: usize, every: usize) -> Result<(), Error> {
        for k in done + 1..=done + n {
            self.batch.run(1, Mode::RUN);
            if k % every == 0 {
                self.rows.push(self.slots.iter().map(|s| self.batch.get(*s, 0)).collect());
            }
        }
        Ok(())
    }

    fn finish(self: Box<Self>, _frames: usize) -> Result<(Vec<Vec<f32>>, bool), Error> {
        let diverged = !self.batch.diverged().is_empty();
        Ok((self.rows, diverged))
    }
}

#[cfg(feature = "gpu")]
mod gpu {
    //! The GPU executor's part of the fly loop: the instance on the device, rows recorded
    //! into the history buffer by `run_recorded`.

    use super::Segments;
    use crate::backend::gpu::batch::{bind, FRAMES_PER_DISPATCH};
    use crate::backend::gpu::TaskSpec;
    use crate::backend::gpu::{GpuBatch, GpuContext};
    use crate::error::Error;
    use crate::fdm::cpu::{Batch, Mode};
    use crate::fdm::ir::Slot;
    use crate::fdm::props::b;
    use std::sync::Arc;

    /// [`super::time_frames`] on a device.
    pub fn time_frames(ctx: Arc<GpuContext>, batch: &Batch, frames: usize) -> Result<f64, Error> {
        let mut gpu = GpuBatch::new(ctx, batch.model.clone(), batch.n, TaskSpec::none())?;
        gpu.upload(batch);
        gpu.run(FRAMES_PER_DISPATCH, Mode::RUN)?;
        gpu.wait()?;
        let started = std::time::Instant::now();
        let mut done = 0;
        while done < frames {
            let k = (frames - done).min(FRAMES_PER_DISPATCH);
            gpu.run(k, Mode::RUN)?;
            done += k;
        }
        gpu.wait()?;
        Ok(started.elapsed().as_secs_f64())
    }

    pub struct GpuSegments {
        gpu: GpuBatch,
        n_slots: usize,
        n_rows: usize,
        /// The start's frame counter (the device's must advance by the frames flown).
        frame0: f32,
    }

    impl GpuSegments {
        pub fn new(ctx: Arc<GpuContext>, start: Batch, slots: &[Slot], n_rows: usize) -> Result<Self, Error> {
            let mut gpu = GpuBatch::new(ctx, start.model.clone(), 1, TaskSpec::none())?;
            gpu.upload(&start);
            gpu.set_record(slots, n_rows)?;
            Ok(GpuSegments { gpu, n_slots: slots.len(), n_rows, frame0: start.get(b::FRAME, 0) })
        }
    }

    impl Segments for GpuSegments {
        fn write(&mut self, slot: Slot, value: f32) {
            self.gpu.set(slot, 0, value);
        }

        fn run(&mut self, done: usize, n: usize, every: usize) -> Result<(), Error> {
            // One simulated second per dispatch at most (see FRAMES_PER_DISPATCH).
            let mut k = 0;
            while k < n {
                let seg = (n - k).min(FRAMES_PER_DISPATCH);
                self.gpu.run_recorded(seg as u32, (done + k) as u32, every as u32, 0, self.n_slots as u32)?;
                k += seg;
            }
            Ok(())
        }

        fn finish(self: Box<Self>, frames: usize) -> Result<(Vec<Vec<f32>>, bool), Error> {
            self.gpu.wait()?;
            let words = self.gpu.read_words(bind::HIST, 0, self.n_rows * self.n_slots)?;
            let diverged = self.gpu.get(b::DIVERGED, 0)? != 0.0;
            let flown = self.gpu.get(b::FRAME, 0)? - self.frame0;
            if flown.round() as usize != frames {
                return Err(Error::Gpu(format!("the device flew {flown} of {frames} frames (a dispatch was stopped early)")));
            }
            let rows =
                words.chunks(self.n_slots.max(1)).take(self.n_rows).map(|r| r.iter().map(|w| f32::from_bits(*w)).collect()).collect();
            Ok((rows, diverged))
        }
    }
}
