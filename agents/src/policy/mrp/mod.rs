//! Multi-agent reactive policy, MRP (paper §3): the target-based policy
//! with a term for the other UAVs,
//! `V_j = max(T_j + w0·d_ij + w1·min_{k≠i} d_kj, 0)`,
//! where `d_kj` is the distance from peer `k` (its pose as last heard, one
//! tick old) to cell `j`. The UAV flies toward the cell of highest value,
//! ties going to the least heading change, then the lower cell id.
//!
//! **Sign of `w1`.** The paper's text says both weights equal `−1/V` in
//! the two-UAV, two-cell case, but its own inequality (Fig. 10) reads
//! `T_j − d_1j/V + d_2j/V`, i.e. `w0 = −1/V`, `w1 = +1/V`: a cell the
//! nearest peer is far from is worth more, which is what spreads the UAVs
//! out. The analytic pair follows the inequality; the tests show that
//! with `w1 = −1/V` even the trivial Fig. 9 case fails (the UAVs leave
//! the cells they should hold).
//!
//! **The default is not the analytic pair** but [`spec::DEFAULT`], a pair
//! in the scenario's own units ([`crate::scale`]) with a spread between
//! UAVs, found by tuning over a family of scenarios, because of what
//! follows.
//!
//! **The analytic weights are only a starting point.** On the unit
//! square they do badly (worse than one UAV): once ages reach hundreds of
//! ticks they dwarf both distance terms (at most `1.4/V` = 35 ticks), so
//! every UAV chases the same globally oldest cells, and UAVs that meet
//! then stay together, since equal inputs give equal decisions and at
//! coincidence `d_kj = d_ij` cancels the peer term. Weights of larger
//! magnitude spread them (`w0 = −4/V`, `w1 = +10/V` came within 5–31 % of
//! the paper's tuned MRP for 3 and 5 UAVs in a two-trial probe), and
//! per-UAV weights break the symmetry; the paper tunes both offline.
//!
//! With no peers heard the extra term is 0 and the policy is the
//! single-UAV target policy.
//!
//! **Fleets and priorities.** In a heterogeneous fleet the nearest peer
//! is nearest in time: peer `k` counts `d_kj·V_i/V_k`
//! ([`crate::decide::Fleet`]). With a priority map the age is weighted,
//! `w_j·T_j`. The pruned search ([`search`]) bounds plain ages and
//! lengths, so in either case the policy takes the plain scan, which is
//! exact by construction.

use crate::decide::{Best, Context, Policy};
use crate::distance::Distance;
use surveil_world::{Point, Pose};

pub mod search;
pub mod spec;

pub use spec::{MrpSpec, MrpWeights};

/// The MRP for one UAV.
pub struct MrpPolicy {
    weights: MrpWeights,
    distance: Box<dyn Distance>,
    /// Branch and bound ([`search`]) or the plain scan; same decisions.
    search: crate::search::SearchMode,
    scratch: std::cell::RefCell<search::MrpScratch>,
    /// Peers' speeds and the own, when the fleet is heterogeneous.
    fleet: Option<(crate::decide::Fleet, f64)>,
    priority: Option<crate::decide::CellWeights>,
}

impl MrpPolicy {
    pub fn new(weights: MrpWeights, distance: Box<dyn Distance>) -> Self {
        Self {
            weights,
            distance,
            search: Default::default(),
            scratch: Default::default(),
            fleet: None,
            priority: None,
        }
    }

    /// This policy measuring peers in time with the fleet's speeds (the
    /// own speed `speed`); a fleet of equal speeds changes nothing.
    pub fn with_fleet(mut self, fleet: Option<crate::decide::Fleet>, speed: f64) -> Self {
        self.fleet = fleet
            .filter(|f| f.speeds.iter().any(|&v| v != speed))
            .map(|f| (f, speed));
        self
    }

    /// This policy weighting each cell's age by `priorities` (by cell id).
    pub fn with_priorities(mut self, priorities: Option<crate::decide::CellWeights>) -> Self {
        self.priority = priorities;
        self
    }

    /// `V_i/V_k`: what peer `k`'s distance is multiplied by.
    fn peer_scale(&self, k: surveil_world::messages::UavId) -> f64 {
        self.fleet
            .as_ref()
            .map_or(1.0, |(f, own)| own / f.speed(k, *own))
    }

    /// This policy finding its cell by `mode`.
    pub fn with_search(mut self, mode: crate::search::SearchMode) -> Self {
        self.search = mode;
        self
    }

    pub fn weights(&self) -> MrpWeights {
        self.weights
    }

    /// The value of cell `c` (centre `at`, age `t_j`) for this UAV, with
    /// `nearest_peer` the distance from the closest peer to the cell
    /// (infinite when no peer is known: the term is then left out).
    fn value(&self, ctx: &Context, at: Point, t_j: f64, nearest_peer: f64) -> f64 {
        let own = self.distance.dist(&ctx.pose, at);
        let peer_term = if nearest_peer.is_finite() {
            self.weights.w1 * nearest_peer
        } else {
            0.0
        };
        (t_j + self.weights.w0 * own + peer_term).max(0.0)
    }

    /// The chosen cell and its value.
    pub fn best(&self, ctx: &Context) -> Best {
        let exact_only = self.fleet.is_some() || self.priority.is_some();
        if let (false, false, Some(model)) =
            (self.search.is_plain(), exact_only, self.distance.model())
        {
            let found = search::best(ctx, self.weights, model, &mut self.scratch.borrow_mut());
            if let Some(b) = found {
                return b;
            }
        }
        self.scan(ctx)
    }

    /// The reference: every cell in id order.
    pub fn scan(&self, ctx: &Context) -> Best {
        let peers: Vec<(Pose, f64)> = ctx
            .peers
            .iter()
            .filter(|(id, _)| *id != ctx.me)
            .map(|&(id, p)| (p, self.peer_scale(id)))
            .collect();
        let weight = |j: usize| self.priority.as_ref().map_or(1.0, |w| w[j]);
        let straight = self.distance.is_straight_line();
        let mut best = Best::NONE;
        for (j, &seen) in ctx.map.as_slice().iter().enumerate() {
            let c = ctx.grid.centre(j as u32);
            // The straight-line case takes one square root per cell
            // instead of one per peer; both give the same minimum.
            let nearest_peer = if straight {
                peers
                    .iter()
                    .map(|(p, k)| k * k * p.pos.dist2(c))
                    .fold(f64::INFINITY, f64::min)
                    .sqrt()
            } else {
                peers
                    .iter()
                    .map(|(p, k)| k * self.distance.dist(p, c))
                    .fold(f64::INFINITY, f64::min)
            };
            let age = weight(j) * (ctx.now - seen) as f64;
            let v = self.value(ctx, c, age, nearest_peer);
            best.offer(v, j as u32, || crate::decide::heading_change(&ctx.pose, c));
        }
        best
    }
}

impl Policy for MrpPolicy {
    fn decide(&mut self, ctx: &Context) -> Point {
        ctx.grid.centre(self.best(ctx).cell)
    }
}

#[cfg(test)]
mod tests;
