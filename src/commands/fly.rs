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

/// A flight ready to fly: the trimmed start, what to record, the schedule and its length.
struct Prepared {
    batch: crate::fdm::cpu::Batch,
    names: Vec<String>,
    slots: Vec<crate::fdm::ir::Slot>,
    schedule: Option<Schedule>,
    frames: usize,
}

/// The largest `--every` (frames): recorded frame numbers travel to a GPU as 32-bit counts.
pub const MAX_EVERY: usize = 1 << 30;

/// Checks the flags, trims (always on the CPU executor) and resolves the recorded properties
/// and the controls schedule.
fn prepare(args: &FlyArgs) -> Result<Prepared, Error> {
    if !(args.duration.is_finite() && args.duration >= 0.0) {
        return Err(Error::Usage(format!("--duration {} must be a non-negative number of seconds", args.duration)));
    }
    if args.every == 0 || args.every > MAX_EVERY {
        return Err(Error::Usage(format!("--every {} must be within 1..={MAX_EVERY} frames", args.every)));
    }
    let names: Vec<String> =
        if args.record.is_empty() { DEFAULT_RECORD.iter().map(|s| s.to_string()).collect() } else { args.record.clone() };
    let (batch, _) = super::aircraft_start::start_recording(&args.ic, args.trim, &names)?;
    let model = batch.model.clone();
    let slots = names
        .iter()
        .map(|n| model.slot(n).ok_or_else(|| Error::UnknownProperty(format!("{n} (in --record)"))))
        .collect::<Result<Vec<_>, _>>()?;
    let schedule = match &args.controls {
        Some(p) => Some(Schedule::parse(&model, p)?),
        None => None,
    };
    let frames = (args.duration / DT as f64).round() as usize;
    Ok(Prepared { batch, names, slots, schedule, frames })
}

/// Flies as `ftma fly` does on `backend` and returns the recorded rows (t = 0, then every
/// N-th frame) in memory. The trim always runs on the CPU executor.
pub fn simulate(args: &FlyArgs, backend: &Backend) -> Result<Flight, Error> {
    let p = prepare(args)?;
    let mut rows = vec![];
    let mut keep = |t: f64, v: &[f32]| -> Result<(), Error> {
        rows.push((t, v.to_vec()));
        Ok(())
    };
    let r = backend::fly::fly(backend, p.batch, p.schedule.as_ref(), p.frames, args.every, &p.slots, &mut keep)?;
    Ok(Flight { names: p.names, rows, frames: r.frames, diverged: r.diverged, wall_s: r.wall_s })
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

/// Runs `ftma fly` on the backend `--backend` names (default auto): streams the CSV to
/// `--out` as rows are recorded (a flight of any length holds one chunk of rows at most) and
/// returns a one-line JSON summary. The file is created only once the start has trimmed.
pub fn run(args: &FlyArgs, device: &DeviceArgs) -> Result<String, Error> {
    let backend = backend::from_flags(device.backend, BackendChoice::Auto, device.adapter.name.as_deref(), true)?;
    refuse_existing_out(args)?;
    let p = prepare(args)?;
    let file = std::fs::File::create(&args.out).map_err(|e| Error::io(&args.out, e))?;
    let mut out = std::io::BufWriter::new(file);
    let io = |e| Error::io(&args.out, e);
    writeln!(out, "t,{}", p.names.join(",")).map_err(io)?;
    let mut progress = Progress::new(p.frames);
    let mut write_row = |t: f64, vals: &[f32]| -> Result<(), Error> {
        write!(out, "{t}").map_err(io)?;
        for v in vals {
            write!(out, ",{v}").map_err(io)?;
        }
        writeln!(out).map_err(io)?;
        progress.tick(t);
        Ok(())
    };
    let r = backend::fly::fly(&backend, p.batch, p.schedule.as_ref(), p.frames, args.every, &p.slots, &mut write_row)?;
    out.flush().map_err(io)?;
    refuse_diverged(&r, &args.out)?;
    super::json_line(&serde_json::json!({
        "frames": r.frames,
        "rows": r.rows,
        "wall_s": r.wall_s,
        "out": args.out.display().to_string(),
        "diverged": r.diverged,
        "backend": backend.name(),
        "adapter": backend.adapter(),
    }))
}

/// A progress line on stderr every 10 s of wall time for a long flight (none for a short one).
struct Progress {
    started: std::time::Instant,
    /// Wall time (s) of the last line.
    last: f64,
    /// Rows seen (the clock is read every 256th).
    rows: u64,
    total_s: f64,
}

impl Progress {
    fn new(frames: usize) -> Self {
        Progress { started: std::time::Instant::now(), last: 0.0, rows: 0, total_s: frames as f64 * DT as f64 }
    }

    fn tick(&mut self, t: f64) {
        self.rows += 1;
        if !self.rows.is_multiple_of(256) {
            return;
        }
        let wall = self.started.elapsed().as_secs_f64();
        if wall - self.last >= 10.0 {
            self.last = wall;
            crate::log::progress(format!("fly: t = {t:.1} of {:.1} s ({:.1}%)", self.total_s, 100.0 * t / self.total_s.max(1e-9)));
        }
    }
}

/// A flight whose state became non-finite is an error ([`Error::Diverged`], exit 8) once its
/// CSV is written, so a script does not take NaN rows for a result.
fn refuse_diverged(r: &backend::fly::Recording, out: &std::path::Path) -> Result<(), Error> {
    if !r.diverged && r.first_non_finite_t.is_none() {
        return Ok(());
    }
    let at = r.first_non_finite_t.map_or_else(String::new, |t| format!("; the first non-finite row is at t = {t} s"));
    Err(Error::Diverged(format!(
        "the state became non-finite within {} frames{at}; the {} rows recorded are in {}",
        r.frames,
        r.rows,
        out.display()
    )))
}
