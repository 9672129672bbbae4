//! Weights files: tuned policy parameters that scenarios reference by
//! `weights = "FILE"` in a `[[variants]]` entry, so that running an
//! experiment does not re-tune (paper §3: the MRP weights are found
//! offline, for each swarm size, and may differ between UAVs).
//!
//! A file is TOML written by `surveil tune`: `policy = "NAME"`, the fields
//! of that policy's table that tuning sets (its
//! `surveil_agents::PolicyDef::tuned_fields`: `w0` for target,
//! `[[per_uav]]` for MRP), and a `[tuning]` record of how they were found.
//! Applying a file writes those fields over the variant's own and reads
//! the table again, so the policy checks them as it checks a scenario's.

use serde::{Deserialize, Serialize};
use serde_value::Value;
use std::collections::BTreeMap;
use surveil_agents::PolicySpec;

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
    /// Trials those calls ran (fewer than `evaluations × trials` where
    /// candidates stopped early); absent in files written before.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trials_run: Option<u64>,
    /// Mean worst age of the tuned weights and of the policy's reference
    /// ones (for MRP and target the analytic `w0 = -1/V`, `w1 = +1/V`) on
    /// the scenario's own trials, which no tuning evaluation used.
    pub check_trials: u32,
    pub tuned_worst_age: f64,
    pub analytic_worst_age: f64,
}

/// How a family tuning was done and what it found, as a weights file
/// records it (`[family]`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FamilyTuning {
    /// The scenarios tuned on and those only checked.
    pub train: Vec<String>,
    pub held_out: Vec<String>,
    pub variant: String,
    pub trials_per_evaluation: u64,
    pub generations: usize,
    pub population: usize,
    pub isis_seed: u64,
    pub evaluations: usize,
    pub trials_run: u64,
    /// The objective (worst ratio over `train`) of the tuned parameters
    /// in the last generation's trials.
    pub objective: f64,
    /// Every scenario on its own trials.
    pub checks: Vec<FamilyCheck>,
}

/// One scenario's check: mean worst age over its bound, tuned and for
/// each other variant of the scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FamilyCheck {
    pub scenario: String,
    pub held_out: bool,
    pub lower_bound: f64,
    pub trials: u32,
    pub tuned_ratio: f64,
    /// `[name, ratio]` of each other variant.
    pub others: Vec<(String, f64)>,
}

/// A weights file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WeightsFile {
    /// The policy whose parameters these are.
    pub policy: String,
    /// The tuned fields of its table.
    #[serde(flatten)]
    pub fields: BTreeMap<String, Value>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tuning: Option<Tuning>,
    /// A family tuning's record (`surveil tune A B … --held-out …`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub family: Option<FamilyTuning>,
}

/// Why a weights file does not fit a variant.
#[derive(Debug, PartialEq)]
pub enum Misfit {
    /// The file is for another policy (a mistake in the scenario's
    /// `weights` field).
    Policy { file: String, variant: String },
    /// A field the policy does not tune, or a table it refuses (a mistake
    /// in the file, at `field`).
    Field { field: String, reason: String },
}

impl std::fmt::Display for Misfit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Misfit::Policy { file, variant } => {
                write!(
                    f,
                    "weights for policy {file:?} do not fit policy {variant:?}"
                )
            }
            Misfit::Field { field, reason } => write!(f, "field `{field}`: {reason}"),
        }
    }
}

impl WeightsFile {
    /// The tuned fields of `spec`, as a file holds them.
    pub fn of(spec: &PolicySpec, tuning: Option<Tuning>) -> Self {
        let Value::Map(table) = spec.to_value() else {
            unreachable!("a policy serialises as a table")
        };
        let fields = table
            .into_iter()
            .filter_map(|(k, v)| match k {
                Value::String(k) if spec.tuned_fields().contains(&k.as_str()) => Some((k, v)),
                _ => None,
            })
            .collect();
        WeightsFile {
            policy: spec.name().to_owned(),
            fields,
            tuning,
            family: None,
        }
    }

