//! A scenario's `[trace]` table and the belief maps a trace follows
//! (also `--trace-beliefs`): part of what a user writes, so it lives with
//! the scenario; [`crate::lab::trace`] writes the trace it asks for.

use serde::{Deserialize, Serialize};
use surveil_world::check::{Checked, FieldError};
use surveil_world::messages::UavId;

/// Which agents' whole belief maps a trace follows (every agent's
/// believed max age is recorded whenever the run mode holds the agents).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum BeliefMaps {
    /// `"all"` or `"none"`.
    Named(BeliefWord),
    /// These UAVs' agents.
    Uavs(Vec<UavId>),
}

/// The words [`BeliefMaps`] takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BeliefWord {
    All,
    None,
}

/// No agent's map: they are the largest table (about two rows per
/// sighting per agent followed: half the rows of a 5-UAV Table 1 trial
/// with every agent) and writing them costs a 50-trial Table 1 run about
/// a tenth of its time more; `all` or a list asks for them.
impl Default for BeliefMaps {
    fn default() -> Self {
        BeliefMaps::Named(BeliefWord::None)
    }
}

impl BeliefMaps {
    /// Parses `all`, `none` or a comma-separated list of UAV ids (the
    /// `--trace-beliefs` value).
    pub fn parse(text: &str) -> Result<Self, String> {
        match text.trim() {
            "all" => Ok(BeliefMaps::Named(BeliefWord::All)),
            "none" => Ok(BeliefMaps::Named(BeliefWord::None)),
            list => list
                .split(',')
                .map(|s| s.trim().parse::<UavId>())
                .collect::<Result<Vec<_>, _>>()
                .map(BeliefMaps::Uavs)
                .map_err(|_| format!("`{text}`: expected all, none or UAV ids such as 0,2")),
        }
    }

    /// The UAVs whose maps are followed in a swarm of `uavs`.
    pub fn uavs(&self, uavs: u32) -> Vec<UavId> {
        match self {
            BeliefMaps::Named(BeliefWord::All) => (0..uavs).collect(),
            BeliefMaps::Named(BeliefWord::None) => vec![],
            BeliefMaps::Uavs(v) => v.clone(),
        }
    }

    /// Every listed id names a UAV of the swarm, once.
    pub fn check(&self, uavs: u32) -> Checked {
        if let BeliefMaps::Uavs(v) = self {
            for (i, &u) in v.iter().enumerate() {
                if u >= uavs {
                    return Err(FieldError::new(
                        "beliefs",
                        u,
                        format!(
                            "no such UAV: the swarm has ids 0 to {}",
                            uavs.saturating_sub(1)
                        ),
                    ));
                }
                if v[..i].contains(&u) {
                    return Err(FieldError::new("beliefs", u, "listed twice"));
                }
            }
        }
        Ok(())
    }
}

/// A scenario's `[trace]` table: `surveil run --out DIR` of this
/// scenario writes a trace as with `--trace` (sweeps and `reproduce` do
/// not trace).
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TraceSpec {
    /// Whose belief maps are followed: `"none"` (default), `"all"`, or a
    /// list of UAV ids.
    #[serde(default)]
    pub beliefs: BeliefMaps,
}

impl TraceSpec {
    pub fn check(&self, uavs: u32) -> Checked {
        self.beliefs.check(uavs)
    }
}
