//! Helpers of the GPU tests: the lavapipe context (or a skip), FTMA_REQUIRE_GPU.
#![allow(dead_code)]

#[cfg(feature = "gpu")]
use ftma::backend::gpu::GpuContext;
#[cfg(feature = "gpu")]
use std::sync::Arc;

/// Whether a missing adapter must fail the test rather than skip it.
pub fn require_gpu() -> bool {
    std::env::var("FTMA_REQUIRE_GPU").is_ok_and(|v| v == "1")
}

/// Without the `gpu` feature there is never an adapter: skip (or fail when required).
#[cfg(not(feature = "gpu"))]
pub fn context_or_skip(test: &str) -> Option<()> {
    assert!(!require_gpu(), "{test}: FTMA_REQUIRE_GPU=1 but ftma was built without the gpu feature");
    eprintln!("{test}: skipped, built without the gpu feature");
    None
}

/// The adapter the GPU tests use: lavapipe ("llvmpipe") unless FTMA_TEST_ADAPTER names
/// another. None (skip, with a message) when absent, a failure under FTMA_REQUIRE_GPU=1.
#[cfg(feature = "gpu")]
pub fn context_or_skip(test: &str) -> Option<Arc<GpuContext>> {
    let name = std::env::var("FTMA_TEST_ADAPTER").unwrap_or_else(|_| "llvmpipe".into());
    match GpuContext::by_name(&name) {
        Ok(c) => Some(Arc::new(c)),
        Err(e) => {
            assert!(!require_gpu(), "{test}: FTMA_REQUIRE_GPU=1 but {e} (apt-get install mesa-vulkan-drivers)");
            eprintln!("{test}: skipped, {e} (apt-get install mesa-vulkan-drivers for lavapipe)");
            None
        }
    }
}
