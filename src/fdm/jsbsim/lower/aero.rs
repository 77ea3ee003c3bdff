//! The aerodynamics phase: the pre-functions, then each axis's functions summed into its
//! force or moment slot, in the axis system the axis names imply (drag-side-lift,
//! X-Y-Z or axial-side-normal; systems cannot be mixed).

use super::super::aircraft::{AeroAst, AxisAst};
use super::builder::{Builder, Phase, Val};
use crate::fdm::ir::{Aerodynamics, BinFn, ForceAxes, Frame, Op};

/// Lowers the aerodynamics: pre-functions, then axes. Returns the axes and the phase's ops.
pub(super) fn lower_aero(bld: &mut Builder, a: &AeroAst) -> (Aerodynamics, Vec<Op>) {
    bld.memo.clear();
    bld.located.clear();
    bld.cse.clear();
    for f in &a.functions {
        if let Some(n) = &f.name {
            bld.eval_function(n, Phase::Aero);
        }
    }
    let aero = lower_axes(bld, &a.axes, a);
    (aero, std::mem::take(&mut bld.ops))
}

fn lower_axes(bld: &mut Builder, axes: &[AxisAst], a: &AeroAst) -> Aerodynamics {
    let names: Vec<&str> = axes.iter().map(|x| x.name.as_str()).collect();
    let has = |n: &str| names.contains(&n);
    let force_axes = if has("X") || has("Y") || has("Z") {
        ForceAxes::BodyXyz
    } else if has("AXIAL") || has("NORMAL") {
        ForceAxes::AxialNormal
    } else {
        ForceAxes::LiftDrag
    };
    let force_names: [&str; 3] = match force_axes {
        ForceAxes::LiftDrag => ["DRAG", "SIDE", "LIFT"],
        ForceAxes::BodyXyz => ["X", "Y", "Z"],
        ForceAxes::AxialNormal => ["AXIAL", "SIDE", "NORMAL"],
    };
    let default_frame = match force_axes {
        ForceAxes::LiftDrag => Frame::Wind,
        _ => Frame::Body,
    };
    let zero = bld.konst(0.0);
    let mut force = [zero; 3];
    let mut force_frame = [default_frame; 3];
    let mut moment = [zero; 3];
    let mut moment_frame = [Frame::Body; 3];
    for ax in axes {
        let fi = force_names.iter().position(|n| *n == ax.name);
        let mi = ["ROLL", "PITCH", "YAW"].iter().position(|n| *n == ax.name);
        if fi.is_none() && mi.is_none() {
            bld.issue(
                &ax.loc,
                format!("axis '{}' does not belong to the {:?} axis system (axis systems cannot be mixed)", ax.name, force_axes),
            );
            continue;
        }
        let mut vals = Vec::new();
        for f in &ax.functions {
            match &f.name {
                Some(n) => vals.push(Val::S(bld.eval_function(n, Phase::Aero))),
                None => vals.push(bld.expr(&f.expr, Phase::Aero)),
            }
        }
        let sum = bld.chain(BinFn::Add, vals);
        let s = bld.internal("axis-sum", 0.0);
        bld.assign(s, sum);
        if let Some(i) = fi {
            force[i] = s;
            if let Some(fr) = ax.frame {
                force_frame[i] = fr;
            }
        } else if let Some(i) = mi {
            moment[i] = s;
            if let Some(fr) = ax.frame {
                moment_frame[i] = fr;
            }
        }
    }
    // FGAerodynamics evaluates the shift after the force axes, before the moments.
    let rp_shift = match &a.rp_shift {
        Some(f) => match &f.name {
            Some(n) => bld.eval_function(n, Phase::Aero),
            None => {
                let v = bld.expr(&f.expr, Phase::Aero);
                bld.slot_of(v)
            }
        },
        None => zero,
    };
    let f32s = |v: [f64; 2]| [v[0] as f32, v[1] as f32];
    Aerodynamics {
        force_axes,
        force,
        force_frame,
        moment,
        moment_frame,
        alpha_limits: a.alpha_limits.map(f32s),
        hysteresis: a.hysteresis.map(f32s),
        rp_shift,
    }
}
