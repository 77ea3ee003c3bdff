//! FGTurboProp's behaviour for one engine: its phases (off, run, spin-up, start, trim), N1
//! by exponential seeking, the power table against engine rpm and N1 scaled by EnginePowerVC,
//! fuel flow through the combustion efficiency, the beta range and reverse power, and the
//! torque limiter (IELU). The inter-turbine, engine and oil temperatures feed nothing else
//! in JSBSim and are not modelled. Computed in f64 from the f32 state; in its trim phase
//! (a frame with dt = 0) the engine gives no power, as JSBSim's does.

use crate::fdm::ir::TurbopropParams;
use crate::fdm::turbine::seek;

/// The engine's phases, as JSBSim numbers them in ftma's phase slot.
pub const OFF: f64 = 0.0;
pub const RUN: f64 = 1.0;
pub const SPIN_UP: f64 = 2.0;
pub const START: f64 = 3.0;
pub const TRIM: f64 = 4.0;

/// The engine's carried state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurbopropState {
    pub phase: f64,
    pub n1: f64,
    pub running: bool,
    pub cutoff: bool,
    pub starter: bool,
    pub start_time: f64,
    pub old_throttle: f64,
    pub ielu_intervent: bool,
    pub fuel_flow_pph: f64,
    pub combustion_efficiency: f64,
}

/// What the engine reads this frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurbopropInputs {
    pub throttle: f64,
    pub reversed: bool,
    pub starved: bool,
    /// Dynamic pressure (psf), for windmilling.
    pub qbar: f64,
    /// Engine rpm.
    pub rpm: f64,
    /// EnginePowerVC's value.
    pub power_vc: f64,
    /// The propeller's torque of the last frame (lbf·ft), for the limiter.
    pub torque: f64,
}

/// JSBSim's exponential seek toward `target` with time constants (s) up and down.
fn exp_seek(v: f64, target: f64, accel_tau: f64, decel_tau: f64, dt: f64) -> f64 {
    if v > target {
        (v - target) * (-dt / decel_tau).exp() + target
    } else if v < target {
        (target - v) * (1.0 - (-dt / accel_tau).exp()) + v
    } else {
        v
    }
}

fn power(p: &TurbopropParams, i: &TurbopropInputs, n1: f64) -> f64 {
    (p.power_rpm_n1.value(i.rpm, n1) * i.power_vc).min(p.max_power)
}

