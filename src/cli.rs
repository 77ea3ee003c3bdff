//! Command-line flags as typed (clap derive only, no logic; see `commands` for behaviour).

use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

/// ftma: flight-test maneuvering agents on JSBSim-format aircraft.
#[derive(Debug, Parser)]
#[command(name = "ftma", version, about)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
    /// Messages on stderr as plain lines or as JSON lines ({ts, level, msg}) for log collectors.
    #[arg(long, global = true, default_value = "text", value_parser = ["text", "json"], env = "FTMA_LOG_FORMAT")]
    pub log_format: String,
    /// GPU kernel generator: registers (the default: slots in private variables, only the
    /// carried state on the state buffer) or slots (every slot on the state buffer, the
    /// generator before; kept for one release to compare).
    #[arg(long, global = true, value_enum, env = "FTMA_GPU_CODEGEN")]
    pub codegen: Option<crate::backend::Codegen>,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Trim an aircraft and print the trimmed state.
    Trim(TrimArgs),
    /// Fly an aircraft from a trimmed (or untrimmed) start with scheduled controls.
    Fly {
        #[command(flatten)]
        args: FlyArgs,
        #[command(flatten)]
        device: DeviceArgs,
    },
    /// Train a population of FTMA agents.
    Train {
        #[command(flatten)]
        args: TrainArgs,
        #[command(flatten)]
        adapter: AdapterArgs,
    },
    /// Evaluate a trained agent from its checkpoint.
    Eval {
        #[command(flatten)]
        args: EvalArgs,
        #[command(flatten)]
        device: DeviceArgs,
    },
    /// List the GPU adapters wgpu finds (name, API, device type, driver).
    Devices {
        /// Print one JSON array.
        #[arg(long)]
        json: bool,
    },
    /// Benchmarks.
    Bench {
        #[command(subcommand)]
        what: BenchCommand,
    },
    /// Aircraft tools.
    Aircraft {
        #[command(subcommand)]
        what: AircraftCommand,
    },
    /// Hyperparameter sweeps: plan, run (sharded, resumable), status, collect.
    Sweep {
        #[command(subcommand)]
        what: SweepCommand,
    },
    /// Figures (PNG and SVG) of a training run directory or a sweep directory.
    Plot(PlotArgs),
    /// Print a shell completion script, e.g. `ftma completions bash > ~/.local/share/bash-completion/completions/ftma`.
    Completions {
        /// bash, zsh, fish, elvish or powershell.
        shell: clap_complete::Shell,
    },
    /// Training configurations.
    Config {
        #[command(subcommand)]
        what: ConfigCommand,
    },
}

