//! The scenarios shipped inside the binary: the paper's experiments
//! (`experiments/*.toml`) and those beyond it ([`BEYOND_PAPER`]: the
//! cyclic strategy's `cyclic-*` beside Table 1, the heterogeneous `fleet`,
//! `endurance` and the `priorities` map), and the default that `surveil run` uses
//! when no file is given.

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
        "endurance",
        include_str!("../../../experiments/endurance.toml"),
    ),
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
/// say so): the cyclic strategy's, the heterogeneous fleet, endurance
/// (tanks, a base and spares) and the priority map. `surveil reproduce paper` leaves them out, `beyond`
/// runs them, `all` runs both.
pub const BEYOND_PAPER: &[&str] = &[
    "cyclic-table1",
    "cyclic-crash",
    "fleet",
    "endurance",
    "priorities",
];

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
    (
        "weights/table1-10-shared.toml",
        include_str!("../../../experiments/weights/table1-10-shared.toml"),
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
