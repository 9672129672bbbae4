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
//! new rectangle.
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
pub mod restart;

use crate::assign::bottleneck;
use crate::decide::{Context, Policy};
use crate::optimize::pcga::{self, GaConfig};
use crate::partition::{self, Rect};
use crate::policy::agree::{self, Agreement};
use estimate::{Estimator, choose_in_map, choose_in_rect};
use surveil_world::messages::{PeerUpdate, UavId, View, ViewId};
use surveil_world::rng::{self, Purpose};
use surveil_world::{Point, Pose, Tick};

/// Plans kept, by view content: 8 (a crash, a false suspicion and its
/// rejoin, and a partition's two sides need four).
pub const PLAN_CACHE: usize = 8;

/// A partition and who watches what.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// The rectangles, in partition decoding order.
    pub rects: Vec<Rect>,
    /// `owner[p]` is the UAV assigned to `rects[p]`.
    pub owner: Vec<UavId>,
    /// The bottleneck value of the final assignment, estimated ticks.
    pub bottleneck: Tick,
    /// GA objective evaluations spent.
    pub evaluations: usize,
}

impl Plan {
    /// The rectangle of `uav`, if it has one.
    pub fn rect_of(&self, uav: UavId) -> Option<Rect> {
        self.owner
            .iter()
            .position(|&u| u == uav)
            .map(|p| self.rects[p])
    }

    /// Hash of the rectangles and the assignment, for plan agreement.
    pub fn hash(&self) -> u64 {
        let mut key = Vec::with_capacity(self.rects.len() * 5);
        for (r, &u) in self.rects.iter().zip(&self.owner) {
            key.extend([r.x0, r.y0, r.w, r.h, u].map(u64::from));
        }
        rng::hash_key(0x5D_71A4, &key)
    }
}

/// Computes the plan for the UAVs `uavs` (sorted by id, poses agreed by
/// all) with the GA driven by `rng`. A pure function of its inputs: every
/// agent that calls it with the same inputs gets the same plan.
pub fn plan(
    est: &Estimator,
    ga: &GaConfig,
    uavs: &[(UavId, Pose)],
    rng: &mut rng::ChaCha8Rng,
) -> Plan {
    plan_fleet(&vec![est.clone(); uavs.len()], ga, uavs, rng)
}

/// [`plan`] with one estimator per UAV (`ests[i]` for `uavs[i]`, each
/// with that UAV's speed): a heterogeneous fleet's plan.
pub fn plan_fleet(
    ests: &[Estimator],
    ga: &GaConfig,
    uavs: &[(UavId, Pose)],
    rng: &mut rng::ChaCha8Rng,
) -> Plan {
    assert_eq!(ests.len(), uavs.len(), "one estimator per UAV");
    let m = uavs.len();
    if m == 0 {
        return Plan {
            rects: vec![],
            owner: vec![],
            bottleneck: 0,
            evaluations: 0,
        };
    }
    let grid = ests[0].grid;
    let (genes, evaluations) = if m == 1 {
        (vec![], 0)
    } else {
        let bounds = vec![(0.0, 2.0); partition::gene_count(m)];
        let seeds = [partition::balanced_genes(&grid, m)];
        let r = pcga::minimize(&bounds, &seeds, ga, rng, |g| {
            let rects = partition::decode(&grid, g, m);
            let owner = crate::assign::greedy::nearest_first(&grid, &rects, uavs);
            let costs: Vec<Tick> = rects
                .iter()
                .zip(&owner)
                .map(|(r, &i)| ests[i].estimate(r, uavs[i].1))
                .collect();
            let worst = costs.iter().copied().max().unwrap_or(0) as f64;
            let mean = costs.iter().sum::<Tick>() as f64 / m as f64;
            worst + 1e-3 * mean
        });
        (r.best, r.evaluations)
    };
    let rects = partition::decode(&grid, &genes, m);
    // cost[i][p]: UAV i watching rectangle p.
    let cost: Vec<Tick> = uavs
        .iter()
        .zip(ests)
        .flat_map(|(&(_, pose), est)| rects.iter().map(move |r| est.estimate(r, pose)))
        .collect();
    let b = bottleneck::threshold(m, &cost);
    let mut owner = vec![0; m];
    for (i, &p) in b.assignment.iter().enumerate() {
        owner[p] = uavs[i].0;
    }
    Plan {
        rects,
        owner,
        bottleneck: b.value,
        evaluations,
    }
}

