//! The figures of `ftma plot`: the seed paper's figures for a training run directory, and
//! per-parameter accuracy and capture error for a sweep directory.
//!
//! Run directory (metrics.csv, trajectories/, config.toml), as the paper's figures:
//! - `learning`: absolute mean relative error per trial (ξ mean, and ξ median) above, steps
//!   per trial with a windowed average below (Figures 2 and 7);
//! - `train_altitude_mach`, `train_controls`: altitude and Mach, stick and throttle against
//!   time in the last training trial (Figures 3, 4 and 8);
//! - `eval_altitude_mach`, `eval_controls`: the same in the nominal evaluation flight, with
//!   the proportional-controller baseline dashed (Figures 5, 6, 9 and 10).
//!
//! Sweep directory: `sweep_accuracy` and `sweep_capture` (box plots per parameter value, or
//! scatter plots for a continuous random parameter), `sweep_heatmap` (the first two
//! parameters' grid) and `sweep_learning` (median ξ per trial for each value).

use crate::error::Error;
use crate::report::figure::{Boxes, Figure, Heat, Lines, Panel, Scatter, Series, PALETTE};
use crate::report::table::Table;
use crate::stats::median;
use crate::sweep::collect;
use plotters::style::{RGBColor, BLACK};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Options of `ftma plot`.
#[derive(Debug, Clone)]
pub struct PlotOptions {
    /// One agent's learning curve instead of every agent and the median.
    pub agent: Option<usize>,
    /// Windowed average of steps per trial.
    pub window: usize,
}

impl Default for PlotOptions {
    fn default() -> Self {
        PlotOptions { agent: None, window: 25 }
    }
}

const TARGET: RGBColor = RGBColor(214, 39, 40);

/// The run's targets (H*, M*) from its config.toml (defaults if absent).
fn targets(dir: &Path) -> (f64, f64) {
    let v: Option<toml::Table> = std::fs::read_to_string(dir.join("config.toml")).ok().and_then(|t| t.parse().ok());
    let get = |k: &str, d: f64| {
        v.as_ref()
            .and_then(|t| t.get("task"))
            .and_then(|t| t.get(k))
            .and_then(|x| x.as_float().or(x.as_integer().map(|i| i as f64)))
            .unwrap_or(d)
    };
    (get("target_altitude_ft", 10_000.0), get("target_mach", 0.65))
}

/// The first file in `dir` whose name starts with `prefix` and ends with `suffix` (sorted).
fn find(dir: &Path, prefix: &str, suffix: &str) -> Option<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .ok()?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.file_name().and_then(|n| n.to_str()).is_some_and(|n| n.starts_with(prefix) && n.ends_with(suffix)))
        .collect();
    v.sort();
    v.into_iter().next()
}

/// Trailing windowed average.
pub fn windowed(v: &[(f64, f64)], w: usize) -> Vec<(f64, f64)> {
    let w = w.max(1);
    (0..v.len())
        .map(|i| {
            let lo = (i + 1).saturating_sub(w);
            let s: Vec<f64> = v[lo..=i].iter().map(|p| p.1).filter(|y| y.is_finite()).collect();
            (v[i].0, if s.is_empty() { f64::NAN } else { s.iter().sum::<f64>() / s.len() as f64 })
        })
        .collect()
}

/// Per-agent training curves: agent → (trial, ξ mean, ξ median, steps).
type Curves = BTreeMap<usize, Vec<(f64, f64, f64, f64)>>;

fn curves(t: &Table, file: &Path) -> Result<Curves, Error> {
    let kind = t.strings("kind").unwrap_or_default();
    let (agent, trial, xm, xd, steps) =
        (t.need("agent", file)?, t.need("trial", file)?, t.need("xi_mean", file)?, t.need("xi_median", file)?, t.need("steps", file)?);
    let mut c: Curves = BTreeMap::new();
    for i in 0..t.rows.len() {
        if kind.get(i).map(String::as_str) == Some("train") {
            c.entry(agent[i] as usize).or_default().push((trial[i], xm[i], xd[i], steps[i]));
        }
    }
    Ok(c)
}

