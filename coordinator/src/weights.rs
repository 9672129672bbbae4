//! Weights files: tuned policy parameters that scenarios reference by
//! `weights = "FILE"` in a `[[variants]]` entry, so that running an
//! experiment does not re-tune (paper §3: the MRP weights are found
//! offline, for each swarm size, and may differ between UAVs).
//!
//! A file is TOML written by `surveil tune`; the weights, in ticks per unit
//! distance, replace the variant's own.

use serde::{Deserialize, Serialize};
use surveil_agents::PolicySpec;
use surveil_agents::policy::mrp::MrpWeights;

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
#[serde(deny_unknown_fields)]
pub struct WeightsFile {
    /// The policy the weights are for (`target` or `mrp`).
    pub policy: String,
    /// Target policy: its `w0`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub w0: Option<f64>,
    /// MRP: one pair per UAV, in id order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub per_uav: Vec<MrpWeights>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tuning: Option<Tuning>,
}

impl WeightsFile {
    /// The policy with these weights in place of its own, or why they do
    /// not fit it.
    pub fn apply(&self, policy: &PolicySpec) -> Result<PolicySpec, String> {
        match (policy, self.policy.as_str()) {
            (PolicySpec::Target { distance, .. }, "target") => {
                let w0 = self.w0.ok_or("a target weights file needs w0")?;
                Ok(PolicySpec::Target {
                    w0: Some(w0),
                    distance: distance.clone(),
                })
            }
            (
                PolicySpec::Mrp {
                    w0, w1, distance, ..
                },
                "mrp",
            ) => {
                if self.per_uav.is_empty() {
                    return Err("an mrp weights file needs per_uav entries".into());
                }
                Ok(PolicySpec::Mrp {
                    w0: *w0,
                    w1: *w1,
                    per_uav: self.per_uav.clone(),
                    distance: distance.clone(),
                })
            }
            (p, w) => Err(format!(
                "weights for policy {w:?} do not fit policy {:?}",
                p.name()
            )),
        }
    }

    /// The parameter vector ISIS searches, in units of `1/V` (so one box
    /// suits every speed), and back.
    pub fn to_params(policy: &str, weights: &[MrpWeights], speed: f64) -> Vec<f64> {
        match policy {
            "target" => vec![weights[0].w0 * speed],
            _ => weights
                .iter()
                .flat_map(|w| [w.w0 * speed, w.w1 * speed])
                .collect(),
        }
    }

    /// Weights from an ISIS parameter vector (see [`Self::to_params`]);
    /// `uavs` pairs for MRP, the shared pair repeated when `x` holds one.
    pub fn from_params(policy: &str, x: &[f64], speed: f64, uavs: usize) -> Self {
        if policy == "target" {
            return Self {
                policy: policy.into(),
                w0: Some(x[0] / speed),
                per_uav: vec![],
                tuning: None,
            };
        }
        let pairs: Vec<MrpWeights> = x
            .chunks(2)
            .map(|c| MrpWeights {
                w0: c[0] / speed,
                w1: c[1] / speed,
            })
            .collect();
        let per_uav = (0..uavs).map(|i| pairs[i % pairs.len()]).collect();
        Self {
            policy: policy.into(),
            w0: None,
            per_uav,
            tuning: None,
        }
    }
}
