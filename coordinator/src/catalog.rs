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
