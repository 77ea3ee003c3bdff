//! The rocket engine a model carries (JSBSim FGRocket with its FGNozzle): liquid (throttled
//! propellant flow times the specific impulse) or solid (vacuum thrust from a table of the
//! propellant burned), the nozzle's exit area, and the slots of its state and properties.
//! Units as JSBSim: lbf, lbs/s, s, ft².

use super::engines::KernelTable;
use super::slot::Slot;

/// A `<rocket_engine>` and its `<nozzle>`.
#[derive(Debug, Clone, PartialEq)]
pub struct RocketParams {
    /// Below this throttle position a liquid rocket flames out (default 0).
    pub min_throttle: f32,
    /// Throttle of the trim's full setting (default 1).
    pub max_throttle: f32,
    /// Fuel plus oxidizer flow at full throttle (lbs/s; `slfuelflowmax` + `sloxiflowmax`, or
    /// `propflowmax`).
    pub prop_flow_max: f32,
    /// Sine ramp of a solid motor's thrust over its first seconds (s; 0 = none).
    pub buildup_time: f32,
    /// A solid motor's vacuum thrust (lbf) against the propellant burned (lbs); `None` for a
    /// liquid rocket.
    pub thrust_table: Option<KernelTable>,
    /// The nozzle's exit area (ft²): thrust = vacuum thrust − ambient pressure × area.
    pub nozzle_area: f32,
}

/// A rocket's state and property slots.
#[derive(Debug, Clone, PartialEq)]
pub struct RocketSlots {
    /// propulsion/engine[i]/isp (s; a liquid rocket's is writable).
    pub isp: Slot,
    /// propulsion/engine[i]/mixture-ratio (oxidizer/fuel; writable).
    pub mixture_ratio: Slot,
    /// propulsion/engine[i]/vacuum-thrust_lbs.
    pub vacuum_thrust: Slot,
    /// propulsion/engine[i]/total-impulse and total-vac-impulse (lbf·s).
    pub total_impulse: Slot,
    pub total_vac_impulse: Slot,
    /// propulsion/engine[i]/oxi-flow-rate-pps.
    pub oxi_flow_rate: Slot,
    /// propulsion/engine[i]/thrust-variation_pct and total-isp-variation_pct (fractions;
    /// solid motors).
    pub thrust_variation: Slot,
    pub total_isp_variation: Slot,
    /// Fuel and oxidizer drawn in the last frame that drew (lbs): the next frame's flow.
    pub fuel_expended: Slot,
    pub oxi_expended: Slot,
    /// Propellant burned since the start (lbs; a solid motor's table input).
    pub total_expended: Slot,
    /// Burn time of a solid motor (s).
    pub burn_time: Slot,
    /// The throttle the flow follows (0 when flamed out).
    pub pct_power: Slot,
}

/// A rocket engine: parameters and slots.
#[derive(Debug, Clone, PartialEq)]
pub struct Rocket {
    pub p: RocketParams,
    pub s: RocketSlots,
}

impl RocketSlots {
    /// Every slot, for the kernels' slot list.
    pub fn all(&self) -> [Slot; 13] {
        [
            self.isp,
            self.mixture_ratio,
            self.vacuum_thrust,
            self.total_impulse,
            self.total_vac_impulse,
            self.oxi_flow_rate,
            self.thrust_variation,
            self.total_isp_variation,
            self.fuel_expended,
            self.oxi_expended,
            self.total_expended,
            self.burn_time,
            self.pct_power,
        ]
    }
}
