//! The flight-control phase: the component outputs defined before any read is resolved,
//! then each block's named functions and channels in JSBSim's order (systems, autopilot,
//! flight_control); a channel with an execution rate or an `execute` condition is gated
//! (its writes saved before and restored after where the gate is closed).

use super::super::fcs::Channel;
use super::super::Parts;
use super::builder::{Builder, Phase};
use crate::fdm::ir::{Op, Slot};

/// Defines every component's output properties (checking that each may be written).
pub(super) fn define_outputs(bld: &mut Builder, parts: &Parts) {
    for blk in &parts.blocks {
        for ch in &blk.channels {
            for comp in &ch.components {
                bld.check_writable(&comp.name, &comp.loc);
                bld.define(&comp.name, 0.0);
                for o in &comp.outputs {
                    bld.check_writable(o, &comp.loc);
                    bld.define(o, 0.0);
                }
            }
        }
    }
}

/// Lowers the FCS: block functions, then channels. Returns the phase's ops.
pub(super) fn lower_fcs(bld: &mut Builder, parts: &Parts) -> Vec<Op> {
    bld.memo.clear();
    for blk in &parts.blocks {
        for f in &blk.functions {
            if let Some(n) = &f.name {
                bld.eval_function(n, Phase::Fcs);
            }
        }
    }
    for blk in &parts.blocks {
        for ch in &blk.channels {
            lower_channel(bld, ch);
        }
    }
    std::mem::take(&mut bld.ops)
}

fn lower_channel(bld: &mut Builder, ch: &Channel) {
    let gated = ch.rate > 1 || ch.execute.is_some();
    let dt_mult = ch.rate as f32;
    if !gated {
        for comp in &ch.components {
            bld.component(comp, 1.0);
        }
        return;
    }
    let cond = ch.execute.as_ref().map(|r| {
        let v = bld.read(r, Phase::Fcs);
        bld.slot_of(v)
    });
    let gate = bld.internal("gate", 0.0);
    let counter = bld.internal("gate-counter", 0.0);
    bld.ops.push(Op::GateEval { gate, cond, rate: ch.rate, counter });
    let save_at = bld.ops.len();
    let start = bld.ops.len();
    for comp in &ch.components {
        bld.component(comp, dt_mult);
    }
    let slots = bld.written_since(start);
    let shadow: Vec<Slot> = slots.iter().map(|_| bld.internal("shadow", 0.0)).collect();
    bld.ops.insert(save_at, Op::GateSave { slots: slots.clone(), shadow: shadow.clone() });
    bld.ops.push(Op::GateRestore { gate, slots, shadow });
}
