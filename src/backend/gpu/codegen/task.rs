//! [`TaskSpec`]: what the rollout kernel needs of the task (observation slots and ranges,
//! action tableau, envelope, cost and shaping), built from a training set-up by
//! [`TaskSpec::from_world`] or as a placeholder for kernels that only fly.

use super::super::layout::HistLayout;
use crate::task::actions::Action;

/// What the rollout kernel needs of the task (all of it the same for every agent).
#[derive(Debug, Clone, PartialEq)]
pub struct TaskSpec {
    pub obs_slot: [u32; 16],
    /// The slot subtracted from each input (for errors to the targets) and whether it is.
    pub obs_minus: [u32; 16],
    pub obs_minus_on: [f32; 16],
    /// The input wrapped to (−180°, 180°] (16: none).
    pub obs_wrap: u32,
    pub obs_factor: [f32; 16],
    pub obs_lo: [f32; 16],
    pub obs_hi: [f32; 16],
    pub tableau: Vec<Action>,
    /// Largest hidden layer of any agent.
    pub hidden_max: u32,
    /// Whether history rows carry the hidden activations (else the host recomputes them
    /// from the row's inputs and the agent's weights).
    pub hidden_in_rows: bool,
    /// Envelope: alpha (deg) lo/hi, |beta| (deg), Mach lo/hi, floor and ceiling (ft).
    pub alpha_deg: [f32; 2],
    pub beta_deg: f32,
    pub mach: [f32; 2],
    pub floor_ft: f32,
    pub ceiling_ft: f32,
    /// Cost: 0 table3, 1 momentum, 2 integral, 3 waypoints.
    pub cost_kind: u32,
    pub g_h: f32,
    pub h_tol: f32,
    pub g_m: f32,
    pub m_tol: f32,
    pub lookahead_s: f32,
    pub integral_gain: f32,
    pub waypoint_s: f32,
    pub shaping_weight: f32,
    pub shaping_tau: f32,
    pub shaping_mach_w: f32,
    /// Capture bonus (reward units) and its tolerances (ft, Mach).
    pub capture_bonus: f32,
    pub capture_h: f32,
    pub capture_m: f32,
    pub start_h: f32,
    pub start_m: f32,
}

impl TaskSpec {
    /// A placeholder task for kernels that only fly (fly, bench fdm, parity tests).
    pub fn none() -> Self {
        TaskSpec {
            obs_slot: [0; 16],
            obs_minus: [0; 16],
            obs_minus_on: [0.0; 16],
            obs_wrap: 16,
            obs_factor: [1.0; 16],
            obs_lo: [-1.0; 16],
            obs_hi: [1.0; 16],
            tableau: vec![Action { d_lat: 0.0, d_long: 0.0, d_rp: 0.0, d_thr: 0.0 }],
            hidden_max: 1,
            hidden_in_rows: true,
            alpha_deg: [-90.0, 90.0],
            beta_deg: 90.0,
            mach: [0.0, 10.0],
            floor_ft: -1e9,
            ceiling_ft: 1e9,
            cost_kind: 0,
            g_h: 1.0,
            h_tol: 1.0,
            g_m: 1.0,
            m_tol: 1.0,
            lookahead_s: 0.0,
            integral_gain: 0.0,
            waypoint_s: 1.0,
            shaping_weight: 0.0,
            shaping_tau: 0.0,
            shaping_mach_w: 0.0,
            capture_bonus: 0.0,
            capture_h: 0.0,
            capture_m: 0.0,
            start_h: 0.0,
            start_m: 0.0,
        }
    }

    /// The task of a training set-up, for agents of up to `hidden_max` hidden nodes.
    pub fn from_world(world: &crate::task::World, hidden_max: usize) -> Self {
        use crate::task::config::CostKind;
        let ranges = world.observer.ranges();
        let mut t = TaskSpec::none();
        (t.obs_slot, t.obs_minus, t.obs_minus_on, t.obs_factor, t.obs_wrap) = world.observer.layout();
        for (i, r) in ranges.iter().enumerate() {
            t.obs_lo[i] = r[0];
            t.obs_hi[i] = r[1];
        }
        t.tableau = world.tableau.clone();
        t.hidden_max = hidden_max.max(1) as u32;
        let e = &world.envelope;
        t.alpha_deg = e.alpha_deg;
        t.beta_deg = e.beta_deg;
        t.mach = e.mach;
        t.floor_ft = e.floor_ft;
        t.ceiling_ft = e.ceiling_ft;
        let c = &world.cost;
        t.cost_kind = match c.kind {
            CostKind::Table3 => 0,
            CostKind::Momentum => 1,
            CostKind::Integral => 2,
            CostKind::Waypoints => 3,
        };
        t.g_h = c.g_h as f32;
        t.h_tol = c.h_tol_ft as f32;
        t.g_m = c.g_m as f32;
        t.m_tol = c.m_tol as f32;
        t.lookahead_s = c.lookahead_s as f32;
        t.integral_gain = c.integral_gain as f32;
        t.waypoint_s = c.waypoint_seconds as f32;
        t.shaping_weight = c.shaping_weight as f32;
        t.shaping_tau = c.shaping_lookahead_s as f32;
        t.shaping_mach_w = c.shaping_mach_weight as f32;
        t.capture_bonus = c.capture_bonus as f32;
        let task = &world.task;
        t.capture_h = (task.capture_altitude_ft * c.capture_bonus_fraction) as f32;
        t.capture_m = (task.capture_mach * c.capture_bonus_fraction) as f32;
        t.start_h = task.start_altitude_ft as f32;
        t.start_m = task.start_mach as f32;
        t
    }

    pub fn hist(&self) -> HistLayout {
        HistLayout { actions: self.tableau.len() as u32, hidden_max: if self.hidden_in_rows { self.hidden_max } else { 0 } }
    }
}
