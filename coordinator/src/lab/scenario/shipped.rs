//! The shipped experiments as scenarios: [`crate::lab::catalog`] holds
//! their text (it sits below the scenario, whose loader reads shipped
//! weights files from it); this parses them.

use super::{Scenario, ScenarioLoadError, Source};
use crate::lab::catalog::{DEFAULT, EXPERIMENTS, find, weights};
use std::path::Path;

/// A shipped experiment, parsed, with its weights resolved from the binary.
pub fn scenario(name: &str) -> Result<Scenario, ScenarioLoadError> {
    let text = find(name).unwrap_or("");
    let path = std::path::PathBuf::from(format!("experiments/{name}.toml"));
    Scenario::parse_with(text, &path, &weights)
}

/// The embedded default scenario and its name.
pub fn default_scenario() -> Result<(Scenario, String), ScenarioLoadError> {
    let (name, text) = DEFAULT;
    let sc = Scenario::parse_with(text, Path::new("<embedded default>"), &weights)?;
    Ok((sc, name.to_owned()))
}

/// A scenario file, or a shipped experiment by name when no such file
/// exists; with the name its results carry.
pub fn scenario_or_file(arg: &str) -> Result<(Scenario, String), ScenarioLoadError> {
    let source = Source::file_or_shipped(arg)?;
    Ok((source.load()?, source.name))
}

/// One line per shipped experiment: its name and the first line of its
/// description.
pub fn listing() -> Result<String, ScenarioLoadError> {
    let mut out = String::new();
    for (name, _) in EXPERIMENTS {
        let sc = scenario(name)?;
        let first = sc
            .description
            .as_deref()
            .and_then(|d| d.lines().next())
            .unwrap_or("");
        out.push_str(&format!("{name:14} {first}\n"));
    }
    Ok(out)
}
