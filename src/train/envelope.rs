//! The training envelope (`[envelope]`): each exploring flight's targets drawn uniformly
//! around its start, and the held-out grid of targets around the nominal start that a
//! trained policy is evaluated on after training (`grid.jsonl`, the summary's
//! `eval_grid_captured_fraction`).

use crate::config::EnvelopeConfig;
use crate::fdm::props::b;
use crate::task::config::TaskConfig;
use rand::Rng;

/// Targets (altitude ft, Mach) drawn around `start` (a start state): its altitude plus a
/// uniform draw from `delta_altitude_ft`, its Mach plus one from `delta_mach` (two draws of
/// `rng`, altitude first).
pub fn draw_target<R: Rng + ?Sized>(rng: &mut R, start: &[f32], env: &EnvelopeConfig) -> [f64; 2] {
    let (h, m) = (start[b::H_SL_FT as usize] as f64, start[b::MACH as usize] as f64);
    let [hl, hh] = env.delta_altitude_ft;
    let [ml, mh] = env.delta_mach;
    let u: f64 = rng.random();
    let v: f64 = rng.random();
    [h + hl + u * (hh - hl), m + ml + v * (mh - ml)]
}

/// The held-out grid's targets (altitude ft, Mach): the task's start plus each grid pair.
pub fn grid_targets(env: &EnvelopeConfig, task: &TaskConfig) -> Vec<[f64; 2]> {
    env.grid().into_iter().map(|[dh, dm]| [task.start_altitude_ft + dh, task.start_mach + dm]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::RngCore;

    /// A generator whose every 64-bit word is 2⁶³, so each uniform f64 draw is exactly 0.5.
    struct Half;

    impl RngCore for Half {
        fn next_u32(&mut self) -> u32 {
            1 << 31
        }
        fn next_u64(&mut self) -> u64 {
            1 << 63
        }
        fn fill_bytes(&mut self, dst: &mut [u8]) {
            dst.fill(0x80);
        }
    }

    #[test]
    fn a_draw_is_the_start_plus_the_range_at_its_uniforms() {
        let mut start = vec![0.0f32; b::COUNT as usize];
        start[b::H_SL_FT as usize] = 8000.0;
        start[b::MACH as usize] = 0.5;
        let env = EnvelopeConfig { delta_altitude_ft: [-3000.0, 1000.0], delta_mach: [-0.1, 0.3], ..Default::default() };
        // u = v = 0.5: 8000 − 3000 + 0.5 × 4000 = 7000 ft; 0.5 − 0.1 + 0.5 × 0.4 = 0.6.
        let t = draw_target(&mut Half, &start, &env);
        assert_eq!(t[0], 7000.0);
        assert!((t[1] - 0.6).abs() < 1e-12, "{}", t[1]);
        // Zero-width ranges give exact offsets whatever the draw.
        let env = EnvelopeConfig { delta_altitude_ft: [2000.0, 2000.0], delta_mach: [0.05, 0.05], ..Default::default() };
        let t = draw_target(&mut crate::rng::Pcg32::new(7, 1), &start, &env);
        assert_eq!(t[0], 10_000.0);
        assert!((t[1] - 0.55).abs() < 1e-12);
    }

    #[test]
    fn the_grid_is_around_the_tasks_start() {
        let env = EnvelopeConfig { grid_delta_altitude_ft: vec![-1000.0, 2000.0], grid_delta_mach: vec![0.05], ..Default::default() };
        let t = grid_targets(&env, &TaskConfig::default());
        assert_eq!(t, vec![[7000.0, 0.6 + 0.05], [10_000.0, 0.6 + 0.05]]);
    }
}
