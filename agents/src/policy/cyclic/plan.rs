//! The replicated spacing rule of the cyclic strategy: which UAV flies
//! which slot of the tour, and where the slots are. [`plan`] is a pure
//! function of the tour, the members, their poses and the tick those
//! poses are of, so every agent that has heard the same gets the same
//! plan, without a leader (as SD's partition).
//!
//! **Slots.** `m` slots spaced evenly in whole steps, slot `j` at
//! `φ + ⌊j·L/m⌋` steps along the tour of `L` steps at the plan's tick,
//! every slot advancing `rate` steps a tick (one cell per tick, or the
//! UAV's speed if slower): consecutive slots are at most `⌈L/m⌉` steps
//! apart, so once every UAV flies its slot a cell waits at most
//! `⌈L/m⌉/rate` ticks between two passes.
//!
//! **Assignment.** [`reach`] gives the ticks a UAV needs to meet a slot
//! (fly straight to a point of the tour and wait there until the slot
//! passes); for each phase `φ` in `0..⌈L/m⌉` (further phases only
//! permute the same slots, up to the rounding of the spacing) the UAVs
//! go to slots by the bottleneck assignment of [`crate::assign`], which
//! minimises the worst of those times. The plan is the phase with the
//! least worst time, then the least total, then the lowest phase.
//!
//! **Fleets: spacing in time.** Slots all advance at one rate, so that
//! their spacing in steps is also their spacing in ticks; in a fleet of
//! different speeds that rate is the slowest member's ([`plan_fleet`]):
//! a faster UAV could only use its speed by closing on the slot ahead.
//! Each member reaches its slot at its own speed. The worst age is then
//! `⌈L/m⌉/rate_min` ticks, what `surveil_world::bound::cyclic_bound`
//! reports for a fleet (not `L/ΣV_i`: one shared tour at one pace cannot
//! use the faster UAVs' extra speed).

use crate::assign::{self, bottleneck};
use surveil_world::messages::UavId;
use surveil_world::rng;
use surveil_world::tour::Tour;
use surveil_world::{Point, Pose, Tick};

/// Relative allowance on "within reach" for rounding.
const REACH_EPS: f64 = 1e-9;

/// Who flies where along the tour.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// The tick the slots start at (the members at the plan's poses);
    /// slot positions count from it.
    pub from: Tick,
    /// Steps per tick the slots advance.
    pub rate: f64,
    /// The members, sorted by id, each with its slot's arc position
    /// (steps along the tour) at tick `from`.
    pub slots: Vec<(UavId, u64)>,
    /// Ticks after `from` by which the last UAV reaches its slot, as
    /// planned (the bottleneck value).
    pub join: Tick,
    /// Steps of the tour.
    pub len: u64,
}

impl Plan {
    /// Arc position (steps) of `uav`'s slot at tick `t`.
    pub fn arc(&self, uav: UavId, t: Tick) -> Option<f64> {
        let (_, s) = self.slots.iter().find(|(u, _)| *u == uav)?;
        let s = *s as f64 + self.rate * (t - self.from) as f64;
        Some(s.rem_euclid(self.len as f64))
    }

    /// The members the plan is for.
    pub fn members(&self) -> Vec<UavId> {
        self.slots.iter().map(|&(u, _)| u).collect()
    }

    /// Hash of the anchoring tick and the slots, for plan agreement.
    pub fn hash(&self) -> u64 {
        let mut key = vec![self.from as u64, self.len];
        key.extend(self.slots.iter().flat_map(|&(u, s)| [u64::from(u), s]));
        rng::hash_key(0xC1C_11C, &key)
    }
}

/// Steps per tick a UAV of `speed` flies the tour: its speed in cells per
/// tick, at most one (the tour is flown one waypoint a tick).
pub fn rate(tour: &Tour, speed: f64) -> f64 {
    (speed / tour.grid.cell).min(1.0)
}

