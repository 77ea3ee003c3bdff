//! The aircraft and start flags of `ftma trim` and `ftma fly` (`--aircraft`, `--altitude-ft`,
//! `--mach`/`--vc-kts`/`--vt-fps`, `--init-prop`, `--trim`), checked and turned into the library's
//! [`Start`], then flown to the start by [`crate::fdm::start::start`].

use crate::cli::{AircraftIc, TrimChoice};
use crate::error::Error;
use crate::fdm::cpu::Batch;
use crate::fdm::ic::{InitialCondition, Speed};
use crate::fdm::inputs::writable_slots;
use crate::fdm::ir::Model;
use crate::fdm::start::Start;
use crate::fdm::trim::{TrimMode, TrimResult};
use std::sync::Arc;

/// Loads the aircraft named by the flags.
pub fn load_model(a: &AircraftIc) -> Result<Arc<Model>, Error> {
    Ok(Arc::new(crate::fdm::jsbsim::load_with_host(&a.aircraft, a.jsbsim_root.as_deref(), &host_names(&a.init_prop))?))
}

/// The property names of `--init-prop NAME=VALUE` flags (host properties for the loader).
pub fn host_names(init_props: &[String]) -> Vec<String> {
    init_props.iter().filter_map(|s| s.split_once('=')).map(|(n, _)| n.trim().to_string()).collect()
}

/// The initial condition the flags describe.
pub fn initial_condition(a: &AircraftIc) -> Result<InitialCondition, Error> {
    let speed = match (a.mach, a.vc_kts, a.vt_fps) {
        (Some(m), None, None) => Speed::Mach(m),
        (None, Some(v), None) => Speed::VcKts(v),
        (None, None, Some(v)) => Speed::VtFps(v),
        (None, None, None) => Speed::Mach(0.6),
        _ => return Err(Error::Usage("give one of --mach, --vc-kts and --vt-fps".into())),
    };
    for (name, v) in
        [("--altitude-ft", a.altitude_ft), ("--lat-deg", a.lat_deg), ("--heading-deg", a.heading_deg), ("--gamma-deg", a.gamma_deg)]
    {
        if !v.is_finite() {
            return Err(Error::Usage(format!("{name} must be a finite number")));
        }
    }
    // Above the table the atmosphere is the last layer's extrapolation, as in JSBSim.
    let above_table =
        a.altitude_ft > crate::fdm::atmosphere::MAX_ALTITUDE_FT && a.altitude_ft <= crate::fdm::atmosphere::IC_MAX_ALTITUDE_FT;
    if !crate::fdm::atmosphere::supports(a.altitude_ft as f64) && !above_table {
        return Err(Error::Usage(format!(
            "--altitude-ft {} is outside the standard atmosphere's range [{}, {}] ft",
            a.altitude_ft,
            crate::fdm::atmosphere::MIN_ALTITUDE_FT,
            crate::fdm::atmosphere::IC_MAX_ALTITUDE_FT
        )));
    }
    if a.lat_deg.abs() > 89.0 {
        return Err(Error::Usage("--lat-deg must be within ±89° (the local-level equations are singular at the poles)".into()));
    }
    match speed {
        Speed::Mach(m) if !(m > 0.0 && m < 10.0) => return Err(Error::Usage(format!("--mach {m} is out of range (0, 10)"))),
        Speed::VcKts(v) if !(v > 0.0 && v < 3000.0) => return Err(Error::Usage(format!("--vc-kts {v} is out of range"))),
        Speed::VtFps(v) if !(v > 0.0 && v < 40_000.0) => return Err(Error::Usage(format!("--vt-fps {v} is out of range (0, 40000)"))),
        _ => {}
    }
    let mut ic = InitialCondition::new(a.altitude_ft, speed);
    ic.lat_deg = a.lat_deg;
    ic.lon_deg = a.lon_deg;
    ic.heading_deg = a.heading_deg;
    ic.gamma_deg = a.gamma_deg;
    Ok(ic)
}

/// Parses `NAME=VALUE` initial properties.
pub fn init_props(model: &Model, list: &[String]) -> Result<Vec<(Vec<u32>, f32)>, Error> {
    list.iter()
        .map(|s| {
            let (name, value) = s.split_once('=').ok_or_else(|| Error::Usage(format!("--init-prop '{s}' is not NAME=VALUE")))?;
            let v: f32 = value.trim().parse().map_err(|_| Error::Usage(format!("--init-prop '{s}': '{value}' is not a number")))?;
            if !v.is_finite() {
                return Err(Error::Usage(format!("--init-prop '{s}': value must be finite")));
            }
            Ok((writable_slots(model, name.trim())?, v))
        })
        .collect()
}

/// A one-instance batch at the trimmed (or initialised) start, and the trim result.
pub fn start(a: &AircraftIc, choice: TrimChoice) -> Result<(Batch, Option<TrimResult>), Error> {
    start_recording(a, choice, &[])
}

/// As [`start`], for a flight that records `record`: a model that does not read the orbital
/// elements computes them when one is recorded.
pub fn start_recording(a: &AircraftIc, choice: TrimChoice, record: &[String]) -> Result<(Batch, Option<TrimResult>), Error> {
    let mut model = load_model(a)?;
    if !model.orbital && record.iter().any(|n| n.trim_start_matches('/').starts_with("orbital/")) {
        Arc::make_mut(&mut model).orbital = true;
    }
    let ic = initial_condition(a)?;
    let init_props = init_props(&model, &a.init_prop)?;
    let trim = match choice {
        TrimChoice::None => None,
        TrimChoice::Full => Some(TrimMode::Full),
        TrimChoice::Longitudinal => Some(TrimMode::Longitudinal),
    };
    crate::fdm::start::start(model, &Start { ic, init_props, trim })
}
