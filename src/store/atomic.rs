//! Writing a file so that a reader (or a rerun after a kill) sees the old content or the
//! new, never half of it: a temporary file beside the target, then a rename.

use crate::error::Error;
use std::path::Path;

/// Writes `text` to `path` atomically (a temporary file beside it, then a rename).
pub fn write_atomic(path: &Path, text: &str) -> Result<(), Error> {
    let name = path.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.tmp{}", std::process::id()));
    std::fs::write(&tmp, text).map_err(|e| Error::io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| Error::io(path, e))
}

/// Writes `value` as pretty-printed JSON to `path` atomically; a value that cannot be
/// serialised is an error naming the file (never an empty file).
pub fn write_json<T: serde::Serialize + ?Sized>(path: &Path, value: &T) -> Result<(), Error> {
    let text =
        serde_json::to_string_pretty(value).map_err(|e| Error::Serialize { what: path.display().to_string(), message: e.to_string() })?;
    write_atomic(path, &text)
}
