//! The 16 inputs of a policy, read from an instance and scaled to [-1, 1] by per-variable
//! ranges (clamped outside them): by default the seed paper's §2 state variables; any 16 of
//! those and the errors to the flight's targets (`observation.inputs`). Ψ is wrapped to
//! (-180°, 180°] before scaling (JSBSim reports 360° for a heading of 0).

#![allow(clippy::needless_range_loop, reason = "the 16 variables are indexed in step across parallel arrays")]

use crate::fdm::cpu::Batch;
use crate::fdm::ir::{Model, Slot};
use crate::fdm::props::b;
use std::collections::BTreeMap;

/// One state variable: its name in configs, the property it reads (less the property
/// `minus` reads, for an error to a target), the factor to its unit, and its default scaling
/// range.
#[derive(Debug, Clone, Copy)]
pub struct Variable {
    pub name: &'static str,
    pub symbol: &'static str,
    pub property: &'static str,
    pub minus: Option<&'static str>,
    pub factor: f32,
    pub range: [f32; 2],
}

const fn var(name: &'static str, symbol: &'static str, property: &'static str, factor: f32, range: [f32; 2]) -> Variable {
    Variable { name, symbol, property, minus: None, factor, range }
}

/// Degrees per radian (f32), the rate variables' factor.
pub const DEG: f32 = 57.295_78;

/// The paper's variables, in its order (longitudinal, then lateral-directional), with
/// default ranges chosen to cover the task's envelope for a fighter.
pub const VARIABLES: [Variable; 16] = [
    var("d_long", "δLONG", "fcs/elevator-cmd-norm", 1.0, [-1.0, 1.0]),
    var("aoa_deg", "AOA", "aero/alpha-deg", 1.0, [-10.0, 30.0]),
    var("theta_deg", "Θ", "attitude/theta-deg", 1.0, [-90.0, 90.0]),
    var("q_dps", "q", "velocities/q-rad_sec", DEG, [-30.0, 30.0]),
    var("u_fps", "U", "velocities/u-fps", 1.0, [300.0, 1100.0]),
    var("d_thr", "δTHR", "fcs/throttle-cmd-norm", 1.0, [0.0, 1.0]),
    var("mach", "M", "velocities/mach", 1.0, [0.3, 1.0]),
    var("h_ft", "H", "position/h-sl-ft", 1.0, [0.0, 20_000.0]),
    var("hdot_fps", "Ḣ", "velocities/h-dot-fps", 1.0, [-300.0, 300.0]),
    var("d_lat", "δLAT", "fcs/aileron-cmd-norm", 1.0, [-1.0, 1.0]),
    var("p_dps", "p", "velocities/p-rad_sec", DEG, [-90.0, 90.0]),
    var("phi_deg", "Φ", "attitude/phi-deg", 1.0, [-180.0, 180.0]),
    var("beta_deg", "AOS", "aero/beta-deg", 1.0, [-10.0, 10.0]),
    var("psi_deg", "Ψ", "attitude/psi-deg", 1.0, [-180.0, 180.0]),
    var("r_dps", "r", "velocities/r-rad_sec", DEG, [-30.0, 30.0]),
    var("d_rp", "δRP", "fcs/rudder-cmd-norm", 1.0, [-1.0, 1.0]),
];

/// The errors to the flight's targets and the targets themselves, which `observation.inputs`
/// may name besides [`VARIABLES`] (the targets live in each instance's
/// `ftma/task/target-*` slots, so a policy with these inputs can fly any target pair).
pub const TARGET_VARIABLES: [Variable; 4] = [
    Variable {
        name: "h_err_ft",
        symbol: "H − H*",
        property: "position/h-sl-ft",
        minus: Some("ftma/task/target-altitude-ft"),
        factor: 1.0,
        range: [-3000.0, 3000.0],
    },
    Variable {
        name: "mach_err",
        symbol: "M − M*",
        property: "velocities/mach",
        minus: Some("ftma/task/target-mach"),
        factor: 1.0,
        range: [-0.1, 0.1],
    },
    var("h_target_ft", "H*", "ftma/task/target-altitude-ft", 1.0, [0.0, 20_000.0]),
    var("mach_target", "M*", "ftma/task/target-mach", 1.0, [0.3, 1.0]),
];

/// Number of inputs.
pub const N: usize = 16;

/// The variable `name` names, among the paper's and the target ones.
pub fn variable(name: &str) -> Option<&'static Variable> {
    VARIABLES.iter().chain(TARGET_VARIABLES.iter()).find(|v| v.name == name)
}

