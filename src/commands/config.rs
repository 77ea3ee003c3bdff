//! `ftma config show`: the training configuration a run would use, one dotted key per line,
//! each with where its value came from (the built-in default, the config file or `--set`) and
//! the default beside any value that differs from it. The text is itself a TOML config:
//! `ftma train --config` on it resolves to the same configuration.

use crate::cli::ConfigShowArgs;
#[cfg(test)]
use crate::config::provenance::Entry;
use crate::config::provenance::{dotted, entries};
use crate::config::Layers;
use crate::error::Error;

/// The library's [`Layers`] of the config flags.
pub fn layers_of(flags: &crate::cli::ConfigLayers) -> Layers {
    Layers { file: flags.config.clone(), params_json: flags.params_json.clone(), set: flags.set.clone() }
}

/// Runs `ftma config init [PRESET]`: an embedded preset's text (default: default), or with
/// `list` the presets, one per line (name, repository path, content hash).
pub fn init(preset: Option<&str>, list: bool) -> Result<String, Error> {
    use crate::config::presets::PRESETS;
    if list {
        return Ok(PRESETS.iter().map(|p| format!("{}\t{}\t{}", p.name, p.path, p.content_hash())).collect::<Vec<_>>().join("\n"));
    }
    let name = preset.unwrap_or("default");
    match crate::config::presets::find(std::path::Path::new(name)) {
        Some(p) => Ok(p.text.trim_end().to_string()),
        None => {
            let names: Vec<&str> = PRESETS.iter().map(|p| p.name).collect();
            Err(Error::Usage(format!("'{name}' is not a preset ({})", names.join(", "))))
        }
    }
}

/// Runs `ftma config show`.
pub fn show(args: &ConfigShowArgs) -> Result<String, Error> {
    let (_, entries) = entries(&layers_of(&args.layers))?;
    if args.json {
        let rows: Vec<serde_json::Value> = entries
            .iter()
            .map(|e| {
                serde_json::json!({
                    "key": dotted(&e.path),
                    "value": json(&e.value),
                    "source": e.source.label(),
                    "default": e.default.as_ref().map(json),
                })
            })
            .collect();
        return crate::commands::json_text(&rows);
    }
    let lines: Vec<(String, String)> = entries
        .iter()
        .map(|e| {
            let assignment = format!("{} = {}", dotted(&e.path), inline(&e.value));
            let note = match &e.default {
                Some(d) => format!("# {} (default {})", e.source.label(), inline(d)),
                None => format!("# {}", e.source.label()),
            };
            (assignment, note)
        })
        .collect();
    let width = lines.iter().map(|(a, _)| a.chars().count()).max().unwrap_or(0).min(60);
    let mut out = String::from("# ftma config show: the resolved training configuration (TOML; `ftma train --config` accepts it)\n");
    for (a, n) in lines {
        out.push_str(&format!("{a:<width$}  {n}\n"));
    }
    Ok(out.trim_end().to_string())
}

/// A value as inline TOML (tables as `{ k = v }`).
fn inline(v: &toml::Value) -> String {
    match v {
        toml::Value::Table(t) => {
            let items: Vec<String> = t.iter().map(|(k, x)| format!("{} = {}", dotted(std::slice::from_ref(k)), inline(x))).collect();
            if items.is_empty() {
                "{}".to_string()
            } else {
                format!("{{ {} }}", items.join(", "))
            }
        }
        toml::Value::Array(a) => format!("[{}]", a.iter().map(inline).collect::<Vec<_>>().join(", ")),
        toml::Value::Float(x) => float(*x),
        other => other.to_string(),
    }
}

/// A value as JSON, floats narrowed as in [`float`].
fn json(v: &toml::Value) -> serde_json::Value {
    match v {
        toml::Value::Float(x) => {
            float(*x).parse::<f64>().ok().and_then(serde_json::Number::from_f64).map_or(serde_json::Value::Null, Into::into)
        }
        toml::Value::Array(a) => a.iter().map(json).collect(),
        toml::Value::Table(t) => t.iter().map(|(k, x)| (k.clone(), json(x))).collect::<serde_json::Map<_, _>>().into(),
        other => serde_json::to_value(other).unwrap_or(serde_json::Value::Null),
    }
}

