//! Expanding a spec into members: one member is one agent (one point of the parameters and
//! one seed). A member's id is a short hash of its canonical overrides and seed, so a
//! re-plan never renumbers finished work; its agent index (which keys its random streams) is
//! derived from the same hash, so its results do not depend on which members it is packed
//! with or on sharding.

use crate::config::TrainConfig;
use crate::error::Error;
use crate::rng::{Below, Pcg32};
use crate::sweep::spec::{param_label, Domain, Method, Spec};
use rand::{Rng, RngCore};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One member of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Member {
    /// Position in the plan (shards take positions i, i+n, ...).
    pub position: usize,
    /// Stable id: 16 hex digits (64 bits) of a hash of the canonical overrides and seed (an
    /// id of an earlier version, 10 digits, is its first 10: see [`LEGACY_ID_DIGITS`]).
    pub id: String,
    /// The agent index (random streams, metrics' `agent` column), from the same hash.
    pub index: usize,
    /// Which point of the parameters, and which repeat of it.
    pub point: usize,
    pub repeat: usize,
    /// The member's config seed.
    pub seed: u64,
    /// Parameter key → value.
    pub overrides: BTreeMap<String, toml::Value>,
    /// The fully resolved configuration.
    pub cfg: TrainConfig,
}

/// A spec expanded into members.
#[derive(Debug, Clone)]
pub struct Plan {
    pub spec_path: PathBuf,
    pub spec_text: String,
    pub spec: Spec,
    /// The base config's name (path, or the embedded default) and text.
    pub base_name: String,
    pub base_text: String,
    /// Parameter keys, in column order.
    pub keys: Vec<String>,
    pub members: Vec<Member>,
    /// Random points dropped because they repeated an earlier one.
    pub duplicates: usize,
}

/// A value written canonically (valid TOML; Rust's float formatting, which is stable).
pub fn canonical(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => serde_json::Value::String(s.clone()).to_string(),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(f) => format!("{f:?}"),
        toml::Value::Boolean(b) => b.to_string(),
        toml::Value::Datetime(d) => d.to_string(),
        toml::Value::Array(a) => format!("[{}]", a.iter().map(canonical).collect::<Vec<_>>().join(",")),
        toml::Value::Table(t) => {
            format!(
                "{{{}}}",
                t.iter().map(|(k, v)| format!("{}={}", serde_json::Value::String(k.clone()), canonical(v))).collect::<Vec<_>>().join(",")
            )
        }
    }
}

/// A value for a results column (strings bare).
pub fn display(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => canonical(other),
    }
}

/// A stable 64-bit hash: FNV-1a, then MurmurHash3's finaliser so that a one-character
/// change flips about half the bits (both fixed here, so ids are the same in every build).
pub fn stable_hash(bytes: &[u8]) -> u64 {
    let mut h = crate::hash::fnv1a(crate::hash::FNV1A_OFFSET, bytes);
    h ^= h >> 33;
    h = h.wrapping_mul(0xff51_afd7_ed55_8ccd);
    h ^= h >> 33;
    h = h.wrapping_mul(0xc4ce_b9fe_1a85_ec53);
    h ^ (h >> 33)
}

/// The canonical text a member's id hashes: its seed and sorted overrides.
pub fn canonical_overrides(seed: u64, overrides: &BTreeMap<String, toml::Value>) -> String {
    let mut s = format!("seed={seed}");
    for (k, v) in overrides {
        s.push(';');
        s.push_str(k);
        s.push('=');
        s.push_str(&canonical(v));
    }
    s
}

/// Digits of the member ids of sweeps planned before ids were widened to 64 bits: the first
/// 10 digits of today's id (40 bits, so collisions became likely past about 10⁶ members).
pub const LEGACY_ID_DIGITS: usize = 10;

/// (id, agent index) of a member: the id is all 64 bits of the hash in hex, so two members
/// share one only past about 4 × 10⁹ members.
pub fn member_id(seed: u64, overrides: &BTreeMap<String, toml::Value>) -> (String, usize) {
    let h = stable_hash(canonical_overrides(seed, overrides).as_bytes());
    (format!("{h:016x}"), (h & 0x7fff_ffff) as usize)
}

/// Whether `saved` names member `id`: the id itself, or its 10-digit form of earlier versions.
pub fn same_member(saved: &str, id: &str) -> bool {
    saved == id || (saved.len() == LEGACY_ID_DIGITS && id.starts_with(saved))
}

