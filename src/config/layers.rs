//! The one layer order of a training configuration, for `ftma train`, `ftma eval`, sweeps and
//! `ftma config show` alike: the built-in defaults (configs/default.toml) < a TOML file (or,
//! without one, the embedded default preset configs/scratch-x31a.toml) < `--params-json`
//! keys < `--set key=value` overrides.

use super::params_json;
use super::train_config::TrainConfig;
use crate::error::Error;
use std::path::PathBuf;

/// The embedded default configuration (configs/default.toml, which lists every key with its
/// built-in default: the seed paper's settings).
pub const DEFAULT_CONFIG: &str = include_str!("../../configs/default.toml");

/// The preset a run without `--config` uses, over the built-in defaults: the from-scratch
/// method on the X-31A-class aircraft (its name as reported, and its text).
pub const DEFAULT_PRESET: (&str, &str) = ("configs/scratch-x31a.toml (embedded)", include_str!("../../configs/scratch-x31a.toml"));

/// Where a training configuration comes from (the library's form of the `--config`,
/// `--params-json` and `--set` flags).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Layers {
    /// A TOML config file (default: none, the embedded [`DEFAULT_PRESET`]).
    pub file: Option<PathBuf>,
    /// Overrides as one flat JSON object of dotted keys, inline or a file (default: none).
    pub params_json: Option<String>,
    /// `key=value` overrides applied last, in order (default: none).
    pub set: Vec<String>,
}

impl Layers {
    /// The config file's name and text: [`Layers::file`], else the embedded default preset.
    pub fn file_text(&self) -> Result<(String, String), Error> {
        Ok(match &self.file {
            Some(p) => super::presets::read(p)?,
            None => (DEFAULT_PRESET.0.to_string(), DEFAULT_PRESET.1.to_string()),
        })
    }

    /// The `--params-json` keys as `key=value` overrides (none without it).
    pub fn params(&self) -> Result<Vec<String>, Error> {
        match &self.params_json {
            Some(p) => params_json::sets(p),
            None => Ok(vec![]),
        }
    }

    /// Every override in the order it applies: `--params-json`'s keys, then `--set`.
    pub fn overrides(&self) -> Result<Vec<String>, Error> {
        let mut sets = self.params()?;
        sets.extend(self.set.iter().cloned());
        Ok(sets)
    }

    /// Resolves the layers, then `last` (`key=value` overrides from flags, e.g. `--backend`).
    pub fn resolve(&self, last: &[String]) -> Result<TrainConfig, Error> {
        let (name, text) = self.file_text()?;
        let mut sets = self.overrides()?;
        sets.extend(last.iter().cloned());
        TrainConfig::resolve(Some((&name, &text)), &sets)
    }
}

impl TrainConfig {
    /// Resolves defaults < `file` (its name and text) < `sets` (`key=value`), then checks
    /// keys, values and ranges (errors name the key) and the run's estimated memory
    /// ([`TrainConfig::check_memory`]).
    pub fn resolve(file: Option<(&str, &str)>, sets: &[String]) -> Result<Self, Error> {
        TrainConfig::default().resolve_over(file, sets)
    }

    /// Resolves `self` < `file` (its name and text, keys merged over `self`) < `sets`, then
    /// checks as [`TrainConfig::resolve`] does (`ftma eval` layers its flags over a
    /// checkpoint's configuration this way).
    pub fn resolve_over(&self, file: Option<(&str, &str)>, sets: &[String]) -> Result<Self, Error> {
        let base =
            toml::Value::try_from(self).map_err(|e| Error::Serialize { what: "the base configuration".into(), message: e.to_string() })?;
        let mut v = base;
        if let Some((name, text)) = file {
            let t: toml::Value = text.parse::<toml::Table>().map(toml::Value::Table).map_err(|e| Error::Config(format!("{name}: {e}")))?;
            // Maps such as init_props replace rather than merge, so a file can clear them.
            merge(&mut v, t);
        }
        for s in sets {
            let (k, val) = s.split_once('=').ok_or_else(|| Error::Config(format!("--set '{s}' is not key=value")))?;
            set_key(&mut v, k.trim(), val.trim())?;
        }
        let text = toml::to_string(&v).map_err(|e| Error::Serialize { what: "the merged configuration".into(), message: e.to_string() })?;
        let cfg: TrainConfig = toml::from_str(&text).map_err(|e| describe_toml_error(&e, &text))?;
        cfg.validate()?;
        cfg.check_memory(cfg.agents)?;
        Ok(cfg)
    }
}

