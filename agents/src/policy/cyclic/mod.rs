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
//! **Agreement.** The plan's inputs are a view of
//! [`crate::policy::agree`], as SD's: the members, their poses and the
//! tick the slots start at, handed around in the peer updates so that
//! every connected agent flies one spacing, under loss too. The first
//! view is every member believed alive at its start pose, the slots
//! starting at `1 + delay` (each UAV holds its position until it has the
//! view, relayed start poses included).
//!
//! **Re-spacing.** When the set of members believed alive changes (with
//! the gossip detector, on the connected swarm's evidence, at one tick in
//! every connected agent), the agent proposes a view whose slots start
//! now, from every member's pose at the view's basis tick moved on to now
//! for a UAV that was on its slot then ([`predict`]: every agent knows
//! the old plan); a member set spaced before gets its old view back (a
//! false suspicion taken back returns every UAV to the slot it had). A
//! crash at tick `T` is declared by every survivor at
//! `T + delay + suspect_after` with perfect links, so all re-space at
//! that tick alike.
//!
//! **Motion.** The tour turns through right angles and reverses at cell
//! centres: only a vehicle that turns on the spot (the kinematic model)
//! flies it; scenarios reject `cyclic` with a turn-radius model
//! ([`crate::policy::def::PolicyDef::check_motion`]).

pub mod plan;

use crate::decide::{Context, Heard, Policy};
use crate::policy::agree::{self, Agreement};
use plan::Plan;
use surveil_world::messages::{PeerUpdate, UavId, View, ViewId};
use surveil_world::tour::Tour;
use surveil_world::{Point, Pose, Tick};

/// The settings of the cyclic policy, as its scenario entry gives them
/// (whom it spaces for is the agent's failure detection, set by
/// `[comms]`).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CyclicSpec {
    /// Adopt a peer's view that beats the own (the agreement rule of
    /// [`crate::policy::agree`]). Off, each agent spaces from what it
    /// heard itself; only to show what the rule does.
    #[serde(skip_serializing_if = "is_true")]
    pub agree: bool,
}

fn is_true(b: &bool) -> bool {
    *b
}

impl Default for CyclicSpec {
    fn default() -> Self {
        Self { agree: true }
    }
}

impl crate::policy::def::PolicyDef for CyclicSpec {
    const NAME: &'static str = "cyclic";

    /// The tour turns through right angles and reverses at cell centres,
    /// which only a vehicle that turns on the spot (`turn_radius` `None`)
    /// can fly.
    fn check_motion(&self, turn_radius: Option<f64>) -> surveil_world::check::Checked {
        match turn_radius {
            Some(r) => Err(surveil_world::check::FieldError::new(
                "model",
                format!("a turn radius of {}", surveil_world::check::num(r)),
                "policy \"cyclic\" needs model = \"kinematic\": its tour turns through right angles and reverses at cell centres (lanes flyable with a turn radius are not built yet)",
            )),
            None => Ok(()),
        }
    }

