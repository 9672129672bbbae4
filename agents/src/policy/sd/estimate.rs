//! What the space decomposition's optimizer minimises: an estimate, in
//! ticks, of the worst age one UAV starting at a given pose will let the
//! cells of one rectangle reach. Two estimators ([`SdObjective`]):
//!
//! - **analytic**: flight time to the rectangle plus the length of the
//!   shortest closed tour of its cells. A `w × h` block with both sides
//!   ≥ 2 has a Hamiltonian cycle when `w·h` is even (tour = `w·h` cells)
//!   and needs one extra step when it is odd; a one-cell-wide strip can
//!   only be swept back and forth (`2(n − 1)`); a single cell is seen every
//!   tick (1). Tour cells convert to ticks by `cell / V`. The flight time
//!   is included because it is the first revisit's delay and, after a
//!   re-plan, the gap a moved UAV leaves behind.
//! - **simulated**: one UAV flies the in-partition target policy
//!   ([`choose_in_rect`], the very rule the agents use) from its pose, with
//!   kinematic motion; after it has had the flight time plus one tour to
//!   settle, the worst age of the rectangle's cells over `cycles` more
//!   tours is the estimate. It sees what the tour bound cannot (how well
//!   the reactive policy actually covers this shape) at a cost of
//!   `O(ticks × cells)` per rectangle.
//!
//! The simulation senses by the scenario's own rule
//! ([`surveil_world::sensor`]), chooses as the agents do (knowing, under
//! the dwell rule, of the cell whose credit is already certain), and
//! measures ages as
//! `surveil_world::metrics` does: the max age of tick `t + 1` after the
//! credits counted for `t` and before those falling exactly on `t + 1`.
//! The estimators ignore the other UAVs (each partition is watched by its
//! own UAV alone).

use crate::decide::{Best, Context, heading_change};
use crate::distance::Straight;
use crate::partition::Rect;
use crate::policy::target::best_in;
use crate::search::{CellBox, Query, Scratch, SearchMode};
use serde::{Deserialize, Serialize};
use surveil_world::motion::Motion;
use surveil_world::motion::kinematic::Kinematic;
use surveil_world::sensor::{SensingRule, Sensor, Credits};
use surveil_world::{CellId, Grid, Point, Pose, Tick};

/// Which estimate the partition optimizer minimises.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SdObjective {
    /// Flight time plus tour length; about a microsecond per candidate
    /// partition. The default: as a predictor of the long simulated worst
    /// age it ranks candidates nearly as well as the short simulation
    /// (Spearman 0.80–0.99 against 1.00) at about 1/10 000 of the cost,
    /// and the GA plans it yields were 2–9 % worse in the long run while
    /// planning in milliseconds instead of ~10 s per agent
    /// (`agents/examples/sd_objective.rs`).
    #[default]
    Analytic,
    /// A short single-UAV simulation inside the rectangle.
    Simulated,
}

/// Evaluates rectangles for one scenario geometry.
#[derive(Clone, Debug)]
pub struct Estimator {
    pub grid: Grid,
    /// Length units per tick.
    pub speed: f64,
    /// The swept rule's radius.
    pub r_sensor: f64,
    /// The rule the simulated estimate senses by (the analytic estimate
    /// counts a tour cell as `c/V` ticks under every rule).
    pub sensing: SensingRule,
    /// Weight of the in-partition target policy, ticks per unit distance.
    pub w0: f64,
    pub objective: SdObjective,
    /// Tours measured by the simulated estimate after settling.
    pub sim_cycles: u32,
}

impl Estimator {
    /// This estimator sensing by `rule`.
    pub fn with_sensing(mut self, rule: SensingRule) -> Self {
        self.sensing = rule;
        self
    }

    /// The configured estimate for `rect` watched by a UAV at `from`.
    pub fn estimate(&self, rect: &Rect, from: Pose) -> Tick {
        match self.objective {
            SdObjective::Analytic => self.analytic(rect, from.pos),
            SdObjective::Simulated => self.simulate(rect, from, self.sim_cycles),
        }
    }

    /// Flight time plus tour length, in ticks (0 for an empty rectangle).
    pub fn analytic(&self, rect: &Rect, from: Point) -> Tick {
        if rect.is_empty() {
            return 0;
        }
        self.flight_ticks(rect, from) + self.tour_ticks(rect)
    }

    /// Ticks to fly from `from` to the rectangle's nearest cell centre.
    pub fn flight_ticks(&self, rect: &Rect, from: Point) -> Tick {
        rect.nearest_centre(&self.grid, from).map_or(0, |c| {
            (from.dist(c) / self.speed - 1e-9).ceil().max(0.0) as Tick
        })
    }

