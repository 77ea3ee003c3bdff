//! A propeller driven by a piston engine, a turboprop (or a turbine's output) on one lane:
//! the lane's slots read into [`crate::fdm::piston`], [`crate::fdm::turboprop`] and
//! [`crate::fdm::propeller`], one frame run, the state and the
//! properties written back; JSBSim's GetSteadyState (engine and propeller marched in 0.5 s
//! steps until the thrust holds to 1e-4 lbf for 120 steps, at most 6,000) and InitRunning.

use crate::fdm::ir::{Bldc, Electric, Engine, Piston, Propeller, TurbineParams, Turboprop};
use crate::fdm::lane::Lane;
use crate::fdm::mass::structural_to_body;
use crate::fdm::piston::{piston, PistonInputs, PistonState, HP_TO_FTLBS, INHG_TO_PA, PSF_TO_PA};
use crate::fdm::propeller::{propeller, thruster_transform, PropInputs, PropOutputs, PropState};
use crate::fdm::props::b;
use crate::fdm::turboprop::{turboprop, TurbopropInputs, TurbopropState};
use glam::{DVec3, Vec3};

/// GetSteadyState's time step (s), its thrust tolerance (lbf), and its step counts.
pub const STEADY_DT: f64 = 0.5;
const STEADY_TOL: f64 = 0.0001;
const STEADY_HOLD: u32 = 120;
const STEADY_MAX: u32 = 6000;

fn v3(l: &Lane, s: [u32; 3]) -> DVec3 {
    l.v3(s).as_dvec3()
}

struct Drive {
    piston: PistonState,
    prop: PropState,
    inputs: PistonInputs,
    turboprop: Option<(TurbopropState, TurbopropInputs)>,
    air: PropInputs,
}

/// Watts per horsepower, JSBSim's `hptowatts`.
pub const WATTS_PER_HP: f64 = 745.7;

