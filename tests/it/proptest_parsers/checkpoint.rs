//! Checkpoints: a real checkpoint with a byte flipped or cut short, random bytes, crafted
//! safetensors headers (any dtype, shape and offsets, header lengths up to u64::MAX) and
//! checksummed files of inconsistent, huge or consistent shapes are refused naming the file,
//! or load as a network whose tensors fit its sizes and are finite; a consistent network
//! loads back as written.

use proptest::prelude::*;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use super::{config, message, TempDir};

/// The bytes of a real checkpoint: agent 0 of one tiny training run (one agent, one trial of
/// a second, no perturbed evaluation), trained once for all the tests.
fn real_checkpoint() -> &'static [u8] {
    static C: OnceLock<Vec<u8>> = OnceLock::new();
    C.get_or_init(|| {
        let out = TempDir::new("train");
        let sets = ["agents=1", "trials=1", "task.trial_seconds=1", "eval.perturbed=0"].map(String::from);
        let cfg = ftma::TrainConfig::resolve(None, &sets).unwrap();
        ftma::train(cfg, Some(&out.0), &ftma::Reporting::new(true), &ftma::Backend::Cpu).unwrap();
        let bytes = std::fs::read(out.0.join("checkpoints/agent000.safetensors")).unwrap();
        ftma::train::checkpoint::load_agent(&out.0.join("checkpoints/agent000.safetensors")).expect("the real checkpoint loads");
        bytes
    })
}

/// Writes `bytes` as `dir`/ckpt.safetensors; its path.
fn write_ckpt(dir: &TempDir, bytes: &[u8]) -> PathBuf {
    let p = dir.0.join("ckpt.safetensors");
    std::fs::write(&p, bytes).unwrap();
    p
}

/// Reads and loads `path`: no panic; errors name the file. Whether `load_agent` succeeded.
fn read_and_load(path: &Path) -> Result<bool, TestCaseError> {
    if let Err(e) = ftma::train::checkpoint::read_safetensors(path) {
        message(&e, &["ckpt.safetensors"]);
    }
    Ok(match ftma::train::checkpoint::load_agent(path) {
        Ok((net, ages, _)) => {
            let n1 = net.inputs + 1;
            prop_assert_eq!(net.w1.len(), net.hidden * n1);
            prop_assert_eq!(net.mask.len(), net.hidden * n1);
            prop_assert_eq!(net.v1.len(), net.hidden * n1);
            prop_assert_eq!(net.w2.len(), net.outputs * (net.hidden + 1));
            prop_assert_eq!(net.v2.len(), net.outputs * (net.hidden + 1));
            prop_assert_eq!(ages.len(), net.hidden);
            prop_assert!(net.w1.iter().chain(&net.w2).chain(&net.v1).chain(&net.v2).all(|x| x.is_finite()));
            true
        }
        Err(e) => {
            message(&e, &["ckpt.safetensors"]);
            false
        }
    })
}

/// The header length, and the length of the header's JSON (before its space padding), of a
/// checkpoint's bytes.
fn header_extent(bytes: &[u8]) -> (usize, usize) {
    let n = u64::from_le_bytes(bytes[..8].try_into().unwrap()) as usize;
    let json = bytes[8..8 + n].iter().rposition(|b| *b == b'}').unwrap() + 1;
    (n, json)
}

