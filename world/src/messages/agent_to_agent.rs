//! Agent → agent.

use super::UavId;
use crate::age_map::Tick;
use crate::geometry::Pose;
use crate::grid::CellId;
use crate::rng::hash_key;
use serde::{Deserialize, Serialize};

/// What UAV `from` tells every peer after deciding tick `t`: where it is,
/// which cells it saw (its own sightings only, stamped `t`), and which
/// replicated plan it flies. Peers hear it at `Tick(t + 1 + delay)`
/// unless the link loses it (`surveil_world::link`).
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
/// members it is made for (sorted) and the pose used for each. A plan is
/// a pure function of its view, so agents on one view fly one plan.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct View {
    /// Ordering among views: a later proposal has a higher epoch.
    pub epoch: u64,
    /// Sorted, distinct.
    pub members: Vec<UavId>,
    /// `poses[i]` is the pose `members[i]` is planned from.
    pub poses: Vec<Pose>,
}

impl View {
    /// The view's name: its epoch and a hash of epoch, members and poses
    /// (bit patterns), the same on every machine.
    pub fn id(&self) -> ViewId {
        let mut key = Vec::with_capacity(1 + 4 * self.members.len());
        key.push(self.epoch);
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
