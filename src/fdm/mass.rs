//! FGMassBalance: weight, CG and inertia from the empty aircraft, point masses and tank
//! contents. As in JSBSim, the tanks' contents are those after the previous frame's
//! Propulsion run, and their parallel-axis terms use the CG of the previous frame. The gas of
//! the gas cells (mass, moment, inertia) is that of the previous frame's BuoyantForces run.

use crate::fdm::ir::{GasTotals, MassBalance, Tank, TankInertia};
use crate::fdm::lane::Lane;
use crate::fdm::props::b;
use glam::Vec3;

/// Pounds to slugs (1 / 32.174049).
pub const LB_TO_SLUG: f32 = 1.0 / 32.174_05;

/// Structural (in, x aft, z up) offset from the CG to body axes (ft, x fwd, z down).
#[inline]
pub fn structural_to_body(r: Vec3, cg: Vec3) -> Vec3 {
    (r - cg) * Vec3::new(-1.0, 1.0, -1.0) / 12.0
}

/// Entries of a symmetric inertia matrix: the diagonal (xx, yy, zz) and the products of
/// inertia (xy, xz, yz), as WGSL's `Inertia6`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Inertia6 {
    pub d: Vec3,
    pub o: Vec3,
}

/// Parallel-axis inertia of a point mass `m` (slug) at body offset `v` (ft).
#[inline]
pub fn point_inertia(m: f32, v: Vec3) -> Inertia6 {
    Inertia6 {
        d: m * Vec3::new(v.y * v.y + v.z * v.z, v.x * v.x + v.z * v.z, v.x * v.x + v.y * v.y),
        o: Vec3::new(-m * v.x * v.y, -m * v.x * v.z, -m * v.y * v.z),
    }
}

/// Sum of two inertias about the same point.
#[inline]
pub fn add6(a: Inertia6, b: Inertia6) -> Inertia6 {
    Inertia6 { d: a.d + b.d, o: a.o + b.o }
}

/// A tank's inertia about its own centre (Ixx, Iyy, Izz; slug·ft²) holding `contents` (lbs),
/// as FGTank::CalculateInertias: a liquid with a radius is a sphere of the tank's radius
/// (scaled by its inertia factor); a cylindrical grain keeps its outer radius and length
/// while its bore grows; an end-burning grain keeps its radius while it shortens.
pub fn tank_own_inertia(law: TankInertia, contents: f32) -> Vec3 {
    let m = contents * LB_TO_SLUG;
    match law {
        TankInertia::None => Vec3::ZERO,
        TankInertia::Snowball { k } => Vec3::splat(m * k),
        TankInertia::Cylindrical { r2, length, density } => {
            let volume = m / density;
            let inner2 = r2 - volume / (std::f32::consts::PI * length);
            let sum = (r2 + inner2) / 144.0;
            let iyy = m * (3.0 * sum + length * length / 144.0) / 12.0;
            Vec3::new(0.5 * m * sum, iyy, iyy)
        }
        TankInertia::EndBurning { r2, density } => {
            let length = m / density / (std::f32::consts::PI * r2);
            let iyy = m * (3.0 * r2 + length * length) / (144.0 * 12.0);
            Vec3::new(0.5 * m * r2 / 144.0, iyy, iyy)
        }
    }
}

/// FGTank::Drain: takes `used` lbs, leaving at least the unusable fuel.
pub fn drain(l: &mut Lane, tank: &Tank, used: f32) {
    let now = l.g(tank.contents);
    if now - used >= tank.unusable {
        l.s(tank.contents, now - used);
    } else if now > tank.unusable {
        l.s(tank.contents, tank.unusable);
    }
}

