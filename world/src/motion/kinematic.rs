//! Kinematic motion: constant speed `V` per tick straight toward the
//! target, stopping on it when it is closer than `V` (the rest of the tick
//! is spent hovering there). The heading is the direction of the last
//! move; a UAV that does not move keeps its heading.

use super::Motion;
use crate::geometry::{Point, Pose, TimedPoint};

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

    fn advance(&mut self, target: Point, path: &mut Vec<TimedPoint>) {
        let from = self.pose.pos;
        path.push(TimedPoint::new(0.0, from));
        let d = from.dist(target);
        if d == 0.0 {
            path.push(TimedPoint::new(1.0, from));
            return;
        }
        self.pose.heading = from.bearing_to(target);
        if d < self.speed {
            // Arrives after d/V of the tick and hovers for the rest.
            path.push(TimedPoint::new(d / self.speed, target));
            self.pose.pos = target;
        } else if d == self.speed {
            self.pose.pos = target;
        } else {
            let k = self.speed / d;
            self.pose.pos = Point::new(
                from.x + k * (target.x - from.x),
                from.y + k * (target.y - from.y),
            );
        }
        path.push(TimedPoint::new(1.0, self.pose.pos));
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

    /// A target closer than `V` is reached at `d/V` of the tick, and the
    /// rest of the tick is spent on it: the sensor needs both instants.
    #[test]
    fn stopping_on_a_target_reports_when_and_hovers_to_the_end() {
        let mut m = Kinematic::new(Pose::default(), 2.0);
        let mut path = vec![];
        m.advance(Point::new(0.5, 0.0), &mut path);
        let at: Vec<f64> = path.iter().map(|p| p.at).collect();
        assert_eq!(at, vec![0.0, 0.25, 1.0]);
        assert_eq!(path[1].pos, path[2].pos);
        path.clear();
        m.advance(Point::new(0.5, 0.0), &mut path);
        assert_eq!(path.len(), 2);
        assert_eq!((path[0].at, path[1].at), (0.0, 1.0));
        assert_eq!(path[0].pos, path[1].pos);
    }
}
