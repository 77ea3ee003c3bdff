//! ftma against JSBSim for the F-16 and five more bundled aircraft: trim, 30 s flights with
//! an elevator doublet and a throttle step, and one frame from a copied mid-flight state.
//! Compared with committed golden vectors (scripts/make_golden.py) and, when Python jsbsim
//! is installed, with JSBSim live. Tolerances (the flight-dynamics issue): trim α 0.05°,
//! throttle and pitch trim 0.005; flights h 5 ft, Mach 0.002, α and θ 0.1°; one frame
//! 1e-3 relative on the translational (floor 1 ft/s²) and rotational (floor 0.01 rad/s²)
//! acceleration vectors.

use crate::common::*;
use ftma::cli::{AircraftIc, FlyArgs, TrimArgs, TrimChoice};
use ftma::fdm::state_copy;
use std::collections::HashMap;
use std::path::PathBuf;

fn ic(aircraft: &str) -> AircraftIc {
    ic_at(aircraft, 8000.0, 0.6)
}

fn ic_at(aircraft: &str, altitude_ft: f32, mach: f32) -> AircraftIc {
    let path = repo().join(aircraft);
    let aircraft = if aircraft.ends_with(".xml") { path.to_str().unwrap().to_string() } else { aircraft.to_string() };
    aircraft_ic(&aircraft, altitude_ft, mach)
}

fn ftma_trim(aircraft: &str, alt: f32, mach: f32) -> serde_json::Value {
    ftma_trim_at(ic_at(aircraft, alt, mach))
}

fn ftma_trim_at(ic: AircraftIc) -> serde_json::Value {
    let aircraft = ic.aircraft.clone();
    let args = TrimArgs { ic, trim: TrimChoice::Full, json: true };
    serde_json::from_str(&ftma::commands::trim::run(&args).unwrap_or_else(|e| panic!("{aircraft}: {e}"))).unwrap()
}

/// A JSBSim aircraft at its survey condition (docs/aircraft-support.md), golden vectors from
/// scripts/make_golden.py's AT_IC.
struct AtIc {
    /// The golden directory and the aircraft.
    dir: &'static str,
    aircraft: &'static str,
    altitude_ft: f32,
    speed: ftma::Speed,
    gamma_deg: f32,
    /// Flown with `gear/gear-cmd-norm=0` (else the gear as loaded).
    gear_up: bool,
    /// The throttle has no effect in the trim (the same thrust at any setting, checked): JSBSim's
    /// solver leaves it at its maximum, 1.0, ftma where it starts, 0.5, so the throttle
    /// itself is not compared (the survey counts such an aircraft as not matching).
    inert_throttle: bool,
}

/// Each trims only where ftma marches its propellers to their steady state as JSBSim does:
/// the L410's windmilling propellers (its engines do not run after set-running) alternate
/// from one march to the next, and JSBSim's trim marches once per engine after each throttle
/// setting; the C130's turbines spool up in set-running's march with their propellers; the
/// B17's manifold pressure starts from JSBSim's load-time ambient, which sets where its
/// governors' cycle ends. The pc7 trims only where ftma's trim leaves out a throttle with no
/// effect at its start, as JSBSim's does: its PT6A drives a propeller through the turbine's
/// thrust value, about 5 lbf in a trim frame.
const AT_IC: &[AtIc] = &[
    AtIc {
        dir: "L410-glide",
        aircraft: "L410",
        altitude_ft: 10000.0,
        speed: ftma::Speed::Mach(0.25),
        gamma_deg: -6.6523,
        gear_up: true,
        inert_throttle: false,
    },
    AtIc {
        dir: "C130-descent",
        aircraft: "C130",
        altitude_ft: 10000.0,
        speed: ftma::Speed::Mach(0.35),
        gamma_deg: -5.798,
        gear_up: true,
        inert_throttle: false,
    },
    AtIc {
        dir: "B17-3500",
        aircraft: "B17",
        altitude_ft: 3500.0,
        speed: ftma::Speed::VcKts(120.0),
        gamma_deg: 0.0,
        gear_up: true,
        inert_throttle: false,
    },
    AtIc {
        dir: "pc7-descent",
        aircraft: "pc7",
        altitude_ft: 10000.0,
        speed: ftma::Speed::VcKts(120.0),
        gamma_deg: -7.8302,
        gear_up: false,
        inert_throttle: true,
    },
];

