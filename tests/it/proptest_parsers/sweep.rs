//! Sweep inputs: specs (random keys and parameter tables, the shipped example mutated,
//! random text) parse to a checked spec or to an error naming the file; `--shard` and the
//! schedulers' array variables give an index below a count of at least one, or a usage error;
//! a `--time-budget` is a positive duration or an error naming the flag; members.jsonl is read
//! exactly when every non-blank line is a member, else refused naming its first bad line.

use proptest::prelude::*;
use std::collections::HashMap;
use std::time::Duration;

use super::{config, config_key, json_value, message, mutated, number_text, toml_value, xml_edit, TempDir};

// ---------------------------------------------------------------------------------------
// Sweep specs
// ---------------------------------------------------------------------------------------

/// The shipped example sweep.
const SWEEP_EXAMPLE: &str = include_str!("../../../configs/sweeps/smoke-lr-lambda.toml");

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
// Shard variables and time budgets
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
// members.jsonl
// ---------------------------------------------------------------------------------------

/// A JSON string's text.
fn quoted(s: &str) -> String {
    serde_json::Value::from(s).to_string()
}

/// A member's `id`: 1 to 16 hex digits of either case; else empty, 17 digits or more, a
/// path, other characters, or not a string.
fn id_value(hostile: bool) -> BoxedStrategy<String> {
    let good = "[0-9a-fA-F]{1,16}".prop_map(|s| quoted(&s));
    if !hostile {
        return good.boxed();
    }
    prop_oneof![
        8 => good,
        1 => prop::sample::select(vec!["", "../x", "../../etc", "/", ".", "0x1f", "+1", "-1", " 1", "1 ", "0a\u{0}", "\u{ff46}", "\u{661}"])
            .prop_map(quoted),
        1 => "[0-9a-fA-F]{17,20}".prop_map(|s| quoted(&s)),
        1 => "[0-9a-f]{0,6}[g-zG-Z./_ -][0-9a-f]{0,6}".prop_map(|s| quoted(&s)),
        1 => prop::sample::select(vec!["12", "null", "true", "[\"0a\"]", "{}"]).prop_map(String::from),
    ]
    .boxed()
}

/// `point`, `repeat` or `seed`: a non-negative integer up to u64::MAX; else negative,
/// fractional, with an exponent, beyond u64, or not a number.
fn int_value(hostile: bool) -> BoxedStrategy<String> {
    let good = prop_oneof![0u64..100, any::<u64>(), Just(u64::MAX)].prop_map(|v| v.to_string());
    if !hostile {
        return good.boxed();
    }
    prop_oneof![
        8 => good,
        1 => prop::sample::select(vec![
            "-1", "-0", "1.5", "1.0", "0.0", "1e2", "1E0", "18446744073709551616", "99999999999999999999", "\"5\"", "null", "true", "[1]",
            "{}",
        ])
        .prop_map(String::from),
        1 => (i64::MIN..0).prop_map(|v| v.to_string()),
    ]
    .boxed()
}

/// `overrides`: an object of any JSON values; else any JSON (mostly not an object).
fn overrides_value(hostile: bool) -> BoxedStrategy<String> {
    let good = prop::collection::btree_map("[a-z_.]{1,12}", json_value(), 0..4)
        .prop_map(|m| serde_json::Value::Object(m.into_iter().collect()).to_string());
    if !hostile {
        return good.boxed();
    }
    prop_oneof![
        8 => good,
        1 => json_value().prop_map(|v| v.to_string()),
        1 => prop::sample::select(vec!["[]", "null", "\"{}\"", "0"]).prop_map(String::from),
    ]
    .boxed()
}

/// `"key":value` of `value`'s text, missing now and then when `hostile`.
fn member_field(key: &'static str, value: BoxedStrategy<String>, hostile: bool) -> BoxedStrategy<Option<String>> {
    let field = value.prop_map(move |v| Some(format!("{}:{v}", quoted(key))));
    if hostile {
        prop_oneof![16 => field, 1 => Just(None)].boxed()
    } else {
        field.boxed()
    }
}