/// Median over agents, per trial, of one field.
fn median_by_trial(c: &Curves, f: fn(&(f64, f64, f64, f64)) -> f64) -> Vec<(f64, f64)> {
    let mut by: BTreeMap<i64, Vec<f64>> = BTreeMap::new();
    for rows in c.values() {
        for r in rows {
            by.entry(r.0 as i64).or_default().push(f(r));
        }
    }
    by.into_iter().map(|(t, v)| (t as f64, median(&v.into_iter().filter(|x| x.is_finite()).collect::<Vec<_>>()))).collect()
}

/// An upper y limit that keeps a few spikes from flattening the rest: 1.15 × the 98th
/// percentile.
fn robust_top(values: impl Iterator<Item = f64>) -> Option<f64> {
    let mut v: Vec<f64> = values.filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let q = crate::report::figure::quantile(&v, 0.98);
    let top = v[v.len() - 1];
    Some(if top > 1.5 * q && q > 0.0 { 1.15 * q } else { top * 1.05 + 1e-9 })
}

/// The learning-curve figure of a run's metrics.csv.
pub fn learning_figure(metrics: &Path, opts: &PlotOptions, title: &str) -> Result<Figure, Error> {
    let t = Table::read(metrics)?;
    let c = curves(&t, metrics)?;
    let light = RGBColor(120, 150, 200);
    let mut xi = Lines {
        title: "absolute mean relative error ξ per trial".into(),
        x_desc: "trial".into(),
        y_desc: "ξ".into(),
        ..Default::default()
    };
    let mut st =
        Lines { title: "steps (decisions) per trial".into(), x_desc: "trial".into(), y_desc: "steps".into(), ..Default::default() };
    let w = opts.window;
    match opts.agent {
        Some(a) => {
            let rows =
                c.get(&a).ok_or_else(|| Error::Usage(format!("--agent {a}: no training rows for that agent in {}", metrics.display())))?;
            xi.series.push(Series::new(Some(&format!("agent {a}, ξ mean")), PALETTE[0], 2, rows.iter().map(|r| (r.0, r.1)).collect()));
            xi.series.push(Series::new(Some(&format!("agent {a}, ξ median")), PALETTE[1], 2, rows.iter().map(|r| (r.0, r.2)).collect()));
            let s: Vec<(f64, f64)> = rows.iter().map(|r| (r.0, r.3)).collect();
            st.series.push(Series::new(Some(&format!("agent {a}")), light, 1, s.clone()));
            st.series.push(Series::new(Some(&format!("windowed average ({w} trials)")), BLACK, 3, windowed(&s, w)));
        }
        None => {
            let many = c.len() > 1;
            if many && c.len() <= 32 {
                for rows in c.values() {
                    xi.series.push(Series::new(None, light, 1, rows.iter().map(|r| (r.0, r.1)).collect()).alpha(0.35));
                    st.series.push(Series::new(None, light, 1, rows.iter().map(|r| (r.0, r.3)).collect()).alpha(0.35));
                }
            }
            let who = if many { format!("median of {} agents", c.len()) } else { "agent".to_string() };
            xi.series.push(Series::new(Some(&format!("ξ mean, {who}")), PALETTE[0], 2, median_by_trial(&c, |r| r.1)));
            xi.series.push(Series::new(Some(&format!("ξ median, {who}")), PALETTE[1], 2, median_by_trial(&c, |r| r.2)));
            let s = median_by_trial(&c, |r| r.3);
            if !many {
                st.series.push(Series::new(Some("steps"), light, 1, s.clone()));
            }
            st.series.push(Series::new(Some(&format!("windowed average ({w} trials), {who}")), BLACK, 3, windowed(&s, w)));
        }
    }
    if let Some(top) = robust_top(xi.series.iter().flat_map(|s| s.points.iter().map(|p| p.1))) {
        xi.y_range = Some((0.0, top));
    }
    let smax = st.series.iter().flat_map(|s| s.points.iter().map(|p| p.1)).filter(|v| v.is_finite()).fold(1.0, f64::max);
    st.y_range = Some((0.0, smax * 1.05));
    Ok(Figure { title: title.into(), rows: 2, cols: 1, panel_size: (1000, 360), panels: vec![Panel::Lines(xi), Panel::Lines(st)] })
}

