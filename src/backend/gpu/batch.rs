//! N instances of one model on the device: slot-major state (slot `s` of instance `i` at
//! `s * n + i`, as one CPU chunk of width n), the model buffer, and the pipelines of the
//! generated shader's entry points, built on first use. Reading buffers back is `readback`.

use super::codegen::{self, Generated, KernelOptions, TaskSpec};
use super::context::GpuContext;
use super::layout::{AgentParams, Params, RollState, WORKGROUP_SIZE};
use crate::error::Error;
use crate::fdm::cpu::{Batch, Mode};
use crate::fdm::ir::Model;
use crate::fdm::props::b;
use std::sync::Arc;

/// Binding indices of common.wgsl.
pub mod bind {
    pub const PARAMS: u32 = 0;
    pub const X: u32 = 1;
    pub const M: u32 = 2;
    pub const STARTS: u32 = 3;
    pub const AG: u32 = 4;
    pub const NET: u32 = 5;
    pub const ROLL: u32 = 6;
    pub const HIST: u32 = 7;
    pub const REC: u32 = 8;
    pub const LIVE: u32 = 9;
    pub const ARGS: u32 = 10;
    pub const COUNT: usize = 11;
}

pub use super::layout::FRAMES_PER_DISPATCH;

/// Entry points of rollout.wgsl.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Entry {
    Frames,
    Ops,
    Reset,
    Rollout,
    Compact,
    CompactArgs,
}

impl Entry {
    fn name(self) -> &'static str {
        match self {
            Entry::Frames => "frames_main",
            Entry::Ops => "ops_main",
            Entry::Reset => "reset_main",
            Entry::Rollout => "rollout_main",
            Entry::Compact => "compact_main",
            Entry::CompactArgs => "compact_args_main",
        }
    }
    fn index(self) -> usize {
        self as usize
    }
}

/// N instances of a model on a GPU.
pub struct GpuBatch {
    pub ctx: Arc<GpuContext>,
    pub model: Arc<Model>,
    pub task: TaskSpec,
    pub n: usize,
    pub generated: Generated,
    pub options: KernelOptions,
    pub params: Params,
    module: wgpu::ShaderModule,
    layout: wgpu::PipelineLayout,
    bgl: wgpu::BindGroupLayout,
    pipelines: [Option<wgpu::ComputePipeline>; 6],
    pub(super) buffers: Vec<wgpu::Buffer>,
    /// The indirect arguments of a compacted rollout dispatch, copied from ARGS (a buffer
    /// bound as storage cannot also be the dispatch's indirect buffer).
    indirect: wgpu::Buffer,
    /// The read-back buffer, kept and grown as reads need (a trial's history chunks reuse it).
    pub(super) staging: std::sync::Mutex<Option<wgpu::Buffer>>,
}