impl AtIc {
    fn ic(&self) -> AircraftIc {
        let mut ic = aircraft_ic(self.aircraft, self.altitude_ft, 0.0);
        match self.speed {
            ftma::Speed::Mach(m) => ic.mach = Some(m),
            ftma::Speed::VcKts(v) => (ic.mach, ic.vc_kts) = (None, Some(v)),
            ftma::Speed::VtFps(v) => (ic.mach, ic.vt_fps) = (None, Some(v)),
        }
        ic.gamma_deg = self.gamma_deg;
        if self.gear_up {
            ic.init_prop = vec!["gear/gear-cmd-norm=0".into()];
        }
        ic
    }
}

#[test]
fn propeller_trims_at_their_own_conditions_match_jsbsim_golden() {
    if jsbsim_root_or_skip("propeller_trims_at_their_own_conditions_match_jsbsim_golden").is_none() {
        return;
    }
    let mut bad = vec![];
    for c in AT_IC {
        let dir = c.dir;
        let jsb: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(golden(dir, "trim.json")).unwrap()).unwrap();
        let ours = ftma_trim_at(c.ic());
        bad.extend(check_trim(dir, &ours, &jsb).into_iter().filter(|m| !(c.inert_throttle && m.contains("throttle differs"))));
        // The thrust at the trim, per engine: the L410's 0 lbf, the C130's ≈ 20 lbf, the B17's
        // ≈ 912 lbf (a governor cycle's end, not the propeller's own steady state), the pc7's ≈ 5.
        let (t, tj) = (ours["thrust_lbs"][0].as_f64().unwrap(), jsb["thrust_lbs"][0].as_f64().unwrap());
        eprintln!("{dir}: thrust {t:.3} lbf, JSBSim {tj:.3} lbf");
        if (t - tj).abs() > 0.01 * tj.abs().max(10.0) {
            bad.push(format!("{dir}: thrust {t} lbf, JSBSim {tj} lbf"));
        }
    }
    assert!(bad.is_empty(), "{bad:#?}");
}

#[test]
fn propeller_flights_at_their_own_conditions_match_jsbsim_golden() {
    if jsbsim_root_or_skip("propeller_flights_at_their_own_conditions_match_jsbsim_golden").is_none() {
        return;
    }
    let mut bad = vec![];
    for c in AT_IC {
        let jsb = read_csv(&golden(c.dir, "fly.csv"));
        let ours = ftma_flight_at(c.ic(), golden(c.dir, "controls.csv"), jsb.0[1..].to_vec(), 12);
        bad.extend(check_flight(c.dir, &ours, &jsb));
    }
    assert!(bad.is_empty(), "{bad:#?}");
}

fn check_trim(aircraft: &str, ours: &serde_json::Value, jsb: &serde_json::Value) -> Vec<String> {
    let f = |v: &serde_json::Value, k: &str| v[k].as_f64().unwrap_or(f64::NAN);
    let mut bad = vec![];
    let da = (f(ours, "alpha_deg") - f(jsb, "alpha_deg")).abs();
    let dp = (f(ours, "pitch_trim_cmd") - f(jsb, "pitch_trim_cmd")).abs();
    let dt = ours["throttle_cmd"]
        .as_array()
        .unwrap()
        .iter()
        .zip(jsb["throttle_cmd"].as_array().unwrap())
        .map(|(a, b)| (a.as_f64().unwrap() - b.as_f64().unwrap()).abs())
        .fold(0.0, f64::max);
    eprintln!("{aircraft}: trim |Δα| {da:.2e} deg, |Δthrottle| {dt:.2e}, |Δpitch trim| {dp:.2e}");
    if da > 0.05 {
        bad.push(format!("{aircraft}: alpha differs by {da} deg"));
    }
    if dt > 0.005 {
        bad.push(format!("{aircraft}: throttle differs by {dt}"));
    }
    if dp > 0.005 {
        bad.push(format!("{aircraft}: pitch trim differs by {dp}"));
    }
    bad
}

