//! How far a UAV must fly to reach a cell. There are two distance models:
//! - [`euclidean`]: the straight-line distance (the paper's EDP);
//! - [`dubins`]: the minimum flyable length under a turn-radius limit,
//!   free final heading (the paper's ADP).

pub mod dubins;
pub mod euclidean;
pub mod flyable_bound;
pub mod span;

use serde::{Deserialize, Serialize};
use surveil_world::{Point, Pose};

/// Distance from a pose to a point, in length units. A model must never
/// return less than the straight-line distance (no flyable path is shorter):
/// the target policy's branch-and-bound relies on it.
pub trait Distance: Send {
    fn dist(&self, from: &Pose, to: Point) -> f64;
    /// Whether this is exactly the straight-line distance, so callers may
    /// compare squared distances instead.
    fn is_straight_line(&self) -> bool {
        false
    }
    /// The same model resolved for the searches' compiled loops, when it
    /// is one of [`Model`]'s (`None`: the caller scans every cell).
    fn model(&self) -> Option<Model> {
        None
    }
}

/// A distance model resolved once per decision, so the searches' hot
/// loops are compiled for it (no call through a `dyn Distance` per cell).
/// `dist` returns exactly what the [`Distance`] of the same model returns;
/// the bounds let a search skip cells from their straight-line distance.
pub trait Metric: Copy {
    /// True for the straight line (where nearest-peer distances are
    /// compared squared, as [`crate::policy::mrp`] always did).
    const STRAIGHT: bool;
    fn dist(&self, from: &Pose, to: Point) -> f64;
    /// At most `dist` to any point at least `straight` away in a line.
    fn lower(&self, straight: f64) -> f64;
    /// At least `dist` to any point at most `straight` away in a line.
    fn upper(&self, straight: f64) -> f64;
    /// At least `dist(from, q)` for every point `q` of `span`, at most
    /// `upper` of its farthest point in a line.
    fn upper_over(&self, from: &Pose, span: &span::Span) -> f64 {
        self.upper(span.max_dist(from.pos))
    }
    /// What [`Metric::dist`] needs of a pose, computed once for many
    /// points (nothing for the straight line).
    type Prepared: Copy;
    fn prepare(&self, from: &Pose) -> Self::Prepared;
    /// `dist(from, to)` bit for bit, from `prepare(from)` and
    /// `straight = from.pos.dist(to)`.
    fn dist_at(&self, from: &Self::Prepared, to: Point, straight: f64) -> f64;
}

/// The straight line, as [`euclidean::Euclidean`] measures it.
#[derive(Clone, Copy, Debug)]
pub struct Straight;

impl Metric for Straight {
    const STRAIGHT: bool = true;
    fn dist(&self, from: &Pose, to: Point) -> f64 {
        from.pos.dist(to)
    }
    fn lower(&self, straight: f64) -> f64 {
        straight
    }
    fn upper(&self, straight: f64) -> f64 {
        straight
    }
    type Prepared = ();
    fn prepare(&self, _from: &Pose) {}
    fn dist_at(&self, _from: &(), _to: Point, straight: f64) -> f64 {
        straight
    }
}

/// The flyable length, as [`dubins::Dubins`] measures it.
#[derive(Clone, Copy, Debug)]
pub struct Flyable {
    pub radius: f64,
}

impl Metric for Flyable {
    const STRAIGHT: bool = false;
    fn dist(&self, from: &Pose, to: Point) -> f64 {
        surveil_world::dubins::length(from, to, self.radius)
    }
    /// No flyable path is shorter than the line; the closed forms agree
    /// with that to 1e-9 (`never_shorter_than_the_straight_line`).
    fn lower(&self, straight: f64) -> f64 {
        straight - 1e-9 * (1.0 + straight)
    }
    /// Some turn-then-straight path always exists: at most a full turn
    /// (`2πR`) and then a straight leg of at most `d + R` (the target is at
    /// most `d + R` from the circle's centre), so `d + (2π + 1)·R` bounds
    /// the shortest.
    fn upper(&self, straight: f64) -> f64 {
        (straight + (std::f64::consts::TAU + 1.0) * self.radius) * (1.0 + 1e-9) + 1e-9
    }
    /// From the turn circles' place relative to the box
    /// ([`crate::distance::flyable_bound`]).
    fn upper_over(&self, from: &Pose, span: &span::Span) -> f64 {
        let generic = self.upper(span.max_dist(from.pos));
        flyable_bound::upper_over(from, span, self.radius, generic)
    }
    type Prepared = surveil_world::dubins::Prepared;
    fn prepare(&self, from: &Pose) -> Self::Prepared {
        surveil_world::dubins::Prepared::new(from, self.radius)
    }
    fn dist_at(&self, from: &Self::Prepared, to: Point, straight: f64) -> f64 {
        from.length_at(to, straight)
    }
}

