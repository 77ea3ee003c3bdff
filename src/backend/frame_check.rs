//! What makes a frame benchmark trustworthy (`ftma bench fdm --perturb --verify`): per-lane
//! stick and throttle offsets so no two aircraft fly alike (as the CUDA port's benchmark
//! gives every aircraft its own stick), and the checks of a read-back: every lane's frame
//! counter advanced by the frames flown, no non-finite state, the divergence flags, and a
//! few sample lanes flown again on the CPU executor and compared with pass/fail tolerances.

use crate::fdm::cpu::{Batch, Mode};
use crate::fdm::ir::{Model, Slot};
use crate::fdm::props::b;
use crate::rng::{Pcg32, Span};
use rand::Rng;
use std::collections::BTreeMap;
use std::sync::Arc;

/// Elevator and aileron offsets are drawn from ±STICK, throttle offsets from ±THROTTLE.
pub const STICK: f32 = 0.05;
pub const THROTTLE: f32 = 0.1;

/// Gives lane `i` of `batch` its own stick and throttle offsets (uniform, seeded by the
/// lane's number; throttles stay in [0, 1]).
pub fn perturb(batch: &mut Batch) {
    let throttles: Vec<Slot> = batch.model.engines.iter().map(|e| e.slots.throttle_cmd).collect();
    for i in 0..batch.n {
        let mut rng = Pcg32::new(i as u64, 0xbe_4c);
        for s in [b::ELEVATOR_CMD, b::AILERON_CMD] {
            let v = batch.get(s, i) + rng.sample(Span(-STICK, STICK));
            batch.set(s, i, v.clamp(-1.0, 1.0));
        }
        let d = rng.sample(Span(-THROTTLE, THROTTLE));
        for &s in &throttles {
            let v = (batch.get(s, i) + d).clamp(0.0, 1.0);
            batch.set(s, i, v);
        }
    }
}

/// The slots a check reads back, in this order.
pub const READ_BACK: &[Slot] = &[b::FRAME, b::DIVERGED, b::H_SL_FT, b::MACH, b::ALPHA_DEG, b::THETA_DEG];

/// The largest deviation from the CPU allowed per compared slot, as `ftma fly`'s GPU-vs-CPU
/// test allows over 30 s of the F-16 (ft, Mach, degrees).
pub const TOLERANCE: &[(Slot, &str, f64)] =
    &[(b::H_SL_FT, "h_ft", 5.0), (b::MACH, "mach", 0.002), (b::ALPHA_DEG, "alpha_deg", 0.1), (b::THETA_DEG, "theta_deg", 0.1)];

/// The result of the checks.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Verified {
    pub lanes: usize,
    /// Lanes whose frame counter advanced by exactly the frames flown.
    pub frame_counter_ok: usize,
    /// Lanes with a non-finite value among the slots read back, and with the divergence flag.
    pub non_finite: usize,
    pub diverged: usize,
    /// The lanes flown again on the CPU, and the largest deviation of each compared slot.
    pub sample_lanes: Vec<usize>,
    pub max_abs_deviation: BTreeMap<String, f64>,
    pub tolerance: BTreeMap<String, f64>,
    pub pass: bool,
}

/// The lanes a check flies again on the CPU: the first, middle and last, and one more.
pub fn sample_lanes(n: usize) -> Vec<usize> {
    let mut v = vec![0, n / 2, n - 1, (n / 3 + 7) % n];
    v.sort_unstable();
    v.dedup();
    v
}