#[test]
fn trims_match_jsbsim_golden() {
    if jsbsim_root_or_skip("trims_match_jsbsim_golden").is_none() {
        return;
    }
    let mut bad = vec![];
    for (dir, ac, alt, mach) in CASES {
        let jsb: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(golden(dir, "trim.json")).unwrap()).unwrap();
        bad.extend(check_trim(dir, &ftma_trim(ac, *alt, *mach), &jsb));
    }
    assert!(bad.is_empty(), "{bad:#?}");
}

fn ftma_flight(aircraft: &str, alt: f32, mach: f32, controls: PathBuf, record: Vec<String>, every: usize) -> (Vec<String>, Vec<Vec<f64>>) {
    ftma_flight_at(ic_at(aircraft, alt, mach), controls, record, every)
}

fn ftma_flight_at(ic: AircraftIc, controls: PathBuf, record: Vec<String>, every: usize) -> (Vec<String>, Vec<Vec<f64>>) {
    let aircraft = ic.aircraft.clone();
    let args = FlyArgs {
        ic,
        trim: TrimChoice::Full,
        duration: 30.0,
        controls: Some(controls),
        record,
        every,
        out: PathBuf::new(),
        overwrite: false,
    };
    let f = ftma::commands::fly::simulate(&args, &ftma::backend::Backend::Cpu).unwrap_or_else(|e| panic!("{aircraft}: {e}"));
    assert!(!f.diverged, "{aircraft} diverged");
    let rows = f.rows.iter().map(|(t, v)| std::iter::once(*t).chain(v.iter().map(|x| *x as f64)).collect()).collect();
    (std::iter::once("t".to_string()).chain(f.names).collect(), rows)
}

fn check_flight(aircraft: &str, ours: &(Vec<String>, Vec<Vec<f64>>), jsb: &(Vec<String>, Vec<Vec<f64>>)) -> Vec<String> {
    assert_eq!(ours.1.len(), jsb.1.len(), "{aircraft}: row counts differ");
    let mut bad = vec![];
    let mut report = vec![];
    for (name, tol) in FLY_TOL {
        let ci = jsb.0.iter().position(|h| h == name).unwrap();
        let oi = ours.0.iter().position(|h| h == name).unwrap();
        let m = ours.1.iter().zip(&jsb.1).map(|(a, b)| (a[oi] - b[ci]).abs()).fold(0.0, f64::max);
        report.push(format!("{name} {m:.3e}"));
        if m > *tol {
            bad.push(format!("{aircraft}: {name} differs by up to {m} (tolerance {tol})"));
        }
    }
    let psi = jsb.0.iter().position(|h| h == "attitude/psi-deg").unwrap();
    let m = ours.1.iter().zip(&jsb.1).map(|(a, b)| angle_diff_deg(a[psi], b[psi])).fold(0.0, f64::max);
    report.push(format!("psi {m:.3e}"));
    eprintln!("{aircraft}: 30 s max |Δ|: {}", report.join(", "));
    bad
}

#[test]
fn flights_match_jsbsim_golden() {
    if jsbsim_root_or_skip("flights_match_jsbsim_golden").is_none() {
        return;
    }
    let mut bad = vec![];
    for (dir, ac, alt, mach) in CASES {
        let jsb = read_csv(&golden(dir, "fly.csv"));
        let ours = ftma_flight(ac, *alt, *mach, golden(dir, "controls.csv"), jsb.0[1..].to_vec(), 12);
        bad.extend(check_flight(dir, &ours, &jsb));
    }
    assert!(bad.is_empty(), "{bad:#?}");
}

