//! The model IR: one aircraft compiled into flat, data-only form.
//!
//! An instance's whole state is a vector of `f32` slots. The first [`b::COUNT`] slots are
//! the built-in properties of [`crate::fdm::props`]; the aircraft's own properties, component
//! states, constants and temporaries follow. The program is a few flat lists of [`Op`]s (no
//! trait objects): the CPU executor interprets each op over a batch of instances, and the GPU
//! backend emits one WGSL statement per op. The fixed physics (atmosphere, equations of
//! motion, turbine, mass balance, force assembly) reads the parameter structs of
//! [`aircraft`].
//!
//! This file holds the tables and [`Model`] (the slot type is `slot`); [`ops`] the [`Op`] enum and its
//! stateless op structs; [`filters`] the stateful components; [`measure`] what a dedicated sensor measures. Everything is re-exported
//! here, so `crate::fdm::ir::{Op, Pid, Model, ...}` is the one path to use.

pub mod aircraft;
pub mod buoyancy;
pub mod engines;
pub mod filters;
pub mod measure;
pub mod ops;
pub mod rocket;
mod slot;

pub use aircraft::*;
pub use buoyancy::{Ballonet, Buoyancy, Envelope, EnvelopeSlots, GasCell, GasTotals};
pub use engines::*;
pub use filters::*;
pub use measure::{Measure, Measured as MeasuredVector, MAG_FIELD};
pub use ops::*;
pub use rocket::*;
pub use slot::Slot;

use crate::fdm::props::b;

/// Where an input lies on a breakpoint axis: the slots a [`Op::Locate`] wrote.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Located {
    pub index: Slot,
    pub frac: Slot,
}

/// A lookup table: linear in each dimension and clamped at the ends (JSBSim FGTable). The
/// inputs are located on their axes ([`Model::axes`]) by `Locate` ops before the lookup.
#[derive(Debug, Clone, PartialEq)]
pub enum Table {
    /// One input.
    D1 { row: Located, values: Vec<f32> },
    /// Row and column inputs; `data` is row-major, `rows × cols`.
    D2 { row: Located, col: Located, cols: u32, data: Vec<f32> },
    /// A third input selects (and blends) 2-D sub-tables at ascending breakpoints.
    D3 { page: Located, pages: Vec<Table> },
}

/// Per-slot description.
#[derive(Debug, Clone, PartialEq)]
pub struct SlotInfo {
    /// Property name (canonical), or an internal description.
    pub name: String,
    /// Value at load.
    pub init: f32,
    /// A property that controls files and `--record` may address.
    pub public: bool,
    /// A constant (never written after load).
    pub constant: bool,
}

/// One aircraft compiled.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// The aircraft's name (`fdm_config name`).
    pub name: String,
    /// The main file and every engine and system file read.
    pub files: Vec<std::path::PathBuf>,
    pub slots: Vec<SlotInfo>,
    /// Breakpoint axes (ascending keys), shared by tables with the same keys.
    pub axes: Vec<Vec<f32>>,
    pub tables: Vec<Table>,
    /// Systems, autopilot and flight_control channels, in JSBSim's order.
    pub fcs: Vec<Op>,
    /// Functions run by Propulsion before the engines (engine table functions).
    pub propulsion_fns: Vec<Op>,
    /// Aerodynamic functions (pre-functions, then each axis).
    pub aero_fns: Vec<Op>,
    pub aero: Aerodynamics,
    pub mass: MassBalance,
    pub metrics: Metrics,
    pub engines: Vec<Engine>,
    pub tanks: Vec<Tank>,
    pub external: Vec<ExternalForce>,
    /// Gas cells (FGBuoyantForces).
    pub buoyancy: Buoyancy,
    /// Sections read but not simulated (e.g. ground reactions), for the user.
    pub notes: Vec<String>,
    /// The model reads an `orbital/*` property, so the frame computes the orbital elements.
    pub orbital: bool,
    /// For each built-in slot, whether the aircraft's files read it (a function, a
    /// component's input or test, an engine's or thruster's table): the CPU executor
    /// computes the output-only built-ins a model reads on every frame
    /// ([`crate::fdm::outputs`]).
    pub builtin_reads: Vec<bool>,
}

impl Model {
    /// Number of slots per instance.
    pub fn n_slots(&self) -> usize {
        self.slots.len()
    }

    /// The slot of a public property, by name (canonical form accepted).
    pub fn slot(&self, name: &str) -> Option<Slot> {
        let c = crate::fdm::props::canonical(name);
        self.slots.iter().position(|s| s.public && s.name == c).map(|i| i as Slot)
    }

    /// Initial values of all slots (one instance).
    pub fn initial_state(&self) -> Vec<f32> {
        self.slots.iter().map(|s| s.init).collect()
    }

