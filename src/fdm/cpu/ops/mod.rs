//! The IR op interpreter: each op runs over every lane of a chunk (structure of arrays:
//! slot `s` of lane `i` is `x[s * w + i]`), so dispatch is paid once per chunk.
//!
//! This file is the dispatcher ([`run`]) and the random op (`context` holds [`OpCtx`],
//! [`MAX_W`] and the lane counters); twin of shaders/ops.wgsl. The ops themselves are grouped as their WGSL twins
//! are (each file names its twin): `scalar` (`Un`/`Bin` semantics, ops_scalar.wgsl),
//! `tables` (breakpoint search and look-ups, tables.wgsl), `limits` (clip, deadband,
//! aerosurface scale, quantise, ops_limits.wgsl), `filters` (the stateful components,
//! ops_filters.wgsl), `measure` (a dedicated sensor's measurement, ops_measure.wgsl), `navigation` (bearing, distance, included angle, ops_navigation.wgsl)
//! and `select` (switch, interpolate1d, channel gates, ops_select.wgsl); `columns` holds
//! the column helpers and `writes` which slots each op writes. The helpers the rest of
//! the crate uses are re-exported here.

mod columns;
mod context;
mod filters;
mod limits;
mod measure;
mod navigation;
mod scalar;
mod select;
mod tables;
mod writes;

pub use context::{OpCtx, MAX_W};
pub use scalar::{bin, un};
pub use tables::{index_to_slot, locate, table_value};

pub use writes::for_each_write;

use crate::fdm::ir::{BinFn, Op, Random, Slot, UnFn};
use crate::rng;
use columns::{at, map1, map2, map3, truth};
use context::lane_counters;

/// [`Op::Random`] over all lanes.
fn op_random(p: &Random, x: &mut [f32], w: usize, ctx: &OpCtx) {
    for i in 0..w {
        let (inst, frame) = lane_counters(x, w, i);
        let r = if p.gaussian {
            p.mean + p.stddev * rng::gaussian(ctx.seed, inst, frame, p.stream)
        } else {
            2.0 * rng::uniform(ctx.seed, inst, frame, p.stream) - 1.0
        };
        x[at(p.out, w) + i] = r;
    }
}

/// Runs a list of ops over one chunk `x` of `w` lanes.
pub fn run(ops: &[Op], x: &mut [f32], w: usize, ctx: &OpCtx) {
    if w == 1 {
        for op in ops {
            run_op_scalar(op, x, ctx);
        }
        return;
    }
    for op in ops {
        run_op(op, x, w, ctx);
    }
}

/// The common ops on a single lane without the column loops (one instance: `ftma fly`, a
/// one-agent training run); every other op goes through [`run_op`] with `w = 1`.
#[inline]
fn run_op_scalar(op: &Op, x: &mut [f32], ctx: &OpCtx) {
    let g = |x: &[f32], s: Slot| x[s as usize];
    match op {
        Op::Copy { out, a } => x[*out as usize] = g(x, *a),
        Op::Un { out, f, a } => x[*out as usize] = un(*f, g(x, *a)),
        Op::Bin { out, f, a, b } => {
            let (p, q) = (g(x, *a), g(x, *b));
            x[*out as usize] = match f {
                BinFn::Add => p + q,
                BinFn::Sub => p - q,
                BinFn::Mul => p * q,
                f => bin(*f, p, q),
            };
        }
        Op::Select { out, cond, a, b } => x[*out as usize] = if truth(g(x, *cond)) { g(x, *a) } else { g(x, *b) },
        Op::Clip { out, a, min, max } => {
            let (v, lo, hi) = (g(x, *a), g(x, *min), g(x, *max));
            x[*out as usize] = if hi < lo { v } else { v.clamp(lo, hi) };
        }
        Op::Locate { index, frac, x: xs, axis } => {
            let (k, f) = locate(&ctx.axes[*axis as usize], g(x, *xs));
            x[*index as usize] = index_to_slot(k);
            x[*frac as usize] = f;
        }
        Op::Table { out, table } => x[*out as usize] = table_value(&ctx.tables[*table as usize], x, 1, 0),
        _ => run_op(op, x, 1, ctx),
    }
}