fn one_frame(dir: &str, aircraft: &str, alt: f32, mach: f32, frames_json: &str) -> (f64, f64) {
    let v: serde_json::Value = serde_json::from_str(frames_json).unwrap();
    let frames: Vec<(usize, state_copy::Frame)> = v["frames"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| {
            let props: HashMap<String, f64> = f["props"]
                .as_object()
                .unwrap()
                .iter()
                .filter_map(|(k, v)| v.as_f64().map(|x| (ftma::fdm::props::canonical(k), x)))
                .collect();
            (f["frame"].as_u64().unwrap() as usize, props)
        })
        .collect();
    assert_eq!(frames.len(), 4);
    // Start as the flight did (IC, run_ic, trim), so state JSBSim does not expose (PID
    // integrals) matches too, then copy every exposed property of the mid-flight frame.
    let (mut batch, _) = ftma::commands::aircraft_start::start(&ic_at(aircraft, alt, mach), TrimChoice::Full).unwrap();
    let model = batch.model.clone();
    state_copy::copy_state(&mut batch, 0, &frames[2].1, &frames[1].1, &frames[0].1).unwrap();
    // Controls in force for the next frame.
    let mut sched = ftma::fdm::inputs::Schedule::parse(&model, &golden(dir, "controls.csv")).unwrap();
    sched.apply(&mut batch, frames[2].0 as f64 / 120.0);
    batch.run(1, ftma::fdm::cpu::Mode::RUN);
    let next = &frames[3].1;
    let g = |n: &str| next[n];
    let o = |n: &str| batch.get(model.slot(n).unwrap(), 0) as f64;
    let lin = ["accelerations/udot-ft_sec2", "accelerations/vdot-ft_sec2", "accelerations/wdot-ft_sec2"];
    let rot = ["accelerations/pdot-rad_sec2", "accelerations/qdot-rad_sec2", "accelerations/rdot-rad_sec2"];
    let e_lin = state_copy::relative_error(lin.map(o), lin.map(g), 1.0);
    let e_rot = state_copy::relative_error(rot.map(o), rot.map(g), 0.01);
    eprintln!(
        "{dir}: one frame at t={:.4}: translational rel. error {e_lin:.2e} (|a| {:.3} ft/s²), rotational {e_rot:.2e} (|ω̇| {:.4} rad/s²)",
        frames[3].0 as f64 / 120.0,
        lin.map(g).iter().map(|v| v * v).sum::<f64>().sqrt(),
        rot.map(g).iter().map(|v| v * v).sum::<f64>().sqrt()
    );
    (e_lin, e_rot)
}

#[test]
fn one_frame_from_copied_state_matches_jsbsim_golden() {
    if jsbsim_root_or_skip("one_frame_from_copied_state_matches_jsbsim_golden").is_none() {
        return;
    }
    let mut bad = vec![];
    for (dir, ac, alt, mach) in CASES {
        let (l, r) = one_frame(dir, ac, *alt, *mach, &std::fs::read_to_string(golden(dir, "frames.json")).unwrap());
        if l > 1e-3 || r > 1e-3 {
            bad.push(format!("{dir}: relative errors {l:.2e} (translational), {r:.2e} (rotational)"));
        }
    }
    assert!(bad.is_empty(), "{bad:#?}");
}

