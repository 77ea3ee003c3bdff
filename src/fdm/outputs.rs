//! Output-only built-ins: properties the fixed kernels publish (position in degrees and
//! geocentric terms, the visual reference point, the ECI velocity, ground track and flight
//! path, calibrated and equivalent airspeed, total air temperature, pilot accelerations)
//! that no fixed kernel of a frame reads back. An aircraft file may read them, and so may
//! anything outside the executor (the observer, `--record`, tests), but only between calls
//! of [`crate::fdm::cpu::Batch::run`].
//!
//! Each is written unconditionally and is a function of its own frame's state alone, so the
//! CPU executor computes a group only where it can be seen: on every frame when the model's
//! files read one of its slots ([`Outputs::every_frame`]), else on the last frame of a run.
//! After a run every slot holds the value computing it on every frame would have left.
//! (The WGSL twins compute every group every frame.)

use crate::fdm::ir::Model;
use crate::fdm::props::b;

/// Which groups of output-only built-ins a frame computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Outputs {
    /// [`POSITION`] (`eom::derived`).
    pub position: bool,
    /// [`ECI`] (`eci::velocities`).
    pub eci: bool,
    /// [`TRACK`] (`aux::auxiliary`).
    pub track: bool,
    /// [`FLIGHT_PATH`] (`aux::auxiliary`).
    pub flight_path: bool,
    /// [`AIRSPEEDS`] (`aux::auxiliary`).
    pub airspeeds: bool,
    /// [`PILOT`] (`aux::auxiliary`).
    pub pilot: bool,
}

/// Geodetic and geocentric position in radians and degrees, radii, the visual reference
/// point, altitude in metres and above ground in km.
pub const POSITION: &[u32] = &[
    b::LAT_GEOD_RAD,
    b::LAT_GEOD_DEG,
    b::LAT_GC_RAD,
    b::LAT_GC_DEG,
    b::LON_RAD,
    b::LON_DEG,
    b::RADIUS_FT,
    b::VRP_LAT_GC_DEG,
    b::VRP_LON_DEG,
    b::SEA_LEVEL_RADIUS,
    b::H_SL_M,
    b::GEOD_ALT_FT,
    b::H_AGL_KM,
];
/// The inertial velocity (the orbital elements read it: see [`Outputs::every_frame`]).
pub const ECI: &[u32] = &[b::ECI_VX, b::ECI_VY, b::ECI_VZ, b::ECI_VMAG];
/// The ground track.
pub const TRACK: &[u32] = &[b::PSI_GT_RAD];
/// Ground speed, NED speed and flight-path angle.
pub const FLIGHT_PATH: &[u32] = &[b::VG, b::NED_VEL_MAG, b::GAMMA_RAD, b::GAMMA_DEG];
/// Calibrated and equivalent airspeed, total air temperature.
pub const AIRSPEEDS: &[u32] = &[b::VC_FPS, b::VC_KTS, b::VE_FPS, b::VE_KTS, b::TAT_R, b::TAT_C];
/// Pilot accelerations and load factors.
pub const PILOT: &[u32] = &[b::A_PILOT_X, b::A_PILOT_Y, b::A_PILOT_Z, b::N_PILOT_X, b::N_PILOT_Y, b::N_PILOT_Z, b::NX, b::NY, b::NZ];

impl Outputs {
    /// Every group (a frame whose state is seen afterwards).
    pub const ALL: Outputs = Outputs { position: true, eci: true, track: true, flight_path: true, airspeeds: true, pilot: true };

    /// The groups `m` needs on every frame: those with a slot its files read, and the ECI
    /// velocity when it computes the orbital elements.
    pub fn every_frame(m: &Model) -> Outputs {
        let read = |slots: &[u32]| slots.iter().any(|&s| m.builtin_reads.get(s as usize).copied().unwrap_or(true));
        Outputs {
            position: read(POSITION),
            eci: m.orbital || read(ECI),
            track: read(TRACK),
            flight_path: read(FLIGHT_PATH),
            airspeeds: read(AIRSPEEDS),
            pilot: read(PILOT),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fdm::props::{Access, ACCESS};

    #[test]
    fn the_groups_are_computed_builtins_listed_once() {
        let all: Vec<u32> = [POSITION, ECI, TRACK, FLIGHT_PATH, AIRSPEEDS, PILOT].concat();
        for (k, s) in all.iter().enumerate() {
            assert_eq!(ACCESS[*s as usize], Access::Computed, "{s}");
            assert!(!all[..k].contains(s), "{s} twice");
        }
    }
}
