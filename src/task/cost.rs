//! The immediate cost of a state (seed paper Table 3: r = G_H|H − H*|/H_tol +
//! G_M|M − M*|/M_tol, both terms as cost) and the paper's §5 alternatives: a cost aware of
//! the aircraft's momentum (the distance of the state predicted ahead from its rates), an
//! integrated-error cost, and way-points; plus optional potential-based shaping.

use crate::task::config::{CostConfig, CostKind, TaskConfig};

/// What the cost needs of a state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CostState {
    pub h_ft: f32,
    pub mach: f32,
    pub hdot_fps: f32,
    /// Mach rate (1/s), from the last decision.
    pub mach_dot: f32,
    pub vt_fps: f32,
    /// Time since the trial started (s).
    pub t: f32,
}

/// Whether altitude `h_ft` and Mach `mach` are inside the tolerances `tol` (ft, Mach) of the
/// targets `target` (ft, Mach): the capture test of the metrics and of the capture bonus
/// (shaders/cost.wgsl `capture_bonus` is its twin).
pub fn inside(h_ft: f32, mach: f32, target: [f64; 2], tol: [f64; 2]) -> bool {
    (h_ft as f64 - target[0]).abs() < tol[0] && (mach as f64 - target[1]).abs() < tol[1]
}

/// A cost function with its running state (the integral term).
#[derive(Debug, Clone, PartialEq)]
pub struct Cost {
    pub cfg: CostConfig,
    pub target_h: f64,
    pub target_m: f64,
    pub start_h: f64,
    pub start_m: f64,
    /// The tolerances (ft, Mach) of the capture bonus (the capture tolerances ×
    /// `capture_bonus_fraction`).
    pub capture: [f64; 2],
    integral: f64,
}

impl Cost {
    pub fn new(cfg: &CostConfig, task: &TaskConfig) -> Self {
        Cost {
            cfg: cfg.clone(),
            target_h: task.target_altitude_ft,
            target_m: task.target_mach,
            start_h: task.start_altitude_ft,
            start_m: task.start_mach,
            capture: [task.capture_altitude_ft * cfg.capture_bonus_fraction, task.capture_mach * cfg.capture_bonus_fraction],
            integral: 0.0,
        }
    }

    /// The same cost to the targets `t` (altitude ft, Mach).
    pub fn to(self, t: [f64; 2]) -> Self {
        Cost { target_h: t[0], target_m: t[1], ..self }
    }

    /// Clears the running state at the start of a trial.
    pub fn reset(&mut self) {
        self.integral = 0.0;
    }

    /// Table 3's distance cost of (h, M) from (h*, M*).
    pub fn distance(&self, h: f64, m: f64, th: f64, tm: f64) -> f64 {
        self.cfg.g_h * ((h - th) / self.cfg.h_tol_ft).abs() + self.cfg.g_m * ((m - tm) / self.cfg.m_tol).abs()
    }

    /// The cost of the state after a decision lasting `dt` seconds.
    pub fn step(&mut self, s: &CostState, dt: f64) -> f64 {
        let (h, m) = (s.h_ft as f64, s.mach as f64);
        match self.cfg.kind {
            CostKind::Momentum => {
                let tau = self.cfg.lookahead_s;
                self.distance(h + tau * s.hdot_fps as f64, m + tau * s.mach_dot as f64, self.target_h, self.target_m)
            }
            CostKind::Integral => {
                let e = (h - self.target_h) / self.cfg.h_tol_ft + (m - self.target_m) / self.cfg.m_tol * self.cfg.g_m / self.cfg.g_h;
                self.integral += e * dt;
                self.distance(h, m, self.target_h, self.target_m) + self.cfg.integral_gain * self.cfg.g_h * self.integral.abs()
            }
            CostKind::Waypoints => {
                let f = (s.t as f64 / self.cfg.waypoint_seconds).clamp(0.0, 1.0);
                let th = self.start_h + f * (self.target_h - self.start_h);
                let tm = self.start_m + f * (self.target_m - self.start_m);
                self.distance(h, m, th, tm)
            }
            CostKind::Table3 => self.distance(h, m, self.target_h, self.target_m),
        }
    }

