//! `ftma trim`: trim and print alpha, theta, throttle and elevator commands, thrust, weight.

use crate::cli::{TrimArgs, TrimChoice};
use crate::error::Error;

/// Runs `ftma trim`; returns the text to print.
pub fn run(args: &TrimArgs) -> Result<String, Error> {
    if args.trim == TrimChoice::None {
        return Err(Error::Usage("ftma trim needs --trim full or --trim longitudinal".into()));
    }
    let (_batch, result) = super::aircraft_start::start(&args.ic, args.trim)?;
    let r = result.expect("a trim was requested");
    if args.json {
        let mut v = serde_json::to_value(&r).map_err(|e| Error::Serialize { what: "the trim result".into(), message: e.to_string() })?;
        v["aircraft"] = serde_json::Value::String(args.ic.aircraft.clone());
        v["altitude_ft"] = serde_json::json!(args.ic.altitude_ft);
        return Ok(v.to_string());
    }
    let list = |v: &[f32]| v.iter().map(|x| format!("{x:.6}")).collect::<Vec<_>>().join(" ");
    Ok(format!(
        "aircraft        {}\ntrim            {} ({} iterations)\nalpha_deg       {:.5}\ntheta_deg       {:.5}\nbeta_deg        {:.5}\nphi_deg         {:.5}\nthrottle_cmd    {}\nthrottle_pos    {}\nelevator_cmd    {:.6}\npitch_trim_cmd  {:.6}\naileron_cmd     {:.6}\nrudder_cmd      {:.6}\nelevator_pos_rad {:.6}\nthrust_lbs      {}\nweight_lbs      {:.2}\nmach            {:.5}",
        args.ic.aircraft,
        r.mode,
        r.iterations,
        r.alpha_deg,
        r.theta_deg,
        r.beta_deg,
        r.phi_deg,
        list(&r.throttle_cmd),
        list(&r.throttle_pos),
        r.elevator_cmd,
        r.pitch_trim_cmd,
        r.aileron_cmd,
        r.rudder_cmd,
        r.elevator_pos_rad,
        list(&r.thrust_lbs),
        r.weight_lbs,
        r.mach
    ))
}
