//! Per-agent checkpoints: the network in safetensors format (little-endian f32 tensors
//! w1, mask, w2, v1, v2, ages; loadable with `safetensors.numpy.load_file`) and a JSON
//! sidecar with the resolved configuration and the agent's place in the run.
//!
//! Every file carries a checksum in its metadata (`checksum`: FNV-1a 64 over the tensors'
//! names, shapes and bytes and every other metadata entry, [`checksum`]); [`load_agent`]
//! refuses a file whose checksum does not match, one without a checksum, and a network with a
//! non-finite weight, naming the file and what is wrong. [`save_agent`] also records the
//! network's identity (`inputs`, `hidden`, `outputs`) for a reader to check against its
//! configuration.

use crate::agent::network::QNet;
use crate::hash::{fnv1a, FNV1A_OFFSET};

/// Tensors by name: (shape, values).
pub type Tensors = BTreeMap<String, (Vec<usize>, Vec<f32>)>;

/// String metadata of a checkpoint.
pub type Meta = BTreeMap<String, String>;
use crate::error::Error;
use std::collections::BTreeMap;
use std::path::Path;

/// The metadata key of a file's checksum.
pub const CHECKSUM_KEY: &str = "checksum";

/// The checksum of tensors and metadata (the `checksum` entry itself left out): FNV-1a 64
/// over each tensor's name, shape and little-endian bytes, then each metadata key and value,
/// in name order, every field length-prefixed; written as `fnv1a64:` and 16 hex digits.
pub fn checksum(tensors: &Tensors, meta: &Meta) -> String {
    let mut h = FNV1A_OFFSET;
    let field = |h: u64, b: &[u8]| fnv1a(fnv1a(h, &(b.len() as u64).to_le_bytes()), b);
    for (name, (shape, data)) in tensors {
        h = field(h, name.as_bytes());
        let dims: Vec<u8> = shape.iter().flat_map(|d| (*d as u64).to_le_bytes()).collect();
        h = field(h, &dims);
        let bytes: Vec<u8> = data.iter().flat_map(|v| v.to_le_bytes()).collect();
        h = field(h, &bytes);
    }
    for (k, v) in meta.iter().filter(|(k, _)| k.as_str() != CHECKSUM_KEY) {
        h = field(h, k.as_bytes());
        h = field(h, v.as_bytes());
    }
    format!("fnv1a64:{h:016x}")
}

/// Writes tensors (name → (shape, data)) as a safetensors file with string metadata and its
/// [`checksum`] (as metadata `checksum`).
pub fn write_safetensors(
    path: &Path,
    tensors: &BTreeMap<String, (Vec<usize>, Vec<f32>)>,
    meta: &BTreeMap<String, String>,
) -> Result<(), Error> {
    let ser = |e: serde_json::Error| Error::Serialize { what: path.display().to_string(), message: e.to_string() };
    let mut meta = meta.clone();
    meta.insert(CHECKSUM_KEY.into(), checksum(tensors, &meta));
    let mut header = serde_json::Map::new();
    header.insert("__metadata__".into(), serde_json::to_value(&meta).map_err(ser)?);
    let mut offset = 0usize;
    for (name, (shape, data)) in tensors {
        let len = data.len() * 4;
        header.insert(name.clone(), serde_json::json!({"dtype": "F32", "shape": shape, "data_offsets": [offset, offset + len]}));
        offset += len;
    }
    let mut h = serde_json::to_vec(&serde_json::Value::Object(header)).map_err(ser)?;
    while !h.len().is_multiple_of(8) {
        h.push(b' ');
    }
    let mut out = Vec::with_capacity(8 + h.len() + offset);
    out.extend_from_slice(&(h.len() as u64).to_le_bytes());
    out.extend_from_slice(&h);
    for (_, data) in tensors.values() {
        for v in data {
            out.extend_from_slice(&v.to_le_bytes());
        }
    }
    // Write atomically: a reader never sees half a checkpoint.
    crate::store::atomic::write_bytes_atomic(path, &out)
}

