//! How a UAV moves during one tick. There is one motion model so far:
//! - [`kinematic`]: constant speed straight toward the target, no turn limit.
//!
//! A model owns the state of one vehicle; the world holds one per UAV and
//! asks it to fly one tick toward the point the agent commanded.

pub mod kinematic;

use crate::geometry::{Point, Pose};
use serde::{Deserialize, Serialize};

/// One vehicle's motion over ticks.
pub trait Motion: Send {
    /// Current pose.
    fn pose(&self) -> Pose;
    /// Flies one tick toward `target`, appending to `path` the positions
    /// along the way (the first is the start, the last the end) so the
    /// sensor can sweep the flown path.
    fn advance(&mut self, target: Point, path: &mut Vec<Point>);
}

/// The motion model a scenario chooses, with its parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "model", rename_all = "kebab-case", deny_unknown_fields)]
pub enum MotionSpec {
    /// Straight at constant speed toward the target, any turn allowed.
    #[default]
    Kinematic,
}

impl MotionSpec {
    /// Builds the model for one vehicle starting at `start`, flying at
    /// `speed` length units per tick.
    pub fn build(&self, start: Pose, speed: f64) -> Box<dyn Motion> {
        match self {
            MotionSpec::Kinematic => Box::new(kinematic::Kinematic::new(start, speed)),
        }
    }
}
