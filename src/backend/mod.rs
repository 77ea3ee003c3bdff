//! Backend choice (`--backend auto|cpu|gpu`, `--adapter NAME` / `WGPU_ADAPTER_NAME`): the
//! CPU executor (`fdm::cpu`) or the wgpu backend ([`gpu`], behind the default-on cargo
//! feature `gpu`). `auto` takes a hardware GPU and otherwise the CPU executor, saying which
//! in one log line; software adapters (lavapipe) are never picked by `auto`, only by `gpu`
//! or by name. `cpu` never touches wgpu.

#[cfg(feature = "gpu")]
pub mod gpu;

use crate::error::Error;

/// What the user asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BackendChoice {
    Auto,
    Cpu,
    Gpu,
}

impl BackendChoice {
    /// Parses "auto", "cpu" or "gpu".
    pub fn parse(s: &str) -> Result<Self, Error> {
        match s.trim().to_ascii_lowercase().as_str() {
            "auto" => Ok(BackendChoice::Auto),
            "cpu" => Ok(BackendChoice::Cpu),
            "gpu" => Ok(BackendChoice::Gpu),
            other => Err(Error::Usage(format!("--backend '{other}': expected auto, cpu or gpu"))),
        }
    }
}

/// An adapter as `ftma devices` lists it.
#[derive(Debug, Clone, Default, PartialEq, Eq, serde::Serialize)]
pub struct AdapterDesc {
    pub name: String,
    /// Graphics API (Vulkan, Metal, Dx12, Gl).
    pub backend: String,
    /// DiscreteGpu, IntegratedGpu, VirtualGpu, Cpu (software) or Other.
    pub device_type: String,
    pub driver: String,
    pub driver_info: String,
    /// PCI bus id (`bus:device.function`, e.g. `0000:01:00.0`) where the driver reports it,
    /// else empty: ties the adapter to a scheduler's GPU, since Vulkan ignores
    /// `CUDA_VISIBLE_DEVICES`.
    pub pci_bus_id: String,
}

impl AdapterDesc {
    /// A software rasteriser (lavapipe, WARP, SwiftShader): never picked by `auto`.
    pub fn is_software(&self) -> bool {
        self.device_type == "Cpu"
    }
}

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

/// Whether an adapter name matches a requested name (case-insensitive substring, as wgpu's
/// `WGPU_ADAPTER_NAME`).
pub fn name_matches(name: &str, wanted: &str) -> bool {
    name.to_lowercase().contains(&wanted.trim().to_lowercase())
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
            Err(Error::Gpu("--backend gpu: no GPU adapter: this ftma was built without the `gpu` feature".into()))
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
                None => Err(Error::Gpu(match (adapter, found.is_empty()) {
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

/// Resolves the flags of a command: `--backend` (default `default`) and `--adapter`.
pub fn from_flags(backend: Option<&str>, default: &str, adapter: Option<&str>, log: bool) -> Result<Backend, Error> {
    let choice = BackendChoice::parse(backend.unwrap_or(default))?;
    select(choice, adapter.filter(|s| !s.trim().is_empty()), log)
}
