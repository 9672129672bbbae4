//! Weights files: tuned policy parameters that scenarios reference by
//! `weights = "FILE"` in a `[[variants]]` entry, so that running an
//! experiment does not re-tune (paper §3: the MRP weights are found
//! offline, for each swarm size, and may differ between UAVs).
//!
//! A file is TOML written by `surveil tune`: the policy's tunable weights
//! ([`Weights`], in ticks per unit distance, tagged by `policy`) and a
//! `[tuning]` record of how they were found. Applying a file replaces the
//! variant's own weights ([`surveil_agents::PolicySpec::with_weights`]).

use serde::{Deserialize, Serialize};
use surveil_agents::Weights;

/// What `surveil tune` found and how.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tuning {
    /// The scenario and variant tuned.
    pub scenario: String,
    pub variant: String,
    /// Trials per evaluation (common random numbers within a generation).
    pub trials_per_evaluation: u64,
    pub generations: usize,
    pub population: usize,
    pub isis_seed: u64,
    /// One pair per UAV (`true`) or one shared pair.
    #[serde(default)]
    pub per_uav: bool,
    /// Objective calls made.
    pub evaluations: usize,
    /// Mean worst age of the tuned weights and of the analytic ones
    /// (`w0 = -1/V`, `w1 = +1/V`) on the scenario's own trials, which no
    /// tuning evaluation used.
    pub check_trials: u32,
    pub tuned_worst_age: f64,
    pub analytic_worst_age: f64,
}

/// A weights file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WeightsFile {
    /// `policy = "target"` with `w0`, or `policy = "mrp"` with `[[per_uav]]`.
    #[serde(flatten)]
    pub weights: Weights,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tuning: Option<Tuning>,
}

/// The text of a weights file as `surveil tune` writes it: a comment
/// recording the command that made it, then the TOML.
pub fn file_text(file: &WeightsFile, command: &str) -> Result<String, toml::ser::Error> {
    Ok(format!(
        "# Written by `surveil {command}`; weights in ticks per unit distance.\n{}",
        toml::to_string(file)?
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use surveil_agents::policy::mrp::MrpWeights;

    #[test]
    fn files_round_trip_and_reject_strangers() {
        let f = WeightsFile {
            weights: Weights::Mrp {
                per_uav: vec![MrpWeights { w0: -1.5, w1: 2.25 }],
            },
            tuning: None,
        };
        let text = toml::to_string(&f).unwrap();
        assert!(text.contains("policy = \"mrp\""), "{text}");
        assert_eq!(toml::from_str::<WeightsFile>(&text).unwrap(), f);
        let t: WeightsFile = toml::from_str("policy = \"target\"\nw0 = -3.0\n").unwrap();
        assert_eq!(t.weights, Weights::Target { w0: -3.0 });
        assert!(toml::from_str::<WeightsFile>("policy = \"target\"\nw0 = -3.0\nw9 = 1\n").is_err());
        assert!(toml::from_str::<WeightsFile>("policy = \"sd\"\n").is_err());
    }
}