    /// Every slot the fixed kernels read or write through model parameters (engines, tanks,
    /// point masses, external forces, aerodynamic sums), besides the built-ins.
    pub fn kernel_slots(&self) -> Vec<Slot> {
        let mut v: Vec<Slot> = Vec::new();
        v.extend(self.aero.force);
        v.extend(self.aero.moment);
        for pm in &self.mass.point_masses {
            v.push(pm.weight);
            v.extend(pm.location);
        }
        v.extend(self.tanks.iter().flat_map(|t| [t.contents, t.external_flow]));
        for x in &self.external {
            v.push(x.magnitude);
            v.extend(x.direction);
        }
        for c in &self.buoyancy.cells {
            v.push(c.buoyancy);
            let envs = std::iter::once((&c.slots, None, None)).chain(c.ballonets.iter().map(|b| (&b.slots, Some(b.heat_flow), b.blower)));
            for (s, flow, blower) in envs {
                v.extend([s.temp, s.pressure, s.volume, s.contents, s.valve_open, s.dvolume, s.old_temp, s.old_pressure]);
                v.extend(s.heat.into_iter().chain(flow).chain(blower));
            }
        }
        if let Some(t) = &self.buoyancy.totals {
            v.push(t.mass);
            v.extend(t.moment);
            v.extend(t.inertia);
        }
        for e in &self.engines {
            let s = &e.slots;
            v.extend([
                s.thrust,
                s.n1,
                s.n2,
                s.fuel_flow_pph,
                s.fuel_flow_pps,
                s.fuel_used,
                s.running,
                s.starved,
                s.augmentation,
                s.injection_cmd,
                s.injection_timer,
                s.epr,
                s.cutoff,
                s.starter,
                s.spooled,
                s.throttle_cmd,
                s.throttle_pos,
                s.reverser_angle,
                s.pitch_angle,
                s.yaw_angle,
            ]);
            if let Some(t) = e.turbine() {
                v.extend(
                    [
                        t.idle_thrust_fn,
                        t.mil_thrust_fn,
                        t.aug_thrust_fn,
                        t.injection_fn,
                        t.n1_spool_up_fn,
                        t.n1_spool_down_fn,
                        t.n2_spool_up_fn,
                        t.n2_spool_down_fn,
                        t.tsfc_fn,
                        t.atsfc_fn,
                    ]
                    .into_iter()
                    .flatten(),
                );
            }
            if let EngineKind::Piston(p) = &e.kind {
                let s = &p.s;
                v.extend([
                    s.map_pa,
                    s.map_inhg,
                    s.tmap,
                    s.power_hp,
                    s.magnetos,
                    s.mixture_cmd,
                    s.mixture_pos,
                    s.starter_gain,
                    s.boost_speed,
                    s.v_dot_air,
                ]);
            }
            if let EngineKind::Turboprop(t) = &e.kind {
                let s = &t.s;
                v.extend([
                    s.phase,
                    s.cutoff,
                    s.reversed,
                    s.power_hp,
                    s.start_time,
                    s.old_throttle,
                    s.ielu_intervent,
                    s.combustion_efficiency,
                    t.p.power_vc,
                ]);
            }
            if let EngineKind::Rocket(r) = &e.kind {
                v.extend(r.s.all());
            }
            if let EngineKind::Electric(el) = &e.kind {
                v.push(el.power_hp);
            }
            if let EngineKind::Bldc(m) = &e.kind {
                v.extend([m.power_hp, m.current]);
            }
            if let Some(p) = &e.thruster.propeller {
                let s = &p.s;
                v.extend([
                    s.rpm,
                    s.engine_rpm,
                    s.advance_ratio,
                    s.blade_angle,
                    s.thrust_coefficient,
                    s.helical_tip_mach,
                    s.induced_velocity,
                    s.power_required,
                    s.torque,
                    s.advance_cmd,
                    s.advance_pos,
                    s.feather_cmd,
                    s.feather_pos,
                ]);
            }
        }
        v
    }

    /// The (command, position) slot pairs FGFCS copies before the channels run: each
    /// engine's throttle, a piston's mixture, a propeller's advance and feather.
    pub fn engine_command_pairs(&self) -> impl Iterator<Item = (Slot, Slot)> + '_ {
        self.engines.iter().flat_map(|e| {
            let mixture = match &e.kind {
                EngineKind::Piston(p) => Some((p.s.mixture_cmd, p.s.mixture_pos)),
                _ => None,
            };
            let prop = e.thruster.propeller.as_ref().map(|p| [(p.s.advance_cmd, p.s.advance_pos), (p.s.feather_cmd, p.s.feather_pos)]);
            std::iter::once((e.slots.throttle_cmd, e.slots.throttle_pos)).chain(mixture).chain(prop.into_iter().flatten())
        })
    }

    /// All ops in execution order (FCS, propulsion functions, aerodynamics functions).
    pub fn all_ops(&self) -> impl Iterator<Item = &Op> {
        self.fcs.iter().chain(self.propulsion_fns.iter()).chain(self.aero_fns.iter())
    }
}

/// Slots every model has at fixed places.
pub const BUILTIN_SLOTS: u32 = b::COUNT;
