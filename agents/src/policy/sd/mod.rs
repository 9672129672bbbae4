//! Space decomposition, SD (paper §3): the area is cut into one rectangle
//! per UAV by the recursive partitioning of [`crate::partition`], whose
//! `m − 1` cut genes are optimised by the GA of [`crate::optimize::pcga`];
//! inside the GA loop partitions go to UAVs by a greedy nearest-first
//! heuristic, and the final partition is assigned by the bottleneck
//! (minimax) assignment of [`crate::assign::bottleneck`]. Each UAV then flies
//! the target-based policy restricted to the cells of its rectangle (which
//! also takes it there).
//!
//! **Replicated, leaderless.** Every agent computes the plan itself from
//! identical inputs: a [`View`] (the sorted members and the pose each is
//! planned from) and one random stream shared by all
//! (`rng::stream(seed, trial, 0, Purpose::Plan)`). No agent knows the
//! others' start poses at tick 0, so each UAV holds its position until it
//! has heard every member's start pose (relayed if its own link lost it)
//! and plans from those. When the agent's belief of who is alive changes
//! it proposes a new view over the members it believes alive, from poses
//! every connected agent holds; views travel in the peer updates, and the
//! rule of [`crate::policy::agree`] brings every connected agent to one
//! view, hence one plan, after loss or a partition.
//! [`SdPolicy::plan_hash`] hashes the rectangles and the assignment, so
//! the runtime can check that all agents agree. After a re-plan,
//! [`restart`] says when a UAV forgets the ages the old plan left in its
//! new rectangle, and [`sweep`] flies its first pass there by those ages.
//!
//! **Cheap re-plans.** A plan is kept per view content (members and
//! poses, [`PLAN_CACHE`] of them), and a member set planned before is
//! proposed again with its old view's poses, so a false suspicion taken
//! back, or a partition healed, costs no GA: only a member set never seen
//! runs one. Both are pure functions of what was heard, so every agent
//! makes the same plans.
//!
//! **Objective.** The GA minimises the worst estimated age over the
//! partitions, `max_p est(p)`, plus `1e-3 ×` their mean to break the wide
//! plateaus of a max of integers toward partitions that are good
//! everywhere. See [`estimate`] for the two estimators.
//!
//! **Fleets.** Each member's estimates use its own speed (tour and flight
//! ticks are lengths over `V_k`), so the GA, minimising the worst
//! estimate, gives a faster UAV a larger rectangle, and the bottleneck
//! assignment puts it there ([`plan_fleet`]). Every agent knows every
//! speed, so the plan stays replicated. A written `w0` is in ticks per
//! unit distance at the scenario's `[uav] speed` and is scaled to each
//! member's speed ([`crate::decide::Fleet`]).
//!
//! **Priorities.** Inside its rectangle a UAV ranks cells by weighted age
//! `w_j·T_j` (plain scan, exact; the pruned search bounds plain ages).
//! The partition estimate does not use the weights (not built yet: a
//! rectangle holding heavy cells would need a shorter tour).

pub mod estimate;
pub mod inside;
pub mod plan;
mod relief;
pub mod restart;
pub mod spec;
pub mod sweep;

pub use plan::{Plan, greedy, plan, plan_fleet};
pub use spec::SdSpec;

use crate::decide::{Context, Policy};

use crate::partition::Rect;
use crate::policy::agree::{self, Agreement};
use estimate::{Estimator, choose_in_map, choose_in_rect};
use surveil_world::messages::{PeerUpdate, UavId, View, ViewId};
use surveil_world::rng::{self, Purpose};
use surveil_world::{Point, Pose};

/// Plans kept, by view content: 8 (a crash, a false suspicion and its
/// rejoin, and a partition's two sides need four).
pub const PLAN_CACHE: usize = 8;

/// SD plans by their whole input, shared by the agents of a process
/// ([`crate::memo`]): 256, several trials' worth of views.
static PLANS: crate::memo::Memo<Plan> = crate::memo::Memo::new(256);

