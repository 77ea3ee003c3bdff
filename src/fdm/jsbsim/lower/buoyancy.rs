//! Buoyant forces (FGBuoyantForces): each gas cell's and ballonet's property slots
//! (`buoyant_forces/gas-cell[i]/max_volume-ft3`, `temp-R`, `pressure-psf`, `volume-ft3`,
//! `buoyancy-lbs` (cells only), `contents-mol`, `valve_open`, and the same under
//! `.../ballonet[j]/`), their state at load, and the aerodynamics-phase ops of their `<heat>`
//! and `<blower_input>` functions (evaluated after the external reactions' magnitudes,
//! where JSBSim's BuoyantForces runs).
//!
//! The state at load is FGGasCell's constructor: the air of JSBSim's atmosphere at its
//! initialisation (sea level, standard day: 518.67 °R, 2116.228 psf), whatever the initial
//! condition; a fullness (when above 0) fills that share of the maximum volume, clipped at
//! the relief pressure; without one the cell is full at ambient pressure. A ballonet starts
//! at its cell's temperature and pressure.

use super::super::buoyancy::{BallonetAst, EnvelopeAst, Gas, GasCellAst};
use super::builder::{Builder, Phase, Val};
use crate::fdm::ir::buoyancy::{CV_AIR, M_AIR, M_HELIUM, M_HYDROGEN, R_GAS};
use crate::fdm::ir::{Ballonet, BinFn, Buoyancy, Envelope, EnvelopeSlots, GasCell, GasTotals, Op};
use std::f64::consts::PI;

/// JSBSim's atmosphere when the gas cells are built (°R, psf).
const LOAD_T: f64 = 518.67;
const LOAD_P: f64 = 2116.228;

fn envelope(e: &EnvelopeAst) -> Envelope {
    let ([rx, ry, rz], [wx, wy, wz]) = (e.radius, e.width);
    let mut env = Envelope {
        location: e.location,
        radius: e.radius,
        width: e.width,
        max_volume: 0.0,
        max_overpressure: e.max_overpressure,
        valve_coefficient: e.valve_coefficient,
    };
    env.max_volume = match env.shape() {
        1 => 4.0 * PI * rx * ry * rz / 3.0,
        2 => PI * ry * rz * wx,
        _ => {
            4.0 * PI * rx * ry * rz / 3.0
                + PI * ry * rz * wx
                + PI * rx * rz * wy
                + PI * rx * ry * wz
                + 2.0 * rx * wy * wz
                + 2.0 * ry * wx * wz
                + 2.0 * rz * wx * wy
                + wx * wy * wz
        }
    };
    env
}

/// The constructor's contents (mol), pressure (psf) and volume (ft³) at `t`, `p`.
fn initial(e: &EnvelopeAst, env: &Envelope, t: f64, p: f64) -> (f64, f64, f64) {
    let (mut c, mut p) = match e.fullness.filter(|f| *f != 0.0) {
        Some(f) => {
            let c = p * f * env.max_volume / (R_GAS * t);
            let ideal = c * R_GAS * t / env.max_volume;
            if ideal > p + env.max_overpressure {
                ((p + env.max_overpressure) * env.max_volume / (R_GAS * t), p + env.max_overpressure)
            } else {
                (c, ideal.max(p))
            }
        }
        None => (p * env.max_volume / (R_GAS * t), p),
    };
    c = c as f32 as f64;
    p = p as f32 as f64;
    (c, p, c * R_GAS * t / p)
}

fn slots(bld: &mut Builder, base: &str, e: &EnvelopeAst, env: &Envelope, t: f64, state: (f64, f64, f64)) -> EnvelopeSlots {
    let mv = bld.define(&format!("{base}/max_volume-ft3"), env.max_volume);
    bld.slots[mv as usize].constant = true;
    let (c, p, v) = state;
    let mut def = |what: &str, init: f64| {
        let s = bld.define(&format!("{base}/{what}"), init);
        bld.set_init(s, init);
        s
    };
    EnvelopeSlots {
        temp: def("temp-R", t),
        pressure: def("pressure-psf", p),
        volume: def("volume-ft3", v),
        contents: def("contents-mol", c),
        valve_open: def("valve_open", 0.0),
        dvolume: bld.internal("gas-dvolume-ft3", 0.0),
        old_temp: bld.internal("gas-old-temp-R", 0.0),
        old_pressure: bld.internal("gas-old-pressure-psf", 0.0),
        heat: (!e.heat.is_empty()).then(|| bld.internal("gas-heat-lbsftps", 0.0)),
    }
}

