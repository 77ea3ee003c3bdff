//! Reference geometry and mass: the `<metrics>` values (as built-in property values), the
//! point masses' properties, and the mass balance with the empty aircraft's inertia matrix.

use super::super::aircraft::MassAst;
use super::super::Parts;
use super::builder::Builder;
use super::engine_names::indexed;
use crate::fdm::ir::{MassBalance, Metrics, PointMass, Slot};
use crate::fdm::props::b;

/// The metrics (zero when absent), written into the built-in metric slots.
pub(super) fn define_metrics(bld: &mut Builder, parts: &Parts) -> Metrics {
    let metrics = parts.metrics.clone().unwrap_or_default();
    set_metric_slots(bld, &metrics);
    metrics
}

/// Defines each point mass's weight and location properties.
pub(super) fn define_point_masses(bld: &mut Builder, parts: &Parts) -> Vec<PointMass> {
    parts
        .mass
        .point_masses
        .iter()
        .enumerate()
        .map(|(i, pm)| {
            let w = bld.define(&indexed("inertia/pointmass-weight-lbs", i), pm.weight);
            let loc = ["X", "Y", "Z"].map(|a| bld.define(&indexed(&format!("inertia/pointmass-location-{a}-inches"), i), 0.0));
            for (k, s) in loc.iter().enumerate() {
                bld.set_init(*s, pm.location[k]);
            }
            PointMass {
                name: pm.name.clone(),
                weight: w,
                location: loc,
                own_inertia: [[pm.own_inertia[0], 0.0, 0.0], [0.0, pm.own_inertia[1], 0.0], [0.0, 0.0, pm.own_inertia[2]]],
            }
        })
        .collect()
}

/// The mass balance (with the empty weight's built-in slot set).
pub(super) fn mass_balance(bld: &mut Builder, parts: &Parts, point_masses: Vec<PointMass>) -> MassBalance {
    let mass = MassBalance {
        empty_weight: parts.mass.empty_weight,
        empty_cg: parts.mass.cg,
        base_inertia: base_inertia(&parts.mass),
        point_masses,
    };
    bld.set_init(b::EMPTY_WEIGHT, parts.mass.empty_weight);
    // The CG of the loaded aircraft, as JSBSim has it before its first run: the first mass
    // balance takes the tanks' parallel-axis terms about it.
    let mut weight = parts.mass.empty_weight;
    let mut moment = parts.mass.cg.map(|c| c * parts.mass.empty_weight);
    let loads = parts.mass.point_masses.iter().map(|p| (p.weight, p.location)).chain(parts.tanks.iter().map(|t| (t.contents, t.location)));
    for (w, loc) in loads {
        weight += w;
        for k in 0..3 {
            moment[k] += w * loc[k];
        }
    }
    if weight > 0.0 {
        for (k, s) in [b::CG_X, b::CG_Y, b::CG_Z].into_iter().enumerate() {
            bld.set_init(s, moment[k] / weight);
        }
    }
    mass
}

fn set_metric_slots(bld: &mut Builder, m: &Metrics) {
    let set = |bld: &mut Builder, s: Slot, v: f64| bld.set_init(s, v);
    set(bld, b::SW, m.wing_area);
    set(bld, b::VRP_X_IN, m.vrp[0]);
    set(bld, b::VRP_Y_IN, m.vrp[1]);
    set(bld, b::VRP_Z_IN, m.vrp[2]);
    set(bld, b::BW, m.wing_span);
    set(bld, b::CBARW, m.chord);
    set(bld, b::IW_RAD, m.wing_incidence);
    set(bld, b::IW_DEG, m.wing_incidence.to_degrees());
    set(bld, b::SH, m.htail_area);
    set(bld, b::LH, m.htail_arm);
    set(bld, b::SV, m.vtail_area);
    set(bld, b::LV, m.vtail_arm);
    if m.chord > 0.0 {
        set(bld, b::LH_NORM, m.htail_arm / m.chord);
        set(bld, b::LV_NORM, m.vtail_arm / m.chord);
    }
    if m.wing_area > 0.0 && m.chord > 0.0 {
        set(bld, b::VBARH, m.htail_arm * m.htail_area / (m.chord * m.wing_area));
    }
    if m.wing_area > 0.0 && m.wing_span > 0.0 {
        set(bld, b::VBARV, m.vtail_arm * m.vtail_area / (m.wing_span * m.wing_area));
    }
    set(bld, b::ARP_X, m.aero_rp[0]);
    set(bld, b::ARP_Y, m.aero_rp[1]);
    set(bld, b::ARP_Z, m.aero_rp[2]);
    set(bld, b::EYE_X, m.eyepoint[0]);
    set(bld, b::EYE_Y, m.eyepoint[1]);
    set(bld, b::EYE_Z, m.eyepoint[2]);
}

/// The empty aircraft's inertia matrix in body axes. With `negated_crossproduct_inertia`
/// (the default) the file's ixy, ixz, iyz are already the matrix's off-diagonal entries in
/// the structural frame; otherwise they are products of inertia and are negated. Body axes
/// flip x and z, which changes the sign of the xy and yz entries.
fn base_inertia(m: &MassAst) -> [[f64; 3]; 3] {
    let [ixx, iyy, izz, ixy, ixz, iyz] = m.inertia;
    let s = if m.negated_crossproduct { 1.0 } else { -1.0 };
    let (jxy, jxz, jyz) = (-s * ixy, s * ixz, -s * iyz);
    [[ixx, jxy, jxz], [jxy, iyy, jyz], [jxz, jyz, izz]]
}
