//! The cyclic strategy (Chevaleyre 2004, beyond the paper): every UAV
//! flies one closed tour through every cell ([`surveil_world::tour`]),
//! the UAVs evenly spaced along it, so that a cell waits about `L/m`
//! ticks between two passes (`L` steps of tour, `m` UAVs, one cell per
//! tick) whatever the map says. It ignores the ages: what it needs is the
//! spacing.
//!
//! **Replicated, leaderless.** As SD: during tick 0 each UAV holds its
//! position; at tick 1 every agent makes the [`plan::plan`] from the
//! tick-0 poses it has heard (its own it remembers), the same inputs in
//! every agent, so the same slots, which start at tick 1 (the UAVs are
//! still at their tick-0 poses). Each tick a UAV flies to the earliest
//! point where it can meet its slot ([`plan::intercept`]): on the slot,
//! the slot's next position; a UAV that is early waits there (the
//! kinematic model hovers on a target it reaches) until the slot passes.
//!
//! **Re-spacing.** When the set of members changes, the survivors make a
//! new plan from the previous tick's poses, moved on by one step for a
//! UAV that was on its slot ([`predict`]: every agent knows the old plan). Until the agents' own failure
//! detection drives it, membership is local to this policy: a peer is a
//! member while its updates have stopped for fewer than `suspect_after`
//! ticks (told by [`Policy::heard`]); a crash at tick `T` is noticed at
//! `T + suspect_after` by every survivor at once (lockstep, nothing lost).
//!
//! **Motion.** The tour turns through right angles and reverses at cell
//! centres: only a vehicle that turns on the spot (the kinematic model)
//! flies it; scenarios reject `cyclic` with a turn-radius model
//! ([`crate::spec::PolicySpec::check_motion`]).

pub mod plan;

use crate::decide::{Context, Policy};
use plan::Plan;
use std::collections::BTreeMap;
use surveil_world::messages::UavId;
use surveil_world::tour::Tour;
use surveil_world::{Point, Pose, Tick};

/// The settings of the cyclic policy, as its scenario entry gives them.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CyclicSettings {
    /// Ticks without an update after which a peer is no longer spaced
    /// for; the default is `[comms]`'s, 10
    /// ([`surveil_world::comms::DEFAULT_SUSPECT_AFTER`]).
    pub suspect_after: u32,
}

impl Default for CyclicSettings {
    fn default() -> Self {
        Self {
            suspect_after: surveil_world::comms::DEFAULT_SUSPECT_AFTER,
        }
    }
}

impl CyclicSettings {
    /// Checks every setting; field paths are relative to the policy table.
    pub fn check(&self) -> surveil_world::check::Checked {
        surveil_world::check::int_in("suspect_after", self.suspect_after, 1, 1_000_000)
    }
}

/// The cyclic policy of one UAV.
pub struct CyclicPolicy {
    me: UavId,
    settings: CyclicSettings,
    /// Built at the first decision, from the context's grid.
    tour: Option<Tour>,
    /// Own pose at the previous tick (`None` before tick 0 was handled).
    prev: Option<Pose>,
    /// Latest tick each peer's update was sent at.
    heard: BTreeMap<UavId, Tick>,
    plan: Option<Plan>,
}

impl CyclicPolicy {
    pub fn new(me: UavId, settings: CyclicSettings) -> Self {
        Self {
            me,
            settings,
            tour: None,
            prev: None,
            heard: BTreeMap::new(),
            plan: None,
        }
    }

    /// The current plan, once made.
    pub fn plan(&self) -> Option<&Plan> {
        self.plan.as_ref()
    }

    /// Sorted members at tick `now`: this UAV and every peer in the
    /// context heard within the last `suspect_after` ticks (a live peer's
    /// latest update is of `now − 1`).
    fn members(&self, ctx: &Context) -> Vec<UavId> {
        let within = |u: &UavId| {
            self.heard
                .get(u)
                .is_some_and(|&t| ctx.now - 1 - t < self.settings.suspect_after as Tick)
        };
        let mut m: Vec<UavId> = ctx.peers.iter().map(|&(u, _)| u).filter(within).collect();
        m.push(self.me);
        m.sort_unstable();
        m.dedup();
        m
    }
}

impl Policy for CyclicPolicy {
    fn decide(&mut self, ctx: &Context) -> Point {
        let Some(prev) = self.prev.replace(ctx.pose) else {
            return ctx.pose.pos; // tick 0: hold, nobody knows the others yet
        };
        let members = self.members(ctx);
        let tour = self
            .tour
            .get_or_insert_with(|| Tour::boustrophedon(ctx.grid));
        if self.plan.as_ref().is_none_or(|p| p.members() != members) {
            let poses: Vec<Pose> = members
                .iter()
                .map(|&u| {
                    let heard = ctx.peers.iter().find(|(id, _)| *id == u);
                    let then = heard.map_or(prev, |&(_, p)| p);
                    predict(tour, self.plan.as_ref(), u, then, ctx.now)
                })
                .collect();
            self.plan = Some(plan::plan(tour, &members, &poses, ctx.now, ctx.speed));
        }
        let p = self.plan.as_ref().expect("planned above");
        let Some(s) = p.arc(self.me, ctx.now) else {
            return ctx.pose.pos;
        };
        plan::intercept(tour, ctx.pose.pos, s, p.rate, ctx.speed, 1).1
    }

    fn plan_hash(&self) -> u64 {
        self.plan.as_ref().map_or(0, Plan::hash)
    }

    fn heard(&mut self, from: UavId, t: Tick) {
        let e = self.heard.entry(from).or_insert(t);
        *e = (*e).max(t);
    }
}

/// Where `uav`, at `then` at tick `now − 1`, is at tick `now`, as every
/// agent can tell alike: on its slot of the old plan at `now − 1`, it is
/// on that slot at `now` (it followed the tour); otherwise it is taken to
/// be where it was (a start pose, held during tick 0).
fn predict(tour: &Tour, old: Option<&Plan>, uav: UavId, then: Pose, now: Tick) -> Pose {
    let slot = |t| old.and_then(|p| p.arc(uav, t)).map(|s| tour.point(s));
    match (slot(now - 1), slot(now)) {
        (Some(a), Some(b)) if a.dist(then.pos) <= 1e-9 * tour.grid.cell => Pose {
            pos: b,
            heading: then.heading,
        },
        _ => then,
    }
}

#[cfg(test)]
mod tests;
