//! Reading the device's buffers back: a read-back buffer, a copy into it queued after the
//! work before it, and the mapped words once that copy's own submission has finished (work
//! queued after it may still run: the double-buffered history overlaps the next chunk with
//! this one's read-back). `read_words` does all three through the batch's kept buffer.

use super::batch::GpuBatch;
use crate::error::Error;

impl GpuBatch {
    /// A read-back buffer of at least `bytes` (rounded up to 64 KiB).
    pub fn staging_buffer(&self, bytes: u64) -> wgpu::Buffer {
        self.ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("ftma readback"),
            size: bytes.max(4).next_multiple_of(1 << 16),
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }

    /// Queues a copy of `words` words of binding `k` from word `at` into `staging`, after
    /// the work queued so before it; returns the submission to wait for.
    pub fn copy_out(&self, k: u32, at: usize, words: usize, staging: &wgpu::Buffer) -> wgpu::SubmissionIndex {
        let mut enc = self.ctx.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("readback") });
        enc.copy_buffer_to_buffer(&self.buffers[k as usize], (at * 4) as u64, staging, 0, (words * 4) as u64);
        self.ctx.queue.submit([enc.finish()])
    }

    /// The first `words` words of `staging` once submission `done` has finished (work queued
    /// after it may still run).
    pub fn map_read(&self, staging: &wgpu::Buffer, words: usize, done: wgpu::SubmissionIndex) -> Result<Vec<u32>, Error> {
        let bytes = (words * 4) as u64;
        let (tx, rx) = std::sync::mpsc::channel();
        staging.map_async(wgpu::MapMode::Read, ..bytes, move |r| {
            let _ = tx.send(r);
        });
        self.ctx
            .device
            .poll(wgpu::PollType::Wait { submission_index: Some(done), timeout: None })
            .map_err(|e| Error::Gpu(format!("device poll: {e}")))?;
        rx.recv().map_err(|e| Error::Gpu(format!("readback: {e}")))?.map_err(|e| Error::Gpu(format!("readback: {e}")))?;
        let out = {
            let view = staging.get_mapped_range(..bytes).map_err(|e| Error::Gpu(format!("readback: {e}")))?;
            bytemuck::cast_slice::<u8, u32>(&view).to_vec()
        };
        staging.unmap();
        Ok(out)
    }

    /// Reads `words` 32-bit words of binding `k` from word offset `at`, after all queued work
    /// (through the batch's kept read-back buffer).
    pub fn read_words(&self, k: u32, at: usize, words: usize) -> Result<Vec<u32>, Error> {
        if words == 0 {
            return Ok(Vec::new());
        }
        let bytes = (words * 4) as u64;
        let mut kept = self.staging.lock().unwrap_or_else(|e| e.into_inner());
        if kept.as_ref().is_none_or(|b| b.size() < bytes) {
            *kept = Some(self.staging_buffer(bytes));
        }
        let staging = kept.as_ref().expect("staging was just made");
        let done = self.copy_out(k, at, words, staging);
        self.map_read(staging, words, done)
    }
}
