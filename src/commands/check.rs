//! `ftma aircraft check`: load an aircraft and report every problem at once.

use crate::error::Error;
use std::path::Path;

/// Loads and describes an aircraft (with `host` properties, see
/// [`crate::fdm::jsbsim::load_with_host`]); a load error lists every issue.
pub fn run(aircraft: &str, root: Option<&Path>, host: &[String]) -> Result<String, Error> {
    let m = crate::fdm::jsbsim::load_with_host(aircraft, root, host)?;
    let mut s = format!(
        "{}: OK ({} slots, {} FCS ops, {} propulsion ops, {} aero ops, {} tables, {} engines, {} tanks)\nfiles:\n",
        if m.name.is_empty() { aircraft } else { &m.name },
        m.n_slots(),
        m.fcs.len(),
        m.propulsion_fns.len(),
        m.aero_fns.len(),
        m.tables.len(),
        m.engines.len(),
        m.tanks.len()
    );
    for f in &m.files {
        s.push_str(&format!("  {}\n", f.display()));
    }
    for n in &m.notes {
        s.push_str(&format!("note: {n}\n"));
    }
    Ok(s.trim_end().to_string())
}

/// Lists the aircraft under the JSBSim root.
pub fn list(root: Option<&Path>) -> Result<String, Error> {
    let Some(r) = crate::fdm::jsbsim::root::jsbsim_root(root) else {
        return Err(Error::AircraftNotFound("no JSBSim root (give --jsbsim-root, set JSBSIM_ROOT, or pip install jsbsim==1.3.3)".into()));
    };
    if !r.is_dir() {
        return Err(Error::AircraftNotFound(format!("JSBSim root {} is not a directory", r.display())));
    }
    let names = crate::fdm::jsbsim::root::list_aircraft(&r);
    if names.is_empty() {
        return Err(Error::AircraftNotFound(format!(
            "no aircraft under JSBSim root {} (expected {}/aircraft/NAME/NAME.xml)",
            r.display(),
            r.display()
        )));
    }
    Ok(names.join("\n"))
}

/// Runs `ftma aircraft export NAME DIR`: writes an embedded aircraft as JSBSim files and says
/// where (one JSON line). Files already at DIR/NAME are kept unless `overwrite`.
pub fn export(name: &str, dir: &Path, overwrite: bool) -> Result<String, Error> {
    use crate::fdm::jsbsim::embedded;
    let Some(a) = embedded::AIRCRAFT.iter().find(|a| a.name == name) else {
        let names: Vec<&str> = embedded::AIRCRAFT.iter().map(|a| a.name).collect();
        return Err(Error::Usage(format!("'{name}' is not an embedded aircraft ({})", names.join(", "))));
    };
    let target = dir.join(a.name);
    if target.exists() && !overwrite {
        return Err(Error::Usage(format!(
            "{} already exists; choose another DIR or pass --overwrite to replace its files",
            target.display()
        )));
    }
    let main = embedded::export(a, dir)?;
    super::json_line(&serde_json::json!({
        "aircraft": a.name,
        "main": main.display().to_string(),
        "files": a.files.len(),
        "fnv1a64": a.content_hash(),
    }))
}

/// `ftma aircraft wgsl`: the module the GPU executor generates to fly `aircraft` (by
/// `--codegen`), or with `figures` its static figures as one JSON object.
pub fn wgsl(aircraft: &str, root: Option<&Path>, figures: bool) -> Result<String, Error> {
    let model = crate::fdm::jsbsim::load(aircraft, root)?;
    let (source, fig) = crate::backend::kernel_module(&model)?;
    if figures {
        return super::json_line(&fig);
    }
    Ok(source.trim_end().to_string())
}
