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

use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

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

// ---------------------------------------------------------------------------------------
// 1. Aircraft XML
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

/// The toy aircraft's files (relative to its directory) an edit may hit: mostly the main file.
const TOY_FILES: &[&str] = &["toy.xml", "toy.xml", "toy.xml", "Systems/toyfcs.xml", "Engines/toyjet.xml"];

proptest! {
    #![proptest_config(config(64))]

    /// A mutated toy aircraft loads, or fails with a load error listing issues that each name
    /// a file and say what is wrong.
    #[test]
    fn proptest_aircraft_xml_mutations(file in 0..TOY_FILES.len(), edits in prop::collection::vec(xml_edit(), 1..4)) {
        let dir = TempDir::new("xml");
        let main = crate::common::copy_toy(&dir.0, |t| t);
        let target = dir.0.join(TOY_FILES[file]);
        let mut bytes = std::fs::read(&target).unwrap();
        for e in &edits {
            apply_xml_edit(&mut bytes, e);
        }
        std::fs::write(&target, &bytes).unwrap();
        let path = main.to_str().unwrap();
        match ftma::fdm::jsbsim::load(path, None) {
            Ok(model) => prop_assert!(!model.slots.is_empty()),
            Err(e) => {
                let m = message(&e, &[]);
                if let Error::Load { aircraft, issues } = &e {
                    prop_assert_eq!(aircraft.as_str(), path);
                    prop_assert!(!issues.is_empty(), "{}", m);
                    for i in issues {
                        prop_assert!(!i.file.as_os_str().is_empty() && !i.message.trim().is_empty(), "{:?}", i);
                    }
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// 2. Controls CSV
// ---------------------------------------------------------------------------------------

/// The toy aircraft, loaded once.
fn toy_model() -> &'static ftma::Model {
    static M: OnceLock<ftma::Model> = OnceLock::new();
    M.get_or_init(|| ftma::load_aircraft(crate::common::repo().join("tests/data/toy/toy.xml").to_str().unwrap(), None).unwrap())
}

/// Column names: writable controls of the toy, and ones that cannot be written.
const COLUMNS: &[&str] = &[
    "fcs/elevator-cmd-norm",
    "fcs/aileron-cmd-norm",
    "fcs/rudder-cmd-norm",
    "fcs/throttle-cmd-norm",
    "fcs/throttle-cmd-norm[0]",
    "fcs/pitch-trim-cmd-norm",
    "aero/alpha-rad",
    "nosuch/property",
    "",
    "t",
];

/// A near-valid controls CSV: a header of known columns and rows of (mostly) numbers, with a
/// byte-order mark, blank lines, padding, short or long rows and unsorted times now and then.
fn near_csv() -> impl Strategy<Value = String> {
    let header = prop::collection::vec(prop_oneof![6 => 0..4usize, 1 => 0..COLUMNS.len()], 0..4);
    let cell = prop_oneof![3 => (-2.0f64..2.0).prop_map(|v| v.to_string()), 1 => number_text()];
    let row = (prop_oneof![4 => (0.0f64..1.0).prop_map(Some), 1 => Just(None)], number_text(), prop::collection::vec(cell, 0..5), 0..8u8);
    (
        any::<bool>(),
        prop_oneof![6 => Just("t"), 1 => Just(" t "), 1 => Just("T"), 1 => Just("time")],
        header,
        prop::collection::vec(row, 0..8),
        any::<bool>(),
    )
        .prop_map(|(bom, t, cols, rows, crlf)| {
            let mut s = String::new();
            if bom {
                s.push('\u{feff}');
            }
            s.push_str(t);
            for c in &cols {
                s.push(',');
                s.push_str(COLUMNS[*c]);
            }
            let nl = if crlf { "\r\n" } else { "\n" };
            s.push_str(nl);
            let mut time = 0.0;
            for (dt, t_text, mut cells, shape) in rows {
                // Mostly as many cells as columns.
                if shape < 5 {
                    cells.resize(cols.len(), "0".into());
                }
                let t = match dt {
                    Some(dt) => {
                        time += dt;
                        format!("{time}")
                    }
                    None => t_text,
                };
                let line = std::iter::once(t).chain(cells).collect::<Vec<_>>();
                let sep = if shape == 7 { " , " } else { "," };
                s.push_str(&line.join(sep));
                s.push_str(nl);
                if shape == 6 {
                    s.push_str(nl);
                }
            }
            s
        })
}

fn check_schedule(text: &str) -> Result<(), TestCaseError> {
    match ftma::fdm::inputs::Schedule::parse_text(toy_model(), text, "file.csv") {
        Ok(s) => {
            prop_assert_eq!(s.names.len(), s.columns.len());
            prop_assert!(s.columns.iter().all(|c| !c.is_empty()));
            for w in s.rows.windows(2) {
                prop_assert!(w[0].0 <= w[1].0, "rows out of order: {:?}", s.rows);
            }
            for (t, v) in &s.rows {
                prop_assert!(t.is_finite() && v.iter().all(|x| x.is_finite()), "non-finite row {} {:?}", t, v);
                prop_assert_eq!(v.len(), s.names.len());
            }
            let body = text.strip_prefix('\u{feff}').unwrap_or(text);
            let lines = body.lines().filter(|l| !l.trim().is_empty()).count();
            prop_assert_eq!(s.rows.len() + 1, lines);
        }
        Err(e) => {
            let m = message(&e, &["file.csv"]);
            prop_assert!(matches!(e, Error::Csv { .. }), "{}", m);
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(256))]

    /// Random text is a schedule or a CSV error naming the file.
    #[test]
    fn proptest_controls_csv_random_text(text in prop_oneof!["\\PC{0,64}", "[t,0-9.eE+\\- \n\r\u{feff}a-z/]{0,80}"]) {
        check_schedule(&text)?;
    }

    /// A near-valid CSV is a sorted, finite schedule of its columns, or a CSV error naming the
    /// file (and the line and column where one is to blame).
    #[test]
    fn proptest_controls_csv_near_valid(text in near_csv()) {
        check_schedule(&text)?;
        if let Err(e) = ftma::fdm::inputs::Schedule::parse_text(toy_model(), &text, "file.csv") {
            let m = e.to_string();
            if m.contains("is not a finite number") || m.contains("beyond f32") || m.contains("cells, expected") {
                prop_assert!(m.contains("line "), "{}", m);
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// 3. Training configs, `--set` and `--params-json`
// ---------------------------------------------------------------------------------------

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

/// The default of a dotted key in configs/default.toml, if it has one.
fn default_of(key: &str) -> Option<toml::Value> {
    let mut v = ftma::config::DEFAULT_CONFIG.parse::<toml::Table>().ok().map(toml::Value::Table)?;
    for part in key.split('.') {
        v = v.as_table()?.get(part)?.clone();
    }
    Some(v)
}

/// Values of a default's type near it (so that many configurations are valid and the range
/// checks are reached), as TOML text.
fn typed_value(default: &toml::Value) -> BoxedStrategy<String> {
    use toml::Value;
    match default.clone() {
        Value::Integer(i) => {
            prop_oneof![Just(i), 0..=2 * i + 2, -2..3i64, Just(i64::MAX), Just(1 << 40)].prop_map(|v| v.to_string()).boxed()
        }
        Value::Float(f) => prop_oneof![Just(f), (0.0f64..2.0).prop_map(move |k| k * f), 0.0f64..1.0, -1.0f64..1.0, Just(1e300)]
            .prop_map(|v| Value::Float(v).to_string())
            .boxed(),
        Value::Boolean(_) => any::<bool>().prop_map(|v| v.to_string()).boxed(),
        Value::String(s) => prop_oneof![
            Just(s),
            prop::sample::select(vec![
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
                "return"
            ])
            .prop_map(String::from),
        ]
        .prop_map(|v| Value::String(v).to_string())
        .boxed(),
        Value::Array(a) => {
            let n = a.len();
            let elems: Vec<BoxedStrategy<String>> = a.iter().map(typed_value).collect();
            // The default's elements, each perturbed, or one element more or fewer.
            (elems, any::<bool>(), any::<bool>())
                .prop_map(move |(v, drop, dup)| {
                    let mut v = v;
                    if drop && n > 0 {
                        v.pop();
                    } else if dup && n > 0 {
                        v.push(v[0].clone());
                    }
                    format!("[{}]", v.join(", "))
                })
                .boxed()
        }
        other => Just(other.to_string()).boxed(),
    }
}

/// A key and a value for it: of its default's type half the time, else anything.
fn key_and_value() -> impl Strategy<Value = (String, String)> {
    config_key().prop_flat_map(|k| {
        let v = match default_of(&k) {
            Some(d) => prop_oneof![typed_value(&d), toml_value()].boxed(),
            None => toml_value().boxed(),
        };
        (Just(k), v)
    })
}

/// Values as TOML text (or bare words, which `--set` reads as strings).
fn toml_value() -> impl Strategy<Value = String> {
    let word = prop::sample::select(vec![
        "cpu",
        "gpu",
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
        "h_err_ft",
        "mach_err",
        "f16",
        "configs/aircraft/x31a/x31a.xml",
        "true",
        "false",
    ]);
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

/// A dotted key as a TOML key (segments that are not bare quoted).
fn toml_key(key: &str) -> String {
    key.split('.')
        .map(|s| {
            if !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-') {
                s.to_string()
            } else {
                format!("\"{s}\"")
            }
        })
        .collect::<Vec<_>>()
        .join(".")
}

/// The default config's text with `edits` applied (byte edits, as for the XML).
fn mutated(text: &str, edits: &[XmlEdit]) -> String {
    let mut b = text.as_bytes().to_vec();
    for e in edits {
        apply_xml_edit(&mut b, e);
    }
    String::from_utf8_lossy(&b).into_owned()
}

/// Config files: dotted `key = value` lines of real keys, a mutated configs/default.toml, or
/// random text.
fn config_text() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => prop::collection::vec(key_and_value(), 0..6)
            .prop_map(|kv| kv.iter().map(|(k, v)| format!("{} = {v}\n", toml_key(k))).collect::<String>()),
        2 => prop::collection::vec(xml_edit(), 1..3).prop_map(|e| mutated(ftma::config::DEFAULT_CONFIG, &e)),
        1 => "\\PC{0,64}",
    ]
}

/// `--set` arguments: `key=value` of real keys, now and then one without `=`.
fn set_args() -> impl Strategy<Value = Vec<String>> {
    let set = prop_oneof![
        8 => key_and_value().prop_map(|(k, v)| format!("{k}={v}")),
        1 => "[ -~]{0,12}",
    ];
    prop::collection::vec(set, 0..4)
}

/// A resolved configuration is valid: its values in range, its memory estimate under the
/// limit, and its saved TOML resolves to the same configuration.
fn check_config(r: Result<ftma::TrainConfig, Error>, started: Instant) -> Result<(), TestCaseError> {
    prop_assert!(started.elapsed() < Duration::from_secs(10), "resolving took {:?}", started.elapsed());
    match r {
        Ok(cfg) => {
            prop_assert!(cfg.validate().is_ok());
            prop_assert!(cfg.check_memory(cfg.agents).is_ok());
            prop_assert!(cfg.agents >= 1 && cfg.trials >= 1 && cfg.network.hidden >= 1);
            let text = cfg.to_toml().unwrap();
            let again = ftma::TrainConfig::resolve(Some(("saved.toml", &text)), &[]).unwrap();
            prop_assert_eq!(again.to_toml().unwrap(), text);
        }
        Err(e) => {
            let m = message(&e, &[]);
            prop_assert!(m.starts_with("config: ") || m.starts_with("cannot serialise"), "{}", m);
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(128))]

    /// A config file and `--set` overrides resolve to a valid configuration, or to a config
    /// error, in bounded time (huge sizes are refused by the memory estimate, not allocated).
    #[test]
    fn proptest_config_file_and_sets(text in config_text(), sets in set_args()) {
        let started = Instant::now();
        let r = ftma::TrainConfig::resolve(Some(("x.toml", &text)), &sets);
        if let Err(e) = &r {
            // A file that does not parse is named.
            if text.parse::<toml::Table>().is_err() {
                message(e, &["x.toml"]);
            }
        }
        check_config(r, started)?;
    }

    /// One `--set` of a real key over the defaults (a value that is no table): a valid
    /// configuration, or an error that names the key (its last part, or the part that is not
    /// a table) or another key whose check the new value fails.
    #[test]
    fn proptest_config_one_set((key, value) in key_and_value().prop_filter("no table", |(_, v)| !v.contains('{'))) {
        check_one_set(&key, &value)?;
    }

    /// As above with a table (an inline table, or one in an array) as the value.
    #[test]
    fn proptest_config_one_set_table(key in config_key(), value in toml_value().prop_filter("a table", |v| v.contains('{'))) {
        check_one_set(&key, &value)?;
    }

    /// `--params-json` inline objects (any JSON) become overrides or a `--params-json` error;
    /// the overrides then resolve as `--set` does.
    #[test]
    fn proptest_params_json(pairs in prop::collection::vec((config_key(), json_value()), 0..4), wrap in any::<bool>(), junk in "[ -~]{0,6}") {
        let obj: serde_json::Map<String, serde_json::Value> = pairs.into_iter().collect();
        let mut arg = serde_json::Value::Object(obj).to_string();
        if wrap {
            arg = format!("{{\"params\": {arg}}}");
        }
        if junk.starts_with('x') {
            arg.push_str(&junk);
        }
        match ftma::config::params_json::sets(&arg) {
            Ok(sets) => check_config(ftma::TrainConfig::resolve(None, &sets), Instant::now())?,
            Err(e) => {
                message(&e, &["--params-json"]);
            }
        }
    }
}

/// Checks `--set key=value` over the defaults (see `proptest_config_one_set`).
fn check_one_set(key: &str, value: &str) -> Result<(), TestCaseError> {
    let started = Instant::now();
    let set = format!("{key}={value}");
    let r = ftma::TrainConfig::resolve(None, std::slice::from_ref(&set));
    if let Err(e) = &r {
        let m = message(e, &[]);
        let last = key.rsplit('.').next().unwrap_or_default();
        let first = key.split('.').next().unwrap_or_default();
        let other_key = matches!(e, Error::InvalidValue { key, .. } if !key.is_empty());
        prop_assert!(m.contains(last) || m.contains(first) || other_key, "--set {}: {}", set, m);
    }
    check_config(r, started)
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
// 4. Sweep specs
// ---------------------------------------------------------------------------------------

/// The shipped example sweep.
const SWEEP_EXAMPLE: &str = include_str!("../../configs/sweeps/smoke-lr-lambda.toml");

/// A parameter table: some of `values`, `distribution`, `min`, `max` and a stray key.
fn parameter_table() -> impl Strategy<Value = String> {
    let values = prop::collection::vec(toml_value(), 0..4).prop_map(|v| format!("values = [{}]", v.join(", ")));
    let dist =
        prop_oneof![Just("\"uniform\"".to_string()), Just("\"log_uniform\"".to_string()), Just("\"normal\"".to_string()), toml_value()]
            .prop_map(|d| format!("distribution = {d}"));
    let min = number_text().prop_map(|v| format!("min = {v}"));
    let max = number_text().prop_map(|v| format!("max = {v}"));
    let other = prop_oneof![Just("step = 1".to_string()), toml_value().prop_map(|v| format!("values = {v}"))];
    (prop::option::of(values), prop::option::of(dist), prop::option::of(min), prop::option::of(max), prop::option::weighted(0.1, other))
        .prop_map(|(a, b, c, d, e)| format!("{{ {} }}", [a, b, c, d, e].into_iter().flatten().collect::<Vec<_>>().join(", ")))
}

/// Specs: top-level keys with random values and `[parameters]` of real and other keys, the
/// example mutated, or random text.
fn spec_text() -> impl Strategy<Value = String> {
    let top = prop::sample::select(vec!["base", "name", "method", "repeats", "seed", "samples", "description", "bogus"]);
    let top_value = prop_oneof![
        2 => Just("\"grid\"".to_string()),
        2 => Just("\"random\"".to_string()),
        2 => (-3i64..20).prop_map(|v| v.to_string()),
        3 => toml_value(),
    ];
    let param_key = prop_oneof![
        4 => config_key(),
        1 => Just("seed".to_string()),
        1 => Just("agents".to_string()),
        1 => Just("network.learning_rate".to_string()),
    ];
    let structured = (
        prop::collection::btree_map(top, top_value, 0..5),
        prop::collection::vec((param_key, prop_oneof![8 => parameter_table(), 1 => toml_value()]), 0..4),
        any::<bool>(),
    )
        .prop_map(|(top, params, header)| {
            let mut s: String = top.iter().map(|(k, v)| format!("{k} = {v}\n")).collect();
            if header || !params.is_empty() {
                s.push_str("[parameters]\n");
            }
            for (k, v) in params {
                s.push_str(&format!("\"{k}\" = {v}\n"));
            }
            s
        });
    prop_oneof![
        6 => structured,
        2 => prop::collection::vec(xml_edit(), 1..3).prop_map(|e| mutated(SWEEP_EXAMPLE, &e)),
        1 => "\\PC{0,64}",
    ]
}

proptest! {
    #![proptest_config(config(256))]

    /// A spec parses to a checked spec (at least one repeat and sample, parameters unique and
    /// in key order, non-empty value lists, ordered finite ranges) or to an error naming the
    /// file.
    #[test]
    fn proptest_sweep_spec(text in spec_text()) {
        use ftma::sweep::spec::{Domain, Spec};
        match Spec::parse("sweep.toml", &text) {
            Ok(s) => {
                prop_assert!(s.repeats >= 1 && s.samples >= 1);
                for w in s.parameters.windows(2) {
                    prop_assert!(w[0].key < w[1].key);
                }
                for p in &s.parameters {
                    prop_assert!(p.key != "seed" && p.key != "agents");
                    match &p.domain {
                        Domain::Values(v) => prop_assert!(!v.is_empty()),
                        Domain::Uniform { min, max, .. } => prop_assert!(min.is_finite() && max.is_finite() && min <= max),
                        Domain::LogUniform { min, max, .. } => prop_assert!(min.is_finite() && max.is_finite() && 0.0 < *min && min <= max),
                    }
                }
            }
            Err(e) => {
                message(&e, &["sweep.toml"]);
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// 5. Shard variables and time budgets
// ---------------------------------------------------------------------------------------

/// The scheduler variables `detect` reads.
const SHARD_VARS: &[&str] = &[
    "SLURM_ARRAY_TASK_ID",
    "SLURM_ARRAY_TASK_MIN",
    "SLURM_ARRAY_TASK_STEP",
    "SLURM_ARRAY_TASK_COUNT",
    "SLURM_ARRAY_TASK_MAX",
    "JOB_COMPLETION_INDEX",
    "AWS_BATCH_JOB_ARRAY_INDEX",
    "AWS_BATCH_JOB_ARRAY_SIZE",
    "BATCH_TASK_INDEX",
    "BATCH_TASK_COUNT",
    "SGE_TASK_ID",
    "SGE_TASK_FIRST",
    "SGE_TASK_STEPSIZE",
    "SGE_TASK_LAST",
];

/// A variable's value: small integers mostly, else `wide` ones (any i64, its extremes) when
/// `wide`, and strings that are not integers.
fn shard_value(wide: bool) -> impl Strategy<Value = String> {
    let ints = if wide {
        prop_oneof![any::<i64>(), Just(i64::MAX), Just(i64::MIN), Just(i64::MAX - 1), Just(-1i64)].boxed()
    } else {
        (-(1i64 << 31)..(1i64 << 31)).boxed()
    };
    prop_oneof![
        6 => (-3i64..20).prop_map(|v| v.to_string()),
        2 => ints.prop_map(|v| v.to_string()),
        1 => prop::sample::select(vec!["", " ", "undefined", " 3 ", "+5", "1e3", "0x1", "3.0", "-0", "99999999999999999999"]).prop_map(String::from),
        1 => "[ -~]{0,6}",
    ]
}

/// `--shard`'s text: `i/n` of numbers or anything.
fn shard_flag(wide: bool) -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (shard_value(wide), shard_value(wide)).prop_map(|(i, n)| format!("{i}/{n}")),
        1 => "[ -~]{0,8}",
    ]
}

fn check_detect(explicit: Option<String>, shards: Option<usize>, env: HashMap<&'static str, String>) -> Result<(), TestCaseError> {
    let lookup = |k: &str| env.get(k).cloned();
    match ftma::sweep::shard::detect(explicit.as_deref(), shards, &lookup) {
        Ok(s) => {
            prop_assert!(s.count >= 1 && s.index < s.count, "{:?}", s);
            prop_assert!(!s.source.is_empty());
            prop_assert!(s.takes(s.index));
            if let Some(x) = &explicit {
                prop_assert_eq!(ftma::sweep::shard::parse(x).ok(), Some((s.index, s.count)));
            }
        }
        Err(e) => {
            message(&e, &[]);
        }
    }
    Ok(())
}

fn shard_env(wide: bool) -> impl Strategy<Value = HashMap<&'static str, String>> {
    prop::collection::hash_map(prop::sample::select(SHARD_VARS), shard_value(wide), 0..6)
}

fn shards_flag() -> impl Strategy<Value = Option<usize>> {
    prop::option::of(prop_oneof![4 => 0..10usize, 1 => any::<usize>(), 1 => Just(usize::MAX)])
}

/// A duration's text: numbers with units, clock forms, and other text; `wide` numbers are
/// any u64 or f64 (beyond what a `Duration` holds).
fn budget_text(wide: bool) -> impl Strategy<Value = String> {
    let num = if wide {
        prop_oneof![
            (0u64..1000).prop_map(|v| v.to_string()),
            any::<u64>().prop_map(|v| v.to_string()),
            Just("1".repeat(30)),
            Just("9".repeat(400))
        ]
        .boxed()
    } else {
        prop_oneof![
            (0u64..1000).prop_map(|v| v.to_string()),
            (0u64..1_000_000).prop_map(|v| v.to_string()),
            (0.0f64..100.0).prop_map(|v| format!("{v:.2}"))
        ]
        .boxed()
    };
    let unit = prop::sample::select(vec!["s", "m", "h", "d", "", "x", "ms"]);
    prop_oneof![
        3 => prop::collection::vec((num.clone(), unit), 1..4).prop_map(|v| v.iter().map(|(n, u)| format!("{n}{u}")).collect()),
        2 => prop::collection::vec(num.clone(), 1..4).prop_map(|v| v.join(":")),
        2 => (num.clone(), prop::collection::vec(num, 1..4)).prop_map(|(d, v)| format!("{d}-{}", v.join(":"))),
        2 => "[0-9.smhd:\\- ]{0,12}",
        1 => "\\PC{0,10}",
    ]
}

fn check_budget(text: &str) -> Result<(), TestCaseError> {
    match ftma::sweep::time_budget::parse(text) {
        Ok(d) => prop_assert!(d > Duration::ZERO),
        Err(e) => {
            message(&e, &["--time-budget"]);
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(512))]

    /// `--shard i/n` is an index below a count of at least one, or a usage error.
    #[test]
    fn proptest_shard_parse(s in shard_flag(true)) {
        match ftma::sweep::shard::parse(&s) {
            Ok((i, n)) => prop_assert!(n >= 1 && i < n),
            Err(e) => {
                message(&e, &["--shard"]);
            }
        }
    }

    /// Scheduler variables of moderate size (|v| < 2^31): a shard with index < count and
    /// count >= 1, or a usage error.
    #[test]
    fn proptest_shard_detect(explicit in prop::option::weighted(0.2, shard_flag(false)), shards in shards_flag(), env in shard_env(false)) {
        check_detect(explicit, shards, env)?;
    }

    /// As above, with any i64 (i64::MAX and i64::MIN included).
    #[test]
    fn proptest_shard_detect_wide(explicit in prop::option::weighted(0.2, shard_flag(true)), shards in shards_flag(), env in shard_env(true)) {
        check_detect(explicit, shards, env)?;
    }

    /// A time budget of moderate numbers is a positive duration or an error naming the flag.
    #[test]
    fn proptest_time_budget(text in budget_text(false)) {
        check_budget(&text)?;
    }

    /// As above, with numbers beyond what a `Duration` holds.
    #[test]
    fn proptest_time_budget_wide(text in budget_text(true)) {
        check_budget(&text)?;
    }
}

// ---------------------------------------------------------------------------------------
// 6. Checkpoints
// ---------------------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------------------
// 7. members.jsonl
// ---------------------------------------------------------------------------------------

/// members.jsonl lines: objects with the plan's fields of any type (or missing), other JSON,
/// blank lines and text that is not JSON.
fn plan_line() -> impl Strategy<Value = String> {
    let fields =
        prop::collection::btree_map(prop::sample::select(vec!["id", "point", "repeat", "seed", "overrides", "extra"]), json_value(), 0..6)
            .prop_map(|m| serde_json::Value::Object(m.into_iter().map(|(k, v)| (k.to_string(), v)).collect()).to_string());
    prop_oneof![6 => fields, 1 => json_value().prop_map(|v| v.to_string()), 1 => Just(String::new()), 1 => "[ -~]{0,16}"]
}

proptest! {
    #![proptest_config(config(64))]

    /// Any members.jsonl is read or refused without a panic.
    #[test]
    fn proptest_members_jsonl(lines in prop::collection::vec(plan_line(), 0..6)) {
        let dir = TempDir::new("plan");
        std::fs::write(dir.0.join("members.jsonl"), lines.join("\n")).unwrap();
        if let Err(e) = ftma::sweep::collect::read_plan(&dir.0) {
            message(&e, &[]);
        }
    }
}
