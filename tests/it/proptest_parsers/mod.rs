//! Property tests of every parser and resolver on hostile input (issue 15): mutated aircraft
//! XML, controls CSVs, training configs and `--set`/`--params-json` overrides, sweep specs,
//! shard variables and time budgets, checkpoints (random bytes, flipped bytes, truncations,
//! crafted headers and shapes) and members.jsonl. Each property holds for every input: no
//! panic, and either a valid result or an [`ftma::Error`] whose message is non-empty and,
//! where it can, names the file, key or line.
//!
//! Every test runs a bounded number of cases from a fixed seed (`PROPTEST_RNG_SEED` picks
//! another, `PROPTEST_CASES` does not apply) and writes no regression files; the files a case
//! needs live in a fresh directory under the system's temporary directory, removed after it.
//!
//! One file per area: `aircraft_xml`, `controls_csv`, `config` (config files, `--set`,
//! `--params-json`), `sweep` (sweep specs, shards, time budgets, members.jsonl) and
//! `checkpoint`. This module holds what they share: the runner's configuration, temporary
//! directories, the check of an error's message, and the generators more than one area uses
//! (hostile numbers, the default config's keys, TOML and JSON values, byte edits of a file).

mod aircraft_xml;
mod checkpoint;
mod config;
mod controls_csv;
mod sweep;

use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::OnceLock;

use ftma::Error;

/// The seed used unless `PROPTEST_RNG_SEED` gives one.
const SEED: u64 = 0x00f7_3a15;

/// `cases` cases from a fixed seed, no failure persistence (no files in the repository).
fn config(cases: u32) -> ProptestConfig {
    let d = ProptestConfig::default();
    let rng_seed = match d.rng_seed {
        RngSeed::Random => RngSeed::Fixed(SEED),
        s => s,
    };
    ProptestConfig { cases, failure_persistence: None, rng_seed, max_shrink_iters: 2048, ..d }
}

/// A fresh directory `<tmp>/ftma-prop-WHAT-PID-N`, removed when dropped.
struct TempDir(PathBuf);

impl TempDir {
    fn new(what: &str) -> Self {
        static N: AtomicUsize = AtomicUsize::new(0);
        let d = std::env::temp_dir().join(format!("ftma-prop-{what}-{}-{}", std::process::id(), N.fetch_add(1, Ordering::Relaxed)));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        TempDir(d)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// An error's message, checked to be non-empty (and to hold each of `names`).
fn message(e: &Error, names: &[&str]) -> String {
    let m = e.to_string();
    assert!(!m.trim().is_empty(), "an empty error message: {e:?}");
    for n in names {
        assert!(m.contains(n), "the error does not name `{n}`: {m}");
    }
    m
}

/// Numbers as text, hostile ones included: huge, tiny, NaN, infinities, negatives, overflows
/// and things that only look like numbers.
fn number_text() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (-1.0e3f64..1.0e3).prop_map(|v| v.to_string()),
        2 => (-100i64..100).prop_map(|v| v.to_string()),
        1 => any::<f64>().prop_map(|v| format!("{v:e}")),
        1 => any::<i64>().prop_map(|v| v.to_string()),
        2 => prop::sample::select(vec![
            "NaN", "nan", "-nan", "inf", "-inf", "+inf", "infinity", "1e39", "-1e39", "3.5e38", "1e308", "1e309", "-1e309",
            "5e-324", "1e-400", "-0", "0", "0x10", "", " ", "1e", ".", "-", "+", "١", "1_000", "99999999999999999999999",
            "18446744073709551616", "9223372036854775808", "-9223372036854775809",
        ])
        .prop_map(String::from),
        1 => "[0-9eE.+-]{0,8}",
    ]
}

/// Every leaf key of configs/default.toml, dotted (a segment with a `/` kept as written).
fn config_keys() -> &'static [String] {
    static K: OnceLock<Vec<String>> = OnceLock::new();
    K.get_or_init(|| {
        fn walk(prefix: &str, t: &toml::Table, out: &mut Vec<String>) {
            for (k, v) in t {
                let key = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
                match v {
                    toml::Value::Table(t) if !t.is_empty() => walk(&key, t, out),
                    _ => out.push(key),
                }
            }
        }
        let t: toml::Table = ftma::config::DEFAULT_CONFIG.parse().unwrap();
        let mut out = vec![];
        walk("", &t, &mut out);
        // Tables, keys of maps and keys that do not exist.
        for k in [
            "task",
            "aircraft.init_props",
            "observation.ranges.h_ft",
            "observation.ranges.nosuch",
            "nosuch",
            "task.nosuch",
            "agents.x",
            "a..b",
            "",
            ".",
        ] {
            out.push(k.to_string());
        }
        out
    })
}

