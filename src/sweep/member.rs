//! A sweep member's directory: where it is, whether it is complete, its lock (held by the
//! one runner that trains it, in `DIR/locks/`), its metrics files (appended to and flushed every trial; read
//! back exactly on a resume) and its meta.json.

use crate::backend::Backend;
use crate::error::Error;
use crate::store::lock::{try_lock, FileLock};
use crate::store::write_atomic;
use crate::sweep::plan::Member;
use crate::train::meta;
use crate::train::metrics::{metrics_json, TrialMetrics, CSV_HEADER};
use crate::train::scalars::ScalarLog;
use std::path::{Path, PathBuf};

/// A member's directory.
pub fn member_dir(out: &Path, id: &str) -> PathBuf {
    out.join("members").join(id)
}

/// Renames the directory of a member planned by an earlier version (its 10-digit id, see
/// [`crate::sweep::plan::LEGACY_ID_DIGITS`]) to today's id, so its finished or saved work is
/// kept; returns whether it did. Nothing happens when today's directory exists.
pub fn adopt_legacy_dir(out: &Path, id: &str) -> Result<bool, Error> {
    let Some(legacy) = id.get(..crate::sweep::plan::LEGACY_ID_DIGITS).filter(|l| *l != id) else { return Ok(false) };
    let (old, new) = (member_dir(out, legacy), member_dir(out, id));
    if !old.is_dir() || new.exists() {
        return Ok(false);
    }
    std::fs::rename(&old, &new).map_err(|e| Error::io(&old, e))?;
    Ok(true)
}

/// Where a sweep's member locks are: `DIR/locks/<id>.lock` (beside the member directories,
/// so a locked member that has not started yet has no directory).
pub const LOCK_DIR: &str = "locks";

/// A member's lock file: one runner holds an OS advisory lock on it while the member trains
/// and evaluates (the lock dies with the process; the file stays).
pub fn lock_path(out: &Path, id: &str) -> PathBuf {
    out.join(LOCK_DIR).join(format!("{id}.lock"))
}

/// Locks a member of the sweep in `out` for this runner; None when another runner holds it.
pub fn lock_member(out: &Path, id: &str) -> Result<Option<FileLock>, Error> {
    let dir = out.join(LOCK_DIR);
    std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
    try_lock(&lock_path(out, id))
}

/// What a member's result.json says.
#[derive(Debug, Clone, PartialEq)]
pub enum Completion {
    /// It says complete.
    Complete,
    /// There is none, or it says otherwise.
    NotYet,
    /// It is there but cannot be read as JSON (why, in words).
    Unreadable(String),
}

/// What a member's result.json says.
pub fn completion(dir: &Path) -> Completion {
    let p = dir.join("result.json");
    let text = match std::fs::read(&p) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Completion::NotYet,
        Err(e) => return Completion::Unreadable(e.to_string()),
        Ok(bytes) => bytes,
    };
    match serde_json::from_slice::<serde_json::Value>(&text) {
        Err(e) => Completion::Unreadable(e.to_string()),
        Ok(v) if v["status"] == "complete" => Completion::Complete,
        Ok(_) => Completion::NotYet,
    }
}

/// Whether a member's result.json says it is complete.
pub fn is_complete(dir: &Path) -> bool {
    completion(dir) == Completion::Complete
}

/// Moves a member's directory aside to `<id>.corrupt-<n>` (the first n free), so a member
/// whose result cannot be read is retrained without losing what its directory held; returns
/// the new path.
pub fn set_aside(dir: &Path) -> Result<PathBuf, Error> {
    let name = dir.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
    let aside = (1..).map(|n| dir.with_file_name(format!("{name}.corrupt-{n}"))).find(|p| !p.exists()).expect("a free name");
    std::fs::rename(dir, &aside).map_err(|e| Error::io(dir, e))?;
    Ok(aside)
}

/// Parses a metrics.csv row (written with Rust's shortest round-trip float formatting, so
/// the values read back are exactly those written; JSON's NaN-as-null and float parsing are
/// not exact, so the CSV is what a resume reads).
pub fn parse_csv_row(line: &str) -> Option<TrialMetrics> {
    let c: Vec<&str> = line.split(',').collect();
    if c.len() != CSV_HEADER.split(',').count() {
        return None;
    }
    let f = |i: usize| c[i].parse::<f64>().ok();
    let u = |i: usize| c[i].parse::<usize>().ok();
    let b = |i: usize| c[i].parse::<bool>().ok();
    Some(TrialMetrics {
        agent: u(0)?,
        trial: u(1)?,
        kind: c[2].to_string(),
        start: u(3)?,
        steps: u(4)?,
        end: c[5].to_string(),
        xi_mean: f(6)?,
        xi_median: f(7)?,
        accuracy: f(8)?,
        q0: f(9)?,
        mc_return: f(10)?,
        mc_return_bootstrapped: f(11)?,
        total_cost: f(12)?,
        final_abs_dh_ft: f(13)?,
        final_abs_dmach: f(14)?,
        seconds_in_tolerance: f(15)?,
        captured: b(16)?,
        explore_fraction: f(17)?,
        q_positive: b(18)?,
        q_abs_max: f(19)?,
    })
}