fn run_op(op: &Op, x: &mut [f32], w: usize, ctx: &OpCtx) {
    match op {
        Op::Copy { out, a } => map1(x, w, *out, *a, |v| v),
        Op::Un { out, f, a } => match f {
            UnFn::Neg => map1(x, w, *out, *a, |v| -v),
            UnFn::Abs => map1(x, w, *out, *a, f32::abs),
            f => map1(x, w, *out, *a, |v| un(*f, v)),
        },
        Op::Bin { out, f, a, b } => match f {
            BinFn::Add => map2(x, w, *out, *a, *b, |p, q| p + q),
            BinFn::Sub => map2(x, w, *out, *a, *b, |p, q| p - q),
            BinFn::Mul => map2(x, w, *out, *a, *b, |p, q| p * q),
            f => map2(x, w, *out, *a, *b, |p, q| bin(*f, p, q)),
        },
        Op::Select { out, cond, a, b } => map3(x, w, *out, *cond, *a, *b, |c, p, q| if truth(c) { p } else { q }),
        Op::Switch { out, index, args } => select::op_switch(*out, *index, args, x, w),
        Op::Locate { index, frac, x: xs, axis } => tables::op_locate(*index, *frac, *xs, &ctx.axes[*axis as usize], x, w),
        Op::Table { out, table } => tables::run_table(&ctx.tables[*table as usize], *out, x, w),
        Op::Interpolate1d(p) => select::op_interpolate1d(p, x, w),
        Op::Random(p) => op_random(p, x, w, ctx),
        Op::Clip { out, a, min, max } => limits::op_clip(*out, *a, *min, *max, x, w),
        Op::ClipCyclic { out, a, min, max } => limits::op_clip_cyclic(*out, *a, *min, *max, x, w),
        Op::AeroScale(p) => limits::op_aero_scale(p, x, w),
        Op::Deadband { out, x: xs, width, gain } => limits::op_deadband(*out, *xs, *width, *gain, x, w),
        Op::Pid(p) => filters::op_pid(p, x, w, ctx),
        Op::Lag(p) => filters::op_lag(p, x, w, ctx),
        Op::LeadLag(p) => filters::op_lead_lag(p, x, w, ctx),
        Op::Washout(p) => filters::op_washout(p, x, w, ctx),
        Op::SecondOrder(p) => filters::op_second_order(p, x, w, ctx),
        Op::Actuator(p) => filters::op_actuator(p, x, w, ctx),
        Op::Saturated { out, a, min, max } => limits::op_saturated(*out, *a, *min, *max, x, w),
        Op::Kinematic(p) => filters::op_kinematic(p, x, w, ctx),
        Op::Sensor(p) => filters::op_sensor(p, x, w, ctx),
        Op::Measure(p) => measure::op_measure(p, x, w),
        Op::Quantize { out, a, q } => limits::op_quantize(*out, *a, q, x, w),
        Op::Delay(p) => filters::op_delay(p, x, w, ctx),
        Op::WaypointHeading(p) => navigation::op_waypoint_heading(p, x, w),
        Op::WaypointDistance(p) => navigation::op_waypoint_distance(p, x, w),
        Op::AngleBetween { out, source, target, scale } => navigation::op_angle_between(*out, *source, *target, *scale, x, w),
        Op::LinkSurface { rad, deg, mag, from_deg } => {
            if *from_deg {
                map1(x, w, *rad, *deg, f32::to_radians);
            } else {
                map1(x, w, *deg, *rad, f32::to_degrees);
            }
            if let Some(m) = mag {
                map1(x, w, *m, *rad, f32::abs);
            }
        }
        Op::GateEval { gate, cond, rate, counter } => select::op_gate_eval(*gate, *cond, *rate, *counter, x, w, ctx),
        Op::GateSave { slots, shadow } => select::op_gate_save(slots, shadow, x, w),
        Op::GateRestore { gate, slots, shadow } => select::op_gate_restore(*gate, slots, shadow, x, w),
    }
}
