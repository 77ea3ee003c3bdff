//! The worker threads of this process. The process that loaded the module uses rayon's
//! global pool, called directly (a hand-over to a pool's thread costs tens of µs a call,
//! which would dominate a step of one aircraft). A forked child (multiprocessing's default
//! start on Linux, e.g. Gymnasium's `AsyncVectorEnv` or SB3's `SubprocVecEnv`) inherits that
//! pool without its threads, and work sent to it would wait forever; a child therefore runs
//! its calls on a pool of its own, started on its first call. Pools have `RAYON_NUM_THREADS`
//! threads, else one per CPU.

use pyo3::exceptions::PyRuntimeError;
use pyo3::PyResult;
use rayon::ThreadPool;
use std::sync::{Mutex, OnceLock};

/// The process that loaded the module (its calls use the global pool).
static HOME: OnceLock<u32> = OnceLock::new();

/// A forked child's own pool and the process it was started in.
static CHILD_POOL: Mutex<Option<(u32, &'static ThreadPool)>> = Mutex::new(None);

/// Notes the process loading the module (called once, at import).
pub fn init() {
    HOME.get_or_init(std::process::id);
}

/// This forked child's pool, started on first use (the parent's is left alone: its threads
/// are not in this process).
fn child_pool(pid: u32) -> PyResult<&'static ThreadPool> {
    let mut held = CHILD_POOL.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((p, pool)) = *held {
        if p == pid {
            return Ok(pool);
        }
    }
    let pool = rayon::ThreadPoolBuilder::new().build().map_err(|e| PyRuntimeError::new_err(format!("cannot start worker threads: {e}")))?;
    let pool: &'static ThreadPool = Box::leak(Box::new(pool));
    *held = Some((pid, pool));
    Ok(pool)
}

/// Runs `f` with this process's worker threads: directly in the process that loaded the
/// module, on the child's own pool in a forked child.
pub fn run<R: Send>(f: impl FnOnce() -> R + Send) -> PyResult<R> {
    let pid = std::process::id();
    if HOME.get().is_none_or(|&home| home == pid) {
        return Ok(f());
    }
    Ok(child_pool(pid)?.install(f))
}