/// The SD policy of one UAV.
pub struct SdPolicy {
    me: UavId,
    seed: u64,
    trial: u64,
    spec: SdSpec,
    agreement: Agreement,
    /// The view the current plan was made from, and the plan.
    plan: Option<(ViewId, Plan)>,
    /// [`Plan::hash`] of the current plan (0 before the first), asked for
    /// at every tick.
    plan_hash: u64,
    /// Plans made, by the hash of their view's members and poses, oldest
    /// first.
    cache: Vec<(u64, Plan)>,
    /// GA runs made (cache misses), for the tests.
    ga_runs: u32,
    restart: restart::Restart,
    scratch: crate::search::Scratch,
    fleet: Option<crate::decide::Fleet>,
    priorities: Option<crate::decide::CellWeights>,
    /// With `inside = "tour"`: the tour of the rectangle flown now.
    tour: Option<inside::TourFollower>,
    /// The current plan is the previous one's partition with other
    /// owners (a hand-over): a rectangle taken over keeps its true ages.
    handed: bool,
    /// When a rectangle is newly taken, for [`sweep`].
    taken: sweep::Taken,
    /// The first pass over the rectangle taken last, while flown.
    sweep: Option<(Rect, sweep::Sweep)>,
}

impl SdPolicy {
    /// The policy of UAV `me` in trial `trial` of a scenario seeded `seed`.
    pub fn new(me: UavId, seed: u64, trial: u64, spec: SdSpec) -> Self {
        Self {
            me,
            seed,
            trial,
            agreement: Agreement::new(spec.agree, spec.reuse),
            spec,
            plan: None,
            plan_hash: 0,
            cache: vec![],
            ga_runs: 0,
            restart: Default::default(),
            scratch: Default::default(),
            fleet: None,
            priorities: None,
            tour: None,
            handed: false,
            taken: Default::default(),
            sweep: None,
        }
    }

    /// This policy planning with every member's own speed.
    pub fn with_fleet(mut self, fleet: Option<crate::decide::Fleet>) -> Self {
        self.fleet = fleet;
        self
    }

    /// This policy weighting each cell's age by `priorities` (by cell id).
    pub fn with_priorities(mut self, priorities: Option<crate::decide::CellWeights>) -> Self {
        self.priorities = priorities;
        self
    }

    /// The estimator of UAV `uav` (own speed `speed` without a fleet).
    fn estimator_of(&self, ctx: &Context, uav: UavId) -> Estimator {
        let est = match &self.fleet {
            None => self.spec.estimator(*ctx.grid, ctx.speed, ctx.r_sensor),
            Some(f) => self.spec.member_estimator(
                *ctx.grid,
                Some(f),
                uav,
                f.speed(uav, ctx.speed),
                ctx.r_sensor,
            ),
        };
        est.with_sensing(ctx.sensing)
    }

    /// The current plan, once made.
    pub fn plan(&self) -> Option<&Plan> {
        self.plan.as_ref().map(|(_, p)| p)
    }

    /// The view the current plan was made from.
    pub fn view(&self) -> Option<&View> {
        self.agreement.current()
    }

    /// GA runs made so far (plans not found in the cache).
    pub fn ga_runs(&self) -> u32 {
        self.ga_runs
    }

    /// Proposes a view if the belief changed (or there is none yet) and
    /// its members differ from the view's.
    fn maybe_propose(&mut self, ctx: &Context, me_pose: Pose) {
        if let Some(h) = ctx.heard {
            return self.propose_from(ctx, h);
        }
        let current = self.agreement.current();
        let due = current.is_none() || (self.spec.replan && ctx.membership_changed);
        if !due {
            return;
        }
        let mut uavs: Vec<(UavId, Pose)> = ctx.peers.to_vec();
        uavs.push((self.me, me_pose));
        uavs.sort_by_key(|&(u, _)| u);
        let members: Vec<UavId> = uavs.iter().map(|&(u, _)| u).collect();
        if current.is_none_or(|v| !agree::same_members(&v.members, &members)) {
            let poses = uavs.iter().map(|&(_, p)| p).collect();
            self.agreement.propose(members, poses, ctx.now);
        }
    }

    /// [`SdPolicy::maybe_propose`] inside an agent: the first view from
    /// the start poses, a change from the poses at the basis tick
    /// ([`agree`]).
    fn propose_from(&mut self, ctx: &Context, h: &crate::decide::Heard) {
        let Some(current) = self.agreement.current() else {
            if let Some((members, poses)) = agree::first_view(h, ctx.now) {
                self.agreement.genesis(members, poses, 0);
            }
            return;
        };
        let left_out = !current.members.contains(&self.me);
        if !(self.spec.replan && (ctx.membership_changed || left_out)) {
            return;
        }
        let members = agree::members(h);
        if agree::same_members(&current.members, &members) {
            return;
        }
        if h.hand_over
            && let Some(handed) = agree::substitution(&current.members, &members, h.pairs)
        {
            return self.agreement.hand_over(handed);
        }
        let at = agree::basis(h);
        let poses = members
            .iter()
            .map(|&u| h.poses.at(u, at).expect("members have a pose"))
            .collect();
        self.agreement.propose(members, poses, at);
    }

