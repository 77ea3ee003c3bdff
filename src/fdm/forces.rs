//! Aerodynamic force assembly (FGAerodynamics after its functions) and external forces
//! (FGExternalReactions): axis sums → body forces, and moments transferred from the
//! aerodynamic reference point (or force location) to the CG.

use crate::fdm::eom::{cross, dcm_n2b, mul};
use crate::fdm::ir::{ForceAxes, Frame, Model};
use crate::fdm::lane::Lane;
use crate::fdm::mass::structural_to_body;
use crate::fdm::props::b;

/// Wind-to-body rotation (Stevens & Lewis) applied to `v`.
#[inline]
pub fn wind_to_body(alpha: f32, beta: f32, v: [f32; 3]) -> [f32; 3] {
    let (sa, ca) = alpha.sin_cos();
    let (sb, cb) = beta.sin_cos();
    [ca * cb * v[0] - ca * sb * v[1] - sa * v[2], sb * v[0] + cb * v[1], sa * cb * v[0] - sa * sb * v[1] + ca * v[2]]
}

/// Body-to-wind rotation (the transpose of [`wind_to_body`]).
#[inline]
pub fn body_to_wind(alpha: f32, beta: f32, v: [f32; 3]) -> [f32; 3] {
    let (sa, ca) = alpha.sin_cos();
    let (sb, cb) = beta.sin_cos();
    [ca * cb * v[0] + sb * v[1] + sa * cb * v[2], -ca * sb * v[0] + cb * v[1] - sa * sb * v[2], -sa * v[0] + ca * v[2]]
}

/// Stability-to-body rotation (by α about y) applied to `v`.
#[inline]
pub fn stability_to_body(alpha: f32, v: [f32; 3]) -> [f32; 3] {
    let (sa, ca) = alpha.sin_cos();
    [ca * v[0] - sa * v[2], v[1], sa * v[0] + ca * v[2]]
}

fn to_body(frame: Frame, alpha: f32, beta: f32, v: [f32; 3]) -> [f32; 3] {
    match frame {
        Frame::Body | Frame::Local => v,
        Frame::Stability => stability_to_body(alpha, v),
        Frame::Wind => wind_to_body(alpha, beta, v),
    }
}

/// What FGAerodynamics computes at the start of its run from the previous frame's wind-axis
/// forces: the lift coefficient squared (read by induced-drag functions), lift over drag and
/// the load factor (all one frame old, as in JSBSim).
pub fn lift_coefficient(l: &mut Lane) {
    let (drag, lift) = (l.g(b::FWX_AERO), l.g(b::FWZ_AERO));
    let qs = l.g(b::QBAR) * l.g(b::SW);
    if qs > 0.0 {
        let cl = lift / qs;
        l.s(b::CL_SQUARED, cl * cl);
    }
    if drag != 0.0 {
        l.s(b::LOD, (lift / drag).abs());
    }
    let w = l.g(b::WEIGHT);
    if w > 0.0 {
        l.s(b::LOAD_FACTOR, lift / w);
    }
}

/// Assembles the aerodynamic forces and moments for one lane.
pub fn aerodynamics(l: &mut Lane, m: &Model) {
    let a = &m.aero;
    let (alpha, beta) = (l.g(b::ALPHA_RAD), l.g(b::BETA_RAD));
    let raw = [l.g(a.force[0]), l.g(a.force[1]), l.g(a.force[2])];
    // Native force vector: drag and lift (axial and normal) act opposite their axes.
    let native = match a.force_axes {
        ForceAxes::LiftDrag | ForceAxes::AxialNormal => [-raw[0], raw[1], -raw[2]],
        ForceAxes::BodyXyz => raw,
    };
    let mut fb = [0.0f32; 3];
    for k in 0..3 {
        let mut e = [0.0f32; 3];
        e[k] = native[k];
        let c = to_body(a.force_frame[k], alpha, beta, e);
        for j in 0..3 {
            fb[j] += c[j];
        }
    }
    let fw = body_to_wind(alpha, beta, fb);
    l.s(b::FBX_AERO, fb[0]);
    l.s(b::FBY_AERO, fb[1]);
    l.s(b::FBZ_AERO, fb[2]);
    // JSBSim reports wind-axis forces as drag, side force and lift (drag and lift positive).
    l.s(b::FWX_AERO, -fw[0]);
    l.s(b::FWY_AERO, fw[1]);
    l.s(b::FWZ_AERO, -fw[2]);
    let mut mb = [0.0f32; 3];
    for k in 0..3 {
        let mut e = [0.0f32; 3];
        e[k] = l.g(a.moment[k]);
        let c = to_body(a.moment_frame[k], alpha, beta, e);
        for j in 0..3 {
            mb[j] += c[j];
        }
    }
    let cg = [l.g(b::CG_X), l.g(b::CG_Y), l.g(b::CG_Z)];
    let r = structural_to_body([l.g(b::ARP_X), l.g(b::ARP_Y), l.g(b::ARP_Z)], cg);
    let t = cross(r, fb);
    l.s(b::L_AERO, mb[0] + t[0]);
    l.s(b::M_AERO, mb[1] + t[1]);
    l.s(b::N_AERO, mb[2] + t[2]);
}

/// Sums the external forces for one lane.
pub fn external(l: &mut Lane, m: &Model) {
    let mut f = [0.0f32; 3];
    let mut mo = [0.0f32; 3];
    if m.external.iter().any(|x| l.g(x.magnitude) != 0.0) {
        let cg = [l.g(b::CG_X), l.g(b::CG_Y), l.g(b::CG_Z)];
        let c = dcm_n2b([l.g(b::Q0), l.g(b::Q1), l.g(b::Q2), l.g(b::Q3)]);
        let (alpha, beta) = (l.g(b::ALPHA_RAD), l.g(b::BETA_RAD));
        for x in &m.external {
            let mag = l.g(x.magnitude);
            if mag == 0.0 {
                continue;
            }
            let d = l.g3(x.direction);
            let v = [mag * d[0], mag * d[1], mag * d[2]];
            let fb = match x.frame {
                Frame::Local => mul(&c, v),
                other => to_body(other, alpha, beta, v),
            };
            let loc = x.location;
            let r = structural_to_body([loc[0] as f32, loc[1] as f32, loc[2] as f32], cg);
            let t = cross(r, fb);
            for k in 0..3 {
                f[k] += fb[k];
                mo[k] += t[k];
            }
        }
    }
    l.s(b::FBX_EXT, f[0]);
    l.s(b::FBY_EXT, f[1]);
    l.s(b::FBZ_EXT, f[2]);
    l.s(b::L_EXT, mo[0]);
    l.s(b::M_EXT, mo[1]);
    l.s(b::N_EXT, mo[2]);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wind_and_body_rotations_are_inverse() {
        let v = [1.0, -2.0, 3.0];
        let back = body_to_wind(0.3, -0.2, wind_to_body(0.3, -0.2, v));
        for k in 0..3 {
            assert!((back[k] - v[k]).abs() < 1e-5);
        }
        // At α = β = 0 the frames coincide.
        assert_eq!(wind_to_body(0.0, 0.0, v), v);
    }
}
