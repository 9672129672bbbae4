//! Agent → world.

use super::UavId;
use crate::age_map::Tick;
use crate::geometry::Point;
use serde::{Deserialize, Serialize};

/// What an agent sends the world for `Tick(t)`: the command the world
/// flies, and the report its referee keeps. One message, so that a report
/// is accepted exactly when its command is.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Answer {
    pub command: Command,
    pub report: Report,
}

/// The UAV's answer to `Tick(t)`: the point it flies toward during tick `t`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Command {
    pub t: Tick,
    pub uav: UavId,
    pub target: Point,
    /// Hash of the agent's current plan (0 for planless policies), so the
    /// world can record whether replicated planners agree.
    pub plan_hash: u64,
    /// Land at the base at `target` when it is reached (with an energy
    /// model, [`crate::energy`]); a landed UAV stays landed while it asks
    /// for this and takes off when it does not.
    pub land: bool,
}

/// What the agent saw of its links and its peers while handling `Tick(t)`:
/// deterministic, since it counts only what the agent heard.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Report {
    /// Copies of its `PeerUpdate(t)` addressed to the other UAVs of the
    /// roster (each ends delivered or lost by its receiver's report, or, as
    /// the referee counts, addressed to a failed UAV or still in flight
    /// when the run ends).
    pub sent: u32,
    /// Peer updates heard at this tick (the link delivered them).
    pub delivered: u32,
    /// Peer updates due at this tick that the link lost.
    pub lost: u32,
    /// Peers declared failed at this tick (silent for `suspect_after`).
    pub declared: Vec<UavId>,
    /// Peers declared failed before and heard again at this tick.
    pub rejoined: Vec<UavId>,
    /// Size of its `PeerUpdate(t)` as encoded for a transport, bytes.
    pub bytes: u32,
}
