//! Straight-line distance, ignoring heading: the Euclidean Distance Policy
//! (EDP) of the paper.

use super::Distance;
use surveil_world::{Point, Pose};

#[derive(Clone, Copy, Debug, Default)]
pub struct Euclidean;

impl Distance for Euclidean {
    fn dist(&self, from: &Pose, to: Point) -> f64 {
        from.pos.dist(to)
    }

    fn is_straight_line(&self) -> bool {
        true
    }

    fn model(&self) -> Option<super::Model> {
        Some(super::Model::Straight(super::Straight))
    }
}