    fn build(&self, args: crate::decide::BuildArgs) -> Box<dyn Policy> {
        Box::new(CyclicPolicy::new(args.uav, self.clone()).with_fleet(args.fleet))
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
    /// [`Plan::hash`] of `plan` (0 without one), asked for at every tick.
    plan_hash: u64,
    /// The view the plan was made from (inside an agent).
    planned: ViewId,
    /// Plans made lately, by view content ([`content_key`]): a member set
    /// spaced before comes back under a new epoch with its old view, and
    /// its plan is the same.
    cache: Vec<(u64, Plan)>,
    agreement: Agreement,
    /// Every UAV's speed, in a heterogeneous fleet.
    fleet: Option<crate::decide::Fleet>,
}

impl CyclicPolicy {
    pub fn new(me: UavId, settings: CyclicSpec) -> Self {
        Self {
            me,
            tour: None,
            prev: None,
            plan: None,
            plan_hash: 0,
            planned: ViewId::NONE,
            cache: vec![],
            agreement: Agreement::new(settings.agree, true),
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

impl CyclicPolicy {
    fn speeds(&self, members: &[UavId], speed: f64) -> Vec<f64> {
        members
            .iter()
            .map(|&u| crate::decide::speed_of(self.fleet.as_ref(), u, speed))
            .collect()
    }

    /// Outside an agent: plans from the peers' poses as given whenever the
    /// members change.
    fn plan_from_peers(&mut self, ctx: &Context, prev: Pose) {
        let members = self.members(ctx);
        if self.plan.as_ref().is_some_and(|p| p.members() == members) {
            return;
        }
        let tour = self.tour.as_ref().expect("built");
        let poses: Vec<Pose> = members
            .iter()
            .map(|&u| {
                // Its own pose as its peers heard it, so that every agent
                // plans from the same poses (equal to `prev` without delay).
                let own = ctx.pose_as_heard.unwrap_or(prev);
                let heard = ctx.peers.iter().find(|(id, _)| *id == u);
                let then = heard.map_or(own, |&(_, p)| p);
                predict(tour, self.plan.as_ref(), u, then, ctx.now - 1, ctx.now)
            })
            .collect();
        let speeds = self.speeds(&members, ctx.speed);
        self.plan = Some(spaced(tour, &members, &poses, ctx.now, &speeds));
        self.plan_hash = self.plan.as_ref().map_or(0, Plan::hash);
    }

    /// Inside an agent: the first view, a re-spacing view on a change of
    /// belief, or one adopted, and the plan of the current view.
    fn plan_from_views(&mut self, ctx: &Context, h: &Heard) {
        self.agreement.adopt_offered();
        let tour = self.tour.as_ref().expect("built");
        match self.agreement.current() {
            None => {
                if let Some((members, poses)) = agree::first_view(h, ctx.now) {
                    self.agreement.genesis(members, poses, h.first);
                }
            }
            Some(v) if ctx.membership_changed || !v.members.contains(&self.me) => {
                let members = agree::members(h);
                let handed = agree::substitution(&v.members, &members, h.pairs).filter(|_| h.hand_over);
                if let Some(handed) = handed {
                    self.agreement.hand_over(handed);
                } else if !agree::same_members(&v.members, &members) {
                    let at = agree::basis(h);
                    let poses = members
                        .iter()
                        .map(|&u| {
                            let then = h.poses.at(u, at).expect("members have a pose");
                            predict(tour, self.plan.as_ref(), u, then, at, ctx.now)
                        })
                        .collect();
                    self.agreement.propose(members, poses, ctx.now);
                }
            }
            Some(_) => {}
        }
        let id = self.agreement.current_id();
        if id == self.planned {
            return;
        }
        let Some(v) = self.agreement.current() else {
            return;
        };
        let key = content_key(v);
        let plan = match self.cache.iter().find(|(k, _)| *k == key) {
            Some((_, p)) => p.clone(),
            None => {
                let speeds = self.speeds(&v.members, ctx.speed);
                let p = spaced(tour, &v.members, &v.poses, v.at, &speeds);
                if self.cache.len() >= crate::policy::agree::HISTORY {
                    self.cache.remove(0);
                }
                self.cache.push((key, p.clone()));
                p
            }
        };
        self.plan_hash = plan.hash();
        self.plan = Some(plan);
        self.planned = id;
    }
}

/// Cyclic plans by their whole input, shared by the agents of a process
/// ([`crate::memo`]): 256, several trials' worth of views.
static PLANS: crate::memo::Memo<Plan> = crate::memo::Memo::new(256);

/// [`plan::plan_fleet`] through [`PLANS`].
fn spaced(tour: &Tour, members: &[UavId], poses: &[Pose], from: Tick, speeds: &[f64]) -> Plan {
    PLANS.get_or(&(tour, members, poses, from, speeds), || {
        plan::plan_fleet(tour, members, poses, from, speeds)
    })
}

/// What a cyclic plan is made from, hashed: the view's members, poses and
/// tick (not its epoch).
fn content_key(v: &View) -> u64 {
    let mut key = Vec::with_capacity(1 + 4 * v.members.len());
    key.push(v.at as u64);
    for (&u, p) in v.members.iter().zip(&v.poses) {
        key.extend([
            u as u64,
            p.pos.x.to_bits(),
            p.pos.y.to_bits(),
            p.heading.to_bits(),
        ]);
    }
    surveil_world::rng::hash_key(0x00C1_C11C, &key)
}

impl Policy for CyclicPolicy {
    fn decide(&mut self, ctx: &Context) -> Point {
        let Some(prev) = self.prev.replace(ctx.pose) else {
            return ctx.pose.pos; // tick 0: hold, nobody knows the others yet
        };
        self.tour
            .get_or_insert_with(|| Tour::boustrophedon(ctx.grid));
        match ctx.heard {
            Some(h) => self.plan_from_views(ctx, h),
            None => self.plan_from_peers(ctx, prev),
        }
        let tour = self.tour.as_ref().expect("built");
        let Some(p) = self.plan.as_ref() else {
            return ctx.pose.pos; // still waiting for a start pose
        };
        let Some(s) = p.arc(self.me, ctx.now) else {
            return ctx.pose.pos;
        };
        plan::intercept(tour, ctx.pose.pos, s, p.rate, ctx.speed, 1).1
    }

    fn plan_hash(&self) -> u64 {
        self.plan_hash
    }

    /// The leaver's slot: the ticks until a UAV at `from` meets it, and
    /// where this UAV meets it from where it is (on the slot: its next
    /// position).
    fn relief(
        &self,
        ctx: &Context,
        leaver: UavId,
        from: Point,
        speed: f64,
    ) -> Option<(Tick, Point)> {
        let (tour, p) = (self.tour.as_ref()?, self.plan.as_ref()?);
        let s = p.arc(leaver, ctx.now)?;
        let k = plan::intercept(tour, from, s, p.rate, speed, 1).0;
        let to = plan::intercept(tour, ctx.pose.pos, s, p.rate, ctx.speed, 1).1;
        Some((k, to))
    }

    fn hear(&mut self, update: &PeerUpdate) {
        self.agreement.hear(update);
    }

    fn gossip(&mut self) -> (ViewId, Option<View>) {
        self.agreement.gossip()
    }

    fn replicated(&self) -> bool {
        true
    }
}

/// Where `uav`, at `then` at tick `at`, is at tick `now`, as every agent
/// can tell alike: on its slot of the old plan at `at`, it is on that
/// slot at `now` (it followed the tour); otherwise it is taken to be
/// where it was (a start pose, held during tick 0).
fn predict(tour: &Tour, old: Option<&Plan>, uav: UavId, then: Pose, at: Tick, now: Tick) -> Pose {
    let slot = |t| old.and_then(|p| p.arc(uav, t)).map(|s| tour.point(s));
    match (slot(at), slot(now)) {
        (Some(a), Some(b)) if a.dist(then.pos) <= 1e-9 * tour.grid.cell => Pose {
            pos: b,
            heading: then.heading,
        },
        _ => then,
    }
}

#[cfg(test)]
mod tests;