/// A float as TOML. The config's f32 fields arrive widened to f64 (0.05 as
/// 0.05000000074505806); they print as the shortest decimal of the f32, which parses back to
/// the same f32.
fn float(x: f64) -> String {
    let narrow = x as f32;
    let text = if x.is_finite() && narrow as f64 == x { narrow.to_string() } else { x.to_string() };
    match text.as_str() {
        "NaN" => "nan".into(),
        "inf" => "inf".into(),
        "-inf" => "-inf".into(),
        t if t.contains(['.', 'e', 'E']) => text,
        _ => format!("{text}.0"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::ConfigLayers;
    use crate::config::provenance::Source;
    use crate::config::TrainConfig;

    fn entries(a: &ConfigShowArgs) -> Result<(TrainConfig, Vec<Entry>), Error> {
        crate::config::provenance::entries(&layers_of(&a.layers))
    }

    fn args(config: Option<&str>, set: &[&str]) -> ConfigShowArgs {
        let layers = ConfigLayers { config: config.map(Into::into), params_json: None, set: set.iter().map(|s| s.to_string()).collect() };
        ConfigShowArgs { layers, json: false }
    }

    #[test]
    fn shown_config_resolves_to_the_same_config() {
        let a = args(None, &["learning.lambda=0.5", "aircraft.name=f16", "observation.ranges.h_ft=[7000.0, 13000.0]"]);
        let (cfg, _) = entries(&a).unwrap();
        let text = show(&a).unwrap();
        let again = TrainConfig::resolve(Some(("shown", &text)), &[]).unwrap();
        assert_eq!(again, cfg);
        assert_eq!(again.learning.lambda, 0.5);
    }

    #[test]
    fn sources_name_the_layer_that_set_each_key() {
        let dir = std::env::temp_dir().join(format!("ftma-config-show-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("c.toml");
        std::fs::write(&file, "agents = 3\n[learning]\nlambda = 0.7\ngamma = 0.95\n").unwrap();
        let a = args(Some(file.to_str().unwrap()), &["learning.gamma=0.9", "network.hidden=12"]);
        let (_, es) = entries(&a).unwrap();
        let get = |k: &str| es.iter().find(|e| dotted(&e.path) == k).unwrap_or_else(|| panic!("{k} missing"));
        assert_eq!(get("agents").source, Source::File(file.display().to_string()));
        assert_eq!(get("agents").default, Some(toml::Value::Integer(8)));
        // Set in the file to its default value: the file is the source, no default shown.
        assert_eq!(get("learning.lambda").source, Source::File(file.display().to_string()));
        assert_eq!(get("learning.lambda").default, None);
        assert_eq!(get("learning.gamma").source, Source::Set);
        assert_eq!(get("learning.gamma").value, toml::Value::Float(0.9));
        assert_eq!(get("network.hidden").source, Source::Set);
        assert_eq!(get("learning.method").source, Source::Default);
        let text = show(&a).unwrap();
        assert!(text.lines().any(|l| l.starts_with("learning.gamma = 0.9") && l.ends_with("# --set (default 0.99)")), "{text}");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn params_json_sits_between_the_file_and_set() {
        let mut a = args(None, &["learning.gamma=0.9"]);
        a.layers.params_json = Some(r#"{"learning.gamma": 0.95, "learning.lambda": 0.4}"#.into());
        let (cfg, es) = entries(&a).unwrap();
        assert_eq!(cfg.learning.gamma, 0.9, "--set wins");
        assert_eq!(cfg.learning.lambda, 0.4);
        let get = |k: &str| es.iter().find(|e| dotted(&e.path) == k).unwrap().source.clone();
        assert_eq!(get("learning.gamma"), Source::Set);
        assert_eq!(get("learning.lambda"), Source::ParamsJson);
    }

    #[test]
    fn keys_that_are_not_bare_are_quoted() {
        let (_, es) = entries(&args(None, &[])).unwrap();
        let gear = es.iter().find(|e| e.path.last().is_some_and(|k| k == "gear/gear-cmd-norm")).expect("init_props listed");
        assert_eq!(dotted(&gear.path), "aircraft.init_props.\"gear/gear-cmd-norm\"");
        assert_eq!(gear.source, Source::Default);
    }

    #[test]
    fn floats_print_as_their_shortest_decimals() {
        assert_eq!(float(0.05f32 as f64), "0.05");
        assert_eq!(float(0.99), "0.99");
        assert_eq!(float(8000.0), "8000.0");
        assert_eq!(float(1e-7f32 as f64), "0.0000001");
        assert_eq!(float(f64::NAN), "nan");
    }

    #[test]
    fn bad_keys_are_errors_naming_them() {
        let e = show(&args(None, &["network.hiden=3"])).unwrap_err().to_string();
        assert!(e.contains("hiden"), "{e}");
    }
}
