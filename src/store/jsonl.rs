//! JSON lines: each row serialised on its own line, appended to an open file in one call or
//! written as a whole file atomically (errors name the file).

use crate::error::Error;
use std::io::Write;
use std::path::Path;

/// `rows` as JSON lines, each ending in a newline (`path` names the file in errors).
fn lines<T: serde::Serialize>(rows: &[T], path: &Path) -> Result<String, Error> {
    let mut text = String::new();
    for r in rows {
        let line = serde_json::to_string(r).map_err(|e| Error::Serialize { what: path.display().to_string(), message: e.to_string() })?;
        text.push_str(&line);
        text.push('\n');
    }
    Ok(text)
}

/// Appends `rows` to `file` (opened at `path`), one JSON line each.
pub fn append_jsonl<T: serde::Serialize>(file: &mut std::fs::File, rows: &[T], path: &Path) -> Result<(), Error> {
    file.write_all(lines(rows, path)?.as_bytes()).map_err(|e| Error::io(path, e))
}

/// Writes `rows` as the whole file at `path`, one JSON line each (atomically).
pub fn write_jsonl<T: serde::Serialize>(path: &Path, rows: &[T]) -> Result<(), Error> {
    crate::store::atomic::write_atomic(path, &lines(rows, path)?)
}
