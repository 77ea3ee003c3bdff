//! The executors and the seam the learner sees them through. [`rollout::Rollout`] flies
//! trials of a task's [`crate::task::World`] by a read-only view of the pilots and returns
//! [`history::Episode`]s: the CPU trial loop ([`cpu`]) and the wgpu backend ([`gpu`], behind
//! the default-on cargo feature `gpu`) implement it, and [`fly`] runs `ftma fly`'s scheduled
//! frames on either; [`step_env`] is the CPU executor stepped one decision at a time by an
//! outside pilot (the Python environments). This module chooses between them (`--backend auto|cpu|gpu`,
//! `--adapter NAME` / `WGPU_ADAPTER_NAME`): `auto` takes a hardware GPU and otherwise the
//! CPU executor, saying which in one log line; software adapters (lavapipe) are never picked
//! by `auto`, only by `gpu` or by name; `cpu` never touches wgpu. No caller outside this
//! module needs `cfg(feature = "gpu")`.

pub mod adapter;
pub mod codegen_choice;
pub mod cpu;
pub mod fly;
pub mod frame_bench;
pub mod frame_check;
#[cfg(feature = "gpu")]
pub mod gpu;
pub mod history;
pub mod rollout;
pub mod step_env;

pub use crate::config::BackendChoice;
pub use adapter::{name_matches, AdapterDesc};
pub use codegen_choice::Codegen;
pub use history::{Episode, Step};
pub use rollout::{model_seed, Flights, Flown, NetPilot, Pilots, Rollout};

use crate::error::Error;

/// The executor a command runs on.
#[derive(Clone)]
pub enum Backend {
    Cpu,
    #[cfg(feature = "gpu")]
    Gpu(std::sync::Arc<gpu::GpuContext>),
}

impl std::fmt::Debug for Backend {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.describe())
    }
}

impl Backend {
    /// "cpu" or "gpu".
    pub fn name(&self) -> &'static str {
        match self {
            Backend::Cpu => "cpu",
            #[cfg(feature = "gpu")]
            Backend::Gpu(_) => "gpu",
        }
    }

    /// The adapter of a GPU backend.
    pub fn adapter(&self) -> Option<AdapterDesc> {
        match self {
            Backend::Cpu => None,
            #[cfg(feature = "gpu")]
            Backend::Gpu(c) => Some(c.desc.clone()),
        }
    }

    /// One line naming the executor and adapter.
    pub fn describe(&self) -> String {
        match self.adapter() {
            None => "cpu executor".into(),
            Some(a) => format!("gpu: {} ({}, {}, driver {} {})", a.name, a.backend, a.device_type, a.driver, a.driver_info),
        }
    }
}

impl Backend {
    /// The most instances of `model` whose state fits the executor at once (None: no limit
    /// but memory; a GPU holds every instance's state in one storage buffer).
    #[cfg_attr(not(feature = "gpu"), allow(unused_variables, reason = "the CPU executor has no limit"))]
    pub fn max_instances(&self, model: &crate::fdm::ir::Model) -> Option<u64> {
        let per_instance = (model.n_slots() as u64 * 4).max(1);
        match self {
            Backend::Cpu => None,
            #[cfg(feature = "gpu")]
            Backend::Gpu(c) => Some(c.limits.max_storage_buffer_binding_size / per_instance),
        }
    }

    /// Whether this is the CPU executor.
    pub fn is_cpu(&self) -> bool {
        matches!(self, Backend::Cpu)
    }

    /// The executor's [`Rollout`] (one per command or sweep batch: a GPU rollout keeps its
    /// compiled batch between calls).
    pub fn rollout(&self) -> Box<dyn Rollout> {
        match self {
            Backend::Cpu => Box::new(cpu::CpuRollout),
            #[cfg(feature = "gpu")]
            Backend::Gpu(ctx) => Box::new(gpu::GpuRollout::new(ctx.clone())),
        }
    }
}