/// The paper's 16 variable names, in its order (the default `observation.inputs`).
pub fn paper_inputs() -> Vec<String> {
    VARIABLES.iter().map(|v| v.name.to_string()).collect()
}

/// Reads and scales the 16 inputs of an instance.
#[derive(Debug, Clone, PartialEq)]
pub struct Observer {
    slots: [Slot; N],
    /// The slot subtracted for an error input.
    minus: [Option<Slot>; N],
    factor: [f32; N],
    lo: [f32; N],
    hi: [f32; N],
    /// The input wrapped to (−180°, 180°] (Ψ), if any.
    wrap: Option<usize>,
}

impl Observer {
    /// For `model`, the variables `inputs` names (16 names known to [`variable`], checked by
    /// the configuration's validation; an unknown one reads nothing) with range overrides by
    /// variable name.
    pub fn new(model: &Model, inputs: &[String], overrides: &BTreeMap<String, [f64; 2]>) -> Self {
        let mut slots = [b::SIM_TIME; N];
        let mut minus = [None; N];
        let (mut lo, mut hi, mut factor) = ([-1.0; N], [1.0; N], [0.0; N]);
        let mut wrap = None;
        for (i, name) in inputs.iter().take(N).enumerate() {
            let Some(v) = variable(name) else { continue };
            slots[i] = model.slot(v.property).unwrap_or(b::SIM_TIME);
            minus[i] = v.minus.map(|m| model.slot(m).unwrap_or(b::SIM_TIME));
            let r = overrides.get(v.name).map(|r| [r[0] as f32, r[1] as f32]).unwrap_or(v.range);
            lo[i] = r[0];
            hi[i] = r[1];
            factor[i] = v.factor;
            if v.name == "psi_deg" {
                wrap = Some(i);
            }
        }
        Observer { slots, minus, factor, lo, hi, wrap }
    }

    /// The variables in their units (deg, ft, ft/s, deg/s, normalised controls).
    pub fn raw(&self, batch: &Batch, inst: usize) -> [f32; N] {
        let mut x = [0.0; N];
        for i in 0..N {
            x[i] = batch.get(self.slots[i], inst) * self.factor[i];
            if let Some(m) = self.minus[i] {
                x[i] -= batch.get(m, inst);
            }
        }
        if let Some(k) = self.wrap {
            if x[k] > 180.0 {
                x[k] -= 360.0;
            }
        }
        x
    }

    /// Per input: the slot read, the slot subtracted and whether it is, the factor, and the
    /// index of the wrapped input (16 when none), for the GPU's twin.
    pub fn layout(&self) -> ([Slot; N], [Slot; N], [f32; N], [f32; N], u32) {
        let minus = self.minus.map(|m| m.unwrap_or(b::SIM_TIME));
        let minus_on = self.minus.map(|m| if m.is_some() { 1.0 } else { 0.0 });
        (self.slots, minus, minus_on, self.factor, self.wrap.map_or(N as u32, |k| k as u32))
    }

    /// Raw values scaled to [-1, 1] (clamped).
    pub fn scale(&self, raw: &[f32; N]) -> [f32; N] {
        let mut s = [0.0; N];
        for i in 0..N {
            s[i] = (2.0 * (raw[i] - self.lo[i]) / (self.hi[i] - self.lo[i]) - 1.0).clamp(-1.0, 1.0);
        }
        s
    }

    /// The scaling ranges in use.
    pub fn ranges(&self) -> Vec<[f32; 2]> {
        (0..N).map(|i| [self.lo[i], self.hi[i]]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scaling_clamps_and_wraps_heading() {
        let o = Observer { slots: [0; N], minus: [None; N], factor: [1.0; N], lo: [-1.0; N], hi: [1.0; N], wrap: Some(13) };
        let mut raw = [0.0; N];
        raw[0] = 0.5;
        raw[1] = 3.0;
        let s = o.scale(&raw);
        assert_eq!(s[0], 0.5);
        assert_eq!(s[1], 1.0);
        let names: Vec<_> = VARIABLES.iter().map(|v| v.name).collect();
        assert_eq!(names.len(), 16);
        assert_eq!(VARIABLES[13].name, "psi_deg");
        assert_eq!(paper_inputs().len(), N);
        assert!(variable("mach_err").is_some_and(|v| v.minus == Some("ftma/task/target-mach")));
    }
}