/// A crafted safetensors header: metadata and tensor entries with any dtype, shape and
/// offsets (missing, wrong types, huge; fewer than two offsets when `short_offsets`).
fn crafted_header(short_offsets: bool) -> impl Strategy<Value = serde_json::Value> {
    use serde_json::{json, Value};
    let big = prop_oneof![4 => (0u64..80).prop_map(Value::from), 1 => any::<u64>().prop_map(Value::from), 1 => Just(Value::from(u64::MAX)), 1 => Just(json!(-1)), 1 => Just(json!("8"))];
    let list = |n: std::ops::Range<usize>| prop::collection::vec(big.clone(), n).prop_map(Value::Array);
    let field = |v: BoxedStrategy<Value>| prop_oneof![8 => v.prop_map(Some), 1 => Just(None)];
    let dtype = prop_oneof![6 => Just(json!("F32")), 1 => Just(json!("F16")), 1 => Just(json!(32))].boxed();
    let offsets = if short_offsets { list(0..2).boxed() } else { list(2..4).boxed() };
    let tensor = (field(dtype), field(list(0..4).boxed()), field(offsets)).prop_map(|(d, s, o)| {
        let mut m = serde_json::Map::new();
        for (k, v) in [("dtype", d), ("shape", s), ("data_offsets", o)] {
            if let Some(v) = v {
                m.insert(k.into(), v);
            }
        }
        Value::Object(m)
    });
    let entry = prop_oneof![8 => tensor, 1 => Just(json!(null)), 1 => Just(json!([1, 2]))];
    let meta = prop_oneof![
        Just(json!({"checksum": "fnv1a64:0000000000000000"})),
        Just(json!({"checksum": 5, "hidden": 3})),
        Just(json!("metadata")),
        Just(json!({}))
    ];
    let names = prop::sample::select(vec!["w1", "w2", "mask", "v1", "v2", "ages", "x"]);
    (prop::option::of(meta), prop::collection::btree_map(names, entry, 0..5)).prop_map(|(meta, tensors)| {
        let mut m: serde_json::Map<String, Value> = tensors.into_iter().map(|(k, v)| (k.to_string(), v)).collect();
        if let Some(meta) = meta {
            m.insert("__metadata__".into(), meta);
        }
        Value::Object(m)
    })
}

/// How a crafted file's 8-byte header length is written.
#[derive(Debug, Clone)]
enum HeaderLen {
    Exact,
    Plus(u64),
    Minus(u64),
    Raw(u64),
}

fn crafted_file(header: &serde_json::Value, len: &HeaderLen, data: &[u8]) -> Vec<u8> {
    let h = serde_json::to_vec(header).unwrap();
    let n = h.len() as u64;
    let n = match len {
        HeaderLen::Exact => n,
        HeaderLen::Plus(k) => n.saturating_add(*k),
        HeaderLen::Minus(k) => n.saturating_sub(*k),
        HeaderLen::Raw(v) => *v,
    };
    let mut out = n.to_le_bytes().to_vec();
    out.extend_from_slice(&h);
    out.extend_from_slice(data);
    out
}

fn header_len(wide: bool) -> impl Strategy<Value = HeaderLen> {
    let raw = if wide { prop_oneof![any::<u64>(), Just(u64::MAX), Just(u64::MAX - 7)].boxed() } else { (0u64..1 << 40).boxed() };
    prop_oneof![6 => Just(HeaderLen::Exact), 1 => (1u64..16).prop_map(HeaderLen::Plus), 1 => (1u64..16).prop_map(HeaderLen::Minus), 1 => raw.prop_map(HeaderLen::Raw)]
}

/// Tensors for `write_safetensors` (so their checksum is right): the network's names with
/// shapes of small or huge dimensions and a few values each.
fn checksummed_tensors(wide: bool) -> impl Strategy<Value = ftma::train::checkpoint::Tensors> {
    let dim = if wide {
        prop_oneof![6 => 0usize..24, 1 => any::<usize>(), 1 => Just(usize::MAX), 1 => Just(1usize << 32)].boxed()
    } else {
        (0usize..24).boxed()
    };
    let values = prop::collection::vec(prop_oneof![8 => -1.0f32..1.0, 1 => Just(f32::NAN), 1 => Just(f32::INFINITY)], 0..48);
    let tensor = (prop::collection::vec(dim, 0..4), values);
    let names = prop::sample::select(vec!["w1", "w2", "mask", "v1", "v2", "ages", "x"]);
    prop::collection::btree_map(names.prop_map(String::from), tensor, 0..7)
}

