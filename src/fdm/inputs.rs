//! What a user writes into a flight: property names resolved to the slots a write reaches
//! ([`writable_slots`]: initial properties, controls columns), and controls files
//! (`t,<property>,...` CSV whose rows hold from their `t` on: [`Schedule`]).

use crate::error::Error;
use crate::fdm::cpu::Batch;
use crate::fdm::ir::{Model, Slot};
use crate::fdm::props::{self, Access};
use std::path::Path;

/// The spelling that reaches a property of every engine: `fcs/throttle-cmd-norm[*]` writes
/// `fcs/throttle-cmd-norm`, `fcs/throttle-cmd-norm[1]`, … (ftma's convenience; JSBSim has
/// no such name).
pub const EVERY_INDEX: &str = "[*]";

/// The slots written when a user sets `name`, with JSBSim's meaning: a bare name is index 0
/// (`fcs/throttle-cmd-norm` is engine 0's throttle alone), `name[i]` is index i, and
/// `name[*]` ([`EVERY_INDEX`]) is every index the aircraft has, 0, 1, … up to the first
/// missing one.
pub fn writable_slots(model: &Model, name: &str) -> Result<Vec<Slot>, Error> {
    let c = props::canonical(name);
    if let Some(at) = c.find(EVERY_INDEX) {
        let (head, tail) = (&c[..at], &c[at + EVERY_INDEX.len()..]);
        if tail.contains(EVERY_INDEX) {
            return Err(Error::UnknownProperty(format!("{name}: only one `[*]` may appear in a property name")));
        }
        let mut out = Vec::new();
        for i in 0.. {
            let indexed = if i == 0 { format!("{head}{tail}") } else { format!("{head}[{i}]{tail}") };
            if model.slot(&indexed).is_none() {
                break;
            }
            out.extend(writable_slots(model, &indexed)?);
        }
        if out.is_empty() {
            return Err(Error::UnknownProperty(format!("{name} (not a property of this aircraft: no {head}{tail})")));
        }
        return Ok(out);
    }
    let Some(s) = model.slot(&c) else {
        return Err(Error::UnknownProperty(format!("{name} (not a property of this aircraft)")));
    };
    if let Some(i) = props::builtin(&c) {
        if props::ACCESS[i as usize] == Access::Computed {
            return Err(Error::UnknownProperty(format!("{name} is computed by the simulation and cannot be set")));
        }
    }
    if model.slots[s as usize].constant {
        return Err(Error::UnknownProperty(format!("{name} is a constant")));
    }
    Ok(vec![s])
}

/// A parsed controls schedule.
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    /// Column names as written.
    pub names: Vec<String>,
    /// Slots each column writes.
    pub columns: Vec<Vec<Slot>>,
    /// (t, values) rows, ascending in t.
    pub rows: Vec<(f64, Vec<f32>)>,
    next: usize,
}

impl Schedule {
    /// Parses a controls CSV for `model`; errors name the file, line and column. The file
    /// must be UTF-8 (a leading byte-order mark is skipped); UTF-16 or other bytes are a CSV
    /// error naming what was found.
    pub fn parse(model: &Model, path: &Path) -> Result<Self, Error> {
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
        let file = path.display().to_string();
        let text = utf8_text(&bytes).map_err(|message| Error::Csv { file: file.clone(), message })?;
        Self::parse_text(model, text, &file)
    }

