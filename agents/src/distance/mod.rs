//! How far a UAV must fly to reach a cell. There is one distance model so far:
//! - [`euclidean`]: the straight-line distance (the paper's EDP).

pub mod euclidean;

use serde::{Deserialize, Serialize};
use surveil_world::{Point, Pose};

/// Distance from a pose to a point, in length units. A model must never
/// return less than the straight-line distance (no flyable path is shorter):
/// the target policy's branch-and-bound relies on it.
pub trait Distance: Send {
    fn dist(&self, from: &Pose, to: Point) -> f64;
}

/// The distance model a scenario chooses.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DistanceSpec {
    /// Straight-line distance (EDP).
    #[default]
    Euclidean,
}

impl DistanceSpec {
    pub fn build(&self) -> Box<dyn Distance> {
        match self {
            DistanceSpec::Euclidean => Box::new(euclidean::Euclidean),
        }
    }
}