/// The GA's assignment heuristic in its sorted form, the reference for
/// [`crate::assign::greedy::nearest_first`] (same answer without sorting
/// all `m²` pairs): pairs (UAV, rectangle) taken in order of
/// the distance from the UAV to the rectangle's nearest cell centre (then
/// UAV index, then rectangle index), each UAV and rectangle used once.
/// Returns, per rectangle, the index into `uavs`. Empty rectangles go last.
pub fn greedy(grid: &surveil_world::Grid, rects: &[Rect], uavs: &[(UavId, Pose)]) -> Vec<usize> {
    let m = rects.len();
    let mut pairs: Vec<(f64, usize, usize)> = Vec::with_capacity(m * m);
    for (i, &(_, pose)) in uavs.iter().enumerate() {
        for (p, r) in rects.iter().enumerate() {
            let d = r
                .nearest_centre(grid, pose.pos)
                .map_or(f64::INFINITY, |c| pose.pos.dist2(c));
            pairs.push((d, i, p));
        }
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    let mut owner = vec![usize::MAX; m];
    let mut used = vec![false; uavs.len()];
    for (_, i, p) in pairs {
        if owner[p] == usize::MAX && !used[i] {
            owner[p] = i;
            used[i] = true;
        }
    }
    owner
}

/// The settings of the SD policy, as its scenario entry gives them.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SdSettings {
    /// Weight of the in-partition target policy; `None` means
    /// [`crate::decide::default_w0`].
    pub w0: Option<f64>,
    pub objective: estimate::SdObjective,
    /// Tours the simulated estimate measures. 2: the first tour after
    /// settling already shows a shape's steady pattern, the second catches
    /// the patterns that alternate.
    pub sim_cycles: u32,
    pub ga: GaConfig,
    /// Re-plan when the believed membership changes (off: the first plan
    /// is flown to the end, whoever fails).
    pub replan: bool,
    /// Adopt a peer's view that beats the own ([`agree`]): the agreement
    /// rule. Off only to show what the rule does.
    pub agree: bool,
    /// Propose a member set planned before with its old view, so that
    /// its plan is reused ([`agree`]). Off only to show what it saves.
    pub reuse: bool,
    /// Once this UAV has flown a new rectangle for a sixteenth of its tour,
    /// rate its cells by the ticks since it took it over at most: the
    /// reactive in-rectangle policy settles into much better cycles from
    /// uniform ages ([`restart`]). Off: always the true ages.
    pub restart_ages: bool,
    /// How a UAV covers its rectangle: the paper's target policy or, beyond
    /// the paper, the rectangle's closed tour ([`inside`]).
    #[serde(skip_serializing_if = "inside::Inside::is_target")]
    pub inside: inside::Inside,
    /// How the in-rectangle choice finds its cell; decisions do not
    /// depend on it.
    #[serde(skip_serializing_if = "crate::search::SearchMode::is_pruned")]
    pub search: crate::search::SearchMode,
}

impl Default for SdSettings {
    fn default() -> Self {
        Self {
            w0: None,
            objective: estimate::SdObjective::default(),
            sim_cycles: 2,
            ga: GaConfig::default(),
            replan: true,
            agree: true,
            reuse: true,
            restart_ages: true,
            inside: Default::default(),
            search: Default::default(),
        }
    }
}

impl SdSettings {
    /// Checks every setting; field paths are relative to the policy table.
    pub fn check(&self) -> surveil_world::check::Checked {
        use surveil_world::check::{finite, int_in};
        if let Some(w0) = self.w0 {
            finite("w0", w0, crate::spec::MAX_WEIGHT)?;
        }
        int_in("sim_cycles", self.sim_cycles, 1, 100)?;
        self.ga.check().map_err(|e| e.within("ga"))
    }

    /// The estimator for a scenario's geometry.
    pub fn estimator(&self, grid: surveil_world::Grid, speed: f64, r_sensor: f64) -> Estimator {
        Estimator {
            grid,
            speed,
            r_sensor,
            sensing: Default::default(),
            w0: self.w0.unwrap_or_else(|| crate::decide::default_w0(speed)),
            objective: self.objective,
            sim_cycles: self.sim_cycles,
        }
    }
}

