//! The scenarios shipped inside the binary: the paper's experiments
//! (`experiments/*.toml`) and the default that `surveil run` uses when no
//! file is given.

/// `(name, TOML text)` of every shipped experiment, in reproduce order.
pub const EXPERIMENTS: &[(&str, &str)] = &[
    ("fig5", include_str!("../../experiments/fig5.toml")),
    ("fig6", include_str!("../../experiments/fig6.toml")),
    ("planning", include_str!("../../experiments/planning.toml")),
    ("fig7", include_str!("../../experiments/fig7.toml")),
    ("fig8", include_str!("../../experiments/fig8.toml")),
    ("fig15", include_str!("../../experiments/fig15.toml")),
    (
        "table2-1-5n",
        include_str!("../../experiments/table2-1-5n.toml"),
    ),
    (
        "table2-1-8n",
        include_str!("../../experiments/table2-1-8n.toml"),
    ),
    (
        "table2-1-15n",
        include_str!("../../experiments/table2-1-15n.toml"),
    ),
    (
        "table2-3-5n",
        include_str!("../../experiments/table2-3-5n.toml"),
    ),
    (
        "table2-3-8n",
        include_str!("../../experiments/table2-3-8n.toml"),
    ),
    (
        "table2-3-15n",
        include_str!("../../experiments/table2-3-15n.toml"),
    ),
    (
        "table2-5-5n",
        include_str!("../../experiments/table2-5-5n.toml"),
    ),
    (
        "table2-5-8n",
        include_str!("../../experiments/table2-5-8n.toml"),
    ),
    (
        "table2-5-15n",
        include_str!("../../experiments/table2-5-15n.toml"),
    ),
    (
        "table2-10-5n",
        include_str!("../../experiments/table2-10-5n.toml"),
    ),
    (
        "table2-10-8n",
        include_str!("../../experiments/table2-10-8n.toml"),
    ),
    (
        "table2-10-15n",
        include_str!("../../experiments/table2-10-15n.toml"),
    ),
];

/// The scenario `surveil run` runs without a file: the paper's Fig. 8
/// setting (one UAV, 25×25 cells, lower bound 625).
pub const DEFAULT: (&str, &str) = ("fig8", include_str!("../../experiments/fig8.toml"));

/// The shipped experiment of that name.
pub fn find(name: &str) -> Option<&'static str> {
    EXPERIMENTS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
}
