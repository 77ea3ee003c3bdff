//! `ftma fly`: fly one aircraft with scheduled controls and record properties to CSV, in
//! the schema of `scripts/jsbsim_oracle.py fly`.

use crate::backend::{self, Backend, BackendChoice};
use crate::cli::{DeviceArgs, FlyArgs};
use crate::error::Error;
use crate::fdm::cpu::DT;
use crate::fdm::inputs::Schedule;
use std::io::Write;

/// The record set when `--record` is not given.
pub const DEFAULT_RECORD: &[&str] = &[
    "position/h-sl-ft",
    "velocities/mach",
    "velocities/vt-fps",
    "aero/alpha-deg",
    "aero/beta-deg",
    "attitude/theta-deg",
    "attitude/phi-deg",
    "attitude/psi-deg",
    "velocities/p-rad_sec",
    "velocities/q-rad_sec",
    "velocities/r-rad_sec",
    "propulsion/engine/thrust-lbs",
    "inertia/weight-lbs",
    "fcs/elevator-pos-rad",
];

/// A recorded flight: column names, then rows of (t, values).
#[derive(Debug, Clone, PartialEq)]
pub struct Flight {
    pub names: Vec<String>,
    pub rows: Vec<(f64, Vec<f32>)>,
    pub frames: usize,
    pub diverged: bool,
    pub wall_s: f64,
}

/// Flies as `ftma fly` does on `backend` and returns the recorded rows (t = 0, then every
/// N-th frame). The trim always runs on the CPU executor.
pub fn simulate(args: &FlyArgs, backend: &Backend) -> Result<Flight, Error> {
    if !(args.duration.is_finite() && args.duration >= 0.0) {
        return Err(Error::Usage(format!("--duration {} must be a non-negative number of seconds", args.duration)));
    }
    if args.every == 0 {
        return Err(Error::Usage("--every must be at least 1".into()));
    }
    let (batch, _) = super::aircraft_start::start(&args.ic, args.trim)?;
    let model = batch.model.clone();
    let names: Vec<String> =
        if args.record.is_empty() { DEFAULT_RECORD.iter().map(|s| s.to_string()).collect() } else { args.record.clone() };
    let slots = names
        .iter()
        .map(|n| model.slot(n).ok_or_else(|| Error::UnknownProperty(format!("{n} (in --record)"))))
        .collect::<Result<Vec<_>, _>>()?;
    let schedule = match &args.controls {
        Some(p) => Some(Schedule::parse(&model, p)?),
        None => None,
    };
    let frames = (args.duration / DT as f64).round() as usize;
    let r = backend::fly::fly(backend, batch, schedule.as_ref(), frames, args.every, &slots)?;
    Ok(Flight { names, rows: r.rows, frames: r.frames, diverged: r.diverged, wall_s: r.wall_s })
}

/// An existing `--out` file is kept unless `--overwrite` (exit 2, naming it), as `ftma train`
/// and `ftma eval` keep an earlier run's directory.
fn refuse_existing_out(args: &FlyArgs) -> Result<(), Error> {
    if args.out.exists() && !args.overwrite {
        return Err(Error::Usage(format!(
            "--out {}: the file already exists; choose another file or pass --overwrite to replace it",
            args.out.display()
        )));
    }
    Ok(())
}

/// Runs `ftma fly` on the backend `--backend` names (default auto): writes the CSV and
/// returns a one-line JSON summary.
pub fn run(args: &FlyArgs, device: &DeviceArgs) -> Result<String, Error> {
    let backend = backend::from_flags(device.backend, BackendChoice::Auto, device.adapter.name.as_deref(), true)?;
    refuse_existing_out(args)?;
    let flight = simulate(args, &backend)?;
    let file = std::fs::File::create(&args.out).map_err(|e| Error::io(&args.out, e))?;
    let mut out = std::io::BufWriter::new(file);
    let io = |e| Error::io(&args.out, e);
    writeln!(out, "t,{}", flight.names.join(",")).map_err(io)?;
    for (t, vals) in &flight.rows {
        write!(out, "{t}").map_err(io)?;
        for v in vals {
            write!(out, ",{v}").map_err(io)?;
        }
        writeln!(out).map_err(io)?;
    }
    out.flush().map_err(io)?;
    refuse_diverged(&flight, &args.out)?;
    super::json_line(&serde_json::json!({
        "frames": flight.frames,
        "rows": flight.rows.len(),
        "wall_s": flight.wall_s,
        "out": args.out.display().to_string(),
        "diverged": flight.diverged,
        "backend": backend.name(),
        "adapter": backend.adapter(),
    }))
}

/// A flight whose state became non-finite is an error ([`Error::Diverged`], exit 8) once its
/// CSV is written, so a script does not take NaN rows for a result.
fn refuse_diverged(flight: &Flight, out: &std::path::Path) -> Result<(), Error> {
    let first_bad = flight.rows.iter().find(|(_, v)| v.iter().any(|x| !x.is_finite())).map(|(t, _)| *t);
    if !flight.diverged && first_bad.is_none() {
        return Ok(());
    }
    let at = first_bad.map_or_else(String::new, |t| format!("; the first non-finite row is at t = {t} s"));
    Err(Error::Diverged(format!(
        "the state became non-finite within {} frames{at}; the {} rows recorded are in {}",
        flight.frames,
        flight.rows.len(),
        out.display()
    )))
}
