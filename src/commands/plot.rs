//! `ftma plot` and `ftma eval --acmi`.

use crate::cli::{DeviceArgs, EvalArgs, PlotArgs};
use crate::error::Error;
use crate::report::acmi;
use crate::report::plots::{self, PlotOptions};

/// Runs `ftma plot`: a sweep directory (sweep.toml or members.jsonl) or a training run
/// directory (metrics.csv).
pub fn run(a: &PlotArgs) -> Result<String, Error> {
    let out = a.out.clone().unwrap_or_else(|| a.dir.join("plots"));
    let written = if a.dir.join("members.jsonl").exists() {
        plots::plot_sweep(&a.dir, &out)?
    } else if a.dir.join("metrics.csv").exists() {
        plots::plot_run(&a.dir, &out, &PlotOptions { agent: a.agent, window: a.window })?
    } else {
        return Err(Error::Usage(format!(
            "{}: neither a training run directory (metrics.csv) nor a sweep directory (members.jsonl)",
            a.dir.display()
        )));
    };
    Ok(written.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join("\n"))
}

/// Runs `ftma eval` and, with `--acmi`, writes the evaluation flights (and the P-controller
/// baseline's nominal flight) as a Tacview ACMI file.
pub fn eval_with_acmi(a: &EvalArgs, device: &DeviceArgs) -> Result<String, Error> {
    let Some(acmi_path) = &a.acmi else { return super::train::eval(a, device) };
    let temp = a.out.is_none().then(|| std::env::temp_dir().join(format!("ftma-eval-acmi-{}", std::process::id())));
    let out = a.out.clone().or_else(|| temp.clone()).unwrap_or_default();
    let mut inner = a.clone();
    inner.out = Some(out.clone());
    inner.acmi = None;
    // A temporary directory is ours to replace.
    inner.overwrite |= temp.is_some();
    let text = super::train::eval(&inner, device);
    let written = text.and_then(|text| {
        let side_path = a.checkpoint.with_extension("json");
        let side: serde_json::Value =
            std::fs::read_to_string(&side_path).ok().and_then(|t| serde_json::from_str(&t).ok()).unwrap_or(serde_json::Value::Null);
        let agent = side["agent"].as_u64().unwrap_or(0);
        let aircraft = side["aircraft"].as_str().unwrap_or("aircraft").to_string();
        let lat = side["config"]["aircraft"]["lat_deg"].as_f64().unwrap_or(0.0);
        let name = acmi::tacview_name(&aircraft);
        let d = out.join("trajectories");
        let colors = ["Blue", "Green", "Violet", "Orange", "Yellow", "Cyan"];
        let mut tracks = vec![];
        for k in 0..a.trials {
            let p = d.join(format!("eval_agent{agent:03}_start{k}.csv"));
            if p.exists() {
                tracks.push(acmi::track_from_csv(&p, &name, &format!("FTMA agent {agent} start {k}"), colors[k % colors.len()], lat)?);
            }
        }
        let base = d.join("pcontrol_start0.csv");
        if base.exists() {
            tracks.push(acmi::track_from_csv(&base, &name, "P-controller baseline start 0", "Grey", lat)?);
        }
        if tracks.is_empty() {
            return Err(Error::Csv { file: d.display().to_string(), message: "no evaluation trajectory to convert".into() });
        }
        let title = format!("ftma eval: {} agent {agent} ({} evaluation flight(s))", aircraft, tracks.len() - base.exists() as usize);
        let body = acmi::acmi(&title, lat, 0.0, &tracks);
        if let Some(parent) = acmi_path.parent().filter(|p| !p.as_os_str().is_empty()) {
            std::fs::create_dir_all(parent).map_err(|e| Error::io(parent, e))?;
        }
        std::fs::write(acmi_path, body).map_err(|e| Error::io(acmi_path, e))?;
        crate::log::info(format!("wrote {} ({} object(s))", acmi_path.display(), tracks.len()));
        Ok(text)
    });
    if let Some(t) = temp {
        let _ = std::fs::remove_dir_all(t);
    }
    written
}