fn storage_entry(binding: u32, read_only: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

/// Compiles WGSL in a validation error scope, so bad WGSL is an error value.
pub fn compile(ctx: &GpuContext, label: &str, source: &str) -> Result<wgpu::ShaderModule, Error> {
    let scope = ctx.device.push_error_scope(wgpu::ErrorFilter::Validation);
    let module = ctx
        .device
        .create_shader_module(wgpu::ShaderModuleDescriptor { label: Some(label), source: wgpu::ShaderSource::Wgsl(source.into()) });
    if let Some(e) = pollster::block_on(scope.pop()) {
        return Err(Error::Gpu(format!("{label}: shader does not compile: {e}")));
    }
    Ok(module)
}

impl GpuBatch {
    /// `n` instances of `model` at its load-time state, for `task` (TaskSpec::none() to fly
    /// only), by the process-wide generator, every written slot kept.
    pub fn new(ctx: Arc<GpuContext>, model: Arc<Model>, n: usize, task: TaskSpec) -> Result<Self, Error> {
        Self::build(ctx, model, n, task, KernelOptions::default())
    }

    /// [`Self::new`] with the kernel generated as `options` say.
    pub fn build(ctx: Arc<GpuContext>, model: Arc<Model>, n: usize, task: TaskSpec, options: KernelOptions) -> Result<Self, Error> {
        let n = n.max(1);
        let generated = codegen::generate(&model, &task, &options)?;
        let module = compile(&ctx, &format!("ftma {}", model.name), &generated.source)?;
        let d = &ctx.device;
        let mut entries = vec![wgpu::BindGroupLayoutEntry {
            binding: bind::PARAMS,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer { ty: wgpu::BufferBindingType::Uniform, has_dynamic_offset: false, min_binding_size: None },
            count: None,
        }];
        for (k, ro) in [
            (bind::X, false),
            (bind::M, true),
            (bind::STARTS, true),
            (bind::AG, true),
            (bind::NET, true),
            (bind::ROLL, false),
            (bind::HIST, false),
            (bind::REC, true),
            (bind::LIVE, false),
            (bind::ARGS, false),
        ] {
            entries.push(storage_entry(k, ro));
        }
        let bgl = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some("ftma"), entries: &entries });
        let layout = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("ftma"),
            bind_group_layouts: &[Some(&bgl)],
            immediate_size: 0,
        });
        let ns = model.n_slots();
        let ctx_indirect = ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("ftma indirect"),
            size: 12,
            usage: wgpu::BufferUsages::INDIRECT | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut batch = GpuBatch {
            params: Params::new(n as u32, ns as u32),
            ctx,
            model,
            task,
            n,
            generated,
            options,
            module,
            layout,
            bgl,
            pipelines: [None, None, None, None, None, None],
            buffers: Vec::new(),
            staging: std::sync::Mutex::new(None),
            indirect: ctx_indirect,
        };
        let words = |k: usize| -> u64 { (k.max(1) * 4) as u64 };
        let sizes: [u64; bind::COUNT] = [
            std::mem::size_of::<Params>() as u64,
            words(n * ns),
            words(batch.generated.data.len()),
            words(ns),
            std::mem::size_of::<AgentParams>() as u64,
            4,
            (std::mem::size_of::<RollState>() * n) as u64,
            4,
            4,
            ((n + 1) * 4) as u64,
            12,
        ];
        for (k, s) in sizes.iter().enumerate() {
            let buf = batch.make_buffer(k, *s)?;
            batch.buffers.push(buf);
        }
        let data = batch.generated.data.clone();
        batch.write_words(bind::M, 0, bytemuck::cast_slice(&data));
        // Load-time state, instance numbers 0..n.
        let init = batch.model.initial_state();
        let mut x = vec![0.0f32; n * ns];
        for (s, v) in init.iter().enumerate() {
            x[s * n..(s + 1) * n].fill(*v);
        }
        for i in 0..n {
            x[b::INSTANCE as usize * n + i] = i as f32;
        }
        batch.write_state(&x);
        Ok(batch)
    }

    fn make_buffer(&self, k: usize, size: u64) -> Result<wgpu::Buffer, Error> {
        let max = self.ctx.limits.max_storage_buffer_binding_size;
        let size = size.max(4).div_ceil(4) * 4;
        if k != bind::PARAMS as usize && size > max {
            // Too big for this device is a size to change, not a broken GPU: exit 3, as a run
            // beyond the memory limit.
            let (what, remedy) = match k as u32 {
                bind::X => ("state", "fly fewer instances at once (agents × flights per agent, or --instances)"),
                bind::HIST => ("history", "lower FTMA_GPU_HISTORY_MB (the history is then flown in more chunks) or fly fewer instances"),
                bind::NET | bind::AG => ("network", "train fewer agents or a smaller network.hidden"),
                _ => ("a", "fly fewer instances at once"),
            };
            return Err(Error::Config(format!(
                "the {what} buffer (binding {k}) needs {} MiB, more than the {} MiB per storage buffer that the GPU adapter {} allows: {remedy}",
                size.div_ceil(1 << 20),
                max >> 20,
                self.ctx.desc.name
            )));
        }
        let usage = if k == bind::PARAMS as usize {
            wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST
        } else {
            wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::COPY_SRC
        };
        Ok(self.ctx.device.create_buffer(&wgpu::BufferDescriptor { label: Some("ftma"), size, usage, mapped_at_creation: false }))
    }

    /// Makes binding `k` hold at least `bytes`, reallocating (contents lost) when smaller.
    pub fn ensure(&mut self, k: u32, bytes: u64) -> Result<(), Error> {
        let k = k as usize;
        if self.buffers[k].size() < bytes {
            self.buffers[k] = self.make_buffer(k, bytes)?;
        }
        Ok(())
    }

    /// Writes 32-bit words into binding `k` at word offset `at`.
    pub fn write_words(&self, k: u32, at: usize, words: &[u32]) {
        if !words.is_empty() {
            // A write must not race a dispatch still reading the buffer.
            let _ = self.ctx.device.poll(wgpu::PollType::wait_indefinitely());
            self.ctx.queue.write_buffer(&self.buffers[k as usize], (at * 4) as u64, bytemuck::cast_slice(words));
        }
    }

    /// Overwrites the whole slot-major state (n × n_slots).
    pub fn write_state(&self, x: &[f32]) {
        self.write_words(bind::X, 0, bytemuck::cast_slice(x));
    }

    /// Writes one slot of one instance.
    pub fn set(&self, slot: u32, inst: usize, v: f32) {
        self.write_words(bind::X, slot as usize * self.n + inst, &[v.to_bits()]);
    }

    /// Copies every instance of a CPU batch with the same instance count (its instance
    /// numbers included).
    pub fn upload(&self, cpu: &Batch) {
        let ns = self.model.n_slots();
        let mut x = vec![0.0f32; self.n * ns];
        // Both are slot-major: each chunk's row of a slot is one copy (a million F-16
        // instances are 893 copies per chunk, not a strided write per value).
        for (c, chunk) in cpu.chunks.iter().enumerate() {
            let first = c * cpu.w;
            let lanes = chunk.lanes.min(self.n.saturating_sub(first));
            for s in 0..ns {
                x[s * self.n + first..s * self.n + first + lanes].copy_from_slice(&chunk.x[s * cpu.w..s * cpu.w + lanes]);
            }
        }
        self.write_state(&x);
    }

    /// A bind group whose uniform block is `params`, in a buffer of its own: a dispatch's
    /// parameters are never overwritten while an earlier dispatch may still read them.
    fn bind_group(&mut self, params: &Params) -> wgpu::BindGroup {
        use wgpu::util::DeviceExt;
        let ubuf = self.ctx.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("ftma params"),
            contents: bytemuck::bytes_of(params),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let entries: Vec<wgpu::BindGroupEntry> = self
            .buffers
            .iter()
            .enumerate()
            .map(|(k, buf)| wgpu::BindGroupEntry {
                binding: k as u32,
                resource: if k == 0 { ubuf.as_entire_binding() } else { buf.as_entire_binding() },
            })
            .collect();
        self.ctx.device.create_bind_group(&wgpu::BindGroupDescriptor { label: Some("ftma"), layout: &self.bgl, entries: &entries })
    }

    fn pipeline(&mut self, e: Entry) -> Result<wgpu::ComputePipeline, Error> {
        if self.pipelines[e.index()].is_none() {
            let scope = self.ctx.device.push_error_scope(wgpu::ErrorFilter::Validation);
            let p = self.ctx.device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(e.name()),
                layout: Some(&self.layout),
                module: &self.module,
                entry_point: Some(e.name()),
                compilation_options: Default::default(),
                cache: None,
            });
            if let Some(err) = pollster::block_on(scope.pop()) {
                return Err(Error::Gpu(format!("pipeline {}: {err}", e.name())));
            }
            self.pipelines[e.index()] = Some(p);
        }
        Ok(self.pipelines[e.index()].clone().expect("pipeline was just made"))
    }

    /// Builds the pipelines of `entries` now (shader compilation is otherwise paid on first use).
    pub fn prepare(&mut self, entries: &[Entry]) -> Result<(), Error> {
        for e in entries {
            self.pipeline(*e)?;
        }
        Ok(())
    }

    /// Queues one dispatch of `e` over all instances with `params` (no wait).
    pub fn dispatch(&mut self, e: Entry, params: &Params) -> Result<(), Error> {
        let pipeline = self.pipeline(e)?;
        let bg = self.bind_group(params);
        let mut enc = self.ctx.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some(e.name()) });
        {
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some(e.name()), timestamp_writes: None });
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(0, &bg, &[]);
            pass.dispatch_workgroups((self.n as u32).div_ceil(WORKGROUP_SIZE), 1, 1);
        }
        self.ctx.queue.submit([enc.finish()]);
        Ok(())
    }

    /// Queues a rollout dispatch over the live instances only: LIVE's count cleared, the
    /// live instances listed (`compact_main`) and counted into the indirect arguments
    /// (`compact_args_main`), then `rollout_main` over as many invocations (no wait).
    pub fn dispatch_live(&mut self, params: &Params) -> Result<(), Error> {
        let compact = self.pipeline(Entry::Compact)?;
        let args = self.pipeline(Entry::CompactArgs)?;
        let rollout = self.pipeline(Entry::Rollout)?;
        let bg = self.bind_group(params);
        let mut enc = self.ctx.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("rollout_live") });
        enc.clear_buffer(&self.buffers[bind::LIVE as usize], 0, Some(4));
        for (p, groups) in [(&compact, (self.n as u32).div_ceil(WORKGROUP_SIZE)), (&args, 1)] {
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("compact"), timestamp_writes: None });
            pass.set_pipeline(p);
            pass.set_bind_group(0, &bg, &[]);
            pass.dispatch_workgroups(groups, 1, 1);
        }
        enc.copy_buffer_to_buffer(&self.buffers[bind::ARGS as usize], 0, &self.indirect, 0, 12);
        {
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("rollout_main"), timestamp_writes: None });
            pass.set_pipeline(&rollout);
            pass.set_bind_group(0, &bg, &[]);
            pass.dispatch_workgroups_indirect(&self.indirect, 0);
        }
        self.ctx.queue.submit([enc.finish()]);
        Ok(())
    }

    /// Zeroes `words` words of binding `k` from word `at` (queued).
    pub fn clear_words(&self, k: u32, at: usize, words: usize) {
        let mut enc = self.ctx.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("clear") });
        enc.clear_buffer(&self.buffers[k as usize], (at * 4) as u64, Some((words * 4) as u64));
        self.ctx.queue.submit([enc.finish()]);
    }

    /// Parameters of a frame run in `mode`.
    pub fn mode_params(&self, mode: Mode, frames: u32) -> Params {
        Params { dt: mode.dt, fcs_dt: mode.fcs_dt, trimming: mode.trimming as u32, frames, n_rec: 0, ..self.params }
    }

    /// Runs `frames` frames in `mode` on every instance (queued; `read_*` waits).
    pub fn run(&mut self, frames: usize, mode: Mode) -> Result<(), Error> {
        let mut done = 0;
        while done < frames {
            let k = (frames - done).min(super::layout::frames_per_dispatch());
            let p = self.mode_params(mode, k as u32);
            self.dispatch(Entry::Frames, &p)?;
            done += k;
        }
        Ok(())
    }

    /// Runs the FCS op list alone once (parity tests).
    pub fn run_fcs_ops(&mut self, mode: Mode) -> Result<(), Error> {
        let p = self.mode_params(mode, 0);
        self.dispatch(Entry::Ops, &p)
    }

    /// Waits for all queued work.
    pub fn wait(&self) -> Result<(), Error> {
        self.ctx.device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| Error::Gpu(format!("device poll: {e}")))?;
        Ok(())
    }

    /// The whole slot-major state.
    pub fn read_state(&self) -> Result<Vec<f32>, Error> {
        let w = self.read_words(bind::X, 0, self.n * self.model.n_slots())?;
        Ok(w.into_iter().map(f32::from_bits).collect())
    }

    /// All slots of one instance, from a state read with [`Self::read_state`].
    pub fn lane_of(&self, x: &[f32], inst: usize) -> Vec<f32> {
        (0..self.model.n_slots()).map(|s| x[s * self.n + inst]).collect()
    }

    /// One slot of one instance.
    pub fn get(&self, slot: u32, inst: usize) -> Result<f32, Error> {
        Ok(f32::from_bits(self.read_words(bind::X, slot as usize * self.n + inst, 1)?[0]))
    }

    /// Runs `frames` frames (from frame `k0` of a flight) recording `rec` slots every `every`
    /// frames into record rows `k / every - 1` (queued).
    pub fn run_recorded(&mut self, frames: u32, k0: u32, every: u32, n_rec: u32) -> Result<(), Error> {
        let p = Params { frames, k0, rec_every: every.max(1), n_rec, ..self.params };
        self.dispatch(Entry::Frames, &p)
    }

    /// Sets the recorded slots and room for `rows` record rows. A kernel of the register
    /// generator records the slots it was generated for, and only those.
    pub fn set_record(&mut self, slots: &[u32], rows: usize) -> Result<(), Error> {
        if self.generated.codegen == crate::backend::Codegen::Registers && self.options.recorded.as_deref() != Some(slots) {
            return Err(Error::Gpu(format!(
                "this kernel records {:?}, not {slots:?}: generate it with KernelOptions::recorded set to the slots to record",
                self.options.recorded
            )));
        }
        self.ensure(bind::REC, (slots.len().max(1) * 4) as u64)?;
        self.write_words(bind::REC, 0, slots);
        self.ensure(bind::HIST, (rows.max(1) * self.n * slots.len().max(1) * 4) as u64)
    }

    /// Access to a binding's buffer (rollout).
    pub fn buffer(&self, k: u32) -> &wgpu::Buffer {
        &self.buffers[k as usize]
    }
}
