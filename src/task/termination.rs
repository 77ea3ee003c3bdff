//! When a trial ends: the time limit (not terminal: the return bootstraps), a crash (below
//! the altitude floor), or a departure (outside the aerodynamic tables' α/β/Mach range
//! intersected with the configured limits, above the ceiling, or a non-finite state).

use crate::fdm::cpu::Batch;
use crate::fdm::ir::{Model, Op};
use crate::fdm::props::b;
use crate::task::config::TaskConfig;

/// Why a trial ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum End {
    TimeLimit,
    Crash,
    Departure,
    /// The state became non-finite.
    Diverged,
}

impl End {
    /// Every end, in the order of their codes in the Python package (1, 2, …; 0 is "not
    /// ended").
    pub const ALL: [End; 4] = [End::TimeLimit, End::Crash, End::Departure, End::Diverged];

    /// Whether the final state is terminal (its value is the terminal value, no bootstrap).
    pub fn terminal(self) -> bool {
        !matches!(self, End::TimeLimit)
    }

    pub fn name(self) -> &'static str {
        match self {
            End::TimeLimit => "time_limit",
            End::Crash => "crash",
            End::Departure => "departure",
            End::Diverged => "diverged",
        }
    }
}

/// The flight envelope a trial must stay in.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Envelope {
    pub alpha_deg: [f32; 2],
    pub beta_deg: f32,
    pub mach: [f32; 2],
    pub floor_ft: f32,
    pub ceiling_ft: f32,
}

/// The range of the breakpoints the aerodynamic functions look `slot` up on (the union over
/// tables with at least three breakpoints: beyond it no table has data), if any.
fn table_range(m: &Model, slot: u32) -> Option<[f32; 2]> {
    let mut r: Option<[f32; 2]> = None;
    for op in &m.aero_fns {
        if let Op::Locate { x, axis, .. } = op {
            let keys = &m.axes[*axis as usize];
            if *x == slot && keys.len() >= 3 {
                let k = [keys[0], keys[keys.len() - 1]];
                r = Some(match r {
                    Some(p) => [p[0].min(k[0]), p[1].max(k[1])],
                    None => k,
                });
            }
        }
    }
    r
}

impl Envelope {
    /// The configured limits intersected with the model's table ranges.
    pub fn new(model: &Model, task: &TaskConfig) -> Self {
        let mut alpha = [task.alpha_limits_deg[0] as f32, task.alpha_limits_deg[1] as f32];
        let deg = 57.295_78f32;
        for (s, k) in [(b::ALPHA_RAD, deg), (b::ALPHA_DEG, 1.0)] {
            if let Some(r) = table_range(model, s) {
                alpha = [alpha[0].max(r[0] * k), alpha[1].min(r[1] * k)];
            }
        }
        let mut beta = task.beta_limit_deg as f32;
        for (s, k) in [(b::BETA_RAD, deg), (b::BETA_DEG, 1.0)] {
            if let Some(r) = table_range(model, s) {
                beta = beta.min((r[0] * k).abs()).min((r[1] * k).abs());
            }
        }
        let mut mach = [task.mach_limits[0] as f32, task.mach_limits[1] as f32];
        if let Some(r) = table_range(model, b::MACH) {
            mach = [mach[0].max(r[0]), mach[1].min(r[1])];
        }
        Envelope { alpha_deg: alpha, beta_deg: beta, mach, floor_ft: task.crash_altitude_ft as f32, ceiling_ft: task.ceiling_ft as f32 }
    }

    /// Whether instance `inst` has ended its trial now (the time limit is the caller's).
    pub fn check(&self, batch: &Batch, inst: usize) -> Option<End> {
        let g = |s| batch.get(s, inst);
        let (h, alpha, beta, mach) = (g(b::H_SL_FT), g(b::ALPHA_DEG), g(b::BETA_DEG), g(b::MACH));
        if g(b::DIVERGED) != 0.0 || !(h.is_finite() && alpha.is_finite() && beta.is_finite() && mach.is_finite()) {
            return Some(End::Diverged);
        }
        if h < self.floor_ft {
            return Some(End::Crash);
        }
        if h > self.ceiling_ft
            || alpha < self.alpha_deg[0]
            || alpha > self.alpha_deg[1]
            || beta.abs() > self.beta_deg
            || mach < self.mach[0]
            || mach > self.mach[1]
        {
            return Some(End::Departure);
        }
        None
    }
}

#[cfg(test)]
mod tests {
    #[test]
    #[ignore]
    fn print_f16_envelope() {
        let m = crate::fdm::jsbsim::load("f16", None).unwrap();
        let e = super::Envelope::new(&m, &crate::task::config::TaskConfig::default());
        eprintln!("{e:?}");
    }
}