fn ballonet(bld: &mut Builder, base: &str, b: &BallonetAst, t: f64, p: f64) -> Ballonet {
    let env = envelope(&b.envelope);
    let state = initial(&b.envelope, &env, t, p);
    let slots = slots(bld, base, &b.envelope, &env, t, state);
    let heat_flow = bld.internal("ballonet-heat-flow-lbsftps", 0.0);
    let blower = b.blower.as_ref().map(|_| bld.internal("ballonet-blower-ft3ps", 0.0));
    Ballonet { envelope: env, slots, heat_flow, blower }
}

fn indexed(base: &str, i: usize) -> String {
    if i == 0 {
        base.to_string()
    } else {
        format!("{base}[{i}]")
    }
}

/// Defines every gas cell's and ballonet's slots and the gas totals.
pub(super) fn define_buoyancy(bld: &mut Builder, cells: &[GasCellAst]) -> Buoyancy {
    let cells: Vec<GasCell> = cells
        .iter()
        .enumerate()
        .map(|(i, g)| {
            let base = indexed("buoyant_forces/gas-cell", i);
            let (molar_mass, cv) = match g.gas {
                Gas::Hydrogen => (M_HYDROGEN, 2.5),
                Gas::Helium => (M_HELIUM, 1.5),
                Gas::Air => (M_AIR, CV_AIR),
            };
            let env = envelope(&g.envelope);
            let state = initial(&g.envelope, &env, LOAD_T, LOAD_P);
            let slots = slots(bld, &base, &g.envelope, &env, LOAD_T, state);
            let buoyancy = bld.define(&format!("{base}/buoyancy-lbs"), 0.0);
            let ballonets = g
                .ballonets
                .iter()
                .enumerate()
                .map(|(j, b)| ballonet(bld, &indexed(&format!("{base}/ballonet"), j), b, LOAD_T, state.1))
                .collect();
            GasCell { molar_mass, cv, envelope: env, slots, buoyancy, ballonets }
        })
        .collect();
    if cells.is_empty() {
        return Buoyancy::default();
    }
    // FGGasCell's constructor sets the gas mass alone; moment and inertia start at zero.
    let mass0: f64 = cells.iter().map(|c| bld.slots[c.slots.contents as usize].init as f64 * c.molar_mass).sum();
    let totals = GasTotals {
        mass: bld.internal("gas-mass-slug", mass0 as f32),
        moment: [0, 1, 2].map(|_| bld.internal("gas-moment-lbsin", 0.0)),
        inertia: [0, 1, 2, 3, 4, 5].map(|_| bld.internal("gas-inertia-slugft2", 0.0)),
    };
    Buoyancy { cells, totals: Some(totals), ballonet_fns: Vec::new() }
}

fn sum_functions(bld: &mut Builder, fns: &[super::super::function::FunctionAst], out: Option<crate::fdm::ir::Slot>) {
    let Some(out) = out else { return };
    let vals: Vec<Val> = fns
        .iter()
        .map(|f| match &f.name {
            Some(n) => Val::S(bld.eval_function(n, Phase::Aero)),
            None => bld.expr(&f.expr, Phase::Aero),
        })
        .collect();
    let v = bld.chain(BinFn::Add, vals);
    bld.assign(out, v);
}

/// The ops that evaluate the cells' heat functions, to run after the external reactions'
/// magnitudes (FGGasCell evaluates them before it updates).
pub(super) fn lower_cell_functions(bld: &mut Builder, asts: &[GasCellAst], bu: &Buoyancy) -> Vec<Op> {
    for (a, c) in asts.iter().zip(&bu.cells) {
        sum_functions(bld, &a.envelope.heat, c.slots.heat);
    }
    std::mem::take(&mut bld.ops)
}

/// The ops that evaluate the ballonets' heat and blower functions, run between the cells'
/// temperature and pressure update and their ballonets' (FGBallonet evaluates them in its
/// Calculate, after its cell's new temperature): every function afresh, nothing shared with
/// the aerodynamics phase.
pub(super) fn lower_ballonet_functions(bld: &mut Builder, asts: &[GasCellAst], bu: &Buoyancy) -> Vec<Op> {
    bld.memo.clear();
    bld.cse.clear();
    for (a, c) in asts.iter().zip(&bu.cells) {
        for (ba, b) in a.ballonets.iter().zip(&c.ballonets) {
            sum_functions(bld, &ba.envelope.heat, b.slots.heat);
            if let Some(f) = &ba.blower {
                sum_functions(bld, std::slice::from_ref(f), b.blower);
            }
        }
    }
    std::mem::take(&mut bld.ops)
}

/// The named heat and blower functions, to register with the aerodynamics phase.
pub(super) fn functions(asts: &[GasCellAst]) -> impl Iterator<Item = &super::super::function::FunctionAst> {
    asts.iter().flat_map(|a| a.envelope.heat.iter().chain(a.ballonets.iter().flat_map(|b| b.envelope.heat.iter().chain(b.blower.iter()))))
}
