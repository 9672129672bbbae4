//! What endurance makes of a tick, and the pairs of a relief and the
//! member it relieves.

use surveil_world::messages::UavId;
use surveil_world::{Point, Tick};

/// What endurance makes of one tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Decision {
    /// Fly here and land, in place of the policy's target.
    pub land_at: Option<Point>,
    /// Fly here (on the way to relieve a peer), in place of the policy's
    /// target.
    pub fly_to: Option<Point>,
    /// On its silent way to take this peer's place in the plan: fly where
    /// the policy says that place is (`crate::decide::Policy::relief`),
    /// else to `fly_to`.
    pub relieve: Option<UavId>,
    /// Send a peer update this tick (flying its policy).
    pub speak: bool,
}

impl Decision {
    /// Fly to the base at `at` and land (or stay landed), silent.
    pub(super) fn land(at: Point) -> Self {
        Self {
            land_at: Some(at),
            fly_to: None,
            relieve: None,
            speak: false,
        }
    }
}

/// A launch paired with the member it relieves, as every agent records
/// it: the leaver leaves at `leave_at`, when the relief can be in its
/// place.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pair {
    pub relief: UavId,
    pub leaver: UavId,
    pub launch: Tick,
    pub leave_at: Tick,
}

/// How a relief reaches a leaver's place: `reach(leaver, from, speed)`,
/// the ticks a UAV at `from` flying `speed` needs to be in `leaver`'s
/// place in the agent's plan (`crate::decide::Policy::relief`); `None`
/// when the plan has none (the leaver then leaves at the launch).
pub type Reach<'a> = &'a dyn Fn(UavId, Point, f64) -> Option<Tick>;
