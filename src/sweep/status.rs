//! `ftma sweep status DIR`: where a sweep stands, read from its directory alone (so it works
//! on a login node while array tasks run elsewhere): per planned member, complete, in
//! progress, interrupted (state saved), failed or not started, with trials done (training rows
//! in metrics.csv), the host and the age of its last metrics write. A member whose process
//! was killed (SIGKILL, node loss) still reads "running": the age of its last write tells.

use crate::error::Error;
use crate::sweep::collect::read_plan;
use crate::sweep::member::member_dir;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;

/// One member's standing.
#[derive(Debug, Clone, Serialize)]
pub struct MemberStatus {
    pub id: String,
    /// complete | running | interrupted | failed | corrupt (result.json unreadable) | pending.
    pub status: String,
    /// Training trials (or generations) in its metrics.csv.
    pub trials_done: usize,
    /// Its config's trial count (None before it started).
    pub trials: Option<usize>,
    /// Whether a saved in-progress state is there for a rerun to continue from.
    pub state_saved: bool,
    pub host: Option<String>,
    /// Seconds since its metrics.csv was last written.
    pub last_write_s: Option<f64>,
}

/// A sweep's standing: the members and their counts by status.
#[derive(Debug, Clone, Serialize)]
pub struct SweepStatus {
    pub planned: usize,
    pub counts: BTreeMap<String, usize>,
    pub members: Vec<MemberStatus>,
}

/// Reads the standing of the sweep in `dir`.
pub fn status(dir: &Path) -> Result<SweepStatus, Error> {
    let plan = read_plan(dir)?;
    let members: Vec<MemberStatus> = plan.iter().map(|m| member_status(&member_dir(dir, &m.id), &m.id)).collect();
    let mut counts = BTreeMap::new();
    for m in &members {
        *counts.entry(m.status.clone()).or_insert(0) += 1;
    }
    Ok(SweepStatus { planned: plan.len(), counts, members })
}

fn member_status(dir: &Path, id: &str) -> MemberStatus {
    let read_json =
        |name: &str| std::fs::read_to_string(dir.join(name)).ok().and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok());
    let meta = read_json("meta.json");
    let result = crate::sweep::member::completion(dir);
    let complete = result == crate::sweep::member::Completion::Complete;
    let csv = dir.join("metrics.csv");
    let trials_done =
        std::fs::read_to_string(&csv).map(|t| t.lines().skip(1).filter(|l| l.split(',').nth(2) == Some("train")).count()).unwrap_or(0);
    let last_write_s = std::fs::metadata(&csv).and_then(|m| m.modified()).ok().and_then(|t| t.elapsed().ok()).map(|d| d.as_secs_f64());
    let state_saved = dir.join("state.safetensors").exists();
    let status = if complete {
        "complete".to_string()
    } else if matches!(result, crate::sweep::member::Completion::Unreadable(_)) {
        // A rerun sets its directory aside and trains it again.
        "corrupt".to_string()
    } else if !dir.exists() {
        "pending".to_string()
    } else {
        match meta.as_ref().and_then(|m| m["status"].as_str()) {
            Some("interrupted") => "interrupted",
            Some("failed") => "failed",
            // A member complete in meta.json but without its result.json was cut off while
            // writing it: the rerun evaluates it again.
            Some(_) | None => "running",
        }
        .to_string()
    };
    MemberStatus {
        id: id.to_string(),
        status,
        trials_done,
        trials: meta.as_ref().and_then(|m| m["trials"].as_u64()).map(|n| n as usize),
        state_saved,
        host: meta.as_ref().and_then(|m| m["host"]["hostname"].as_str()).map(str::to_string),
        last_write_s,
    }
}

/// The standing as text: counts, then every member that is not complete.
pub fn describe(s: &SweepStatus) -> String {
    let complete = s.counts.get("complete").copied().unwrap_or(0);
    let counts: Vec<String> = s.counts.iter().map(|(k, n)| format!("{n} {k}")).collect();
    let mut out = format!("{complete} of {} planned member(s) complete ({})", s.planned, counts.join(", "));
    let open: Vec<&MemberStatus> = s.members.iter().filter(|m| m.status != "complete" && m.status != "pending").collect();
    if !open.is_empty() {
        out.push_str(&format!("\n{:<12} {:<12} {:>13} {:<6} {:<16} last write", "member", "status", "trials", "state", "host"));
        for m in open {
            let trials = match m.trials {
                Some(n) => format!("{}/{}", m.trials_done, n),
                None => m.trials_done.to_string(),
            };
            let age = m.last_write_s.map_or("-".to_string(), |s| format!("{s:.0} s ago"));
            let state = if m.state_saved { "saved" } else { "-" };
            out.push_str(&format!(
                "\n{:<12} {:<12} {:>13} {:<6} {:<16} {age}",
                m.id,
                m.status,
                trials,
                state,
                m.host.as_deref().unwrap_or("-")
            ));
        }
    }
    out
}