/// Where a training configuration comes from: a file (or the embedded default), then
/// `--set` overrides, in order.
#[derive(Debug, Clone, Default, Args)]
pub struct ConfigLayers {
    /// A TOML config (default: the embedded preset configs/scratch-x31a.toml, over the built-in
    /// defaults of configs/default.toml).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Overrides as one flat JSON object of dotted keys, inline or a file (Optuna's `ask`
    /// output, W&B's args_json_file); applied after the file, before --set.
    #[arg(long = "params-json", value_name = "JSON|FILE")]
    pub params_json: Option<String>,
    /// Override a config key, e.g. --set learning.lambda=0.5 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

#[derive(Debug, Subcommand)]
pub enum ConfigCommand {
    /// Print the resolved training configuration, one dotted key per line with its source
    /// (default, file or --set) and the default beside changed values; the output is a
    /// config file `ftma train --config` accepts.
    Show(ConfigShowArgs),
    /// Print a starter config to stdout (`ftma config init paper-x31a > my.toml`): an embedded
    /// preset's text, comments included. Without PRESET, configs/default.toml (every key with
    /// its default and unit); `--list` names the presets.
    Init {
        /// A preset's name (default: default).
        preset: Option<String>,
        /// List the embedded presets (name, path, content hash) instead.
        #[arg(long)]
        list: bool,
    },
}

#[derive(Debug, Clone, Args)]
pub struct ConfigShowArgs {
    #[command(flatten)]
    pub layers: ConfigLayers,
    /// Print a JSON array of {key, value, source, default}.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Subcommand)]
pub enum SweepCommand {
    /// Print the members of a sweep spec (id, seed, overrides) and their count.
    Plan(SweepPlanArgs),
    /// Run a sweep (or one shard of it) into a directory; a rerun continues it.
    Run(SweepRunArgs),
    /// Write DIR/results.csv: every parameter and the summary metrics of each finished member.
    Collect(SweepCollectArgs),
    /// Where a sweep stands: members complete, running, interrupted, failed, not started.
    Status(SweepStatusArgs),
}

/// Which shard of a sweep.
#[derive(Debug, Clone, Args)]
pub struct ShardArgs {
    /// This process's shard, i/n (default: from SLURM_ARRAY_TASK_ID, JOB_COMPLETION_INDEX,
    /// AWS_BATCH_JOB_ARRAY_INDEX, BATCH_TASK_INDEX or SGE_TASK_ID; else all members).
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Number of shards when the index comes from the environment and the count does not
    /// (Kubernetes Indexed Jobs: set it to `completions`).
    #[arg(long, env = "FTMA_SHARDS")]
    pub shards: Option<usize>,
}

#[derive(Debug, Clone, Args)]
pub struct SweepPlanArgs {
    /// The sweep spec (TOML).
    pub spec: PathBuf,
    #[command(flatten)]
    pub shard: ShardArgs,
    /// Print the plan as JSON lines.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Clone, Args)]
pub struct SweepRunArgs {
    /// The sweep spec (TOML).
    pub spec: PathBuf,
    /// Sweep directory (shared by all shards).
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub shard: ShardArgs,
    /// Executor of the members' trials (default: the members' `backend` key, else auto).
    #[command(flatten)]
    pub device: DeviceArgs,
    /// Save the in-progress members' state every N trials (0: only when stopped by a signal).
    #[arg(long, default_value_t = 25)]
    pub checkpoint_every: usize,
    /// Stop as a SIGTERM does (state saved, exit 75) once this much wall time has passed:
    /// 90s, 45m, 1h30m, 1d12h, or SLURM's MM:SS, HH:MM:SS, D-HH:MM:SS (default: no limit).
    #[arg(long, value_name = "DURATION")]
    pub time_budget: Option<String>,
    /// Most members packed into one batch (default: all compatible members).
    #[arg(long)]
    pub max_batch: Option<usize>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print the run report as JSON.
    #[arg(long)]
    pub json: bool,
    /// No progress output.
    #[arg(long)]
    pub quiet: bool,
    /// Per-batch progress lines on stderr: auto, bar and lines show them (plain lines: a
    /// sweep's log is usually a file), never hides them.
    #[arg(long, value_enum, default_value_t = crate::log::ProgressMode::Auto)]
    pub progress: crate::log::ProgressMode,
    /// TensorBoard scalars in every member's directory (`tensorboard --logdir OUT/members`
    /// shows the members side by side).
    #[arg(long)]
    pub tensorboard: bool,
}

#[derive(Debug, Clone, Args)]
pub struct SweepCollectArgs {
    /// The sweep directory.
    pub dir: PathBuf,
    /// Output CSV (default: DIR/results.csv).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

#[derive(Debug, Clone, Args)]
pub struct SweepStatusArgs {
    /// The sweep directory.
    pub dir: PathBuf,
    /// Print one JSON object (planned, counts, members).
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Clone, Args)]
pub struct PlotArgs {
    /// A training run directory (metrics.csv, trajectories/) or a sweep directory (sweep.toml,
    /// members/).
    pub dir: PathBuf,
    /// Where to write the figures (default: DIR/plots).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Plot this agent's learning curve (default: every agent, thin, and the population median).
    #[arg(long)]
    pub agent: Option<usize>,
    /// Window of the windowed average of steps per trial (default: 25, as the seed paper's Figure 2).
    #[arg(long, default_value_t = 25)]
    pub window: usize,
}

#[derive(Debug, Clone, Args)]
pub struct BenchSweepArgs {
    #[command(flatten)]
    pub layers: ConfigLayers,
    /// Sweep members (each its own learning rate and lambda).
    #[arg(long, default_value_t = 16)]
    pub members: usize,
    /// Executor of the members' trials (default: auto).
    #[command(flatten)]
    pub device: DeviceArgs,
    /// Training trials per member.
    #[arg(long, default_value_t = 3)]
    pub trials: usize,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Clone, Args)]
pub struct TrainArgs {
    #[command(flatten)]
    pub layers: ConfigLayers,
    /// Executor: auto, cpu or gpu (default: the config's `backend` key).
    #[arg(long, value_enum)]
    pub backend: Option<crate::config::BackendChoice>,
    /// Output directory (config.toml, metrics.jsonl/csv, trajectories, checkpoints).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print one JSON summary object on stdout.
    #[arg(long)]
    pub json: bool,
    /// No progress output.
    #[arg(long)]
    pub quiet: bool,
    /// Progress on stderr: auto (a refreshed line on a terminal, plain lines every 5%
    /// otherwise), bar, lines or never.
    #[arg(long, value_enum, default_value_t = crate::log::ProgressMode::Auto)]
    pub progress: crate::log::ProgressMode,
    /// Also write TensorBoard scalars (population statistics per trial, then the evaluation)
    /// to OUT/events.out.tfevents.* (needs --out).
    #[arg(long, requires = "out")]
    pub tensorboard: bool,
    /// Replace the results of an earlier run in --out (default: refuse, exit 2).
    #[arg(long, requires = "out")]
    pub overwrite: bool,
}

#[derive(Debug, Clone, Args)]
pub struct EvalArgs {
    /// An agent checkpoint (agentNNN.safetensors, with its .json sidecar beside it).
    #[arg(long)]
    pub checkpoint: PathBuf,
    /// Evaluation flights: the nominal start plus N-1 perturbed ones.
    #[arg(long, default_value_t = 5)]
    pub trials: usize,
    /// Output directory for trajectories and the summary.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print one JSON summary object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Also write a Tacview ACMI track (text ACMI 2.1) of the evaluation flights to FILE.
    #[arg(long, value_name = "FILE")]
    pub acmi: Option<PathBuf>,
    /// Replace the results of an earlier evaluation in --out (default: refuse, exit 2).
    #[arg(long, requires = "out")]
    pub overwrite: bool,
    /// A TOML file of keys laid over the checkpoint's configuration (other starts, trial
    /// lengths, limits, aircraft); keys the policy cannot serve are refused by name (exit 3).
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Override a key of the checkpoint's configuration, e.g. --set task.trial_seconds=200
    /// (repeatable; after --config).
    #[arg(long, value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

/// Which executor runs a command (`--backend`, `--adapter`).
#[derive(Debug, Clone, Default, Args)]
pub struct DeviceArgs {
    /// Executor: auto (a hardware GPU if there is one, else the CPU), cpu or gpu.
    #[arg(long, value_enum)]
    pub backend: Option<crate::config::BackendChoice>,
    #[command(flatten)]
    pub adapter: AdapterArgs,
}

/// The GPU adapter to use (`ftma devices` lists them).
#[derive(Debug, Clone, Default, Args)]
pub struct AdapterArgs {
    /// GPU adapter by name (case-insensitive substring), e.g. llvmpipe for lavapipe.
    #[arg(long = "adapter", env = "WGPU_ADAPTER_NAME", value_name = "NAME")]
    pub name: Option<String>,
}

#[derive(Debug, Subcommand)]
pub enum BenchCommand {
    /// Frames per second of the batched CPU executor or the GPU.
    Fdm {
        #[command(flatten)]
        args: BenchFdmArgs,
        #[command(flatten)]
        device: DeviceArgs,
    },
    /// Training speed: the paper's 1,500-flight experiment for one agent on one core, and
    /// agent-trials per second against population size.
    Train {
        #[command(flatten)]
        args: BenchTrainArgs,
        #[command(flatten)]
        device: DeviceArgs,
    },
    /// Sweep members per second: packed into one batch against one after another.
    Sweep(BenchSweepArgs),
}

#[derive(Debug, Clone, Args)]
pub struct BenchTrainArgs {
    #[command(flatten)]
    pub layers: ConfigLayers,
    /// Population sizes to measure.
    #[arg(long, value_delimiter = ',', default_value = "1,4,16,64,256")]
    pub agents: Vec<usize>,
    /// Training trials per population size.
    #[arg(long, default_value_t = 10)]
    pub trials: usize,
    /// Trials of the one-agent, one-core experiment (0 skips it; the paper's is 1,500).
    #[arg(long, default_value_t = 1500)]
    pub paper_trials: usize,
    /// Worker threads for the population runs (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Subcommand)]
pub enum AircraftCommand {
    /// Load an aircraft and list every problem found (exit non-zero if any).
    Check {
        /// A path to an aircraft XML file, or a name under the JSBSim root.
        aircraft: String,
        #[arg(long, env = "JSBSIM_ROOT")]
        jsbsim_root: Option<PathBuf>,
        /// A host property NAME=VALUE, as `ftma fly --init-prop`: a property the aircraft
        /// reads and none of its files defines (one FlightGear provides) is then defined
        /// (repeatable; only the name matters here)
        #[arg(long = "init-prop", value_name = "NAME=VALUE")]
        init_prop: Vec<String>,
    },
    /// List the aircraft under the JSBSim root (the embedded ones: `ftma aircraft export --help`).
    List {
        #[arg(long, env = "JSBSIM_ROOT")]
        jsbsim_root: Option<PathBuf>,
    },
    /// Print the WGSL module the GPU executor generates to fly an aircraft (by `--codegen`),
    /// or with --figures its static figures (state-buffer loads and stores per frame of both
    /// generators, private variables, lines) as one JSON object.
    Wgsl {
        /// A path to an aircraft XML file, or a name under the JSBSim root.
        aircraft: String,
        #[arg(long, env = "JSBSIM_ROOT")]
        jsbsim_root: Option<PathBuf>,
        /// Print the static figures (JSON) instead of the module.
        #[arg(long)]
        figures: bool,
    },
    /// Write an embedded aircraft (x31a, f106) as JSBSim files: DIR/NAME/NAME.xml and
    /// DIR/NAME/Engines/ (JSBSim flies it with DIR as its aircraft path).
    Export {
        /// The embedded aircraft's name.
        name: String,
        /// The directory to write into (created if missing).
        dir: PathBuf,
        /// Replace files already at DIR/NAME (default: refuse, exit 2).
        #[arg(long)]
        overwrite: bool,
    },
}

/// Which trim to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum TrimChoice {
    Full,
    Longitudinal,
    None,
}

/// Where an aircraft is and where it starts.
#[derive(Debug, Clone, Args)]
pub struct AircraftIc {
    /// A path to an aircraft XML file, or a name under the JSBSim root.
    #[arg(long)]
    pub aircraft: String,
    /// JSBSim root (default: $JSBSIM_ROOT, else the installed jsbsim Python package's).
    #[arg(long, env = "JSBSIM_ROOT")]
    pub jsbsim_root: Option<PathBuf>,
    /// Altitude above sea level (ft).
    #[arg(long, default_value_t = 8000.0)]
    pub altitude_ft: f32,
    /// Mach number.
    #[arg(long, conflicts_with_all = ["vc_kts", "vt_fps"])]
    pub mach: Option<f32>,
    /// Calibrated airspeed (kt), instead of --mach.
    #[arg(long, conflicts_with = "vt_fps")]
    pub vc_kts: Option<f32>,
    /// True airspeed (ft/s), instead of --mach (JSBSim's ic/vt-fps; e.g. an orbit's 23,870).
    #[arg(long)]
    pub vt_fps: Option<f32>,
    /// Geodetic latitude (deg).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub lat_deg: f32,
    /// Longitude (deg).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub lon_deg: f32,
    /// True heading (deg).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub heading_deg: f32,
    /// Flight-path angle (deg).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub gamma_deg: f32,
    /// Set a property before the trim, e.g. gear/gear-cmd-norm=0 (repeatable).
    #[arg(long = "init-prop", value_name = "NAME=VALUE")]
    pub init_prop: Vec<String>,
}

impl AircraftIc {
    /// `aircraft` (a name under the JSBSim root, or a path) level at `altitude_ft` (ft) and
    /// `mach`, heading north over 0°/0°, the default JSBSim root, no init props.
    pub fn level(aircraft: impl Into<String>, altitude_ft: f32, mach: f32) -> Self {
        AircraftIc {
            aircraft: aircraft.into(),
            jsbsim_root: None,
            altitude_ft,
            mach: Some(mach),
            vc_kts: None,
            vt_fps: None,
            lat_deg: 0.0,
            lon_deg: 0.0,
            heading_deg: 0.0,
            gamma_deg: 0.0,
            init_prop: vec![],
        }
    }
}

#[derive(Debug, Clone, Args)]
pub struct TrimArgs {
    #[command(flatten)]
    pub ic: AircraftIc,
    /// Trim mode.
    #[arg(long, value_enum, default_value_t = TrimChoice::Full)]
    pub trim: TrimChoice,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Clone, Args)]
pub struct FlyArgs {
    #[command(flatten)]
    pub ic: AircraftIc,
    /// Trim mode before flying.
    #[arg(long, value_enum, default_value_t = TrimChoice::Full)]
    pub trim: TrimChoice,
    /// Flight duration (s).
    #[arg(long)]
    pub duration: f64,
    /// Controls CSV: header `t,<property>,...`; each row holds from its t on. Names mean what
    /// they mean in JSBSim: `fcs/throttle-cmd-norm` is engine 0's throttle,
    /// `fcs/throttle-cmd-norm[1]` engine 1's; `fcs/throttle-cmd-norm[*]` sets every engine's.
    #[arg(long)]
    pub controls: Option<PathBuf>,
    /// Properties to record (comma-separated JSBSim names).
    #[arg(long, value_delimiter = ',')]
    pub record: Vec<String>,
    /// Record every N-th frame.
    #[arg(long, default_value_t = 1)]
    pub every: usize,
    /// Output CSV file.
    #[arg(long)]
    pub out: PathBuf,
    /// Replace an existing --out file (default: refuse, exit 2).
    #[arg(long)]
    pub overwrite: bool,
}

#[derive(Debug, Clone, Args)]
pub struct BenchFdmArgs {
    /// A path to an aircraft XML file, or a name under the JSBSim root.
    #[arg(long)]
    pub aircraft: String,
    #[arg(long, env = "JSBSIM_ROOT")]
    pub jsbsim_root: Option<PathBuf>,
    /// Number of instances flown together.
    #[arg(long, default_value_t = 1024)]
    pub instances: usize,
    /// Simulated seconds per instance.
    #[arg(long, default_value_t = 10.0)]
    pub seconds: f64,
    /// Altitude of the trimmed start (ft above sea level).
    #[arg(long, default_value_t = 8000.0)]
    pub altitude_ft: f32,
    /// Mach number of the trimmed start (default 0.6; a light aircraft needs its own, e.g.
    /// the c172p 0.141 at 2,000 ft).
    #[arg(long, default_value_t = 0.6)]
    pub mach: f32,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Also measure JSBSim itself (scripts/jsbsim_oracle.py bench) in the same run and report
    /// the per-core ratio.
    #[arg(long)]
    pub jsbsim: bool,
    /// Give every instance its own elevator, aileron (±0.05) and throttle (±0.1) offsets from
    /// the trimmed start, so no two fly alike.
    #[arg(long)]
    pub perturb: bool,
    /// Timed repeats; frames/s is the best, every repeat is reported.
    #[arg(long, default_value_t = 1)]
    pub repeat: usize,
    /// Each repeat flies blocks of --seconds until it has lasted this long (s).
    #[arg(long, default_value_t = 0.0)]
    pub min_wall: f64,
    /// Read back every instance's frame counter, divergence flag and a few states after the
    /// timing, fly sample instances again on the CPU, and report pass/fail (exit 1 on fail).
    #[arg(long)]
    pub verify: bool,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::log::ProgressMode;

    #[test]
    fn progress_values_parse_and_bad_ones_name_the_flag() {
        use clap::Parser;
        let progress = |v: &str| match Cli::try_parse_from(["ftma", "train", "--progress", v]) {
            Ok(Cli { command: Command::Train { args, .. }, .. }) => Ok(args.progress),
            Ok(_) => unreachable!("parsed as train"),
            Err(e) => Err(e.to_string()),
        };
        assert_eq!(progress("never").unwrap(), ProgressMode::Never);
        assert_eq!(progress("bar").unwrap(), ProgressMode::Bar);
        assert_eq!(ProgressMode::Lines.resolve(), ProgressMode::Lines);
        assert_ne!(ProgressMode::Auto.resolve(), ProgressMode::Auto);
        let e = progress("verbose").unwrap_err();
        assert!(e.contains("--progress") && e.contains("never"), "{e}");
    }
}
