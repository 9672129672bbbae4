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
    /// The members in the view's order (sorted by id but for a
    /// hand-over's), each with its slot's arc position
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
    intercept_by(tour, from, s0, rate, speed, lo, None)
}

/// [`intercept`], skipping ticks that cannot be the answer when `step`
/// bounds the distance between consecutive points of the tour: from a
/// tick whose point is `gap` beyond reach, the point moves at most
/// `rate · step` a tick and the reach grows `speed (1 + ε)`, so no tick
/// before `gap / (rate · step + speed (1 + ε))` more can be within it.
/// The same answer as trying every tick (the skip is rounded down with
/// room for the rounding of `gap`), in a few tries instead of dozens.
fn intercept_by(
    tour: &Tour,
    from: Point,
    s0: f64,
    rate: f64,
    speed: f64,
    lo: Tick,
    step: Option<f64>,
) -> (Tick, Point) {
    let last = horizon(tour, speed).max(lo);
    let closing = step.map(|s| rate * s + speed * (1.0 + REACH_EPS));
    let mut k = lo;
    while k <= last {
        let p = tour.point(s0 + rate * k as f64);
        let reach = speed * k as f64 * (1.0 + REACH_EPS) + 1e-12;
        let d2 = from.dist2(p);
        if within(from, p, d2, reach) {
            return (k, p);
        }
        let skip = closing.map_or(1.0, |c| ((d2.sqrt() - reach) / c * (1.0 - 1e-6)).floor());
        k += (skip.max(1.0) as Tick).min(last - k + 1);
    }
    (last, tour.point(s0 + rate * last as f64))
}

/// Whether `from.dist(p) <= reach`, exactly as that test decides, with the
/// squared distance `d2` settling every case but a hair's breadth from
/// the bound (where `hypot` decides): the rounding of `d2` and of `hypot`
/// are both below `1e-15` relative, far inside the `1e-10` margins.
fn within(from: Point, p: Point, d2: f64, reach: f64) -> bool {
    let r2 = reach * reach;
    if d2 < r2 * (1.0 - 1e-10) {
        return true;
    }
    if d2 > r2 * (1.0 + 1e-10) {
        return false;
    }
    from.dist(p) <= reach
}

/// The longest distance between consecutive points of the tour's cells
/// (the last back to the first included): a bound on how far its point
/// moves in one step.
fn step_bound(tour: &Tour) -> f64 {
    let n = tour.cells.len();
    (0..n)
        .map(|k| {
            let (a, b) = (tour.cells[k], tour.cells[(k + 1) % n]);
            tour.grid.centre(a).dist(tour.grid.centre(b))
        })
        .fold(0.0, f64::max)
}

/// `reach[x]`: ticks a UAV at `pose` needs to meet a slot that is at arc
/// `x` (whole steps) now, for every `x` of the tour.
pub fn reach(tour: &Tour, pose: &Pose, speed: f64) -> Vec<Tick> {
    reach_at(tour, pose, speed, rate(tour, speed))
}

/// [`reach`] for slots advancing `r` steps a tick.
pub fn reach_at(tour: &Tour, pose: &Pose, speed: f64, r: f64) -> Vec<Tick> {
    // Slightly over the true bound, so that rounding never overstates a skip.
    let step = Some(step_bound(tour) * (1.0 + 1e-9));
    (0..tour.len())
        .map(|x| intercept_by(tour, pose.pos, x as f64, r, speed, 0, step).0)
        .collect()
}

/// The plan for `members` (in the view's order) at `poses` (one each, where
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

#[cfg(test)]
mod skip_tests {
    use super::*;
    use proptest::prelude::*;
    use surveil_world::Grid;

    /// Every tick tried, `hypot` deciding: the rule as first written.
    fn every_tick(tour: &Tour, from: Point, s0: f64, rate: f64, speed: f64, lo: Tick) -> (Tick, Point) {
        let last = horizon(tour, speed).max(lo);
        for k in lo..=last {
            let p = tour.point(s0 + rate * k as f64);
            if from.dist(p) <= speed * k as f64 * (1.0 + REACH_EPS) + 1e-12 {
                return (k, p);
            }
        }
        (last, tour.point(s0 + rate * last as f64))
    }

    proptest! {
        /// Skipping ticks gives the tick and point of trying every one,
        /// on tours of any shape (one-wide ones included), from anywhere
        /// in or near the area, at any speed and slot rate.
        #[test]
        fn skipping_finds_what_trying_every_tick_finds(
            nx in 1u32..30, ny in 1u32..30, cell in 0.01f64..0.1,
            x in -0.2f64..1.2, y in -0.2f64..1.2, s0 in 0.0f64..2000.0,
            speed_cells in 0.05f64..2.0, slow in 0.05f64..1.0, lo in 0i64..5,
        ) {
            let grid = Grid::new(nx, ny, cell);
            let tour = Tour::boustrophedon(&grid);
            let from = Point::new(x * grid.width(), y * grid.height());
            let speed = speed_cells * cell;
            let r = rate(&tour, speed) * slow;
            let step = Some(step_bound(&tour) * (1.0 + 1e-9));
            let s0 = s0 % tour.len() as f64;
            let want = every_tick(&tour, from, s0, r, speed, lo);
            prop_assert_eq!(intercept_by(&tour, from, s0, r, speed, lo, step), want);
            prop_assert_eq!(intercept_by(&tour, from, s0, r, speed, lo, None), want);
            // Slots sitting on whole steps, as the plan's reach table has them.
            let whole = s0.floor();
            let want = every_tick(&tour, from, whole, r, speed, lo);
            prop_assert_eq!(intercept_by(&tour, from, whole, r, speed, lo, step), want);
        }
    }

    /// The squared test agrees with `hypot` on both sides of the bound and
    /// on it.
    #[test]
    fn the_squared_test_is_the_hypot_test() {
        let o = Point::new(0.0, 0.0);
        for (x, y) in [(3.0, 4.0), (0.3, 0.4), (1e-13, 0.0), (0.0, 0.0), (0.1, 0.2)] {
            let p = Point::new(x, y);
            let d = o.dist(p);
            for reach in [d, d * (1.0 + 1e-16), d * (1.0 - 1e-16), d * 1.1, d * 0.9, 1e-12] {
                assert_eq!(within(o, p, o.dist2(p), reach), d <= reach, "{p:?} {reach}");
            }
        }
    }
}
