//! `<external_reactions>` end to end: JSBSim's ball under a rocket (an INERTIAL external force
//! with a `<function>` magnitude, pointed by the FCS along `velocities/eci-*-fps`) flown free
//! from ball/reset00.xml's state against the JSBSim golden (tests/golden/ball-rocket,
//! scripts/make_golden.py), and the new kernels (function magnitudes, INERTIAL and WIND
//! forces, LOCAL and WIND moments, the ECI velocity, a 4-D table) on the GPU against the CPU.

use crate::common::*;
use ftma::cli::{AircraftIc, FlyArgs, TrimChoice};
use std::path::PathBuf;

/// Golden tolerances, each above what ftma's f32 state gives. The force and its direction
/// match to rounding (the INERTIAL transform and the ECI velocity are exact); the speed and
/// height drift by f32 accumulation at orbital speed: a frame's velocity step (0.027 ft/s)
/// is 14 ulps of 23,870 ft/s, rounded the same way every frame (a 2 ft/s bias in 30 s), and
/// the height's 0.01 ft per frame is below half an ulp of 800,000 ft (0.031 ft), so ftma's
/// height stays put while JSBSim's moves (14 ft in 30 s).
const BALL_TOL: &[(&str, f64)] = &[
    ("position/h-sl-ft", 30.0),
    ("velocities/vt-fps", 4.0),
    ("aero/alpha-deg", 1e-3),
    ("attitude/theta-deg", 1e-3),
    ("velocities/eci-x-fps", 0.1),
    ("velocities/eci-y-fps", 4.0),
    ("velocities/eci-z-fps", 1e-4),
    ("velocities/eci-velocity-mag-fps", 4.0),
    ("external_reactions/rocket/x", 1e-5),
    ("external_reactions/rocket/y", 1e-5),
    ("external_reactions/rocket/z", 1e-5),
    ("forces/fbx-external-lbs", 0.01),
    ("forces/fby-external-lbs", 0.01),
    ("forces/fbz-external-lbs", 0.01),
    ("position/long-gc-deg", 5e-4),
];

/// ball/reset00.xml's state: 800,000 ft over 0°/0°, 23,869.976 ft/s true heading east.
fn ball_ic(aircraft: &str) -> AircraftIc {
    AircraftIc {
        vt_fps: Some(23_869.976),
        mach: None,
        heading_deg: 90.0,
        init_prop: vec!["propulsion/rocket_thrust=2000".into()],
        ..aircraft_ic(aircraft, 800_000.0, 0.6)
    }
}

#[test]
fn ball_under_an_inertial_rocket_matches_jsbsim_golden() {
    if jsbsim_root_or_skip("ball_under_an_inertial_rocket_matches_jsbsim_golden").is_none() {
        return;
    }
    let jsb = read_csv(&golden("ball-rocket", "fly.csv"));
    let args = FlyArgs {
        ic: ball_ic("ball"),
        trim: TrimChoice::None,
        duration: 30.0,
        controls: None,
        record: jsb.0[1..].to_vec(),
        every: 120,
        out: PathBuf::new(),
        overwrite: false,
    };
    let f = ftma::commands::fly::simulate(&args, &ftma::backend::Backend::Cpu).unwrap();
    assert!(!f.diverged);
    assert_eq!(f.rows.len(), jsb.1.len(), "row counts differ");
    let mut bad = vec![];
    let mut report = vec![];
    for (name, tol) in BALL_TOL {
        let ci = jsb.0.iter().position(|h| h == name).unwrap();
        let oi = f.names.iter().position(|h| h == name).unwrap();
        let m = f.rows.iter().zip(&jsb.1).map(|((_, a), b)| (a[oi] as f64 - b[ci]).abs()).fold(0.0, f64::max);
        report.push(format!("{name} {m:.3e}"));
        if m > *tol {
            bad.push(format!("{name} differs by up to {m} (tolerance {tol})"));
        }
    }
    eprintln!("ball-rocket 30 s max |Δ|: {}", report.join(", "));
    assert!(bad.is_empty(), "{bad:#?}");
}