/// Every adapter wgpu finds (none when built without the `gpu` feature or without drivers).
pub fn list_adapters() -> Vec<AdapterDesc> {
    #[cfg(feature = "gpu")]
    {
        gpu::context::adapters().iter().map(gpu::context::describe).collect()
    }
    #[cfg(not(feature = "gpu"))]
    {
        Vec::new()
    }
}

/// The WGSL module the GPU executor generates to fly `model` (no task, the host reading the
/// divergence flag and the frame counter back, as `ftma bench fdm` flies it) by the
/// process-wide generator, and the static figures of both generators as JSON.
pub fn kernel_module(model: &crate::fdm::ir::Model) -> Result<(String, serde_json::Value), Error> {
    #[cfg(feature = "gpu")]
    {
        let g = gpu::codegen::generate(model, &gpu::TaskSpec::none(), &gpu::codegen::KernelOptions::flying())?;
        Ok((g.source.clone(), gpu::codegen::figures_json(&g)))
    }
    #[cfg(not(feature = "gpu"))]
    {
        let _ = model;
        Err(Error::Usage("ftma aircraft wgsl: this ftma was built without the `gpu` feature".into()))
    }
}

/// Chooses the executor. `log` prints the one line saying which and why (stderr).
pub fn select(choice: BackendChoice, adapter: Option<&str>, log: bool) -> Result<Backend, Error> {
    let say = |s: String| {
        if log {
            crate::log::info(s);
        }
    };
    match choice {
        BackendChoice::Cpu => Ok(Backend::Cpu),
        #[cfg(not(feature = "gpu"))]
        BackendChoice::Gpu => {
            let _ = adapter;
            Err(Error::NoAdapter("--backend gpu: no GPU adapter: this ftma was built without the `gpu` feature".into()))
        }
        #[cfg(not(feature = "gpu"))]
        BackendChoice::Auto => {
            say("backend auto: CPU executor (built without the gpu feature)".into());
            Ok(Backend::Cpu)
        }
        #[cfg(feature = "gpu")]
        BackendChoice::Gpu | BackendChoice::Auto => {
            let auto = choice == BackendChoice::Auto;
            let all = gpu::context::adapters();
            let found: Vec<String> = all.iter().map(|a| gpu::context::describe(a).name).collect();
            let pick = gpu::context::pick(&all, adapter, !auto);
            match pick {
                Some(a) => {
                    let ctx = gpu::GpuContext::new(&a)?;
                    let b = Backend::Gpu(std::sync::Arc::new(ctx));
                    say(format!("backend {}: {}", if auto { "auto" } else { "gpu" }, b.describe()));
                    Ok(b)
                }
                None if auto => {
                    let why = if found.is_empty() {
                        "no GPU adapter found".to_string()
                    } else {
                        format!(
                            "no hardware GPU adapter{} (found: {})",
                            adapter.map(|n| format!(" matching '{n}'")).unwrap_or_default(),
                            found.join(", ")
                        )
                    };
                    say(format!("backend auto: CPU executor ({why})"));
                    Ok(Backend::Cpu)
                }
                None => Err(Error::NoAdapter(match (adapter, found.is_empty()) {
                    (_, true) => {
                        "--backend gpu: no GPU adapter found (install a Vulkan driver, e.g. mesa-vulkan-drivers, or use --backend cpu)"
                            .into()
                    }
                    (Some(n), false) => format!("--backend gpu: no adapter matches '{n}' (found: {})", found.join(", ")),
                    (None, false) => format!("--backend gpu: no usable adapter (found: {})", found.join(", ")),
                })),
            }
        }
    }
}

/// Resolves the flags of a command: `--backend` (else `default`) and `--adapter` (an empty
/// name counts as none).
pub fn from_flags(backend: Option<BackendChoice>, default: BackendChoice, adapter: Option<&str>, log: bool) -> Result<Backend, Error> {
    select(backend.unwrap_or(default), adapter.filter(|s| !s.trim().is_empty()), log)
}