    /// Ticks of the shortest closed tour over the rectangle's cells.
    pub fn tour_ticks(&self, rect: &Rect) -> Tick {
        let n = rect.len() as f64;
        let steps = match (rect.w, rect.h) {
            (0, _) | (_, 0) => 0.0,
            (1, 1) => 1.0,
            (1, _) | (_, 1) => 2.0 * (n - 1.0),
            _ if rect.len().is_multiple_of(2) => n,
            _ => n + 1.0,
        };
        (steps * self.grid.cell / self.speed - 1e-9).ceil().max(0.0) as Tick
    }

    /// Worst age of the rectangle over `cycles` tours after a settling
    /// time of flight plus one tour, one UAV, kinematic motion.
    pub fn simulate(&self, rect: &Rect, from: Pose, cycles: u32) -> Tick {
        if rect.is_empty() {
            return 0;
        }
        let g = &self.grid;
        let tour = self.tour_ticks(rect).max(1);
        let settle = self.flight_ticks(rect, from.pos) + tour;
        let horizon = settle + tour * cycles.max(1) as Tick;
        let local = |c: CellId| {
            let (ix, iy) = g.coords(c);
            rect.contains(ix, iy)
                .then(|| ((iy - rect.y0) * rect.w + (ix - rect.x0)) as usize)
        };
        let mut last_seen = vec![0 as Tick; rect.len()];
        let mut sensor = Sensor::new(self.sensing, g, self.speed, self.r_sensor, from.pos);
        let mut motion = Kinematic::new(from, self.speed);
        let mut sweep = Credits::default();
        let mut path = Vec::with_capacity(4);
        let mut worst = 0;
        let see = |cells: &[CellId], at: Tick, last_seen: &mut [Tick]| {
            for &c in cells {
                if let Some(k) = local(c) {
                    last_seen[k] = last_seen[k].max(at);
                }
            }
        };
        for t in 0..horizon {
            let pose = motion.pose();
            // The agents are told of a cell whose credit is certain (see
            // `surveil_world::sensor::Sensor::committed`); here only the
            // choice knows, not the measure.
            let here = sensor.committed(g, pose.pos);
            let target = choose_in_rect(g, rect, &pose, self.w0, |c| {
                let seen = if Some(c) == here { Some(t) } else { None };
                (t - seen.unwrap_or_else(|| local(c).map_or(t, |k| last_seen[k]))) as f64
            });
            path.clear();
            motion.advance(g.centre(target), &mut path);
            sensor.sense(g, &path, &mut sweep);
            see(&sweep.passed, t, &mut last_seen);
            if t + 1 > settle {
                let oldest = last_seen.iter().copied().min().unwrap_or(t + 1);
                worst = worst.max(t + 1 - oldest);
            }
            see(&sweep.end, t + 1, &mut last_seen);
        }
        worst
    }
}

/// The target-based choice restricted to `rect`: the cell of highest
/// `max(age + w0·d, 0)`, ties to the least heading change, then the lower
/// id. `age(c)` gives a cell's age in ticks (weighted, with priorities).
/// `rect` must not be empty.
pub fn choose_in_rect(
    grid: &Grid,
    rect: &Rect,
    pose: &Pose,
    w0: f64,
    age: impl Fn(CellId) -> f64,
) -> CellId {
    let mut best = Best::NONE;
    for c in rect.cells(grid) {
        let at = grid.centre(c);
        let v = (age(c) + w0 * pose.pos.dist(at)).max(0.0);
        best.offer(v, c, || heading_change(pose, at));
    }
    best.cell
}