/// The SD policy of one UAV.
pub struct SdPolicy {
    me: UavId,
    seed: u64,
    trial: u64,
    settings: SdSettings,
    agreement: Agreement,
    /// The view the current plan was made from, and the plan.
    plan: Option<(ViewId, Plan)>,
    /// Plans made, by the hash of their view's members and poses, oldest
    /// first.
    cache: Vec<(u64, Plan)>,
    /// GA runs made (cache misses), for the tests.
    ga_runs: u32,
    restart: restart::Restart,
    scratch: crate::search::Scratch,
    fleet: Option<crate::decide::Fleet>,
    weights: Option<crate::decide::Weights>,
    /// With `inside = "tour"`: the tour of the rectangle flown now.
    tour: Option<inside::TourFollower>,
}

impl SdPolicy {
    /// The policy of UAV `me` in trial `trial` of a scenario seeded `seed`.
    pub fn new(me: UavId, seed: u64, trial: u64, settings: SdSettings) -> Self {
        Self {
            me,
            seed,
            trial,
            agreement: Agreement::new(settings.agree, settings.reuse),
            settings,
            plan: None,
            cache: vec![],
            ga_runs: 0,
            restart: Default::default(),
            scratch: Default::default(),
            fleet: None,
            weights: None,
            tour: None,
        }
    }

    /// This policy planning with every member's own speed.
    pub fn with_fleet(mut self, fleet: Option<crate::decide::Fleet>) -> Self {
        self.fleet = fleet;
        self
    }

    /// This policy weighting each cell's age by `weights` (by cell id).
    pub fn with_weights(mut self, weights: Option<crate::decide::Weights>) -> Self {
        self.weights = weights;
        self
    }

    /// The estimator of UAV `uav` (own speed `speed` without a fleet).
    fn estimator_of(&self, ctx: &Context, uav: UavId) -> Estimator {
        let Some(f) = &self.fleet else {
            return self
                .settings
                .estimator(*ctx.grid, ctx.speed, ctx.r_sensor)
                .with_sensing(ctx.sensing);
        };
        let mut s = self.settings.clone();
        s.w0 = s.w0.map(|w| w * f.own_scale(uav));
        s.estimator(*ctx.grid, f.speed(uav, ctx.speed), ctx.r_sensor)
            .with_sensing(ctx.sensing)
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
        let due = current.is_none() || (self.settings.replan && ctx.membership_changed);
        if !due {
            return;
        }
        let mut uavs: Vec<(UavId, Pose)> = ctx.peers.to_vec();
        uavs.push((self.me, me_pose));
        uavs.sort_by_key(|&(u, _)| u);
        let members: Vec<UavId> = uavs.iter().map(|&(u, _)| u).collect();
        if current.is_none_or(|v| v.members != members) {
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
        if !(self.settings.replan && (ctx.membership_changed || left_out)) {
            return;
        }
        let members = agree::members(h);
        if current.members == members {
            return;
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
        if let Some((_, p)) = self.cache.iter().find(|(k, _)| *k == key) {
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
        let mut rng = rng::stream(self.seed, self.trial, 0, Purpose::Plan);
        let p = plan_fleet(&ests, &self.settings.ga, &uavs, &mut rng);
        self.ga_runs += 1;
        if self.cache.len() >= PLAN_CACHE {
            self.cache.remove(0);
        }
        self.cache.push((key, p.clone()));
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
        if self.settings.inside == inside::Inside::Tour {
            if self.tour.as_ref().is_none_or(|t| t.rect() != rect) {
                self.tour = Some(inside::TourFollower::new(ctx.grid, rect));
            }
            let t = self.tour.as_mut().expect("set above");
            return t.waypoint(ctx.grid, ctx.pose.pos);
        }
        let est = self.estimator_of(ctx, self.me);
        if self.settings.restart_ages {
            self.restart.fly(own, est.tour_ticks(&rect), ctx.now);
        }
        // The pruned search reads the map's own ages; once the ages are
        // restarted (capped at the ticks since the rectangle was taken
        // over) the plain scan rates them.
        let cell = if self.restart.caps() || self.weights.is_some() {
            let restart = &self.restart;
            let caps = restart.caps();
            let w = self.weights.as_deref();
            let age = |c: surveil_world::CellId| {
                let a = ctx.map.age(c, ctx.now);
                let a = if caps { restart.age(a, ctx.now) } else { a };
                w.map_or(1.0, |w| w[c as usize]) * a as f64
            };
            choose_in_rect(ctx.grid, &rect, &ctx.pose, est.w0, age)
        } else {
            choose_in_map(ctx, &rect, est.w0, self.settings.search, &mut self.scratch)
        };
        ctx.grid.centre(cell)
    }

    fn plan_hash(&self) -> u64 {
        self.plan().map_or(0, Plan::hash)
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
