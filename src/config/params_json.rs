//! `--params-json JSON|FILE`: config overrides as one flat JSON object of dotted keys, the
//! form hyperparameter tools hand to a command (Optuna's `optuna ask` prints
//! `{"params": {...}}`, W&B's `${args_json_file}` is a file of `{"key": value}`). It sits between
//! the config file and `--set`: file < --params-json < --set.

use crate::error::Error;

/// The `key=value` overrides (TOML values) of a `--params-json` argument: inline JSON when it
/// starts with `{` or `[`, else a file holding it. An object with a `params` object inside (Optuna's
/// `ask` output) uses that.
pub fn sets(arg: &str) -> Result<Vec<String>, Error> {
    if arg.trim().is_empty() {
        return Err(Error::Config(
            "--params-json: the argument is empty (give inline JSON such as '{\"learning.lambda\": 0.5}' or a file holding it)".into(),
        ));
    }
    let text = if arg.trim_start().starts_with(['{', '[']) {
        arg.to_string()
    } else {
        std::fs::read_to_string(arg).map_err(|e| Error::io(arg, e))?
    };
    let bad = |why: String| Error::Config(format!("--params-json: {why}"));
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| bad(format!("not JSON: {e}")))?;
    let obj = match v.get("params") {
        Some(p @ serde_json::Value::Object(_)) => p,
        _ => &v,
    };
    let obj = obj.as_object().ok_or_else(|| bad("expected an object of dotted config keys".into()))?;
    obj.iter()
        .map(|(k, v)| {
            let t = to_toml(v).ok_or_else(|| bad(format!("{k}: null and objects are not config values (use dotted keys)")))?;
            Ok(format!("{k}={t}"))
        })
        .collect()
}

/// A JSON value as a TOML literal (None for null and objects).
fn to_toml(v: &serde_json::Value) -> Option<String> {
    Some(match v {
        serde_json::Value::Bool(b) => b.to_string(),
        serde_json::Value::Number(n) if n.is_f64() => {
            let x = n.as_f64()?;
            let t = x.to_string();
            if t.contains(['.', 'e', 'E', 'i', 'N']) {
                t
            } else {
                format!("{t}.0")
            }
        }
        serde_json::Value::Number(n) => n.to_string(),
        serde_json::Value::String(s) => toml::Value::String(s.clone()).to_string(),
        serde_json::Value::Array(a) => format!("[{}]", a.iter().map(to_toml).collect::<Option<Vec<_>>>()?.join(", ")),
        serde_json::Value::Null | serde_json::Value::Object(_) => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::train_config::TrainConfig;

    #[test]
    fn json_params_resolve_like_the_same_sets() {
        let json = r#"{"learning.lambda": 0.5, "network.hidden": 12, "aircraft.name": "f16", "network.learning_rate": 1e-4,
                       "task.alpha_limits_deg": [-5, 25.5], "ga.enabled": false}"#;
        let from_json = TrainConfig::resolve(None, &sets(json).unwrap()).unwrap();
        let sets_by_hand: Vec<String> = [
            "learning.lambda=0.5",
            "network.hidden=12",
            "aircraft.name=\"f16\"",
            "network.learning_rate=0.0001",
            "task.alpha_limits_deg=[-5.0, 25.5]",
            "ga.enabled=false",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        assert_eq!(from_json, TrainConfig::resolve(None, &sets_by_hand).unwrap());
        assert_eq!(from_json.network.hidden, 12);
        // Optuna's `ask` output: the params inside.
        let asked = r#"{"number": 3, "params": {"learning.lambda": 0.25}}"#;
        assert_eq!(TrainConfig::resolve(None, &sets(asked).unwrap()).unwrap().learning.lambda, 0.25);
    }

    #[test]
    fn bad_params_name_the_flag_and_key() {
        let e = |j: &str| sets(j).unwrap_err().to_string();
        assert!(e("{not json").contains("--params-json"));
        assert!(e("[1, 2]").contains("--params-json"), "{}", e("[1, 2]"));
        assert!(e(r#"{"learning": {"lambda": 0.5}}"#).contains("learning"));
        assert!(e(r#"{"learning.lambda": null}"#).contains("learning.lambda"));
        assert!(e("/no/such/params.json").contains("params.json"));
        assert!(e("").contains("--params-json: the argument is empty"), "{}", e(""));
        assert!(e("  ").contains("empty"));
        let unknown = TrainConfig::resolve(None, &sets(r#"{"learning.lamda": 0.5}"#).unwrap()).unwrap_err().to_string();
        assert!(unknown.contains("lamda"), "{unknown}");
    }
}
