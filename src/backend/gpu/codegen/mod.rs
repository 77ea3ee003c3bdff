//! WGSL generated from the model IR: a prelude of constants (built-in slot indices, the
//! physics constants as Rust computes them, the aircraft's engines, aerodynamic axes and the
//! task), one WGSL statement per IR op (`fcs_ops`, `propulsion_ops`, `aero_ops`), the
//! per-aircraft loops of mass balance, propulsion and external forces, then the fixed
//! shaders of `shaders/`. Axes, table values and kinematic detents go into the model buffer
//! `M`; their offsets and every constant slot are inlined.
//!
//! This file is [`generate`], the list of fixed shaders and the generator's state; the
//! prelude constants are in `prelude`, the literals in `literals`, the op statements in
//! `ops`, the per-aircraft loops in `kernels` and the task in `task`.

mod kernels;
mod literals;
mod ops;
mod prelude;
mod task;

#[cfg(test)]
pub use prelude::physics_constants;
pub use task::TaskSpec;

use crate::error::Error;
use crate::fdm::ir::Model;
use std::fmt::Write;

/// The fixed shaders, in the order they are concatenated (names as in `shaders/`).
pub const FIXED: &[(&str, &str)] = &[
    ("common.wgsl", include_str!("../../../../shaders/common.wgsl")),
    ("rng.wgsl", include_str!("../../../../shaders/rng.wgsl")),
    ("atmosphere.wgsl", include_str!("../../../../shaders/atmosphere.wgsl")),
    ("earth.wgsl", include_str!("../../../../shaders/earth.wgsl")),
    ("eom.wgsl", include_str!("../../../../shaders/eom.wgsl")),
    ("aux.wgsl", include_str!("../../../../shaders/aux.wgsl")),
    ("mass.wgsl", include_str!("../../../../shaders/mass.wgsl")),
    ("turbine.wgsl", include_str!("../../../../shaders/turbine.wgsl")),
    ("forces.wgsl", include_str!("../../../../shaders/forces.wgsl")),
    ("tables.wgsl", include_str!("../../../../shaders/tables.wgsl")),
    ("ops.wgsl", include_str!("../../../../shaders/ops.wgsl")),
    ("ops_scalar.wgsl", include_str!("../../../../shaders/ops_scalar.wgsl")),
    ("ops_limits.wgsl", include_str!("../../../../shaders/ops_limits.wgsl")),
    ("ops_filters.wgsl", include_str!("../../../../shaders/ops_filters.wgsl")),
    ("ops_navigation.wgsl", include_str!("../../../../shaders/ops_navigation.wgsl")),
    ("ops_select.wgsl", include_str!("../../../../shaders/ops_select.wgsl")),
    ("network.wgsl", include_str!("../../../../shaders/network.wgsl")),
    ("policy.wgsl", include_str!("../../../../shaders/policy.wgsl")),
    ("observation.wgsl", include_str!("../../../../shaders/observation.wgsl")),
    ("cost.wgsl", include_str!("../../../../shaders/cost.wgsl")),
    ("termination.wgsl", include_str!("../../../../shaders/termination.wgsl")),
    ("rollout.wgsl", include_str!("../../../../shaders/rollout.wgsl")),
];

/// A generated shader and its model buffer.
#[derive(Debug, Clone)]
pub struct Generated {
    pub source: String,
    /// Contents of the model buffer M (never empty).
    pub data: Vec<f32>,
    /// Ops emitted.
    pub ops: usize,
}

/// The generator's state: the text so far, the model buffer, the ops emitted and each
/// axis's (offset, length) in the buffer.
struct Gen<'a> {
    m: &'a Model,
    out: String,
    data: Vec<f32>,
    ops: usize,
    axis_off: Vec<(u32, u32)>,
}

/// Generates the whole shader for `model` and `task`.
pub fn generate(model: &Model, task: &TaskSpec) -> Result<Generated, Error> {
    let mut gen = Gen { m: model, out: String::new(), data: Vec::new(), ops: 0, axis_off: Vec::new() };
    prelude::fixed_prelude(&mut gen.out);
    prelude::model_prelude(&mut gen.out, model);
    prelude::task_prelude(&mut gen.out, task);
    for axis in &model.axes {
        let off = gen.push_data(axis);
        gen.axis_off.push((off, axis.len() as u32));
    }
    gen.out.push('\n');
    gen.engines();
    gen.mass_balance();
    gen.external();
    gen.ops_fn("fcs_ops", &model.fcs)?;
    gen.ops_fn("propulsion_ops", &model.propulsion_fns)?;
    gen.ops_fn("aero_ops", &model.aero_fns)?;
    let mut source = gen.out;
    for (name, text) in FIXED {
        let _ = writeln!(source, "// ---- shaders/{name} ----");
        source.push_str(text);
        source.push('\n');
    }
    let mut data = gen.data;
    if data.is_empty() {
        data.push(0.0);
    }
    Ok(Generated { source, data, ops: gen.ops })
}