/// Reads a safetensors file of f32 tensors.
pub fn read_safetensors(path: &Path) -> Result<(Tensors, BTreeMap<String, String>), Error> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let bad = |m: &str| Error::Config(format!("{}: not a safetensors file ({m})", path.display()));
    if bytes.len() < 8 {
        return Err(bad("too short"));
    }
    let n = u64::from_le_bytes(bytes[..8].try_into().unwrap_or([0; 8]));
    let end = usize::try_from(n).ok().and_then(|n| n.checked_add(8)).filter(|&e| e <= bytes.len());
    let Some(end) = end else {
        return Err(bad(&format!("a header of {n} bytes in a file of {}", bytes.len())));
    };
    let header: serde_json::Map<String, serde_json::Value> = serde_json::from_slice(&bytes[8..end]).map_err(|e| bad(&e.to_string()))?;
    let data = &bytes[end..];
    let mut tensors = BTreeMap::new();
    let mut meta = BTreeMap::new();
    for (k, v) in header {
        if k == "__metadata__" {
            if let Some(o) = v.as_object() {
                for (mk, mv) in o {
                    meta.insert(mk.clone(), mv.as_str().unwrap_or("").to_string());
                }
            }
            continue;
        }
        if v["dtype"] != "F32" {
            return Err(bad(&format!("tensor {k} is not F32")));
        }
        let ints = |key: &str| -> Result<Vec<usize>, Error> {
            let list = v[key].as_array().ok_or_else(|| bad(&format!("tensor {k}: no {key} list")))?;
            list.iter()
                .map(|x| x.as_u64().and_then(|u| usize::try_from(u).ok()))
                .collect::<Option<Vec<usize>>>()
                .ok_or_else(|| bad(&format!("tensor {k}: {key} must hold non-negative integers")))
        };
        let shape = ints("shape")?;
        let &[start, stop] = &ints("data_offsets")?[..] else {
            return Err(bad(&format!("tensor {k}: data_offsets must be [start, end]")));
        };
        let raw = data.get(start..stop).ok_or_else(|| bad(&format!("tensor {k}: offsets {start}..{stop} outside the data")))?;
        // The byte count must be the shape's (so no shape can claim more values than the file holds).
        let bytes_of_shape = shape.iter().try_fold(4usize, |acc, &d| acc.checked_mul(d));
        if bytes_of_shape != Some(raw.len()) {
            return Err(bad(&format!("tensor {k}: shape {shape:?} does not fit its {} bytes", raw.len())));
        }
        let vals: Vec<f32> = raw.chunks_exact(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect();
        tensors.insert(k, (shape, vals));
    }
    Ok((tensors, meta))
}

/// Saves an agent's network and GA ages (with the network's identity and the file's
/// checksum in its metadata).
pub fn save_agent(path: &Path, net: &QNet, ages: &[u32], meta: &BTreeMap<String, String>) -> Result<(), Error> {
    let n1 = net.inputs + 1;
    let nh = net.hidden + 1;
    let f = |b: &[bool]| b.iter().map(|v| if *v { 1.0 } else { 0.0 }).collect::<Vec<f32>>();
    let mut t = BTreeMap::new();
    t.insert("w1".into(), (vec![net.hidden, n1], net.w1.clone()));
    t.insert("mask".into(), (vec![net.hidden, n1], f(&net.mask)));
    t.insert("w2".into(), (vec![net.outputs, nh], net.w2.clone()));
    t.insert("v1".into(), (vec![net.hidden, n1], net.v1.clone()));
    t.insert("v2".into(), (vec![net.outputs, nh], net.v2.clone()));
    t.insert("ages".into(), (vec![net.hidden], ages.iter().map(|a| *a as f32).collect()));
    let mut meta = meta.clone();
    meta.insert("output_bias".into(), net.output_bias.to_string());
    if net.layer_norm {
        meta.insert("layer_norm".into(), "true".into());
    }
    // The network's identity, for a reader to check against its configuration.
    meta.insert("inputs".into(), net.inputs.to_string());
    meta.insert("hidden".into(), net.hidden.to_string());
    meta.insert("outputs".into(), net.outputs.to_string());
    write_safetensors(path, &t, &meta)
}

