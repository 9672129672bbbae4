//! What a scenario plans to fail, and when ([`super`] referees it).

use super::*;

/// How a UAV fails.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FailureKind {
    /// Vehicle and agent are gone: it stops flying, seeing and talking.
    Crash,
    /// The radio is dead: the vehicle flies on toward its last target,
    /// the agent sends nothing.
    Silent,
    /// The tank ran dry in the air ([`crate::energy`]): a crash the world
    /// causes, recorded with the tick it ran dry; never planned.
    EnergyOut,
    /// A worn part failed in the air ([`crate::health`]): a crash the
    /// world causes; never planned.
    Worn,
}

/// One planned failure, as a scenario's `[[failures]]` entry names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct FailureSpec {
    pub uav: UavId,
    /// The first tick at which the UAV is failed.
    pub tick: Tick,
    pub kind: FailureKind,
}

/// Why a failure plan cannot be used.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FailurePlanError {
    /// The plan names a UAV the run does not have.
    #[error("failure for uav {uav}, but the run has only {count} UAVs")]
    NoSuchUav { uav: UavId, count: usize },
    /// The plan fails one UAV twice.
    #[error("uav {uav} is planned to fail twice")]
    Twice { uav: UavId },
    /// Tick 0 has no previous tick to hold a target from; failures start
    /// at tick 1 or later.
    #[error("failure of uav {uav} at tick {tick}: failures start at tick 1")]
    TooEarly { uav: UavId, tick: Tick },
    /// An energy-out or a worn failure is what the world records, not a
    /// plan.
    #[error("failure of uav {uav}: kind {kind} cannot be planned (the world records it)")]
    Unplannable { uav: UavId, kind: &'static str },
}

/// A validated failure plan: at most one failure per UAV, sorted by
/// `(tick, uav)`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FailurePlan {
    specs: Vec<FailureSpec>,
}

impl FailurePlan {
    pub fn new(specs: &[FailureSpec], uav_count: usize) -> Result<Self, FailurePlanError> {
        let mut sorted = specs.to_vec();
        sorted.sort_by_key(|s| (s.tick, s.uav));
        for (i, s) in sorted.iter().enumerate() {
            if s.uav as usize >= uav_count {
                return Err(FailurePlanError::NoSuchUav {
                    uav: s.uav,
                    count: uav_count,
                });
            }
            if s.tick < 1 {
                return Err(FailurePlanError::TooEarly {
                    uav: s.uav,
                    tick: s.tick,
                });
            }
            let world_made = match s.kind {
                FailureKind::EnergyOut => Some("energy-out"),
                FailureKind::Worn => Some("worn"),
                FailureKind::Crash | FailureKind::Silent => None,
            };
            if let Some(kind) = world_made {
                return Err(FailurePlanError::Unplannable { uav: s.uav, kind });
            }
            if sorted[..i].iter().any(|o| o.uav == s.uav) {
                return Err(FailurePlanError::Twice { uav: s.uav });
            }
        }
        Ok(Self { specs: sorted })
    }

    pub fn specs(&self) -> &[FailureSpec] {
        &self.specs
    }

    /// The planned failure of one UAV, if any.
    pub fn of(&self, uav: UavId) -> Option<FailureSpec> {
        self.specs.iter().copied().find(|s| s.uav == uav)
    }

    /// UAVs whose crash is injected at the start of tick `t`, by id.
    pub fn crashes_at(&self, t: Tick) -> impl Iterator<Item = UavId> + '_ {
        self.specs
            .iter()
            .filter(move |s| s.tick == t && s.kind == FailureKind::Crash)
            .map(|s| s.uav)
    }

    /// Whether `uav`'s agent must stay silent when it handles `Tick(t)`.
    pub fn silent(&self, uav: UavId, t: Tick) -> bool {
        self.of(uav)
            .is_some_and(|s| s.kind == FailureKind::Silent && t >= s.tick)
    }
}
