//! `ftma sweep collect`: walks a sweep directory's plan (members.jsonl) and writes
//! results.csv, one row per complete member: id, point, repeat, seed, every parameter as a
//! column, then the member's summary metrics (wall time left out, so results.csv depends on
//! the simulation and learning only).

use crate::error::Error;
use crate::store::write_atomic;
use crate::sweep::member::member_dir;
use crate::sweep::plan::display;
use std::collections::BTreeSet;
use std::path::Path;

/// Summary keys left out of results.csv (timings: they differ between identical runs).
pub const LEFT_OUT: &[&str] = &["wall_s"];

/// One planned member as members.jsonl holds it.
#[derive(Debug, Clone)]
pub struct Planned {
    pub id: String,
    pub point: u64,
    pub repeat: u64,
    pub seed: u64,
    pub overrides: serde_json::Map<String, serde_json::Value>,
}

/// Reads members.jsonl: every line one member with a hex `id` (at most 16 digits, so it
/// cannot name a path outside `members/`), integer `point`, `repeat` and `seed`, and an
/// `overrides` object; anything else is an error naming the file and the line.
pub fn read_plan(dir: &Path) -> Result<Vec<Planned>, Error> {
    let p = dir.join("members.jsonl");
    let text = std::fs::read_to_string(&p).map_err(|e| Error::io(&p, e))?;
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(n, l)| planned(l).map_err(|why| Error::Config(format!("{} line {}: {why}", p.display(), n + 1))))
        .collect()
}

/// One members.jsonl line.
fn planned(line: &str) -> Result<Planned, String> {
    let v: serde_json::Value = serde_json::from_str(line).map_err(|e| e.to_string().replace(" at line 1", " at"))?;
    let int = |k: &str| v.get(k).and_then(|x| x.as_u64()).ok_or_else(|| format!("'{k}' must be a non-negative integer"));
    let id = v.get("id").and_then(|x| x.as_str()).unwrap_or_default();
    if id.is_empty() || id.len() > 16 || !id.bytes().all(|b| b.is_ascii_hexdigit()) {
        return Err(format!("'id' must be 1 to 16 hex digits, found {}", v.get("id").map_or("nothing".into(), |x| x.to_string())));
    }
    let overrides = v.get("overrides").and_then(|x| x.as_object()).ok_or("'overrides' must be an object")?;
    Ok(Planned { id: id.to_string(), point: int("point")?, repeat: int("repeat")?, seed: int("seed")?, overrides: overrides.clone() })
}

/// A JSON value as a CSV cell (null, i.e. NaN, is empty).
pub fn cell(v: &serde_json::Value) -> String {
    let s = match v {
        serde_json::Value::Null => String::new(),
        serde_json::Value::String(s) => s.clone(),
        other => match toml::Value::try_from(other) {
            Ok(t) => display(&t),
            Err(_) => other.to_string(),
        },
    };
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s
    }
}

/// A collected table: header, rows (complete members, plan order), and the planned count.
pub type Collected = (Vec<String>, Vec<Vec<String>>, usize);

/// The collected table of a sweep directory.
pub fn table(dir: &Path) -> Result<Collected, Error> {
    let plan = read_plan(dir)?;
    let keys: BTreeSet<String> = plan.iter().flat_map(|m| m.overrides.keys().cloned()).collect();
    let mut metric_keys: Option<Vec<String>> = None;
    let mut rows = vec![];
    for m in &plan {
        let p = member_dir(dir, &m.id).join("result.json");
        let Ok(text) = std::fs::read_to_string(&p) else { continue };
        let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| Error::Config(format!("{}: {e}", p.display())))?;
        if v["status"] != "complete" {
            continue;
        }
        // The cells as the run formatted them from the exact values (`row`); else from the
        // summary's numbers as JSON parsing gives them back.
        let summary = v["summary"].as_object().cloned().unwrap_or_default();
        let cells: serde_json::Map<String, serde_json::Value> = v["row"].as_object().cloned().unwrap_or_default();
        let mk = metric_keys.get_or_insert_with(|| summary.keys().filter(|k| !LEFT_OUT.contains(&k.as_str())).cloned().collect());
        let mut row = vec![m.id.clone(), m.point.to_string(), m.repeat.to_string(), m.seed.to_string()];
        row.extend(keys.iter().map(|k| m.overrides.get(k).map(cell).unwrap_or_default()));
        row.extend(mk.iter().map(|k| match cells.get(k).and_then(|c| c.as_str()) {
            Some(c) => c.to_string(),
            None => summary.get(k).map(cell).unwrap_or_default(),
        }));
        rows.push(row);
    }
    let mut header: Vec<String> = ["id", "point", "repeat", "seed"].iter().map(|s| s.to_string()).collect();
    header.extend(keys.iter().cloned());
    header.extend(metric_keys.unwrap_or_default());
    Ok((header, rows, plan.len()))
}

/// Writes DIR/results.csv (atomically); returns (complete, planned).
pub fn collect(dir: &Path, out: Option<&Path>) -> Result<(usize, usize, std::path::PathBuf), Error> {
    let (header, rows, planned) = table(dir)?;
    let mut text = header.join(",");
    text.push('\n');
    for r in &rows {
        text.push_str(&r.join(","));
        text.push('\n');
    }
    let path = out.map(Path::to_path_buf).unwrap_or_else(|| dir.join("results.csv"));
    write_atomic(&path, &text)?;
    Ok((rows.len(), planned, path))
}
