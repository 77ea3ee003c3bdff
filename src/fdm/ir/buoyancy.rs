//! Buoyant forces (FGBuoyantForces): gas cells and their ballonets as the fixed kernel
//! `fdm::buoyancy` (and its WGSL twin) reads them: each envelope's constants and the slots of
//! its state, and the gas totals that the next frame's mass balance adds (FGMassBalance's
//! `in.GasMass`, `in.GasMoment`, `in.GasInertia`).

use super::ops::Op;
use super::slot::Slot;

/// An envelope's shape and valving (FGGasCell and FGBallonet alike).
#[derive(Debug, Clone, PartialEq)]
pub struct Envelope {
    /// Structural location (in).
    pub location: [f64; 3],
    /// Radii (ft), x, y, z; zero where absent.
    pub radius: [f64; 3],
    /// Widths (ft), x, y, z; zero where absent.
    pub width: [f64; 3],
    /// Maximum volume (ft³): an ellipsoid, an x-extruded cylinder, or JSBSim's sum formula.
    pub max_volume: f64,
    /// Relief pressure above ambient (psf).
    pub max_overpressure: f64,
    /// Valve coefficient (ft⁴·s/slug).
    pub valve_coefficient: f64,
}

impl Envelope {
    /// The shape JSBSim's inertia formulas know: 1 an ellipsoid, 2 an x-extruded cylinder,
    /// 0 any other (a point mass).
    pub fn shape(&self) -> u32 {
        let (r, w) = (self.radius, self.width);
        if r.iter().all(|v| *v != 0.0) && w.iter().all(|v| *v == 0.0) {
            1
        } else if r[0] == 0.0 && r[1] != 0.0 && r[2] != 0.0 && w[0] != 0.0 && w[1] == 0.0 && w[2] == 0.0 {
            2
        } else {
            0
        }
    }

    /// The own inertia per slug of contents (slug·ft² per slug), Ixx, Iyy, Izz.
    pub fn unit_inertia(&self) -> [f64; 3] {
        let ([rx, ry, rz], w) = (self.radius, self.width);
        match self.shape() {
            1 => [0.2 * (ry * ry + rz * rz), 0.2 * (rx * rx + rz * rz), 0.2 * (rx * rx + ry * ry)],
            2 => {
                let a = 0.25 * ry * rz + w[0] * w[0] / 12.0;
                [0.5 * ry * rz, a, a]
            }
            _ => [0.0; 3],
        }
    }
}

/// The state slots of an envelope (`buoyant_forces/gas-cell[i]/...` or
/// `.../ballonet[j]/...`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnvelopeSlots {
    /// `temp-R` (°R).
    pub temp: Slot,
    /// `pressure-psf`.
    pub pressure: Slot,
    /// `volume-ft3`.
    pub volume: Slot,
    /// `contents-mol`.
    pub contents: Slot,
    /// `valve_open` (0..1 or more; written by the aircraft's systems).
    pub valve_open: Slot,
    /// The ideal volume change of the last update (ft³), internal.
    pub dvolume: Slot,
    /// Temperature (°R) and pressure (psf) before this frame's update, internal (kept
    /// between the two halves of the update).
    pub old_temp: Slot,
    pub old_pressure: Slot,
    /// The sum of the `<heat>` functions (lbs·ft/s), written by aerodynamics-phase ops;
    /// None without heat functions.
    pub heat: Option<Slot>,
}

/// A ballonet (air) inside a gas cell.
#[derive(Debug, Clone, PartialEq)]
pub struct Ballonet {
    pub envelope: Envelope,
    pub slots: EnvelopeSlots,
    /// Last update's heat flow dU (lbs·ft/s), internal; the parent reads it a frame late.
    pub heat_flow: Slot,
    /// The blower input (ft³/s), written by aerodynamics-phase ops.
    pub blower: Option<Slot>,
}

/// A gas cell.
#[derive(Debug, Clone, PartialEq)]
pub struct GasCell {
    /// Molar mass (slug/mol).
    pub molar_mass: f64,
    /// Specific heat at constant volume over R (JSBSim's `Cv_gas`).
    pub cv: f64,
    pub envelope: Envelope,
    pub slots: EnvelopeSlots,
    /// `buoyancy-lbs` (gross lift).
    pub buoyancy: Slot,
    pub ballonets: Vec<Ballonet>,
}

/// The gas totals the mass balance reads (last frame's, as JSBSim's LoadInputs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GasTotals {
    /// Gas and ballonet air mass (slug).
    pub mass: Slot,
    /// Mass moment (lbs·in, structural).
    pub moment: [Slot; 3],
    /// Inertia about the CG (slug·ft²): xx, yy, zz, then the products xy, xz, yz.
    pub inertia: [Slot; 6],
}

/// Every gas cell of an aircraft.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Buoyancy {
    pub cells: Vec<GasCell>,
    /// None when the aircraft has no gas cell.
    pub totals: Option<GasTotals>,
    /// The ballonets' heat and blower functions, run between the two halves of the update.
    pub ballonet_fns: Vec<Op>,
}

/// JSBSim's gas constant (lbs·ft/(mol·°R)).
pub const R_GAS: f64 = 3.4071;
/// Molar mass of air (slug/mol).
pub const M_AIR: f64 = 0.0019186;
/// Molar mass of hydrogen (slug/mol).
pub const M_HYDROGEN: f64 = 0.00013841;
/// Molar mass of helium (slug/mol).
pub const M_HELIUM: f64 = 0.00027409;
/// Air's Cv over R (FGBallonet's `Cv_air`).
pub const CV_AIR: f64 = 2.5;
/// JSBSim's slugs to pounds.
pub const SLUG_TO_LB: f64 = 32.174049;
