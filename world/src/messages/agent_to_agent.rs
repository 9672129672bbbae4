//! Agent → agent.

use super::UavId;
use crate::age_map::Tick;
use crate::geometry::Pose;
use crate::grid::CellId;
use serde::{Deserialize, Serialize};

/// What UAV `from` tells every peer after deciding tick `t`: where it is
/// and which cells it saw (its own sightings only, stamped `t`). Peers
/// merge it when they handle `Tick(t + 1)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PeerUpdate {
    pub t: Tick,
    pub from: UavId,
    pub pose: Pose,
    /// Seen at `t`.
    pub seen: Vec<CellId>,
    /// Seen at `t - 1`.
    pub passed: Vec<CellId>,
    pub plan_hash: u64,
}
