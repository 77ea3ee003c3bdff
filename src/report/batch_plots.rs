//! The figures of a batch-learner run (`learning.algorithm = "pqn"`): `capture`, the learning
//! curves per trial from learning.jsonl (each agent's greedy-flight return, thin, the
//! population median and interquartile band, the proportional controller's return as a
//! dashed line; the fraction of agents whose greedy flight captured, and the exploring
//! flights' crash fraction), and with population-based training `lineage` from pbt.jsonl
//! (one arrow per copy, from the agent copied to the agent replaced, at its trial; each
//! agent's learning rate after each copy), and with a training envelope `grid`
//! (`report::grid_plot`).

use crate::error::Error;
use crate::report::figure::{quantile, Figure, Lines, Panel, Series, PALETTE};
use plotters::style::{RGBColor, BLACK};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The rows of a JSON-lines file (an unreadable line is an error naming the file and line).
fn read_jsonl(path: &Path) -> Result<Vec<serde_json::Value>, Error> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| serde_json::from_str(l).map_err(|e| Error::Config(format!("{}: line {}: {e}", path.display(), i + 1))))
        .collect()
}

fn num(v: &serde_json::Value, k: &str) -> f64 {
    v[k].as_f64().unwrap_or(f64::NAN)
}

/// Per trial, a statistic of the values of every agent.
fn by_trial(rows: &[serde_json::Value], value: impl Fn(&serde_json::Value) -> f64, stat: impl Fn(&[f64]) -> f64) -> Vec<(f64, f64)> {
    let mut by: BTreeMap<i64, Vec<f64>> = BTreeMap::new();
    for r in rows {
        let v = value(r);
        if v.is_finite() {
            by.entry(r["trial"].as_i64().unwrap_or(0)).or_default().push(v);
        }
    }
    by.into_iter()
        .map(|(t, mut v)| {
            v.sort_by(f64::total_cmp);
            (t as f64, stat(&v))
        })
        .collect()
}

/// The learning-curve figure of a batch-learner run (`dir/learning.jsonl`), or none.
pub fn capture_figure(dir: &Path) -> Result<Option<Figure>, Error> {
    let path = dir.join("learning.jsonl");
    if !path.exists() {
        return Ok(None);
    }
    let rows = read_jsonl(&path)?;
    let light = RGBColor(120, 150, 200);
    let mut ret =
        Lines { title: "greedy flight's return per trial".into(), x_desc: "trial".into(), y_desc: "return".into(), ..Default::default() };
    let mut agents: BTreeMap<i64, Vec<(f64, f64)>> = BTreeMap::new();
    for r in &rows {
        agents.entry(r["agent"].as_i64().unwrap_or(0)).or_default().push((num(r, "trial"), num(r, "greedy_return")));
    }
    if agents.len() <= 32 {
        for pts in agents.values() {
            ret.series.push(Series::new(None, light, 1, pts.clone()).alpha(0.35));
        }
    }
    let n = agents.len();
    ret.series.push(Series::new(
        Some(&format!("25th percentile of {n} agents")),
        PALETTE[1],
        1,
        by_trial(&rows, |r| num(r, "greedy_return"), |v| quantile(v, 0.25)),
    ));
    ret.series.push(Series::new(
        Some(&format!("75th percentile of {n} agents")),
        PALETTE[1],
        1,
        by_trial(&rows, |r| num(r, "greedy_return"), |v| quantile(v, 0.75)),
    ));
    let median = by_trial(&rows, |r| num(r, "greedy_return"), |v| quantile(v, 0.5));
    ret.series.push(Series::new(Some(&format!("median of {n} agents")), PALETTE[0], 3, median.clone()));
    let summary: Option<serde_json::Value> =
        std::fs::read_to_string(dir.join("summary.json")).ok().and_then(|t| serde_json::from_str(&t).ok());
    if let (Some(p), Some(first), Some(last)) =
        (summary.as_ref().and_then(|s| s["baseline_pcontrol_return"].as_f64()), median.first(), median.last())
    {
        ret.series.push(Series::new(Some("proportional controller"), BLACK, 2, vec![(first.0, p), (last.0, p)]).dashed());
    }
    let mut cap = Lines {
        title: "fraction per trial".into(),
        x_desc: "trial".into(),
        y_desc: "fraction".into(),
        y_range: Some((0.0, 1.0)),
        ..Default::default()
    };
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    let flag = |r: &serde_json::Value| if r["greedy_captured"].as_bool().unwrap_or(false) { 1.0 } else { 0.0 };
    cap.series.push(Series::new(Some("agents whose greedy flight captured"), PALETTE[0], 2, by_trial(&rows, flag, mean)));
    cap.series.push(Series::new(
        Some("exploring flights captured"),
        PALETTE[2],
        1,
        by_trial(&rows, |r| num(r, "explore_captured_fraction"), mean),
    ));
    cap.series.push(Series::new(
        Some("exploring flights crashed or departed"),
        PALETTE[3],
        1,
        by_trial(&rows, |r| num(r, "explore_crash_fraction"), mean),
    ));
    cap.series.push(Series::new(Some("ε of the exploring flights"), BLACK, 1, by_trial(&rows, |r| num(r, "epsilon"), mean)).dashed());
    Ok(Some(Figure {
        title: format!("learning: {}", dir.display()),
        rows: 2,
        cols: 1,
        panel_size: (1000, 360),
        panels: vec![Panel::Lines(ret), Panel::Lines(cap)],
    }))
}

