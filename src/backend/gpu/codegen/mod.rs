//! WGSL generated from the model IR: a prelude of constants (built-in slot indices, the
//! physics constants as Rust computes them, the aircraft's engines, aerodynamic axes and the
//! task), one WGSL statement per IR op (`fcs_ops`, `propulsion_ops`, `aero_ops`), the
//! per-aircraft loops of mass balance, propulsion and external forces, then the fixed
//! shaders of `shaders/`. Axes, table values and kinematic detents go into the model buffer
//! `M`; their offsets and every constant slot are inlined.
//!
//! That module addresses every slot on the state buffer (`g(s)`, `put(s, v)`: the `slots`
//! generator). The `registers` generator (the default, [`registers`]) rewrites it so that
//! the lane's slots are private variables, loaded and stored once per dispatch.
//!
//! This file is [`generate`], the list of fixed shaders and the generator's state; the
//! prelude constants are in `prelude`, the literals in `literals`, the op statements in
//! `ops`, the per-aircraft loops in `kernels` and the task in `task`.

mod buoyancy;
mod kernels;
mod literals;
mod ops;
mod prelude;
mod propellers;
pub mod registers;
mod rockets;
mod task;

#[cfg(test)]
pub use prelude::physics_constants;
pub use task::TaskSpec;

use crate::backend::Codegen;
use crate::error::Error;
use crate::fdm::ir::{Model, Op};
pub use registers::{Figures, Keep};
use std::collections::BTreeSet;
use std::fmt::Write;

/// The fixed shaders, in the order they are concatenated (names as in `shaders/`).
pub const FIXED: &[(&str, &str)] = &[
    ("common.wgsl", include_str!("../../../../shaders/common.wgsl")),
    ("rng.wgsl", include_str!("../../../../shaders/rng.wgsl")),
    ("atmosphere.wgsl", include_str!("../../../../shaders/atmosphere.wgsl")),
    ("earth.wgsl", include_str!("../../../../shaders/earth.wgsl")),
    ("eci.wgsl", include_str!("../../../../shaders/eci.wgsl")),
    ("eom.wgsl", include_str!("../../../../shaders/eom.wgsl")),
    ("aux.wgsl", include_str!("../../../../shaders/aux.wgsl")),
    ("mass.wgsl", include_str!("../../../../shaders/mass.wgsl")),
    ("turbine.wgsl", include_str!("../../../../shaders/turbine.wgsl")),
    ("propeller.wgsl", include_str!("../../../../shaders/propeller.wgsl")),
    ("winds.wgsl", include_str!("../../../../shaders/winds.wgsl")),
    ("forces.wgsl", include_str!("../../../../shaders/forces.wgsl")),
    ("tables.wgsl", include_str!("../../../../shaders/tables.wgsl")),
    ("ops.wgsl", include_str!("../../../../shaders/ops.wgsl")),
    ("ops_scalar.wgsl", include_str!("../../../../shaders/ops_scalar.wgsl")),
    ("ops_limits.wgsl", include_str!("../../../../shaders/ops_limits.wgsl")),
    ("ops_filters.wgsl", include_str!("../../../../shaders/ops_filters.wgsl")),
    ("ops_navigation.wgsl", include_str!("../../../../shaders/ops_navigation.wgsl")),
    ("ops_measure.wgsl", include_str!("../../../../shaders/ops_measure.wgsl")),
    ("ops_select.wgsl", include_str!("../../../../shaders/ops_select.wgsl")),
    ("network.wgsl", include_str!("../../../../shaders/network.wgsl")),
    ("policy.wgsl", include_str!("../../../../shaders/policy.wgsl")),
    ("observation.wgsl", include_str!("../../../../shaders/observation.wgsl")),
    ("cost.wgsl", include_str!("../../../../shaders/cost.wgsl")),
    ("termination.wgsl", include_str!("../../../../shaders/termination.wgsl")),
    ("rollout.wgsl", include_str!("../../../../shaders/rollout.wgsl")),
];

/// How to generate a kernel module.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct KernelOptions {
    pub codegen: Codegen,
    /// The slots `frames_main` records (`ftma fly`): the register generator inlines them,
    /// so a batch records only these (None: it records nothing).
    pub recorded: Option<Vec<u32>>,
    /// Which slots a dispatch stores back (register generator).
    pub keep: Keep,
}

impl Default for KernelOptions {
    /// The process-wide generator, nothing recorded, every written slot stored.
    fn default() -> Self {
        KernelOptions { codegen: Codegen::current(), recorded: None, keep: Keep::All }
    }
}

impl KernelOptions {
    /// A kernel that only flies (bench fdm): the host reads the divergence flag and the
    /// frame counter back, nothing is recorded.
    pub fn flying() -> Self {
        use crate::fdm::props::b;
        KernelOptions { keep: Keep::Only([b::DIVERGED, b::FRAME].into_iter().collect()), ..KernelOptions::default() }
    }
}

