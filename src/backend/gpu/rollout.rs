//! Whole trials of agent pilots on the GPU: the twin of `backend::cpu::fly` for
//! `Pilots::Nets` (fixed baseline pilots fly on the CPU executor). Weights and masks go up once per trial; every decision of every agent
//! (observe, Q-network, ε-greedy, controls, 12 frames, cost, termination) runs on the device
//! without a round trip; the history (scaled and raw observation, Q-values, hidden
//! activations, action, explored flag, cost, shaping, altitude and Mach, validity) comes back
//! once per trial, or in chunks of decisions when a trial's history exceeds the budget.

use super::batch::{bind, Entry, GpuBatch};
use super::codegen::{Keep, KernelOptions, TaskSpec};
use super::context::GpuContext;
use super::layout::{end_of_code, AgentParams, HistLayout, Params, RollState};
use crate::backend::cpu;
use crate::backend::history::{Episode, Step};
use crate::backend::rollout::{Flights, Flown, NetPilot, Pilots, Rollout};
use crate::error::Error;
use crate::task::observation::N;
use crate::task::World;
use rayon::prelude::*;
use std::sync::Arc;

/// Default history budget (MiB): the device memory one chunk of history rows may use
/// (`FTMA_GPU_HISTORY_MB` overrides).
pub const DEFAULT_HISTORY_MB: usize = 256;
/// Decisions per dispatch (`FTMA_GPU_DECISIONS_PER_DISPATCH` overrides): long dispatches
/// amortise launch cost; short ones stay under driver limits (lavapipe silently stops an
/// invocation after 65,535 loop iterations, about 50 decisions of the F-16).
pub const DEFAULT_DECISIONS_PER_DISPATCH: usize = 10;

/// The GPU rollout: one [`GpuBatch`] per population size, built on first use.
pub struct GpuRollout {
    pub ctx: Arc<GpuContext>,
    /// History chunk budget (bytes).
    pub history_budget: usize,
    pub decisions_per_dispatch: usize,
    batch: Option<GpuBatch>,
    /// The start states now in the batch's STARTS buffer (flattened).
    starts_written: Vec<f32>,
    /// Decisions per history chunk of the last trial (for reports).
    pub last_chunk_decisions: usize,
    /// The two read-back buffers of the double-buffered history, kept between trials.
    staging: Vec<wgpu::Buffer>,
    /// Rows without the hidden activations, which the host recomputes from each row's
    /// inputs (`FTMA_GPU_HISTORY_HIDDEN=recompute`; default `rows`: they come back).
    pub recompute_hidden: bool,
}

fn env_usize(name: &str, default: usize) -> usize {
    std::env::var(name).ok().and_then(|v| v.trim().parse().ok()).filter(|v: &usize| *v > 0).unwrap_or(default)
}

impl GpuRollout {
    pub fn new(ctx: Arc<GpuContext>) -> Self {
        GpuRollout {
            ctx,
            history_budget: env_usize("FTMA_GPU_HISTORY_MB", DEFAULT_HISTORY_MB) << 20,
            decisions_per_dispatch: env_usize("FTMA_GPU_DECISIONS_PER_DISPATCH", DEFAULT_DECISIONS_PER_DISPATCH),
            batch: None,
            starts_written: Vec::new(),
            last_chunk_decisions: 0,
            staging: Vec::new(),
            recompute_hidden: std::env::var("FTMA_GPU_HISTORY_HIDDEN").is_ok_and(|v| v.trim() == "recompute"),
        }
    }

