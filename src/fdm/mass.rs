//! FGMassBalance: weight, CG and inertia from the empty aircraft, point masses and tank
//! contents. As in JSBSim, the tanks' contents are those after the previous frame's
//! Propulsion run, and their parallel-axis terms use the CG of the previous frame.

use crate::fdm::ir::{MassBalance, Tank};
use crate::fdm::lane::Lane;
use crate::fdm::props::b;

/// Pounds to slugs (1 / 32.174049).
pub const LB_TO_SLUG: f32 = 1.0 / 32.174_05;

/// Structural (in, x aft, z up) offset from the CG to body axes (ft, x fwd, z down).
#[inline]
pub fn structural_to_body(r: [f32; 3], cg: [f32; 3]) -> [f32; 3] {
    [-(r[0] - cg[0]) / 12.0, (r[1] - cg[1]) / 12.0, -(r[2] - cg[2]) / 12.0]
}

/// Parallel-axis inertia of a point mass `m` (slug) at body offset `v` (ft).
#[inline]
pub fn point_inertia(m: f32, v: [f32; 3]) -> [f32; 6] {
    // xx, yy, zz, xy, xz, yz entries of the inertia matrix.
    [
        m * (v[1] * v[1] + v[2] * v[2]),
        m * (v[0] * v[0] + v[2] * v[2]),
        m * (v[0] * v[0] + v[1] * v[1]),
        -m * v[0] * v[1],
        -m * v[0] * v[2],
        -m * v[1] * v[2],
    ]
}

fn add(a: &mut [f32; 6], b: [f32; 6]) {
    for k in 0..6 {
        a[k] += b[k];
    }
}

/// Runs MassBalance for one lane.
pub fn mass_balance(l: &mut Lane, mb: &MassBalance, tanks: &[Tank]) {
    let f = |v: [f64; 3]| [v[0] as f32, v[1] as f32, v[2] as f32];
    let cg_old = [l.g(b::CG_X), l.g(b::CG_Y), l.g(b::CG_Z)];
    // Tanks, with last frame's CG.
    let mut tw = 0.0;
    let mut tm = [0.0f32; 3];
    let mut tj = [0.0f32; 6];
    for t in tanks {
        let c = l.g(t.contents);
        let loc = f(t.location);
        tw += c;
        for k in 0..3 {
            tm[k] += c * loc[k];
        }
        add(&mut tj, point_inertia(c * LB_TO_SLUG, structural_to_body(loc, cg_old)));
    }
    let empty = mb.empty_weight as f32;
    let ecg = f(mb.empty_cg);
    let mut weight = empty + tw;
    let mut moment = [empty * ecg[0] + tm[0], empty * ecg[1] + tm[1], empty * ecg[2] + tm[2]];
    for pm in &mb.point_masses {
        let w = l.g(pm.weight);
        let loc = l.g3(pm.location);
        weight += w;
        for k in 0..3 {
            moment[k] += w * loc[k];
        }
    }
    let cg = [moment[0] / weight, moment[1] / weight, moment[2] / weight];
    let bi = mb.base_inertia;
    let mut j = [bi[0][0] as f32, bi[1][1] as f32, bi[2][2] as f32, bi[0][1] as f32, bi[0][2] as f32, bi[1][2] as f32];
    add(&mut j, point_inertia(empty * LB_TO_SLUG, structural_to_body(ecg, cg)));
    for pm in &mb.point_masses {
        let w = l.g(pm.weight);
        let loc = l.g3(pm.location);
        add(&mut j, point_inertia(w * LB_TO_SLUG, structural_to_body(loc, cg)));
        let o = pm.own_inertia;
        add(&mut j, [o[0][0] as f32, o[1][1] as f32, o[2][2] as f32, 0.0, 0.0, 0.0]);
    }
    add(&mut j, tj);
    l.s(b::WEIGHT, weight);
    l.s(b::MASS, weight * LB_TO_SLUG);
    l.s(b::CG_X, cg[0]);
    l.s(b::CG_Y, cg[1]);
    l.s(b::CG_Z, cg[2]);
    let [xx, yy, zz, xy, xz, yz] = j;
    for (s, v) in [(b::IXX, xx), (b::IYY, yy), (b::IZZ, zz), (b::IXY, xy), (b::IXZ, xz), (b::IYZ, yz)] {
        l.s(s, v);
    }
    // Inverse of the symmetric 3×3 by cofactors.
    let c00 = yy * zz - yz * yz;
    let c01 = xz * yz - xy * zz;
    let c02 = xy * yz - xz * yy;
    let det = xx * c00 + xy * c01 + xz * c02;
    let k = 1.0 / det;
    l.s(b::JINV_XX, c00 * k);
    l.s(b::JINV_XY, c01 * k);
    l.s(b::JINV_XZ, c02 * k);
    l.s(b::JINV_YY, (xx * zz - xz * xz) * k);
    l.s(b::JINV_YZ, (xy * xz - xx * yz) * k);
    l.s(b::JINV_ZZ, (xx * yy - xy * xy) * k);
    l.s(b::TOTAL_FUEL, tw);
}
