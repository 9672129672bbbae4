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
//! UAV that was on its slot ([`predict`]: every agent knows the old
//! plan). The members are this UAV and the peers the agent believes alive
//! (`crate::membership`, in the context's `peers`): a crash at tick `T` is
//! declared by every survivor at `T + delay + suspect_after` with perfect
//! links, so all re-space at that tick alike. With lossy links agents may
//! hold different poses or members for a while and plan differently
//! (`plan_disagreeing_ticks` in the summary counts it); the cyclic plan
//! has no agreement rule of its own yet (SD's is the view exchange of
//! `crate::policy::sd::view`).
//!
//! **Motion.** The tour turns through right angles and reverses at cell
//! centres: only a vehicle that turns on the spot (the kinematic model)
//! flies it; scenarios reject `cyclic` with a turn-radius model
//! ([`crate::spec::PolicySpec::check_motion`]).

pub mod plan;

use crate::decide::{Context, Policy};
use plan::Plan;
use surveil_world::messages::UavId;
use surveil_world::tour::Tour;
use surveil_world::{Point, Pose, Tick};

/// The settings of the cyclic policy, as its scenario entry gives them:
/// none yet (whom it spaces for is the agent's failure detection, set by
/// `[comms] suspect_after`).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CyclicSettings {}

impl CyclicSettings {
    /// Checks every setting; field paths are relative to the policy table.
    pub fn check(&self) -> surveil_world::check::Checked {
        Ok(())
    }
}

/// The cyclic policy of one UAV.
pub struct CyclicPolicy {
    me: UavId,
    /// Built at the first decision, from the context's grid.
    tour: Option<Tour>,
    /// Own pose at the previous tick (`None` before tick 0 was handled).
    prev: Option<Pose>,
    plan: Option<Plan>,
    /// Every UAV's speed, in a heterogeneous fleet.
    fleet: Option<crate::decide::Fleet>,
}

impl CyclicPolicy {
    pub fn new(me: UavId, _settings: CyclicSettings) -> Self {
        Self {
            me,
            tour: None,
            prev: None,
            plan: None,
            fleet: None,
        }
    }

    /// This policy spacing the fleet in time ([`plan::plan_fleet`]).
    pub fn with_fleet(mut self, fleet: Option<crate::decide::Fleet>) -> Self {
        self.fleet = fleet;
        self
    }

    /// The current plan, once made.
    pub fn plan(&self) -> Option<&Plan> {
        self.plan.as_ref()
    }

    /// Sorted members: this UAV and every peer the agent believes alive.
    fn members(&self, ctx: &Context) -> Vec<UavId> {
        let mut m: Vec<UavId> = ctx.peers.iter().map(|&(u, _)| u).collect();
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
                    // Its own pose as its peers heard it, so that every
                    // agent plans from the same poses (equal to `prev`
                    // without delay).
                    let own = ctx.pose_as_heard.unwrap_or(prev);
                    let heard = ctx.peers.iter().find(|(id, _)| *id == u);
                    let then = heard.map_or(own, |&(_, p)| p);
                    predict(tour, self.plan.as_ref(), u, then, ctx.now)
                })
                .collect();
            let speeds: Vec<f64> = members
                .iter()
                .map(|&u| crate::decide::speed_of(self.fleet.as_ref(), u, ctx.speed))
                .collect();
            self.plan = Some(plan::plan_fleet(tour, &members, &poses, ctx.now, &speeds));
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
