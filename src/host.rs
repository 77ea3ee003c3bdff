//! The machine a run is on: worker threads (one rayon pool set-up for every command), the
//! CPU model and the host name, for labelling results and run metadata.

use crate::error::Error;

/// Threads this process may use (`std::thread::available_parallelism`, 1 when unknown).
pub fn available_threads() -> usize {
    std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1)
}

/// A rayon pool of `threads` workers (default: [`available_threads`]).
pub fn thread_pool(threads: Option<usize>) -> Result<rayon::ThreadPool, Error> {
    let n = threads.unwrap_or_else(available_threads);
    rayon::ThreadPoolBuilder::new().num_threads(n).build().map_err(|e| Error::Usage(format!("cannot start {n} worker threads: {e}")))
}

/// /proc/cpuinfo's first "model name" (None where there is none, e.g. not Linux).
pub fn cpu_model() -> Option<String> {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()?
        .lines()
        .find(|l| l.starts_with("model name"))
        .and_then(|l| l.split_once(':'))
        .map(|(_, v)| v.trim().to_string())
}

/// The host name (Linux's kernel host name, else $HOSTNAME or $COMPUTERNAME; empty if none).
pub fn hostname() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .map(|s| s.trim().to_string())
        .or_else(|| std::env::var("HOSTNAME").ok())
        .or_else(|| std::env::var("COMPUTERNAME").ok())
        .unwrap_or_default()
}
