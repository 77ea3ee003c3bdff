//! The machine a run is on: worker threads (one rayon pool set-up for every command), the
//! CPU model and the host name, for labelling results and run metadata.

use crate::error::Error;

/// Threads this process may use (`std::thread::available_parallelism`, 1 when unknown).
pub fn available_threads() -> usize {
    std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1)
}

/// The most worker threads a pool may have: 4 × [`available_threads`] (more only adds
/// switching, and a huge count exhausts the process's threads while spawning).
pub fn max_threads() -> usize {
    4 * available_threads()
}

/// A rayon pool of `threads` workers (default: [`available_threads`]); a count outside
/// 1..=[`max_threads`] is a usage error naming `--threads`.
pub fn thread_pool(threads: Option<usize>) -> Result<rayon::ThreadPool, Error> {
    let n = threads.unwrap_or_else(available_threads);
    check_threads(n)?;
    rayon::ThreadPoolBuilder::new().num_threads(n).build().map_err(|e| Error::Usage(format!("cannot start {n} worker threads: {e}")))
}

/// Refuses a worker-thread count below 1 or above [`max_threads`].
pub fn check_threads(n: usize) -> Result<(), Error> {
    let max = max_threads();
    if (1..=max).contains(&n) {
        Ok(())
    } else {
        Err(Error::Usage(format!("--threads {n} is outside 1..={max} (at most 4 × the {} threads available)", available_threads())))
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thread_counts_are_bounded() {
        assert!(thread_pool(Some(1)).is_ok());
        for n in [0, max_threads() + 1, 100_000] {
            let e = thread_pool(Some(n)).unwrap_err();
            assert_eq!(e.exit_code(), 2);
            assert!(e.to_string().contains(&format!("--threads {n}")) && e.to_string().contains(&max_threads().to_string()), "{e}");
        }
    }
}