fn config_key() -> impl Strategy<Value = String> {
    (0..config_keys().len()).prop_map(|i| config_keys()[i].clone())
}

/// The words the configuration's string keys take (backends, trims, costs, learning rules,
/// tableaus, …), for generators of near-valid values.
pub const ENUM_WORDS: &[&str] = &[
    "cpu",
    "auto",
    "full",
    "longitudinal",
    "table3",
    "momentum",
    "integral",
    "waypoints",
    "peng",
    "watkins",
    "sarsa",
    "qlambda",
    "es",
    "pqn",
    "frozen",
    "fresh",
    "table1",
    "fine",
    "mean_reward",
    "return",
];

/// Values as TOML text (or bare words, which `--set` reads as strings).
fn toml_value() -> impl Strategy<Value = String> {
    let word = prop::sample::select(
        ENUM_WORDS
            .iter()
            .copied()
            .chain(["gpu", "h_err_ft", "mach_err", "f16", "configs/aircraft/x31a/x31a.xml", "true", "false"])
            .collect::<Vec<_>>(),
    );
    let leaf = prop_oneof![
        3 => number_text(),
        2 => (0..40i64).prop_map(|v| v.to_string()),
        1 => (0.0f64..1.0).prop_map(|v| format!("{v:?}")),
        2 => word.clone().prop_map(|w| format!("\"{w}\"")),
        1 => word.prop_map(String::from),
        1 => "\"[ -~]{0,10}\"",
        1 => "[ -~]{0,8}",
    ];
    leaf.prop_recursive(2, 8, 4, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..4).prop_map(|v| format!("[{}]", v.join(", "))),
            prop::collection::vec(("[a-z_]{1,6}", inner), 0..3)
                .prop_map(|v| format!("{{ {} }}", v.iter().map(|(k, v)| format!("{k} = {v}")).collect::<Vec<_>>().join(", "))),
        ]
    })
}

/// JSON values for `--params-json`.
fn json_value() -> impl Strategy<Value = serde_json::Value> {
    let leaf = prop_oneof![
        Just(serde_json::Value::Null),
        any::<bool>().prop_map(serde_json::Value::Bool),
        any::<i64>().prop_map(|v| v.into()),
        (0..40i64).prop_map(|v| v.into()),
        any::<f64>().prop_map(|v| serde_json::Number::from_f64(v).map(serde_json::Value::Number).unwrap_or_default()),
        (0.0f64..1.0).prop_map(|v| v.into()),
        "[ -~]{0,10}".prop_map(serde_json::Value::String),
    ];
    leaf.prop_recursive(2, 8, 4, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..4).prop_map(serde_json::Value::Array),
            prop::collection::btree_map("[a-z]{1,4}", inner, 0..3).prop_map(|m| serde_json::Value::Object(m.into_iter().collect())),
        ]
    })
}

// ---------------------------------------------------------------------------------------
// Byte edits: made for the aircraft XML, also applied to configs/default.toml and sweep specs
// ---------------------------------------------------------------------------------------

/// Tag names the aircraft parser knows (and a few it does not).
const TAGS: &[&str] = &[
    "fdm_config",
    "metrics",
    "mass_balance",
    "ground_reactions",
    "propulsion",
    "system",
    "aerodynamics",
    "axis",
    "function",
    "product",
    "sum",
    "difference",
    "quotient",
    "pow",
    "abs",
    "sin",
    "value",
    "property",
    "table",
    "tableData",
    "independentVar",
    "input",
    "output",
    "clipto",
    "min",
    "max",
    "range",
    "channel",
    "pid",
    "kp",
    "ki",
    "kd",
    "lag_filter",
    "c1",
    "actuator",
    "rate_limit",
    "deadband",
    "switch",
    "default",
    "test",
    "fcs_function",
    "summer",
    "gain",
    "kinematic",
    "integrator",
    "aerosurface_scale",
    "engine",
    "thruster",
    "tank",
    "capacity",
    "contents",
    "location",
    "x",
    "y",
    "z",
    "orient",
    "contact",
    "ixx",
    "emptywt",
    "wingarea",
    "chord",
    "milthrust",
    "tsfc",
    "interpolate1d",
    "ifthen",
    "lt",
    "frobnicate",
];

