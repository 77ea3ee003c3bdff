//! Trajectory CSVs (t, the 16 variables unscaled, action, Q-values,
//! cost) of evaluation and baseline flights.

use crate::backend::Episode;
use crate::error::Error;
use crate::task::observation::VARIABLES;
use std::io::Write;
use std::path::Path;

/// Writes one flight as CSV: a row per decision (the state the decision was taken in).
pub fn write_trajectory(path: &Path, ep: &Episode, dt: f64, n_actions: usize) -> Result<(), Error> {
    // Built in memory and written atomically: a failed write (a full disk) leaves no partial
    // CSV behind.
    let io = |e| Error::io(path, e);
    let mut f: Vec<u8> = Vec::new();
    let names: Vec<&str> = VARIABLES.iter().map(|v| v.name).collect();
    let qs: Vec<String> = (0..n_actions).map(|k| format!("q{k}")).collect();
    writeln!(f, "t,{},action,explored,{},cost,h_after_ft,mach_after", names.join(","), qs.join(",")).map_err(io)?;
    for (k, s) in ep.steps.iter().enumerate() {
        write!(f, "{}", k as f64 * dt).map_err(io)?;
        for v in &s.raw {
            write!(f, ",{v}").map_err(io)?;
        }
        write!(f, ",{},{}", s.action, s.explored as u8).map_err(io)?;
        for j in 0..n_actions {
            match s.q.get(j) {
                Some(q) => write!(f, ",{q}").map_err(io)?,
                None => write!(f, ",").map_err(io)?,
            }
        }
        writeln!(f, ",{},{},{}", s.cost, s.h_ft, s.mach).map_err(io)?;
    }
    crate::store::write_bytes_atomic(path, &f)
}