    fn batch_for(&mut self, world: &World, n: usize, hidden_max: usize) -> Result<&mut GpuBatch, Error> {
        let task = TaskSpec { hidden_in_rows: !self.recompute_hidden, ..TaskSpec::from_world(world, hidden_max) };
        let fits = self.batch.as_ref().is_some_and(|b| b.n == n && b.task == task && Arc::ptr_eq(&b.model, &world.model));
        if !fits {
            // The host reads the history and the rollout states, never the slots: a dispatch
            // stores only the state the next one carries on.
            let options = KernelOptions { keep: Keep::Only(Default::default()), ..KernelOptions::default() };
            let mut b = GpuBatch::build(self.ctx.clone(), world.model.clone(), n, task, options)?;
            b.prepare(&[Entry::Reset, Entry::Compact, Entry::CompactArgs, Entry::Rollout])?;
            self.batch = Some(b);
            self.starts_written.clear();
        }
        let b = self.batch.as_mut().expect("batch was just made");
        // Worlds sharing a model may differ in their starts (sweep members of other seeds).
        let flat: Vec<f32> = world.starts.iter().flat_map(|s| s.iter().copied()).collect();
        if flat != self.starts_written {
            b.ensure(bind::STARTS, (flat.len() * 4) as u64)?;
            b.write_words(bind::STARTS, 0, bytemuck::cast_slice(&flat));
            self.starts_written = flat;
        }
        Ok(b)
    }
}

/// The networks of every pilot for NET, and their parameters for AG. Weight `k` of pilot `a`
/// is at `k × A + a` (A pilots), so the lanes of a warp flying consecutive pilots read
/// consecutive words; every network is padded with zeros to `hidden_max` hidden nodes
/// (the output bias in column `hidden_max`), and its masks are folded in (a masked weight
/// is 0, as `QNet::forward` holds it).
fn pack_agents(agents: &[NetPilot], hidden_max: usize, outputs: usize) -> (Vec<AgentParams>, Vec<f32>) {
    let n = agents.len();
    let w1_len = hidden_max * 17;
    let w2_cols = hidden_max + 1;
    let mut net = vec![0.0f32; (w1_len + outputs * w2_cols) * n];
    let mut params = Vec::with_capacity(n);
    for (a, p) in agents.iter().enumerate() {
        let q = &p.net;
        for k in 0..q.hidden * 17 {
            net[k * n + a] = if q.mask[k] { q.w1[k] } else { 0.0 };
        }
        for o in 0..q.outputs.min(outputs) {
            for j in 0..=q.hidden {
                let col = if j == q.hidden { hidden_max } else { j };
                net[(w1_len + o * w2_cols + col) * n + a] = q.w2[o * (q.hidden + 1) + j];
            }
        }
        params.push(AgentParams {
            w1_off: a as u32,
            w2_off: (w1_len * n + a) as u32,
            stride: n as u32,
            hidden: q.hidden as u32,
            outputs: q.outputs as u32,
            output_bias: q.output_bias as u32,
            seed: p.seed,
            index: p.index,
            epsilon: p.epsilon,
            eval_epsilon: p.eval_epsilon,
            explore_hold: p.explore_hold as u32,
            layer_norm: q.layer_norm as u32,
        });
    }
    (params, net)
}

impl Rollout for GpuRollout {
    /// Flies agent pilots on the device; fixed pilots (hold trim, the proportional
    /// controller) fly on the CPU executor.
    fn fly(&mut self, world: &World, pilots: &Pilots, flights: &Flights) -> Result<Flown, Error> {
        match pilots {
            Pilots::Nets { nets, eval, trial } => {
                let (episodes, transfer_s) = self.fly_nets(world, nets, &flights.start_of, &flights.pilot_of, *eval, *trial)?;
                Ok(Flown { episodes, transfer_s })
            }
            _ => Ok(Flown { episodes: cpu::fly(world, pilots, flights), transfer_s: 0.0 }),
        }
    }
}

