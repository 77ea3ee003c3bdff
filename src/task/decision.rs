//! One flight's score, decision by decision: the cost with its running state (the integral
//! term), the Mach rate from the last decision, the shaping term γΦ(s') − Φ(s) plus any
//! capture bonus, and the envelope and time-limit check. The CPU trial loop
//! (`backend::cpu`) and the stepped task (`backend::step_env`, behind the Python
//! environments) both score with it, so a flight scores the same whoever chooses its actions.

use crate::fdm::cpu::Batch;
use crate::fdm::props::b;
use crate::task::cost::{Cost, CostState};
use crate::task::termination::End;
use crate::task::World;

/// What one decision led to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scored {
    /// Raw cost of the state the decision led to (0 where it is not finite).
    pub cost: f64,
    /// Shaping term γΦ(s') − Φ(s) plus any capture bonus of s' (reward units).
    pub shaping: f64,
    /// Altitude after the decision (ft).
    pub h_ft: f32,
    /// Mach after the decision.
    pub mach: f32,
    /// Why the flight ended with this decision, if it did.
    pub end: Option<End>,
}

/// The running score of one flight.
#[derive(Debug, Clone, PartialEq)]
pub struct Scorer {
    cost: Cost,
    prev_mach: f32,
    mach_dot: f32,
    /// Φ of the state before the decision under way (from [`Scorer::before`]).
    phi0: f64,
}

/// The cost's view of instance `lane` of `batch` at time `t` (s) with Mach rate `mach_dot`.
fn cost_state(batch: &Batch, lane: usize, mach_dot: f32, t: f32) -> CostState {
    CostState {
        h_ft: batch.get(b::H_SL_FT, lane),
        mach: batch.get(b::MACH, lane),
        hdot_fps: batch.get(b::H_DOT, lane),
        mach_dot,
        vt_fps: batch.get(b::VT, lane),
        t,
    }
}

impl Scorer {
    /// A flight of `world` to `target` (altitude ft, Mach) starting at instance `lane` of
    /// `batch` (already in its start state).
    pub fn start(world: &World, target: [f64; 2], batch: &Batch, lane: usize) -> Self {
        Scorer { cost: Cost::new(&world.cost, &world.task).to(target), prev_mach: batch.get(b::MACH, lane), mach_dot: 0.0, phi0: 0.0 }
    }

    /// The Mach rate over the last decision (1/s; 0 before the first).
    pub fn mach_dot(&self) -> f32 {
        self.mach_dot
    }

    /// Notes the state before decision `k` (decisions of `dt` s), at `lane` of `batch`.
    pub fn before(&mut self, batch: &Batch, lane: usize, k: usize, dt: f64) {
        self.phi0 = self.cost.potential(&cost_state(batch, lane, self.mach_dot, (k as f64 * dt) as f32));
    }

    /// Scores decision `k` of `world` (of `steps_total` in a trial) from the state it led to,
    /// at `lane` of `batch`.
    pub fn after(&mut self, world: &World, batch: &Batch, lane: usize, k: usize, steps_total: usize) -> Scored {
        let dt = world.decision_dt();
        let m = batch.get(b::MACH, lane);
        self.mach_dot = ((m - self.prev_mach) as f64 / dt) as f32;
        self.prev_mach = m;
        let after = cost_state(batch, lane, self.mach_dot, ((k + 1) as f64 * dt) as f32);
        let c = self.cost.step(&after, dt);
        let phi1 = self.cost.potential(&after);
        let end = match world.envelope.check(batch, lane) {
            Some(e) => Some(e),
            None if k + 1 == steps_total => Some(End::TimeLimit),
            None => None,
        };
        Scored {
            cost: if c.is_finite() { c } else { 0.0 },
            shaping: world.shaping_gamma * phi1 - self.phi0 + self.cost.bonus(&after),
            h_ft: after.h_ft,
            mach: after.mach,
            end,
        }
    }
}