/// A members.jsonl line built field by field, the keys in any order and padded with JSON
/// whitespace, now and then with another key (as `position` and `agent` are). Every field
/// valid unless `hostile`; then a field may be of a wrong type or value or missing, the
/// other key may repeat `id` or `seed` (the last one counts), and the line may be cut short.
fn member_line(hostile: bool) -> impl Strategy<Value = String> {
    let other = if hostile {
        (prop::sample::select(vec!["position", "agent", "extra", "id", "seed"]), json_value().prop_map(|v| v.to_string())).boxed()
    } else {
        (prop::sample::select(vec!["position", "agent"]), any::<u64>().prop_map(|v| v.to_string())).boxed()
    };
    let other = prop::option::weighted(0.3, other).prop_map(|o| o.map(|(k, v)| format!("{}:{v}", quoted(k))));
    let fields = (
        member_field("id", id_value(hostile), hostile),
        member_field("point", int_value(hostile), hostile),
        member_field("repeat", int_value(hostile), hostile),
        member_field("seed", int_value(hostile), hostile),
        member_field("overrides", overrides_value(hostile), hostile),
        other,
    )
        .prop_map(|(a, b, c, d, e, f)| vec![a, b, c, d, e, f])
        .prop_shuffle();
    let ws = || prop::sample::select(vec!["", "", " ", "\t", " \t "]);
    let cut = if hostile { prop::option::weighted(0.05, any::<prop::sample::Index>()).boxed() } else { Just(None).boxed() };
    (fields, ws(), ws(), ws(), cut).prop_map(|(fields, before, between, after, cut)| {
        let line = format!("{before}{{{}}}{after}", fields.into_iter().flatten().collect::<Vec<_>>().join(&format!(",{between}")));
        match cut {
            Some(at) => line.chars().take(at.index(line.chars().count())).collect(),
            None => line,
        }
    })
}

/// members.jsonl lines: mostly members built from valid values, else members with a bad or
/// missing field, objects with the plan's keys of any type, other JSON, blank lines and text
/// that is not JSON.
fn plan_line() -> impl Strategy<Value = String> {
    let fields =
        prop::collection::btree_map(prop::sample::select(vec!["id", "point", "repeat", "seed", "overrides", "extra"]), json_value(), 0..6)
            .prop_map(|m| serde_json::Value::Object(m.into_iter().map(|(k, v)| (k.to_string(), v)).collect()).to_string());
    prop_oneof![
        10 => member_line(false),
        4 => member_line(true),
        1 => fields,
        1 => json_value().prop_map(|v| v.to_string()),
        1 => prop::sample::select(vec!["", " ", "\t", "  "]).prop_map(String::from),
        1 => prop_oneof!["[ -~]{0,16}", "\\PC{0,16}"],
    ]
}

/// `line` as a member, if it is one: a JSON object with an `id` of 1 to 16 hex digits
/// (`is_ascii_hexdigit`, so either case), non-negative integers `point`, `repeat` and `seed`
/// (`as_u64`: no fraction or exponent, at most u64::MAX) and an `overrides` object.
fn member(line: &str) -> Option<serde_json::Map<String, serde_json::Value>> {
    let serde_json::Value::Object(m) = serde_json::from_str(line).ok()? else { return None };
    let id = m.get("id")?.as_str()?;
    let ok = (1..=16).contains(&id.len())
        && id.bytes().all(|b| b.is_ascii_hexdigit())
        && ["point", "repeat", "seed"].iter().all(|k| m.get(*k).and_then(|v| v.as_u64()).is_some())
        && m.get("overrides").is_some_and(|v| v.is_object());
    ok.then_some(m)
}

proptest! {
    #![proptest_config(config(256))]

    /// members.jsonl is read exactly when every non-blank line is a member (see `member`):
    /// one planned member per such line, in order, holding its values; otherwise the error
    /// names "members.jsonl line N" with N the number of the first line that is not.
    #[test]
    fn proptest_members_jsonl(lines in prop::collection::vec(plan_line(), 0..10), newline_at_end in any::<bool>()) {
        let dir = TempDir::new("plan");
        let mut text = lines.join("\n");
        if newline_at_end {
            text.push('\n');
        }
        std::fs::write(dir.0.join("members.jsonl"), &text).unwrap();
        // (line number, line) of the lines read_plan reads: the non-blank ones.
        let read: Vec<(usize, &str)> = lines.iter().enumerate().filter(|(_, l)| !l.trim().is_empty()).map(|(i, l)| (i + 1, l.as_str())).collect();
        let first_bad = read.iter().find(|(_, l)| member(l).is_none()).map(|(n, _)| *n);
        match ftma::sweep::collect::read_plan(&dir.0) {
            Ok(plan) => {
                prop_assert_eq!(first_bad, None, "line {:?} is no member, yet the plan was read: {:?}", first_bad, plan);
                prop_assert_eq!(plan.len(), read.len());
                for (p, (n, l)) in plan.iter().zip(&read) {
                    let m = member(l).unwrap();
                    let int = |k: &str| m[k].as_u64().unwrap();
                    prop_assert_eq!(p.id.as_str(), m["id"].as_str().unwrap(), "line {}", n);
                    prop_assert_eq!((p.point, p.repeat, p.seed), (int("point"), int("repeat"), int("seed")), "line {}", n);
                    prop_assert_eq!(&p.overrides, m["overrides"].as_object().unwrap(), "line {}", n);
                }
            }
            Err(e) => {
                let m = message(&e, &["members.jsonl line "]);
                let Some(n) = first_bad else {
                    return Err(TestCaseError::fail(format!("every line is a member, yet: {m}")));
                };
                let named = &m[m.find("members.jsonl line ").unwrap() + "members.jsonl line ".len()..];
                prop_assert!(named.starts_with(&format!("{n}:")), "line {} is the first that is no member, yet: {}", n, m);
            }
        }
    }
}