/// Tensors whose shapes fit one network (`w1` [hidden, n1], `w2` [outputs, hidden + 1]) with
/// dimensions up to usize::MAX, and a few values each.
fn fitting_huge_shapes() -> impl Strategy<Value = ftma::train::checkpoint::Tensors> {
    let dim = || prop_oneof![2 => 1usize..8, 1 => any::<usize>(), 1 => Just(usize::MAX), 1 => Just(1usize << 32)];
    (dim(), dim(), dim(), prop::collection::vec(-1.0f32..1.0, 0..8)).prop_map(|(hidden, n1, outputs, v)| {
        let a = vec![hidden, n1];
        let b = vec![outputs, hidden.wrapping_add(1)];
        BTreeMap::from([
            ("w1".to_string(), (a.clone(), v.clone())),
            ("mask".to_string(), (a.clone(), v.clone())),
            ("v1".to_string(), (a, v.clone())),
            ("w2".to_string(), (b.clone(), v.clone())),
            ("v2".to_string(), (b, v.clone())),
            ("ages".to_string(), (vec![hidden], v)),
        ])
    })
}

/// A network's tensors of consistent shapes `hidden × (inputs + 1)` and `outputs × (hidden + 1)`,
/// with the right number of values.
fn consistent_tensors() -> impl Strategy<Value = ftma::train::checkpoint::Tensors> {
    (1usize..6, 1usize..6, 1usize..6).prop_flat_map(|(inputs, hidden, outputs)| {
        let n1 = hidden * (inputs + 1);
        let n2 = outputs * (hidden + 1);
        let v = |n: usize| prop::collection::vec(-1.0f32..1.0, n);
        (v(n1), v(n1), v(n1), v(n2), v(n2), v(hidden)).prop_map(move |(w1, mask, v1, w2, v2, ages)| {
            let a = vec![hidden, inputs + 1];
            let b = vec![outputs, hidden + 1];
            BTreeMap::from([
                ("w1".to_string(), (a.clone(), w1)),
                ("mask".to_string(), (a.clone(), mask)),
                ("v1".to_string(), (a, v1)),
                ("w2".to_string(), (b.clone(), w2)),
                ("v2".to_string(), (b, v2)),
                ("ages".to_string(), (vec![hidden], ages)),
            ])
        })
    })
}

fn meta() -> impl Strategy<Value = ftma::train::checkpoint::Meta> {
    prop::collection::btree_map(
        prop::sample::select(vec!["hidden", "inputs", "output_bias", "layer_norm", "trial", "format"]).prop_map(String::from),
        prop_oneof![Just("true".to_string()), (0..30u32).prop_map(|v| v.to_string()), "[ -~]{0,6}"],
        0..4,
    )
}

proptest! {
    #![proptest_config(config(256))]

    /// A real checkpoint with one byte changed is refused — except a change of the header's
    /// space padding to other JSON whitespace, which the checksum does not cover (it covers
    /// the parsed tensors and metadata, not the header's bytes).
    #[test]
    fn proptest_checkpoint_byte_flips(at in any::<prop::sample::Index>(), mask in 1u8..=255) {
        let real = real_checkpoint();
        let mut b = real.to_vec();
        let i = at.index(b.len());
        b[i] ^= mask;
        let dir = TempDir::new("ckpt-flip");
        let p = write_ckpt(&dir, &b);
        if read_and_load(&p)? {
            let (n, json) = header_extent(real);
            prop_assert!((8 + json..8 + n).contains(&i) && b" \t\n\r".contains(&b[i]), "byte {} ^ {:#04x} loaded", i, mask);
        }
    }
}