/// The lineage figure of a population-based run (`dir/pbt.jsonl`), or none.
pub fn lineage_figure(dir: &Path) -> Result<Option<Figure>, Error> {
    let path = dir.join("pbt.jsonl");
    if !path.exists() {
        return Ok(None);
    }
    let events = read_jsonl(&path)?;
    let mut arrows = Lines {
        title: "copies: from the agent copied (open end) to the agent replaced".into(),
        x_desc: "trial".into(),
        y_desc: "agent".into(),
        ..Default::default()
    };
    let mut lr = Lines {
        title: "learning rate after each copy".into(),
        x_desc: "trial".into(),
        y_desc: "pqn.learning_rate".into(),
        ..Default::default()
    };
    let mut per_agent: BTreeMap<i64, Vec<(f64, f64)>> = BTreeMap::new();
    for (k, e) in events.iter().enumerate() {
        let (t, to, from) = (num(e, "trial"), num(e, "agent"), num(e, "copied_from"));
        let c = PALETTE[k % PALETTE.len()];
        arrows.series.push(Series::new(None, c, 2, vec![(t, from), (t + 0.6, to)]));
        per_agent.entry(to as i64).or_default().push((t, num(e, "learning_rate")));
    }
    for (a, pts) in per_agent {
        lr.series.push(Series::new(Some(&format!("agent {a}")), PALETTE[a as usize % PALETTE.len()], 2, pts));
    }
    if events.is_empty() {
        arrows.series.push(Series::new(Some("no copies"), BLACK, 1, vec![]));
    }
    Ok(Some(Figure {
        title: format!("population-based training: {}", dir.display()),
        rows: 2,
        cols: 1,
        panel_size: (1000, 360),
        panels: vec![Panel::Lines(arrows), Panel::Lines(lr)],
    }))
}

/// Writes the batch-learner figures of a run directory into `out` (none for other runs).
pub fn plot_batch(dir: &Path, out: &Path) -> Result<Vec<PathBuf>, Error> {
    let mut written = vec![];
    if let Some(f) = capture_figure(dir)? {
        written.extend(f.save(out, "capture")?);
    }
    if let Some(f) = lineage_figure(dir)? {
        written.extend(f.save(out, "lineage")?);
    }
    if let Some(f) = crate::report::grid_plot::grid_figure(dir)? {
        written.extend(f.save(out, "grid")?);
    }
    Ok(written)
}
