//! Writing a file so that a reader (or a rerun after a kill) sees the old content or the
//! new, never half of it: a temporary file beside the target, then a rename. A write that
//! fails (a full disk, a file-size limit) removes its temporary file.

use crate::error::Error;
use std::path::Path;

/// Writes `text` to `path` atomically (a temporary file beside it, then a rename).
pub fn write_atomic(path: &Path, text: &str) -> Result<(), Error> {
    write_bytes_atomic(path, text.as_bytes())
}

/// Writes `bytes` to `path` atomically (a temporary file beside it, then a rename); on a
/// failure the temporary file is removed and the error names the file.
pub fn write_bytes_atomic(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    let name = path.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.tmp{}", std::process::id()));
    let written = std::fs::write(&tmp, bytes)
        .map_err(|e| Error::io(path, e))
        .and_then(|_| std::fs::rename(&tmp, path).map_err(|e| Error::io(path, e)));
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written
}

/// Writes `value` as pretty-printed JSON to `path` atomically; a value that cannot be
/// serialised is an error naming the file (never an empty file).
pub fn write_json<T: serde::Serialize + ?Sized>(path: &Path, value: &T) -> Result<(), Error> {
    let text =
        serde_json::to_string_pretty(value).map_err(|e| Error::Serialize { what: path.display().to_string(), message: e.to_string() })?;
    write_atomic(path, &text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_write_leaves_no_temporary_file() {
        let dir = std::env::temp_dir().join(format!("ftma-atomic-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        // The target is a non-empty directory: the rename fails after the write.
        std::fs::create_dir_all(dir.join("target/inside")).unwrap();
        let e = write_atomic(&dir.join("target"), "text").unwrap_err().to_string();
        assert!(e.contains("target"), "{e}");
        let left: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(left, ["target"], "{left:?}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