/// A module's generator and static figures as one JSON object: both generators' figures,
/// and `kernel_state_accesses_per_frame` (loads plus stores) of the module's own generator.
pub fn figures_json(g: &Generated) -> serde_json::Value {
    let mut v = serde_json::to_value(&g.figures).unwrap_or(serde_json::Value::Null);
    if let (Some(o), Some(f)) = (v.as_object_mut(), &g.figures) {
        let own = match g.codegen {
            Codegen::Registers => f.state_loads_per_frame + f.state_stores_per_frame,
            Codegen::Slots => (f.slots_state_loads_per_frame + f.slots_state_stores_per_frame) as f64,
        };
        o.insert("kernel_state_accesses_per_frame".into(), own.into());
    }
    if let Some(o) = v.as_object_mut() {
        o.insert("codegen".into(), g.codegen.name().into());
        o.insert("ops".into(), g.ops.into());
    }
    v
}

/// A generated shader and its model buffer.
#[derive(Debug, Clone)]
pub struct Generated {
    pub source: String,
    /// Contents of the model buffer M (never empty).
    pub data: Vec<f32>,
    /// Ops emitted.
    pub ops: usize,
    pub codegen: Codegen,
    /// The static figures of both generators (None if the register rewrite failed, for a
    /// kernel made by the slot generator).
    pub figures: Option<Figures>,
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

/// The slots a delay line indexes by its cursor at run time: they stay in the state buffer.
fn delay_lines(model: &Model) -> BTreeSet<u32> {
    let mut out = BTreeSet::new();
    for op in model.fcs.iter().chain(&model.propulsion_fns).chain(&model.aero_fns) {
        if let Op::Delay(p) = op {
            out.extend(p.buffer..p.buffer + p.len);
        }
    }
    out
}

/// `frames_main`'s recording of one row: the `REC` list read at run time (slot generator),
/// or the recorded slots inlined (register generator; none recorded without a list).
fn record_row(out: &mut String, o: &KernelOptions) {
    out.push_str("fn record_row(row: u32) {\n");
    match (o.codegen, &o.recorded) {
        (Codegen::Slots, _) => {
            out.push_str("    for (var j = 0u; j < P.n_rec; j++) {\n        HIST[(row * P.n + lane) * P.n_rec + j] = g(REC[j]);\n    }\n")
        }
        (Codegen::Registers, Some(slots)) => {
            for (j, s) in slots.iter().enumerate() {
                let _ = writeln!(out, "    HIST[(row * P.n + lane) * P.n_rec + {j}u] = g({s}u);");
            }
        }
        (Codegen::Registers, None) => {}
    }
    out.push_str("}\n\n");
}

/// Generates the whole shader for `model` and `task`, by the generator `o` names.
pub fn generate(model: &Model, task: &TaskSpec, o: &KernelOptions) -> Result<Generated, Error> {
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
    gen.buoyancy();
    gen.orbital();
    gen.ops_fn("fcs_ops", &model.fcs)?;
    gen.ops_fn("propulsion_ops", &model.propulsion_fns)?;
    gen.ops_fn("aero_ops", &model.aero_fns)?;
    gen.ops_fn("ballonet_ops", &model.buoyancy.ballonet_fns)?;
    let assemble = |o: &KernelOptions| {
        let mut source = gen.out.clone();
        record_row(&mut source, o);
        for (name, text) in FIXED {
            let _ = writeln!(source, "// ---- shaders/{name} ----");
            source.push_str(text);
            source.push('\n');
        }
        source
    };
    let slots_source = assemble(o);
    let mut data = gen.data.clone();
    if data.is_empty() {
        data.push(0.0);
    }
    let ro = registers::Options {
        n_slots: model.n_slots() as u32,
        memory: delay_lines(model),
        keep: o.keep.clone(),
        constants: model
            .slots
            .iter()
            .enumerate()
            .filter(|(_, info)| info.constant)
            .map(|(s, info)| (s as u32, literals::lit(info.init)))
            .collect(),
        frames_per_dispatch: super::layout::frames_per_dispatch() as u32,
    };
    let (source, figures) = match o.codegen {
        Codegen::Registers => {
            let (text, f) =
                registers::rewrite(&slots_source, &ro).map_err(|e| Error::Gpu(format!("{}: the register generator: {e}", model.name)))?;
            (text, Some(f))
        }
        Codegen::Slots => {
            let as_registers = assemble(&KernelOptions { codegen: Codegen::Registers, ..o.clone() });
            (slots_source, registers::rewrite(&as_registers, &ro).ok().map(|(_, f)| f))
        }
    };
    Ok(Generated { source, data, ops: gen.ops, codegen: o.codegen, figures })
}