/// What turns the propeller: a piston engine, a turboprop, a turbine's output (JSBSim
/// hands a turbine's thrust value to its thruster, which a propeller reads as ft·lbf/s) or
/// an electric motor.
#[derive(Clone, Copy)]
pub enum Power<'a> {
    Piston(&'a Piston),
    Turboprop(&'a Turboprop),
    Turbine(f64),
    Electric(&'a Electric),
    Bldc(&'a Bldc),
}

fn read_turboprop(l: &Lane, e: &Engine, t: &Turboprop, pr: &Propeller) -> (TurbopropState, TurbopropInputs) {
    let s = &e.slots;
    let st = TurbopropState {
        phase: l.g(t.s.phase) as f64,
        n1: l.g(s.n1) as f64,
        running: l.g(s.running) != 0.0,
        cutoff: l.g(t.s.cutoff) != 0.0,
        starter: l.g(s.starter) != 0.0,
        start_time: l.g(t.s.start_time) as f64,
        old_throttle: l.g(t.s.old_throttle) as f64,
        ielu_intervent: l.g(t.s.ielu_intervent) != 0.0,
        fuel_flow_pph: l.g(s.fuel_flow_pph) as f64,
        combustion_efficiency: l.g(t.s.combustion_efficiency) as f64,
    };
    let inputs = TurbopropInputs {
        throttle: l.g(s.throttle_pos) as f64,
        reversed: l.g(t.s.reversed) != 0.0,
        starved: l.g(s.starved) != 0.0,
        qbar: l.g(b::QBAR) as f64,
        rpm: l.g(pr.s.rpm) as f64 * pr.p.gear_ratio,
        power_vc: l.g(t.p.power_vc) as f64,
        torque: l.g(pr.s.torque) as f64,
    };
    (st, inputs)
}

fn write_turboprop(l: &mut Lane, e: &Engine, t: &Turboprop, st: &TurbopropState) {
    let s = &e.slots;
    l.s(t.s.phase, st.phase as f32);
    l.s(s.n1, st.n1 as f32);
    l.s(s.running, if st.running { 1.0 } else { 0.0 });
    l.s(t.s.cutoff, if st.cutoff { 1.0 } else { 0.0 });
    l.s(s.starter, if st.starter { 1.0 } else { 0.0 });
    l.s(t.s.start_time, st.start_time as f32);
    l.s(t.s.old_throttle, st.old_throttle as f32);
    l.s(t.s.ielu_intervent, if st.ielu_intervent { 1.0 } else { 0.0 });
    l.s(s.fuel_flow_pph, st.fuel_flow_pph as f32);
    l.s(s.fuel_flow_pps, (st.fuel_flow_pph / 3600.0) as f32);
    l.s(t.s.combustion_efficiency, st.combustion_efficiency as f32);
}

fn read(l: &Lane, e: &Engine, power: Power, pr: &Propeller) -> Drive {
    let (tmap, mixture, magnetos, starter_gain, boost_speed, v_dot_air) = match power {
        Power::Piston(p) => (
            l.g(p.s.tmap) as f64,
            l.g(p.s.mixture_pos) as f64,
            l.g(p.s.magnetos) as f64,
            l.g(p.s.starter_gain) as f64,
            l.g(p.s.boost_speed) as f64,
            l.g(p.s.v_dot_air) as f64,
        ),
        Power::Turboprop(_) | Power::Turbine(_) | Power::Electric(_) | Power::Bldc(_) => (0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };
    let turboprop = match power {
        Power::Turboprop(t) => Some(read_turboprop(l, e, t, pr)),
        _ => None,
    };
    let reversed = turboprop.as_ref().is_some_and(|(_, i)| i.reversed);
    let s = &e.slots;
    let loc = e.thruster.location;
    let cg = l.v3([b::CG_X, b::CG_Y, b::CG_Z]);
    let hub = structural_to_body(Vec3::new(loc[0] as f32, loc[1] as f32, loc[2] as f32), cg).as_dvec3();
    let prop = PropState { rpm: l.g(pr.s.rpm) as f64, pitch: l.g(pr.s.blade_angle) as f64 };
    Drive {
        piston: PistonState {
            tmap,
            running: l.g(s.running) != 0.0,
            fuel_flow_lbs: l.g(s.fuel_flow_pph) as f64 / 3600.0,
            boost_speed,
            v_dot_air,
        },
        inputs: PistonInputs {
            p_amb: l.g(b::P_PSF) as f64 * PSF_TO_PA,
            p_total: l.g(b::PT_PSF) as f64 * PSF_TO_PA,
            t_amb: l.g(b::T_R) as f64 / 1.8,
            throttle: l.g(s.throttle_pos) as f64,
            mixture,
            magnetos,
            starter: l.g(s.starter) != 0.0,
            starter_gain,
            starved: l.g(s.starved) != 0.0,
            rpm: prop.rpm * pr.p.gear_ratio,
        },
        prop,
        turboprop,
        air: PropInputs {
            aero_uvw: v3(l, [b::U_AERO, b::V_AERO, b::W_AERO]),
            aero_pqr: v3(l, [b::P_AERO, b::Q_AERO, b::R_AERO]),
            pqr_i: v3(l, [b::PI, b::QI, b::RI]),
            rho: l.g(b::RHO) as f64,
            sound_speed: l.g(b::A_FPS) as f64,
            hub,
            transform: thruster_transform(pr.p.roll, l.g(s.pitch_angle) as f64, l.g(s.yaw_angle) as f64),
            advance: l.g(pr.s.advance_pos) as f64,
            feathered: l.g(pr.s.feather_pos) != 0.0,
            reversed,
            reverse_coef: if reversed { l.g(e.slots.throttle_pos) as f64 } else { 0.0 },
        },
    }
}

/// One step of the engine and its propeller; returns the engine's power (hp), manifold
/// pressure and the propeller's outputs.
fn step(d: &mut Drive, power: Power, pr: &Propeller, dt: f64) -> (f64, f64, PropOutputs) {
    let (hp, map_pa, shaft) = drive_power(d, power, pr, dt);
    (hp, map_pa, turn(d, pr, shaft, dt))
}

/// The engine's half of [`step`]: its power (hp), manifold pressure and shaft power
/// (ft·lbf/s).
fn drive_power(d: &mut Drive, power: Power, pr: &Propeller, dt: f64) -> (f64, f64, f64) {
    match power {
        Power::Piston(p) => {
            d.inputs.rpm = d.prop.rpm * pr.p.gear_ratio;
            let out = piston(&p.p, &mut d.piston, &d.inputs, dt);
            let mut shaft = out.hp * HP_TO_FTLBS;
            if d.inputs.rpm <= 0.1 {
                shaft = shaft.max(0.0);
            }
            (out.hp, out.map_pa, shaft)
        }
        Power::Turboprop(t) => {
            let (st, i) = d.turboprop.as_mut().expect("read with the turboprop");
            i.rpm = d.prop.rpm * pr.p.gear_ratio;
            let hp = turboprop(&t.p, st, i, dt);
            let mut shaft = hp * HP_TO_FTLBS;
            if i.rpm <= 0.1 {
                shaft = shaft.max(0.0);
            }
            (hp, 0.0, shaft)
        }
        Power::Turbine(v) => (0.0, 0.0, v),
        // FGElectric: the rated power times the throttle position (hp = W / 745.7).
        Power::Electric(el) => {
            let hp = el.power_watts * d.inputs.throttle / WATTS_PER_HP;
            (hp, 0.0, hp * HP_TO_FTLBS)
        }
        // FGBrushLessDCMotor: the propeller's rpm sets the back EMF, the current and the
        // torque; the "manifold pressure" slot carries the current (A) out.
        Power::Bldc(m) => {
            let (power, current, hp) = m.shaft_power(d.prop.rpm, d.inputs.throttle);
            (hp, current, power)
        }
    }
}

/// The propeller's half of [`step`], turned by `shaft` (ft·lbf/s).
fn turn(d: &mut Drive, pr: &Propeller, shaft: f64, dt: f64) -> PropOutputs {
    let prop = propeller(&pr.p, &mut d.prop, &d.air, shaft, dt);
    if let Some((_, i)) = d.turboprop.as_mut() {
        i.torque = prop.torque;
    }
    prop
}

fn write_state(l: &mut Lane, e: &Engine, power: Power, pr: &Propeller, d: &Drive) {
    if let Power::Piston(p) = power {
        l.s(p.s.tmap, d.piston.tmap as f32);
        l.s(p.s.boost_speed, d.piston.boost_speed as f32);
        l.s(p.s.v_dot_air, d.piston.v_dot_air as f32);
        l.s(e.slots.running, if d.piston.running { 1.0 } else { 0.0 });
        l.s(e.slots.fuel_flow_pph, (d.piston.fuel_flow_lbs * 3600.0) as f32);
        l.s(e.slots.fuel_flow_pps, d.piston.fuel_flow_lbs as f32);
    }
    if let (Power::Turboprop(t), Some((st, _))) = (power, &d.turboprop) {
        write_turboprop(l, e, t, st);
    }
    l.s(pr.s.rpm, d.prop.rpm as f32);
    l.s(pr.s.engine_rpm, (d.prop.rpm * pr.p.gear_ratio) as f32);
    l.s(pr.s.blade_angle, d.prop.pitch as f32);
}

/// One frame of a propeller and what drives it, with time step `dt` (s): state and
/// properties written back; returns the propeller's outputs for the force assembly.
pub fn prop_frame(l: &mut Lane, e: &Engine, power: Power, pr: &Propeller, dt: f64) -> PropOutputs {
    let mut d = read(l, e, power, pr);
    let (hp, map_pa, out) = step(&mut d, power, pr, dt);
    write_state(l, e, power, pr, &d);
    write_outputs(l, e, power, pr, hp, map_pa, &out);
    out
}

/// [`prop_frame`] on every lane of a chunk `x` of `w` lanes, lane `i`'s outputs in `out[i]`,
/// two lanes at a time: both lanes' reads, both engines, both propellers, both write-backs.
/// Each lane computes what [`prop_frame`] computes, in the same order; only the two lanes
/// interleave, so that the long chains of divisions of their engines (and propellers)
/// overlap in the processor.
pub fn prop_frames(x: &mut [f32], w: usize, e: &Engine, power: Power, pr: &Propeller, dt: f64, out: &mut Vec<PropOutputs>) {
    out.clear();
    let mut i = 0;
    while i + 1 < w {
        let mut da = read(&Lane { x: &mut *x, w, i }, e, power, pr);
        let mut db = read(&Lane { x: &mut *x, w, i: i + 1 }, e, power, pr);
        let (ha, hb) = (drive_power(&mut da, power, pr, dt), drive_power(&mut db, power, pr, dt));
        let (pa, pb) = (turn(&mut da, pr, ha.2, dt), turn(&mut db, pr, hb.2, dt));
        for (k, d, h, p) in [(i, &da, ha, &pa), (i + 1, &db, hb, &pb)] {
            let mut l = Lane { x: &mut *x, w, i: k };
            write_state(&mut l, e, power, pr, d);
            write_outputs(&mut l, e, power, pr, h.0, h.1, p);
        }
        out.extend([pa, pb]);
        i += 2;
    }
    if i < w {
        let mut l = Lane { x: &mut *x, w, i };
        out.push(prop_frame(&mut l, e, power, pr, dt));
    }
}

/// The engine's and propeller's outputs of a step, as their properties.
fn write_outputs(l: &mut Lane, e: &Engine, power: Power, pr: &Propeller, hp: f64, map_pa: f64, out: &PropOutputs) {
    match power {
        Power::Piston(p) => {
            l.s(p.s.power_hp, hp as f32);
            l.s(p.s.map_pa, map_pa as f32);
            l.s(p.s.map_inhg, (map_pa / INHG_TO_PA) as f32);
        }
        Power::Turboprop(t) => l.s(t.s.power_hp, hp as f32),
        Power::Electric(el) => l.s(el.power_hp, hp as f32),
        Power::Bldc(m) => {
            l.s(m.power_hp, hp as f32);
            l.s(m.current, map_pa as f32);
        }
        Power::Turbine(_) => {}
    }
    l.s(e.slots.thrust, out.thrust as f32);
    l.s(pr.s.advance_ratio, out.advance_ratio as f32);
    l.s(pr.s.thrust_coefficient, out.thrust_coefficient as f32);
    l.s(pr.s.helical_tip_mach, out.helical_tip_mach as f32);
    l.s(pr.s.induced_velocity, out.induced_velocity as f32);
    l.s(pr.s.power_required, out.power_required as f32);
    l.s(pr.s.torque, out.torque as f32);
}

/// JSBSim's GetSteadyState for one engine: the engine and propeller marched in 0.5 s steps
/// until the thrust changes by less than 1e-4 lbf for more than 120 steps (at most 6,000),
/// the state kept (in f64 throughout, written back once).
pub fn steady_state(l: &mut Lane, e: &Engine, power: Power, pr: &Propeller) {
    march_to_steady_state(l, e, power, pr, None);
}

/// GetSteadyState, with (throttle, mixture) in place of the lane's positions when given.
fn march_to_steady_state(l: &mut Lane, e: &Engine, power: Power, pr: &Propeller, controls: Option<(f64, f64)>) {
    let mut d = read(l, e, power, pr);
    if let Some((throttle, mixture)) = controls {
        d.inputs.throttle = throttle;
        d.inputs.mixture = mixture;
        if let Some((_, i)) = d.turboprop.as_mut() {
            i.throttle = throttle;
        }
    }
    let outputs = settle(&mut d, pr, || power);
    write_state(l, e, power, pr, &d);
    if let Some((hp, map_pa, out)) = outputs {
        write_outputs(l, e, power, pr, hp, map_pa, &out);
    }
}

/// GetSteadyState's march of one engine and its propeller: 0.5 s steps, each driven by the
/// power `power` gives for it, until the thrust holds to [`STEADY_TOL`] for more than
/// [`STEADY_HOLD`] steps (at most [`STEADY_MAX`]); the last step's outputs.
fn settle<'a>(d: &mut Drive, pr: &Propeller, mut power: impl FnMut() -> Power<'a>) -> Option<(f64, f64, PropOutputs)> {
    let (mut last, mut steady_count) = (0.0f64, 0u32);
    let mut outputs = None;
    for _ in 0..STEADY_MAX {
        let (hp, map_pa, out) = step(d, power(), pr, STEADY_DT);
        let thrust = out.thrust;
        outputs = Some((hp, map_pa, out));
        if (last - thrust).abs() < STEADY_TOL {
            steady_count += 1;
            if steady_count > STEADY_HOLD {
                break;
            }
        } else {
            steady_count = 0;
        }
        last = thrust;
    }
    outputs
}

/// JSBSim's InitRunning for a piston engine: both magnetos on, the propeller at twice idle
/// rpm, running; then its steady state at full throttle and a mixture of 1.3 × the
/// pressure ratio. Those two are the propulsion model's inputs only: the flight controls
/// keep their commands, which the next frame copies in again.
pub fn init_running(l: &mut Lane, e: &Engine, p: &Piston, pr: &Propeller) {
    l.s(p.s.magnetos, 3.0);
    l.s(pr.s.rpm, (2.0 * p.p.idle_rpm / pr.p.gear_ratio) as f32);
    l.s(e.slots.running, 1.0);
    let mixture = l.g(b::DELTA_ATM) as f64 * 1.3;
    march_to_steady_state(l, e, Power::Piston(p), pr, Some((1.0, mixture)));
}

/// JSBSim's InitRunning for a turboprop: fuel on, running, one frame at dt = 0 (its trim
/// phase), then its steady state at full throttle (the propulsion model's input only).
pub fn init_running_turboprop(l: &mut Lane, e: &Engine, t: &Turboprop, pr: &Propeller) {
    l.s(t.s.cutoff, 0.0);
    l.s(e.slots.running, 1.0);
    let (mut st, i) = read_turboprop(l, e, t, pr);
    turboprop(&t.p, &mut st, &TurbopropInputs { throttle: 1.0, ..i }, 0.0);
    write_turboprop(l, e, t, &st);
    march_to_steady_state(l, e, Power::Turboprop(t), pr, Some((1.0, 0.0)));
}

/// JSBSim's InitRunning for a turbine_engine driving a propeller (the C130's T56), then
/// the propulsion model's steady state. FGTurbine::InitRunning sets the spools from the
/// throttle position of its last frame and leaves the engine in its run phase, so
/// GetSteadyState's march runs the engine's run phase at full throttle: the spools climb at
/// their spool-up rates, 0.5 s a step, and the propeller spins up with them. (A march whose
/// engine starts at full power instead, as one after a trim frame does, can throw a
/// propeller at rest into a cycle between 0 rpm and far beyond its governed speed: the
/// trim's marches then never reach the propeller's steady state.) Full throttle is the
/// propulsion model's input only: the throttle position is put back afterwards.
pub fn init_running_turbine(l: &mut Lane, e: &Engine, t: &TurbineParams, pr: &Propeller) {
    let s = &e.slots;
    let throttle = l.g(s.throttle_pos);
    l.s(s.running, 1.0);
    l.s(s.n2, t.idle_n2 + throttle * (t.max_n2 - t.idle_n2));
    l.s(s.n1, t.idle_n1 + throttle * (t.max_n1 - t.idle_n1));
    l.s(s.spooled, 1.0);
    l.s(s.throttle_pos, 1.0);
    let mut d = read(l, e, Power::Turbine(0.0), pr);
    let outputs = settle(&mut d, pr, || Power::Turbine(crate::fdm::turbine::turbine(l, t, s, STEADY_DT as f32, false) as f64));
    write_state(l, e, Power::Turbine(0.0), pr, &d);
    if let Some((hp, map_pa, out)) = outputs {
        write_outputs(l, e, Power::Turbine(0.0), pr, hp, map_pa, &out);
    }
    l.s(s.throttle_pos, throttle);
}

/// JSBSim's InitRunning for an electric motor (FGElectric or a brushless DC motor): nothing
/// of its own, then the propulsion model's steady state at full throttle (the model's input
/// only).
pub fn init_running_electric(l: &mut Lane, e: &Engine, power: Power, pr: &Propeller) {
    march_to_steady_state(l, e, power, pr, Some((1.0, 0.0)));
}
