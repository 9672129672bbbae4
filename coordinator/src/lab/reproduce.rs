//! `surveil reproduce`: regenerate the shipped experiments into a results
//! folder, one sub-folder each, optionally re-tuning the weights files
//! they use first; and the shipped studies (sweeps, [`crate::lab::sweep::study`])
//! into `studies/NAME/` of the same folder.

use crate::lab::experiment::summary::RunResults;
use crate::lab::experiment::{RunOptions, run_scenario};
use crate::lab::scenario::Scenario;
use crate::lab::scenario::shipped;
use crate::lab::sweep::study::{self, Study};
use crate::lab::sweep::{SweepOptions, SweepResults, run_sweep};
use crate::lab::tune::{TuneOptions, tune_scenario};
use crate::lab::{catalog, output};
use std::path::{Path, PathBuf};

/// A name on the command line that names no shipped experiment.
#[derive(Debug, thiserror::Error)]
#[error("no experiment named {name:?}; known: {known}")]
pub struct UnknownExperiment {
    pub name: String,
    pub known: String,
}

/// One thing `surveil reproduce` regenerates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reproducible {
    /// One of the paper's experiments ([`catalog::EXPERIMENTS`]).
    Experiment(&'static str),
    /// A study ([`study::STUDIES`]).
    Study(&'static str),
}

/// What `name` stands for: `all` (every shipped experiment, then the
/// studies), `paper` (the paper's figures and tables), `beyond` (the
/// experiments beyond the paper, [`catalog::BEYOND_PAPER`], then the
/// studies of such settings, [`study::BEYOND_PAPER`]), `studies`,
/// one experiment or study, or a group of experiments (`table1` is every
/// `table1-*`).
pub fn select(name: &str) -> Result<Vec<Reproducible>, UnknownExperiment> {
    let shipped = catalog::EXPERIMENTS
        .iter()
        .map(|(n, _)| Reproducible::Experiment(n));
    let of = |paper: bool| {
        catalog::EXPERIMENTS
            .iter()
            .filter(move |(n, _)| catalog::in_paper(n) == paper)
            .map(|(n, _)| Reproducible::Experiment(n))
    };
    let studies = study::names().map(Reproducible::Study);
    match name {
        "all" => return Ok(shipped.chain(studies).collect()),
        "paper" => return Ok(of(true).collect()),
        "beyond" => {
            let studies = study::BEYOND_PAPER.iter().map(|n| Reproducible::Study(n));
            return Ok(of(false).chain(studies).collect());
        }
        "studies" => return Ok(studies.collect()),
        _ => {}
    }
    if let Some((n, _)) = catalog::EXPERIMENTS.iter().find(|(n, _)| *n == name) {
        return Ok(vec![Reproducible::Experiment(n)]);
    }
    if let Some(n) = study::names().find(|n| *n == name) {
        return Ok(vec![Reproducible::Study(n)]);
    }
    let group: Vec<Reproducible> = catalog::EXPERIMENTS
        .iter()
        .filter(|(n, _)| n.starts_with(&format!("{name}-")))
        .map(|(n, _)| Reproducible::Experiment(n))
        .collect();
    if group.is_empty() {
        let names = catalog::EXPERIMENTS.iter().map(|(n, _)| *n);
        let known = names
            .chain(study::names())
            .chain(["paper", "beyond", "studies", "all"]);
        return Err(UnknownExperiment {
            name: name.to_owned(),
            known: known.collect::<Vec<_>>().join(", "),
        });
    }
    Ok(group)
}

/// How to reproduce.
#[derive(Clone, Debug)]
pub struct ReproduceOptions {
    /// Folder for the results (one sub-folder per experiment).
    pub out: PathBuf,
    /// Override of every experiment's trial count.
    pub trials: Option<u32>,
    /// Re-tune each weights file an experiment uses, with the settings it
    /// records, writing it under `experiments/`, before running.
    pub retune: bool,
    pub progress: bool,
    pub force: bool,
}

/// Runs one shipped experiment and writes its results; returns them and
/// the wall time in seconds.
pub fn reproduce_one(name: &str, opts: &ReproduceOptions) -> anyhow::Result<(RunResults, f64)> {
    let sc = if opts.retune {
        retune(name, opts.progress)?
    } else {
        shipped::scenario(name)?
    };
    let run = RunOptions {
        trials: opts.trials,
        progress: opts.progress,
        record_paths: true,
        force: opts.force,
        ..RunOptions::default()
    };
    let started = std::time::Instant::now();
    let results = run_scenario(&sc, name, &run)?;
    output::write_all(&results, &opts.out.join(name))?;
    Ok((results, started.elapsed().as_secs_f64()))
}

/// Runs one shipped study from scratch into `opts.out/studies/NAME/`
/// (`opts.trials` replaces the study's trials, `retune` does not apply:
/// studies use the weights compiled into the binary); returns its results
/// and the wall time in seconds.
pub fn reproduce_study(name: &str, opts: &ReproduceOptions) -> anyhow::Result<(SweepResults, f64)> {
    let study = Study::shipped(name).ok_or_else(|| UnknownExperiment {
        name: name.to_owned(),
        known: study::names().collect::<Vec<_>>().join(", "),
    })??;
    let sweep = study.prepare(opts.trials)?;
    let run = SweepOptions {
        out: opts.out.join("studies").join(name),
        resume: false,
        mode: crate::runtime::RunMode::Inline,
        progress: opts.progress,
        force: opts.force,
    };
    let started = std::time::Instant::now();
    let results = run_sweep(&sweep, &run)?;
    Ok((results, started.elapsed().as_secs_f64()))
}

/// Tunes again every weights file experiment `name` references, with the
/// settings recorded in it, writes them under `experiments/`, and returns
/// the scenario with the new weights.
///
/// Per-UAV weights are found in two stages, as the shipped files were: one
/// shared set from the analytic start, then one set per UAV from it.
pub fn retune(name: &str, progress: bool) -> anyhow::Result<Scenario> {
    use anyhow::Context;
    let text = catalog::find(name).context("not a shipped experiment")?;
    let path = PathBuf::from(format!("experiments/{name}.toml"));
    let sc = Scenario::parse_without_weights(text, &path)?;
    for v in &sc.variants {
        let Some(file) = &v.weights else { continue };
        let (_, body) = catalog::weights(file).map_err(anyhow::Error::msg)?;
        let old: crate::lab::weights::WeightsFile = toml::from_str(&body)?;
        let t = old
            .tuning
            .context("weights file without a [tuning] record")?;
        let opts = TuneOptions {
            variant: Some(t.variant.clone()),
            trials: Some(t.trials_per_evaluation),
            generations: Some(t.generations),
            population: Some(t.population),
            per_uav: t.per_uav,
            seed: t.isis_seed,
            progress,
        };
        let mut start = sc.clone();
        if opts.per_uav {
            let shared = TuneOptions {
                per_uav: false,
                ..opts.clone()
            };
            let w = tune_scenario(&sc, name, &shared)?;
            for sv in start
                .variants
                .iter_mut()
                .filter(|sv| sv.name.as_deref() == Some(t.variant.as_str()))
            {
                sv.policy = w.apply(&sv.policy).map_err(|m| anyhow::anyhow!("{m}"))?;
            }
        }
        let new = tune_scenario(&start, name, &opts)?;
        let out = Path::new("experiments").join(file);
        let body = format!(
            "# Written by `surveil reproduce {name} --retune`.\n{}",
            toml::to_string(&new)?
        );
        crate::files::write_atomic(&out, body.as_bytes())?;
        eprintln!("{name}: retuned {} into {}", t.variant, out.display());
    }
    Ok(Scenario::load(&path)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn groups_expand_and_unknown_names_list_the_known() {
        use Reproducible::{Experiment as E, Study as S};
        assert_eq!(
            select("table1").unwrap(),
            [E("table1-3"), E("table1-5"), E("table1-10")]
        );
        assert_eq!(select("fig8").unwrap(), [E("fig8")]);
        assert_eq!(select("run-length").unwrap(), [S("run-length")]);
        let e = select("fig99").unwrap_err().to_string();
        assert!(e.contains("fig99") && e.contains("fig8"), "{e}");
        assert!(e.contains("run-length") && e.contains("studies"), "{e}");
    }

    #[test]
    fn all_is_every_experiment_then_the_studies() {
        let all = select("all").unwrap();
        let paper = select("paper").unwrap();
        let beyond = select("beyond").unwrap();
        let studies = select("studies").unwrap();
        let (beyond, beyond_studies): (Vec<_>, Vec<_>) = beyond
            .into_iter()
            .partition(|r| matches!(r, Reproducible::Experiment(_)));
        assert_eq!(
            paper.len() + beyond.len(),
            catalog::EXPERIMENTS.len(),
            "{paper:?} {beyond:?}"
        );
        assert_eq!(beyond.len(), catalog::BEYOND_PAPER.len());
        assert_eq!(beyond_studies.len(), study::BEYOND_PAPER.len());
        assert!(beyond_studies.iter().all(|r| studies.contains(r)));
        assert!(!studies.is_empty());
        assert!(studies.iter().all(|r| matches!(r, Reproducible::Study(_))));
        let experiments: Vec<_> = all
            .iter()
            .copied()
            .filter(|r| matches!(r, Reproducible::Experiment(_)))
            .collect();
        assert_eq!(experiments.len(), catalog::EXPERIMENTS.len());
        assert!(paper.iter().chain(&beyond).all(|r| experiments.contains(r)));
        assert_eq!(all[experiments.len()..], studies[..]);
    }

    /// `paper` is what the descriptions call the paper's: each of its
    /// experiments' descriptions starts with "Paper", each of `beyond`'s
    /// with "Beyond the paper".
    #[test]
    fn the_paper_group_is_the_papers_own_experiments() {
        for (r, lead) in select("paper")
            .unwrap()
            .into_iter()
            .map(|r| (r, "Paper "))
            .chain(
                select("beyond")
                    .unwrap()
                    .into_iter()
                    .filter(|r| matches!(r, Reproducible::Experiment(_)))
                    .map(|r| (r, "Beyond the paper")),
            )
        {
            let Reproducible::Experiment(name) = r else {
                panic!("{r:?}")
            };
            let d = shipped::scenario(name).unwrap().description.unwrap();
            assert!(d.starts_with(lead), "{name}: {d}");
        }
    }
}