/// Reads the rows of a metrics.csv (stopping at a torn or foreign line).
pub fn read_metrics(path: &Path) -> Vec<TrialMetrics> {
    let Ok(text) = std::fs::read_to_string(path) else { return vec![] };
    let mut lines = text.lines();
    if lines.next() != Some(CSV_HEADER) {
        return vec![];
    }
    lines.map_while(parse_csv_row).collect()
}

/// A member's metrics files, appended to and flushed every trial.
pub(crate) struct Metrics {
    jsonl: std::fs::File,
    csv: std::fs::File,
    dir: PathBuf,
    tensorboard: Option<ScalarLog>,
}

impl Metrics {
    /// Starts the files afresh with `prior` (the lines kept from an earlier run, verbatim),
    /// and with `tensorboard` a new event file (a resumed member's earlier files stay).
    pub(crate) fn create(dir: &Path, prior_jsonl: &[String], prior_csv: &[String], tensorboard: bool) -> Result<Self, Error> {
        let mut j = prior_jsonl.join("\n");
        if !j.is_empty() {
            j.push('\n');
        }
        let mut c = format!("{CSV_HEADER}\n");
        for l in prior_csv {
            c.push_str(l);
            c.push('\n');
        }
        write_atomic(&dir.join("metrics.jsonl"), &j)?;
        write_atomic(&dir.join("metrics.csv"), &c)?;
        let open = |name: &str| {
            let p = dir.join(name);
            std::fs::OpenOptions::new().append(true).open(&p).map_err(|e| Error::io(&p, e))
        };
        let tensorboard = match tensorboard {
            true => Some(ScalarLog::create(dir).map_err(|e| Error::io(dir.join("events.out.tfevents.*"), e))?),
            false => None,
        };
        Ok(Metrics { jsonl: open("metrics.jsonl")?, csv: open("metrics.csv")?, dir: dir.to_path_buf(), tensorboard })
    }

    /// Appends rows as `MetricsWriter` writes them.
    pub(crate) fn write(&mut self, rows: &[TrialMetrics]) -> Result<(), Error> {
        use std::io::Write;
        let (mut js, mut cs) = (String::new(), String::new());
        for r in rows {
            js.push_str(&metrics_json(r)?);
            js.push('\n');
            cs.push_str(&r.csv_row());
            cs.push('\n');
        }
        self.jsonl.write_all(js.as_bytes()).map_err(|e| Error::io(self.dir.join("metrics.jsonl"), e))?;
        self.csv.write_all(cs.as_bytes()).map_err(|e| Error::io(self.dir.join("metrics.csv"), e))?;
        if let Some(tb) = self.tensorboard.as_mut() {
            tb.rows(rows).map_err(|e| Error::io(tb.path(), e))?;
        }
        Ok(())
    }
}

/// Appends rows to a member's metrics.jsonl and metrics.csv.
pub(crate) fn append_metrics(dir: &Path, rows: &[TrialMetrics], tensorboard: Option<usize>) -> Result<(), Error> {
    use std::io::Write;
    if let Some(step) = tensorboard {
        let fail = |e| Error::io(dir.join("events.out.tfevents.*"), e);
        ScalarLog::create(dir).map_err(fail)?.starting_at(step as i64).rows(rows).map_err(fail)?;
    }
    let open = |name: &str| {
        let p = dir.join(name);
        std::fs::OpenOptions::new().append(true).open(&p).map_err(|e| Error::io(&p, e))
    };
    let (mut j, mut c) = (open("metrics.jsonl")?, open("metrics.csv")?);
    let mut js = String::new();
    let mut cs = String::new();
    for r in rows {
        js.push_str(&metrics_json(r)?);
        js.push('\n');
        cs.push_str(&r.csv_row());
        cs.push('\n');
    }
    j.write_all(js.as_bytes()).map_err(|e| Error::io(dir.join("metrics.jsonl"), e))?;
    c.write_all(cs.as_bytes()).map_err(|e| Error::io(dir.join("metrics.csv"), e))
}

/// Writes a member's meta.json as it starts (or resumes from trial `resumed`).
pub(crate) fn write_member_meta(dir: &Path, m: &Member, backend: &Backend, resumed: Option<usize>) -> Result<(), Error> {
    let info = meta::RunInfo { cfg: &m.cfg, backend, member: Some(&m.id), resumed_from_trial: resumed };
    meta::RunMeta::start(&info).write(dir)
}