    /// Shaping potential Φ(s) = −w × normalised distance in altitude and energy height (of
    /// the state predicted `shaping_lookahead_s` ahead from its rates).
    pub fn potential(&self, s: &CostState) -> f64 {
        if self.cfg.shaping_weight == 0.0 {
            return 0.0;
        }
        let g = 32.174;
        let a = if s.mach > 0.0 { s.vt_fps as f64 / s.mach as f64 } else { 1000.0 };
        let e = s.h_ft as f64 + (s.vt_fps as f64).powi(2) / (2.0 * g);
        let e_target = self.target_h + (self.target_m * a).powi(2) / (2.0 * g);
        // Energy-height rate: ḣ + V V̇ / g, with V̇ = a Ṁ.
        let tau = self.cfg.shaping_lookahead_s;
        let e_dot = s.hdot_fps as f64 + s.vt_fps as f64 * a * s.mach_dot as f64 / g;
        let dh = (s.h_ft as f64 + tau * s.hdot_fps as f64 - self.target_h) / self.cfg.h_tol_ft;
        let de = (e + tau * e_dot - e_target) / self.cfg.h_tol_ft;
        let dm = (s.mach as f64 + tau * s.mach_dot as f64 - self.target_m) / self.cfg.m_tol;
        -self.cfg.shaping_weight * (dh.abs() + de.abs() + self.cfg.shaping_mach_weight * dm.abs())
    }

    /// The capture bonus of a state (reward units): `cost.capture_bonus` inside both
    /// bonus tolerances of the targets, else 0.
    pub fn bonus(&self, s: &CostState) -> f64 {
        if inside(s.h_ft, s.mach, [self.target_h, self.target_m], self.capture) {
            self.cfg.capture_bonus
        } else {
            0.0
        }
    }

    /// The largest cost anywhere in the task envelope (altitude between the crash floor and
    /// the ceiling, Mach within the limits), for the default terminal value.
    pub fn envelope_max(&self, task: &TaskConfig) -> f64 {
        let dh = (task.crash_altitude_ft - self.target_h).abs().max((task.ceiling_ft - self.target_h).abs());
        let dm = (task.mach_limits[0] - self.target_m).abs().max((task.mach_limits[1] - self.target_m).abs());
        let base = self.cfg.g_h * dh / self.cfg.h_tol_ft + self.cfg.g_m * dm / self.cfg.m_tol;
        match self.cfg.kind {
            // The momentum cost's prediction can leave the envelope by its lookahead.
            CostKind::Momentum => base * 2.0,
            CostKind::Integral => base * (1.0 + self.cfg.integral_gain * task.trial_seconds),
            CostKind::Table3 | CostKind::Waypoints => base,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table3_cost_at_the_start_is_960() {
        let c = Cost::new(&CostConfig::default(), &TaskConfig::default());
        // 8·|8000 − 10000|/100 + 16·|0.6 − 0.65|/0.001 = 160 + 800.
        assert!((c.distance(8000.0, 0.6, 10_000.0, 0.65) - 960.0).abs() < 1e-9);
        assert_eq!(c.distance(10_000.0, 0.65, 10_000.0, 0.65), 0.0);
    }

    #[test]
    fn waypoint_target_moves_from_start_to_goal() {
        let cfg = CostConfig { kind: CostKind::Waypoints, ..Default::default() };
        let mut c = Cost::new(&cfg, &TaskConfig::default());
        let at = |t: f32| CostState { h_ft: 8000.0, mach: 0.6, hdot_fps: 0.0, mach_dot: 0.0, vt_fps: 650.0, t };
        // f32 states: the cost is exact to about 1e-3.
        assert!(c.step(&at(0.0), 0.1).abs() < 1e-3);
        assert!((c.step(&at(60.0), 0.1) - 960.0).abs() < 1e-3);
    }

    #[test]
    fn the_capture_bonus_is_paid_inside_both_tolerances_only() {
        let cfg = CostConfig { capture_bonus: 0.25, ..Default::default() };
        let c = Cost::new(&cfg, &TaskConfig::default()).to([10_000.0, 0.65]);
        let at = |h_ft: f32, mach: f32| CostState { h_ft, mach, hdot_fps: 0.0, mach_dot: 0.0, vt_fps: 700.0, t: 0.0 };
        // Tolerances 100 ft and 0.005 (the task's defaults).
        assert_eq!(c.bonus(&at(10_099.0, 0.6549)), 0.25);
        assert_eq!(c.bonus(&at(9_901.0, 0.6451)), 0.25);
        assert_eq!(c.bonus(&at(10_101.0, 0.65)), 0.0);
        assert_eq!(c.bonus(&at(10_000.0, 0.656)), 0.0);
        assert_eq!(Cost::new(&CostConfig::default(), &TaskConfig::default()).to([10_000.0, 0.65]).bonus(&at(10_000.0, 0.65)), 0.0);
        // At half the tolerances: 50 ft and 0.0025.
        let half = CostConfig { capture_bonus: 0.25, capture_bonus_fraction: 0.5, ..Default::default() };
        let c = Cost::new(&half, &TaskConfig::default()).to([10_000.0, 0.65]);
        assert_eq!(c.bonus(&at(10_049.0, 0.6524)), 0.25);
        assert_eq!(c.bonus(&at(10_051.0, 0.65)), 0.0);
        assert_eq!(c.bonus(&at(10_000.0, 0.6526)), 0.0);
    }
}
