//! A GPU adapter as ftma names it (`ftma devices`, run metadata, summaries), and how a
//! requested adapter name matches one.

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

/// Whether an adapter name matches a requested name (case-insensitive substring, as wgpu's
/// `WGPU_ADAPTER_NAME`).
pub fn name_matches(name: &str, wanted: &str) -> bool {
    name.to_lowercase().contains(&wanted.trim().to_lowercase())
}
