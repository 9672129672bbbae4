//! Studies: a scenario and the parameters swept over it, kept together in
//! a study file `NAME.sweep.toml`:
//!
//! ```toml
//! description = "What the study asks."
//! scenario = "../table1-5.toml"        # the scenario swept, relative to this file
//! trials = 10                          # optional: replaces the scenario's count
//! set = ["ticks=2000,3000,4500,6000"]  # `surveil sweep --set` arguments
//! ```
//!
//! The scenario stays an ordinary scenario file, which `surveil run` takes
//! as it is; the study file only says how to sweep it. `surveil sweep
//! FILE.sweep.toml --out DIR` runs a study from disk; the studies under
//! `experiments/studies/` are compiled into the binary (with the scenario
//! and weights files they use) and `surveil reproduce studies` runs them
//! all into `experiments/results/studies/NAME/`.

use super::{Source, Sweep, SweepError};
use crate::lab::catalog;
use crate::lab::scenario::load::from_toml;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// How a study file's name ends.
pub const SUFFIX: &str = ".sweep.toml";

/// `(name, text)` of every shipped study file, in reproduce order.
pub const STUDIES: &[(&str, &str)] = &[
    (
        "run-length",
        include_str!("../../../../experiments/studies/run-length.sweep.toml"),
    ),
    (
        "crashes",
        include_str!("../../../../experiments/studies/crashes.sweep.toml"),
    ),
    (
        "loss",
        include_str!("../../../../experiments/studies/loss.sweep.toml"),
    ),
    (
        "burst",
        include_str!("../../../../experiments/studies/burst.sweep.toml"),
    ),
    (
        "partition",
        include_str!("../../../../experiments/studies/partition.sweep.toml"),
    ),
    (
        "cyclic-table1-uavs",
        include_str!("../../../../experiments/studies/cyclic-table1-uavs.sweep.toml"),
    ),
    (
        "detectors",
        include_str!("../../../../experiments/studies/detectors.sweep.toml"),
    ),
    (
        "spares",
        include_str!("../../../../experiments/studies/spares.sweep.toml"),
    ),
];

/// The shipped studies of settings beyond the paper, which `surveil
/// reproduce beyond` runs after the experiments beyond it: the spares a
/// swarm that recharges needs.
pub const BEYOND_PAPER: &[&str] = &["spares"];

/// `(path relative to experiments/, text)` of the scenario files under
/// `experiments/studies/` that shipped studies sweep (the paper's
/// experiments, which studies may sweep too, are in [`catalog`]).
pub const STUDY_SCENARIOS: &[(&str, &str)] = &[
    (
        "studies/crashes.toml",
        include_str!("../../../../experiments/studies/crashes.toml"),
    ),
    (
        "studies/loss.toml",
        include_str!("../../../../experiments/studies/loss.toml"),
    ),
    (
        "studies/partition.toml",
        include_str!("../../../../experiments/studies/partition.toml"),
    ),
    (
        "studies/detectors.toml",
        include_str!("../../../../experiments/studies/detectors.toml"),
    ),
    (
        "studies/spares.toml",
        include_str!("../../../../experiments/studies/spares.toml"),
    ),
];

/// A study file as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    #[serde(default)]
    pub description: Option<String>,
    /// The scenario file, relative to the study file's folder.
    pub scenario: String,
    /// Replaces the scenario's trial count (a sweep multiplies the work,
    /// so studies often run fewer trials than the scenario alone).
    #[serde(default)]
    pub trials: Option<u32>,
    /// The `--set` arguments, one string each.
    pub set: Vec<String>,
}

/// A study: its name, file and scenario.
pub struct Study {
    pub name: String,
    pub file: StudyFile,
    pub source: Source,
}

impl Study {
    /// A study file on disk; its scenario and weights files are read
    /// relative to it.
    pub fn load(path: &Path) -> Result<Self, SweepError> {
        let text =
            crate::lab::scenario::source::read_input(path).map_err(|e| SweepError::Study {
                path: path.to_owned(),
                reason: format!("cannot read: {e}"),
            })?;
        let file = parse(&text, path)?;
        let dir = path.parent().map(Path::to_owned).unwrap_or_default();
        let mut source = Source::file(&dir.join(&file.scenario))?;
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("study");
        source.name = name.strip_suffix(SUFFIX).unwrap_or(name).to_owned();
        Ok(Study {
            name: source.name.clone(),
            file,
            source,
        })
    }

    /// The shipped study `name`, from the binary; `None` if there is none.
    pub fn shipped(name: &str) -> Option<Result<Self, SweepError>> {
        let (name, text) = STUDIES.iter().find(|(n, _)| *n == name)?;
        Some(shipped(name, text))
    }

    /// The study's sweep; `trials` (a command-line override) wins over
    /// the file's `trials`.
    pub fn prepare(&self, trials: Option<u32>) -> Result<Sweep, SweepError> {
        super::prepare(&self.source, &self.file.set, trials.or(self.file.trials))
    }
}

