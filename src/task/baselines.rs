//! Reference policies flown on the same aircraft and task with the same actions: hold trim
//! (always the no-op) and a proportional controller that may only use the tableau's
//! increments. The controller commands a climb rate proportional to the altitude error
//! (limited), sets a stick target from the climb-rate error and the pitch rate, and moves
//! the stick toward it; it moves the throttle by the Mach error (with a lead on the Mach
//! rate); each decision it takes the one action that reduces its larger normalised error.

pub use crate::task::actions::noop_index;
use crate::task::actions::Action;

/// A state the baselines act on (units as in the observation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PilotView {
    pub h_ft: f32,
    pub hdot_fps: f32,
    pub mach: f32,
    pub mach_dot: f32,
    pub q_dps: f32,
    /// Current longitudinal stick (normalised).
    pub stick: f32,
}

impl PilotView {
    /// The view of instance `lane` of `batch`, with the Mach rate `mach_dot` (1/s) of the
    /// last decision.
    pub fn of(batch: &crate::fdm::cpu::Batch, lane: usize, mach_dot: f32) -> Self {
        use crate::fdm::props::b;
        PilotView {
            h_ft: batch.get(b::H_SL_FT, lane),
            hdot_fps: batch.get(b::H_DOT, lane),
            mach: batch.get(b::MACH, lane),
            mach_dot,
            q_dps: batch.get(b::Q, lane) * crate::task::observation::DEG,
            stick: batch.get(b::ELEVATOR_CMD, lane),
        }
    }
}

/// The proportional controller's gains (defaults tuned on JSBSim's F-16 for this task).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PGains {
    /// Commanded climb rate per foot of altitude error (1/s; default: 0.05).
    pub k_h: f32,
    /// Largest commanded climb rate (ft/s; default: 40).
    pub hdot_max: f32,
    /// Stick per ft/s of climb-rate error (default: 0.004; negative stick is nose up).
    pub k_stick: f32,
    /// Stick per deg/s of pitch rate (damping; default: 0.02).
    pub k_q: f32,
    /// Largest stick target magnitude (default: 0.3).
    pub stick_max: f32,
    /// Stick error that makes a stick move worthwhile (default: 0.01).
    pub stick_band: f32,
    /// Seconds of Mach rate counted against the Mach error (damping; default: 8).
    pub mach_lead_s: f32,
    /// Mach error that makes a throttle move worthwhile (default: 0.0005).
    pub mach_band: f32,
}

impl Default for PGains {
    fn default() -> Self {
        PGains {
            k_h: 0.05,
            hdot_max: 40.0,
            k_stick: 0.004,
            k_q: 0.02,
            stick_max: 0.3,
            stick_band: 0.01,
            mach_lead_s: 8.0,
            mach_band: 0.0005,
        }
    }
}

/// The proportional controller's choice.
pub fn proportional(tableau: &[Action], s: &PilotView, target_h: f32, target_m: f32, g: &PGains) -> usize {
    let noop = noop_index(tableau).unwrap_or(0);
    let hdot_cmd = (g.k_h * (target_h - s.h_ft)).clamp(-g.hdot_max, g.hdot_max);
    let e_hdot = hdot_cmd - s.hdot_fps;
    let stick_target = (-g.k_stick * e_hdot + g.k_q * s.q_dps).clamp(-g.stick_max, g.stick_max);
    let e_stick = stick_target - s.stick;
    let e_m = target_m - (s.mach + g.mach_lead_s * s.mach_dot);
    let stick_need = e_stick.abs() / g.stick_band;
    let thr_need = e_m.abs() / g.mach_band;
    let want_long = if e_stick > 0.0 { 1.0 } else { -1.0 };
    let want_thr = if e_m > 0.0 { 1.0 } else { -1.0 };
    let find = |pred: &dyn Fn(&Action) -> bool| tableau.iter().position(pred);
    let stick = find(&|a: &Action| a.d_long * want_long > 0.0 && a.d_thr == 0.0);
    let thr = find(&|a: &Action| a.d_thr * want_thr > 0.0 && a.d_long == 0.0);
    match (stick_need >= 1.0, thr_need >= 1.0) {
        (true, true) => {
            if stick_need >= thr_need {
                stick.unwrap_or(noop)
            } else {
                thr.unwrap_or(noop)
            }
        }
        (true, false) => stick.unwrap_or(noop),
        (false, true) => thr.unwrap_or(noop),
        (false, false) => noop,
    }
}
