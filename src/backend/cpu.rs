//! The CPU executor's trial loop (the twin of shaders/rollout.wgsl and `gpu::rollout`): per
//! decision, observe → pilot (network forward and ε-greedy, or a fixed baseline) → controls →
//! 12 frames of the batched FDM → cost, shaping and the envelope check → one history row.
//! With several worker threads the flights split into one serial batch per thread
//! ([`Batch::compacted`]), each flying its whole trial without waiting for the others; once
//! half a batch's flights have ended the rest move into a compacted batch, so ended flights
//! stop costing frames. A flight computes the same bit for bit in any batch, so neither split
//! changes a result.

use crate::agent::policy;
use crate::backend::history::{Episode, Step};
use crate::backend::rollout::{Flights, Flown, Pilots, Rollout};
use crate::error::Error;
use crate::fdm::cpu::{Batch, Mode};
use crate::fdm::props::b;
use crate::task::baselines::{self, PilotView};
use crate::task::decision::Scorer;
use crate::task::observation::N;
use crate::task::termination::End;
use crate::task::World;
use rayon::prelude::*;

/// The CPU executor as a [`Rollout`]: each call flies a fresh batch of the world's model on
/// the current rayon pool.
#[derive(Debug, Clone, Copy, Default)]
pub struct CpuRollout;

impl Rollout for CpuRollout {
    fn fly(&mut self, world: &World, pilots: &Pilots, flights: &Flights) -> Result<Flown, Error> {
        Ok(Flown { episodes: fly(world, pilots, flights), transfer_s: 0.0 })
    }
}

/// Flies `flights` of `world` by `pilots` on the CPU executor (see the module's doc).
pub fn fly(world: &World, pilots: &Pilots, flights: &Flights) -> Vec<Episode> {
    let n = flights.len();
    if n == 0 {
        return Vec::new();
    }
    let mut batch = Batch::new(world.model.clone(), n);
    batch.seed = pilots.model_seed();
    if let Some(ids) = &flights.instance_of {
        for (lane, id) in ids.iter().enumerate() {
            batch.set(b::INSTANCE, lane, *id as f32);
        }
    }
    let starts: Vec<&[f32]> = flights.start_of.iter().map(|&k| world.starts[k].as_slice()).collect();
    let targets: Vec<[f64; 2]> = flights.start_of.iter().map(|&k| world.targets[k]).collect();
    for (i, s) in starts.iter().enumerate() {
        batch.set_lane_state(i, s);
    }
    let pilot_of = |i: usize| flights.pilot_of[i];
    let threads = rayon::current_num_threads();
    if threads < 2 || n < 2 {
        return fly_serial(world, &mut batch, &starts, &targets, pilots, &pilot_of);
    }
    let size = n.div_ceil(threads.min(n));
    let groups: Vec<std::ops::Range<usize>> = (0..n).step_by(size).map(|a| a..(a + size).min(n)).collect();
    let batch = &batch;
    let flown: Vec<Vec<Episode>> = groups
        .par_iter()
        .map(|r| {
            let mut part = batch.compacted(&r.clone().collect::<Vec<_>>(), false);
            let off = r.start;
            fly_serial(world, &mut part, &starts[r.clone()], &targets[r.clone()], pilots, &|i| pilot_of(off + i))
        })
        .collect();
    flown.into_iter().flatten().collect()
}

