//! FGPropagate's orbital elements (`orbital/*`) against JSBSim: the ball in its
//! 800,000 ft orbit, 10° north, recorded over 10 s by `ftma fly` and the oracle. At the start
//! every element agrees to f32 rounding; over 10 s the f32 state drifts the radii by up to
//! 200 ft of 2.2e7 (the f32 altitude cannot resolve a frame's 0.01 ft climb).

use crate::common;

const FTMA: &str = env!("CARGO_BIN_EXE_ftma");

const ELEMENTS: [&str; 9] = [
    "orbital/specific-angular-momentum-ft2_sec",
    "orbital/inclination-deg",
    "orbital/right-ascension-deg",
    "orbital/eccentricity",
    "orbital/argument-of-perigee-deg",
    "orbital/true-anomaly-deg",
    "orbital/apoapsis-radius-ft",
    "orbital/periapsis-radius-ft",
    "orbital/period-sec",
];

#[test]
fn orbital_elements_match_jsbsim() {
    let Some(py) = common::python_or_skip("orbital_elements_match_jsbsim") else { return };
    if common::jsbsim_root_or_skip("orbital_elements_match_jsbsim").is_none() {
        return;
    }
    let dir = std::env::temp_dir().join(format!("ftma-orbital-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let ic = ["--aircraft", "ball", "--altitude-ft=800000", "--vt-fps=23869.9759596", "--heading-deg=90", "--lat-deg=10", "--trim", "none"];
    let rec = ELEMENTS.join(",");
    let (f, j) = (dir.join("ftma.csv"), dir.join("jsbsim.csv"));
    let common_args = ["--duration", "10", "--every", "600", "--record", &rec];
    let o = std::process::Command::new(FTMA).arg("fly").args(ic).args(common_args).arg("--out").arg(&f).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let oracle = common::repo().join("scripts/jsbsim_oracle.py");
    let o = std::process::Command::new(&py).arg(&oracle).arg("fly").args(ic).args(common_args).arg("--out").arg(&j).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let ((hf, rf), (hj, rj)) = (common::read_csv(&f), common::read_csv(&j));
    assert_eq!(hf, hj);
    assert_eq!(rf.len(), rj.len());
    for (k, name) in ELEMENTS.iter().enumerate() {
        let c = k + 1;
        let start = (rf[0][c] - rj[0][c]).abs();
        let worst = rf.iter().zip(&rj).map(|(a, b)| (a[c] - b[c]).abs()).fold(0.0, f64::max);
        eprintln!("{name}: JSBSim {:.7e}, |Δ| at 0 s {start:.2e}, over 10 s {worst:.2e}", rj[0][c]);
        // Angles to 1e-3°; the eccentricity to 1e-5; the rest to 2e-7 relative at the start
        // and 1e-5 over 10 s.
        let (tol0, tol) = match k {
            1 | 2 | 4 | 5 => (1e-3, 1e-2),
            3 => (1e-6, 1e-5),
            _ => (2e-7 * rj[0][c].abs(), 1e-5 * rj[0][c].abs()),
        };
        assert!(start <= tol0 && worst <= tol, "{name}: |Δ| {start} at 0 s (tolerance {tol0}), {worst} over 10 s (tolerance {tol})");
    }
}
