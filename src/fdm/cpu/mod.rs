//! The batched CPU executor: N instances of one model, in chunks of up to [`ops::MAX_W`]
//! lanes stored as structure of arrays, chunks spread over threads.

pub(crate) mod ops;

use crate::fdm::atmosphere;
use crate::fdm::ir::Model;
use crate::fdm::lane::for_lanes;
use crate::fdm::outputs::Outputs;
use crate::fdm::props::b;
use rayon::prelude::*;
use std::sync::Arc;

/// JSBSim's default frame time step (s).
pub const DT: f32 = 1.0 / 120.0;

/// How a frame runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode {
    /// Time step (s); 0 holds the state (no integration; engines in their trim phase).
    pub dt: f32,
    /// Time step the flight-control components use (s). JSBSim's components keep the dt of
    /// load time, so they step even while integration is suspended (run_ic, trim).
    pub fcs_dt: f32,
    /// JSBSim's trim status: kinematics jump, filters and actuators are at steady state.
    pub trimming: bool,
    /// FGPropulsion::GetSteadyState before this frame's propulsion: each propeller engine
    /// marched in 0.5 s steps to its steady state (JSBSim's trim calls it when it sets the
    /// throttles, once per engine; see [`crate::fdm::trim`]).
    pub steady: bool,
}

impl Mode {
    /// A normal frame at JSBSim's default rate.
    pub const RUN: Mode = Mode { dt: DT, fcs_dt: DT, trimming: false, steady: false };
    /// An initialisation pass (JSBSim's run_ic): every model once with dt = 0.
    pub const INIT: Mode = Mode { dt: 0.0, fcs_dt: DT, trimming: false, steady: false };
    /// A frame of a trim evaluation (JSBSim's `Initialize` + `Run` while trimming).
    pub const TRIM: Mode = Mode { dt: 0.0, fcs_dt: DT, trimming: true, steady: false };
    /// A trim frame whose propulsion first marches the propeller engines to their steady
    /// state (FGPropulsion::GetSteadyState, which JSBSim's trim runs after setting the
    /// throttles).
    pub const TRIM_STEADY: Mode = Mode { dt: 0.0, fcs_dt: DT, trimming: true, steady: true };
}

/// One chunk of lanes.
#[derive(Debug, Clone, PartialEq)]
pub struct Chunk {
    /// Lanes (instances) in use.
    pub lanes: usize,
    /// Slot-major data: slot `s` of lane `i` at `s * w + i`, `w` = capacity.
    pub x: Vec<f32>,
}

/// N instances of one model.
#[derive(Debug, Clone)]
pub struct Batch {
    pub model: Arc<Model>,
    /// Number of instances.
    pub n: usize,
    /// Lanes per chunk.
    pub w: usize,
    pub chunks: Vec<Chunk>,
    /// Seed of the models' random numbers.
    pub seed: u32,
    /// `run` spreads the chunks over the worker threads (false: the calling thread runs
    /// them all, for a batch that is itself one thread's share of a larger job).
    pub parallel: bool,
}

/// A copy of every instance's state.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    pub chunks: Vec<Chunk>,
}

impl Batch {
    /// `n` instances at the model's load-time state, in chunks of up to [`ops::MAX_W`]
    /// lanes, at least one chunk per worker thread when there are enough instances.
    pub fn new(model: Arc<Model>, n: usize) -> Self {
        Self::build(model, n, true)
    }

    /// `n` instances in chunks of up to [`ops::MAX_W`] lanes, run on the calling thread.
    pub fn new_serial(model: Arc<Model>, n: usize) -> Self {
        Self::build(model, n, false)
    }

    fn build(model: Arc<Model>, n: usize, parallel: bool) -> Self {
        let threads = if parallel { rayon::current_num_threads().max(1) } else { 1 };
        let w = ops::MAX_W.min(n.max(1).div_ceil(threads).max(1));
        let ns = model.n_slots();
        // The fixed kernels index slots without bounds checks (see `fdm::lane::Lane`).
        assert!(ns >= b::COUNT as usize && model.kernel_slots().iter().all(|&s| (s as usize) < ns), "model slot out of range");
        let init = model.initial_state();
        let n_chunks = n.max(1).div_ceil(w);
        let chunks = (0..n_chunks)
            .map(|c| {
                let lanes = (n - c * w).min(w);
                let mut x = vec![0.0f32; ns * w];
                for (s, v) in init.iter().enumerate() {
                    x[s * w..(s + 1) * w].fill(*v);
                }
                for i in 0..w {
                    x[b::INSTANCE as usize * w + i] = (c * w + i.min(lanes.max(1) - 1)) as f32;
                }
                Chunk { lanes, x }
            })
            .collect();
        Batch { model, n, w, chunks, seed: 0, parallel }
    }

