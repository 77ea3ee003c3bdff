//! Trim in the manner of JSBSim's `do_simple_trim` 0 (longitudinal: ẇ←α, u̇←throttle,
//! q̇←pitch trim) and 1 (full: also v̇←φ, ṗ←aileron, ṙ←rudder, heading−track←β), at fixed
//! altitude, airspeed, heading and flight-path angle. JSBSim cycles one axis at a time; here
//! a Newton iteration with a finite-difference Jacobian solves the same equations, its
//! candidates evaluated as lanes of one batch. Each evaluation runs the trim frame
//! [`TRIM_PASSES`] times so the FCS sees auxiliary values consistent with the candidate.

use crate::error::Error;
use crate::fdm::cpu::{Batch, Mode};
use crate::fdm::ic::{self, InitialCondition};
use crate::fdm::props::b;

/// Which trim.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TrimMode {
    /// do_simple_trim 0.
    Longitudinal,
    /// do_simple_trim 1.
    Full,
}

/// Trim frames per evaluation: the FCS reads auxiliary values (and pilot accelerations) of
/// the previous frame, so a few passes reach the fixed point JSBSim's trim converges to.
pub const TRIM_PASSES: usize = 6;

/// JSBSim's trim tolerances, in residual order (ẇ, u̇, q̇, v̇, ṗ, ṙ, heading − track):
/// 1e-3 on u̇ v̇ ẇ (ft/s²), 1e-4 on ṗ q̇ ṙ (rad/s²), 0.01 on heading minus ground track (rad).
pub const TOLERANCES: [f64; 7] = [1e-3, 1e-3, 1e-4, 1e-3, 1e-4, 1e-4, 0.01];

/// A trimmed state, as values read back from the instance.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TrimResult {
    pub mode: String,
    pub alpha_deg: f32,
    pub beta_deg: f32,
    pub theta_deg: f32,
    pub phi_deg: f32,
    /// fcs/throttle-cmd-norm of each engine.
    pub throttle_cmd: Vec<f32>,
    /// fcs/throttle-pos-norm of each engine.
    pub throttle_pos: Vec<f32>,
    pub elevator_cmd: f32,
    pub pitch_trim_cmd: f32,
    pub aileron_cmd: f32,
    pub rudder_cmd: f32,
    pub elevator_pos_rad: f32,
    /// propulsion/engine[i]/thrust-lbs.
    pub thrust_lbs: Vec<f32>,
    pub weight_lbs: f32,
    pub mach: f32,
    /// Residuals: u̇ ẇ q̇ (and v̇ ṗ ṙ, heading − track for a full trim).
    pub residuals: Vec<f32>,
    pub iterations: u32,
}

struct Problem<'a> {
    ic: InitialCondition,
    vt: f32,
    full: bool,
    model: &'a crate::fdm::ir::Model,
}

impl Problem<'_> {
    fn n(&self) -> usize {
        if self.full {
            7
        } else {
            3
        }
    }

    /// Unknowns: α, throttle, pitch trim [, φ, aileron, rudder, β].
    fn bounds(&self) -> Vec<(f64, f64)> {
        let (amin, amax) = match self.model.aero.alpha_limits {
            Some([lo, hi]) if hi > lo => (lo as f64, hi as f64),
            _ => ((-5.0f64).to_radians(), 20.0f64.to_radians()),
        };
        let mut v = vec![(amin, amax), (0.0, 1.0), (-1.0, 1.0)];
        if self.full {
            let q = std::f64::consts::FRAC_PI_2 * 0.9;
            v.extend([(-q, q), (-1.0, 1.0), (-1.0, 1.0), ((-30.0f64).to_radians(), 30.0f64.to_radians())]);
        }
        v
    }

    fn set(&self, batch: &mut Batch, lane: usize, x: &[f64]) {
        let mut ic = self.ic;
        ic.alpha = x[0] as f32;
        for e in &self.model.engines {
            batch.set(e.slots.throttle_cmd, lane, x[1] as f32);
        }
        batch.set(b::PITCH_TRIM_CMD, lane, x[2] as f32);
        if self.full {
            ic.phi = x[3] as f32;
            batch.set(b::AILERON_CMD, lane, x[4] as f32);
            batch.set(b::RUDDER_CMD, lane, x[5] as f32);
            ic.beta = x[6] as f32;
        }
        ic::set_attitude_velocity(batch, lane, &ic, self.vt);
    }

    fn residuals(&self, batch: &Batch, lane: usize) -> Vec<f64> {
        let g = |s| batch.get(s, lane) as f64;
        let mut r = vec![g(b::WDOT), g(b::UDOT), g(b::QDOT)];
        if self.full {
            let mut hmgt = g(b::PSI_RAD) - g(b::PSI_GT_RAD);
            while hmgt > std::f64::consts::PI {
                hmgt -= std::f64::consts::TAU;
            }
            while hmgt < -std::f64::consts::PI {
                hmgt += std::f64::consts::TAU;
            }
            r.extend([g(b::VDOT), g(b::PDOT), g(b::RDOT), hmgt]);
        }
        r
    }

    /// Residual tolerances in residual order.
    fn tol(&self) -> Vec<f64> {
        TOLERANCES[..self.n()].to_vec()
    }
}

