//! Training configs, `--set` and `--params-json`: config files (real keys with values of
//! their default's type or anything, a mutated configs/default.toml, random text), `--set`
//! overrides and `--params-json` objects resolve in bounded time to a valid configuration
//! whose saved TOML resolves to itself, or to an error naming the file, the key or the flag.

use proptest::prelude::*;
use std::time::{Duration, Instant};

use super::{config, config_key, json_value, message, mutated, toml_value, xml_edit, ENUM_WORDS};
use ftma::Error;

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
        Value::String(s) => prop_oneof![Just(s), prop::sample::select(ENUM_WORDS.to_vec()).prop_map(String::from),]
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
