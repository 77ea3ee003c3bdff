//! The parameters of the fixed physics a model carries: the aerodynamic axes, mass
//! balance (point masses), tanks, turbine engines with their thrusters, external forces and
//! the reference geometry. The kernels of `src/fdm` (and their WGSL twins) read these.

use super::engines::{Bldc, Electric, Piston, Propeller, Turboprop};
use super::rocket::Rocket;
use super::slot::Slot;

/// The frame an aerodynamic axis or external force is expressed in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Frame {
    Body,
    Stability,
    Wind,
    /// Local NED (external reactions only).
    Local,
    /// JSBSim's ECI frame (external reactions only; FGForce's Ti2b, see src/fdm/eci.rs).
    Inertial,
}

/// The force axis system of an `<aerodynamics>` section.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ForceAxes {
    /// DRAG, SIDE, LIFT: force = (-D, S, -L) in the wind frame.
    LiftDrag,
    /// X, Y, Z as given.
    BodyXyz,
    /// AXIAL, SIDE, NORMAL: force = (-A, S, -N).
    AxialNormal,
}

/// How the aerodynamic sums become body forces and moments.
#[derive(Debug, Clone, PartialEq)]
pub struct Aerodynamics {
    pub force_axes: ForceAxes,
    /// Sum slot of each force axis (in the order of `force_axes`).
    pub force: [Slot; 3],
    /// Frame of each force axis (the axis system's own frame unless `frame=` says otherwise).
    pub force_frame: [Frame; 3],
    /// Sum slot of ROLL, PITCH, YAW.
    pub moment: [Slot; 3],
    /// Frame of each moment axis (body unless `frame=` says otherwise).
    pub moment_frame: [Frame; 3],
    /// Angle-of-attack limits from `<alphalimits>` (rad), used by trim.
    pub alpha_limits: Option<[f32; 2]>,
    /// Stall hysteresis limits from `<hysteresis_limits>` (rad).
    pub hysteresis: Option<[f32; 2]>,
    /// The aerodynamic reference point's shift aft along the structural x axis, in mean
    /// chords (`<aero_ref_pt_shift_x>`; a constant 0 slot without one): the moment arm's
    /// body x is the reference point's less shift × `metrics/cbarw-ft`.
    pub rp_shift: Slot,
}

/// A point mass of `<mass_balance>`.
#[derive(Debug, Clone, PartialEq)]
pub struct PointMass {
    pub name: String,
    /// Weight slot (lbs; the property inertia/pointmass-weight-lbs[i]).
    pub weight: Slot,
    /// Location slots, structural frame (inches).
    pub location: [Slot; 3],
    /// Inertia of the mass about its own centre (slug*ft², body axes) from its `<form>`.
    pub own_inertia: [[f64; 3]; 3],
}

/// `<mass_balance>` compiled.
#[derive(Debug, Clone, PartialEq)]
pub struct MassBalance {
    /// Empty weight (lbs).
    pub empty_weight: f64,
    /// Empty-weight CG, structural frame (in).
    pub empty_cg: [f64; 3],
    /// Inertia matrix of the empty aircraft about its CG, body axes (slug*ft²), as JSBSim
    /// builds it from ixx..iyz and `negated_crossproduct_inertia`.
    pub base_inertia: [[f64; 3]; 3],
    pub point_masses: Vec<PointMass>,
}

/// A fuel (or oxidizer) tank.
#[derive(Debug, Clone, PartialEq)]
pub struct Tank {
    /// Contents slot (lbs; propulsion/tank[i]/contents-lbs).
    pub contents: Slot,
    /// Capacity (lbs).
    pub capacity: f32,
    /// Unusable fuel (lbs) that stays in the tank.
    pub unusable: f32,
    /// Location, structural frame (in).
    pub location: [f64; 3],
    /// Feed priority (0 = not fed from; 1 is highest).
    pub priority: u32,
    /// An OXIDIZER tank (only rockets draw from it; not in the total fuel), else FUEL.
    pub oxidizer: bool,
    /// The tank's own inertia about its centre, from its contents.
    pub inertia: TankInertia,
    /// propulsion/tank[i]/external-flow-rate-pps (lbs/s; positive fills, negative drains):
    /// a fuel system's transfer, applied after the engines draw.
    pub external_flow: Slot,
}

/// How a tank's own inertia follows its contents (JSBSim FGTank::CalculateInertias).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TankInertia {
    /// No `<radius>` and no grain: a point mass.
    None,
    /// A liquid with a `<radius>`: the "shrinking snowball", Ixx = Iyy = Izz = mass × `k`,
    /// k = inertia_factor × 0.4 × radius² (ft²).
    Snowball { k: f32 },
    /// A solid grain burning from its bore outward: outer radius² (in²), length (in), and
    /// the grain's density (slug/in³, the full grain's mass over its volume).
    Cylindrical { r2: f32, length: f32, density: f32 },
    /// A solid grain burning from its end: radius² (in²) and density (slug/in³).
    EndBurning { r2: f32, density: f32 },
}