/// [`choose_in_rect`] over an agent's own map: the pruned search of
/// [`crate::search`] restricted to the rectangle (identical choice), or the
/// plain scan when `search` says so or the search declines.
pub fn choose_in_map(
    ctx: &Context,
    rect: &Rect,
    w0: f64,
    search: SearchMode,
    scratch: &mut Scratch,
) -> CellId {
    if !search.is_plain() {
        let q = Query {
            grid: ctx.grid,
            map: ctx.map,
            now: ctx.now,
            pose: ctx.pose,
            region: CellBox {
                x0: rect.x0,
                y0: rect.y0,
                x1: rect.x0 + rect.w,
                y1: rect.y0 + rect.h,
            },
        };
        if let Some(b) = best_in(&q, w0, Straight, scratch) {
            return b.cell;
        }
    }
    choose_in_rect(ctx.grid, rect, &ctx.pose, w0, |c| {
        ctx.map.age(c, ctx.now) as f64
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn est(objective: SdObjective) -> Estimator {
        Estimator {
            grid: Grid::new(25, 25, 0.04),
            speed: 0.04,
            r_sensor: 0.02,
            sensing: SensingRule::Dwell,
            w0: -1.0 / 0.04,
            objective,
            sim_cycles: 3,
        }
    }

    fn at_cell(e: &Estimator, ix: u32, iy: u32) -> Pose {
        Pose {
            pos: e.grid.centre_of(ix, iy),
            heading: 0.0,
        }
    }

    #[test]
    fn tour_lengths_follow_the_shape() {
        let e = est(SdObjective::Analytic);
        let r = |w, h| Rect { x0: 0, y0: 0, w, h };
        assert_eq!(e.tour_ticks(&r(4, 6)), 24);
        assert_eq!(e.tour_ticks(&r(5, 5)), 26);
        assert_eq!(e.tour_ticks(&r(1, 6)), 10);
        assert_eq!(e.tour_ticks(&r(1, 1)), 1);
        assert_eq!(e.tour_ticks(&r(0, 3)), 0);
    }

    #[test]
    fn flight_time_counts_cells_to_the_nearest_edge() {
        let e = est(SdObjective::Analytic);
        let r = Rect {
            x0: 10,
            y0: 0,
            w: 5,
            h: 5,
        };
        assert_eq!(e.flight_ticks(&r, e.grid.centre_of(3, 2)), 7);
        assert_eq!(e.flight_ticks(&r, e.grid.centre_of(12, 2)), 0);
        assert_eq!(e.analytic(&r, e.grid.centre_of(3, 2)), 7 + 26);
    }

    /// The reactive policy cannot beat the tour bound, and on a strip it
    /// sweeps back and forth, which the tour bound also says.
    #[test]
    fn simulation_is_at_least_the_tour_and_exact_on_a_strip() {
        let e = est(SdObjective::Simulated);
        let block = Rect {
            x0: 0,
            y0: 0,
            w: 6,
            h: 8,
        };
        let s = e.simulate(&block, at_cell(&e, 20, 20), 3);
        assert!(s >= e.tour_ticks(&block), "{s}");
        assert!(s <= 3 * e.tour_ticks(&block), "{s}");
        let strip = Rect {
            x0: 3,
            y0: 4,
            w: 1,
            h: 9,
        };
        assert_eq!(e.simulate(&strip, at_cell(&e, 3, 4), 3), 16);
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(300))]

        /// The pruned search restricted to a rectangle chooses exactly the
        /// cell of the plain scan of that rectangle.
        #[test]
        fn pruned_choice_in_a_rectangle_equals_the_scan(seed in proptest::prelude::any::<u64>()) {
            use crate::search::testkit::{case, pose_in, weight};
            use surveil_world::rng::below;
            let mut c = case(seed, 70);
            let g = c.grid;
            let (x0, y0) = (below(&mut c.rng, g.nx as u64) as u32, below(&mut c.rng, g.ny as u64) as u32);
            let rect = Rect {
                x0,
                y0,
                w: 1 + below(&mut c.rng, (g.nx - x0) as u64) as u32,
                h: 1 + below(&mut c.rng, (g.ny - y0) as u64) as u32,
            };
            let w0 = weight(&g, &mut c.rng, -30.0, 1.0);
            let pose = pose_in(&g, &mut c.rng);
            let q = Query {
                grid: &g,
                map: &c.map,
                now: c.now,
                pose,
                region: CellBox { x0, y0, x1: x0 + rect.w, y1: y0 + rect.h },
            };
            let fast = best_in(&q, w0, Straight, &mut Scratch::default());
            let slow = choose_in_rect(&g, &rect, &pose, w0, |cell| c.map.age(cell, c.now) as f64);
            proptest::prop_assert_eq!(fast.map(|b| b.cell), Some(slow));
        }
    }

    /// The simulation senses by its rule: a UAV hovering over a one-cell
    /// rectangle at half a cell a tick sees it every tick under the tick
    /// rule and every `c/V = 2` ticks under the dwell rule.
    #[test]
    fn simulation_senses_by_the_scenarios_rule() {
        let one = Rect {
            x0: 3,
            y0: 3,
            w: 1,
            h: 1,
        };
        let worst = |rule| {
            let mut e = est(SdObjective::Simulated).with_sensing(rule);
            e.speed = 0.02;
            e.simulate(&one, at_cell(&e, 3, 3), 3)
        };
        assert_eq!(worst(SensingRule::Tick), 1);
        assert_eq!(worst(SensingRule::Dwell), 2);
    }

    #[test]
    fn simulation_is_deterministic() {
        let e = est(SdObjective::Simulated);
        let r = Rect {
            x0: 5,
            y0: 5,
            w: 7,
            h: 9,
        };
        let p = at_cell(&e, 0, 24);
        assert_eq!(e.simulate(&r, p, 2), e.simulate(&r, p, 2));
    }
}
