//! The arguments of each command.

use crate::runtime::RunMode;
use std::path::PathBuf;

#[derive(clap::Args)]
pub(super) struct RunArgs {
    /// Scenario TOML file; without one, the embedded default runs.
    pub(super) scenario: Option<PathBuf>,
    /// Override the scenario's seed.
    #[arg(long)]
    pub(super) seed: Option<u64>,
    /// Override the scenario's number of trials.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    pub(super) trials: Option<u32>,
    /// Write summary.json, max_age.csv and plots into this folder.
    #[arg(long)]
    pub(super) out: Option<PathBuf>,
    /// Print the summary as one JSON object on stdout.
    #[arg(long)]
    pub(super) json: bool,
    /// How world and agents run; the results do not depend on it.
    #[arg(long, value_enum, default_value = "inline")]
    pub(super) mode: RunMode,
    /// Sense by this rule instead of the scenario's `[sensing] rule`
    /// (tick, swept, dwell); the summary names the rule and its bound.
    #[arg(long, value_parser = parse_rule)]
    pub(super) sensing: Option<surveil_world::sensor::SensingRule>,
    /// Also write a trace of every trial under OUT/trace (Parquet tables;
    /// see the README's "Traces"). It changes no result.
    #[arg(long, requires = "out")]
    pub(super) trace: bool,
    /// Whose belief maps the trace follows (the replay shows them beside
    /// the truth): none (default), all, or UAV ids such as 0,2 (inline
    /// mode only).
    #[arg(long, value_name = "all|none|IDS", requires = "trace")]
    pub(super) trace_beliefs: Option<String>,
    #[command(flatten)]
    pub(super) common: Common,
}

pub(super) fn parse_rule(s: &str) -> Result<surveil_world::sensor::SensingRule, String> {
    surveil_world::sensor::SensingRule::parse(s)
        .ok_or_else(|| format!("{s:?} is not a sensing rule (tick, swept, dwell)"))
}

#[derive(clap::Args)]
pub(super) struct ReplayArgs {
    /// The --out folder of `surveil run --trace`.
    pub(super) dir: PathBuf,
    /// The trial to play back.
    #[arg(long, default_value_t = 0)]
    pub(super) trial: u64,
    /// The variant to play back (default: the first).
    #[arg(long)]
    pub(super) variant: Option<String>,
    /// Where to write the page (default: DIR/replay.html).
    #[arg(long)]
    pub(super) out: Option<PathBuf>,
}

#[derive(clap::Args)]
pub(super) struct ReportArgs {
    /// The --out folder of `surveil run` or `surveil sweep`.
    pub(super) dir: PathBuf,
    /// Where to write the page (default: DIR/report.html).
    #[arg(long)]
    pub(super) out: Option<PathBuf>,
}

#[derive(clap::Args)]
pub(super) struct ReproduceArgs {
    /// Experiment or study name (see `surveil list`), a group such as
    /// `table1`, `paper` (the paper's figures and tables), `beyond` (the
    /// shipped experiments beyond the paper, then the spares study),
    /// `studies`, or `all` (every experiment, then the studies).
    #[arg(default_value = "all")]
    pub(super) name: String,
    /// Folder for the results (one sub-folder per experiment).
    #[arg(long, default_value = "experiments/results")]
    pub(super) out: PathBuf,
    /// Override the number of trials (for a quick look; the committed
    /// results use the scenario's own count).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    pub(super) trials: Option<u32>,
    /// Tune the weights files the experiments use again (with the settings
    /// each file records), writing them under `experiments/`, before running.
    #[arg(long)]
    pub(super) retune: bool,
    #[command(flatten)]
    pub(super) common: Common,
}