/// Altitude/Mach and stick/throttle figures of a trajectory CSV (with an optional baseline
/// trajectory dashed).
pub fn trajectory_figures(traj: &Path, baseline: Option<&Path>, targets: (f64, f64), what: &str) -> Result<(Figure, Figure), Error> {
    let t = Table::read(traj)?;
    let time = t.need("t", traj)?;
    let col = |name: &str| -> Result<Vec<(f64, f64)>, Error> { Ok(time.iter().copied().zip(t.need(name, traj)?).collect()) };
    let base = match baseline {
        Some(p) => {
            let b = Table::read(p)?;
            let bt = b.need("t", p)?;
            let g = |name: &str| -> Result<Vec<(f64, f64)>, Error> { Ok(bt.iter().copied().zip(b.need(name, p)?).collect()) };
            Some((g("h_ft")?, g("mach")?, g("d_long")?, g("d_thr")?))
        }
        None => None,
    };
    let t_end = time.iter().copied().chain(base.iter().flat_map(|b| b.0.iter().map(|p| p.0))).fold(0.0, f64::max);
    let hline = |y: f64, label: &str| Series::new(Some(label), TARGET, 1, vec![(0.0, y), (t_end, y)]).dashed();
    let grey = RGBColor(110, 110, 110);
    let mut h = Lines { title: format!("altitude, {what}"), x_desc: "time (s)".into(), y_desc: "H (ft)".into(), ..Default::default() };
    h.series.push(Series::new(Some("agent"), PALETTE[0], 2, col("h_ft")?));
    let mut m = Lines { title: format!("Mach number, {what}"), x_desc: "time (s)".into(), y_desc: "M".into(), ..Default::default() };
    m.series.push(Series::new(Some("agent"), PALETTE[0], 2, col("mach")?));
    let mut s = Lines {
        title: format!("longitudinal stick δLONG, {what}"),
        x_desc: "time (s)".into(),
        y_desc: "δLONG (norm.)".into(),
        ..Default::default()
    };
    s.series.push(Series::new(Some("agent"), PALETTE[2], 2, col("d_long")?));
    let mut th =
        Lines { title: format!("throttle δTHR, {what}"), x_desc: "time (s)".into(), y_desc: "δTHR (norm.)".into(), ..Default::default() };
    th.series.push(Series::new(Some("agent"), PALETTE[1], 2, col("d_thr")?));
    if let Some((bh, bm, bs, bth)) = base {
        h.series.push(Series::new(Some("P-controller baseline"), grey, 1, bh).dashed());
        m.series.push(Series::new(Some("P-controller baseline"), grey, 1, bm).dashed());
        s.series.push(Series::new(Some("P-controller baseline"), grey, 1, bs).dashed());
        th.series.push(Series::new(Some("P-controller baseline"), grey, 1, bth).dashed());
    }
    h.series.push(hline(targets.0, "target H*"));
    m.series.push(hline(targets.1, "target M*"));
    let name = traj.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
    let alt = Figure {
        title: format!("altitude and Mach number, {what} ({name})"),
        rows: 2,
        cols: 1,
        panel_size: (1000, 330),
        panels: vec![Panel::Lines(h), Panel::Lines(m)],
    };
    let ctl = Figure {
        title: format!("stick and throttle, {what} ({name})"),
        rows: 2,
        cols: 1,
        panel_size: (1000, 330),
        panels: vec![Panel::Lines(s), Panel::Lines(th)],
    };
    Ok((alt, ctl))
}

/// Writes the figures of a training run directory into `out`.
pub fn plot_run(dir: &Path, out: &Path, opts: &PlotOptions) -> Result<Vec<PathBuf>, Error> {
    let metrics = dir.join("metrics.csv");
    if !metrics.exists() {
        return Err(Error::Usage(format!("{}: no metrics.csv (not a training run directory)", dir.display())));
    }
    let mut written = vec![];
    let trials = curves(&Table::read(&metrics)?, &metrics)?.values().map(|c| c.len()).max().unwrap_or(0);
    let title = format!("learning curves: {} ({} trials)", dir.display(), trials);
    written.extend(learning_figure(&metrics, opts, &title)?.save(out, "learning")?);
    let tdir = dir.join("trajectories");
    let tg = targets(dir);
    if let Some(p) = find(&tdir, "train_last_agent", ".csv") {
        let (a, c) = trajectory_figures(&p, None, tg, "last training trial")?;
        written.extend(a.save(out, "train_altitude_mach")?);
        written.extend(c.save(out, "train_controls")?);
    }
    if let Some(p) = find(&tdir, "eval_agent", "_start0.csv") {
        let base = tdir.join("pcontrol_start0.csv");
        let (a, c) = trajectory_figures(&p, base.exists().then_some(base.as_path()), tg, "evaluation (ε = 0), nominal start")?;
        written.extend(a.save(out, "eval_altitude_mach")?);
        written.extend(c.save(out, "eval_controls")?);
    }
    written.extend(crate::report::batch_plots::plot_batch(dir, out)?);
    Ok(written)
}