/// The resolved model of a [`DistanceSpec`].
#[derive(Clone, Copy, Debug)]
pub enum Model {
    Straight(Straight),
    Flyable(Flyable),
}

/// The distance model a scenario chooses.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DistanceSpec {
    /// Straight-line distance (EDP).
    #[default]
    Euclidean,
    /// Dubins length with free final heading (ADP).
    Dubins {
        /// Minimum turn radius in length units. Left out, it is the
        /// vehicle's own, filled in by [`DistanceSpec::with_turn_radius`]
        /// from `MotionSpec::turn_radius` when the scenario is resolved.
        #[serde(default)]
        turn_radius: Option<f64>,
    },
}

impl DistanceSpec {
    /// Fills a missing Dubins radius with the vehicle's (`None`: a vehicle
    /// that turns on the spot, radius 0). An explicit radius is kept.
    pub fn with_turn_radius(self, vehicle: Option<f64>) -> Self {
        match self {
            DistanceSpec::Dubins { turn_radius: None } => DistanceSpec::Dubins {
                turn_radius: Some(vehicle.unwrap_or(0.0)),
            },
            other => other,
        }
    }

    /// A Dubins radius, if given, is a finite length of at most 1e9 (0 is
    /// the straight line).
    pub fn check(&self) -> surveil_world::check::Checked {
        match self {
            DistanceSpec::Dubins {
                turn_radius: Some(r),
            } => surveil_world::check::in_range("dubins.turn_radius", *r, 0.0, 1e9, ""),
            _ => Ok(()),
        }
    }

    /// The model to compile a search for (see [`DistanceSpec::build`] for
    /// the panic).
    pub fn model(&self) -> Model {
        match self {
            DistanceSpec::Euclidean => Model::Straight(Straight),
            DistanceSpec::Dubins { turn_radius } => Model::Flyable(Flyable {
                radius: turn_radius.expect(
                    "dubins distance without a turn radius: resolve it with DistanceSpec::with_turn_radius",
                ),
            }),
        }
    }

    /// # Panics
    /// On a Dubins spec whose radius was never resolved (see
    /// [`DistanceSpec::with_turn_radius`]): guessing one would silently
    /// turn the ADP into another policy.
    pub fn build(&self) -> Box<dyn Distance> {
        match self {
            DistanceSpec::Euclidean => Box::new(euclidean::Euclidean),
            DistanceSpec::Dubins { turn_radius } => Box::new(dubins::Dubins::new(turn_radius.expect(
                "dubins distance without a turn radius: resolve it with DistanceSpec::with_turn_radius",
            ))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vehicle_radius_fills_only_a_missing_one() {
        let open = DistanceSpec::Dubins { turn_radius: None };
        let r = |s: DistanceSpec| match s {
            DistanceSpec::Dubins { turn_radius } => turn_radius,
            DistanceSpec::Euclidean => None,
        };
        assert_eq!(r(open.clone().with_turn_radius(Some(5.0))), Some(5.0));
        assert_eq!(r(open.with_turn_radius(None)), Some(0.0));
        let fixed = DistanceSpec::Dubins {
            turn_radius: Some(2.0),
        };
        assert_eq!(r(fixed.with_turn_radius(Some(5.0))), Some(2.0));
        assert_eq!(
            DistanceSpec::Euclidean.with_turn_radius(Some(5.0)),
            DistanceSpec::Euclidean
        );
    }

    #[test]
    #[should_panic(expected = "without a turn radius")]
    fn unresolved_dubins_radius_is_refused() {
        DistanceSpec::Dubins { turn_radius: None }.build();
    }
}
