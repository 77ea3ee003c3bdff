//! Appending JSON lines: each row serialised on its own line, written to an open file in one
//! call (errors name the file).

use crate::error::Error;
use std::io::Write;
use std::path::Path;

/// Appends `rows` to `file` (opened at `path`), one JSON line each.
pub fn append_jsonl<T: serde::Serialize>(file: &mut std::fs::File, rows: &[T], path: &Path) -> Result<(), Error> {
    let mut text = String::new();
    for r in rows {
        let line = serde_json::to_string(r).map_err(|e| Error::Serialize { what: path.display().to_string(), message: e.to_string() })?;
        text.push_str(&line);
        text.push('\n');
    }
    file.write_all(text.as_bytes()).map_err(|e| Error::io(path, e))
}