    /// Makes the plan of the current view, unless already made.
    fn plan_view(&mut self, ctx: &Context) {
        let id = self.agreement.current_id();
        if self.plan.as_ref().is_some_and(|(v, _)| *v == id) {
            return;
        }
        let Some(v) = self.agreement.current() else {
            return;
        };
        let key = content_hash(v);
        let old_rects = self.plan.as_ref().map(|(_, p)| p.rects.clone());
        if let Some((_, p)) = self.cache.iter().find(|(k, _)| *k == key) {
            self.handed = old_rects.as_ref() == Some(&p.rects);
            self.plan_hash = p.hash();
            self.plan = Some((id, p.clone()));
            return;
        }
        let uavs: Vec<(UavId, Pose)> = v
            .members
            .iter()
            .copied()
            .zip(v.poses.iter().copied())
            .collect();
        let ests: Vec<Estimator> = uavs
            .iter()
            .map(|&(u, _)| self.estimator_of(ctx, u))
            .collect();
        let (seed, trial, ga) = (self.seed, self.trial, &self.spec.ga);
        let p = PLANS.get_or(&(seed, trial, &ests, ga, &uavs), || {
            let mut rng = rng::stream(seed, trial, 0, Purpose::Plan);
            plan_fleet(&ests, ga, &uavs, &mut rng)
        });
        self.ga_runs += 1;
        if self.cache.len() >= PLAN_CACHE {
            self.cache.remove(0);
        }
        self.cache.push((key, p.clone()));
        self.handed = old_rects.as_ref() == Some(&p.rects);
        self.plan_hash = p.hash();
        self.plan = Some((id, p));
    }
}

/// A hash of what an SD plan is made from: the view's members and poses
/// (its epoch and tick do not change the plan).
fn content_hash(v: &View) -> u64 {
    let mut key = Vec::with_capacity(4 * v.members.len());
    for (&u, p) in v.members.iter().zip(&v.poses) {
        key.extend([
            u as u64,
            p.pos.x.to_bits(),
            p.pos.y.to_bits(),
            p.heading.to_bits(),
        ]);
    }
    rng::hash_key(0x05DC_4C4E, &key)
}