/// The toy with external reactions of every new kind and a 4-D table read by one of them.
fn toy_with_external(dir: &std::path::Path) -> PathBuf {
    const EXTERNAL: &str = r#" <external_reactions>
  <property value="150">test/moment-lbsft</property>
  <force name="push" frame="INERTIAL">
   <function> <product> <property>aero/qbar-psf</property> <value>2.0</value> </product> </function>
   <location unit="IN"> <x>110</x> <y>5</y> <z>-3</z> </location>
   <direction> <x>0.3</x> <y>1</y> <z>0.2</z> </direction>
  </force>
  <force name="drag-chute" frame="WIND">
   <function> <product> <property>aero/t4</property> <value>50.0</value> </product> </function>
   <location unit="IN"> <x>200</x> <y>0</y> <z>10</z> </location>
   <direction> <x>-1</x> <y>0</y> <z>0</z> </direction>
  </force>
  <moment name="twist" frame="WIND">
   <function> <product> <property>velocities/eci-velocity-mag-fps</property> <value>0.05</value> </product> </function>
   <direction> <x>1</x> <y>0.5</y> <z>-1</z> </direction>
  </moment>
  <moment name="plain" frame="LOCAL">
   <direction> <x>0</x> <y>1</y> <z>1</z> </direction>
  </moment>
 </external_reactions>
"#;
    const TABLE4: &str = r#" <aerodynamics>
  <function name="aero/t4">
   <table>
    <independentVar lookup="row">aero/alpha-deg</independentVar>
    <independentVar lookup="column">aero/beta-deg</independentVar>
    <independentVar lookup="table">velocities/mach</independentVar>
    <independentVar lookup="axis4">fcs/elevator-cmd-norm</independentVar>
    <tableData breakPoint="-0.5">
     <tableData breakPoint="0.5">  -1 1
      -5 0.1 0.2
      10 0.4 0.8 </tableData>
     <tableData breakPoint="0.7">  -1 1
      -5 1.1 1.2
      10 1.4 1.9 </tableData>
    </tableData>
    <tableData breakPoint="0.5">
     <tableData breakPoint="0.5">  -1 1
      -5 2.1 2.2
      10 2.4 2.8 </tableData>
     <tableData breakPoint="0.7">  -1 1
      -5 3.1 3.3
      10 3.6 3.9 </tableData>
    </tableData>
   </table>
  </function>
"#;
    copy_toy(dir, |t| t.replacen(" <aerodynamics>\n", &format!("{EXTERNAL}{TABLE4}"), 1))
}

#[cfg(feature = "gpu")]
#[test]
fn external_reactions_and_4d_tables_on_the_gpu_match_the_cpu() {
    use ftma::backend::gpu::{GpuBatch, TaskSpec};
    use ftma::fdm::cpu::{Batch, Mode};
    use ftma::fdm::props::b;
    use ftma::rng::{Pcg32, Span};
    use rand::Rng;
    let Some(ctx) = crate::gpu_support::context_or_skip("external_reactions_and_4d_tables_on_the_gpu_match_the_cpu") else { return };
    let dir = std::env::temp_dir().join(format!("ftma-ext-gpu-{}", std::process::id()));
    let file = toy_with_external(&dir);
    let ic = AircraftIc {
        init_prop: vec!["external_reactions/plain/magnitude-lbsft=300".into(), "external_reactions/drag-chute/location-x-in=150".into()],
        ..aircraft_ic(file.to_str().unwrap(), 8000.0, 0.6)
    };
    let (one, _) = ftma::commands::aircraft_start::start(&ic, TrimChoice::None).unwrap();
    let model = one.model.clone();
    let t4 = model.slot("aero/t4").unwrap();
    let state = one.lane_state(0);
    let n = 16;
    let mut cpu = Batch::new(model.clone(), n);
    let mut rng = Pcg32::new(5, 3);
    for i in 0..n {
        cpu.set_lane_state(i, &state);
        for (s, k) in [(b::PI, 0.05), (b::RI, 0.05), (b::ELEVATOR_CMD, 0.9), (b::LON0, 1.0), (b::LAT0, 0.5), (b::SIM_TIME, 500.0)] {
            let v = cpu.get(s, i) + rng.sample(Span(-k, k));
            cpu.set(s, i, v);
        }
        let f = 1.0 + rng.sample(Span(-0.2, 0.2));
        for s in [b::VN, b::VE, b::VD] {
            let v = cpu.get(s, i) * f + rng.sample(Span(-30.0, 30.0));
            cpu.set(s, i, v);
        }
    }
    let mut gpu = GpuBatch::new(ctx, model.clone(), n, TaskSpec::none()).unwrap();
    gpu.upload(&cpu);
    let frames = 24;
    gpu.run(frames, Mode::RUN).unwrap();
    cpu.run(frames, Mode::RUN);
    let x = gpu.read_state().unwrap();
    let checks: &[(&str, u32, f32)] = &[
        ("eci-x", b::ECI_VX, 1.0),
        ("eci-y", b::ECI_VY, 1.0),
        ("eci-z", b::ECI_VZ, 1.0),
        ("eci-mag", b::ECI_VMAG, 1.0),
        ("aero/t4", t4, 0.1),
        ("fbx-ext", b::FBX_EXT, 1.0),
        ("fby-ext", b::FBY_EXT, 1.0),
        ("fbz-ext", b::FBZ_EXT, 1.0),
        ("l-ext", b::L_EXT, 1.0),
        ("m-ext", b::M_EXT, 1.0),
        ("n-ext", b::N_EXT, 1.0),
        // gpu_parity's floor for a light aircraft's rotational accelerations (f32 rounding of
        // the aerodynamic moment, flown 24 frames).
        ("pidot", b::PIDOT, 0.05),
        ("qidot", b::QIDOT, 0.05),
        ("ridot", b::RIDOT, 0.05),
    ];
    let mut worst = vec![0.0f32; checks.len()];
    for i in 0..n {
        let g = gpu.lane_of(&x, i);
        let c = cpu.lane_state(i);
        assert!(c[b::M_EXT as usize].abs() > 1.0 && c[b::FBZ_EXT as usize].abs() > 1.0, "lane {i}: the external reactions act");
        for (k, (_, s, floor)) in checks.iter().enumerate() {
            let (a, bb) = (g[*s as usize], c[*s as usize]);
            worst[k] = worst[k].max((a - bb).abs() / bb.abs().max(*floor));
        }
    }
    let report: Vec<String> = checks.iter().zip(&worst).map(|((n, _, _), w)| format!("{n} {w:.1e}")).collect();
    eprintln!("external reactions, {frames} frames of {n} lanes, GPU vs CPU relative: {}", report.join(", "));
    let _ = std::fs::remove_dir_all(&dir);
    // The external reactions and the values they read within 1e-4 (measured: 8e-5 at most,
    // fbx of the INERTIAL force), the rotational accelerations within gpu_parity's 1e-3.
    let tol = |name: &str| if name.ends_with("dot") { 1e-3 } else { 1e-4 };
    assert!(checks.iter().zip(&worst).all(|((n, _, _), w)| *w < tol(n)), "{report:?}");
}

