//! A sweep member's saved training state (state.safetensors: the network, and in its
//! metadata the learning rule's part: GA ages, generator and alarms for Q(λ); with them the
//! batch learner's Adam moments, dueling head and population-based hyperparameters for
//! pqn; or an evolution-strategy search), saved atomically and loaded back with the metrics
//! rows it reached (and a pqn member's learning.jsonl and pbt.jsonl lines up to it), so a
//! rerun continues exactly.

use crate::agent::network::QNet;
use crate::agent::pqn::PqnState;
use crate::config::Algorithm;
use crate::error::Error;
use crate::rng::Pcg32;
use crate::sweep::member::read_metrics;
use crate::sweep::plan::Member;
use crate::train::agent::Agent;
use crate::train::checkpoint;
use crate::train::es::{EsSnapshot, SearchState};
use crate::train::metrics::TrialMetrics;
use std::collections::BTreeMap;
use std::path::Path;

/// A member's saved training state.
#[derive(Debug, Clone)]
pub(crate) struct State {
    pub(crate) net: QNet,
    pub(crate) trials_done: usize,
    /// What the learning rule carries besides the network.
    pub(crate) learner: Learner,
    pub(crate) rows: Vec<TrialMetrics>,
    /// The metrics lines of those rows, verbatim.
    pub(crate) jsonl: Vec<String>,
    pub(crate) csv: Vec<String>,
    /// A pqn member's learning.jsonl lines of those trials and its pbt.jsonl lines before
    /// them, verbatim (empty otherwise).
    pub(crate) batch_jsonl: Vec<String>,
    pub(crate) pbt_jsonl: Vec<String>,
    /// Wall time (s) the member had trained for by the save, over all its earlier segments.
    pub(crate) wall_s: f64,
}

/// The learning rule's part of a saved state.
#[derive(Debug, Clone)]
pub(crate) enum Learner {
    /// Q(λ) and the GA: hidden-node ages, the agent's generator, alarms so far.
    QLambda { ages: Vec<u32>, rng: Pcg32, q_positive_alarms: usize },
    /// An evolution-strategy search (its centre weights are the network).
    Es { search: SearchState, start_rng: Pcg32 },
    /// The batch learner: as Q(λ), with its Adam moments and head, and the learning rate and
    /// final ε population-based training left it with.
    Pqn { ages: Vec<u32>, rng: Pcg32, q_positive_alarms: usize, pqn: Box<PqnState>, learning_rate: f64, epsilon_end: f64 },
}

pub(crate) const STATE_FILE: &str = "state.safetensors";
const Q_STATE_FORMAT: &str = "ftma-sweep-state-1";
const ES_STATE_FORMAT: &str = "ftma-sweep-es-state-1";
const PQN_STATE_FORMAT: &str = "ftma-sweep-pqn-state-1";

/// A value as JSON for the state file's metadata.
fn json<T: serde::Serialize>(v: &T) -> Result<String, Error> {
    serde_json::to_string(v).map_err(|e| Error::Serialize { what: STATE_FILE.into(), message: e.to_string() })
}

/// Saves an in-progress agent (one file, written atomically).
/// `wall_s` is the member's wall time so far (s), all segments.
pub(crate) fn save_state(dir: &Path, m: &Member, a: &Agent, wall_s: f64) -> Result<(), Error> {
    let mut meta = BTreeMap::from([
        ("wall_s".to_string(), wall_s.to_string()),
        ("format".to_string(), Q_STATE_FORMAT.to_string()),
        ("member".to_string(), m.id.clone()),
        ("agent".to_string(), a.index.to_string()),
        ("trials_done".to_string(), a.trials_done.to_string()),
        ("q_positive_alarms".to_string(), a.q_positive_alarms.to_string()),
        ("rng".to_string(), json(&a.rng)?),
    ]);
    if let Some(p) = &a.pqn {
        meta.insert("format".into(), PQN_STATE_FORMAT.into());
        meta.insert("pqn".into(), json(p)?);
        // As bit patterns: a decimal round trip may be off by an ulp.
        meta.insert("learning_rate_bits".into(), a.cfg.pqn.learning_rate.to_bits().to_string());
        meta.insert("epsilon_end_bits".into(), a.cfg.pqn.epsilon_end.to_bits().to_string());
    }
    checkpoint::save_agent(&dir.join(STATE_FILE), &a.net, &a.ages, &meta)
}

/// Saves an evolution-strategy member's search after a generation (one file, atomically).
/// `wall_s` is the member's wall time so far (s), all segments.
pub(crate) fn save_es_state(dir: &Path, m: &Member, snap: &EsSnapshot, wall_s: f64) -> Result<(), Error> {
    let s = &snap.searches[0];
    let meta = BTreeMap::from([
        ("wall_s".to_string(), wall_s.to_string()),
        ("format".to_string(), ES_STATE_FORMAT.to_string()),
        ("member".to_string(), m.id.clone()),
        ("trials_done".to_string(), snap.generations.to_string()),
        ("adam_m".to_string(), json(&s.state.m)?),
        ("adam_v".to_string(), json(&s.state.v)?),
        ("adam_step".to_string(), s.state.step.to_string()),
        ("rng".to_string(), json(&s.state.rng)?),
        ("start_rng".to_string(), json(&snap.start_rng)?),
    ]);
    checkpoint::save_agent(&dir.join(STATE_FILE), &s.net, &vec![0; s.net.hidden], &meta)
}