/// [`fly`] on the calling thread, flight `i` from `starts[i]` to `targets[i]`. Once half the
/// flights or more have ended, the unfinished ones move into a compacted batch, so ended
/// flights stop costing frames.
fn fly_serial(
    world: &World,
    batch: &mut Batch,
    starts: &[&[f32]],
    targets: &[[f64; 2]],
    pilots: &Pilots,
    pilot_of: &dyn Fn(usize) -> usize,
) -> Vec<Episode> {
    let n = batch.n;
    for (i, s) in starts.iter().enumerate() {
        batch.set_lane_state(i, s);
    }
    let frames = world.frames_per_decision();
    let dt = world.decision_dt();
    let steps_total = world.steps_per_trial();
    let mut scorers: Vec<Scorer> = (0..n).map(|i| Scorer::start(world, targets[i], batch, i)).collect();
    let mut steps: Vec<Vec<Step>> = (0..n).map(|_| Vec::with_capacity(steps_total)).collect();
    let mut ends: Vec<Option<End>> = vec![None; n];
    let mut hold: Vec<(usize, usize)> = vec![(0, 0); n];
    let noop = baselines::noop_index(&world.tableau).unwrap_or(0);
    // The final observation and Q-values of flight `i`, at `lane` of `batch`.
    let final_of = |batch: &Batch, lane: usize, i: usize| -> ([f32; N], Vec<f32>) {
        let raw = world.observer.raw(batch, lane);
        let x = world.observer.scale(&raw);
        let q = match pilots {
            Pilots::Nets { nets, .. } => nets[pilot_of(i)].net.forward(&x).q,
            _ => vec![],
        };
        (x, q)
    };
    let mut finals: Vec<Option<([f32; N], Vec<f32>)>> = vec![None; n];
    // The lane of each flight in the batch being flown: the caller's until most flights
    // have ended, then a compacted copy of the unfinished ones.
    let mut lane: Vec<usize> = (0..n).collect();
    let mut compact: Option<Batch> = None;
    for k in 0..steps_total {
        let cur: &mut Batch = match compact.as_mut() {
            Some(c) => c,
            None => &mut *batch,
        };
        for i in 0..n {
            if ends[i].is_some() {
                continue;
            }
            let raw = world.observer.raw(cur, lane[i]);
            let x = world.observer.scale(&raw);
            let (q, hidden, action, explored) = match pilots {
                Pilots::Nets { nets, eval, trial } => {
                    let a = &nets[pilot_of(i)];
                    let (epsilon, h) = if *eval { (a.eval_epsilon, 1) } else { (a.epsilon, a.explore_hold) };
                    let f = a.net.forward(&x);
                    let (act, explored) = if hold[i].0 > 0 {
                        hold[i].0 -= 1;
                        (hold[i].1, true)
                    } else {
                        let (act, ex) = policy::epsilon_greedy(&f.q, epsilon, a.seed, a.index, *trial, k as u32);
                        if ex && h > 1 {
                            hold[i] = (h - 1, act);
                        }
                        (act, ex)
                    };
                    (f.q, f.hidden, act, explored)
                }
                Pilots::HoldTrim => (vec![], vec![], noop, false),
                Pilots::Proportional(g) => {
                    let view = PilotView::of(cur, lane[i], scorers[i].mach_dot());
                    let act = baselines::proportional(&world.tableau, &view, targets[i][0] as f32, targets[i][1] as f32, g);
                    (vec![], vec![], act, false)
                }
            };
            scorers[i].before(cur, lane[i], k, dt);
            world.controls.apply(cur, lane[i], &world.tableau[action]);
            steps[i].push(Step { x, raw, q, hidden, action, explored, cost: 0.0, shaping: 0.0, h_ft: 0.0, mach: 0.0 });
        }
        if ends.iter().all(|e| e.is_some()) {
            break;
        }
        cur.run(frames, Mode::RUN);
        for i in 0..n {
            if ends[i].is_some() {
                continue;
            }
            let scored = scorers[i].after(world, cur, lane[i], k, steps_total);
            let st = steps[i].last_mut().expect("a step was pushed");
            (st.cost, st.shaping, st.h_ft, st.mach) = (scored.cost, scored.shaping, scored.h_ft, scored.mach);
            ends[i] = scored.end;
            if ends[i].is_some() {
                finals[i] = Some(final_of(cur, lane[i], i));
                // Park the finished instance at its start so it flies benignly (a crashed
                // aircraft diving supersonic costs more to integrate) until the others end.
                cur.set_lane_state(lane[i], starts[i]);
            }
        }
        let active: Vec<usize> = (0..n).filter(|&i| ends[i].is_none()).collect();
        if !active.is_empty() && cur.n > 1 && active.len() * 2 <= cur.n {
            let smaller = cur.compacted(&active.iter().map(|&i| lane[i]).collect::<Vec<_>>(), cur.parallel);
            for (j, &i) in active.iter().enumerate() {
                lane[i] = j;
            }
            compact = Some(smaller);
        }
    }
    let cur: &Batch = compact.as_ref().unwrap_or(batch);
    (0..n)
        .map(|i| {
            let (final_x, final_q) = finals[i].take().unwrap_or_else(|| final_of(cur, lane[i], i));
            Episode { steps: std::mem::take(&mut steps[i]), end: ends[i].unwrap_or(End::TimeLimit), final_x, final_q, target: targets[i] }
        })
        .collect()
}
