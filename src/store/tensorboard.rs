//! TensorBoard scalars (`--tensorboard`): an `events.out.tfevents.*` file in the run
//! directory, written by hand (no TensorFlow or protobuf crate). The format: a sequence of
//! TFRecords (u64 little-endian length, its masked CRC-32C, the bytes, their masked CRC-32C),
//! each an `Event` protobuf: first `file_version = "brain.Event:2"`, then one event per step
//! with `wall_time`, `step` and a `Summary` of `simple_value` scalars. This file knows only
//! (tag, step, value); which statistics of a run become scalars is `train::scalars`'s.

use std::io::Write;
use std::path::{Path, PathBuf};

/// Writes one run's event file.
pub struct EventWriter {
    file: std::io::BufWriter<std::fs::File>,
    path: PathBuf,
}

impl EventWriter {
    /// Creates `dir/events.out.tfevents.<unix seconds>.<host>.ftma` and writes the version
    /// record.
    pub fn create(dir: &Path) -> std::io::Result<Self> {
        let secs = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0);
        let host = std::fs::read_to_string("/proc/sys/kernel/hostname").map(|h| h.trim().to_string()).unwrap_or_else(|_| "host".into());
        // Unique per process and file: a second writer in the same second must not truncate
        // the first one's file.
        static FILES: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let k = FILES.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let path = dir.join(format!("events.out.tfevents.{secs}.{host}.{}.{k}.ftma", std::process::id()));
        let mut w = EventWriter { file: std::io::BufWriter::new(std::fs::File::create(&path)?), path };
        let mut event = Vec::new();
        put_double(&mut event, 1, wall_time());
        put_bytes(&mut event, 3, b"brain.Event:2");
        w.record(&event)?;
        w.file.flush()?;
        Ok(w)
    }

    /// The file written.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Writes `values` as one event at `step`, flushed.
    pub fn scalars(&mut self, step: i64, values: &[(String, f32)]) -> std::io::Result<()> {
        let mut summary = Vec::new();
        for (tag, v) in values {
            let mut value = Vec::new();
            put_bytes(&mut value, 1, tag.as_bytes());
            put_float(&mut value, 2, *v);
            put_bytes(&mut summary, 1, &value);
        }
        let mut event = Vec::new();
        put_double(&mut event, 1, wall_time());
        put_varint_field(&mut event, 2, step as u64);
        put_bytes(&mut event, 5, &summary);
        self.record(&event)?;
        self.file.flush()
    }

    fn record(&mut self, data: &[u8]) -> std::io::Result<()> {
        let len = (data.len() as u64).to_le_bytes();
        self.file.write_all(&len)?;
        self.file.write_all(&masked_crc(&len).to_le_bytes())?;
        self.file.write_all(data)?;
        self.file.write_all(&masked_crc(data).to_le_bytes())
    }
}

fn wall_time() -> f64 {
    std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs_f64()).unwrap_or(0.0)
}

fn put_varint(out: &mut Vec<u8>, mut v: u64) {
    while v >= 0x80 {
        out.push((v as u8 & 0x7f) | 0x80);
        v >>= 7;
    }
    out.push(v as u8);
}

fn put_key(out: &mut Vec<u8>, field: u32, wire: u8) {
    put_varint(out, (u64::from(field) << 3) | u64::from(wire));
}

fn put_varint_field(out: &mut Vec<u8>, field: u32, v: u64) {
    put_key(out, field, 0);
    put_varint(out, v);
}

fn put_double(out: &mut Vec<u8>, field: u32, v: f64) {
    put_key(out, field, 1);
    out.extend_from_slice(&v.to_le_bytes());
}

fn put_float(out: &mut Vec<u8>, field: u32, v: f32) {
    put_key(out, field, 5);
    out.extend_from_slice(&v.to_le_bytes());
}

fn put_bytes(out: &mut Vec<u8>, field: u32, v: &[u8]) {
    put_key(out, field, 2);
    put_varint(out, v.len() as u64);
    out.extend_from_slice(v);
}

/// CRC-32C (Castagnoli, reflected polynomial 0x82F63B78), bitwise.
pub fn crc32c(data: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in data {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 != 0 { (crc >> 1) ^ 0x82F6_3B78 } else { crc >> 1 };
        }
    }
    !crc
}

/// TFRecord's masked CRC: rotate right by 15, add a constant.
pub fn masked_crc(data: &[u8]) -> u32 {
    crc32c(data).rotate_right(15).wrapping_add(0xa282_ead8)
}

/// One scalar event read back: step, and (tag, value) pairs.
pub type ScalarEvent = (i64, Vec<(String, f32)>);

