//! SD's plan: the GA's partition of the area and the bottleneck
//! assignment of its rectangles to the members, a pure function of the
//! agreed inputs ([`plan`]), and the greedy assignment used inside the GA
//! loop ([`greedy`]).

use super::estimate::Estimator;
use crate::assign::bottleneck;
use crate::optimize::pcga::{self, GaConfig};
use crate::partition::{self, Rect};
use surveil_world::Pose;
use surveil_world::messages::UavId;
use surveil_world::{Tick, rng};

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