/// Sorted distinct values of a parameter column (numerically when they all are numbers).
fn levels(values: &[String]) -> Vec<String> {
    let mut v: Vec<String> = values.to_vec();
    v.sort();
    v.dedup();
    if v.iter().all(|s| s.parse::<f64>().is_ok()) {
        v.sort_by(|a, b| a.parse::<f64>().unwrap_or(0.0).total_cmp(&b.parse::<f64>().unwrap_or(0.0)));
    }
    v
}

/// A panel of one metric against one parameter: box plots per value, or a scatter plot when
/// the parameter takes many numeric values (a random sweep's continuous draw).
fn metric_panel(param: &str, pvals: &[String], metric: &[f64], y_desc: &str) -> Panel {
    let lv = levels(pvals);
    let numeric: Option<Vec<f64>> = pvals.iter().map(|s| s.parse::<f64>().ok()).collect();
    if let (true, Some(xs)) = (lv.len() > 12, numeric) {
        let pos = xs.iter().all(|x| *x > 0.0);
        let (lo, hi) = xs.iter().fold((f64::INFINITY, 0.0f64), |(a, b), x| (a.min(*x), b.max(*x)));
        return Panel::Scatter(Scatter {
            title: format!("{y_desc} against {param}"),
            x_desc: param.into(),
            y_desc: y_desc.into(),
            points: xs.into_iter().zip(metric.iter().copied()).collect(),
            log_x: pos && hi / lo > 20.0,
        });
    }
    let values = lv.iter().map(|l| pvals.iter().zip(metric).filter(|(p, _)| *p == l).map(|(_, m)| *m).collect()).collect();
    Panel::Boxes(Boxes { title: format!("{y_desc} by {param}"), x_desc: param.into(), y_desc: y_desc.into(), categories: lv, values })
}

