//! Per-agent checkpoints: the network in safetensors format (little-endian f32 tensors
//! w1, mask, w2, v1, v2, ages; loadable with `safetensors.numpy.load_file`) and a JSON
//! sidecar with the resolved configuration and the agent's place in the run.

use crate::agent::network::QNet;

/// Tensors by name: (shape, values).
pub type Tensors = BTreeMap<String, (Vec<usize>, Vec<f32>)>;

/// String metadata of a checkpoint.
pub type Meta = BTreeMap<String, String>;
use crate::error::Error;
use std::collections::BTreeMap;
use std::path::Path;

/// Writes tensors (name → (shape, data)) as a safetensors file with string metadata.
pub fn write_safetensors(
    path: &Path,
    tensors: &BTreeMap<String, (Vec<usize>, Vec<f32>)>,
    meta: &BTreeMap<String, String>,
) -> Result<(), Error> {
    let ser = |e: serde_json::Error| Error::Serialize { what: path.display().to_string(), message: e.to_string() };
    let mut header = serde_json::Map::new();
    header.insert("__metadata__".into(), serde_json::to_value(meta).map_err(ser)?);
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
    let tmp = path.with_extension("safetensors.tmp");
    std::fs::write(&tmp, out).map_err(|e| Error::io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| Error::io(path, e))
}

/// Reads a safetensors file of f32 tensors.
pub fn read_safetensors(path: &Path) -> Result<(Tensors, BTreeMap<String, String>), Error> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let bad = |m: &str| Error::Config(format!("{}: not a safetensors file ({m})", path.display()));
    if bytes.len() < 8 {
        return Err(bad("too short"));
    }
    let n = u64::from_le_bytes(bytes[..8].try_into().unwrap_or([0; 8])) as usize;
    let body = bytes.get(8..8 + n).ok_or_else(|| bad("header length"))?;
    let header: serde_json::Map<String, serde_json::Value> = serde_json::from_slice(body).map_err(|e| bad(&e.to_string()))?;
    let data = &bytes[8 + n..];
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
        let shape: Vec<usize> =
            v["shape"].as_array().ok_or_else(|| bad("shape"))?.iter().map(|x| x.as_u64().unwrap_or(0) as usize).collect();
        let off: Vec<usize> =
            v["data_offsets"].as_array().ok_or_else(|| bad("offsets"))?.iter().map(|x| x.as_u64().unwrap_or(0) as usize).collect();
        let raw = data.get(off[0]..off[1]).ok_or_else(|| bad("offsets out of range"))?;
        let vals: Vec<f32> = raw.chunks_exact(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect();
        tensors.insert(k, (shape, vals));
    }
    Ok((tensors, meta))
}

/// Saves an agent's network and GA ages.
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
    write_safetensors(path, &t, &meta)
}

/// Loads an agent saved by [`save_agent`].
pub fn load_agent(path: &Path) -> Result<(QNet, Vec<u32>, Meta), Error> {
    let (t, meta) = read_safetensors(path)?;
    let get = |k: &str| t.get(k).ok_or_else(|| Error::Config(format!("{}: no tensor '{k}'", path.display())));
    let (s1, w1) = get("w1")?;
    let (s2, w2) = get("w2")?;
    let (hidden, n1) = (s1[0], s1[1]);
    let net = QNet {
        inputs: n1 - 1,
        hidden,
        outputs: s2[0],
        output_bias: meta.get("output_bias").map(|v| v == "true").unwrap_or(true),
        w1: w1.clone(),
        mask: get("mask")?.1.iter().map(|v| *v != 0.0).collect(),
        w2: w2.clone(),
        v1: get("v1")?.1.clone(),
        v2: get("v2")?.1.clone(),
    };
    let ages = get("ages")?.1.iter().map(|a| *a as u32).collect();
    Ok((net, ages, meta))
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
    }
}
