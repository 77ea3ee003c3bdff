//! [`crate::fdm::ir::Op::Measure`]: a dedicated sensor's measurement (accelerometer, gyro,
//! magnetometer) over all lanes; twin of `op_measure_*` in shaders/ops_measure.wgsl.

use super::columns::at;
use crate::fdm::eom::dcm_n2b;
use crate::fdm::ir::{Measure, MeasuredVector, Slot};
use crate::fdm::mass::structural_to_body;
use crate::fdm::props::b;
use glam::{Quat, Vec3};

/// The body vector a sensor measures, for lane `i` of a chunk of `w` lanes.
pub(super) fn measured(what: &MeasuredVector, x: &[f32], w: usize, i: usize) -> Vec3 {
    let g = |s: Slot| x[at(s, w) + i];
    let v3 = |s: [Slot; 3]| Vec3::new(g(s[0]), g(s[1]), g(s[2]));
    match what {
        MeasuredVector::Accel { location } => {
            let cg = v3([b::CG_X, b::CG_Y, b::CG_Z]);
            let r = structural_to_body(Vec3::from_array(*location), cg);
            let wi = v3([b::PI, b::QI, b::RI]);
            let wd = v3([b::PIDOT, b::QIDOT, b::RIDOT]);
            v3([b::BODY_AX, b::BODY_AY, b::BODY_AZ]) + wd.cross(r) + wi.cross(wi.cross(r))
        }
        MeasuredVector::Gyro => v3([b::PI, b::QI, b::RI]),
        MeasuredVector::Mag { field } => {
            let q = Quat::from_xyzw(g(b::Q1), g(b::Q2), g(b::Q3), g(b::Q0));
            dcm_n2b(q) * v3(*field)
        }
    }
}

/// [`crate::fdm::ir::Op::Measure`].
pub(super) fn op_measure(p: &Measure, x: &mut [f32], w: usize) {
    let row = Vec3::from_array(p.row);
    for i in 0..w {
        let v = measured(&p.what, x, w, i);
        x[at(p.out, w) + i] = row.dot(v);
    }
}
