//! Sum-of-value policy (paper §2, footnote 8): instead of flying to the
//! single cell of highest value, add one vector per cell, of magnitude
//! `value / distance` and direction from the UAV toward the cell, and fly
//! one step `V` along the resultant. The value is the target policy's
//! `V_j = max(T_j + w0·d_ij, 0)`. The paper keeps this only as a foil: it
//! averages the pulls of cells on opposite sides, so it loses to the
//! target-based policy (its Fig. 5).
//!
//! **The cell under the UAV.** A cell whose centre lies inside the
//! footprint was seen at the end of the last tick, so at decision time its
//! age is 0 and its value `max(0 + w0·d, 0)` is 0 for any `w0 ≤ 0`: it
//! adds nothing, which is what the sensing rule means (there is nothing to
//! gain by flying to a cell one already sees). A cell whose centre is at
//! (numerically) zero distance has no direction at all and is skipped
//! explicitly, even when a positive `w0` or a stale map gives it a value,
//! rather than letting `0/0` poison the sum.
//!
//! **No pull.** When the resultant is zero (every value is zero, e.g. all
//! ages zero at the start), the UAV keeps its heading; the step target is
//! clamped into the area, so a UAV facing a wall slides along it and one
//! facing out of a corner waits there until some cell gains value.

use super::def::{PolicyDef, check_weight};
use crate::decide::{BuildArgs, Context, Policy};
use crate::distance::{Distance, DistanceSpec};
use serde::{Deserialize, Serialize};
use surveil_world::check::Checked;
use surveil_world::{Point, Pose};

/// `policy = "sum-of-value"`: fly one step along
/// `Σ_j (V_j / d_j)·unit(c_j - p)` with the target policy's `V_j`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SumOfValueSpec {
    /// Ticks per unit distance; `None` means [`crate::decide::default_w0`],
    /// the value the target policy uses, so the two differ only in how
    /// they combine the cells.
    #[serde(default)]
    pub w0: Option<f64>,
    #[serde(default)]
    pub distance: DistanceSpec,
}

impl PolicyDef for SumOfValueSpec {
    const NAME: &'static str = "sum-of-value";

    fn check(&self) -> Checked {
        check_weight("w0", self.w0)?;
        self.distance.check().map_err(|e| e.within("distance"))
    }

    fn resolve(&mut self, turn_radius: Option<f64>) {
        self.distance = self.distance.clone().with_turn_radius(turn_radius);
    }

    fn build(&self, args: BuildArgs) -> Box<dyn Policy> {
        Box::new(SumOfValuePolicy::new(args.w0(self.w0), self.distance.build()))
    }
}

/// Distances below this are "under the UAV": no bearing exists.
const MIN_DIST: f64 = 1e-12;

/// The sum-of-value policy for one UAV.
pub struct SumOfValuePolicy {
    w0: f64,
    distance: Box<dyn Distance>,
}

impl SumOfValuePolicy {
    /// `w0` in ticks per unit distance (the paper's `-1/V` by default, see
    /// [`SumOfValueSpec`]); `distance` weighs the value.
    /// The vector direction is always the straight line to the cell.
    pub fn new(w0: f64, distance: Box<dyn Distance>) -> Self {
        Self { w0, distance }
    }

    /// The resultant vector `Σ_j (V_j / d_j) · unit(c_j - pos)`.
    pub fn resultant(&self, ctx: &Context) -> (f64, f64) {
        let pos = ctx.pose.pos;
        let (mut sx, mut sy) = (0.0, 0.0);
        for (j, seen) in ctx.map.last_seen_iter().enumerate() {
            let c = ctx.grid.centre(j as u32);
            let (dx, dy) = (c.x - pos.x, c.y - pos.y);
            let d = dx.hypot(dy);
            if d < MIN_DIST {
                continue;
            }
            let t_j = (ctx.now - seen) as f64;
            let v = (t_j + self.w0 * self.distance.dist(&ctx.pose, c)).max(0.0);
            // (v / d) along (dx, dy) / d.
            let k = v / (d * d);
            sx += k * dx;
            sy += k * dy;
        }
        (sx, sy)
    }
}