/// A force's location is JSBSim's `external_reactions/NAME/location-x-in`, `-y-in`, `-z-in`:
/// set before the start (here the toy's drag chute moved from 200/0/10 in to 150/30/-20 in,
/// the push from 110/5/-3 in to 110/40/-3 in), the external moments follow it in ftma as in
/// JSBSim 1.3.3 (`scripts/jsbsim_oracle.py fly`), flown untrimmed for 1 s from 8,000 ft /
/// Mach 0.6. Tolerance: 1e-4 of each column's largest magnitude (at least 1e-3), f32
/// against f64 over 120 frames.
#[test]
fn a_force_location_property_moves_its_moment_as_in_jsbsim() {
    let Some(py) = python_or_skip("a_force_location_property_moves_its_moment_as_in_jsbsim") else { return };
    if jsbsim_root_or_skip("a_force_location_property_moves_its_moment_as_in_jsbsim").is_none() {
        return;
    }
    let dir = std::env::temp_dir().join(format!("ftma-ext-loc-{}", std::process::id()));
    let file = toy_with_external(&dir);
    let record = "moments/l-external-lbsft,moments/m-external-lbsft,moments/n-external-lbsft,forces/fbx-external-lbs,external_reactions/drag-chute/location-y-in";
    let props = [
        "external_reactions/plain/magnitude-lbsft=300",
        "external_reactions/drag-chute/location-x-in=150",
        "external_reactions/drag-chute/location-y-in=30",
        "external_reactions/drag-chute/location-z-in=-20",
        "external_reactions/push/location-y-in=40",
    ];
    let file = file.to_str().unwrap();
    let mut args = vec!["--aircraft", file, "--altitude-ft", "8000", "--mach", "0.6", "--trim", "none"];
    for p in props {
        args.extend(["--init-prop", p]);
    }
    args.extend(["--duration", "1", "--record", record, "--every", "12"]);
    let ((hf, f), (hj, j)) = fly_both(&py, &args, &dir);
    assert_eq!(hf, hj);
    assert_eq!(f.len(), j.len(), "row counts");
    assert!(f.iter().all(|r| r[5] == 30.0), "location-y-in reads back 30");
    let mut bad = vec![];
    let mut report = vec![];
    for (k, name) in hf.iter().enumerate().skip(1) {
        let scale = j.iter().map(|r| r[k].abs()).fold(0.0, f64::max);
        let tol = (1e-4 * scale).max(1e-3);
        let m = f.iter().zip(&j).map(|(a, b)| (a[k] - b[k]).abs()).fold(0.0, f64::max);
        report.push(format!("{name} {m:.2e} (of {scale:.1})"));
        if m > tol {
            bad.push(format!("{name} differs by {m} (tolerance {tol})"));
        }
    }
    eprintln!("external location, 1 s max |Δ|: {}", report.join(", "));
    std::fs::remove_dir_all(&dir).ok();
    assert!(bad.is_empty(), "{bad:#?}");
}