/// Parameters of a `turbine_engine` (JSBSim FGTurbine); units as in JSBSim (lbf, %, pph).
#[derive(Debug, Clone, PartialEq)]
pub struct TurbineParams {
    pub mil_thrust: f32,
    pub max_thrust: f32,
    pub bypass_ratio: f32,
    pub bleed: f32,
    pub tsfc: f32,
    pub atsfc: f32,
    pub idle_n1: f32,
    pub idle_n2: f32,
    pub max_n1: f32,
    pub max_n2: f32,
    pub augmented: bool,
    pub aug_method: u32,
    pub injected: bool,
    pub injection_time: f32,
    pub injection_n1_inc: f32,
    pub injection_n2_inc: f32,
    pub disable_windmill: bool,
    /// Idle fuel flow, MilThrust^0.2·107 (pph).
    pub idle_fuel_flow: f32,
    /// Slots of the engine's table functions, when given.
    pub idle_thrust_fn: Option<Slot>,
    pub mil_thrust_fn: Option<Slot>,
    pub aug_thrust_fn: Option<Slot>,
    pub injection_fn: Option<Slot>,
    pub n1_spool_up_fn: Option<Slot>,
    pub n1_spool_down_fn: Option<Slot>,
    pub n2_spool_up_fn: Option<Slot>,
    pub n2_spool_down_fn: Option<Slot>,
    /// `tsfc`/`atsfc` given as functions (then used as is, without the N2/temperature law).
    pub tsfc_fn: Option<Slot>,
    pub atsfc_fn: Option<Slot>,
}

/// Per-engine state and output slots.
#[derive(Debug, Clone, PartialEq)]
pub struct EngineSlots {
    pub thrust: Slot,
    pub n1: Slot,
    pub n2: Slot,
    pub fuel_flow_pph: Slot,
    pub fuel_flow_pps: Slot,
    pub fuel_used: Slot,
    pub running: Slot,
    pub starved: Slot,
    pub augmentation: Slot,
    pub injection_cmd: Slot,
    pub injection_timer: Slot,
    pub epr: Slot,
    pub cutoff: Slot,
    pub starter: Slot,
    /// 1 after the first frame with dt > 0 following a trim (JSBSim snaps the spools then).
    pub spooled: Slot,
    pub throttle_cmd: Slot,
    pub throttle_pos: Slot,
    pub reverser_angle: Slot,
    pub pitch_angle: Slot,
    pub yaw_angle: Slot,
}

/// A thruster: `direct` (the engine's thrust along its axis) or a propeller.
#[derive(Debug, Clone, PartialEq)]
pub struct Thruster {
    /// Location, structural frame (in).
    pub location: [f64; 3],
    /// Orientation roll, pitch, yaw (rad), the initial values of the angle slots.
    pub orient: [f64; 3],
    /// The propeller, when the thruster is one (else `direct`).
    pub propeller: Option<Propeller>,
}

/// What kind of engine: its parameters (and a piston's own slots).
#[derive(Debug, Clone, PartialEq)]
pub enum EngineKind {
    Turbine(TurbineParams),
    Piston(Piston),
    Turboprop(Turboprop),
    Rocket(Rocket),
    Electric(Electric),
    Bldc(Bldc),
}

/// An engine with its thruster and feed tanks.
#[derive(Debug, Clone, PartialEq)]
pub struct Engine {
    pub name: String,
    pub kind: EngineKind,
    pub thruster: Thruster,
    pub feeds: Vec<u32>,
    pub slots: EngineSlots,
}

/// What an external reaction applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExternalKind {
    /// A force (lbs) at a location; it also moves the CG's moment by r × F.
    Force,
    /// A pure moment (lbs·ft) about the CG.
    Moment,
}

/// An `<external_reactions>` force or moment (FGExternalForce): the magnitude slot times the
/// direction slots, turned from its frame into body axes; a force acts at a location.
#[derive(Debug, Clone, PartialEq)]
pub struct ExternalForce {
    pub name: String,
    pub kind: ExternalKind,
    pub frame: Frame,
    /// Location slots, structural frame (in): a force's `external_reactions/NAME/location-x-in`,
    /// `-y-in`, `-z-in` (read and written at run time, as in JSBSim), starting at the file's
    /// `<location>`; a moment's are internal and zero (it acts about the CG).
    pub location: [Slot; 3],
    /// Direction slots, used as they are (JSBSim normalises the file's direction once, at
    /// load; a value written later is taken unnormalised).
    pub direction: [Slot; 3],
    /// Magnitude (lbs for a force, lbs·ft for a moment): a property, or the internal slot the
    /// magnitude function writes in the aerodynamics phase.
    pub magnitude: Slot,
}

/// Reference geometry from `<metrics>` (ft, ft²; locations in structural inches; all zero
/// by default, as when an aircraft has no `<metrics>`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Metrics {
    pub wing_area: f64,
    pub wing_span: f64,
    pub chord: f64,
    pub wing_incidence: f64,
    pub htail_area: f64,
    pub htail_arm: f64,
    pub vtail_area: f64,
    pub vtail_arm: f64,
    pub aero_rp: [f64; 3],
    pub eyepoint: [f64; 3],
    pub vrp: [f64; 3],
}

impl Engine {
    /// The turbine's parameters, when the engine is a turbine.
    pub fn turbine(&self) -> Option<&TurbineParams> {
        match &self.kind {
            EngineKind::Turbine(t) => Some(t),
            EngineKind::Piston(_) | EngineKind::Turboprop(_) | EngineKind::Rocket(_) | EngineKind::Electric(_) | EngineKind::Bldc(_) => {
                None
            }
        }
    }
}