/// `--set` strings of a member.
pub fn sets(seed: u64, overrides: &BTreeMap<String, toml::Value>) -> Vec<String> {
    let mut v: Vec<String> = overrides.iter().map(|(k, x)| format!("{k}={}", canonical(x))).collect();
    v.push(format!("seed={seed}"));
    v
}

/// Rounds to 6 significant digits.
fn round6(x: f64) -> f64 {
    format!("{x:.5e}").parse().unwrap_or(x)
}

/// Uniform in [0, 1) with 32 random bits.
fn unit(rng: &mut impl RngCore) -> f64 {
    rng.next_u32() as f64 / 4_294_967_296.0
}

fn draw(domain: &Domain, rng: &mut impl Rng) -> toml::Value {
    match domain {
        Domain::Values(v) => v[rng.sample(Below(v.len() as u32))].clone(),
        Domain::Uniform { min, max, int: true } => {
            let span = (max - min) as u64 + 1;
            toml::Value::Integer(*min as i64 + ((rng.next_u32() as u64 * span) >> 32) as i64)
        }
        Domain::Uniform { min, max, int: false } => toml::Value::Float(round6(min + (max - min) * unit(rng))),
        Domain::LogUniform { min, max, int } => {
            let x = (min.ln() + (max.ln() - min.ln()) * unit(rng)).exp();
            if *int {
                toml::Value::Integer(x.round().clamp(*min, *max) as i64)
            } else {
                toml::Value::Float(round6(x).clamp(*min, *max))
            }
        }
    }
}

/// The points of a spec (parameter key → value), before repeats.
pub fn points(spec: &Spec, seed: u64) -> (Vec<BTreeMap<String, toml::Value>>, usize) {
    let mut out: Vec<BTreeMap<String, toml::Value>> = vec![];
    let mut duplicates = 0;
    match spec.method {
        Method::Grid => {
            out.push(BTreeMap::new());
            for p in &spec.parameters {
                let Domain::Values(values) = &p.domain else { continue };
                out = out
                    .into_iter()
                    .flat_map(|pt| {
                        values.iter().map(move |v| {
                            let mut q = pt.clone();
                            q.insert(p.key.clone(), v.clone());
                            q
                        })
                    })
                    .collect();
            }
        }
        Method::Random => {
            for j in 0..spec.samples {
                let mut rng = Pcg32::new(seed, 0x5eed_5a3e_0000 + j as u64);
                let pt: BTreeMap<String, toml::Value> =
                    spec.parameters.iter().map(|p| (p.key.clone(), draw(&p.domain, &mut rng))).collect();
                if out.contains(&pt) {
                    duplicates += 1;
                } else {
                    out.push(pt);
                }
            }
        }
    }
    (out, duplicates)
}

/// The most members a plan may have unless `FTMA_MAX_MEMBERS` says otherwise.
pub const DEFAULT_MAX_MEMBERS: usize = 100_000;
/// The environment variable that sets the member cap.
pub const MAX_MEMBERS_VAR: &str = "FTMA_MAX_MEMBERS";

/// The member cap: `FTMA_MAX_MEMBERS` (a positive integer), else [`DEFAULT_MAX_MEMBERS`].
pub fn max_members() -> Result<usize, Error> {
    match std::env::var(MAX_MEMBERS_VAR) {
        Err(_) => Ok(DEFAULT_MAX_MEMBERS),
        Ok(v) => match v.trim().parse::<usize>() {
            Ok(n) if n > 0 => Ok(n),
            _ => Err(Error::Config(format!("{MAX_MEMBERS_VAR}={v}: the member cap must be a positive integer"))),
        },
    }
}

/// How many members a spec expands to at most (random points that repeat are dropped
/// later), computed without expanding it.
pub fn member_count(spec: &Spec) -> u128 {
    let points: u128 = match spec.method {
        Method::Grid => spec.parameters.iter().fold(1u128, |n, p| match &p.domain {
            Domain::Values(v) => n.saturating_mul(v.len() as u128),
            _ => n,
        }),
        Method::Random => spec.samples as u128,
    };
    points.saturating_mul(spec.repeats as u128)
}

