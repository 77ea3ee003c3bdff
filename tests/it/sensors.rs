//! Flight-control sensors on the toy aircraft with sensors (tests/data/toy/toy_sensors.xml):
//! against JSBSim's golden (accelerometers away from the CG and turned, a lagged gyro, the
//! magnetometer's WMM field, a lagged, scaled, biased and quantised sensor, an unnamed
//! component; no noise: JSBSim's draws cannot be matched sample by sample), and the GPU
//! against the CPU, noisy sensors included (both executors draw the same counter-based
//! numbers).

use crate::common;
use ftma::cli::{AircraftIc, FlyArgs, TrimChoice};
use std::path::PathBuf;

fn fly(record: &[&str], backend: &ftma::backend::Backend) -> (Vec<String>, Vec<(f64, Vec<f32>)>) {
    let toy = common::repo().join("tests/data/toy/toy_sensors.xml");
    let args = FlyArgs {
        ic: AircraftIc { aircraft: toy.to_str().unwrap().into(), ..common::aircraft_ic("toy", 8000.0, 0.5) },
        trim: TrimChoice::Full,
        duration: 5.0,
        controls: Some(common::golden("toy-sensors", "controls.csv")),
        record: record.iter().map(|s| s.to_string()).collect(),
        every: 12,
        out: PathBuf::new(),
        overwrite: false,
    };
    let f = ftma::commands::fly::simulate(&args, backend).unwrap_or_else(|e| panic!("{e}"));
    (f.names, f.rows)
}

/// Tolerances per recorded sensor (its units). The magnetometer's field is today's (JSBSim
/// takes the date from the clock), so its golden drifts with the secular variation, some
/// tens of nT a year: 50 nT.
const TOL: [(&str, f64); 6] = [
    ("test/accel-z", 0.005),
    ("test/accel-x", 0.005),
    ("test/gyro-y", 1e-5),
    ("test/mag-x", 50.0),
    // One quantisation step (40/1024) where the input crosses a step edge.
    ("test/alpha-sensor", 0.04),
    ("test/unnamed-sum", 0.005),
];

#[test]
fn sensors_match_jsbsim_golden() {
    let jsb = common::read_csv(&common::golden("toy-sensors", "fly.csv"));
    let names: Vec<&str> = TOL.iter().map(|t| t.0).collect();
    let (got, rows) = fly(&names, &ftma::backend::Backend::Cpu);
    assert_eq!(rows.len(), jsb.1.len());
    let mut bad = vec![];
    for (name, tol) in TOL {
        let (k, c) = (got.iter().position(|h| h == name).unwrap(), jsb.0.iter().position(|h| h == name).unwrap());
        let d = rows.iter().zip(&jsb.1).map(|(a, b)| (a.1[k] as f64 - b[c]).abs()).fold(0.0, f64::max);
        eprintln!("{name}: max |Δ| against JSBSim {d:.3e} (tolerance {tol})");
        if d > tol {
            bad.push(format!("{name}: {d}"));
        }
    }
    assert!(bad.is_empty(), "{bad:?}");
}

#[cfg(feature = "gpu")]
#[test]
fn sensors_and_their_noise_match_between_cpu_and_gpu() {
    let Some(ctx) = crate::gpu_support::context_or_skip("sensors_and_their_noise_match_between_cpu_and_gpu") else { return };
    let names =
        ["test/accel-z", "test/gyro-y", "test/mag-x", "test/alpha-sensor", "test/q-delayed", "test/noisy-gauss", "test/noisy-uniform"];
    let (_, cpu) = fly(&names, &ftma::backend::Backend::Cpu);
    let (_, gpu) = fly(&names, &ftma::backend::Backend::Gpu(ctx));
    assert_eq!(cpu.len(), gpu.len());
    // f32 on both; the noise draws are the same numbers, so the noisy sensors differ by as
    // little as their inputs do.
    let tol = [1e-3, 1e-5, 0.05, 0.04, 1e-5, 1e-3, 1e-2];
    let mut moved = [false; 7];
    for ((t, c), (_, g)) in cpu.iter().zip(&gpu) {
        for k in 0..names.len() {
            assert!((c[k] - g[k]).abs() as f64 <= tol[k], "t = {t}: {} CPU {} GPU {}", names[k], c[k], g[k]);
            moved[k] |= c[k] != cpu[0].1[k];
        }
    }
    // The noise is on: the noisy sensors change from row to row.
    assert!(moved[5] && moved[6], "{moved:?}");
}

/// `<delay>` as JSBSim 1.3.3 reads it (against the live oracle, not a golden): no type is
/// seconds, as `type="time"` is (0.05 s and 0.1 s: 6 and 12 frames), `type="frames"` a frame
/// count, and an N-frame delay line returns what went in N - 1 frames before. Each delayed
/// output is checked against the undelayed q of its own program, N - 1 rows back (exactly,
/// 1e-9 rad/s), and against JSBSim's (1e-5 rad/s: the two programs' pitch rates differ by
/// ~1e-6 rad/s at the trim; a delay one frame off differs by ~1e-3 rad/s in the doublet).
#[test]
fn delays_in_seconds_and_frames_match_jsbsim() {
    let Some(py) = common::python_or_skip("delays_in_seconds_and_frames_match_jsbsim") else { return };
    if common::jsbsim_root_or_skip("delays_in_seconds_and_frames_match_jsbsim").is_none() {
        return;
    }
    let dir = std::env::temp_dir().join(format!("ftma-delays-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let toy = common::repo().join("tests/data/toy/toy_sensors.xml");
    let controls = common::golden("toy-sensors", "controls.csv");
    let delayed = [("test/q-delay-default", 6), ("test/q-delay-actuator", 12), ("test/q-delay-switch", 4)];
    let record = std::iter::once("velocities/q-rad_sec").chain(delayed.iter().map(|d| d.0)).collect::<Vec<_>>().join(",");
    let (toy, controls) = (toy.to_str().unwrap(), controls.to_str().unwrap());
    let args = ["--aircraft", toy, "--altitude-ft", "8000", "--mach", "0.5", "--duration", "3"];
    let args = [&args[..], &["--controls", controls, "--record", &record, "--every", "1"]].concat();
    let ((_, f), (_, j)) = common::fly_both(&py, &args, &dir);
    assert_eq!(f.len(), j.len(), "row counts");
    let mut bad = vec![];
    for (k, (name, frames)) in delayed.iter().enumerate() {
        let col = k + 2;
        for (label, rows) in [("ftma", &f), ("JSBSim", &j)] {
            // From the row after the first full delay: before it the line still holds the trim.
            for i in *frames..rows.len() {
                let want = rows[i + 1 - frames][1];
                if (rows[i][col] - want).abs() > 1e-9 {
                    bad.push(format!("{label} {name} row {i}: {} is not q {frames} - 1 rows back ({want})", rows[i][col]));
                    break;
                }
            }
        }
        let d = f.iter().zip(&j).map(|(a, b)| (a[col] - b[col]).abs()).fold(0.0, f64::max);
        eprintln!("{name} ({frames} frames): max |Δ| against JSBSim {d:.2e} rad/s");
        if d > 1e-5 {
            bad.push(format!("{name}: ftma and JSBSim differ by {d} rad/s (tolerance 1e-5)"));
        }
    }
    std::fs::remove_dir_all(&dir).ok();
    assert!(bad.is_empty(), "{bad:#?}");
}
