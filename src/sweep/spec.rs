//! The sweep spec (TOML): a base training config, a search method, seeds, and the
//! parameters to vary over any config key. Everything is checked when the spec is read, so a
//! bad spec fails before anything flies, with an error that names the key.
//!
//! ```toml
//! base = "../smoke.toml"        # a train config, relative to this file (default: the embedded default preset, configs/scratch-x31a.toml)
//! name = "lr-lambda"            # optional
//! method = "grid"               # grid | random (default: grid)
//! repeats = 4                   # seeds per point (default: 1)
//! seed = 7                      # sweep seed: member seeds are seed, seed+1, ... (default: the base's seed)
//! samples = 16                  # points drawn by method = "random" (default: 10)
//!
//! [parameters]
//! "network.learning_rate" = { values = [3e-4, 1e-3, 3e-3] }
//! "learning.lambda" = { distribution = "uniform", min = 0.3, max = 0.9 }   # random only
//! ```
//!
//! A parameter is `{ values = [...] }` (grid and random: random picks one uniformly), or for
//! random, `{ distribution = "uniform" | "log_uniform", min, max }` (integers when both bounds
//! are integers; drawn floats are rounded to 6 significant digits so configs stay readable).

use crate::error::Error;
use std::collections::BTreeMap;

/// How points are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Every combination of the parameters' values.
    Grid,
    /// `samples` points drawn from the parameters' distributions.
    Random,
}

/// A parameter's domain.
#[derive(Debug, Clone, PartialEq)]
pub enum Domain {
    /// An explicit list of values (TOML values of the config key's type).
    Values(Vec<toml::Value>),
    /// Uniform in [min, max] (integers when `int`).
    Uniform { min: f64, max: f64, int: bool },
    /// Log-uniform in [min, max], min > 0 (integers when `int`).
    LogUniform { min: f64, max: f64, int: bool },
}

/// One varied config key.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// The dotted config key, e.g. `network.learning_rate`.
    pub key: String,
    pub domain: Domain,
}

/// A parsed, checked sweep spec.
#[derive(Debug, Clone, PartialEq)]
pub struct Spec {
    /// The base train config as written (relative to the spec file), or None for the
    /// embedded default preset (configs/scratch-x31a.toml).
    pub base: Option<String>,
    pub name: Option<String>,
    pub method: Method,
    pub repeats: usize,
    /// The sweep seed (None: the base config's seed).
    pub seed: Option<u64>,
    /// Points drawn by the random method.
    pub samples: usize,
    /// Parameters in key order.
    pub parameters: Vec<Parameter>,
}

/// Default number of random points.
pub const DEFAULT_SAMPLES: usize = 10;

const TOP_KEYS: &[&str] = &["base", "name", "method", "repeats", "seed", "samples", "parameters", "description"];

fn bad(file: &str, key: &str, why: impl std::fmt::Display) -> Error {
    Error::Config(format!("{file}: {key}: {why}"))
}

/// A key as it is written in `[parameters]` (quoted when dotted).
pub fn param_label(key: &str) -> String {
    format!("parameters.\"{key}\"")
}

fn number(v: &toml::Value) -> Option<(f64, bool)> {
    match v {
        toml::Value::Integer(i) => Some((*i as f64, true)),
        toml::Value::Float(f) => Some((*f, false)),
        _ => None,
    }
}

/// Whether a TOML value (recursively) holds only finite numbers.
fn finite(v: &toml::Value) -> bool {
    match v {
        toml::Value::Float(f) => f.is_finite(),
        toml::Value::Array(a) => a.iter().all(finite),
        toml::Value::Table(t) => t.values().all(finite),
        _ => true,
    }
}

