//! Kinematic motion: constant speed `V` per tick straight toward the
//! target, stopping on it when it is closer than `V` (the rest of the tick
//! is spent hovering there). The heading is the direction of the last
//! move; a UAV that does not move keeps its heading.

use super::Motion;
use crate::geometry::{Point, Pose};

pub struct Kinematic {
    pose: Pose,
    speed: f64,
}

impl Kinematic {
    pub fn new(start: Pose, speed: f64) -> Self {
        Self { pose: start, speed }
    }
}

impl Motion for Kinematic {
    fn pose(&self) -> Pose {
        self.pose
    }

    fn advance(&mut self, target: Point, path: &mut Vec<Point>) {
        let from = self.pose.pos;
        path.push(from);
        let d = from.dist(target);
        if d == 0.0 {
            return;
        }
        self.pose.heading = from.bearing_to(target);
        self.pose.pos = if d <= self.speed {
            target
        } else {
            let k = self.speed / d;
            Point::new(
                from.x + k * (target.x - from.x),
                from.y + k * (target.y - from.y),
            )
        };
        path.push(self.pose.pos);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moves_at_speed_and_stops_on_target() {
        let mut m = Kinematic::new(Pose::default(), 1.0);
        let mut path = vec![];
        m.advance(Point::new(3.0, 4.0), &mut path);
        assert!((m.pose().pos.dist(Point::new(0.6, 0.8))) < 1e-12);
        for _ in 0..10 {
            m.advance(Point::new(3.0, 4.0), &mut path);
        }
        assert_eq!(m.pose().pos, Point::new(3.0, 4.0));
        assert!((m.pose().heading - 4f64.atan2(3.0)).abs() < 1e-12);
    }
}
