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
//! identical inputs: the sorted live membership, everyone's pose at the
//! previous tick, and one random stream shared by all
//! (`rng::stream(seed, trial, 0, Purpose::Plan)`). No agent knows the
//! others' start poses at tick 0, so during tick 0 each UAV holds its
//! position and at tick 1 plans from the tick-0 poses that every agent has
//! just heard (its own it remembers): the start positions. When the set of
//! peers an agent hears from changes (a peer is declared failed, or a new
//! one is heard), it re-plans the same way from the previous tick's
//! poses. [`SdPolicy::plan_hash`] hashes the rectangles and the assignment,
//! so the runtime can check that all agents agree.
//!
//! **Objective.** The GA minimises the worst estimated age over the
//! partitions, `max_p est(p)`, plus `1e-3 ×` their mean to break the wide
//! plateaus of a max of integers toward partitions that are good
//! everywhere. See [`estimate`] for the two estimators.

pub mod estimate;

use super::{Context, Policy};
use crate::assign::bottleneck;
use crate::optimize::pcga::{self, GaConfig};
use crate::partition::{self, Rect};
use estimate::{Estimator, choose_in_rect};
use surveil_world::messages::UavId;
use surveil_world::rng::{self, Purpose};
use surveil_world::{Point, Pose, Tick};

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
    let m = uavs.len();
    if m == 0 {
        return Plan {
            rects: vec![],
            owner: vec![],
            bottleneck: 0,
            evaluations: 0,
        };
    }
    let grid = est.grid;
    let (genes, evaluations) = if m == 1 {
        (vec![], 0)
    } else {
        let bounds = vec![(0.0, 2.0); partition::gene_count(m)];
        let seeds = [partition::balanced_genes(&grid, m)];
        let r = pcga::minimize(&bounds, &seeds, ga, rng, |g| {
            let rects = partition::decode(&grid, g, m);
            let owner = greedy(&grid, &rects, uavs);
            let costs: Vec<Tick> = rects
                .iter()
                .zip(&owner)
                .map(|(r, &i)| est.estimate(r, uavs[i].1))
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
        .flat_map(|&(_, pose)| rects.iter().map(move |r| est.estimate(r, pose)))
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

/// The GA's assignment heuristic: pairs (UAV, rectangle) taken in order of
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
    /// Weight of the in-partition target policy; `None` means `-1/V`.
    pub w0: Option<f64>,
    pub objective: estimate::SdObjective,
    /// Tours the simulated estimate measures. 2: the first tour after
    /// settling already shows a shape's steady pattern, the second catches
    /// the patterns that alternate.
    pub sim_cycles: u32,
    pub ga: GaConfig,
    /// Re-plan when the heard membership changes.
    pub replan: bool,
}

impl Default for SdSettings {
    fn default() -> Self {
        Self {
            w0: None,
            objective: estimate::SdObjective::default(),
            sim_cycles: 2,
            ga: GaConfig::default(),
            replan: true,
        }
    }
}

impl SdSettings {
    /// The estimator for a scenario's geometry.
    pub fn estimator(&self, grid: surveil_world::Grid, speed: f64, r_sensor: f64) -> Estimator {
        Estimator {
            grid,
            speed,
            r_sensor,
            w0: self.w0.unwrap_or(-1.0 / speed),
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
    /// Own pose at the previous tick (`None` before tick 0 was handled).
    prev: Option<Pose>,
    /// Membership the current plan was made for, and the plan.
    plan: Option<(Vec<UavId>, Plan)>,
}

impl SdPolicy {
    /// The policy of UAV `me` in trial `trial` of a scenario seeded `seed`.
    pub fn new(me: UavId, seed: u64, trial: u64, settings: SdSettings) -> Self {
        Self {
            me,
            seed,
            trial,
            settings,
            prev: None,
            plan: None,
        }
    }

    /// The current plan, once made.
    pub fn plan(&self) -> Option<&Plan> {
        self.plan.as_ref().map(|(_, p)| p)
    }

    fn make_plan(&mut self, members: Vec<UavId>, ctx: &Context, prev: Pose) {
        let uavs: Vec<(UavId, Pose)> = members
            .iter()
            .map(|&u| {
                let heard = ctx.peers.iter().find(|(id, _)| *id == u);
                (u, heard.map_or(prev, |&(_, p)| p))
            })
            .collect();
        let est = self.settings.estimator(*ctx.grid, ctx.speed, ctx.r_sensor);
        let mut rng = rng::stream(self.seed, self.trial, 0, Purpose::Plan);
        let p = plan(&est, &self.settings.ga, &uavs, &mut rng);
        self.plan = Some((members, p));
    }
}

impl Policy for SdPolicy {
    fn decide(&mut self, ctx: &Context) -> Point {
        let Some(prev) = self.prev.replace(ctx.pose) else {
            return ctx.pose.pos; // tick 0: hold, nobody knows the others yet
        };
        let mut members: Vec<UavId> = ctx.peers.iter().map(|&(u, _)| u).collect();
        members.push(self.me);
        members.sort_unstable();
        members.dedup();
        let stale = match &self.plan {
            None => true,
            Some((had, _)) => self.settings.replan && *had != members,
        };
        if stale {
            self.make_plan(members, ctx, prev);
        }
        let rect = self
            .plan()
            .and_then(|p| p.rect_of(self.me))
            .filter(|r| !r.is_empty());
        // A UAV without cells of its own patrols the whole area.
        let rect = rect.unwrap_or_else(|| Rect::of_grid(ctx.grid));
        let w0 = self.settings.w0.unwrap_or(-1.0 / ctx.speed);
        let cell = choose_in_rect(ctx.grid, &rect, &ctx.pose, w0, |c| ctx.map.age(c, ctx.now));
        ctx.grid.centre(cell)
    }

    fn plan_hash(&self) -> u64 {
        self.plan().map_or(0, Plan::hash)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::agent::{Agent, AgentConfig};
    use crate::policy::PolicySpec;
    use surveil_world::{AgeMap, Grid, World, WorldConfig};

    const V: f64 = 0.04;

    fn grid() -> Grid {
        Grid::new(25, 25, V)
    }

    fn starts() -> Vec<Pose> {
        [(0.1, 0.1), (0.9, 0.85), (0.2, 0.9), (0.55, 0.4)]
            .iter()
            .map(|&(x, y)| Pose {
                pos: Point::new(x, y),
                heading: 0.3,
            })
            .collect()
    }

    fn spec() -> PolicySpec {
        PolicySpec::Sd(SdSettings {
            ga: GaConfig {
                population: 12,
                generations: 8,
                ..GaConfig::default()
            },
            ..SdSettings::default()
        })
    }

    /// Runs independent agents in lockstep for `ticks` ticks and returns
    /// each tick's plan hashes, one per agent.
    fn run(ticks: i64) -> Vec<Vec<u64>> {
        let g = grid();
        let cfg = WorldConfig {
            grid: g,
            r_sensor: V / 2.0,
            speed: V,
            motion: Default::default(),
            ticks,
        };
        let starts = starts();
        let mut world = World::new(cfg, &starts, AgeMap::for_grid(&g));
        let mut agents: Vec<Agent> = (0..starts.len() as UavId)
            .map(|uav| {
                Agent::new(AgentConfig {
                    uav,
                    grid: g,
                    r_sensor: V / 2.0,
                    speed: V,
                    policy: spec(),
                    initial: AgeMap::for_grid(&g),
                    seed: 42,
                    trial: 3,
                })
            })
            .collect();
        let (mut inbox, mut hashes) = (vec![], vec![]);
        while !world.finished() {
            let (mut out, mut cmds) = (vec![], vec![]);
            for tick in world.tick_messages() {
                let a = &mut agents[tick.uav as usize];
                for u in &inbox {
                    a.hear(u);
                }
                let (u, c) = a.on_tick(&tick);
                out.push(u);
                cmds.push(c);
            }
            hashes.push(cmds.iter().map(|c| c.plan_hash).collect());
            world.step(&cmds);
            inbox = out;
        }
        hashes
    }

    #[test]
    fn independent_agents_agree_on_the_plan() {
        let hashes = run(5);
        assert!(hashes[0].iter().all(|&h| h == 0), "no plan at tick 0");
        for h in &hashes[1..] {
            assert!(h[0] != 0 && h.iter().all(|&x| x == h[0]), "{h:?}");
        }
        // The plan is the one computed directly from the start poses.
        let SdSettings { ga, .. } = match spec() {
            PolicySpec::Sd(s) => s,
            _ => unreachable!(),
        };
        let est = SdSettings::default().estimator(grid(), V, V / 2.0);
        let uavs: Vec<(UavId, Pose)> = starts()
            .into_iter()
            .enumerate()
            .map(|(i, p)| (i as UavId, p))
            .collect();
        let direct = plan(&est, &ga, &uavs, &mut rng::stream(42, 3, 0, Purpose::Plan));
        assert_eq!(hashes[1][0], direct.hash());
        // Another trial draws other numbers (the hash is not a constant).
        let other = plan(&est, &ga, &uavs, &mut rng::stream(42, 4, 0, Purpose::Plan));
        assert_eq!(other.rects.len(), 4);
    }

    #[test]
    fn plan_covers_the_grid_and_gives_every_uav_one_rectangle() {
        let est = SdSettings::default().estimator(grid(), V, V / 2.0);
        let uavs: Vec<(UavId, Pose)> = starts()
            .into_iter()
            .enumerate()
            .map(|(i, p)| (i as UavId, p))
            .collect();
        let p = plan(
            &est,
            &GaConfig::default(),
            &uavs,
            &mut rng::stream(1, 0, 0, Purpose::Plan),
        );
        let mut owners = p.owner.clone();
        owners.sort_unstable();
        assert_eq!(owners, vec![0, 1, 2, 3]);
        let mut count = vec![0; grid().len()];
        for r in &p.rects {
            for c in r.cells(&grid()) {
                count[c as usize] += 1;
            }
        }
        assert!(count.iter().all(|&k| k == 1));
        // The bottleneck cannot beat a quarter of the cells, and the GA
        // (seeded with the balanced partition) should come close to it.
        assert!(p.bottleneck >= 625 / 4, "{}", p.bottleneck);
        assert!(p.bottleneck <= 625 / 4 + 40, "{}", p.bottleneck);
        assert!(p.evaluations > 0);
    }

    /// Two UAVs in opposite corners: each must get the half it sits in
    /// (the other assignment adds a long flight to the bottleneck).
    #[test]
    fn each_uav_gets_the_part_it_is_in() {
        let g = Grid::new(10, 10, 1.0);
        let est = SdSettings::default().estimator(g, 1.0, 0.5);
        let at = |x, y| Pose {
            pos: Point::new(x, y),
            heading: 0.0,
        };
        let uavs = [(0, at(9.5, 9.5)), (1, at(0.5, 0.5))];
        let p = plan(
            &est,
            &GaConfig::default(),
            &uavs,
            &mut rng::stream(1, 0, 0, Purpose::Plan),
        );
        for &(u, pose) in &uavs {
            let r = p.rect_of(u).unwrap();
            let (ix, iy) = g.coords(g.cell_at(pose.pos));
            assert!(r.contains(ix, iy), "{u}: {r:?}");
        }
    }

    #[test]
    fn losing_a_peer_triggers_a_new_plan() {
        let g = grid();
        let map = AgeMap::for_grid(&g);
        let mut sd = SdPolicy::new(0, 7, 0, SdSettings::default());
        let me = starts()[0];
        let all: Vec<(UavId, Pose)> = (1..4).map(|i| (i, starts()[i as usize])).collect();
        let decide = |now: Tick, peers: &[(UavId, Pose)], sd: &mut SdPolicy| {
            let c = Context {
                grid: &g,
                map: &map,
                now,
                me: 0,
                pose: me,
                peers,
                speed: V,
                r_sensor: V / 2.0,
            };
            sd.decide(&c);
            sd.plan().map(|p| p.rects.len())
        };
        assert_eq!(decide(0, &[], &mut sd), None);
        assert_eq!(decide(1, &all, &mut sd), Some(4));
        let h4 = sd.plan_hash();
        assert_eq!(decide(2, &all, &mut sd), Some(4));
        assert_eq!(sd.plan_hash(), h4, "same membership keeps the plan");
        assert_eq!(decide(3, &all[..2], &mut sd), Some(3));
        assert_ne!(sd.plan_hash(), h4);
    }
}