/// One step of length `speed` from `pose` along `(vx, vy)`, or along the
/// heading when the vector is zero, clamped into the area.
pub fn step_along(ctx: &Context, pose: &Pose, vx: f64, vy: f64) -> Point {
    let n = vx.hypot(vy);
    let (ux, uy) = if n > 0.0 && n.is_finite() {
        (vx / n, vy / n)
    } else {
        (pose.heading.cos(), pose.heading.sin())
    };
    ctx.grid.clamp(Point::new(
        pose.pos.x + ctx.speed * ux,
        pose.pos.y + ctx.speed * uy,
    ))
}

impl Policy for SumOfValuePolicy {
    fn decide(&mut self, ctx: &Context) -> Point {
        let (sx, sy) = self.resultant(ctx);
        step_along(ctx, &ctx.pose, sx, sy)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::distance::euclidean::Euclidean;
    use surveil_world::{AgeMap, Grid};

    fn ctx<'a>(grid: &'a Grid, map: &'a AgeMap, pose: Pose, now: i64) -> Context<'a> {
        Context {
            grid,
            map,
            now,
            me: 0,
            pose,
            peers: &[],
            speed: 0.1,
            r_sensor: grid.cell / 2.0,
            sensing: Default::default(),
            membership_changed: false,
            pose_as_heard: None,
            heard: None,
        }
    }

    /// Two old cells pulling in opposite directions cancel, and the
    /// heavier one wins by the difference: the averaging the paper warns of.
    #[test]
    fn opposite_pulls_subtract() {
        let g = Grid::new(3, 1, 1.0);
        // Cell 0 age 30, cell 2 age 20, cell 1 (under the UAV) age 0.
        let map = AgeMap::from_last_seen(vec![70, 100, 80]);
        let pose = Pose {
            pos: g.centre(1),
            heading: 0.0,
        };
        let mut p = SumOfValuePolicy::new(-10.0, Box::new(Euclidean));
        let c = ctx(&g, &map, pose, 100);
        let (sx, sy) = p.resultant(&c);
        // (30 - 10) / 1 to the left, (20 - 10) / 1 to the right.
        assert!((sx + 10.0).abs() < 1e-9 && sy.abs() < 1e-12);
        let to = p.decide(&c);
        assert!((to.x - (1.5 - 0.1)).abs() < 1e-12);
    }

    /// With every value zero the UAV keeps its heading, clamped at a wall.
    #[test]
    fn zero_resultant_keeps_heading_and_stays_inside() {
        let g = Grid::new(4, 4, 1.0);
        let map = AgeMap::uniform(16, 5);
        let pose = Pose {
            pos: Point::new(3.95, 2.0),
            heading: 0.0,
        };
        let mut p = SumOfValuePolicy::new(-10.0, Box::new(Euclidean));
        let to = p.decide(&ctx(&g, &map, pose, 5));
        assert_eq!(to, Point::new(4.0, 2.0));
    }

    /// A cell exactly under the UAV has no direction; even with a value it
    /// must not produce NaN.
    #[test]
    fn cell_under_the_uav_is_skipped() {
        let g = Grid::new(2, 1, 1.0);
        let map = AgeMap::from_last_seen(vec![0, 0]);
        let pose = Pose {
            pos: g.centre(0),
            heading: 1.0,
        };
        let mut p = SumOfValuePolicy::new(0.0, Box::new(Euclidean));
        let to = p.decide(&ctx(&g, &map, pose, 50));
        assert!(to.x.is_finite() && (to.x - 0.6).abs() < 1e-12 && (to.y - 0.5).abs() < 1e-12);
    }
}