fn shipped(name: &str, text: &str) -> Result<Study, SweepError> {
    let path = PathBuf::from(format!("experiments/studies/{name}{SUFFIX}"));
    let file = parse(text, &path)?;
    let bad = |reason: String| SweepError::Study {
        path: path.clone(),
        reason,
    };
    let rel = normalise("studies", &file.scenario).ok_or_else(|| {
        bad(format!(
            "scenario {:?} is outside experiments/",
            file.scenario
        ))
    })?;
    let text = embedded_scenario(&rel)
        .ok_or_else(|| bad(format!("scenario {:?} is not shipped", file.scenario)))?;
    let dir = rel.rsplit_once('/').map_or("", |(d, _)| d).to_owned();
    let source = Source {
        name: name.to_owned(),
        path: Path::new("experiments").join(&rel),
        text: text.to_owned(),
        weights: Box::new(move |w| {
            let rel = normalise(&dir, w).ok_or_else(|| format!("{w:?} is outside experiments/"))?;
            catalog::weights(&rel)
        }),
    };
    Ok(Study {
        name: name.to_owned(),
        file,
        source,
    })
}

/// Parses and checks a study file's text.
fn parse(text: &str, path: &Path) -> Result<StudyFile, SweepError> {
    let file: StudyFile = from_toml(text, path)?;
    let bad = |reason: &str| SweepError::Study {
        path: path.to_owned(),
        reason: reason.to_owned(),
    };
    if file.set.is_empty() {
        return Err(bad("`set` is empty: give at least one \"PATH=V1,V2,...\""));
    }
    let max = crate::lab::scenario::validate::MAX_TRIALS;
    if file.trials.is_some_and(|t| t == 0 || t > max) {
        return Err(bad(&format!("`trials` must be from 1 to {max}")));
    }
    Ok(file)
}

/// `rel` (a path in a file of folder `dir`, both relative to
/// `experiments/`) relative to `experiments/`; `None` if it leaves it or
/// is absolute.
fn normalise(dir: &str, rel: &str) -> Option<String> {
    if rel.starts_with('/') {
        return None;
    }
    let mut parts: Vec<&str> = dir.split('/').filter(|p| !p.is_empty()).collect();
    for p in rel.split('/') {
        match p {
            "" | "." => {}
            ".." => {
                parts.pop()?;
            }
            p => parts.push(p),
        }
    }
    Some(parts.join("/"))
}

/// A shipped scenario by its path relative to `experiments/`.
fn embedded_scenario(rel: &str) -> Option<&'static str> {
    match rel.strip_suffix(".toml") {
        Some(name) if !name.contains('/') => catalog::find(name),
        _ => STUDY_SCENARIOS
            .iter()
            .find(|(p, _)| *p == rel)
            .map(|(_, t)| *t),
    }
}

/// Whether a `surveil sweep` argument is a study file rather than a
/// scenario.
pub fn is_study_file(arg: &str) -> bool {
    arg.ends_with(SUFFIX)
}

/// The shipped studies' names, in reproduce order.
pub fn names() -> impl Iterator<Item = &'static str> + Clone {
    STUDIES.iter().map(|(n, _)| *n)
}

/// One line per shipped study: its name and the first line of its
/// description, as `surveil list` shows the experiments.
pub fn listing() -> Result<String, SweepError> {
    let mut out = String::new();
    for (name, text) in STUDIES {
        let file = parse(text, Path::new(name))?;
        let first = file
            .description
            .as_deref()
            .and_then(|d| d.lines().find(|l| !l.is_empty()));
        out.push_str(&format!("{name:14} (study) {}\n", first.unwrap_or("")));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_paths_stay_inside_experiments() {
        assert_eq!(
            normalise("studies", "../table1-5.toml").as_deref(),
            Some("table1-5.toml")
        );
        assert_eq!(
            normalise("studies", "./a/../b.toml").as_deref(),
            Some("studies/b.toml")
        );
        assert_eq!(
            normalise("studies", "../weights/table1-5-mrp.toml").as_deref(),
            Some("weights/table1-5-mrp.toml")
        );
        assert_eq!(normalise("studies", "../../etc/passwd"), None);
        assert_eq!(normalise("", "/etc/passwd"), None);
    }

    /// Every file under `experiments/studies/` is compiled in, with the
    /// same text, so `surveil reproduce studies` runs what the folder holds.
    #[test]
    fn every_study_file_is_embedded() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../experiments/studies");
        let mut found = 0;
        for e in std::fs::read_dir(&dir).unwrap() {
            let path = e.unwrap().path();
            let file = path.file_name().unwrap().to_str().unwrap().to_owned();
            let text = std::fs::read_to_string(&path).unwrap();
            let embedded = match file.strip_suffix(SUFFIX) {
                Some(name) => STUDIES.iter().find(|(n, _)| *n == name).map(|s| s.1),
                None => embedded_scenario(&format!("studies/{file}")),
            };
            assert_eq!(
                embedded,
                Some(text.as_str()),
                "{file} is not embedded as it is"
            );
            found += 1;
        }
        assert_eq!(found, STUDIES.len() + STUDY_SCENARIOS.len());
    }

    /// Each shipped study resolves every point (its paths, values and
    /// weights files work), and its name is no experiment's or group's.
    #[test]
    fn shipped_studies_resolve_and_have_names_of_their_own() {
        for name in names() {
            let study = Study::shipped(name).unwrap().unwrap();
            let sweep = study.prepare(None).unwrap();
            assert!(sweep.points.len() > 1, "{name}");
            assert!(
                crate::lab::catalog::find(name).is_none(),
                "{name} is an experiment"
            );
            assert!(!["all", "paper", "studies"].contains(&name), "{name}");
            assert!(
                crate::lab::catalog::EXPERIMENTS
                    .iter()
                    .all(|(e, _)| !e.starts_with(&format!("{name}-"))),
                "{name} is a group of experiments"
            );
        }
        assert!(listing().unwrap().contains("run-length"));
    }
}