    /// Parses controls CSV text (`file` names it in errors); a leading byte-order mark is
    /// skipped.
    pub fn parse_text(model: &Model, text: &str, file: &str) -> Result<Self, Error> {
        let err = |message: String| Error::Csv { file: file.to_string(), message };
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
        let Some((_, header)) = lines.next() else {
            return Err(err("empty controls file (expected a header `t,<property>,...`)".into()));
        };
        let names: Vec<String> = header.split(',').map(|s| s.trim().to_string()).collect();
        if names.first().map(String::as_str) != Some("t") {
            return Err(err(format!("the header must start with `t`, found `{}`", names[0])));
        }
        let names: Vec<String> = names[1..].to_vec();
        let mut columns = Vec::new();
        for n in &names {
            columns.push(writable_slots(model, n).map_err(|e| err(format!("column `{n}`: {e}")))?);
        }
        let mut rows: Vec<(f64, Vec<f32>)> = Vec::new();
        for (ln, line) in lines {
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            if cells.len() != names.len() + 1 {
                return Err(err(format!("line {}: {} cells, expected {}", ln + 1, cells.len(), names.len() + 1)));
            }
            let num = |k: usize, c: &str| -> Result<f64, Error> {
                let col = if k == 0 { "t" } else { &names[k - 1] };
                match c.parse::<f64>() {
                    // Values are written into f32 slots; t stays f64.
                    Ok(v) if v.is_finite() && k > 0 && !(v as f32).is_finite() => Err(err(format!(
                        "line {}, column `{col}`: `{c}` is beyond f32's range (±{:e}): the model computes in f32",
                        ln + 1,
                        f32::MAX
                    ))),
                    Ok(v) if v.is_finite() => Ok(v),
                    _ => Err(err(format!("line {}, column `{col}`: `{c}` is not a finite number", ln + 1))),
                }
            };
            let t = num(0, cells[0])?;
            if let Some((prev, _)) = rows.last() {
                if t < *prev {
                    return Err(err(format!("line {}: t = {t} is before the previous row's t = {prev} (rows must be sorted)", ln + 1)));
                }
            }
            let mut vals = Vec::new();
            for (k, c) in cells[1..].iter().enumerate() {
                vals.push(num(k + 1, c)? as f32);
            }
            rows.push((t, vals));
        }
        Ok(Schedule { names, columns, rows, next: 0 })
    }

    /// The frames (1-based) before which a row comes into force, with that row, for a flight
    /// of `frames` frames at JSBSim's 120 Hz: frame `k` runs at t = (k − 1)·dt, and the last
    /// row with row.t ≤ t is applied before it ([`Schedule::apply`]'s rule, precomputed).
    pub fn changes(&self, frames: usize) -> Vec<(usize, usize)> {
        let mut out = Vec::new();
        let mut next = 0;
        for k in 1..=frames {
            let t = (k - 1) as f64 * crate::fdm::cpu::DT as f64;
            let mut current = None;
            while next < self.rows.len() && self.rows[next].0 <= t + 1e-9 {
                current = Some(next);
                next += 1;
            }
            if let Some(r) = current {
                out.push((k, r));
            }
            if next == self.rows.len() {
                break;
            }
        }
        out
    }

    /// Applies the row in force at time `t` (the last row with row.t ≤ t) to every
    /// instance, if a new row has come into force.
    pub fn apply(&mut self, batch: &mut Batch, t: f64) {
        let mut current = None;
        while self.next < self.rows.len() && self.rows[self.next].0 <= t + 1e-9 {
            current = Some(self.next);
            self.next += 1;
        }
        if let Some(r) = current {
            for (slots, v) in self.columns.iter().zip(&self.rows[r].1) {
                for s in slots {
                    batch.set_all(*s, *v);
                }
            }
        }
    }
}

/// A controls file's bytes as UTF-8 text, or what they are instead, in words.
fn utf8_text(bytes: &[u8]) -> Result<&str, String> {
    let save = "save it as UTF-8 (Excel: CSV UTF-8)";
    if bytes.starts_with(&[0xff, 0xfe, 0, 0]) || bytes.starts_with(&[0, 0, 0xfe, 0xff]) {
        return Err(format!("the file is UTF-32 text (it starts with a UTF-32 byte-order mark): {save}"));
    }
    if bytes.starts_with(&[0xff, 0xfe]) {
        return Err(format!("the file is UTF-16LE text (it starts with a UTF-16LE byte-order mark): {save}"));
    }
    if bytes.starts_with(&[0xfe, 0xff]) {
        return Err(format!("the file is UTF-16BE text (it starts with a UTF-16BE byte-order mark): {save}"));
    }
    // ASCII text in UTF-16 without a byte-order mark has every other byte zero.
    if let Some(at) = bytes.iter().position(|b| *b == 0) {
        let order = if at % 2 == 1 { "UTF-16LE" } else { "UTF-16BE" };
        return Err(format!("the file holds a zero byte at offset {at}: it looks like {order} text without a byte-order mark; {save}"));
    }
    std::str::from_utf8(bytes).map_err(|e| format!("the file is not UTF-8 text (invalid byte at offset {}): {save}", e.valid_up_to()))
}
