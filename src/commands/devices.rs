//! `ftma devices`: the GPU adapters wgpu finds (name, API, device type, driver), and which
//! one `--backend auto` would take.

use crate::error::Error;

/// Runs `ftma devices`.
pub fn run(json: bool) -> Result<String, Error> {
    let all = crate::backend::list_adapters();
    let auto = all.iter().find(|a| !a.is_software()).map(|a| a.name.clone());
    if json {
        return Ok(serde_json::json!({"adapters": all, "auto": auto}).to_string());
    }
    if all.is_empty() {
        return Ok("no GPU adapters (no Vulkan/Metal/DX12 driver); --backend auto uses the CPU executor".into());
    }
    let mut lines = vec![format!("{:<40} {:<8} {:<14} driver", "name", "backend", "device type")];
    for a in &all {
        let pci = if a.pci_bus_id.is_empty() { String::new() } else { format!("  (PCI {})", a.pci_bus_id) };
        lines.push(format!("{:<40} {:<8} {:<14} {} {}{pci}", a.name, a.backend, a.device_type, a.driver, a.driver_info));
    }
    lines.push(match auto {
        Some(n) => format!("--backend auto takes: {n}"),
        None => "--backend auto takes the CPU executor (only software adapters; name one with --backend gpu --adapter NAME)".into(),
    });
    Ok(lines.join("\n"))
}
