//! `ftma bench train`: wall time of the seed paper's 1,500-flight experiment for one agent
//! on one core, and agent-trials per second against population size, with the time split
//! between the rollout (flying, network forward passes; of it, the history transfer from a
//! GPU) and learning (Q(λ) replay and GA), on the CPU executor or a GPU (`--backend`).

use crate::backend::{Backend, BackendChoice, Flights};
use crate::cli::{BenchTrainArgs, DeviceArgs};
use crate::config::TrainConfig;
use crate::error::Error;
use crate::train::agent::pilots;
use crate::train::trial::{train_trial, TrialTiming};
use crate::train::{Agent, Setup};

/// One measurement.
#[derive(Debug, Clone, serde::Serialize)]
pub struct TrainBench {
    pub backend: String,
    pub agents: usize,
    pub threads: usize,
    pub trials: usize,
    pub wall_s: f64,
    pub rollout_s: f64,
    /// Of the rollout: history back from the device.
    pub transfer_s: f64,
    pub learn_s: f64,
    pub replay_s: f64,
    pub ga_s: f64,
    /// Learning time over rollout time: at most 1 means the learner keeps up with the
    /// rollout (replay and GA per trial no slower than flying it).
    pub learn_over_rollout: f64,
    pub agent_trials_per_second: f64,
    /// Decisions flown per second (each is 12 FDM frames by default).
    pub decisions_per_second: f64,
    /// FDM frames per second (decisions × frames per decision).
    pub frames_per_second: f64,
    pub mean_steps_per_trial: f64,
}

fn measure(cfg: &TrainConfig, agents: usize, trials: usize, threads: usize, backend: &Backend) -> Result<TrainBench, Error> {
    let mut cfg = cfg.clone();
    cfg.agents = agents;
    cfg.trials = trials;
    cfg.eval.perturbed = 0;
    cfg.check_memory(agents)?;
    crate::host::thread_pool(Some(threads))?.install(|| {
        let setup = Setup::new(cfg)?;
        let frames = setup.cfg.frames_per_decision();
        let mut pop: Vec<Agent> = (0..agents).map(|i| Agent::new(i, &setup)).collect();
        let mut rollout = backend.rollout();
        if !backend.is_cpu() {
            // Shader and pipeline compilation are paid once, outside the measurement.
            rollout.fly(&setup.world, &pilots(&pop, true, 0), &Flights::one_each(pop.len()))?;
        }
        let started = std::time::Instant::now();
        let mut sum = TrialTiming::default();
        for t in 0..trials {
            let tm = train_trial(&setup, &mut pop, rollout.as_mut(), t)?.timing;
            sum.rollout_s += tm.rollout_s;
            sum.transfer_s += tm.transfer_s;
            sum.learn_s += tm.learn_s;
            sum.replay_s += tm.replay_s;
            sum.ga_s += tm.ga_s;
            sum.decisions += tm.decisions;
        }
        let wall_s = started.elapsed().as_secs_f64();
        Ok(TrainBench {
            backend: backend.name().into(),
            agents,
            threads,
            trials,
            wall_s,
            rollout_s: sum.rollout_s,
            transfer_s: sum.transfer_s,
            learn_s: sum.learn_s,
            replay_s: sum.replay_s,
            ga_s: sum.ga_s,
            learn_over_rollout: sum.learn_s / sum.rollout_s.max(1e-12),
            agent_trials_per_second: (agents * trials) as f64 / wall_s,
            decisions_per_second: sum.decisions as f64 / wall_s,
            frames_per_second: (sum.decisions * frames) as f64 / wall_s,
            mean_steps_per_trial: sum.decisions as f64 / (agents * trials) as f64,
        })
    })
}

/// Runs `ftma bench train` on the backend `--backend` names (default cpu); `--backend gpu`
/// measures the GPU and, for comparison, the CPU executor in the same run.
pub fn run(a: &BenchTrainArgs, device: &DeviceArgs) -> Result<String, Error> {
    let backend = crate::backend::from_flags(device.backend, BackendChoice::Cpu, device.adapter.name.as_deref(), !a.json)?;
    let backends = if backend.is_cpu() { vec![Backend::Cpu] } else { vec![backend, Backend::Cpu] };
    let cfg = super::config::layers_of(&a.layers).resolve(&[])?;
    let threads = a.threads.unwrap_or_else(crate::host::available_threads);
    let cpu = super::bench::cpu_name();
    let adapter = backends.iter().find_map(|b| b.adapter());
    let mut lines = vec![format!("aircraft {}  cpu {}  ({} threads available)", cfg.aircraft.name, cpu, threads)];
    if let Some(ad) = &adapter {
        lines.push(format!("adapter {} ({}, {}, driver {} {})", ad.name, ad.backend, ad.device_type, ad.driver, ad.driver_info));
    }
    let paper = if a.paper_trials > 0 {
        let r = measure(&cfg, 1, a.paper_trials, 1, &Backend::Cpu)?;
        lines.push(format!(
            "one agent, one core, {} trials: {:.1} s (rollout {:.1} s, learning {:.1} s), {:.0} steps per trial on average",
            r.trials, r.wall_s, r.rollout_s, r.learn_s, r.mean_steps_per_trial
        ));
        Some(r)
    } else {
        None
    };
    let mut pops = Vec::new();
    lines.push("backend  agents  agent-trials/s  frames/s     rollout s  transfer s  replay s  ga s   learn/rollout  steps/trial".into());
    for b in &backends {
        for &n in &a.agents {
            if n == 0 {
                return Err(Error::Usage("--agents: population sizes must be at least 1".into()));
            }
            let r = measure(&cfg, n, a.trials, threads, b)?;
            lines.push(format!(
                "{:<7}  {:>6}  {:>14.1}  {:>11.0}  {:>9.2}  {:>10.3}  {:>8.2}  {:>5.2}  {:>13.3}  {:>11.0}",
                r.backend,
                r.agents,
                r.agent_trials_per_second,
                r.frames_per_second,
                r.rollout_s,
                r.transfer_s,
                r.replay_s,
                r.ga_s,
                r.learn_over_rollout,
                r.mean_steps_per_trial
            ));
            pops.push(r);
        }
    }
    if a.json {
        return super::json_line(
            &serde_json::json!({"aircraft": cfg.aircraft.name, "cpu": cpu, "adapter": adapter, "paper_experiment": paper, "populations": pops}),
        );
    }
    Ok(lines.join("\n"))
}
