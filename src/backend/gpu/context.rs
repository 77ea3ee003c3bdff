//! The wgpu device, set up once and shared (wgpu's hello_compute pattern): instance,
//! adapter enumeration and choice, device with the adapter's own limits.

use crate::backend::adapter::{name_matches, AdapterDesc};
use crate::error::Error;

/// A device and its queue, with the adapter it came from.
pub struct GpuContext {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub info: wgpu::AdapterInfo,
    pub desc: AdapterDesc,
    pub limits: wgpu::Limits,
}

/// A wgpu instance on the primary native APIs (Vulkan, Metal, DX12).
pub fn instance() -> wgpu::Instance {
    let mut d = wgpu::InstanceDescriptor::new_without_display_handle();
    d.backends = wgpu::Backends::PRIMARY;
    wgpu::Instance::new(d)
}

/// Every adapter of the primary APIs.
pub fn adapters() -> Vec<wgpu::Adapter> {
    let inst = instance();
    pollster::block_on(inst.enumerate_adapters(wgpu::Backends::PRIMARY))
}

/// An adapter's description.
pub fn describe(a: &wgpu::Adapter) -> AdapterDesc {
    let i = a.get_info();
    AdapterDesc {
        name: i.name.clone(),
        backend: format!("{:?}", i.backend),
        device_type: format!("{:?}", i.device_type),
        driver: i.driver.clone(),
        driver_info: i.driver_info.clone(),
        pci_bus_id: i.device_pci_bus_id.clone(),
    }
}

/// The adapter to use: the first matching `name` (any type when named and `allow_software`),
/// else the first hardware GPU (discrete before integrated), else (when `allow_software`)
/// a software one.
pub fn pick(all: &[wgpu::Adapter], name: Option<&str>, allow_software: bool) -> Option<wgpu::Adapter> {
    let ok = |a: &wgpu::Adapter| allow_software || !describe(a).is_software();
    if let Some(n) = name {
        return all.iter().find(|a| name_matches(&a.get_info().name, n) && ok(a)).cloned();
    }
    let rank = |a: &wgpu::Adapter| match a.get_info().device_type {
        wgpu::DeviceType::DiscreteGpu => 0,
        wgpu::DeviceType::IntegratedGpu => 1,
        wgpu::DeviceType::VirtualGpu => 2,
        wgpu::DeviceType::Other => 3,
        wgpu::DeviceType::Cpu => 4,
    };
    let mut v: Vec<&wgpu::Adapter> = all.iter().filter(|a| ok(a)).collect();
    v.sort_by_key(|a| rank(a));
    v.first().map(|a| (*a).clone())
}

impl GpuContext {
    /// Opens a device on `adapter` with the adapter's limits.
    pub fn new(adapter: &wgpu::Adapter) -> Result<Self, Error> {
        let limits = adapter.limits();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("ftma"),
            required_features: wgpu::Features::empty(),
            required_limits: limits.clone(),
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: wgpu::Trace::Off,
        }))
        .map_err(|e| Error::Gpu(format!("cannot open {}: {e}", adapter.get_info().name)))?;
        let info = adapter.get_info();
        Ok(GpuContext { device, queue, desc: describe(adapter), info, limits })
    }

    /// A context on the named adapter (any type), for tests: lavapipe is "llvmpipe".
    pub fn by_name(name: &str) -> Result<Self, Error> {
        let all = adapters();
        match pick(&all, Some(name), true) {
            Some(a) => Self::new(&a),
            None => Err(Error::Gpu(format!("no adapter matches '{name}'"))),
        }
    }
}