    #[inline]
    fn place(&self, inst: usize) -> (usize, usize) {
        (inst / self.w, inst % self.w)
    }

    /// Reads a slot of an instance.
    pub fn get(&self, slot: u32, inst: usize) -> f32 {
        let (c, i) = self.place(inst);
        self.chunks[c].x[slot as usize * self.w + i]
    }

    /// Writes a slot of an instance.
    pub fn set(&mut self, slot: u32, inst: usize, v: f32) {
        let (c, i) = self.place(inst);
        let w = self.w;
        self.chunks[c].x[slot as usize * w + i] = v;
    }

    /// Writes a slot of every instance.
    pub fn set_all(&mut self, slot: u32, v: f32) {
        let w = self.w;
        for ch in &mut self.chunks {
            ch.x[slot as usize * w..(slot as usize + 1) * w].fill(v);
        }
    }

    /// Runs `f` on every lane of every chunk (the per-lane kernels' view).
    pub fn for_each_lane(&mut self, mut f: impl FnMut(&mut crate::fdm::lane::Lane)) {
        let w = self.w;
        for ch in &mut self.chunks {
            for_lanes(&mut ch.x, w, &mut f);
        }
    }

    /// All slots of one instance.
    pub fn lane_state(&self, inst: usize) -> Vec<f32> {
        let (c, i) = self.place(inst);
        (0..self.model.n_slots()).map(|s| self.chunks[c].x[s * self.w + i]).collect()
    }

    /// Overwrites all slots of one instance (keeping its instance number).
    pub fn set_lane_state(&mut self, inst: usize, state: &[f32]) {
        let (c, i) = self.place(inst);
        let w = self.w;
        let x = &mut self.chunks[c].x;
        for (s, v) in state.iter().enumerate() {
            if s as u32 != b::INSTANCE {
                x[s * w + i] = *v;
            }
        }
    }

    /// A new batch holding copies of the instances `lanes` of this one (every slot, the
    /// instance number included, and the random seed), in that order: the trainer moves its
    /// unfinished flights into one when most of a batch has finished, so finished lanes stop
    /// costing frames, and splits a batch into one serial batch per thread. Each instance
    /// computes the same either way. The copy runs in parallel if `parallel`.
    pub fn compacted(&self, lanes: &[usize], parallel: bool) -> Batch {
        let mut out = Batch::build(self.model.clone(), lanes.len(), parallel);
        out.seed = self.seed;
        for (j, &l) in lanes.iter().enumerate() {
            for (s, v) in self.lane_state(l).into_iter().enumerate() {
                out.set(s as u32, j, v);
            }
        }
        out
    }

    /// Copies every instance's state.
    pub fn snapshot(&self) -> Snapshot {
        Snapshot { chunks: self.chunks.clone() }
    }

    /// Restores a snapshot taken from this batch.
    pub fn restore(&mut self, s: &Snapshot) {
        for (dst, src) in self.chunks.iter_mut().zip(&s.chunks) {
            dst.x.copy_from_slice(&src.x);
        }
    }

    /// Runs `frames` frames in `mode` on every instance (chunks in parallel).
    pub fn run(&mut self, frames: usize, mode: Mode) {
        let (m, w, seed) = (&*self.model, self.w, self.seed);
        if self.chunks.len() == 1 || !self.parallel {
            for ch in &mut self.chunks {
                run_frames(m, &mut ch.x, w, frames, mode, seed);
            }
            return;
        }
        self.chunks.par_iter_mut().for_each(|ch| run_frames(m, &mut ch.x, w, frames, mode, seed));
    }

    /// Runs each model's state preparation (initial derivatives) as JSBSim does after an
    /// initial condition or trim: integrator histories take the current derivatives.
    pub fn init_histories(&mut self) {
        let w = self.w;
        for ch in &mut self.chunks {
            for_lanes(&mut ch.x, w, crate::fdm::eom::init_histories);
        }
    }

    /// Instances flagged diverged (a non-finite state).
    pub fn diverged(&self) -> Vec<usize> {
        (0..self.n).filter(|&i| self.get(b::DIVERGED, i) != 0.0).collect()
    }
}

