//! What a dedicated sensor measures ([`super::Op::Measure`]): one axis of a body vector in
//! the sensor's frame (JSBSim FGAccelerometer, FGGyro, FGMagnetometer with
//! FGSensorOrientation), before the degradations of [`super::Sensor`].

use super::slot::Slot;

/// The names of the slots that hold the Earth's magnetic field at the start (nT; north,
/// east, down), set by [`crate::fdm::magnetic::set_field`].
pub const MAG_FIELD: [&str; 3] = ["ftma/sensors/mag-north-nt", "ftma/sensors/mag-east-nt", "ftma/sensors/mag-down-nt"];

/// The body vector a sensor measures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Measured {
    /// Specific force (ft/s²) at `location` (structural frame, in): last frame's body
    /// acceleration plus ω̇ × r + ω × (ω × r), r the location less the CG in body ft.
    Accel { location: [f32; 3] },
    /// Inertial body rates (rad/s).
    Gyro,
    /// The Earth's magnetic field (nT) of the slots `field` (north, east, down), in body axes.
    Mag { field: [Slot; 3] },
}

/// Writes `row · v` to `out`, v the measured body vector, `row` the sensor axis in body
/// axes (a row of the body-to-sensor matrix, unitless).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measure {
    /// The slot written.
    pub out: Slot,
    /// What is measured.
    pub what: Measured,
    /// The sensor axis in body axes.
    pub row: [f32; 3],
}