/// Checks `read` (rows of [`READ_BACK`] for every lane) after `frames` frames of lanes that
/// started at frame `frame0`; `samples` are the start states of [`sample_lanes`].
pub fn verify(model: &Arc<Model>, frame0: f32, samples: &[(usize, Vec<f32>)], frames: usize, read: &[Vec<f32>]) -> Verified {
    let n = read.first().map_or(0, |r| r.len());
    let row = |s: Slot| READ_BACK.iter().position(|x| *x == s).map(|k| &read[k]).expect("a slot read back");
    let (frame, div) = (row(b::FRAME), row(b::DIVERGED));
    // The f32 frame counter counts exactly below 2^24 frames.
    let exact = (frame0 as f64 + frames as f64) < 16_777_216.0;
    let frame_counter_ok = (0..n).filter(|&i| !exact || (frame[i] - frame0) as f64 == frames as f64).count();
    let non_finite = (0..n).filter(|&i| read.iter().any(|r| !r[i].is_finite())).count();
    let diverged = (0..n).filter(|&i| div[i] != 0.0).count();
    let mut max_abs_deviation = BTreeMap::new();
    let mut pass = n > 0 && frame_counter_ok == n && non_finite == 0;
    for (i, state) in samples {
        let mut cpu = crate::fdm::start::replicate(model.clone(), state, 1);
        cpu.run(frames, Mode::RUN);
        for (s, name, tol) in TOLERANCE {
            let d = (cpu.get(*s, 0) as f64 - row(*s)[*i] as f64).abs();
            let d = if d.is_nan() { f64::INFINITY } else { d };
            let e = max_abs_deviation.entry(name.to_string()).or_insert(0.0f64);
            *e = e.max(d);
            pass &= d <= *tol;
        }
    }
    Verified {
        lanes: n,
        frame_counter_ok,
        non_finite,
        diverged,
        sample_lanes: samples.iter().map(|(i, _)| *i).collect(),
        max_abs_deviation,
        tolerance: TOLERANCE.iter().map(|(_, name, t)| (name.to_string(), *t)).collect(),
        pass,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fdm::ic::{InitialCondition, Speed};
    use crate::fdm::start::{replicate, start_state, Start};

    fn x31a(n: usize) -> Batch {
        let m = Arc::new(crate::fdm::jsbsim::load("x31a", None).unwrap());
        let s = start_state(&m, &Start::trimmed(InitialCondition::new(8000.0, Speed::Mach(0.6)))).unwrap();
        replicate(m, &s, n)
    }

    #[test]
    fn lanes_get_their_own_offsets_within_bounds() {
        let mut b = x31a(8);
        let before = b.get(b::ELEVATOR_CMD, 0);
        perturb(&mut b);
        let e: Vec<f32> = (0..8).map(|i| b.get(b::ELEVATOR_CMD, i)).collect();
        assert!(e.iter().all(|v| (v - before).abs() <= STICK + 1e-6));
        assert!(e.windows(2).all(|w| w[0] != w[1]), "{e:?}");
        let t = b.model.engines[0].slots.throttle_cmd;
        assert!((0..8).all(|i| (0.0..=1.0).contains(&b.get(t, i))));
    }

    #[test]
    fn a_lane_that_missed_frames_or_went_non_finite_fails() {
        let mut start = x31a(4);
        perturb(&mut start);
        let frames = 60;
        let samples: Vec<(usize, Vec<f32>)> = sample_lanes(4).into_iter().map(|i| (i, start.lane_state(i))).collect();
        let mut flown = start.clone();
        flown.run(frames, Mode::RUN);
        let read = |b: &Batch| READ_BACK.iter().map(|&s| (0..b.n).map(|i| b.get(s, i)).collect::<Vec<f32>>()).collect::<Vec<_>>();
        let frame0 = start.get(b::FRAME, 0);
        let good = verify(&start.model, frame0, &samples, frames, &read(&flown));
        assert!(good.pass && good.frame_counter_ok == 4, "{good:?}");
        let mut short = read(&flown);
        short[0][2] -= 1.0;
        let v = verify(&start.model, frame0, &samples, frames, &short);
        assert!(!v.pass && v.frame_counter_ok == 3, "{v:?}");
        let mut nan = read(&flown);
        nan[3][1] = f32::NAN;
        let v = verify(&start.model, frame0, &samples, frames, &nan);
        assert!(!v.pass && v.non_finite == 1, "{v:?}");
        let mut off = read(&flown);
        off[2][0] += 50.0;
        assert!(!verify(&start.model, frame0, &samples, frames, &off).pass, "50 ft from the CPU fails");
    }
}
