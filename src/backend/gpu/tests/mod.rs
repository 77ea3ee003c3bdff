//! The GPU backend's own tests, inside the crate because they read its internals (the
//! generated module, the Rust-owned layouts, every op's emission): the layouts against the
//! WGSL as built ([`layout`], naga, no GPU needed) and every IR op on the device against the
//! CPU interpreter ([`ops`], lavapipe), and the register generator against the slot
//! generator ([`codegen`]). A missing adapter skips a device test with a message,
//! and fails it under FTMA_REQUIRE_GPU=1.

mod codegen;
mod layout;
mod ops;

use super::GpuContext;
use std::sync::Arc;

/// The adapter the GPU tests use: lavapipe ("llvmpipe") unless FTMA_TEST_ADAPTER names
/// another. None (skip, with a message) when absent, a failure under FTMA_REQUIRE_GPU=1.
fn context_or_skip(test: &str) -> Option<Arc<GpuContext>> {
    let name = std::env::var("FTMA_TEST_ADAPTER").unwrap_or_else(|_| "llvmpipe".into());
    let require = std::env::var("FTMA_REQUIRE_GPU").is_ok_and(|v| v == "1");
    match GpuContext::by_name(&name) {
        Ok(c) => Some(Arc::new(c)),
        Err(e) => {
            assert!(!require, "{test}: FTMA_REQUIRE_GPU=1 but {e} (apt-get install mesa-vulkan-drivers)");
            eprintln!("{test}: skipped, {e} (apt-get install mesa-vulkan-drivers for lavapipe)");
            None
        }
    }
}