/// Largest change of each unknown in one iteration (rad, or normalised control).
const MAX_STEP: [f64; 7] = [0.05, 0.2, 0.2, 0.2, 0.2, 0.2, 0.05];

/// Names of the trim unknowns, in order.
const CONTROLS: [&str; 7] = ["alpha", "throttle", "pitch trim", "phi", "aileron", "rudder", "beta"];

/// Solves a small dense linear system by Gaussian elimination with partial pivoting.
fn solve(mut a: Vec<Vec<f64>>, mut rhs: Vec<f64>) -> Option<Vec<f64>> {
    let n = rhs.len();
    for c in 0..n {
        let p = (c..n).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[p][c].abs() < 1e-12 {
            return None;
        }
        a.swap(c, p);
        rhs.swap(c, p);
        for r in c + 1..n {
            let f = a[r][c] / a[c][c];
            let pivot_row = a[c].clone();
            for (ark, ack) in a[r][c..].iter_mut().zip(&pivot_row[c..]) {
                *ark -= f * ack;
            }
            rhs[r] -= f * rhs[c];
        }
    }
    let mut x = vec![0.0; n];
    for r in (0..n).rev() {
        let s: f64 = (r + 1..n).map(|k| a[r][k] * x[k]).sum();
        x[r] = (rhs[r] - s) / a[r][r];
    }
    Some(x)
}

/// Whether a control step that changes an axis's residual by `delta` moves it at all: by less
/// than 1e-9 of the axis's tolerance `tol`.
fn moves_nothing(delta: f64, tol: f64) -> bool {
    delta.abs() < 1e-9 * tol.max(1e-12)
}

/// One trim evaluation of every lane of `work` (each already at its candidate): JSBSim's
/// sequence when its trim sets the throttles (FGTrimAxis::setThrottlesPct), on a state whose
/// FCS has first seen the candidate for [`TRIM_PASSES`] frames. For each engine, a frame
/// (JSBSim's `Initialize` and `Run`, which puts a turboprop in its trim phase) and then
/// FGPropulsion::GetSteadyState, which marches every propeller engine; then [`TRIM_PASSES`]
/// frames that read the marched state. The count matters where the march does not settle:
/// the L410's windmilling propellers alternate between two states from one march to the
/// next, and JSBSim's two marches per throttle setting (one per engine) bring them back to
/// the one that gives no thrust.
fn evaluate(work: &mut Batch) {
    work.run(TRIM_PASSES, Mode::TRIM);
    if work.model.engines.iter().any(|e| e.thruster.propeller.is_some()) {
        for _ in 0..work.model.engines.len() {
            work.run(1, Mode::TRIM_STEADY);
        }
        work.run(TRIM_PASSES, Mode::TRIM);
    }
}

