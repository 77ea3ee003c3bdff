//! External reactions (FGExternalReactions): each force's and moment's magnitude and
//! direction slots, and the aerodynamics-phase ops of the magnitudes given by a `<function>`.
//!
//! A property magnitude is `external_reactions/NAME/magnitude` (a force, lbs) or
//! `NAME/magnitude-lbsft` (a moment, lbs·ft); the direction is `NAME/x`, `y`, `z` (a force)
//! or `NAME/l`, `m`, `n` (a moment), starting at the file's normalised direction; a force's
//! location is `NAME/location-x-in`, `-y-in`, `-z-in` (structural, in). A function
//! magnitude creates no magnitude property (as in JSBSim) unless the function is named; it is
//! evaluated after the aerodynamic functions, where JSBSim's ExternalReactions runs (after
//! Aerodynamics): only a function reading the aerodynamic force sums themselves
//! (`forces/f*-aero-lbs`, computed by the kernel after these ops) would see last frame's value.

use super::super::external::ExternalAst;
use super::builder::{Builder, Phase, Val};
use crate::fdm::ir::{ExternalForce, ExternalKind, Op};

/// Defines each external reaction's magnitude and direction slots.
pub(super) fn define_external(bld: &mut Builder, external: &[ExternalAst]) -> Vec<ExternalForce> {
    external
        .iter()
        .map(|x| {
            let base = format!("external_reactions/{}", x.name);
            let (mag_name, axes) = match x.kind {
                ExternalKind::Force => ("magnitude", ["x", "y", "z"]),
                ExternalKind::Moment => ("magnitude-lbsft", ["l", "m", "n"]),
            };
            let magnitude = match &x.function {
                None => bld.define(&format!("{base}/{mag_name}"), 0.0),
                Some(f) => match &f.name {
                    Some(n) => bld.define(n, 0.0),
                    None => bld.internal("external-magnitude", 0.0),
                },
            };
            let direction = [0, 1, 2].map(|k| bld.define(&format!("{base}/{}", axes[k]), x.direction[k]));
            let location = match x.kind {
                ExternalKind::Force => [0, 1, 2].map(|k| bld.define(&format!("{base}/location-{}-in", ["x", "y", "z"][k]), x.location[k])),
                ExternalKind::Moment => [0, 1, 2].map(|_| bld.internal("external-moment-location", 0.0)),
            };
            ExternalForce { name: x.name.clone(), kind: x.kind, frame: x.frame, location, direction, magnitude }
        })
        .collect()
}

/// The ops that evaluate the function magnitudes, to run after the aerodynamic functions.
pub(super) fn lower_magnitudes(bld: &mut Builder, external: &[ExternalAst], forces: &[ExternalForce]) -> Vec<Op> {
    for (x, f) in external.iter().zip(forces) {
        let Some(func) = &x.function else { continue };
        match &func.name {
            Some(n) => {
                let s = bld.eval_function(n, Phase::Aero);
                if s != f.magnitude {
                    bld.assign(f.magnitude, Val::S(s));
                }
            }
            None => {
                let v = bld.expr(&func.expr, Phase::Aero);
                bld.assign(f.magnitude, v);
            }
        }
    }
    std::mem::take(&mut bld.ops)
}
