//! The held-out grid of an envelope-trained run (`grid.jsonl`): the fraction of the agents
//! that captured each start/target pair, and whether the proportional controller did, as two
//! heat maps over (Δ target altitude, Δ target Mach) from the nominal start.

use crate::error::Error;
use crate::report::figure::{Figure, Heat, Panel};
use std::collections::BTreeMap;
use std::path::Path;

/// The grid figure of a run directory with a `grid.jsonl`, or none.
pub fn grid_figure(dir: &Path) -> Result<Option<Figure>, Error> {
    let path = dir.join("grid.jsonl");
    if !path.exists() {
        return Ok(None);
    }
    let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
    // (Δh ft, ΔM × 1000 rounded) → (agents' captures, agents' flights, controller's capture).
    let mut cells: BTreeMap<(i64, i64), (usize, usize, f64)> = BTreeMap::new();
    for (i, line) in text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty()) {
        let r: serde_json::Value =
            serde_json::from_str(line).map_err(|e| Error::Config(format!("{}: line {}: {e}", path.display(), i + 1)))?;
        let key = (
            r["delta_altitude_ft"].as_f64().unwrap_or(0.0).round() as i64,
            (r["delta_mach"].as_f64().unwrap_or(0.0) * 1000.0).round() as i64,
        );
        let captured = r["captured"].as_bool().unwrap_or(false);
        let c = cells.entry(key).or_insert((0, 0, f64::NAN));
        if r["pilot"] == "pcontrol" {
            c.2 = captured as u8 as f64;
        } else {
            c.0 += captured as usize;
            c.1 += 1;
        }
    }
    let xs: Vec<i64> = cells.keys().map(|k| k.1).collect::<std::collections::BTreeSet<_>>().into_iter().collect();
    let ys: Vec<i64> = cells.keys().map(|k| k.0).collect::<std::collections::BTreeSet<_>>().into_iter().collect();
    let grid = |f: &dyn Fn(&(usize, usize, f64)) -> f64| -> Vec<Vec<f64>> {
        ys.iter().map(|y| xs.iter().map(|x| cells.get(&(*y, *x)).map_or(f64::NAN, f)).collect()).collect()
    };
    let heat = |title: &str, cells: Vec<Vec<f64>>| {
        Panel::Heat(Heat {
            title: title.into(),
            x_desc: "target Mach − start Mach".into(),
            y_desc: "target altitude − start altitude (ft)".into(),
            x_cats: xs.iter().map(|x| format!("{:+.3}", *x as f64 / 1000.0)).collect(),
            y_cats: ys.iter().map(|y| format!("{y:+}")).collect(),
            cells,
            high_is_good: true,
            scale: Some((0.0, 1.0)),
        })
    };
    let agents = grid(&|c| if c.1 > 0 { c.0 as f64 / c.1 as f64 } else { f64::NAN });
    let controller = grid(&|c| c.2);
    Ok(Some(Figure {
        title: format!("held-out grid: {}", dir.display()),
        rows: 1,
        cols: 2,
        panel_size: (620, 420),
        panels: vec![
            heat("fraction of the agents that captured", agents),
            heat("the proportional controller captured (1) or not (0)", controller),
        ],
    }))
}
