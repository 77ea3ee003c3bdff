//! Run directories are never overwritten by accident: `ftma train --out DIR` and
//! `ftma eval --out DIR` refuse a DIR that already holds a run's results (exit 2, naming the
//! file found) unless `--overwrite` is given, which first removes ftma's own files there
//! (so no stale trajectories, checkpoints or TensorBoard events of the old run mix with the
//! new one) and leaves anything else alone.

use crate::error::Error;
use std::path::Path;

/// Files whose presence means DIR holds results.
const RESULTS: &[&str] = &["metrics.jsonl", "metrics.csv", "summary.json", "eval.json"];
/// ftma's files and folders in a run directory, removed by `--overwrite`.
const OWN_FILES: &[&str] = &["metrics.jsonl", "metrics.csv", "summary.json", "eval.json", "meta.json", "config.toml"];
const OWN_DIRS: &[&str] = &["trajectories", "checkpoints", "plots"];

/// Makes `dir` ready for a new run: refuses earlier results unless `overwrite`, then clears
/// ftma's files of the earlier run.
pub fn prepare(dir: &Path, overwrite: bool) -> Result<(), Error> {
    if let Some(found) = RESULTS.iter().map(|f| dir.join(f)).find(|p| p.exists()) {
        if !overwrite {
            return Err(Error::Usage(format!(
                "--out {}: it already holds a run ({} exists); choose another directory or pass --overwrite to replace it",
                dir.display(),
                found.display()
            )));
        }
        for f in OWN_FILES {
            remove(&dir.join(f), false)?;
        }
        for d in OWN_DIRS {
            remove(&dir.join(d), true)?;
        }
        for e in std::fs::read_dir(dir).map_err(|e| Error::io(dir, e))?.filter_map(|e| e.ok()) {
            if e.file_name().to_string_lossy().starts_with("events.out.tfevents.") {
                remove(&e.path(), false)?;
            }
        }
    }
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))
}

fn remove(p: &Path, dir: bool) -> Result<(), Error> {
    let r = if dir { std::fs::remove_dir_all(p) } else { std::fs::remove_file(p) };
    match r {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(Error::io(p, e)),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn earlier_results_are_refused_then_cleared_with_overwrite() {
        let d = std::env::temp_dir().join(format!("ftma-outdir-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        prepare(&d, false).unwrap();
        std::fs::write(d.join("metrics.csv"), "x").unwrap();
        std::fs::write(d.join("notes.txt"), "mine").unwrap();
        std::fs::write(d.join("events.out.tfevents.1.h.2.0.ftma"), "x").unwrap();
        std::fs::create_dir_all(d.join("checkpoints")).unwrap();
        let e = prepare(&d, false).unwrap_err().to_string();
        assert!(e.contains("metrics.csv") && e.contains("--overwrite"), "{e}");
        assert!(d.join("metrics.csv").exists(), "nothing removed without --overwrite");
        prepare(&d, true).unwrap();
        assert!(!d.join("metrics.csv").exists() && !d.join("checkpoints").exists());
        assert!(!d.join("events.out.tfevents.1.h.2.0.ftma").exists());
        assert!(d.join("notes.txt").exists(), "files that are not ftma's stay");
        std::fs::remove_dir_all(&d).ok();
    }
}