impl GpuRollout {
    /// Flight `i` from `world.starts[start_of[i]]` by `agents[agent_of[i]]` (ε of training,
    /// or of evaluation when `eval`; `trial` is the counter of the ε-greedy draws). Returns
    /// the episodes and the seconds spent moving the history back from the device.
    fn fly_nets(
        &mut self,
        world: &World,
        agents: &[NetPilot],
        start_of: &[usize],
        agent_of: &[usize],
        eval: bool,
        trial: u32,
    ) -> Result<(Vec<Episode>, f64), Error> {
        let n = start_of.len();
        if n == 0 {
            return Ok((Vec::new(), 0.0));
        }
        let hidden_max = agents.iter().map(|a| a.net.hidden).max().unwrap_or(1);
        let actions = world.tableau.len();
        if agents.iter().any(|a| a.net.inputs != N || a.net.outputs != actions) {
            return Err(Error::Config("GPU rollout: every network must have 16 inputs and one output per action".into()));
        }
        let budget = self.history_budget;
        let dpd = self.decisions_per_dispatch.max(1);
        let max_binding = self.ctx.limits.max_storage_buffer_binding_size as usize;
        let mut staging = std::mem::take(&mut self.staging);
        let b = self.batch_for(world, n, hidden_max)?;
        let hl: HistLayout = b.task.hist();
        let stride = hl.stride() as usize;
        let fstride = hl.final_stride() as usize;
        let steps_total = world.steps_per_trial();
        let frames = world.frames_per_decision();
        let row_bytes = n * stride * 4;
        let finals_words = n * fstride;
        let room = budget.min(max_binding).saturating_sub(finals_words * 4);
        // A trial that fits comes back once; otherwise the history is double-buffered: the
        // device flies chunk c + 1 into one half while chunk c is read back and decoded.
        let whole = (room / row_bytes.max(1)).clamp(1, steps_total.max(1));
        let halves = if whole >= steps_total { 1 } else { 2 };
        let chunk = if halves == 1 { whole } else { (room / 2 / row_bytes.max(1)).max(1) };
        let half_words = chunk * n * stride;
        let final_base = halves * half_words;
        b.ensure(bind::HIST, ((final_base + finals_words) * 4) as u64)?;
        // Agents' weights (masks folded in): once per trial.
        let (ag, net) = pack_agents(agents, b.task.hidden_max as usize, actions);
        b.ensure(bind::AG, (ag.len() * std::mem::size_of::<AgentParams>()) as u64)?;
        b.ensure(bind::NET, (net.len().max(1) * 4) as u64)?;
        b.write_words(bind::AG, 0, bytemuck::cast_slice(&ag));
        b.write_words(bind::NET, 0, bytemuck::cast_slice(&net));
        let roll: Vec<RollState> =
            (0..n).map(|i| RollState { agent: agent_of[i] as u32, start: start_of[i] as u32, ..Default::default() }).collect();
        b.write_words(bind::ROLL, 0, bytemuck::cast_slice(&roll));
        let decision_dt = world.decision_dt() as f32;
        let base = Params {
            frames: frames as u32,
            steps_total: steps_total as u32,
            eval: eval as u32,
            trial,
            decision_dt,
            gamma: world.shaping_gamma as f32,
            hist_stride: stride as u32,
            final_base: final_base as u32,
            n_starts: world.starts.len() as u32,
            seed: crate::backend::rollout::model_seed(eval, trial),
            ..b.params
        };
        b.dispatch(Entry::Reset, &base)?;
        let mut steps: Vec<Vec<Step>> = (0..n).map(|_| Vec::with_capacity(steps_total)).collect();
        let mut transfer_s = 0.0;
        if staging.len() < halves || staging.iter().any(|st| st.size() < (half_words * 4) as u64) {
            staging = (0..halves).map(|_| b.staging_buffer((half_words * 4) as u64)).collect();
        }
        let queue = |b: &mut GpuBatch, c: usize| -> Result<(), Error> {
            let (k0, k1) = (c * chunk, ((c + 1) * chunk).min(steps_total));
            let hist_base = ((c % halves) * half_words) as u32;
            // Rows of instances that ended before a dispatch are never written: cleared, they
            // read as not valid.
            b.clear_words(bind::HIST, hist_base as usize, (k1 - k0) * n * stride);
            let mut k = k0;
            while k < k1 {
                let ke = (k + dpd).min(k1);
                b.dispatch_live(&Params { k0: k as u32, k1: ke as u32, chunk_k0: k0 as u32, hist_base, ..base })?;
                k = ke;
            }
            Ok(())
        };
        queue(b, 0)?;
        let mut c = 0;
        loop {
            let (k0, k1) = (c * chunk, ((c + 1) * chunk).min(steps_total));
            let words_n = (k1 - k0) * n * stride;
            let half = &staging[c % halves];
            let done = b.copy_out(bind::HIST, (c % halves) * half_words, words_n, half);
            let more = k1 < steps_total;
            if more {
                queue(b, c + 1)?;
            }
            let t = std::time::Instant::now();
            let words = b.map_read(half, words_n, done)?;
            transfer_s += t.elapsed().as_secs_f64();
            // Decoded lane by lane in parallel, each lane's rows in time order.
            let f = |w: u32| f32::from_bits(w);
            let rows = k1 - k0;
            let valid = |kk: usize, i: usize| f(words[(kk * n + i) * stride + hl.valid() as usize]) != 0.0;
            let any = (0..n).any(|i| valid(rows - 1, i));
            steps.par_iter_mut().enumerate().for_each(|(i, st)| {
                let hidden = agents[agent_of[i]].net.hidden;
                for kk in (0..rows).filter(|&kk| valid(kk, i)) {
                    let r = &words[(kk * n + i) * stride..(kk * n + i + 1) * stride];
                    let mut x = [0.0f32; N];
                    let mut raw = [0.0f32; N];
                    for j in 0..N {
                        x[j] = f(r[HistLayout::X as usize + j]);
                        raw[j] = f(r[HistLayout::RAW as usize + j]);
                    }
                    st.push(Step {
                        x,
                        raw,
                        q: r[HistLayout::Q as usize..HistLayout::Q as usize + actions].iter().map(|w| f(*w)).collect(),
                        hidden: if hl.hidden_max == 0 {
                            agents[agent_of[i]].net.forward(&x).hidden
                        } else {
                            r[hl.hidden() as usize..hl.hidden() as usize + hidden].iter().map(|w| f(*w)).collect()
                        },
                        action: f(r[hl.action() as usize]) as usize,
                        explored: f(r[hl.explored() as usize]) != 0.0,
                        cost: f(r[hl.cost() as usize]) as f64,
                        shaping: f(r[hl.shaping() as usize]) as f64,
                        h_ft: f(r[hl.h() as usize]),
                        mach: f(r[hl.mach() as usize]),
                    });
                }
            });
            if !any || !more {
                break;
            }
            c += 1;
        }
        self.last_chunk_decisions = chunk;
        self.staging = staging;
        let b = self.batch.as_ref().expect("batch exists");
        let t = std::time::Instant::now();
        let roll_words = b.read_words(bind::ROLL, 0, n * std::mem::size_of::<RollState>() / 4)?;
        let finals = b.read_words(bind::HIST, final_base, finals_words)?;
        transfer_s += t.elapsed().as_secs_f64();
        let roll: &[RollState] = bytemuck::cast_slice(&roll_words);
        if let Some(i) = roll.iter().position(|r| r.ended == 0 && steps_total > 0) {
            return Err(Error::Gpu(format!(
                "instance {i} did not finish its trial on {}: the device stopped a dispatch early (lower FTMA_GPU_DECISIONS_PER_DISPATCH, now {dpd})",
                self.ctx.desc.name
            )));
        }
        let eps = steps
            .into_iter()
            .enumerate()
            .map(|(i, st)| {
                let fr = &finals[i * fstride..(i + 1) * fstride];
                let mut final_x = [0.0f32; N];
                for (j, v) in final_x.iter_mut().enumerate() {
                    *v = f32::from_bits(fr[j]);
                }
                Episode {
                    steps: st,
                    end: end_of_code(roll[i].ended),
                    final_x,
                    final_q: fr[N..N + actions].iter().map(|w| f32::from_bits(*w)).collect(),
                    target: world.targets[start_of[i]],
                }
            })
            .collect();
        Ok((eps, transfer_s))
    }
}
