//! Agent → agent.

use super::UavId;
use crate::age_map::Tick;
use crate::geometry::Pose;
use crate::grid::CellId;
use crate::rng::hash_key;
use serde::{Deserialize, Serialize};

/// What UAV `from` tells every peer after deciding tick `t`: where it is,
/// which cells it saw (its own sightings, stamped `t`), which replicated
/// plan it flies, and its [`Gossip`]: what it has not heard lately and
/// the records of others it passes on. Peers hear it at
/// `Tick(t + 1 + delay)` unless the link loses it (`surveil_world::link`).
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
    /// The view the sender's plan was made from ([`ViewId::NONE`] for a
    /// planless policy): a few bytes every tick.
    pub view: ViewId,
    /// The whole view, sent only when the sender heard a peer on a view
    /// its own beats, so that the peer can adopt it.
    pub full_view: Option<View>,
    /// What the sender lacks and what it relays.
    pub gossip: Gossip,
}

/// The gossip part of a peer update: the exceptions to "I have heard
/// everyone's update of `t - 1 - delay`", and the records of other
/// updates the sender passes on. Both are empty when nothing was lost, so
/// a swarm on perfect links pays two bytes an update for them.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Gossip {
    /// One entry per roster member (the sender excepted) whose freshest
    /// known tick is older than `t - 1 - delay`, or whose records the
    /// sender lacks within its window, by id. Every member left out is
    /// known alive at `t - 1 - delay` with no record missing.
    pub stale: Vec<Stale>,
    /// Records of updates (the sender's own or others') that a peer said
    /// it lacks, by origin and tick.
    pub records: Vec<Record>,
}

/// One member of the sender's digest. A member left out is known alive
/// at `t - 1 - delay`, heard directly (one hop).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Stale {
    pub uav: UavId,
    /// Ticks the freshest news of `uav` is older than `t - 1 - delay`:
    /// the sender knows `uav` was alive at `t - 1 - delay - age`.
    pub age: u32,
    /// Bit `i` set: the sender lacks `uav`'s record of tick
    /// `t - 1 - delay - i`, although `uav` was alive then.
    pub gaps: u64,
    /// Radio hops the sender's freshest news of `uav` travelled (1: heard
    /// from `uav` itself), so that a receiver can tell distance from
    /// silence; saturates at 255.
    pub hops: u8,
}

/// The own part of one update, as a peer passes it on: its origin, how
/// many ticks before the carrying update it was sent, the origin's pose
/// then and its sightings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Record {
    pub origin: UavId,
    /// The record is of tick `t - back` of the update carrying it.
    pub back: u32,
    pub pose: Pose,
    /// Seen at its tick.
    pub seen: Vec<CellId>,
    /// Seen the tick before.
    pub passed: Vec<CellId>,
}

/// Names a [`View`]: its epoch and the hash of its content.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct ViewId {
    pub epoch: u64,
    pub hash: u64,
}

impl ViewId {
    /// No view (yet, or a planless policy).
    pub const NONE: ViewId = ViewId { epoch: 0, hash: 0 };
}

/// The inputs of a replicated plan, agreed by handing them around: the
/// members it is made for (sorted), the pose used for each and the tick
/// the plan counts from. A plan is a pure function of its view, so agents
/// on one view fly one plan.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct View {
    /// Ordering among views: a later proposal has a higher epoch.
    pub epoch: u64,
    /// The tick the poses are of (or, for a plan that runs on a clock, the
    /// tick it starts at).
    pub at: Tick,
    /// Sorted, distinct.
    pub members: Vec<UavId>,
    /// `poses[i]` is the pose `members[i]` is planned from.
    pub poses: Vec<Pose>,
}

impl View {
    /// The view's name: its epoch and a hash of epoch, tick, members and
    /// poses (bit patterns), the same on every machine.
    pub fn id(&self) -> ViewId {
        let mut key = Vec::with_capacity(2 + 4 * self.members.len());
        key.push(self.epoch);
        key.push(self.at as u64);
        for (&u, p) in self.members.iter().zip(&self.poses) {
            key.extend([
                u as u64,
                p.pos.x.to_bits(),
                p.pos.y.to_bits(),
                p.heading.to_bits(),
            ]);
        }
        // Never NONE's hash, so that any view is told apart from none.
        let hash = hash_key(0x71E3_u64, &key).max(1);
        ViewId {
            epoch: self.epoch,
            hash,
        }
    }
}