proptest! {
    #![proptest_config(config(64))]

    /// Random bytes are refused, naming the file.
    #[test]
    fn proptest_checkpoint_random_bytes(prefix in prop::option::of(0u64..512), bytes in prop::collection::vec(any::<u8>(), 0..512)) {
        let dir = TempDir::new("ckpt-random");
        let mut b = prefix.map(|n| n.to_le_bytes().to_vec()).unwrap_or_default();
        b.extend_from_slice(&bytes);
        let p = write_ckpt(&dir, &b);
        prop_assert!(!read_and_load(&p)?, "random bytes loaded as a checkpoint");
    }

    /// A real checkpoint cut short anywhere is refused.
    #[test]
    fn proptest_checkpoint_truncations(at in any::<prop::sample::Index>()) {
        let real = real_checkpoint();
        let dir = TempDir::new("ckpt-cut");
        let p = write_ckpt(&dir, &real[..at.index(real.len())]);
        prop_assert!(!read_and_load(&p)?, "a truncated checkpoint loaded");
    }

    /// Crafted headers (offsets of two or three numbers) with header lengths near the file's
    /// (or below 2^40).
    #[test]
    fn proptest_checkpoint_crafted_headers(header in crafted_header(false), len in header_len(false), data in prop::collection::vec(any::<u8>(), 0..96)) {
        let dir = TempDir::new("ckpt-header");
        let p = write_ckpt(&dir, &crafted_file(&header, &len, &data));
        read_and_load(&p)?;
    }

    /// As above with fewer than two data offsets.
    #[test]
    fn proptest_checkpoint_short_offsets(header in crafted_header(true), data in prop::collection::vec(any::<u8>(), 0..96)) {
        let dir = TempDir::new("ckpt-offsets");
        let p = write_ckpt(&dir, &crafted_file(&header, &HeaderLen::Exact, &data));
        read_and_load(&p)?;
    }

    /// An empty header whose length field is written as anything up to u64::MAX.
    #[test]
    fn proptest_checkpoint_huge_header_length(len in header_len(true)) {
        let dir = TempDir::new("ckpt-len");
        let p = write_ckpt(&dir, &crafted_file(&serde_json::json!({}), &len, &[]));
        read_and_load(&p)?;
    }

    /// Files with a right checksum and tensors of inconsistent shapes (small dimensions) or
    /// non-finite values are refused; consistent ones load.
    #[test]
    fn proptest_checkpoint_checksummed_shapes(tensors in checksummed_tensors(false), meta in meta()) {
        let dir = TempDir::new("ckpt-shapes");
        let p = dir.0.join("ckpt.safetensors");
        ftma::train::checkpoint::write_safetensors(&p, &tensors, &meta).unwrap();
        read_and_load(&p)?;
    }

    /// A consistent network with a right checksum loads back as written.
    #[test]
    fn proptest_checkpoint_consistent_loads(tensors in consistent_tensors(), meta in meta()) {
        let dir = TempDir::new("ckpt-ok");
        let p = dir.0.join("ckpt.safetensors");
        ftma::train::checkpoint::write_safetensors(&p, &tensors, &meta).unwrap();
        prop_assert!(read_and_load(&p)?);
        let (net, _, _) = ftma::train::checkpoint::load_agent(&p).unwrap();
        prop_assert_eq!(&net.w1, &tensors["w1"].1);
        prop_assert_eq!(&net.w2, &tensors["w2"].1);
    }

    /// A right checksum is no proof of sane shapes: dimensions up to usize::MAX, also in
    /// shapes that fit one network (`w2`'s columns one more than `w1`'s rows).
    #[test]
    fn proptest_checkpoint_checksummed_huge_shapes(tensors in prop_oneof![checksummed_tensors(true), fitting_huge_shapes()], meta in meta()) {
        let dir = TempDir::new("ckpt-huge");
        let p = dir.0.join("ckpt.safetensors");
        ftma::train::checkpoint::write_safetensors(&p, &tensors, &meta).unwrap();
        read_and_load(&p)?;
    }
}
