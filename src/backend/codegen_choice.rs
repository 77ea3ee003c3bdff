//! Which generator writes the GPU kernels (`--codegen`, `FTMA_GPU_CODEGEN`): `registers`
//! (the default: the lane's slots in private variables, loaded and stored once per dispatch
//! where liveness says so) or `slots` (every slot on the state buffer, the generator before;
//! kept selectable for one release so the two are compared in one run). A process-wide
//! choice, set once by the command; a kernel built with explicit options ignores it.

use std::sync::atomic::{AtomicU8, Ordering};

/// A GPU kernel generator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Codegen {
    /// Every slot read from and written to the state buffer (the earlier generator).
    Slots,
    /// Slots in private variables; only the carried state touches the state buffer.
    #[default]
    Registers,
}

static CURRENT: AtomicU8 = AtomicU8::new(1);

impl Codegen {
    pub fn name(self) -> &'static str {
        match self {
            Codegen::Slots => "slots",
            Codegen::Registers => "registers",
        }
    }

    /// The process-wide choice (default `registers`).
    pub fn current() -> Codegen {
        if CURRENT.load(Ordering::Relaxed) == 0 {
            Codegen::Slots
        } else {
            Codegen::Registers
        }
    }

    /// Makes `self` the process-wide choice.
    pub fn select(self) {
        CURRENT.store(self as u8, Ordering::Relaxed);
    }
}