/// Ticks after which a UAV that can always reach a point of the area has
/// one within reach: the diagonal at `speed`, plus one.
fn horizon(tour: &Tour, speed: f64) -> Tick {
    let g = &tour.grid;
    (g.width().hypot(g.height()) / speed).ceil() as Tick + 1
}

/// The earliest `k ≥ lo` ticks after which a UAV at `from` flying `speed`
/// can be at the point of the tour a slot reaches then, the slot being at
/// arc `s0` now and advancing `rate` steps a tick; with that point.
/// Always found within the area's diagonal (the last tick tried is the
/// answer if rounding refuses all).
pub fn intercept(
    tour: &Tour,
    from: Point,
    s0: f64,
    rate: f64,
    speed: f64,
    lo: Tick,
) -> (Tick, Point) {
    let last = horizon(tour, speed).max(lo);
    for k in lo..=last {
        let p = tour.point(s0 + rate * k as f64);
        if from.dist(p) <= speed * k as f64 * (1.0 + REACH_EPS) + 1e-12 {
            return (k, p);
        }
    }
    (last, tour.point(s0 + rate * last as f64))
}

/// `reach[x]`: ticks a UAV at `pose` needs to meet a slot that is at arc
/// `x` (whole steps) now, for every `x` of the tour.
pub fn reach(tour: &Tour, pose: &Pose, speed: f64) -> Vec<Tick> {
    reach_at(tour, pose, speed, rate(tour, speed))
}

/// [`reach`] for slots advancing `r` steps a tick.
pub fn reach_at(tour: &Tour, pose: &Pose, speed: f64, r: f64) -> Vec<Tick> {
    (0..tour.len())
        .map(|x| intercept(tour, pose.pos, x as f64, r, speed, 0).0)
        .collect()
}

/// The plan for `members` (sorted by id) at `poses` (one each, where
/// they are at tick `from`, the tick the slots start), flying `speed`:
/// see the module text. A pure function:
/// every agent that calls it with the same inputs gets the same plan.
pub fn plan(tour: &Tour, members: &[UavId], poses: &[Pose], from: Tick, speed: f64) -> Plan {
    plan_fleet(tour, members, poses, from, &vec![speed; members.len()])
}

/// [`plan`] for members of different speeds (`speeds[i]` of
/// `members[i]`): slots advance at the slowest member's rate.
pub fn plan_fleet(
    tour: &Tour,
    members: &[UavId],
    poses: &[Pose],
    from: Tick,
    speeds: &[f64],
) -> Plan {
    assert_eq!(members.len(), poses.len(), "one pose per member");
    assert_eq!(members.len(), speeds.len(), "one speed per member");
    let m = members.len();
    let len = tour.len() as u64;
    let pace = speeds
        .iter()
        .map(|&v| rate(tour, v))
        .fold(f64::INFINITY, f64::min);
    let mut best = Plan {
        from,
        rate: if pace.is_finite() { pace } else { 1.0 },
        slots: vec![],
        join: 0,
        len,
    };
    if m == 0 {
        return best;
    }
    let offsets: Vec<u64> = (0..m as u64).map(|j| j * len / m as u64).collect();
    let reaches: Vec<Vec<Tick>> = poses
        .iter()
        .zip(speeds)
        .map(|(p, &v)| reach_at(tour, p, v, best.rate))
        .collect();
    let mut key = (Tick::MAX, Tick::MAX);
    let mut cost = vec![0; m * m];
    for phase in 0..len.div_ceil(m as u64) {
        for (i, r) in reaches.iter().enumerate() {
            for (j, &o) in offsets.iter().enumerate() {
                cost[i * m + j] = r[((phase + o) % len) as usize];
            }
        }
        let b = bottleneck::binary_search(m, &cost);
        let k = (b.value, assign::total_cost(m, &cost, &b.assignment));
        if k < key {
            key = k;
            best.join = b.value;
            best.slots = members
                .iter()
                .zip(&b.assignment)
                .map(|(&u, &j)| (u, (phase + offsets[j]) % len))
                .collect();
        }
    }
    best
}
