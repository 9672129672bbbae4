//! The scenarios shipped inside the binary: the paper's experiments
//! (`experiments/*.toml`) and those beyond it ([`BEYOND_PAPER`]: the
//! cyclic strategy's `cyclic-*` beside Table 1, the heterogeneous `fleet`
//! and the `priorities` map), and the default that `surveil run` uses
//! when no file is given.

use crate::lab::scenario::{Scenario, ScenarioLoadError};
use std::path::Path;

/// `(name, TOML text)` of every shipped experiment, in reproduce order.
pub const EXPERIMENTS: &[(&str, &str)] = &[
    ("fig5", include_str!("../../../experiments/fig5.toml")),
    ("fig6", include_str!("../../../experiments/fig6.toml")),
    (
        "planning",
        include_str!("../../../experiments/planning.toml"),
    ),
    ("fig7", include_str!("../../../experiments/fig7.toml")),
    ("fig8", include_str!("../../../experiments/fig8.toml")),
    ("fig15", include_str!("../../../experiments/fig15.toml")),
    (
        "table1-3",
        include_str!("../../../experiments/table1-3.toml"),
    ),
    (
        "table1-5",
        include_str!("../../../experiments/table1-5.toml"),
    ),
    (
        "table1-10",
        include_str!("../../../experiments/table1-10.toml"),
    ),
    (
        "cyclic-table1",
        include_str!("../../../experiments/cyclic-table1.toml"),
    ),
    (
        "cyclic-crash",
        include_str!("../../../experiments/cyclic-crash.toml"),
    ),
    ("fleet", include_str!("../../../experiments/fleet.toml")),
    (
        "priorities",
        include_str!("../../../experiments/priorities.toml"),
    ),
    (
        "table2-1-5n",
        include_str!("../../../experiments/table2-1-5n.toml"),
    ),
    (
        "table2-1-8n",
        include_str!("../../../experiments/table2-1-8n.toml"),
    ),
    (
        "table2-1-15n",
        include_str!("../../../experiments/table2-1-15n.toml"),
    ),
    (
        "table2-3-5n",
        include_str!("../../../experiments/table2-3-5n.toml"),
    ),
    (
        "table2-3-8n",
        include_str!("../../../experiments/table2-3-8n.toml"),
    ),
    (
        "table2-3-15n",
        include_str!("../../../experiments/table2-3-15n.toml"),
    ),
    (
        "table2-5-5n",
        include_str!("../../../experiments/table2-5-5n.toml"),
    ),
    (
        "table2-5-8n",
        include_str!("../../../experiments/table2-5-8n.toml"),
    ),
    (
        "table2-5-15n",
        include_str!("../../../experiments/table2-5-15n.toml"),
    ),
    (
        "table2-10-5n",
        include_str!("../../../experiments/table2-10-5n.toml"),
    ),
    (
        "table2-10-8n",
        include_str!("../../../experiments/table2-10-8n.toml"),
    ),
    (
        "table2-10-15n",
        include_str!("../../../experiments/table2-10-15n.toml"),
    ),
];

/// The shipped experiments that go beyond the paper (their descriptions
/// say so): the cyclic strategy's, the heterogeneous fleet and the
/// priority map. `surveil reproduce paper` leaves them out, `beyond`
/// runs them, `all` runs both.
pub const BEYOND_PAPER: &[&str] = &["cyclic-table1", "cyclic-crash", "fleet", "priorities"];

/// True for one of the paper's own figures or tables.
pub fn in_paper(name: &str) -> bool {
    !BEYOND_PAPER.contains(&name)
}

/// The scenario `surveil run` runs without a file: the paper's Fig. 8
/// setting (one UAV, 25×25 cells, lower bound 625).
pub const DEFAULT: (&str, &str) = ("fig8", include_str!("../../../experiments/fig8.toml"));

/// The shipped experiment of that name.
pub fn find(name: &str) -> Option<&'static str> {
    EXPERIMENTS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
}

/// `(path relative to experiments/, TOML text)` of every shipped weights
/// file, so shipped experiments run anywhere.
pub const WEIGHTS: &[(&str, &str)] = &[
    (
        "weights/table1-3-mrp.toml",
        include_str!("../../../experiments/weights/table1-3-mrp.toml"),
    ),
    (
        "weights/table1-5-mrp.toml",
        include_str!("../../../experiments/weights/table1-5-mrp.toml"),
    ),
    (
        "weights/table1-10-mrp.toml",
        include_str!("../../../experiments/weights/table1-10-mrp.toml"),
    ),
];

/// A shipped weights file, by the name a scenario gives it: the path it
/// is reported under and its text.
pub fn weights(name: &str) -> Result<(std::path::PathBuf, String), String> {
    WEIGHTS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(n, t)| (std::path::Path::new("experiments").join(n), (*t).to_owned()))
        .ok_or_else(|| format!("no shipped weights file {name:?}"))
}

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
    let source = crate::lab::scenario::Source::file_or_shipped(arg)?;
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
