//! Flight dynamics: JSBSim aircraft files compiled to a model IR ([`ir`], [`jsbsim`]) and
//! flown by the batched CPU executor ([`cpu`]) with JSBSim's physics: the standard
//! atmosphere, WGS-84/J2 Earth, equations of motion, turbine engines, mass balance; plus
//! initial conditions, trim, the one trimmed-start sequence ([`start`]) and the inputs a
//! user writes (property names to slots, controls schedules: [`inputs`]).

pub mod atmosphere;
pub mod aux;
pub mod buoyancy;
pub mod cosine_gust;
pub mod cpu;
pub mod earth;
pub mod eci;
pub mod eom;
pub mod forces;
pub mod ic;
pub mod inputs;
pub mod ir;
pub mod jsbsim;
pub mod lane;
pub mod magnetic;
pub mod mass;
pub mod orbit;
pub mod outputs;
pub mod piston;
pub mod prop_drive;
pub mod propeller;
pub mod props;
pub mod propulsion;
pub mod rocket;
pub mod start;
pub mod state_copy;
pub mod trim;
pub mod turbine;
pub mod turboprop;
pub mod winds;
