//! Finding JSBSim data: `--jsbsim-root`, then `JSBSIM_ROOT`, then the installed `jsbsim`
//! Python package's root; and an aircraft: a file on disk, else one of the project's
//! embedded aircraft (by name or repository path, see [`super::embedded`]), else a name under
//! that root.

use crate::error::Error;
use std::path::{Path, PathBuf};

/// The JSBSim root to use, if any can be found.
pub fn jsbsim_root(explicit: Option<&Path>) -> Option<PathBuf> {
    if let Some(p) = explicit {
        return Some(p.to_path_buf());
    }
    if let Ok(p) = std::env::var("JSBSIM_ROOT") {
        if !p.is_empty() {
            return Some(PathBuf::from(p));
        }
    }
    python_package_root()
}

/// The root of the installed `jsbsim` Python package (asks `$FTMA_PYTHON` or `python3`).
pub fn python_package_root() -> Option<PathBuf> {
    let python = std::env::var("FTMA_PYTHON").unwrap_or_else(|_| "python3".to_string());
    let out = std::process::Command::new(python).args(["-c", "import jsbsim; print(jsbsim.get_default_root_dir())"]).output().ok()?;
    if !out.status.success() {
        return None;
    }
    let s = String::from_utf8(out.stdout).ok()?;
    let p = PathBuf::from(s.trim());
    p.is_dir().then_some(p)
}

/// Where an aircraft string resolves from, in the order [`resolve_aircraft`] tries them.
#[derive(Debug)]
pub enum AircraftSource {
    /// A file on disk at that path.
    File(PathBuf),
    /// One of the project's aircraft inside the binary.
    Embedded(&'static super::embedded::EmbeddedAircraft),
    /// Neither: a path that is missing, or a name under the JSBSim root.
    Jsbsim,
}

/// Where `aircraft` resolves from: a file on disk first, then an embedded aircraft, then the
/// JSBSim root.
pub fn source_of(aircraft: &str) -> AircraftSource {
    let as_path = Path::new(aircraft);
    if as_path.is_file() {
        return AircraftSource::File(as_path.to_path_buf());
    }
    match super::embedded::find(aircraft) {
        Some(a) => AircraftSource::Embedded(a),
        None => AircraftSource::Jsbsim,
    }
}

/// Resolves `aircraft` (a path or a name) to its main file and the root for engines/systems
/// ([`source_of`]; an embedded aircraft is written to the cache first).
pub fn resolve_aircraft(aircraft: &str, explicit_root: Option<&Path>) -> Result<(PathBuf, Option<PathBuf>), Error> {
    let looks_like_path = aircraft.ends_with(".xml") || aircraft.contains('/') || aircraft.contains('\\');
    match source_of(aircraft) {
        AircraftSource::File(p) => return Ok((p, jsbsim_root(explicit_root))),
        AircraftSource::Embedded(a) => return Ok((super::embedded::materialise(a)?, jsbsim_root(explicit_root))),
        AircraftSource::Jsbsim => {}
    }
    if looks_like_path {
        let names: Vec<&str> = super::embedded::AIRCRAFT.iter().map(|a| a.name).collect();
        return Err(Error::AircraftNotFound(format!("no file at '{aircraft}' (the embedded aircraft are {})", names.join(", "))));
    }
    let Some(root) = jsbsim_root(explicit_root) else {
        return Err(Error::AircraftNotFound(format!(
            "'{aircraft}': no JSBSim root (give --jsbsim-root, set JSBSIM_ROOT, or `pip install jsbsim==1.3.3`)"
        )));
    };
    let file = root.join("aircraft").join(aircraft).join(format!("{aircraft}.xml"));
    if file.is_file() {
        Ok((file, Some(root)))
    } else {
        Err(Error::AircraftNotFound(format!("'{aircraft}' is not at {}", file.display())))
    }
}

/// Names of all aircraft under a root (folders with NAME/NAME.xml), sorted.
pub fn list_aircraft(root: &Path) -> Vec<String> {
    let mut out = Vec::new();
    if let Ok(rd) = std::fs::read_dir(root.join("aircraft")) {
        for e in rd.flatten() {
            let name = e.file_name().to_string_lossy().to_string();
            if e.path().join(format!("{name}.xml")).is_file() {
                out.push(name);
            }
        }
    }
    out.sort();
    out
}