    /// `spec` with this file's fields written over its own, read again
    /// through the policy registry (and so deserialised as the policy's
    /// own table is; the caller checks it).
    pub fn apply(&self, spec: &PolicySpec) -> Result<PolicySpec, Misfit> {
        if self.policy != spec.name() {
            return Err(Misfit::Policy {
                file: self.policy.clone(),
                variant: spec.label(),
            });
        }
        let tuned = spec.tuned_fields();
        if let Some(k) = self.fields.keys().find(|k| !tuned.contains(&k.as_str())) {
            let reason = if tuned.is_empty() {
                format!("policy {:?} has no tuned fields", self.policy)
            } else {
                format!(
                    "is not a tuned field of policy {:?} (it tunes {})",
                    self.policy,
                    tuned.join(", ")
                )
            };
            return Err(Misfit::Field {
                field: k.clone(),
                reason,
            });
        }
        let Value::Map(mut table) = spec.to_value() else {
            unreachable!("a policy serialises as a table")
        };
        // Every tuned field comes from the file, a field it leaves out
        // taking its default: a file without MRP's `units` (written
        // before the scaling) reads its weights in ticks per unit
        // distance whatever the variant says.
        table.retain(|k, _| !matches!(k, Value::String(k) if tuned.contains(&k.as_str())));
        for (k, v) in &self.fields {
            table.insert(Value::String(k.clone()), v.clone());
        }
        surveil_agents::policy::registry::parse(Value::Map(table)).map_err(|e| Misfit::Field {
            field: e.path,
            reason: e.message,
        })
    }
}

/// The text of a weights file as `surveil tune` writes it: a comment
/// recording the command that made it, then the TOML.
pub fn file_text(file: &WeightsFile, command: &str) -> Result<String, toml::ser::Error> {
    Ok(format!(
        "# Written by `surveil {command}`.\n{}",
        toml::to_string(file)?
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use surveil_agents::policy::mrp::MrpWeights;
    use surveil_agents::policy::{MrpSpec, SdSpec, TargetSpec};

    fn mrp(per_uav: Vec<MrpWeights>) -> PolicySpec {
        PolicySpec::new(MrpSpec {
            per_uav,
            ..Default::default()
        })
    }

    #[test]
    fn files_round_trip_and_reject_strangers() {
        let pair = MrpWeights { w0: -1.5, w1: 2.25 };
        let f = WeightsFile::of(&mrp(vec![pair]), None);
        let text = toml::to_string(&f).unwrap();
        assert!(text.starts_with("policy = \"mrp\""), "{text}");
        assert!(text.contains("[[per_uav]]"), "{text}");
        let back: WeightsFile = toml::from_str(&text).unwrap();
        assert_eq!(back.apply(&mrp(vec![])).unwrap(), mrp(vec![pair]));

        let target = PolicySpec::new(TargetSpec::default());
        let t: WeightsFile = toml::from_str("policy = \"target\"\nw0 = -3.0\n").unwrap();
        assert_eq!(
            t.apply(&target).unwrap().get::<TargetSpec>().unwrap().w0,
            Some(-3.0)
        );
        let stranger: WeightsFile =
            toml::from_str("policy = \"target\"\nw0 = -3.0\nw9 = 1\n").unwrap();
        assert!(
            matches!(stranger.apply(&target), Err(Misfit::Field { field, .. }) if field == "w9")
        );
        let sd = PolicySpec::new(SdSpec::default());
        let f: WeightsFile = toml::from_str("policy = \"sd\"\nw0 = 1\n").unwrap();
        let Err(Misfit::Field { reason, .. }) = f.apply(&sd) else {
            panic!("sd tunes nothing")
        };
        assert!(reason.contains("no tuned fields"), "{reason}");
        assert!(matches!(t.apply(&sd), Err(Misfit::Policy { .. })));
    }
}
