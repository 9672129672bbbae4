//! Agent → world.

use super::UavId;
use crate::age_map::Tick;
use crate::geometry::Point;
use serde::{Deserialize, Serialize};

/// The UAV's answer to `Tick(t)`: the point it flies toward during tick `t`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Command {
    pub t: Tick,
    pub uav: UavId,
    pub target: Point,
    /// Hash of the agent's current plan (0 for planless policies), so the
    /// world can record whether replicated planners agree.
    pub plan_hash: u64,
}