/// `frames` frames on one chunk: the output-only built-ins the model does not read are
/// computed on the last frame only ([`crate::fdm::outputs`]).
fn run_frames(m: &Model, x: &mut [f32], w: usize, frames: usize, mode: Mode, seed: u32) {
    let every = Outputs::every_frame(m);
    for k in 0..frames {
        run_frame_with(m, x, w, mode, seed, if k + 1 == frames { Outputs::ALL } else { every });
    }
}

/// One JSBSim frame (`FGFDMExec::Run`) on one chunk, models in JSBSim's order:
/// Propagate, Atmosphere, FCS, MassBalance, Auxiliary, Propulsion, Aerodynamics,
/// ExternalReactions, BuoyantForces, Accelerations.
pub fn run_frame(m: &Model, x: &mut [f32], w: usize, mode: Mode, seed: u32) {
    run_frame_with(m, x, w, mode, seed, Outputs::ALL);
}

/// [`run_frame`], computing only the groups of output-only built-ins in `o`.
fn run_frame_with(m: &Model, x: &mut [f32], w: usize, mode: Mode, seed: u32, o: Outputs) {
    use crate::fdm::{aux, eom, forces, mass, propulsion};
    if mode.dt > 0.0 {
        for_lanes(x, w, |l| eom::propagate(l, mode.dt));
    }
    for_lanes(x, w, |l| {
        eom::derived_with(l, o);
        if m.orbital {
            crate::fdm::orbit::orbital(l);
        }
        let a = atmosphere::atmosphere(l.g(b::H_SL_FT), l.g(b::DELTA_T));
        l.s(b::T_R, a.t);
        l.s(b::P_PSF, a.p);
        l.s(b::RHO, a.rho);
        l.s(b::A_FPS, a.a);
        l.s(b::T_SL, a.t_sl);
        l.s(b::RHO_SL, a.rho_sl);
        l.s(b::A_SL, a.a_sl);
        l.s(b::THETA_ATM, a.t / a.t_sl);
        l.s(b::SIGMA, a.rho / a.rho_sl);
        l.s(b::DELTA_ATM, a.p / l.g(b::P_SL));
        l.s(b::A_RATIO, a.a / a.a_sl);
        l.s(b::DENSITY_ALT, a.density_altitude);
        l.s(b::PRESSURE_ALT, a.pressure_altitude);
        l.s(b::KIN_VISC, a.kinematic_viscosity);
        l.s(b::DT, mode.dt);
        crate::fdm::winds::winds(l, mode.dt, seed);
        crate::fdm::cosine_gust::cosine_gust(l, mode.dt);
    });
    let ctx = ops::OpCtx { dt: mode.fcs_dt, trim: mode.trimming, axes: &m.axes, tables: &m.tables, seed };
    // FGFCS first copies the engine commands to the positions; channels may override.
    for (cmd, pos) in m.engine_command_pairs() {
        let (cmd, pos) = (cmd as usize, pos as usize);
        x.copy_within(cmd * w..(cmd + 1) * w, pos * w);
    }
    ops::run(&m.fcs, x, w, &ctx);
    mass::mass_balance_chunk(x, w, &m.mass, &m.tanks, m.buoyancy.totals);
    for_lanes(x, w, |l| aux::auxiliary(l, &m.metrics, o));
    ops::run(&m.propulsion_fns, x, w, &ctx);
    propulsion::propulsion_chunk(x, w, m, mode.dt, mode.trimming, mode.steady);
    for_lanes(x, w, forces::lift_coefficient);
    ops::run(&m.aero_fns, x, w, &ctx);
    for_lanes(x, w, |l| {
        forces::aerodynamics(l, m);
        forces::external(l, m);
        crate::fdm::buoyancy::buoyant_forces_first(l, &m.buoyancy, mode.dt);
    });
    ops::run(&m.buoyancy.ballonet_fns, x, w, &ctx);
    for_lanes(x, w, |l| {
        crate::fdm::buoyancy::buoyant_forces_finish(l, &m.buoyancy, mode.dt);
        eom::accelerations(l);
        let bad = !(l.g(b::VN_DOT).is_finite() && l.g(b::VD_DOT).is_finite() && l.g(b::QIDOT).is_finite() && l.g(b::H_SL_FT).is_finite());
        if bad {
            l.s(b::DIVERGED, 1.0);
        }
    });
}
