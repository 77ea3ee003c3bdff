//! Aerodynamic force assembly (FGAerodynamics after its functions) and external forces
//! (FGExternalReactions): axis sums → body forces, and moments transferred from the
//! aerodynamic reference point (or force location) to the CG.

use crate::fdm::eci;
use crate::fdm::eom::{dcm_n2b, quat};
use crate::fdm::ir::{ExternalKind, ForceAxes, Frame, Model};
use crate::fdm::lane::Lane;
use crate::fdm::mass::structural_to_body;
use crate::fdm::props::b;
use glam::Vec3;

/// Wind-to-body rotation (Stevens & Lewis) applied to `v`.
#[inline]
pub fn wind_to_body(alpha: f32, beta: f32, v: Vec3) -> Vec3 {
    let (sa, ca) = alpha.sin_cos();
    let (sb, cb) = beta.sin_cos();
    Vec3::new(ca * cb * v.x - ca * sb * v.y - sa * v.z, sb * v.x + cb * v.y, sa * cb * v.x - sa * sb * v.y + ca * v.z)
}

/// Body-to-wind rotation (the transpose of [`wind_to_body`]).
#[inline]
pub fn body_to_wind(alpha: f32, beta: f32, v: Vec3) -> Vec3 {
    let (sa, ca) = alpha.sin_cos();
    let (sb, cb) = beta.sin_cos();
    Vec3::new(ca * cb * v.x + sb * v.y + sa * cb * v.z, -ca * sb * v.x + cb * v.y - sa * sb * v.z, -sa * v.x + ca * v.z)
}

/// Stability-to-body rotation (by α about y) applied to `v`.
#[inline]
pub fn stability_to_body(alpha: f32, v: Vec3) -> Vec3 {
    let (sa, ca) = alpha.sin_cos();
    Vec3::new(ca * v.x - sa * v.z, v.y, sa * v.x + ca * v.z)
}

fn to_body(frame: Frame, alpha: f32, beta: f32, v: Vec3) -> Vec3 {
    match frame {
        Frame::Body | Frame::Local | Frame::Inertial => v,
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
    let raw = l.v3(a.force);
    // Native force vector: drag and lift (axial and normal) act opposite their axes.
    let native = match a.force_axes {
        ForceAxes::LiftDrag | ForceAxes::AxialNormal => Vec3::new(-raw.x, raw.y, -raw.z),
        ForceAxes::BodyXyz => raw,
    };
    // Each axis in its own frame (the axis sums of one aircraft may mix frames).
    let mut fb = Vec3::ZERO;
    for k in 0..3 {
        let mut e = Vec3::ZERO;
        e[k] = native[k];
        fb += to_body(a.force_frame[k], alpha, beta, e);
    }
    let fw = body_to_wind(alpha, beta, fb);
    l.set_v3([b::FBX_AERO, b::FBY_AERO, b::FBZ_AERO], fb);
    // JSBSim reports wind-axis forces as drag, side force and lift (drag and lift positive).
    l.set_v3([b::FWX_AERO, b::FWY_AERO, b::FWZ_AERO], Vec3::new(-fw.x, fw.y, -fw.z));
    let mut mb = Vec3::ZERO;
    for k in 0..3 {
        let mut e = Vec3::ZERO;
        e[k] = l.g(a.moment[k]);
        mb += to_body(a.moment_frame[k], alpha, beta, e);
    }
    let cg = l.v3([b::CG_X, b::CG_Y, b::CG_Z]);
    let mut r = structural_to_body(l.v3([b::ARP_X, b::ARP_Y, b::ARP_Z]), cg);
    // The reference point shifted aft by `rp_shift` chords (body x points forward).
    r.x -= l.g(a.rp_shift) * l.g(b::CBARW);
    l.set_v3([b::L_AERO, b::M_AERO, b::N_AERO], mb + r.cross(fb));
}

/// Sums the external forces and moments for one lane (FGExternalReactions): each
/// magnitude times its direction, turned from its frame into body axes (FGForce's
/// Transform: LOCAL by Tl2b, WIND by Tw2b, INERTIAL by Ti2b); a force also adds r × F about
/// the CG, a moment is only itself.
pub fn external(l: &mut Lane, m: &Model) {
    let mut f = Vec3::ZERO;
    let mut mo = Vec3::ZERO;
    if m.external.iter().any(|x| l.g(x.magnitude) != 0.0) {
        let cg = l.v3([b::CG_X, b::CG_Y, b::CG_Z]);
        let c = dcm_n2b(quat(l));
        let (alpha, beta) = (l.g(b::ALPHA_RAD), l.g(b::BETA_RAD));
        let (sin_lat, cos_lat) = (l.g(b::LAT0) + l.g(b::DLAT)).sin_cos();
        let eci_axes = eci::ned_axes(sin_lat, cos_lat, eci::eci_longitude(l.g(b::LON0) + l.g(b::DLON), l.g(b::SIM_TIME)));
        for x in &m.external {
            let mag = l.g(x.magnitude);
            if mag == 0.0 {
                continue;
            }
            let v = mag * l.v3(x.direction);
            let vb = match x.frame {
                Frame::Local => c * v,
                Frame::Inertial => c * eci::eci_to_ned(&eci_axes, v),
                other => to_body(other, alpha, beta, v),
            };
            match x.kind {
                ExternalKind::Force => {
                    let r = structural_to_body(l.v3(x.location), cg);
                    f += vb;
                    mo += r.cross(vb);
                }
                ExternalKind::Moment => mo += vb,
            }
        }
    }
    l.set_v3([b::FBX_EXT, b::FBY_EXT, b::FBZ_EXT], f);
    l.set_v3([b::L_EXT, b::M_EXT, b::N_EXT], mo);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wind_and_body_rotations_are_inverse() {
        let v = Vec3::new(1.0, -2.0, 3.0);
        let back = body_to_wind(0.3, -0.2, wind_to_body(0.3, -0.2, v));
        assert!((back - v).abs().max_element() < 1e-5);
        // At α = β = 0 the frames coincide.
        assert_eq!(wind_to_body(0.0, 0.0, v), v);
    }
}