/// Loads an agent saved by [`save_agent`], after checking the file: its checksum (a file
/// changed after it was written, or one without a checksum, is refused), the tensors' shapes,
/// and that every weight is finite. Errors name the file and what is wrong.
pub fn load_agent(path: &Path) -> Result<(QNet, Vec<u32>, Meta), Error> {
    let (t, meta) = read_safetensors(path)?;
    let bad = |m: String| Error::Config(format!("{}: {m}", path.display()));
    match meta.get(CHECKSUM_KEY) {
        None => return Err(bad("no checksum in its metadata (not written by this ftma, or edited); refusing to load it".into())),
        Some(stored) => {
            let computed = checksum(&t, &meta);
            if *stored != computed {
                return Err(bad(format!(
                    "checksum mismatch (stored {stored}, computed {computed}): the file was changed after it was written"
                )));
            }
        }
    }
    let get = |k: &str| t.get(k).ok_or_else(|| bad(format!("no tensor '{k}'")));
    let (s1, _) = get("w1")?;
    let (s2, _) = get("w2")?;
    let (&[hidden, n1], &[outputs, nh]) = (&s1[..], &s2[..]) else {
        return Err(bad(format!("tensor shapes w1 {s1:?}, w2 {s2:?} are not matrices")));
    };
    if n1 == 0 || hidden.checked_add(1) != Some(nh) {
        return Err(bad(format!("tensor shapes w1 {s1:?} and w2 {s2:?} do not fit one network")));
    }
    let sized = |k: &str, n: usize| -> Result<&Vec<f32>, Error> {
        let (_, v) = get(k)?;
        if v.len() != n {
            return Err(bad(format!("tensor '{k}' has {} values, the network needs {n}", v.len())));
        }
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(bad(format!("tensor '{k}' holds a non-finite value ({}) at index {i}", v[i])));
        }
        Ok(v)
    };
    let net = QNet {
        inputs: n1 - 1,
        hidden,
        outputs,
        output_bias: meta.get("output_bias").map(|v| v == "true").unwrap_or(true),
        layer_norm: meta.get("layer_norm").is_some_and(|v| v == "true"),
        w1: sized("w1", hidden * n1)?.clone(),
        mask: sized("mask", hidden * n1)?.iter().map(|v| *v != 0.0).collect(),
        w2: sized("w2", outputs * nh)?.clone(),
        v1: sized("v1", hidden * n1)?.clone(),
        v2: sized("v2", outputs * nh)?.clone(),
    };
    let ages = sized("ages", hidden)?.iter().map(|a| *a as u32).collect();
    Ok((net, ages, meta))
}

/// A trained agent as `ftma train` leaves it: the network and GA ages, the checkpoint's
/// metadata, and its sidecar (the resolved configuration, the agent's index and trials).
#[derive(Debug, Clone)]
pub struct Trained {
    pub net: QNet,
    pub ages: Vec<u32>,
    pub meta: Meta,
    /// The configuration the agent was trained under (validated).
    pub config: crate::config::TrainConfig,
    /// The agent's index in its run.
    pub agent: usize,
    /// Trials it was trained for.
    pub trials: usize,
}

/// The sidecar of a checkpoint: the `.json` beside it.
pub fn sidecar_of(checkpoint: &Path) -> std::path::PathBuf {
    checkpoint.with_extension("json")
}

/// Refuses a checkpoint that is not there, or whose sidecar is not (a not-found I/O error
/// naming the missing file).
pub fn check_files(checkpoint: &Path) -> Result<(), Error> {
    let missing = |path: &Path, why: String| Err(Error::io(path, std::io::Error::new(std::io::ErrorKind::NotFound, why)));
    if !checkpoint.is_file() {
        return missing(checkpoint, "no such file (ftma train writes DIR/checkpoints/agentNNN.safetensors)".into());
    }
    let side_path = sidecar_of(checkpoint);
    if !side_path.is_file() {
        let why = format!("the sidecar of {} (config and agent, written beside it by ftma train) is missing", checkpoint.display());
        return missing(&side_path, why);
    }
    Ok(())
}

/// Loads the agent at `checkpoint` (an `agentNNN.safetensors` with its `.json` sidecar beside
/// it) and checks that the weights belong to the sidecar: the aircraft, agent, trials and
/// network size recorded in the file equal the sidecar's and its configuration's. Errors
/// name the file and what is wrong.
pub fn load_trained(checkpoint: &Path) -> Result<Trained, Error> {
    check_files(checkpoint)?;
    let side_path = sidecar_of(checkpoint);
    let side: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&side_path).map_err(|e| Error::io(&side_path, e))?)
        .map_err(|e| Error::Config(format!("{}: {e}", side_path.display())))?;
    let config: crate::config::TrainConfig =
        serde_json::from_value(side["config"].clone()).map_err(|e| Error::Config(format!("{}: config: {e}", side_path.display())))?;
    config.validate()?;
    let (net, ages, meta) = load_agent(checkpoint)?;
    let agent_of = side["agent"].as_u64().map(|v| v.to_string());
    let trials_of = side["trials"].as_u64().map(|v| v.to_string());
    let aircraft_of = side["aircraft"].as_str().map(str::to_string);
    // The checkpoint's identity against its sidecar and its configuration (the network's
    // shape against a task's tableau: [`Trained::check_tableau`]).
    let want: [(&str, Option<String>, &str); 6] = [
        ("aircraft", Some(config.aircraft.name.clone()), "the sidecar's configuration"),
        ("aircraft", aircraft_of, "the sidecar"),
        ("agent", agent_of, "the sidecar"),
        ("trials", trials_of, "the sidecar"),
        ("inputs", Some(crate::task::observation::N.to_string()), "the observation"),
        ("hidden", Some(config.network.hidden.to_string()), "the sidecar's configuration"),
    ];
    for (key, expected, whose) in want {
        check_identity(checkpoint, &meta, key, expected.as_deref(), whose)?;
    }
    let agent = side["agent"].as_u64().unwrap_or(0) as usize;
    let trials = side["trials"].as_u64().unwrap_or(0) as usize;
    Ok(Trained { net, ages, meta, config, agent, trials })
}

