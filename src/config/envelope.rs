//! The `[envelope]` section: training on start/target pairs drawn from ranges around each
//! training start (climbs and descents, accelerations and decelerations), and the held-out
//! grid of start/target pairs a trained policy is evaluated on.

use crate::error::Error;
use serde::{Deserialize, Serialize};

/// A training envelope (used with `learning.algorithm = "pqn"` and inputs that see the
/// targets: `observation.inputs` naming `h_err_ft`, `mach_err`, `h_target_ft` or
/// `mach_target`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EnvelopeConfig {
    /// Each exploring training flight flies to targets drawn around its start (default:
    /// false: every flight flies to the task's targets).
    pub enabled: bool,
    /// Target altitude minus the start's, drawn uniformly (ft; default: [−3000, 3000]).
    pub delta_altitude_ft: [f64; 2],
    /// Target Mach minus the start's, drawn uniformly (default: [−0.1, 0.1]).
    pub delta_mach: [f64; 2],
    /// The held-out grid, flown from the nominal start after training: target altitude
    /// minus the start's (ft; default: [−2000, −1000, 0, 1000, 2000]) ...
    pub grid_delta_altitude_ft: Vec<f64>,
    /// ... by target Mach minus the start's (default: [−0.05, 0, 0.05]): every pair of the
    /// two lists. Training draws are continuous, so no training flight flies a grid pair.
    pub grid_delta_mach: Vec<f64>,
}

impl Default for EnvelopeConfig {
    fn default() -> Self {
        EnvelopeConfig {
            enabled: false,
            delta_altitude_ft: [-3000.0, 3000.0],
            delta_mach: [-0.1, 0.1],
            grid_delta_altitude_ft: vec![-2000.0, -1000.0, 0.0, 1000.0, 2000.0],
            grid_delta_mach: vec![-0.05, 0.0, 0.05],
        }
    }
}

impl EnvelopeConfig {
    /// Checks the ranges; the error names the key.
    #[allow(clippy::neg_cmp_op_on_partial_ord, reason = "a negated comparison also rejects NaN")]
    pub fn validate(&self) -> Result<(), Error> {
        for (key, r) in [("envelope.delta_altitude_ft", self.delta_altitude_ft), ("envelope.delta_mach", self.delta_mach)] {
            if !(r[0] <= r[1] && r[0].is_finite() && r[1].is_finite()) {
                return Err(Error::invalid(key, format!("{r:?} is not a finite [low, high] range")));
            }
        }
        for (key, g) in
            [("envelope.grid_delta_altitude_ft", &self.grid_delta_altitude_ft), ("envelope.grid_delta_mach", &self.grid_delta_mach)]
        {
            if g.is_empty() || !g.iter().all(|v| v.is_finite()) {
                return Err(Error::invalid(key, format!("{g:?}: the grid needs at least one finite value")));
            }
        }
        Ok(())
    }

    /// The held-out grid's (Δ altitude ft, Δ Mach) pairs, altitude-major.
    pub fn grid(&self) -> Vec<[f64; 2]> {
        self.grid_delta_altitude_ft.iter().flat_map(|&dh| self.grid_delta_mach.iter().map(move |&dm| [dh, dm])).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_grid_is_fifteen_pairs_altitude_major() {
        let g = EnvelopeConfig::default().grid();
        assert_eq!(g.len(), 15);
        assert_eq!(g[0], [-2000.0, -0.05]);
        assert_eq!(g[1], [-2000.0, 0.0]);
        assert_eq!(g[14], [2000.0, 0.05]);
    }

    #[test]
    fn reversed_ranges_and_empty_grids_are_refused_by_name() {
        let c = EnvelopeConfig { delta_mach: [0.1, -0.1], ..Default::default() };
        assert!(c.validate().unwrap_err().to_string().contains("envelope.delta_mach"));
        let c = EnvelopeConfig { grid_delta_mach: vec![], ..Default::default() };
        assert!(c.validate().unwrap_err().to_string().contains("envelope.grid_delta_mach"));
        assert!(EnvelopeConfig::default().validate().is_ok());
    }
}
