//! `<system>`, `<autopilot>` and `<flight_control>` content parsed: channels of components
//! (JSBSim FGFCSComponent family) into [`Component`]s; lowering is in [`super::lower`].
//!
//! `types` holds the parsed types; `channels` parses blocks and channels, `components`
//! each component, `conditions` a switch's tests, `sensors` the sensors, `values` parameter values.

mod channels;
mod components;
mod conditions;
mod sensors;
mod types;
mod values;

pub use channels::parse_block;
pub use types::*;
