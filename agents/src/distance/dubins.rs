//! Flyable distance under a turn-radius limit: the length of the
//! minimum-length path with free final heading (Dubins after Erzberger &
//! Lee, zero turn radius at the target). This is the paper's Actual
//! Distance Policy (ADP): the vehicle flies that very path under the
//! minimum-distance controller, so the distance the policy weighs is the
//! distance it will fly. The geometry (CS and CC paths) lives in
//! [`surveil_world::dubins`], shared with that controller.

use super::Distance;
use surveil_world::{Point, Pose};

/// Dubins distance for a vehicle of minimum turn radius `radius`.
#[derive(Clone, Copy, Debug)]
pub struct Dubins {
    radius: f64,
}

impl Dubins {
    /// `radius` in length units; 0 gives the Euclidean distance.
    pub fn new(radius: f64) -> Self {
        assert!(
            radius >= 0.0 && radius.is_finite(),
            "turn radius must be finite and non-negative, got {radius}"
        );
        Self { radius }
    }

    pub fn radius(&self) -> f64 {
        self.radius
    }
}

impl Distance for Dubins {
    fn dist(&self, from: &Pose, to: Point) -> f64 {
        surveil_world::dubins::length(from, to, self.radius)
    }

    fn model(&self) -> Option<super::Model> {
        Some(super::Model::Flyable(super::Flyable {
            radius: self.radius,
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use std::f64::consts::PI;

    #[test]
    fn zero_radius_is_euclidean() {
        let from = Pose {
            pos: Point::new(1.0, 2.0),
            heading: 2.5,
        };
        let to = Point::new(-3.0, 0.5);
        assert!((Dubins::new(0.0).dist(&from, to) - from.pos.dist(to)).abs() < 1e-12);
    }

    /// A cell dead astern costs a turn-around, a cell dead ahead nothing
    /// extra: the EDP would rate both alike.
    #[test]
    fn a_cell_behind_costs_more_than_one_ahead() {
        let d = Dubins::new(5.0);
        let from = Pose::default();
        let ahead = d.dist(&from, Point::new(10.0, 0.0));
        let behind = d.dist(&from, Point::new(-10.0, 0.0));
        assert!((ahead - 10.0).abs() < 1e-9);
        assert!(behind > ahead + 5.0, "{behind}");
    }

    proptest! {
        #[test]
        fn never_below_euclidean_and_grows_with_radius(
            x in -20.0..20.0f64, y in -20.0..20.0f64, h in -PI..PI,
            tx in -20.0..20.0f64, ty in -20.0..20.0f64, r in 0.1..6.0f64,
        ) {
            let from = Pose { pos: Point::new(x, y), heading: h };
            let to = Point::new(tx, ty);
            let small = Dubins::new(r).dist(&from, to);
            prop_assert!(small >= from.pos.dist(to) - 1e-9);
            // A vehicle that can turn tighter can fly every path of one
            // that cannot, so its shortest path is no longer.
            prop_assert!(Dubins::new(2.0 * r).dist(&from, to) >= small - 1e-9);
        }
    }
}