/// Sets `key` (dotted path) to `value` (TOML syntax; bare words are strings) in `root`.
pub fn set_key(root: &mut toml::Value, key: &str, value: &str) -> Result<(), Error> {
    let parsed: toml::Value = match format!("v = {value}").parse::<toml::Table>() {
        Ok(t) => t["v"].clone(),
        Err(_) => toml::Value::String(value.to_string()),
    };
    let parts: Vec<&str> = key.split('.').collect();
    let mut cur = root;
    for (i, p) in parts.iter().enumerate() {
        let table = cur.as_table_mut().ok_or_else(|| Error::Config(format!("--set {key}: '{}' is not a table", parts[..i].join("."))))?;
        if i + 1 == parts.len() {
            table.insert(p.to_string(), parsed);
            return Ok(());
        }
        cur = table.entry(p.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
    }
    Ok(())
}

/// Merges `over` into `base` (tables recursively; other values replace).
pub fn merge(base: &mut toml::Value, over: toml::Value) {
    match (base, over) {
        (toml::Value::Table(b), toml::Value::Table(o)) => {
            for (k, v) in o {
                match b.get_mut(&k) {
                    Some(bv) if bv.is_table() && v.is_table() => merge(bv, v),
                    _ => {
                        b.insert(k, v);
                    }
                }
            }
        }
        (b, o) => *b = o,
    }
}

/// A deserialisation error of the merged configuration `text` in words that name the key:
/// "unknown field" reads "unknown key", and a bad value (an enum's unknown variant, a wrong
/// type) is prefixed with the dotted key it was given for.
fn describe_toml_error(e: &toml::de::Error, text: &str) -> Error {
    let message = e.message().replace("unknown field", "unknown key");
    match e.span().and_then(|s| key_at(text, s.start)) {
        Some(key) if !message.starts_with("unknown key") => Error::invalid(&key, message),
        // "unknown key `a`" under [cost] reads "unknown key `cost.a`".
        Some(key) => {
            let last = key.rsplit('.').next().unwrap_or(&key).to_string();
            Error::Config(message.replacen(&format!("`{last}`"), &format!("`{key}`"), 1))
        }
        None => Error::Config(message),
    }
}

/// The dotted key of the `key = value` line holding byte `offset` of a TOML text as
/// `toml::to_string` writes it (a `[table]` header, then bare `key = value` lines); on a
/// header line (a table given where a value belongs), the header's key.
fn key_at(text: &str, offset: usize) -> Option<String> {
    let before = text.get(..offset)?;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let line = text[line_start..].lines().next()?;
    if let Some(header) = line.trim().strip_prefix('[').and_then(|l| l.strip_suffix(']')) {
        return Some(header.trim_matches(['[', ']']).trim().to_string());
    }
    let (key, _) = line.split_once('=')?;
    let key = key.trim().trim_matches('"');
    let table = before[..line_start]
        .lines()
        .rev()
        .find_map(|l| l.trim().strip_prefix('[').and_then(|l| l.strip_suffix(']')).map(|t| t.trim().to_string()));
    Some(match table {
        Some(t) => format!("{t}.{key}"),
        None => key.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn without_a_file_a_run_uses_the_from_scratch_preset_over_the_defaults() {
        let c = Layers::default().resolve(&[]).unwrap();
        assert_eq!(c.learning.algorithm, super::super::sections::Algorithm::Pqn);
        assert!(c.envelope.enabled && c.observation.sees_targets());
        assert_eq!((c.agents, c.trials, c.cost.capture_bonus), (8, 300, 0.03));
        // Keys the preset leaves alone keep the built-in defaults.
        let mut task = TrainConfig::default().task;
        task.decision_hz = 2.0;
        assert_eq!(c.task, task);
        assert_eq!(Layers::default().file_text().unwrap().0, "configs/scratch-x31a.toml (embedded)");
    }

    #[test]
    fn a_bad_enum_value_names_its_key_and_the_allowed_values() {
        let e = TrainConfig::resolve(None, &["learning.algorithm=ppo".into()]).unwrap_err().to_string();
        assert!(e.contains("learning.algorithm") && e.contains("qlambda") && e.contains("es"), "{e}");
        let e = TrainConfig::resolve(None, &["backend=tpu".into()]).unwrap_err().to_string();
        assert!(e.contains("backend") && e.contains("auto") && e.contains("gpu"), "{e}");
        assert!(matches!(TrainConfig::resolve(None, &["cost.kind=l2".into()]), Err(Error::InvalidValue { key, .. }) if key == "cost.kind"));
    }

    #[test]
    fn layers_apply_file_then_params_json_then_set() {
        let layers = Layers {
            file: None,
            params_json: Some(r#"{"learning.gamma": 0.95, "learning.lambda": 0.4}"#.into()),
            set: vec!["learning.gamma=0.9".into()],
        };
        let cfg = layers.resolve(&["agents=3".into()]).unwrap();
        assert_eq!((cfg.learning.gamma, cfg.learning.lambda, cfg.agents), (0.9, 0.4, 3));
    }
}