/// Trims instance `inst` of `batch` at the IC (position and speed already applied by
/// [`ic::initialize`]) and leaves it in the trimmed state.
pub fn trim(batch: &mut Batch, inst: usize, ic: &InitialCondition, mode: TrimMode) -> Result<TrimResult, Error> {
    let model = batch.model.clone();
    let p = Problem { ic: *ic, vt: ic.true_airspeed(batch.get(b::DELTA_T, inst)), full: mode == TrimMode::Full, model: &model };
    let n = p.n();
    let base_state = batch.lane_state(inst);
    let mut work = Batch::new(model.clone(), n + 1);
    work.seed = batch.seed;
    for l in 0..=n {
        work.set_lane_state(l, &base_state);
    }
    let bounds = p.bounds();
    let tol = p.tol();
    let mut x: Vec<f64> = vec![ic.alpha as f64, 0.5, 0.0];
    if p.full {
        x.extend([ic.phi as f64, 0.0, 0.0, ic.beta as f64]);
    }
    let steps = [1e-4, 1e-3, 1e-3, 1e-4, 1e-3, 1e-3, 1e-4];
    let eval = |work: &mut Batch, xs: &[Vec<f64>]| -> Vec<Vec<f64>> {
        for (l, xv) in xs.iter().enumerate() {
            work.set_lane_state(l, &base_state);
            p.set(work, l, xv);
        }
        evaluate(work);
        (0..xs.len()).map(|l| p.residuals(work, l)).collect()
    };
    // A throttle with no effect anywhere in its range (no engine, or only rockets, which do
    // not run while the trim suspends the integration) is left out with its axis, as
    // JSBSim's trim skips a control it cannot move: the trim then holds only if u-dot is
    // already within its tolerance (a glide at its equilibrium angle).
    // So is one whose range ends differ but which has no effect where the trim starts
    // (FGTrim's checkLimits finds no sign change there either: a turbine driving a propeller
    // whose trim-frame thrust does not move with a throttle step, as the pc7's).
    // The start's residuals come back with that test's, for the first Newton step.
    let (throttle_frozen, start) = {
        let (mut lo, mut hi, mut step) = (x.clone(), x.clone(), x.clone());
        lo[1] = 0.0;
        hi[1] = 1.0;
        step[1] += steps[1];
        let mut rs = eval(&mut work, &[lo, hi, x.clone(), step]);
        let frozen = (0..n).all(|i| rs[0][i] == rs[1][i]) || (0..n).all(|i| moves_nothing(rs[3][i] - rs[2][i], tol[i]));
        (frozen, rs.swap_remove(2))
    };
    let active: Vec<usize> = (0..n).filter(|&k| !(k == 1 && throttle_frozen)).collect();
    let m = active.len();
    let norm = |r: &[f64]| active.iter().map(|&i| (r[i] / tol[i]).powi(2)).sum::<f64>().sqrt();
    let mut iterations = 0;
    let mut live_x = x.clone();
    let mut r0 = start;
    while iterations < 60 {
        if active.iter().all(|&i| r0[i].abs() < 0.01 * tol[i]) {
            break;
        }
        iterations += 1;
        let mut xs = vec![x.clone()];
        for &k in &active {
            let mut xk = x.clone();
            let h = if xk[k] + steps[k] > bounds[k].1 { -steps[k] } else { steps[k] };
            xk[k] += h;
            xs.push(xk);
        }
        let rs = eval(&mut work, &xs);
        let jac: Vec<Vec<f64>> = active
            .iter()
            .map(|&i| active.iter().enumerate().map(|(c, &k)| (rs[c + 1][i] - rs[0][i]) / (xs[c + 1][k] - x[k])).collect())
            .collect();
        r0 = rs[0].clone();
        let dead_c: Vec<usize> = (0..m).filter(|&c| (0..m).all(|a| moves_nothing(jac[a][c] * steps[active[c]], tol[active[a]]))).collect();
        // A control on a flat stretch (a throttle in full afterburner, past the augmentation
        // switch): step it back toward where it last had an effect (or into its range) and
        // try again.
        if !dead_c.is_empty() && iterations < 50 {
            for &c in &dead_c {
                let k = active[c];
                let mid = 0.5 * (bounds[k].0 + bounds[k].1);
                x[k] = if (x[k] - live_x[k]).abs() > 1e-6 { 0.5 * (x[k] + live_x[k]) } else { x[k] + 0.25 * (mid - x[k]) };
            }
            r0 = eval(&mut work, std::slice::from_ref(&x)).remove(0);
            continue;
        }
        live_x = x.clone();
        let dead: Vec<&str> = dead_c.iter().map(|&c| CONTROLS[active[c]]).collect();
        let Some(dc) = solve(jac, active.iter().map(|&i| -r0[i]).collect()) else {
            let state: Vec<String> = (0..n).map(|k| format!("{} = {:.5}", CONTROLS[k], x[k])).collect();
            return Err(Error::Trim(format!(
                "singular trim Jacobian at iteration {iterations}{} ({})",
                if dead.is_empty() {
                    String::new()
                } else {
                    format!(": {} {} no effect on any axis", dead.join(", "), if dead.len() > 1 { "have" } else { "has" })
                },
                state.join(", ")
            )));
        };
        let mut dx = vec![0.0; n];
        for (c, &k) in active.iter().enumerate() {
            dx[k] = dc[c];
        }
        // Trust region: no unknown moves more than MAX_STEP per iteration.
        let scale = (0..n).map(|k| (dx[k].abs() / MAX_STEP[k]).max(1.0)).fold(1.0, f64::max);
        let dx: Vec<f64> = dx.iter().map(|v| v / scale).collect();
        // Backtracking line search on the scaled residual norm.
        let base = norm(&r0);
        let mut lambda = 1.0;
        let mut accepted = false;
        for _ in 0..8 {
            let xn: Vec<f64> = (0..n).map(|k| (x[k] + lambda * dx[k]).clamp(bounds[k].0, bounds[k].1)).collect();
            let rn = eval(&mut work, std::slice::from_ref(&xn)).remove(0);
            if norm(&rn) < base || lambda < 0.02 {
                x = xn;
                r0 = rn;
                accepted = true;
                break;
            }
            lambda *= 0.5;
        }
        if !accepted {
            break;
        }
        if norm(&r0) < 1e-3 {
            break;
        }
    }
    let names = ["w-dot", "u-dot", "q-dot", "v-dot", "p-dot", "r-dot", "heading-track"];
    let failed: Vec<String> = (0..n)
        .filter(|&i| r0[i].abs() >= tol[i] || !r0[i].is_finite())
        .map(|i| {
            let at_bound = (x[i] - bounds[i].0).abs() < 1e-9 || (x[i] - bounds[i].1).abs() < 1e-9;
            let note = if i == 1 && throttle_frozen {
                " (the throttle has no effect in a trim: no engine, or rockets only)"
            } else if at_bound {
                " at its limit"
            } else {
                ""
            };
            format!("{} = {:.3e} (tolerance {:.0e}) with {} = {:.4}{note}", names[i], r0[i], tol[i], CONTROLS[i], x[i])
        })
        .collect();
    if !failed.is_empty() {
        return Err(Error::Trim(format!("did not converge in {iterations} iterations: {}", failed.join("; "))));
    }
    // Leave the instance in the trimmed state.
    let trimmed = work.lane_state(0);
    batch.set_lane_state(inst, &trimmed);
    let g = |s| batch.get(s, inst);
    Ok(TrimResult {
        mode: if p.full { "full" } else { "longitudinal" }.to_string(),
        alpha_deg: g(b::ALPHA_DEG),
        beta_deg: g(b::BETA_DEG),
        theta_deg: g(b::THETA_DEG),
        phi_deg: g(b::PHI_DEG),
        throttle_cmd: model.engines.iter().map(|e| g(e.slots.throttle_cmd)).collect(),
        throttle_pos: model.engines.iter().map(|e| g(e.slots.throttle_pos)).collect(),
        elevator_cmd: g(b::ELEVATOR_CMD),
        pitch_trim_cmd: g(b::PITCH_TRIM_CMD),
        aileron_cmd: g(b::AILERON_CMD),
        rudder_cmd: g(b::RUDDER_CMD),
        elevator_pos_rad: g(b::ELEVATOR_POS_RAD),
        thrust_lbs: model.engines.iter().map(|e| g(e.slots.thrust)).collect(),
        weight_lbs: g(b::WEIGHT),
        mach: g(b::MACH),
        residuals: r0.iter().map(|v| *v as f32).collect(),
        iterations,
    })
}
