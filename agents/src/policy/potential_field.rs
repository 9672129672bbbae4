//! Potential-field-like policy (paper §2, "Comparison with Potential Field
//! Like Approach", after Tumer et al.'s rovers): four quadrant sensors,
//! each returning `Σ age_j / d_j²` over the cell centres in its quadrant,
//! and a **linear** map from those four inputs to a direction of flight.
//! The UAV flies one step `V` along that direction.
//!
//! **Body-frame quadrants.** The quadrants are taken relative to the
//! UAV's heading (front-left, back-left, back-right, front-right), as a
//! rover's sensors turn with the rover, and the output is a direction in
//! the same frame (forward, left). With world-frame quadrants a linear
//! map could only express compass preferences ("go north-east"), which
//! mean nothing in a square area with random starts; in the body frame
//! its asymmetries mean "prefer ahead over behind" or "turn toward the
//! heavier side", i.e. the map can learn to keep flying rather than
//! dither, and the result does not depend on how the area is rotated.
//!
//! Quadrant boundaries: with `r` the bearing of a cell relative to the
//! heading in (-π, π], front-left is `0 ≤ r < π/2`, back-left
//! `π/2 ≤ r ≤ π`, back-right `-π < r < -π/2`, front-right `-π/2 ≤ r < 0`.
//! Cells whose centre is at zero distance have no bearing and are skipped;
//! cells under the footprint have age 0 at decision time and add nothing.
//! A zero output keeps the heading (see [`crate::policy::sum_of_value::step_along`]).

use super::def::{MAX_WEIGHT, PolicyDef, Tunable, TuneEnv};
use super::sum_of_value::step_along;
use crate::decide::{BuildArgs, Context, Policy};
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_1_SQRT_2, FRAC_PI_2};
use surveil_world::Point;
use surveil_world::check::{Checked, finite};
use surveil_world::geometry::wrap_angle;

/// The linear map from sensors to a direction of flight. Rows: (forward,
/// left) output; columns: sensors (front-left, back-left, back-right,
/// front-right).
pub type Gains = [[f64; 4]; 2];

/// The default gains: each sensor pulls along the bisector of its
/// quadrant with unit gain, so the output is the plain attraction of a
/// potential field sampled by four sensors. This is the untuned baseline;
/// tuned gains come from `surveil tune` ([`PotentialFieldSpec::tunable`]).
pub const DEFAULT_GAINS: Gains = [
    [FRAC_1_SQRT_2, -FRAC_1_SQRT_2, -FRAC_1_SQRT_2, FRAC_1_SQRT_2],
    [FRAC_1_SQRT_2, FRAC_1_SQRT_2, -FRAC_1_SQRT_2, -FRAC_1_SQRT_2],
];

fn default_gains() -> Gains {
    DEFAULT_GAINS
}

/// `policy = "potential-field"`: four body-frame quadrant sensors
/// (`Σ age/d²`) mapped linearly to a direction of flight.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PotentialFieldSpec {
    /// The map's gains, written `weights` in scenario files; default:
    /// each quadrant pulls along its bisector ([`DEFAULT_GAINS`]).
    #[serde(default = "default_gains")]
    pub weights: Gains,
}

impl Default for PotentialFieldSpec {
    fn default() -> Self {
        Self {
            weights: DEFAULT_GAINS,
        }
    }
}

impl PolicyDef for PotentialFieldSpec {
    const NAME: &'static str = "potential-field";

    fn check(&self) -> Checked {
        for (r, row) in self.weights.iter().enumerate() {
            for (c, &w) in row.iter().enumerate() {
                finite(&format!("weights[{r}][{c}]"), w, MAX_WEIGHT)?;
            }
        }
        Ok(())
    }

    fn build(&self, _args: BuildArgs) -> Box<dyn Policy> {
        Box::new(PotentialFieldPolicy::new(self.weights))
    }

    /// The eight gains in `[−1, 1]`: the policy only uses the direction
    /// of its output, so gains are defined up to a positive factor and
    /// the box merely fixes the scale.
    fn tunable(&self, _env: &TuneEnv) -> Option<Tunable> {
        let names = (0..2)
            .flat_map(|r| (0..4).map(move |c| format!("weights[{r}][{c}]")))
            .collect();
        Some(Tunable {
            names,
            start: self.weights.iter().flatten().copied().collect(),
            bounds: vec![(-1.0, 1.0); 8],
        })
    }

    fn tuned(&self, x: &[f64], _env: &TuneEnv) -> Self {
        PotentialFieldSpec {
            weights: [[x[0], x[1], x[2], x[3]], [x[4], x[5], x[6], x[7]]],
        }
    }