impl Policy for SdPolicy {
    fn decide(&mut self, ctx: &Context) -> Point {
        // Until its own update can have been heard, nobody (itself
        // included) can plan from poses everyone holds: hold position.
        let Some(me_pose) = ctx.pose_as_heard else {
            return ctx.pose.pos;
        };
        self.agreement.adopt_offered();
        self.maybe_propose(ctx, me_pose);
        if self.agreement.current().is_none() {
            return ctx.pose.pos; // still waiting for a start pose
        }
        self.plan_view(ctx);
        let own = self
            .plan()
            .and_then(|p| p.rect_of(self.me))
            .filter(|r| !r.is_empty());
        // A UAV without cells of its own patrols the whole area.
        let rect = own.unwrap_or_else(|| Rect::of_grid(ctx.grid));
        let est = self.estimator_of(ctx, self.me);
        let first = self.spec.first_sweep
            && self
                .taken
                .fly(rect, est.tour_ticks(&rect), ctx.now, self.handed);
        let first = first.then(|| {
            let tour = inside::TourFollower::new(ctx.grid, rect);
            let step = ctx.grid.cell / est.speed;
            let age = |c| ctx.map.age(c, ctx.now) as f64;
            let (pos, per_unit) = (ctx.pose.pos, 1.0 / est.speed);
            sweep::order(ctx.grid, tour.cells(), pos, step, per_unit, age)
        });
        if self.spec.inside == inside::Inside::Tour {
            if let Some(order) = first {
                self.tour = Some(inside::TourFollower::with_order(rect, order));
            }
            if self.tour.as_ref().is_none_or(|t| t.rect() != rect) {
                // A rectangle taken over goes on along its owner's tour.
                self.tour = Some(match self.handed {
                    true => inside::TourFollower::entering(ctx.grid, rect, ctx.pose),
                    false => inside::TourFollower::new(ctx.grid, rect),
                });
            }
            let t = self.tour.as_mut().expect("set above");
            return t.waypoint(ctx.grid, ctx.pose.pos);
        }
        if let Some(order) = first {
            self.sweep = Some((rect, sweep::Sweep::new(order)));
        }
        if self.spec.restart_ages {
            if std::mem::take(&mut self.handed) {
                // The previous owner's ages are a settled cycle: go on.
                self.restart.inherit(own, ctx.now);
            }
            self.restart.fly(own, est.tour_ticks(&rect), ctx.now);
        }
        if let Some((r, s)) = &mut self.sweep {
            if *r == rect
                && let Some(p) = s.waypoint(ctx.grid, ctx.pose.pos)
            {
                return p;
            }
            self.sweep = None;
        }
        // The pruned search reads the map's own ages; once the ages are
        // restarted (capped at the ticks since the rectangle was taken
        // over) the plain scan rates them, until every cell there has been
        // seen since and the cap changes nothing.
        let capped = self.restart.caps()
            && !(self
                .restart
                .moot_in(ctx.grid, &rect, ctx.now, |c| ctx.map.age(c, ctx.now)));
        let cell = if capped || self.priorities.is_some() {
            let restart = &self.restart;
            let caps = restart.caps();
            let w = self.priorities.as_deref();
            let age = |c: surveil_world::CellId| {
                let a = ctx.map.age(c, ctx.now);
                let a = if caps { restart.age(a, ctx.now) } else { a };
                w.map_or(1.0, |w| w[c as usize]) * a as f64
            };
            choose_in_rect(ctx.grid, &rect, &ctx.pose, est.w0, age)
        } else {
            choose_in_map(ctx, &rect, est.w0, self.spec.search, &mut self.scratch)
        };
        ctx.grid.centre(cell)
    }

    fn plan_hash(&self) -> u64 {
        self.plan_hash
    }

    /// The leaver's rectangle: the ticks until a UAV at `from` reaches its
    /// nearest cell, and where this UAV flies: toward that cell, or, once
    /// in the rectangle, the in-rectangle choice on the true ages.
    fn relief(
        &self,
        ctx: &Context,
        leaver: UavId,
        from: Point,
        speed: f64,
    ) -> Option<(surveil_world::Tick, Point)> {
        let rect = self.plan()?.rect_of(leaver).filter(|r| !r.is_empty())?;
        if self.spec.inside == inside::Inside::Tour
            && let Some(r) = self.tour_relief(ctx, leaver, rect, from, speed)
        {
            return Some(r);
        }
        let near = |p: Point| rect.nearest_centre(ctx.grid, p).map(|c| (c, p.dist(c)));
        // The leaver where every agent heard it at the latest tick, from
        // the agreed pose log (relays fill it in), itself included; else
        // where this agent last heard it. (Its own latest update may be
        // older than the latest tick under loss: then the agents' ticks,
        // and the pair's `leave_at`, would differ.)
        let logged = ctx.heard.and_then(|h| h.poses.at(leaver, h.latest));
        let at = logged.or(match leaver == self.me {
            true => ctx.pose_as_heard,
            false => ctx.peers.iter().find(|p| p.0 == leaver).map(|p| p.1),
        });
        let at = at
            .map(|p| p.pos)
            .filter(|&p| near(p).is_some_and(|n| n.1 <= ctx.grid.cell));
        let goal = at.map_or_else(|| near(from).map(|n| n.0), Some)?;
        let ticks = (from.dist(goal) / speed).ceil() as surveil_world::Tick;
        let toward = at.map_or_else(|| near(ctx.pose.pos).map(|n| n.0), Some)?;
        if ctx.pose.pos.dist(toward) > ctx.speed {
            return Some((ticks, toward));
        }
        let (c, d) = near(ctx.pose.pos)?;
        if d > ctx.speed {
            return Some((ticks, c));
        }
        let w0 = self.estimator_of(ctx, self.me).w0;
        let w = self.priorities.as_deref();
        let age = |cell: surveil_world::CellId| {
            w.map_or(1.0, |w| w[cell as usize]) * ctx.map.age(cell, ctx.now) as f64
        };
        let cell = choose_in_rect(ctx.grid, &rect, &ctx.pose, w0, age);
        Some((ticks, ctx.grid.centre(cell)))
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

#[cfg(test)]
mod tests;
