//! Lowering: parsed aircraft parts → [`Model`] (slots, ops, tables, parameters).
//!
//! Names are resolved after every section is read, so a component may read a property
//! written later (it then sees last frame's value, as in JSBSim). A read of a named
//! function evaluates it afresh in the reading phase (JSBSim evaluates functions when their
//! property is read); within one phase the value is computed once. A read of a name that
//! nothing defines is an issue naming the file and line of the read.
//!
//! [`lower`] runs the phases in order: definitions (every name a read may resolve to), then
//! the FCS, propulsion and aerodynamics phases, then the mass balance. The files:
//! `builder` (slot allocation, name resolution, functions), `fold` (constant folding and
//! common subexpressions), `expr` (function expressions and tables), `components` (each
//! flight-control component), `channels` (the FCS phase and channel gates), `propulsion`
//! (tanks and engines), `aero` (the aerodynamic axes), `external` (external reactions), `buoyancy` (gas cells), `mass` (metrics, point masses,
//! inertia).

mod aero;
mod builder;
mod buoyancy;
mod channels;
mod components;
mod engine_names;
mod expr;
mod external;
mod fold;
mod mass;
mod piston_prop;
mod propulsion;
mod rocket;

use super::function::FunctionAst;
use super::Parts;
use crate::error::LoadIssue;
use crate::fdm::ir::Model;
use builder::{Builder, Phase};

/// The default frame rate's time step (s); used to size time delays.
pub const DEFAULT_DT: f64 = 1.0 / 120.0;

/// Lowers parsed parts into a model, appending issues.
pub fn lower(parts: Parts, issues: &mut Vec<LoadIssue>) -> Model {
    let mut bld = Builder::new();
    bld.host = parts.host.iter().map(|n| crate::fdm::props::canonical(n)).collect();
    let metrics = mass::define_metrics(&mut bld, &parts);
    // Definitions: every name a read may resolve to.
    define_contacts(&mut bld, &parts);
    let point_masses = mass::define_point_masses(&mut bld, &parts);
    let tanks = propulsion::define_tanks(&mut bld, &parts);
    let external = external::define_external(&mut bld, &parts.external);
    let buoyancy = buoyancy::define_buoyancy(&mut bld, &parts.gas_cells);
    let engine_slots = propulsion::define_engine_slots(&mut bld, &parts);
    declare_properties(&mut bld, &parts);
    channels::define_outputs(&mut bld, &parts);
    register_functions(&mut bld, &parts);
    // The phases, each with its own op list.
    let fcs_ops = channels::lower_fcs(&mut bld, &parts);
    let (engines, propulsion_ops) = propulsion::lower_engines(&mut bld, &parts, &engine_slots, &tanks);
    let (aero, mut aero_ops) = aero::lower_aero(&mut bld, &parts.aero);
    aero_ops.extend(external::lower_magnitudes(&mut bld, &parts.external, &external));
    aero_ops.extend(buoyancy::lower_cell_functions(&mut bld, &parts.gas_cells, &buoyancy));
    let mut buoyancy = buoyancy;
    buoyancy.ballonet_fns = buoyancy::lower_ballonet_functions(&mut bld, &parts.gas_cells, &buoyancy);
    let mass = mass::mass_balance(&mut bld, &parts, point_masses);

    issues.extend(bld.issues);
    let mut notes = parts.notes;
    for name in &bld.host_defined {
        notes
            .push(format!("host property '{name}': read by the aircraft, defined by none of its files; defined by the host (--init-prop)"));
    }
    Model {
        name: parts.name,
        files: parts.files,
        slots: bld.slots,
        axes: bld.axes,
        tables: bld.tables,
        fcs: fcs_ops,
        propulsion_fns: propulsion_ops,
        aero_fns: aero_ops,
        aero,
        mass,
        metrics,
        engines,
        tanks,
        external,
        buoyancy,
        notes,
        orbital: bld.reads_orbital,
        builtin_reads: bld.builtin_reads,
    }
}

/// Defines the ground contacts' properties (read by systems; contacts are not simulated).
fn define_contacts(bld: &mut Builder, parts: &Parts) {
    for (i, (_, bogey)) in parts.contacts.iter().enumerate() {
        let prefix = if *bogey { "gear" } else { "contact" };
        for what in ["WOW", "wheel-speed-fps", "compression-ft", "compression-velocity-fps", "steering-angle-deg", "pos-norm"] {
            let init = if what == "pos-norm" { 1.0 } else { 0.0 };
            bld.define(&format!("{prefix}/unit[{i}]/{what}"), init);
            if *bogey {
                bld.define(&format!("contact/unit[{i}]/{what}"), init);
            }
        }
    }
    let n_contacts = bld.define("gear/num-units", parts.contacts.len() as f64);
    bld.slots[n_contacts as usize].constant = true;
}

/// The `<property>` declarations of every section, with their initial values (a value of 0
/// leaves an already defined property's initial value).
fn declare_properties(bld: &mut Builder, parts: &Parts) {
    let mut all_declared: Vec<&super::fcs::Declared> = parts.declared.iter().collect();
    for blk in &parts.blocks {
        all_declared.extend(blk.declared.iter());
    }
    all_declared.extend(parts.aero.declared.iter());
    for d in all_declared {
        let existed = bld.by_name.contains_key(&d.name);
        let s = bld.define(&d.name, d.value);
        if !existed || d.value != 0.0 {
            bld.set_init(s, d.value);
        }
    }
}

/// Registers every named function with the phase it belongs to (a name defined twice is an
/// issue).
fn register_functions(bld: &mut Builder, parts: &Parts) {
    let register_fn = |bld: &mut Builder, f: &FunctionAst, phase: Phase| {
        if let Some(n) = &f.name {
            if bld.functions.contains_key(n) {
                bld.issue(&f.loc, format!("function '{n}' is defined twice"));
                return;
            }
            bld.define(n, 0.0);
            bld.functions.insert(n.clone(), (f.clone(), phase));
        }
    };
    for blk in &parts.blocks {
        for f in &blk.functions {
            register_fn(bld, f, Phase::Fcs);
        }
    }
    for e in &parts.engines {
        for f in e.file.functions() {
            register_fn(bld, f, Phase::Propulsion);
        }
        if let super::aircraft::EngineFileAst::Turbine(t) = &e.file {
            for f in t.tsfc_fn.iter().chain(t.atsfc_fn.iter()) {
                register_fn(bld, f, Phase::Propulsion);
            }
        }
    }
    for f in &parts.aero.functions {
        register_fn(bld, f, Phase::Aero);
    }
    for f in parts.external.iter().filter_map(|x| x.function.as_ref()) {
        register_fn(bld, f, Phase::Aero);
    }
    for f in buoyancy::functions(&parts.gas_cells) {
        register_fn(bld, f, Phase::Aero);
    }
    for ax in &parts.aero.axes {
        for f in &ax.functions {
            register_fn(bld, f, Phase::Aero);
        }
    }
    if let Some(f) = &parts.aero.rp_shift {
        register_fn(bld, f, Phase::Aero);
    }
}