/// Writes the figures of a sweep directory into `out`.
pub fn plot_sweep(dir: &Path, out: &Path) -> Result<Vec<PathBuf>, Error> {
    let (header, rows, planned) = collect::table(dir)?;
    if rows.is_empty() {
        return Err(Error::Usage(format!("{}: no complete members yet (0 of {planned})", dir.display())));
    }
    let t = Table { header, rows };
    let plan = collect::read_plan(dir)?;
    let params: Vec<String> = {
        let mut k: Vec<String> = plan.iter().flat_map(|m| m.overrides.keys().cloned()).collect();
        k.sort();
        k.dedup();
        k
    };
    let metric = |name: &str| t.numbers(name).unwrap_or_else(|| vec![f64::NAN; t.rows.len()]);
    let acc_mean = metric("accuracy_last50_mean");
    let acc_med = metric("accuracy_last50_median");
    let dh = metric("eval_final_abs_dh_ft_median");
    let dm = metric("eval_final_abs_dmach_median");
    let mut written = vec![];
    let n = t.rows.len();
    let title_tail = format!("{} ({} of {} members complete)", dir.display(), n, planned);
    let keys: Vec<String> = if params.is_empty() { vec!["seed".into()] } else { params.clone() };
    let pv = |k: &str| t.strings(k).unwrap_or_default();
    let mut acc = vec![];
    let mut cap = vec![];
    for k in &keys {
        let v = pv(k);
        acc.push(metric_panel(k, &v, &acc_mean, "accuracy, last 50 trials (mean ξ)"));
        acc.push(metric_panel(k, &v, &acc_med, "accuracy, last 50 trials (median ξ)"));
        cap.push(metric_panel(k, &v, &dh, "final |ΔH| in evaluation (ft)"));
        cap.push(metric_panel(k, &v, &dm, "final |ΔM| in evaluation"));
    }
    let rows_n = keys.len();
    Figure {
        title: format!("final accuracy per parameter value: {title_tail}"),
        rows: rows_n,
        cols: 2,
        panel_size: (620, 380),
        panels: acc,
    }
    .save(out, "sweep_accuracy")?
    .into_iter()
    .for_each(|p| written.push(p));
    written.extend(
        Figure {
            title: format!("capture error per parameter value: {title_tail}"),
            rows: rows_n,
            cols: 2,
            panel_size: (620, 380),
            panels: cap,
        }
        .save(out, "sweep_capture")?,
    );
    if params.len() >= 2 {
        let (kx, ky) = (&params[0], &params[1]);
        let (vx, vy) = (pv(kx), pv(ky));
        let (lx, ly) = (levels(&vx), levels(&vy));
        if lx.len() <= 12 && ly.len() <= 12 {
            let grid = |m: &[f64]| -> Vec<Vec<f64>> {
                ly.iter()
                    .map(|y| {
                        lx.iter()
                            .map(|x| {
                                let c: Vec<f64> =
                                    (0..n).filter(|&i| &vx[i] == x && &vy[i] == y && m[i].is_finite()).map(|i| m[i]).collect();
                                median(&c)
                            })
                            .collect()
                    })
                    .collect()
            };
            let heat = |m: &[f64], what: &str, good: bool| {
                Panel::Heat(Heat {
                    title: format!("{what} (median over members)"),
                    x_desc: kx.clone(),
                    y_desc: ky.clone(),
                    x_cats: lx.clone(),
                    y_cats: ly.clone(),
                    cells: grid(m),
                    high_is_good: good,
                    scale: None,
                })
            };
            written.extend(
                Figure {
                    title: format!("{kx} × {ky}: {title_tail}"),
                    rows: 1,
                    cols: 2,
                    panel_size: (620, 420),
                    panels: vec![
                        heat(&acc_med, "accuracy, last 50 trials (median ξ)", true),
                        heat(&dh, "final |ΔH| in evaluation (ft)", false),
                    ],
                }
                .save(out, "sweep_heatmap")?,
            );
        }
    }
    // Learning curves by parameter value: median over members of each trial's median ξ.
    let ids = t.strings("id").unwrap_or_default();
    let mut member_curves: BTreeMap<String, Vec<(f64, f64)>> = BTreeMap::new();
    for id in &ids {
        let p = crate::sweep::member::member_dir(dir, id).join("metrics.csv");
        if let Ok(mt) = Table::read(&p) {
            if let Ok(c) = curves(&mt, &p) {
                member_curves.insert(id.clone(), c.values().flatten().map(|r| (r.0, r.2)).collect());
            }
        }
    }
    let mut panels = vec![];
    for k in &keys {
        let v = pv(k);
        let lv = levels(&v);
        if lv.len() > 12 {
            continue;
        }
        let mut l = Lines {
            title: format!("median ξ per trial by {k}"),
            x_desc: "trial".into(),
            y_desc: "ξ (median over members)".into(),
            ..Default::default()
        };
        for (j, level) in lv.iter().enumerate() {
            let mut by: BTreeMap<i64, Vec<f64>> = BTreeMap::new();
            for (i, id) in ids.iter().enumerate() {
                if &v[i] == level {
                    for (tr, x) in member_curves.get(id).into_iter().flatten() {
                        by.entry(*tr as i64).or_default().push(*x);
                    }
                }
            }
            let pts = by.into_iter().map(|(tr, xs)| (tr as f64, median(&xs))).collect();
            l.series.push(Series::new(Some(&format!("{k} = {level}")), PALETTE[j % PALETTE.len()], 2, pts));
        }
        if let Some(top) = robust_top(l.series.iter().flat_map(|s| s.points.iter().map(|p| p.1))) {
            l.y_range = Some((0.0, top));
        }
        panels.push(Panel::Lines(l));
    }
    if !panels.is_empty() {
        let r = panels.len();
        written.extend(
            Figure {
                title: format!("learning curves by parameter value: {title_tail}"),
                rows: r,
                cols: 1,
                panel_size: (1000, 340),
                panels,
            }
            .save(out, "sweep_learning")?,
        );
    }
    Ok(written)
}
