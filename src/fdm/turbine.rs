//! FGTurbine's behaviour for one engine and one lane: phases (off, run, trim), spool
//! dynamics by rate-limited seeking, the rpm-squared thrust law, fuel flow, and the three
//! afterburner methods. Units as JSBSim: lbf, % rpm, pph.

use crate::fdm::ir::{EngineSlots, TurbineParams};
use crate::fdm::lane::Lane;
use crate::fdm::props::b;

/// Moves `x` toward `target` by at most `up·dt` (rising) or `down·dt` (falling).
#[inline]
pub fn seek(x: f32, target: f32, up: f32, down: f32, dt: f32) -> f32 {
    if x > target {
        (x - down * dt).max(target)
    } else if x < target {
        (x + up * dt).min(target)
    } else {
        x
    }
}

/// JSBSim's default spool rate (%/s) when the file gives no spool function.
#[inline]
pub fn default_spool_rate(k: f32, bypass_ratio: f32, n2norm: f32, sigma: f32) -> f32 {
    let n = (n2norm + 0.1).min(1.0);
    k * 90.0 / (bypass_ratio + 3.0) / (1.0 + 3.0 * (1.0 - n).powi(3) + (1.0 - sigma))
}

/// Corrected TSFC of a numeric `tsfc`: tsfc·√(T/389.7)·(0.84 + (1 − N2norm)²).
#[inline]
pub fn corrected_tsfc(tsfc: f32, t_rankine: f32, n2norm: f32) -> f32 {
    tsfc * (t_rankine / 389.7).sqrt() * (0.84 + (1.0 - n2norm) * (1.0 - n2norm))
}

fn fn_or(l: &Lane, s: Option<u32>, default: f32) -> f32 {
    s.map_or(default, |s| l.g(s))
}

