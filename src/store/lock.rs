//! Advisory file locks (the OS's: `flock` on Unix, `LockFileEx` on Windows) that die with the
//! process holding them, so a killed process leaves no stale lock behind: the lock file stays,
//! unlocked.

use crate::error::Error;
use std::fs::{File, OpenOptions, TryLockError};
use std::path::Path;

/// An exclusive lock on a file, held until it is dropped (or the process ends).
#[derive(Debug)]
pub struct FileLock {
    _file: File,
}

/// Takes an exclusive lock on `path` (created if missing) without waiting: None when another
/// holder (another process, or another handle in this one) has it.
pub fn try_lock(path: &Path) -> Result<Option<FileLock>, Error> {
    let file = OpenOptions::new().create(true).truncate(false).write(true).open(path).map_err(|e| Error::io(path, e))?;
    match file.try_lock() {
        Ok(()) => Ok(Some(FileLock { _file: file })),
        Err(TryLockError::WouldBlock) => Ok(None),
        Err(TryLockError::Error(e)) => Err(Error::io(path, e)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_held_lock_is_refused_until_dropped() {
        let d = std::env::temp_dir().join(format!("ftma-lock-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let p = d.join("lock");
        let first = try_lock(&p).unwrap().expect("free");
        assert!(try_lock(&p).unwrap().is_none(), "held by the first handle");
        drop(first);
        assert!(try_lock(&p).unwrap().is_some(), "free again once dropped");
        std::fs::remove_dir_all(&d).ok();
    }
}
