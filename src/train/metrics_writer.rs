//! A run's metrics files, metrics.jsonl and metrics.csv, appended to and flushed as each
//! trial ends (so a killed run keeps what it had), with TensorBoard scalars beside them.

use crate::train::metrics::{TrialMetrics, CSV_HEADER};
use crate::train::scalars::ScalarLog;
use std::io::Write;
use std::path::Path;

/// Writes metrics rows to metrics.jsonl and metrics.csv (flushed per trial), and optionally
/// their population statistics as TensorBoard scalars.
pub struct MetricsWriter {
    jsonl: std::io::BufWriter<std::fs::File>,
    csv: std::io::BufWriter<std::fs::File>,
    tensorboard: Option<ScalarLog>,
}

impl MetricsWriter {
    /// Creates metrics.jsonl and metrics.csv (with its header) in `dir`.
    pub fn create(dir: &Path) -> std::io::Result<Self> {
        let jsonl = std::io::BufWriter::new(std::fs::File::create(dir.join("metrics.jsonl"))?);
        let mut csv = std::io::BufWriter::new(std::fs::File::create(dir.join("metrics.csv"))?);
        writeln!(csv, "{CSV_HEADER}")?;
        Ok(MetricsWriter { jsonl, csv, tensorboard: None })
    }

    /// Also writes each batch of rows as TensorBoard scalars into `dir`.
    pub fn with_tensorboard(mut self, dir: &Path) -> std::io::Result<Self> {
        self.tensorboard = Some(ScalarLog::create(dir)?);
        Ok(self)
    }

    /// Appends `rows` (one trial of every agent, or an evaluation) and flushes.
    pub fn write(&mut self, rows: &[TrialMetrics]) -> std::io::Result<()> {
        for r in rows {
            writeln!(self.jsonl, "{}", serde_json::to_string(r).map_err(std::io::Error::other)?)?;
            writeln!(self.csv, "{}", r.csv_row())?;
        }
        self.jsonl.flush()?;
        self.csv.flush()?;
        if let Some(tb) = self.tensorboard.as_mut() {
            tb.rows(rows)?;
        }
        Ok(())
    }
}
