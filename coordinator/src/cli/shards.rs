//! The flows of a sweep split into shards: `--shard K/N`, `--slurm N`
//! and `surveil sweep merge`.

use super::args::SweepArgs;
use crate::lab::sweep::shard::{Plan, ShardSpec, run_shard};
use crate::lab::sweep::slurm::SlurmJob;
use crate::lab::sweep::{Sweep, SweepError, SweepOptions, merge};
use clap::ValueEnum;
use std::path::{Path, PathBuf};

/// `--shard K/N`: runs the slice, printing its estimate.
pub(super) fn shard(sweep: &Sweep, shard: ShardSpec, opts: &SweepOptions) -> anyhow::Result<()> {
    let started = std::time::Instant::now();
    let report = run_shard(sweep, shard, opts)?;
    eprintln!(
        "{}: {} trial(s) ({} resumed) in {:.1} s, results in {}",
        sweep.name,
        report.trials,
        report.resumed,
        started.elapsed().as_secs_f64(),
        opts.out.display()
    );
    println!("{}", report.plan_line);
    Ok(())
}

/// `surveil sweep merge OUT DIR…`.
pub(super) fn merge(out: &Path, shards: &[PathBuf]) -> anyhow::Result<()> {
    let merged = merge::merge(out, shards)?;
    eprintln!(
        "{}: {} shard(s), {} trial(s) merged, results in {}",
        merged.results.scenario,
        merged.shards,
        merged.trials,
        out.display()
    );
    print!("{}", crate::lab::sweep::results::table(&merged.results));
    Ok(())
}

/// `--slurm N`: writes the job scripts and prints every shard's estimate
/// and the command that submits them.
pub(super) fn slurm(args: &SweepArgs, sweep: &Sweep) -> anyhow::Result<()> {
    let n = args.slurm.expect("--slurm given") as usize;
    let plan = Plan::of(sweep, n);
    if n > plan.units.len() {
        return Err(SweepError::Shard(format!(
            "--slurm {n}: the sweep has {} trial(s), so at most {} shards",
            plan.units.len(),
            plan.units.len()
        ))
        .into());
    }
    let out = args.out.as_deref().expect("clap requires --out");
    std::fs::create_dir_all(out)
        .map_err(|e| anyhow::anyhow!("cannot create {}: {e}", out.display()))?;
    let out = std::fs::canonicalize(out)?;
    let scenario = args.scenario.as_deref().expect("clap requires a scenario");
    // A file by its absolute path; a shipped experiment by its name.
    let scenario = match Path::new(scenario).is_file() {
        true => std::fs::canonicalize(scenario)?.display().to_string(),
        false => scenario.to_owned(),
    };
    let mut sweep_args = vec![scenario];
    for s in &args.set {
        sweep_args.extend(["--set".to_owned(), s.clone()]);
    }
    if let Some(t) = args.trials {
        sweep_args.extend(["--trials".to_owned(), t.to_string()]);
    }
    let mode = args
        .mode
        .to_possible_value()
        .expect("every mode has a name");
    sweep_args.extend(["--mode".to_owned(), mode.get_name().to_owned()]);
    if args.common.force {
        sweep_args.push("--force".into());
    }
    let binary = match &args.binary {
        Some(b) => b.clone(),
        None => std::env::current_exe()?,
    };
    let job = SlurmJob {
        name: sweep.name.clone(),
        binary,
        sweep_args,
        out: out.clone(),
        shards: n,
        partition: args.partition.clone(),
        time: args.time.clone(),
        cpus_per_task: args.cpus_per_task,
    };
    let submit = job.write()?;
    for k in 0..n {
        println!("{}", plan.describe(k));
    }
    println!(
        "largest shard's estimate / smallest's: {:.3}",
        plan.imbalance()
    );
    eprintln!(
        "{}: {n} shard(s) written as SLURM jobs under {}; submit them with\n  sh {}",
        sweep.name,
        out.join("slurm").display(),
        submit.display()
    );
    Ok(())
}