/// Runs MassBalance for one lane.
pub fn mass_balance(l: &mut Lane, mb: &MassBalance, tanks: &[Tank], gas: Option<GasTotals>) {
    let f = |v: [f64; 3]| Vec3::new(v[0] as f32, v[1] as f32, v[2] as f32);
    let cg_old = l.v3([b::CG_X, b::CG_Y, b::CG_Z]);
    // Tanks, with last frame's CG.
    let mut tw = 0.0;
    let mut fuel = 0.0;
    let mut tm = Vec3::ZERO;
    let mut tj = Inertia6::default();
    for t in tanks {
        let c = l.g(t.contents);
        let loc = f(t.location);
        tw += c;
        tm += c * loc;
        tj = add6(tj, point_inertia(c * LB_TO_SLUG, structural_to_body(loc, cg_old)));
        tj.d += tank_own_inertia(t.inertia, c);
        if !t.oxidizer {
            fuel += c;
        }
    }
    let empty = mb.empty_weight as f32;
    let ecg = f(mb.empty_cg);
    let mut weight = empty + tw;
    let mut moment = empty * ecg + tm;
    for pm in &mb.point_masses {
        let w = l.g(pm.weight);
        weight += w;
        moment += w * l.v3(pm.location);
    }
    if let Some(g) = gas {
        weight += l.g(g.mass) * crate::fdm::ir::buoyancy::SLUG_TO_LB as f32;
        moment += l.v3(g.moment);
    }
    let cg = moment / weight;
    let bi = mb.base_inertia;
    let mut j = Inertia6 {
        d: Vec3::new(bi[0][0] as f32, bi[1][1] as f32, bi[2][2] as f32),
        o: Vec3::new(bi[0][1] as f32, bi[0][2] as f32, bi[1][2] as f32),
    };
    j = add6(j, point_inertia(empty * LB_TO_SLUG, structural_to_body(ecg, cg)));
    for pm in &mb.point_masses {
        let w = l.g(pm.weight);
        j = add6(j, point_inertia(w * LB_TO_SLUG, structural_to_body(l.v3(pm.location), cg)));
        let o = pm.own_inertia;
        j = add6(j, Inertia6 { d: Vec3::new(o[0][0] as f32, o[1][1] as f32, o[2][2] as f32), o: Vec3::ZERO });
    }
    j = add6(j, tj);
    if let Some(g) = gas {
        let i = g.inertia;
        j = add6(j, Inertia6 { d: l.v3([i[0], i[1], i[2]]), o: l.v3([i[3], i[4], i[5]]) });
    }
    write_mass(l, weight, cg, j, fuel);
}