impl Plan {
    /// Reads a spec file and its base config, expands the members, and resolves and
    /// validates every member's configuration (errors name the key and the member).
    pub fn load(spec_path: &Path) -> Result<Plan, Error> {
        let (_, spec_text) = crate::config::presets::read(spec_path)?;
        Self::from_text(spec_path, &spec_text)
    }

    /// As [`Plan::load`], with the spec's text given.
    pub fn from_text(spec_path: &Path, spec_text: &str) -> Result<Plan, Error> {
        let file = spec_path.display().to_string();
        let spec = Spec::parse(&file, spec_text)?;
        // The member count, refused over the cap before anything is expanded.
        let cap = max_members()?;
        let count = member_count(&spec);
        if count > cap as u128 {
            return Err(Error::Config(format!(
                "{file}: the plan has {count} members, more than the cap of {cap} ({MAX_MEMBERS_VAR}, default {DEFAULT_MAX_MEMBERS}); \
                 split the sweep or raise {MAX_MEMBERS_VAR}"
            )));
        }
        let (base_name, base_text) = match &spec.base {
            Some(b) => {
                let p = crate::config::presets::beside(spec_path, b);
                crate::config::presets::read(&p)
                    .map_err(|e| Error::Config(format!("{file}: base: {}", e.to_string().trim_start_matches("config: "))))?
            }
            None => (crate::config::DEFAULT_PRESET.0.to_string(), crate::config::DEFAULT_PRESET.1.to_string()),
        };
        let base = TrainConfig::resolve(Some((&base_name, &base_text)), &[]).map_err(|e| Error::Config(format!("{file}: base: {e}")))?;
        // Each parameter alone first, so an unknown key or a bad value names the parameter.
        for p in &spec.parameters {
            let probe: Vec<toml::Value> = match &p.domain {
                Domain::Values(v) => v.clone(),
                Domain::Uniform { min, max, int } | Domain::LogUniform { min, max, int } => {
                    if *int {
                        vec![toml::Value::Integer(*min as i64), toml::Value::Integer(*max as i64)]
                    } else {
                        vec![toml::Value::Float(*min), toml::Value::Float(*max)]
                    }
                }
            };
            for v in probe {
                let one = BTreeMap::from([(p.key.clone(), v.clone())]);
                TrainConfig::resolve(Some((&base_name, &base_text)), &sets(base.seed, &one)).map_err(|e| {
                    Error::Config(format!(
                        "{file}: {} = {}: {}",
                        param_label(&p.key),
                        canonical(&v),
                        e.to_string().trim_start_matches("config: ")
                    ))
                })?;
            }
        }
        let seed0 = spec.seed.unwrap_or(base.seed);
        let (pts, duplicates) = points(&spec, seed0);
        let mut members = Vec::new();
        let mut seen = std::collections::HashSet::new();
        for (point, overrides) in pts.iter().enumerate() {
            for repeat in 0..spec.repeats {
                let seed = seed0 + repeat as u64;
                let (id, index) = member_id(seed, overrides);
                if !seen.insert(id.clone()) {
                    return Err(Error::Config(format!(
                        "{file}: two members hash to the 64-bit id {id} (expected only past about 4 × 10⁹ members); change the seed"
                    )));
                }
                let cfg = TrainConfig::resolve(Some((&base_name, &base_text)), &sets(seed, overrides)).map_err(|e| {
                    Error::Config(format!(
                        "{file}: member {id} ({}): {}",
                        canonical_overrides(seed, overrides),
                        e.to_string().trim_start_matches("config: ")
                    ))
                })?;
                members.push(Member { position: members.len(), id, index, point, repeat, seed, overrides: overrides.clone(), cfg });
            }
        }
        Ok(Plan {
            spec_path: spec_path.to_path_buf(),
            spec_text: spec_text.to_string(),
            keys: spec.parameters.iter().map(|p| p.key.clone()).collect(),
            spec,
            base_name,
            base_text,
            members,
            duplicates,
        })
    }

    /// One JSON line per member (members.jsonl).
    pub fn jsonl(&self) -> String {
        let mut s = String::new();
        for m in &self.members {
            s.push_str(&member_json(m).to_string());
            s.push('\n');
        }
        s
    }
}

/// A member's plan row.
pub fn member_json(m: &Member) -> serde_json::Value {
    serde_json::json!({
        "position": m.position,
        "id": m.id,
        "agent": m.index,
        "point": m.point,
        "repeat": m.repeat,
        "seed": m.seed,
        "overrides": m.overrides,
    })
}