/// Reads an event file's scalar events, checking every record's CRCs (for tests and tools;
/// the error names the record).
pub fn read_scalars(path: &Path) -> Result<Vec<ScalarEvent>, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut at = 0;
    let mut events = vec![];
    let mut index = 0;
    while at < bytes.len() {
        let take = |at: usize, n: usize| bytes.get(at..at + n).ok_or_else(|| format!("record {index}: truncated"));
        let len_bytes = take(at, 8)?;
        let len = u64::from_le_bytes(len_bytes.try_into().unwrap_or_default()) as usize;
        let crc = u32::from_le_bytes(take(at + 8, 4)?.try_into().unwrap_or_default());
        if crc != masked_crc(len_bytes) {
            return Err(format!("record {index}: length CRC mismatch"));
        }
        let data = take(at + 12, len)?;
        let crc = u32::from_le_bytes(take(at + 12 + len, 4)?.try_into().unwrap_or_default());
        if crc != masked_crc(data) {
            return Err(format!("record {index}: data CRC mismatch"));
        }
        if let Some(e) = parse_event(data).map_err(|e| format!("record {index}: {e}"))? {
            events.push(e);
        }
        at += 16 + len;
        index += 1;
    }
    Ok(events)
}

/// A protobuf field: number and value.
enum Field<'a> {
    Varint(u64),
    /// A 64-bit fixed field (the wall time; not read back).
    Fixed64,
    Bytes(&'a [u8]),
    Fixed32([u8; 4]),
}

fn fields(mut data: &[u8]) -> Result<Vec<(u64, Field<'_>)>, String> {
    fn varint(data: &mut &[u8]) -> Result<u64, String> {
        let mut v = 0u64;
        for shift in (0..64).step_by(7) {
            let (&b, rest) = data.split_first().ok_or("truncated varint")?;
            *data = rest;
            v |= u64::from(b & 0x7f) << shift;
            if b & 0x80 == 0 {
                return Ok(v);
            }
        }
        Err("varint too long".into())
    }
    let mut out = vec![];
    while !data.is_empty() {
        let key = varint(&mut data)?;
        let take = |data: &mut &[u8], n: usize| -> Result<Vec<u8>, String> {
            if data.len() < n {
                return Err("truncated field".into());
            }
            let (a, b) = data.split_at(n);
            *data = b;
            Ok(a.to_vec())
        };
        let f = match key & 7 {
            0 => Field::Varint(varint(&mut data)?),
            1 => {
                take(&mut data, 8)?;
                Field::Fixed64
            }
            2 => {
                let n = varint(&mut data)? as usize;
                if data.len() < n {
                    return Err("truncated bytes".into());
                }
                let (a, b) = data.split_at(n);
                data = b;
                Field::Bytes(a)
            }
            5 => Field::Fixed32(take(&mut data, 4)?.try_into().unwrap_or_default()),
            w => return Err(format!("wire type {w}")),
        };
        out.push((key >> 3, f));
    }
    Ok(out)
}

/// An Event's step and scalar values (None for events without a summary).
fn parse_event(data: &[u8]) -> Result<Option<ScalarEvent>, String> {
    let mut step = 0i64;
    let mut values = None;
    for (n, f) in fields(data)? {
        match (n, f) {
            (2, Field::Varint(s)) => step = s as i64,
            (5, Field::Bytes(summary)) => {
                let mut vs = vec![];
                for (n, f) in fields(summary)? {
                    if let (1, Field::Bytes(value)) = (n, f) {
                        let (mut tag, mut x) = (String::new(), f32::NAN);
                        for (n, f) in fields(value)? {
                            match (n, f) {
                                (1, Field::Bytes(t)) => tag = String::from_utf8_lossy(t).to_string(),
                                (2, Field::Fixed32(b)) => x = f32::from_le_bytes(b),
                                _ => {}
                            }
                        }
                        vs.push((tag, x));
                    }
                }
                values = Some(vs);
            }
            _ => {}
        }
    }
    Ok(values.map(|v| (step, v)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc32c_matches_the_standard_check_value() {
        // The CRC-32C check value (RFC 3720 / iSCSI): "123456789" → 0xE3069283.
        assert_eq!(crc32c(b"123456789"), 0xE306_9283);
        assert_eq!(crc32c(b""), 0);
        // 32 bytes of zeros (RFC 3720 B.4): 0x8A9136AA.
        assert_eq!(crc32c(&[0u8; 32]), 0x8A91_36AA);
    }

    #[test]
    fn events_read_back_with_their_steps_and_tags() {
        let dir = std::env::temp_dir().join(format!("ftma-tb-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut w = EventWriter::create(&dir).unwrap();
        w.scalars(0, &[("train/a".into(), 1.5), ("train/b".into(), -2.0)]).unwrap();
        w.scalars(300, &[("train/a".into(), 0.25)]).unwrap();
        let path = w.path().to_path_buf();
        drop(w);
        assert!(path.file_name().unwrap().to_string_lossy().starts_with("events.out.tfevents."));
        let events = read_scalars(&path).unwrap();
        assert_eq!(events, vec![(0, vec![("train/a".into(), 1.5), ("train/b".into(), -2.0)]), (300, vec![("train/a".into(), 0.25)])]);
        // A flipped byte is caught by the CRC.
        let mut bytes = std::fs::read(&path).unwrap();
        let last = bytes.len() - 6;
        bytes[last] ^= 1;
        std::fs::write(&path, &bytes).unwrap();
        assert!(read_scalars(&path).unwrap_err().contains("CRC"));
        std::fs::remove_dir_all(&dir).ok();
    }
}
