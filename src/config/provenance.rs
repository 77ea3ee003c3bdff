//! Where each key of a resolved training configuration came from (the built-in default, the
//! config file, `--params-json` or `--set`) and its default when it differs: what
//! `ftma config show` prints.

use super::layers::Layers;
use super::train_config::TrainConfig;
use crate::error::Error;

/// Where a key's effective value was set last (file < --params-json < --set).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Source {
    /// The built-in default (`TrainConfig::default()`, which configs/default.toml lists).
    Default,
    /// The config file named by `--config` (or the embedded configs/default.toml).
    File(String),
    /// A key of `--params-json`.
    ParamsJson,
    /// A `--set key=value` flag.
    Set,
}

impl Source {
    /// How `ftma config show` names the source.
    pub fn label(&self) -> String {
        match self {
            Source::Default => "default".to_string(),
            Source::File(f) => f.clone(),
            Source::ParamsJson => "--params-json".to_string(),
            Source::Set => "--set".to_string(),
        }
    }
}

/// One leaf of the resolved configuration.
#[derive(Debug, Clone)]
pub struct Entry {
    /// Dotted key path, segments unquoted (e.g. `["aircraft", "init_props", "gear/gear-cmd-norm"]`).
    pub path: Vec<String>,
    /// Its effective value.
    pub value: toml::Value,
    /// Where it was set.
    pub source: Source,
    /// The built-in default, when it differs from the effective value (None: equal or no default).
    pub default: Option<toml::Value>,
}

/// Resolves `layers` as `ftma train` would and lists every leaf key with its source.
pub fn entries(layers: &Layers) -> Result<(TrainConfig, Vec<Entry>), Error> {
    let (name, text) = layers.file_text()?;
    let params = layers.params()?;
    let cfg = layers.resolve(&[])?;
    // The embedded file lists exactly the built-in defaults, so without --config every key
    // not set by --set is a default.
    let file_value: toml::Value = match &layers.file {
        Some(_) => text.parse::<toml::Table>().map(toml::Value::Table).map_err(|e| Error::Config(format!("{name}: {e}")))?,
        None => toml::Value::Table(toml::Table::new()),
    };
    let default_value = to_value(&TrainConfig::default())?;
    let mut leaves = vec![];
    flatten(&to_value(&cfg)?, &mut vec![], &mut leaves);
    let paths = |sets: &[String]| -> Vec<Vec<String>> {
        sets.iter().filter_map(|s| s.split_once('=')).map(|(k, _)| k.trim().split('.').map(str::to_string).collect()).collect()
    };
    let (set_paths, params_paths) = (paths(&layers.set), paths(&params));
    let entries = leaves
        .into_iter()
        .map(|(path, value)| {
            let source = if set_paths.iter().any(|p| path.starts_with(p)) {
                Source::Set
            } else if params_paths.iter().any(|p| path.starts_with(p)) {
                Source::ParamsJson
            } else if lookup(&file_value, &path).is_some() {
                Source::File(name.clone())
            } else {
                Source::Default
            };
            let default = lookup(&default_value, &path).filter(|d| *d != &value).cloned();
            Entry { path, value, source, default }
        })
        .collect();
    Ok((cfg, entries))
}

fn to_value(cfg: &TrainConfig) -> Result<toml::Value, Error> {
    toml::Value::try_from(cfg).map_err(|e| Error::Serialize { what: "the training configuration".into(), message: e.to_string() })
}

/// Leaves of `v` (non-table values, and empty tables) with their paths.
fn flatten(v: &toml::Value, path: &mut Vec<String>, out: &mut Vec<(Vec<String>, toml::Value)>) {
    match v.as_table() {
        Some(t) if !t.is_empty() => {
            for (k, child) in t {
                path.push(k.clone());
                flatten(child, path, out);
                path.pop();
            }
        }
        _ => out.push((path.clone(), v.clone())),
    }
}

/// The value at `path` in `v`, if any.
fn lookup<'a>(v: &'a toml::Value, path: &[String]) -> Option<&'a toml::Value> {
    path.iter().try_fold(v, |cur, k| cur.as_table()?.get(k))
}

/// A dotted TOML key, quoting segments that are not bare keys.
pub fn dotted(path: &[String]) -> String {
    path.iter()
        .map(|s| {
            if !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-') {
                s.clone()
            } else {
                toml::Value::String(s.clone()).to_string()
            }
        })
        .collect::<Vec<_>>()
        .join(".")
}