impl Trained {
    /// Refuses a task whose tableau the network cannot act on (another number of actions
    /// than its outputs and its recorded tableau), naming the checkpoint.
    pub fn check_tableau(&self, checkpoint: &Path, actions: usize) -> Result<(), Error> {
        let n = actions.to_string();
        check_identity(checkpoint, &self.meta, "tableau", Some(&n), "the configured tableau")?;
        check_identity(checkpoint, &self.meta, "outputs", Some(&n), "the configured tableau")?;
        if self.net.outputs != actions || self.net.inputs != crate::task::observation::N || self.net.hidden != self.config.network.hidden {
            return Err(Error::Config(format!("{}: the network does not match the configured tableau/observation", checkpoint.display())));
        }
        Ok(())
    }
}

/// One entry of a checkpoint's identity (its metadata `key`) must equal `expected` (what
/// `whose` says); a missing entry or another value is refused, naming the checkpoint (exit 3).
fn check_identity(checkpoint: &Path, meta: &Meta, key: &str, expected: Option<&str>, whose: &str) -> Result<(), Error> {
    let found = meta.get(key).map(String::as_str);
    if found.is_some() && found == expected {
        return Ok(());
    }
    Err(Error::Config(format!(
        "{}: the weights do not belong to {}: checkpoint {key} is {}, {whose} says {}",
        checkpoint.display(),
        sidecar_of(checkpoint).display(),
        found.map_or("missing".to_string(), |v| format!("'{v}'")),
        expected.map_or("nothing".to_string(), |v| format!("'{v}'"))
    )))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Pcg32;

    #[test]
    fn agent_round_trips() {
        let mut rng = Pcg32::new(5, 0);
        let net = QNet::new(16, 20, 5, 0.5, true, &mut rng);
        let ages: Vec<u32> = (0..20).collect();
        let dir = std::env::temp_dir().join(format!("ftma-ckpt-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("a.safetensors");
        save_agent(&p, &net, &ages, &BTreeMap::from([("trial".to_string(), "7".to_string())])).unwrap();
        let (back, ages2, meta) = load_agent(&p).unwrap();
        assert_eq!(back, net);
        assert_eq!(ages2, ages);
        assert_eq!(meta["trial"], "7");
        // The header length is a multiple of 8 and the file starts with it, per the format.
        let bytes = std::fs::read(&p).unwrap();
        let n = u64::from_le_bytes(bytes[..8].try_into().unwrap());
        assert_eq!(n % 8, 0);
        // A changed byte, a NaN weight (with a matching checksum) and a missing checksum are
        // refused, naming the file and what is wrong.
        let mut flipped = bytes.clone();
        let last = flipped.len() - 1;
        flipped[last] ^= 0x01;
        std::fs::write(&p, &flipped).unwrap();
        let e = load_agent(&p).unwrap_err().to_string();
        assert!(e.contains("a.safetensors") && e.contains("checksum mismatch"), "{e}");
        let (mut t, m) = read_safetensors(&{
            std::fs::write(&p, &bytes).unwrap();
            p.clone()
        })
        .unwrap();
        t.get_mut("w2").unwrap().1[3] = f32::NAN;
        write_safetensors(&p, &t, &m).unwrap();
        let e = load_agent(&p).unwrap_err().to_string();
        assert!(e.contains("a.safetensors") && e.contains("'w2'") && e.contains("non-finite"), "{e}");
        assert_eq!(meta["hidden"], "20");
        std::fs::remove_dir_all(&dir).ok();
    }
}
