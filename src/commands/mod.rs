//! The binary's commands: each turns its clap flags (`cli`) into library calls and the
//! results into text (JSON or tables); nothing below this layer reads a flag.

pub mod aircraft_start;
pub mod bench;
pub mod bench_sweep;
pub mod bench_train;
pub mod check;
pub mod config;
pub mod devices;
pub mod fly;
pub mod plot;
pub mod signals;
pub mod sweep;
pub mod train;
pub mod trim;

use crate::error::Error;

/// `value` as pretty-printed JSON (a value that cannot be serialised is an error, never an
/// empty string).
pub fn json_text<T: serde::Serialize + ?Sized>(value: &T) -> Result<String, Error> {
    serde_json::to_string_pretty(value).map_err(|e| Error::Serialize { what: "the command's output".into(), message: e.to_string() })
}

/// `value` as one line of JSON.
pub fn json_line<T: serde::Serialize + ?Sized>(value: &T) -> Result<String, Error> {
    serde_json::to_string(value).map_err(|e| Error::Serialize { what: "the command's output".into(), message: e.to_string() })
}