/// Reads one parameter table.
fn parameter(file: &str, key: &str, t: &toml::Table, method: Method) -> Result<Parameter, Error> {
    let label = param_label(key);
    for k in t.keys() {
        if !["values", "distribution", "min", "max"].contains(&k.as_str()) {
            return Err(bad(file, &label, format!("unknown key '{k}' (a parameter has values, or distribution, min and max)")));
        }
    }
    if key == "seed" {
        return Err(bad(file, &label, "the seed is not a parameter: use the spec's `seed` and `repeats`"));
    }
    if key == "agents" {
        return Err(bad(file, &label, "a sweep member is one agent: vary `repeats` for more agents per point"));
    }
    match (t.get("values"), t.get("distribution")) {
        (Some(_), Some(_)) => Err(bad(file, &label, "give values or a distribution, not both")),
        (Some(v), None) => {
            if t.contains_key("min") || t.contains_key("max") {
                return Err(bad(file, &label, "min and max go with a distribution, not with values"));
            }
            let list = v.as_array().ok_or_else(|| bad(file, &label, "values must be an array"))?;
            if list.is_empty() {
                return Err(bad(file, &label, "values is empty"));
            }
            for (i, a) in list.iter().enumerate() {
                if !finite(a) {
                    return Err(bad(file, &label, format!("value {i} is not finite")));
                }
                if list[..i].contains(a) {
                    return Err(bad(file, &label, format!("value {a} appears twice")));
                }
            }
            Ok(Parameter { key: key.to_string(), domain: Domain::Values(list.clone()) })
        }
        (None, Some(d)) => {
            let d = d.as_str().ok_or_else(|| bad(file, &label, "distribution must be a string"))?;
            if method == Method::Grid {
                return Err(bad(file, &label, format!("distribution \"{d}\" needs method = \"random\" (a grid takes values)")));
            }
            let bound = |name: &str| -> Result<(f64, bool), Error> {
                let v = t.get(name).ok_or_else(|| bad(file, &label, format!("distribution \"{d}\" needs {name}")))?;
                let (x, int) = number(v).ok_or_else(|| bad(file, &label, format!("{name} must be a number")))?;
                if !x.is_finite() {
                    return Err(bad(file, &label, format!("{name} must be finite")));
                }
                Ok((x, int))
            };
            let ((min, imin), (max, imax)) = (bound("min")?, bound("max")?);
            if min > max {
                return Err(bad(file, &label, format!("bad range: min {min} > max {max}")));
            }
            let int = imin && imax;
            match d {
                "uniform" => Ok(Parameter { key: key.to_string(), domain: Domain::Uniform { min, max, int } }),
                "log_uniform" => {
                    if min <= 0.0 {
                        return Err(bad(file, &label, format!("bad range: log_uniform needs min > 0 (min is {min})")));
                    }
                    Ok(Parameter { key: key.to_string(), domain: Domain::LogUniform { min, max, int } })
                }
                other => Err(bad(file, &label, format!("unknown distribution \"{other}\" (uniform or log_uniform)"))),
            }
        }
        (None, None) => Err(bad(file, &label, "expected { values = [...] } or { distribution = ..., min = ..., max = ... }")),
    }
}

/// Flattens `[parameters]`: a table with `values` or `distribution` is a parameter; any other
/// table is a level of a dotted key (so both `"a.b" = {...}` and `[parameters.a] b = {...}`
/// work).
fn collect(file: &str, prefix: &str, t: &toml::Table, method: Method, out: &mut BTreeMap<String, Parameter>) -> Result<(), Error> {
    for (k, v) in t {
        let key = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
        let table = v
            .as_table()
            .ok_or_else(|| bad(file, &param_label(&key), "expected { values = [...] } or { distribution = ..., min = ..., max = ... }"))?;
        if table.contains_key("values") || table.contains_key("distribution") {
            let p = parameter(file, &key, table, method)?;
            if out.insert(key.clone(), p).is_some() {
                return Err(bad(file, &param_label(&key), "given twice"));
            }
        } else if table.is_empty() {
            return Err(bad(file, &param_label(&key), "empty parameter (expected values or a distribution)"));
        } else {
            collect(file, &key, table, method, out)?;
        }
    }
    Ok(())
}

impl Spec {
    /// Parses and checks a spec's text (`file` names it in errors).
    pub fn parse(file: &str, text: &str) -> Result<Spec, Error> {
        let t: toml::Table = text.parse().map_err(|e| Error::Config(format!("{file}: {e}")))?;
        for k in t.keys() {
            if !TOP_KEYS.contains(&k.as_str()) {
                return Err(bad(file, k, format!("unknown key (expected one of {})", TOP_KEYS.join(", "))));
            }
        }
        let string = |k: &str| -> Result<Option<String>, Error> {
            match t.get(k) {
                None => Ok(None),
                Some(toml::Value::String(s)) => Ok(Some(s.clone())),
                Some(_) => Err(bad(file, k, "must be a string")),
            }
        };
        let count = |k: &str| -> Result<Option<i64>, Error> {
            match t.get(k) {
                None => Ok(None),
                Some(toml::Value::Integer(i)) => Ok(Some(*i)),
                Some(_) => Err(bad(file, k, "must be an integer")),
            }
        };
        let method = match string("method")?.as_deref() {
            None | Some("grid") => Method::Grid,
            Some("random") => Method::Random,
            Some(m) => return Err(bad(file, "method", format!("'{m}' is not grid or random"))),
        };
        let repeats = count("repeats")?.unwrap_or(1);
        if repeats < 1 {
            return Err(bad(file, "repeats", format!("{repeats} must be at least 1")));
        }
        let seed = match count("seed")? {
            Some(s) if s < 0 => return Err(bad(file, "seed", format!("{s} must be >= 0"))),
            s => s.map(|s| s as u64),
        };
        let samples = match (count("samples")?, method) {
            (Some(_), Method::Grid) => return Err(bad(file, "samples", "applies to method = \"random\" only")),
            (Some(s), Method::Random) if s < 1 => return Err(bad(file, "samples", format!("{s} must be at least 1"))),
            (Some(s), Method::Random) => s as usize,
            (None, _) => DEFAULT_SAMPLES,
        };
        let mut params = BTreeMap::new();
        match t.get("parameters") {
            None => {}
            Some(toml::Value::Table(p)) => collect(file, "", p, method, &mut params)?,
            Some(_) => return Err(bad(file, "parameters", "must be a table")),
        }
        Ok(Spec {
            base: string("base")?,
            name: string("name")?,
            method,
            repeats: repeats as usize,
            seed,
            samples,
            parameters: params.into_values().collect(),
        })
    }
}