    /// The default gains (pure attraction).
    fn reference(&self, _env: &TuneEnv) -> Option<Self> {
        Some(Self::default())
    }

    fn tuned_fields() -> &'static [&'static str] {
        &["weights"]
    }
}

/// Distances below this are "under the UAV": no bearing exists.
const MIN_DIST: f64 = 1e-12;

/// The potential-field policy for one UAV.
pub struct PotentialFieldPolicy {
    gains: Gains,
}

impl PotentialFieldPolicy {
    pub fn new(gains: Gains) -> Self {
        Self { gains }
    }

    /// The four sensor readings (front-left, back-left, back-right,
    /// front-right).
    pub fn sensors(ctx: &Context) -> [f64; 4] {
        let pos = ctx.pose.pos;
        let mut s = [0.0; 4];
        for (j, seen) in ctx.map.last_seen_iter().enumerate() {
            let c = ctx.grid.centre(j as u32);
            let d2 = pos.dist2(c);
            if d2 < MIN_DIST * MIN_DIST {
                continue;
            }
            let r = wrap_angle(pos.bearing_to(c) - ctx.pose.heading);
            let q = if r >= 0.0 {
                if r < FRAC_PI_2 { 0 } else { 1 }
            } else if r < -FRAC_PI_2 {
                2
            } else {
                3
            };
            s[q] += (ctx.now - seen) as f64 / d2;
        }
        s
    }

    /// The direction of flight in the world frame (not normalised).
    pub fn direction(&self, ctx: &Context) -> (f64, f64) {
        let s = Self::sensors(ctx);
        let dot = |row: &[f64; 4]| row.iter().zip(&s).map(|(w, x)| w * x).sum::<f64>();
        let (fwd, left) = (dot(&self.gains[0]), dot(&self.gains[1]));
        let (c, sn) = (ctx.pose.heading.cos(), ctx.pose.heading.sin());
        (fwd * c - left * sn, fwd * sn + left * c)
    }
}

impl Policy for PotentialFieldPolicy {
    fn decide(&mut self, ctx: &Context) -> Point {
        let (vx, vy) = self.direction(ctx);
        step_along(ctx, &ctx.pose, vx, vy)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use surveil_world::{AgeMap, Grid, Pose};

    fn ctx<'a>(grid: &'a Grid, map: &'a AgeMap, pose: Pose) -> Context<'a> {
        Context {
            grid,
            map,
            now: 100,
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

    /// A UAV heading north (+y) in the middle of a 3×3 grid with only the
    /// south-west cell old: facing north, that cell is behind on the left,
    /// so it reads on sensor 1 alone, and the default weights fly toward it.
    #[test]
    fn quadrants_turn_with_the_heading() {
        let g = Grid::new(3, 3, 1.0);
        let mut last = vec![100; 9];
        last[g.id(0, 0) as usize] = 60;
        let map = AgeMap::from_last_seen(last);
        let pose = Pose {
            pos: g.centre(4),
            heading: FRAC_PI_2,
        };
        let c = ctx(&g, &map, pose);
        let s = PotentialFieldPolicy::sensors(&c);
        assert_eq!(s[0], 0.0);
        assert!((s[1] - 40.0 / 2.0).abs() < 1e-12);
        assert_eq!(s[2], 0.0);
        assert_eq!(s[3], 0.0);
        let to = PotentialFieldPolicy::new(DEFAULT_GAINS).decide(&c);
        let want = Point::new(1.5 - 0.1 * FRAC_1_SQRT_2, 1.5 - 0.1 * FRAC_1_SQRT_2);
        assert!(to.dist(want) < 1e-12, "{to:?}");
    }

    /// Gains that only look ahead fly straight on, whatever is behind.
    #[test]
    fn a_forward_only_map_ignores_cells_behind() {
        let g = Grid::new(3, 3, 1.0);
        let mut last = vec![100; 9];
        last[g.id(0, 1) as usize] = 0; // straight behind, very old
        let map = AgeMap::from_last_seen(last);
        let pose = Pose {
            pos: g.centre(4),
            heading: 0.0,
        };
        let w = [[1.0, 0.0, 0.0, 1.0], [0.0; 4]];
        let to = PotentialFieldPolicy::new(w).decide(&ctx(&g, &map, pose));
        // Nothing ahead reads: zero output, keep heading (east).
        assert!(to.dist(Point::new(1.6, 1.5)) < 1e-12);
    }
}