fn oracle(py: &str, args: &[&str]) -> String {
    let script = repo().join("scripts").join("jsbsim_oracle.py");
    let out = std::process::Command::new(py).arg(script).args(args).output().unwrap();
    assert!(out.status.success(), "oracle {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

/// Live JSBSim: trims and flights of every aircraft, and the golden vectors still current.
#[test]
fn live_jsbsim_matches() {
    let Some(py) = python_or_skip("live_jsbsim_matches") else { return };
    if jsbsim_root_or_skip("live_jsbsim_matches").is_none() {
        return;
    }
    let tmpdir = std::env::temp_dir().join(format!("ftma-live-{}", std::process::id()));
    std::fs::create_dir_all(&tmpdir).unwrap();
    let mut bad = vec![];
    for (dir, ac_name, alt, mach) in CASES {
        let ac_path = ic_at(ac_name, *alt, *mach).aircraft;
        let ac = ac_path.as_str();
        let (alt_s, mach_s) = (alt.to_string(), mach.to_string());
        let icargs = ["--aircraft", ac, "--altitude-ft", &alt_s, "--mach", &mach_s];
        let trim: serde_json::Value = serde_json::from_str(&oracle(&py, &[&["trim"], &icargs[..], &["--json"]].concat())).unwrap();
        bad.extend(check_trim(dir, &ftma_trim(ac_name, *alt, *mach), &trim));
        let golden_trim: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(golden(dir, "trim.json")).unwrap()).unwrap();
        let da = (trim["alpha_deg"].as_f64().unwrap() - golden_trim["alpha_deg"].as_f64().unwrap()).abs();
        if da > 1e-9 {
            bad.push(format!("{dir}: golden trim is stale (alpha differs by {da}); rerun scripts/make_golden.py"));
        }
        let out = tmpdir.join(format!("{dir}.csv"));
        let gold = read_csv(&golden(dir, "fly.csv"));
        let record = gold.0[1..].join(",");
        let ctl = golden(dir, "controls.csv");
        oracle(
            &py,
            &[
                &["fly"],
                &icargs[..],
                &["--duration", "30", "--controls", ctl.to_str().unwrap(), "--record", &record, "--out", out.to_str().unwrap()],
            ]
            .concat(),
        );
        let live = read_csv(&out);
        let ours = ftma_flight(ac_name, *alt, *mach, ctl, gold.0[1..].to_vec(), 1);
        bad.extend(check_flight(dir, &ours, &live));
    }
    assert!(bad.is_empty(), "{bad:#?}");
}

#[test]
#[ignore]
fn debug_one_frame_f16() {
    let ac = std::env::var("AC").unwrap_or("f16".into());
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(golden(&ac, "frames.json")).unwrap()).unwrap();
    let frames: Vec<state_copy::Frame> = v["frames"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| {
            f["props"].as_object().unwrap().iter().filter_map(|(k, v)| v.as_f64().map(|x| (ftma::fdm::props::canonical(k), x))).collect()
        })
        .collect();
    let (mut batch, _) = ftma::commands::aircraft_start::start(&ic(&ac), TrimChoice::Full).unwrap(); // 8,000 ft / M 0.6 cases
    let model = batch.model.clone();
    state_copy::copy_state(&mut batch, 0, &frames[2], &frames[1], &frames[0]).unwrap();
    let mut sched = ftma::fdm::inputs::Schedule::parse(&model, &golden(&ac, "controls.csv")).unwrap();
    sched.apply(&mut batch, v["frames"][2]["frame"].as_f64().unwrap() / 120.0);
    batch.run(1, ftma::fdm::cpu::Mode::RUN);
    let mut diffs: Vec<(f64, String)> = vec![];
    for (s, info) in model.slots.iter().enumerate() {
        if !info.public {
            continue;
        }
        if let Some(j) = frames[3].get(&info.name) {
            let o = batch.get(s as u32, 0) as f64;
            let d = (o - j).abs() / j.abs().max(1e-3);
            diffs.push((d, format!("{:45} ftma {:14.7e} jsb {:14.7e}", info.name, o, j)));
        }
    }
    diffs.sort_by(|a, b| b.0.total_cmp(&a.0));
    let filt = std::env::var("FILT").unwrap_or_default();
    for (d, s) in diffs.iter().filter(|(_, s)| s.contains(&filt)).take(60) {
        eprintln!("{d:9.2e} {s}");
    }
}