/// One frame of the engine with time step `dt` (s); updates `st`, returns the shaft power
/// (hp).
pub fn turboprop(p: &TurbopropParams, st: &mut TurbopropState, i: &TurbopropInputs, dt: f64) -> f64 {
    let mut throttle = i.throttle;
    if i.reversed {
        throttle =
            if throttle < p.beta_range_end { 0.0 } else { (throttle - p.beta_range_end) / (1.0 - p.beta_range_end) * p.reverse_max_power };
    }
    if st.phase == TRIM && dt > 0.0 {
        if st.running && !i.starved {
            st.phase = RUN;
            st.n1 = p.idle_n1;
            st.cutoff = false;
        } else {
            st.phase = OFF;
            st.cutoff = true;
        }
    }
    if !st.running && st.starter && st.phase == OFF {
        st.phase = SPIN_UP;
        if st.start_time < 0.0 {
            st.start_time = 0.0;
        }
    }
    if !st.running && !st.cutoff && st.n1 > 15.0 {
        st.phase = START;
        st.start_time = -1.0;
    }
    if st.cutoff && st.phase != SPIN_UP {
        st.phase = OFF;
    }
    if dt == 0.0 {
        st.phase = TRIM;
    }
    if i.starved {
        st.phase = OFF;
    }
    if p.ielu_max_torque > 0.0 {
        if i.torque.abs() > p.ielu_max_torque && throttle >= st.old_throttle {
            throttle = st.old_throttle - 0.1 * dt;
            st.ielu_intervent = true;
        } else if st.ielu_intervent && throttle >= st.old_throttle {
            throttle = st.old_throttle + 0.05 * dt;
            st.ielu_intervent = true;
        } else {
            st.ielu_intervent = false;
        }
        st.old_throttle = throttle;
    }
    let delay = p.idle_max_delay;
    if st.phase == OFF {
        st.running = false;
        st.fuel_flow_pph = seek(st.fuel_flow_pph as f32, 0.0, 800.0, 800.0, dt as f32) as f64;
        st.n1 = exp_seek(st.n1, i.qbar / 15.0, delay * 2.5, delay * 5.0, dt);
        return if i.rpm > 5.0 { -0.012 } else { 0.0 };
    }
    if st.phase == RUN {
        st.running = true;
        st.starter = false;
        st.n1 = exp_seek(st.n1, p.idle_n1 + throttle * (p.max_n1 - p.idle_n1), delay, delay * 2.4, dt);
        let hp = power(p, i, st.n1);
        st.combustion_efficiency = p.combustion_efficiency.value(st.n1, 0.0);
        st.fuel_flow_pph = p.psfc / st.combustion_efficiency * hp;
        if st.cutoff || i.starved {
            st.phase = OFF;
        }
        return hp;
    }
    if st.phase == SPIN_UP {
        st.running = false;
        st.fuel_flow_pph = 0.0;
        st.n1 = exp_seek(st.n1, p.starter_n1, delay * 6.0, delay * 2.4, dt);
        let hp = power(p, i, st.n1);
        if st.start_time >= 0.0 {
            st.start_time += dt;
        }
        if st.start_time > p.max_starting_time && p.max_starting_time > 0.0 {
            st.phase = OFF;
            st.start_time = -1.0;
        }
        return hp;
    }
    if st.phase == START {
        if st.n1 > 15.0 && !i.starved {
            if st.n1 < p.idle_n1 {
                let hp = power(p, i, st.n1);
                st.n1 = exp_seek(st.n1, p.idle_n1 * 1.1, delay * 4.0, delay * 2.4, dt);
                st.combustion_efficiency = p.combustion_efficiency.value(st.n1, 0.0);
                st.fuel_flow_pph = p.psfc / st.combustion_efficiency * hp;
                return hp;
            }
            st.phase = RUN;
            st.running = true;
            st.starter = false;
            st.fuel_flow_pph = 0.0;
        } else {
            st.phase = OFF;
            st.starter = false;
        }
        return 0.0;
    }
    0.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fdm::ir::KernelTable;

    fn pt6() -> TurbopropParams {
        TurbopropParams {
            idle_n1: 60.0,
            max_n1: 100.0,
            max_power: 680.0,
            psfc: 0.615,
            idle_max_delay: 1.0,
            max_starting_time: 20.0,
            starter_n1: 20.0,
            ielu_max_torque: 0.0,
            beta_range_end: 0.64,
            reverse_max_power: 0.6,
            power_rpm_n1: KernelTable::D2 { rows: vec![0.0, 2000.0], cols: vec![60.0, 100.0], data: vec![0.5, 0.5, 30.0, 640.0] },
            combustion_efficiency: KernelTable::D1 { keys: vec![60.0, 100.0], values: vec![0.25, 1.0] },
            power_vc: 0,
        }
    }

    fn state() -> TurbopropState {
        TurbopropState {
            phase: TRIM,
            n1: 0.0,
            running: true,
            cutoff: false,
            starter: false,
            start_time: -1.0,
            old_throttle: 0.0,
            ielu_intervent: false,
            fuel_flow_pph: 0.0,
            combustion_efficiency: 1.0,
        }
    }

    const INPUTS: TurbopropInputs =
        TurbopropInputs { throttle: 1.0, reversed: false, starved: false, qbar: 100.0, rpm: 2000.0, power_vc: 1.0, torque: 0.0 };

    #[test]
    fn the_trim_phase_gives_no_power_and_the_first_frame_after_it_starts_from_idle() {
        let p = pt6();
        let mut st = state();
        assert_eq!(turboprop(&p, &mut st, &INPUTS, 0.0), 0.0);
        assert_eq!(st.phase, TRIM);
        let hp = turboprop(&p, &mut st, &INPUTS, 1.0 / 120.0);
        assert_eq!(st.phase, RUN);
        // N1 left idle (60 %) toward 100 % with a 1 s time constant.
        assert!(st.n1 > 60.0 && st.n1 < 61.0, "{}", st.n1);
        assert!(hp > 30.0 && hp < 50.0, "{hp}");
    }

    #[test]
    fn running_long_enough_reaches_full_power_and_the_limiter_holds_the_throttle() {
        let mut p = pt6();
        let mut st = state();
        for _ in 0..3000 {
            turboprop(&p, &mut st, &INPUTS, 1.0 / 120.0);
        }
        let hp = turboprop(&p, &mut st, &INPUTS, 1.0 / 120.0);
        assert!((st.n1 - 100.0).abs() < 1e-3 && (hp - 640.0).abs() < 0.1, "{} {hp}", st.n1);
        p.ielu_max_torque = 1000.0;
        let high = TurbopropInputs { torque: -1500.0, ..INPUTS };
        st.old_throttle = 1.0;
        turboprop(&p, &mut st, &high, 0.5);
        assert!(st.ielu_intervent && (st.old_throttle - 0.95).abs() < 1e-12, "{}", st.old_throttle);
    }
}
