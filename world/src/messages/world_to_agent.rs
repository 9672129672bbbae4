//! World → agent.

use super::UavId;
use crate::age_map::Tick;
use crate::geometry::Pose;
use crate::grid::CellId;
use serde::{Deserialize, Serialize};

/// Tick `t` for one UAV: its true pose after the last integration and the
/// cells it saw during it (at `t = 0`: the cell under its start
/// position), split by the tick they count for as [`crate::sensor::Credits`]
/// credits them. The agent decides its `Command(t)` from this.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TickMsg {
    pub t: Tick,
    pub uav: UavId,
    pub pose: Pose,
    /// Seen at `t`: credited on the tick's end, plus (dwell rule) the
    /// cell the UAV is in when its credit is already certain (it will
    /// count for `t` or later, see [`crate::sensor::Sensor::committed`]).
    pub seen: Vec<CellId>,
    /// Seen at `t - 1` (passed over during the last integration).
    pub passed: Vec<CellId>,
    /// Last tick of the run; the agent may exit after answering it.
    pub last: bool,
    /// Its own tank, landing state and the bases' free slots, with an
    /// energy model ([`crate::energy`]).
    pub energy: Option<crate::energy::EnergyObs>,
}