/// Loads a member's saved state (either learning rule's) with its metrics rows up to it;
/// None (start afresh) when there is none or it does not fit.
pub(crate) fn load_state(dir: &Path, m: &Member, quiet: bool) -> Option<State> {
    let p = dir.join(STATE_FILE);
    if !p.exists() {
        return None;
    }
    let warn = |why: &str| {
        if !quiet {
            crate::log::warn(format!("member {}: {}: {why}; starting it afresh", m.id, p.display()));
        }
    };
    // A changed byte, an edited entry (trial count, generator) or a non-finite weight fails
    // the load (its message names the file and what is wrong): the member starts afresh.
    let (net, ages, meta) = checkpoint::load_agent(&p)
        .map_err(|e| {
            if !quiet {
                crate::log::warn(format!("member {}: {}; starting it afresh", m.id, e.to_string().trim_start_matches("config: ")));
            }
        })
        .ok()?;
    let get = |k: &str| meta.get(k).cloned().unwrap_or_default();
    let es = m.cfg.learning.algorithm == Algorithm::Es;
    let pqn = m.cfg.learning.algorithm == Algorithm::Pqn;
    let learner = (|| -> Option<Learner> {
        let rng = serde_json::from_str(&get("rng")).ok()?;
        Some(match get("format").as_str() {
            ES_STATE_FORMAT if es => Learner::Es {
                search: SearchState {
                    m: serde_json::from_str(&get("adam_m")).ok()?,
                    v: serde_json::from_str(&get("adam_v")).ok()?,
                    step: get("adam_step").parse().ok()?,
                    rng,
                },
                start_rng: serde_json::from_str(&get("start_rng")).ok()?,
            },
            PQN_STATE_FORMAT if pqn => Learner::Pqn {
                ages,
                rng,
                q_positive_alarms: get("q_positive_alarms").parse().unwrap_or(0),
                pqn: serde_json::from_str(&get("pqn")).ok()?,
                learning_rate: f64::from_bits(get("learning_rate_bits").parse().ok()?),
                epsilon_end: f64::from_bits(get("epsilon_end_bits").parse().ok()?),
            },
            Q_STATE_FORMAT if !es && !pqn => {
                Learner::QLambda { ages, rng, q_positive_alarms: get("q_positive_alarms").parse().unwrap_or(0) }
            }
            _ => return None,
        })
    })();
    let trials_done: Option<usize> = get("trials_done").parse().ok();
    let (Some(learner), Some(trials_done)) = (learner, trials_done) else {
        warn("saved state belongs to another configuration");
        return None;
    };
    if !crate::sweep::plan::same_member(&get("member"), &m.id) || trials_done > m.cfg.trials || net.hidden != m.cfg.network.hidden {
        warn("saved state belongs to another configuration");
        return None;
    }
    // A search trains its member as the only agent of a one-agent run: agent 0.
    let agent = if es { 0 } else { m.index };
    let Some((rows, jsonl, csv)) = prior_metrics(dir, agent, trials_done) else {
        warn("metrics do not reach the saved trial");
        return None;
    };
    let (batch_jsonl, pbt_jsonl) = if pqn {
        let lines =
            |name: &str| std::fs::read_to_string(dir.join(name)).unwrap_or_default().lines().map(str::to_string).collect::<Vec<_>>();
        let batch: Vec<String> = lines("learning.jsonl").into_iter().take(trials_done).collect();
        let trial_of = |l: &String| serde_json::from_str::<serde_json::Value>(l).ok().and_then(|v| v["trial"].as_u64());
        if batch.len() != trials_done || batch.iter().enumerate().any(|(i, l)| trial_of(l) != Some(i as u64)) {
            warn("learning.jsonl does not reach the saved trial");
            return None;
        }
        let pbt = lines("pbt.jsonl").into_iter().filter(|l| trial_of(l).is_some_and(|t| (t as usize) < trials_done)).collect();
        (batch, pbt)
    } else {
        (vec![], vec![])
    };
    // States saved before the wall time was kept count from zero.
    let wall_s = get("wall_s").parse::<f64>().ok().filter(|w| w.is_finite() && *w >= 0.0).unwrap_or(0.0);
    Some(State { net, trials_done, learner, rows, jsonl, csv, batch_jsonl, pbt_jsonl, wall_s })
}

/// A member's first `n` training rows (of agent `agent`) from its metrics.csv (exact), with
/// their metrics.jsonl and metrics.csv lines verbatim; None when the files do not hold them.
fn prior_metrics(dir: &Path, agent: usize, n: usize) -> Option<(Vec<TrialMetrics>, Vec<String>, Vec<String>)> {
    // The first `n` rows are the training trials (evaluation rows come last).
    let rows: Vec<TrialMetrics> = read_metrics(&dir.join("metrics.csv")).into_iter().take(n).collect();
    let jsonl: Vec<String> =
        std::fs::read_to_string(dir.join("metrics.jsonl")).unwrap_or_default().lines().take(n).map(str::to_string).collect();
    let csv: Vec<String> =
        std::fs::read_to_string(dir.join("metrics.csv")).unwrap_or_default().lines().skip(1).take(n).map(str::to_string).collect();
    let ok = rows.len() == n
        && jsonl.len() == n
        && rows.iter().enumerate().all(|(i, r)| r.trial == i && r.kind == "train" && r.agent == agent)
        && jsonl.iter().all(|l| serde_json::from_str::<serde_json::Value>(l).is_ok());
    ok.then_some((rows, jsonl, csv))
}