/// [`mass_balance`] on every lane of a chunk `x` of `w` lanes, one term at a time over all
/// lanes (the tanks, the empty aircraft, each point mass, the gas, the inverse), so that
/// each step is a short loop over independent lanes. Every lane computes exactly what
/// [`mass_balance`] computes, with the same operations in the same order.
pub fn mass_balance_chunk(x: &mut [f32], w: usize, mb: &MassBalance, tanks: &[Tank], gas: Option<GasTotals>) {
    const N: usize = 64;
    if w > N || x.len() < b::COUNT as usize * w {
        crate::fdm::lane::for_lanes(x, w, |l| mass_balance(l, mb, tanks, gas));
        return;
    }
    let f = |v: [f64; 3]| Vec3::new(v[0] as f32, v[1] as f32, v[2] as f32);
    fn col(x: &[f32], s: u32, w: usize) -> &[f32] {
        &x[s as usize * w..s as usize * w + w]
    }
    let v3 = |x: &[f32], s: [u32; 3], i: usize| Vec3::new(x[s[0] as usize * w + i], x[s[1] as usize * w + i], x[s[2] as usize * w + i]);
    let cg_old: [Vec3; N] = std::array::from_fn(|i| if i < w { v3(x, [b::CG_X, b::CG_Y, b::CG_Z], i) } else { Vec3::ZERO });
    // Tanks, with last frame's CG.
    let mut tw = [0.0f32; N];
    let mut fuel = [0.0f32; N];
    let mut tm = [Vec3::ZERO; N];
    let mut tj = [Inertia6::default(); N];
    for t in tanks {
        let contents = col(x, t.contents, w);
        let loc = f(t.location);
        for i in 0..w {
            let c = contents[i];
            tw[i] += c;
            tm[i] += c * loc;
            tj[i] = add6(tj[i], point_inertia(c * LB_TO_SLUG, structural_to_body(loc, cg_old[i])));
            tj[i].d += tank_own_inertia(t.inertia, c);
            if !t.oxidizer {
                fuel[i] += c;
            }
        }
    }
    let empty = mb.empty_weight as f32;
    let ecg = f(mb.empty_cg);
    let mut weight = [0.0f32; N];
    let mut moment = [Vec3::ZERO; N];
    for i in 0..w {
        weight[i] = empty + tw[i];
        moment[i] = empty * ecg + tm[i];
    }
    for pm in &mb.point_masses {
        let pw = col(x, pm.weight, w);
        for i in 0..w {
            weight[i] += pw[i];
            moment[i] += pw[i] * v3(x, pm.location, i);
        }
    }
    if let Some(g) = gas {
        let gm = col(x, g.mass, w);
        for i in 0..w {
            weight[i] += gm[i] * crate::fdm::ir::buoyancy::SLUG_TO_LB as f32;
            moment[i] += v3(x, g.moment, i);
        }
    }
    let cg: [Vec3; N] = std::array::from_fn(|i| moment[i] / weight[i]);
    let bi = mb.base_inertia;
    let base = Inertia6 {
        d: Vec3::new(bi[0][0] as f32, bi[1][1] as f32, bi[2][2] as f32),
        o: Vec3::new(bi[0][1] as f32, bi[0][2] as f32, bi[1][2] as f32),
    };
    let mut j = [base; N];
    for i in 0..w {
        j[i] = add6(j[i], point_inertia(empty * LB_TO_SLUG, structural_to_body(ecg, cg[i])));
    }
    for pm in &mb.point_masses {
        let pw = col(x, pm.weight, w);
        let o = pm.own_inertia;
        let own = Inertia6 { d: Vec3::new(o[0][0] as f32, o[1][1] as f32, o[2][2] as f32), o: Vec3::ZERO };
        for i in 0..w {
            j[i] = add6(j[i], point_inertia(pw[i] * LB_TO_SLUG, structural_to_body(v3(x, pm.location, i), cg[i])));
            j[i] = add6(j[i], own);
        }
    }
    for i in 0..w {
        j[i] = add6(j[i], tj[i]);
    }
    if let Some(g) = gas {
        let gi = g.inertia;
        for (i, ji) in j.iter_mut().enumerate().take(w) {
            *ji = add6(*ji, Inertia6 { d: v3(x, [gi[0], gi[1], gi[2]], i), o: v3(x, [gi[3], gi[4], gi[5]], i) });
        }
    }
    for i in 0..w {
        let mut l = crate::fdm::lane::Lane { x: &mut *x, w, i };
        write_mass(&mut l, weight[i], cg[i], j[i], fuel[i]);
    }
}

/// Writes the weight, mass, CG, inertia, its inverse and the fuel of a lane.
#[inline]
fn write_mass(l: &mut Lane, weight: f32, cg: Vec3, j: Inertia6, fuel: f32) {
    l.s(b::WEIGHT, weight);
    l.s(b::MASS, weight * LB_TO_SLUG);
    l.set_v3([b::CG_X, b::CG_Y, b::CG_Z], cg);
    l.set_v3([b::IXX, b::IYY, b::IZZ], j.d);
    l.set_v3([b::IXY, b::IXZ, b::IYZ], j.o);
    // Inverse of the symmetric J by cofactors: with columns c0, c1, c2, the rows of J⁻¹ are
    // (c1 × c2, c2 × c0, c0 × c1) / det and det = c0 · (c1 × c2). Only the upper triangle is kept.
    let (xx, yy, zz, xy, xz, yz) = (j.d.x, j.d.y, j.d.z, j.o.x, j.o.y, j.o.z);
    let (c0, c1, c2) = (Vec3::new(xx, xy, xz), Vec3::new(xy, yy, yz), Vec3::new(xz, yz, zz));
    let r0 = c1.cross(c2);
    let k = 1.0 / c0.dot(r0);
    l.set_v3([b::JINV_XX, b::JINV_XY, b::JINV_XZ], r0 * k);
    let (r1, r2) = (c2.cross(c0) * k, c0.cross(c1) * k);
    l.s(b::JINV_YY, r1.y);
    l.s(b::JINV_YZ, r1.z);
    l.s(b::JINV_ZZ, r2.z);
    l.s(b::TOTAL_FUEL, fuel);
}