/// One edit of an aircraft file's bytes; positions are taken modulo the length.
#[derive(Debug, Clone)]
enum XmlEdit {
    Delete {
        at: usize,
        len: usize,
    },
    Duplicate {
        at: usize,
        len: usize,
        to: usize,
    },
    /// Replaces the `which`-th number with `with`.
    Number {
        which: usize,
        with: String,
    },
    /// Inserts an element (or a stray tag) at `at`.
    Tag {
        at: usize,
        text: String,
    },
    Truncate {
        at: usize,
    },
}

fn tag_text() -> impl Strategy<Value = String> {
    let name = prop_oneof![4 => prop::sample::select(TAGS).prop_map(String::from), 1 => "[a-zA-Z_!?][a-zA-Z0-9_:.-]{0,8}"];
    let body = prop_oneof![number_text(), "[ -~]{0,12}", Just(String::new())];
    (name, body, 0..6u8).prop_map(|(n, b, form)| match form {
        0 => format!("<{n}>{b}</{n}>"),
        1 => format!("<{n}/>"),
        2 => format!("<{n}>"),
        3 => format!("</{n}>"),
        4 => format!("<{n} name=\"{b}\" unit=\"FT\" file=\"{b}\">{b}</{n}>"),
        _ => format!("<{n}><value>{b}</value><property>{b}</property></{n}>"),
    })
}

fn xml_edit() -> impl Strategy<Value = XmlEdit> {
    let pos = 0..100_000usize;
    prop_oneof![
        2 => (pos.clone(), 1..64usize).prop_map(|(at, len)| XmlEdit::Delete { at, len }),
        1 => (pos.clone(), 1..256usize, pos.clone()).prop_map(|(at, len, to)| XmlEdit::Duplicate { at, len, to }),
        5 => (pos.clone(), number_text()).prop_map(|(which, with)| XmlEdit::Number { which, with }),
        2 => (pos.clone(), tag_text()).prop_map(|(at, text)| XmlEdit::Tag { at, text }),
        1 => pos.prop_map(|at| XmlEdit::Truncate { at }),
    ]
}

/// The byte ranges of the numbers in `b` (runs of digits, `.`, `-`, `+`, `e`/`E` after a
/// digit, holding a digit).
fn numbers(b: &[u8]) -> Vec<(usize, usize)> {
    let mut out = vec![];
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() || (b[i] == b'-' && b.get(i + 1).is_some_and(u8::is_ascii_digit)) {
            let s = i;
            i += 1;
            while i < b.len() && (b[i].is_ascii_digit() || b"-+.eE".contains(&b[i])) {
                i += 1;
            }
            out.push((s, i));
        } else {
            i += 1;
        }
    }
    out
}

fn apply_xml_edit(b: &mut Vec<u8>, e: &XmlEdit) {
    let n = b.len();
    let at = |p: usize| if n == 0 { 0 } else { p % (n + 1) };
    match e {
        XmlEdit::Delete { at: a, len } => {
            let s = at(*a);
            b.drain(s..(s + len).min(n));
        }
        XmlEdit::Duplicate { at: a, len, to } => {
            let s = at(*a);
            let piece = b[s..(s + len).min(n)].to_vec();
            let t = at(*to);
            b.splice(t..t, piece);
        }
        XmlEdit::Number { which, with } => {
            let nums = numbers(b);
            if !nums.is_empty() {
                let (s, e) = nums[which % nums.len()];
                b.splice(s..e, with.bytes());
            }
        }
        XmlEdit::Tag { at: a, text } => {
            let s = at(*a);
            b.splice(s..s, text.bytes());
        }
        XmlEdit::Truncate { at: a } => b.truncate(at(*a)),
    }
}

/// The default config's text with `edits` applied (byte edits, as for the XML).
fn mutated(text: &str, edits: &[XmlEdit]) -> String {
    let mut b = text.as_bytes().to_vec();
    for e in edits {
        apply_xml_edit(&mut b, e);
    }
    String::from_utf8_lossy(&b).into_owned()
}