#[derive(clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub(super) struct SweepArgs {
    #[command(subcommand)]
    pub(super) merge: Option<SweepMerge>,
    /// Scenario TOML file, a shipped experiment's name, or a study file
    /// (`NAME.sweep.toml`, which carries its own --set).
    #[arg(required = true)]
    pub(super) scenario: Option<String>,
    /// A parameter and its values, PATH=V1,V2,...: PATH is a dotted path
    /// into the scenario file, array entries by index (`uav.count`,
    /// `failures.0.tick`, `comms.loss.rate`); values are TOML values
    /// (numbers, "strings" or bare words, booleans, inline tables such as
    /// {model="iid",rate=0.1}). Repeat for a grid; the first is the x axis.
    #[arg(long = "set", value_name = "PATH=V1,V2,...")]
    pub(super) set: Vec<String>,
    /// Override every point's number of trials.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    pub(super) trials: Option<u32>,
    /// How world and agents run; the results do not depend on it.
    #[arg(long, value_enum, default_value = "inline")]
    pub(super) mode: RunMode,
    /// Folder for the points, sweep.json, sweep.csv and the plot.
    #[arg(long, required = true)]
    pub(super) out: Option<PathBuf>,
    /// Continue the interrupted sweep in --out: run only the points it
    /// has not saved (refused if it was another sweep).
    #[arg(long)]
    pub(super) resume: bool,
    /// Run only slice K of N (0 <= K < N) of the sweep's trials, balanced
    /// by estimated cost, into --out; `surveil sweep merge` joins them.
    #[arg(long, value_name = "K/N", value_parser = crate::lab::sweep::shard::ShardSpec::parse, conflicts_with = "slurm")]
    pub(super) shard: Option<crate::lab::sweep::shard::ShardSpec>,
    /// Write the scripts that run the sweep as a SLURM job array of N
    /// shards and merge it into --out (OUT/slurm/submit.sh submits them).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=100_000), conflicts_with = "resume")]
    pub(super) slurm: Option<u64>,
    /// SLURM partition of the jobs (default: the cluster's).
    #[arg(long, requires = "slurm")]
    pub(super) partition: Option<String>,
    /// SLURM time limit of each job, as sbatch takes it (e.g. 02:00:00).
    #[arg(long, requires = "slurm")]
    pub(super) time: Option<String>,
    /// CPUs of each shard's task (its --threads).
    #[arg(long, requires = "slurm", default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=4096))]
    pub(super) cpus_per_task: u32,
    /// The surveil binary the jobs run, on the cluster's shared file
    /// system (default: this one).
    #[arg(long, requires = "slurm")]
    pub(super) binary: Option<PathBuf>,
    #[command(flatten)]
    pub(super) common: Common,
}

#[derive(clap::Subcommand)]
pub(super) enum SweepMerge {
    /// Merge the shards of one sweep (`--shard K/N` folders) into OUT,
    /// the files the unsharded sweep writes, byte for byte.
    Merge {
        /// Folder for the merged sweep.
        out: PathBuf,
        /// Every shard's folder.
        #[arg(required = true)]
        shards: Vec<PathBuf>,
    },
}

#[derive(clap::Args)]
pub(super) struct TuneArgs {
    /// Scenario TOML file, or the name of a shipped experiment; several:
    /// one shared set tuned over them all (the worst ratio to each one's
    /// bound).
    #[arg(required = true, num_args = 1..)]
    pub(super) scenarios: Vec<String>,
    /// Scenarios only checked after a family tuning, never tuned on.
    #[arg(long = "held-out", num_args = 1..)]
    pub(super) held_out: Vec<String>,
    /// The variant to tune (default: the first).
    #[arg(long)]
    pub(super) variant: Option<String>,
    /// Trials per evaluation (the objective is noisy; candidates of one
    /// generation share the same trials); default 16.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub(super) trials: Option<u64>,
    /// Generations; default 50.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..10_000))]
    pub(super) generations: Option<u64>,
    /// Candidates per generation; default twice the parameters (at least 4).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..10_000))]
    pub(super) population: Option<u64>,
    /// One (w0, w1) pair per UAV instead of one shared pair.
    #[arg(long)]
    pub(super) per_uav: bool,
    /// Seed of the ISIS sampling.
    #[arg(long, default_value_t = 1)]
    pub(super) seed: u64,
    /// Write the weights file here (default: print it).
    #[arg(long)]
    pub(super) out: Option<PathBuf>,
    #[command(flatten)]
    pub(super) common: Common,
}

#[derive(clap::Args)]
pub(super) struct BenchArgs {
    /// Fewer ticks per work: a smoke test, not a measurement.
    #[arg(long)]
    pub(super) quick: bool,
    /// Also run the numpy implementation of the same model (python3 with numpy).
    #[arg(long)]
    pub(super) numpy: bool,
    /// The numpy script.
    #[arg(long, default_value = crate::lab::bench::numpy::DEFAULT_SCRIPT)]
    pub(super) numpy_script: PathBuf,
    /// Skip works with more UAVs than this.
    #[arg(long)]
    pub(super) max_uavs: Option<u32>,
    /// Leave out the table of run modes (threads, processes, zenoh).
    #[arg(long)]
    pub(super) no_modes: bool,
}

#[derive(clap::Args)]
pub(super) struct Common {
    /// Worker threads for parallel trials (default: one per core). The
    /// results do not depend on it.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..4096))]
    pub(super) threads: Option<u64>,
    /// No progress bar.
    #[arg(long, short)]
    pub(super) quiet: bool,
    /// Run even if the memory estimate exceeds the memory available.
    #[arg(long)]
    pub(super) force: bool,
}

impl Common {
    pub(super) fn apply(&self) -> anyhow::Result<()> {
        if let Some(n) = self.threads {
            rayon::ThreadPoolBuilder::new()
                .num_threads(n as usize)
                .build_global()?;
        }
        Ok(())
    }
}
