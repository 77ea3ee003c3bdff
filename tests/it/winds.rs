//! A steady wind (`atmosphere/wind-{north,east}-fps`, the air's velocity as JSBSim's run
//! time reads it) against live JSBSim: the trim at the same airspeed and the 30 s flight of
//! the golden controls give the same ground track within the flight tolerances (horizontal
//! position 5 ft, altitude 5 ft, Mach 0.002, α and θ 0.1°). The oracle sets JSBSim's
//! initial condition up so that it flies the same airspeed (scripts/jsbsim_oracle.py
//! `set_steady_wind`); the trim is longitudinal, as a full trim also solves the heading.

use crate::common::*;
use std::path::Path;

const RECORD: &str = "position/lat-geod-deg,position/long-gc-deg,position/h-sl-ft,velocities/mach,aero/alpha-deg,attitude/theta-deg";
const FTMA: &str = env!("CARGO_BIN_EXE_ftma");
/// Feet per radian of latitude (the WGS-84 equatorial radius; the flights stay near 0°).
const FT_PER_RAD: f64 = 20_925_646.3;

fn fly(program: &[&str], wind: &str, out: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let controls = golden("f16", "controls.csv");
    let o = std::process::Command::new(program[0])
        .args(&program[1..])
        .args(["fly", "--aircraft", "f16", "--altitude-ft", "8000", "--mach", "0.6", "--trim", "longitudinal", "--init-prop", wind])
        .args(["--duration", "30", "--controls", controls.to_str().unwrap(), "--record", RECORD, "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{program:?} fly in {wind}: {}", String::from_utf8_lossy(&o.stderr));
    read_csv(out)
}

#[test]
fn a_steady_wind_gives_jsbsims_ground_track() {
    let Some(py) = python_or_skip("a_steady_wind_gives_jsbsims_ground_track") else { return };
    if jsbsim_root_or_skip("a_steady_wind_gives_jsbsims_ground_track").is_none() {
        return;
    }
    let dir = std::env::temp_dir().join(format!("ftma-wind-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let oracle = repo().join("scripts/jsbsim_oracle.py");
    let mut bad = vec![];
    // A 50 ft/s crosswind (from the west) and a 50 ft/s headwind (from the north).
    for wind in ["atmosphere/wind-east-fps=50", "atmosphere/wind-north-fps=-50"] {
        let tag = wind.replace(['/', '='], "_");
        let (hf, f) = fly(&[FTMA], wind, &dir.join(format!("ftma-{tag}.csv")));
        let (hj, j) = fly(&[&py, oracle.to_str().unwrap()], wind, &dir.join(format!("jsbsim-{tag}.csv")));
        assert_eq!(f.len(), j.len(), "{wind}: row counts");
        let col = |h: &[String], n: &str| h.iter().position(|x| x == n).unwrap_or_else(|| panic!("{n} not recorded"));
        let (lat, lon) = ("position/lat-geod-deg", "position/long-gc-deg");
        let track = f
            .iter()
            .zip(&j)
            .map(|(a, b)| {
                let dn = (a[col(&hf, lat)] - b[col(&hj, lat)]).to_radians() * FT_PER_RAD;
                let de = (a[col(&hf, lon)] - b[col(&hj, lon)]).to_radians() * FT_PER_RAD;
                dn.hypot(de)
            })
            .fold(0.0, f64::max);
        let drift = (f.last().unwrap()[col(&hf, lon)] - f[0][col(&hf, lon)]).to_radians() * FT_PER_RAD;
        let mut report = vec![format!("ground track {track:.3} ft (east travel {drift:.0} ft)")];
        if track > 5.0 {
            bad.push(format!("{wind}: ground tracks part by {track} ft"));
        }
        for (name, tol) in FLY_TOL {
            let m = f.iter().zip(&j).map(|(a, b)| (a[col(&hf, name)] - b[col(&hj, name)]).abs()).fold(0.0, f64::max);
            report.push(format!("{name} {m:.2e}"));
            if m > *tol {
                bad.push(format!("{wind}: {name} differs by {m} (tolerance {tol})"));
            }
        }
        eprintln!("{wind}: 30 s max |Δ|: {}", report.join(", "));
    }
    std::fs::remove_dir_all(&dir).ok();
    assert!(bad.is_empty(), "{bad:#?}");
}
