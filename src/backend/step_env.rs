//! The task flown one decision at a time by a pilot outside the executor (the Python
//! package's Gymnasium environments): `n` flights of a [`World`] in one CPU batch. Each
//! [`StepEnv::step`] takes one action per flight (or a restart), flies one decision's frames
//! of the whole batch and scores each flight with [`Scorer`], the CPU trial loop's scoring,
//! so a flight computes the same bit for bit as [`super::cpu::fly`] gives the same actions
//! (tests/it/step_env.rs). A restart puts a flight back at a start state by copying it (no
//! re-trim).

use crate::error::Error;
use crate::fdm::cpu::{Batch, Mode};
use crate::fdm::props::b;
use crate::task::actions::Action;
use crate::task::decision::{Scored, Scorer};
use crate::task::observation::N;
use crate::task::World;

/// Instance numbers are below this: the `ftma/instance` property holds them in an f32,
/// exactly up to 2^24.
pub const INSTANCE_LIMIT: u32 = 1 << 24;

/// Where a flight restarts: the index of its start in the world's starts, and the number its
/// model random numbers are keyed on (the `ftma/instance` property: turbulence and sensor
/// noise differ between instance numbers and repeat for the same one).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Restart {
    pub start: usize,
    pub instance: u32,
}

/// `n` flights of a world, stepped decision by decision.
#[derive(Debug, Clone)]
pub struct StepEnv {
    world: World,
    batch: Batch,
    scorers: Vec<Scorer>,
    /// Decisions since each flight's restart.
    decisions: Vec<usize>,
    /// The start each flight restarted at.
    start_of: Vec<usize>,
}

impl StepEnv {
    /// `n` flights of `world`, flight `i` at start 0 with instance number `i`.
    pub fn new(world: World, n: usize) -> Self {
        let batch = Batch::new(world.model.clone(), n);
        let scorers = (0..n).map(|i| Scorer::start(&world, world.targets[0], &batch, i)).collect();
        let mut env = StepEnv { world, batch, scorers, decisions: vec![0; n], start_of: vec![0; n] };
        for i in 0..n {
            env.restart(i, Restart { start: 0, instance: i as u32 }).expect("start 0 exists");
        }
        env
    }

    /// The world flown.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The batch of flights (flight `i` is instance `i`).
    pub fn batch(&self) -> &Batch {
        &self.batch
    }

    /// The number of flights.
    pub fn n(&self) -> usize {
        self.batch.n
    }

    /// Flight `i`'s targets (altitude ft, Mach): its start's.
    pub fn target(&self, i: usize) -> [f64; 2] {
        self.world.targets[self.start_of[i]]
    }

    /// Decisions flight `i` has flown since its restart.
    pub fn decisions(&self, i: usize) -> usize {
        self.decisions[i]
    }

    /// Puts flight `i` at the start `r.start`, keyed on instance number `r.instance`, with its
    /// score cleared. A flight, start or instance number out of range is refused, changing
    /// nothing.
    pub fn restart(&mut self, i: usize, r: Restart) -> Result<(), Error> {
        if i >= self.batch.n {
            return Err(Error::invalid("flight", format!("flight {i} of {}", self.batch.n)));
        }
        self.check(i, &r)?;
        self.batch.set_lane_state(i, &self.world.starts[r.start]);
        self.batch.set(b::INSTANCE, i, r.instance as f32);
        self.scorers[i] = Scorer::start(&self.world, self.world.targets[r.start], &self.batch, i);
        self.decisions[i] = 0;
        self.start_of[i] = r.start;
        Ok(())
    }

    /// Refuses a restart of flight `i` to a start the world does not have, or keyed on an
    /// instance number from [`INSTANCE_LIMIT`] on.
    fn check(&self, i: usize, r: &Restart) -> Result<(), Error> {
        if r.start >= self.world.starts.len() {
            return Err(Error::invalid("start", format!("flight {i}: start {} of a world with {}", r.start, self.world.starts.len())));
        }
        if r.instance >= INSTANCE_LIMIT {
            return Err(Error::invalid("instance", format!("flight {i}: instance {} is not below 2^24", r.instance)));
        }
        Ok(())
    }

    /// Flight `i`'s observation in its units (the observer's variables).
    pub fn raw(&self, i: usize) -> [f32; N] {
        self.world.observer.raw(&self.batch, i)
    }

    /// Flight `i`'s observation scaled to [−1, 1], as a policy sees it.
    pub fn observation(&self, i: usize) -> [f32; N] {
        self.world.observer.scale(&self.raw(i))
    }

    /// One decision of every flight: flight `i` moves its controls by `actions[i]`, or, where
    /// `restarts[i]` is given, is restarted there after the frames instead (its action
    /// ignored, nothing scored). Then the batch flies one decision's frames and each flight
    /// that acted is scored (`None` for a restarted one). `actions` and `restarts` hold one
    /// entry per flight, and every restart must be in range (as for [`StepEnv::restart`]);
    /// otherwise the call is refused and nothing changes.
    pub fn step(&mut self, actions: &[Action], restarts: &[Option<Restart>]) -> Result<Vec<Option<Scored>>, Error> {
        let n = self.batch.n;
        if actions.len() != n || restarts.len() != n {
            return Err(Error::invalid("actions", format!("{} actions and {} restarts for {n} flights", actions.len(), restarts.len())));
        }
        for (i, r) in restarts.iter().enumerate() {
            if let Some(r) = r {
                self.check(i, r)?;
            }
        }
        let (dt, steps_total) = (self.world.decision_dt(), self.world.steps_per_trial());
        for i in (0..n).filter(|&i| restarts[i].is_none()) {
            self.scorers[i].before(&self.batch, i, self.decisions[i], dt);
            self.world.controls.apply(&mut self.batch, i, &actions[i]);
        }
        self.batch.run(self.world.frames_per_decision(), Mode::RUN);
        let mut out = Vec::with_capacity(n);
        for (i, restart) in restarts.iter().enumerate() {
            match restart {
                Some(r) => {
                    self.restart(i, *r)?;
                    out.push(None);
                }
                None => {
                    let k = self.decisions[i];
                    out.push(Some(self.scorers[i].after(&self.world, &self.batch, i, k, steps_total)));
                    self.decisions[i] = k + 1;
                }
            }
        }
        Ok(out)
    }
}
