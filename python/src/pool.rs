//! The worker threads of this process: one rayon pool per process id. A forked child
//! (multiprocessing's default start on Linux, e.g. Gymnasium's `AsyncVectorEnv` or SB3's
//! `SubprocVecEnv`) inherits the parent's pool without its threads, and work sent to it
//! would wait forever; a child therefore starts its own pool on its first call. The pool has
//! `RAYON_NUM_THREADS` threads, else one per CPU.

use pyo3::exceptions::PyRuntimeError;
use pyo3::PyResult;
use rayon::ThreadPool;
use std::sync::Mutex;

/// The pool and the process it was started in.
static POOL: Mutex<Option<(u32, &'static ThreadPool)>> = Mutex::new(None);

/// This process's pool, started on first use (the parent's, after a fork, is left alone:
/// its threads are not in this process).
fn current() -> PyResult<&'static ThreadPool> {
    let pid = std::process::id();
    let mut held = POOL.lock().unwrap_or_else(|e| e.into_inner());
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

/// Runs `f` on this process's pool (every parallel loop inside it uses that pool).
pub fn run<R: Send>(f: impl FnOnce() -> R + Send) -> PyResult<R> {
    Ok(current()?.install(f))
}