/// Calculates the engine for one frame and returns its thrust (lbf, before the thruster).
/// `trim` selects JSBSim's trim phase (thrust straight from the throttle, no lag).
pub fn turbine(l: &mut Lane, p: &TurbineParams, s: &EngineSlots, dt: f32, trim: bool) -> f32 {
    let mut throttle = l.g(s.throttle_pos);
    let augment_cmd = if throttle > 1.0 { throttle - 1.0 } else { 0.0 };
    throttle = throttle.min(1.0);
    let n1_factor = p.max_n1 - p.idle_n1;
    let n2_factor = p.max_n2 - p.idle_n2;
    let idle = p.mil_thrust * fn_or(l, p.idle_thrust_fn, 0.0);
    let mil = (p.mil_thrust - idle) * fn_or(l, p.mil_thrust_fn, 0.0);
    let aug_max = p.max_thrust * fn_or(l, p.aug_thrust_fn, 0.0);
    let t_r = l.g(b::T_R);
    let tsfc_at = |l: &Lane, n2norm: f32| match p.tsfc_fn {
        Some(f) => l.g(f),
        None => corrected_tsfc(p.tsfc, t_r, n2norm),
    };
    let atsfc = fn_or(l, p.atsfc_fn, p.atsfc);
    let idle_ff = p.idle_fuel_flow;
    let running = l.g(s.running) != 0.0 && l.g(s.starved) == 0.0;
    let mut augmentation = l.g(s.augmentation) != 0.0;
    let injecting = p.injected && l.g(s.injection_cmd) != 0.0;

    if trim {
        let n2 = p.idle_n2 + throttle * n2_factor;
        let n2norm = (n2 - p.idle_n2) / n2_factor;
        let mut thrust = (idle + mil * n2norm * n2norm) * (1.0 - p.bleed);
        if p.aug_method == 1 {
            augmentation = throttle > 0.99 && n2 > 97.0;
        }
        if p.augmented && augmentation && p.aug_method < 2 {
            thrust = aug_max;
        }
        if p.aug_method == 2 && augment_cmd > 0.0 {
            thrust += (aug_max - thrust) * augment_cmd;
        }
        if injecting {
            thrust *= fn_or(l, p.injection_fn, 1.0);
        }
        if l.g(s.running) != 0.0 {
            l.s(s.n2, n2);
            l.s(s.n1, p.idle_n1 + throttle * n1_factor);
            let ff = if augmentation || augment_cmd > 0.0 { thrust * atsfc } else { (thrust * tsfc_at(l, n2norm)).max(idle_ff) };
            l.s(s.fuel_flow_pph, ff);
        }
        l.s(s.augmentation, if augmentation { 1.0 } else { 0.0 });
        l.s(s.spooled, 0.0);
        l.s(s.thrust, thrust);
        return thrust;
    }
    if !running {
        // Off: spools wind down toward windmilling rpm, no fuel, no thrust.
        let qbar = l.g(b::QBAR);
        let (n1, n2) = (l.g(s.n1), l.g(s.n2));
        let (w1, w2) = if p.disable_windmill { (0.0, 0.0) } else { (qbar / 10.0, qbar / 15.0) };
        l.s(s.n1, seek(n1, w1, n1 / 2.0, n1 / 2.0, dt));
        l.s(s.n2, seek(n2, w2, n2 / 2.0, n2 / 2.0, dt));
        l.s(s.fuel_flow_pph, seek(l.g(s.fuel_flow_pph), 0.0, 1000.0, 10000.0, dt));
        l.s(s.augmentation, 0.0);
        l.s(s.spooled, 1.0);
        l.s(s.thrust, 0.0);
        return 0.0;
    }
    let (mut n1, mut n2) = (l.g(s.n1), l.g(s.n2));
    if l.g(s.spooled) == 0.0 {
        // First frame after a trim: snap the spools to the throttle.
        n2 = p.idle_n2 + throttle * n2_factor;
        n1 = p.idle_n1 + throttle * n1_factor;
        l.s(s.spooled, 1.0);
    }
    let (mut f1, mut f2) = (n1_factor, n2_factor);
    if injecting {
        f1 += p.injection_n1_inc;
        f2 += p.injection_n2_inc;
    }
    let sigma = l.g(b::SIGMA);
    let n2norm_now = (n2 - p.idle_n2) / n2_factor;
    let n2_up = fn_or(l, p.n2_spool_up_fn, default_spool_rate(1.0, p.bypass_ratio, n2norm_now, sigma));
    let n2_down = fn_or(l, p.n2_spool_down_fn, default_spool_rate(3.0, p.bypass_ratio, n2norm_now, sigma));
    let n1_up = fn_or(l, p.n1_spool_up_fn, default_spool_rate(1.0, p.bypass_ratio, n2norm_now, sigma));
    let n1_down = fn_or(l, p.n1_spool_down_fn, default_spool_rate(2.4, p.bypass_ratio, n2norm_now, sigma));
    n2 = seek(n2, p.idle_n2 + throttle * f2, n2_up, n2_down, dt);
    n1 = seek(n1, p.idle_n1 + throttle * f1, n1_up, n1_down, dt);
    let n2norm = (n2 - p.idle_n2) / f2;
    let mut thrust = idle + mil * n2norm * n2norm;
    let mut ff = l.g(s.fuel_flow_pph);
    if !augmentation {
        ff = seek(ff, thrust * tsfc_at(l, n2norm), 1000.0, 10000.0, dt).max(idle_ff);
        thrust *= 1.0 - p.bleed;
        l.s(s.epr, 1.0 + thrust / p.mil_thrust);
    }
    if p.aug_method == 1 {
        augmentation = throttle > 0.99 && n2 > 97.0;
    }
    if p.augmented && augmentation && p.aug_method < 2 {
        thrust = aug_max;
        ff = seek(ff, thrust * atsfc, 5000.0, 10000.0, dt);
    }
    if p.aug_method == 2 {
        if augment_cmd > 0.0 {
            augmentation = true;
            thrust += (aug_max - thrust) * augment_cmd;
            ff = seek(ff, thrust * atsfc, 5000.0, 10000.0, dt);
        } else {
            augmentation = false;
        }
    }
    if injecting {
        let timer = l.g(s.injection_timer) + dt;
        l.s(s.injection_timer, timer);
        if timer < p.injection_time {
            thrust *= fn_or(l, p.injection_fn, 1.0);
        }
    }
    l.s(s.n1, n1);
    l.s(s.n2, n2);
    l.s(s.fuel_flow_pph, ff);
    l.s(s.augmentation, if augmentation { 1.0 } else { 0.0 });
    l.s(s.thrust, thrust);
    thrust
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seek_is_rate_limited_and_does_not_overshoot() {
        assert_eq!(seek(0.0, 10.0, 100.0, 1.0, 0.05), 5.0);
        assert_eq!(seek(0.0, 10.0, 1000.0, 1.0, 0.05), 10.0);
        assert_eq!(seek(10.0, 0.0, 1.0, 100.0, 0.05), 5.0);
    }

    #[test]
    fn default_spool_rate_f100() {
        // jsbsim-semantics.md §1.3.3: F100 (BPR 0.4) at sea level, 26.5 %/s near full rpm.
        assert!((default_spool_rate(1.0, 0.4, 1.0, 1.0) - 26.47).abs() < 0.01);
        // Measured in JSBSim: 0.17907 %/frame at N2norm 0.7185, sigma 0.78610.
        let r = default_spool_rate(1.0, 0.4, 0.718_53, 0.786_10) / 120.0;
        assert!((r - 0.179_07).abs() < 2e-4, "{r}");
    }

    #[test]
    fn tsfc_correction_f100_8000ft() {
        // §1.3.4: 0.74·√(490.15/389.7)·(0.84 + 0.2815²) = 0.7629.
        assert!((corrected_tsfc(0.74, 490.15, 1.0 - 0.2815) - 0.7629).abs() < 1e-4);
    }
}
