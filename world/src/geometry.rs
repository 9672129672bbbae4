//! Plane geometry shared by the world and the agents: points, poses, angles.

use serde::{Deserialize, Serialize};

/// A point of the target area, in the scenario's length unit.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct Point {
    pub x: f64,
    pub y: f64,
}

impl Point {
    pub const fn new(x: f64, y: f64) -> Self {
        Self { x, y }
    }

    pub fn dist(self, other: Point) -> f64 {
        (self.x - other.x).hypot(self.y - other.y)
    }

    pub fn dist2(self, other: Point) -> f64 {
        let (dx, dy) = (self.x - other.x, self.y - other.y);
        dx * dx + dy * dy
    }

    /// Bearing from `self` to `other`, radians in (-π, π], 0 along +x.
    pub fn bearing_to(self, other: Point) -> f64 {
        (other.y - self.y).atan2(other.x - self.x)
    }
}

/// Where a UAV is and which way it points.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose {
    pub pos: Point,
    /// Heading ψ in radians, 0 along +x, counter-clockwise positive.
    pub heading: f64,
}

/// A position at an instant of a tick, as motion models report their
/// flight: `at` is the fraction of the tick elapsed (0 = its start, 1 = its
/// end). Between two consecutive timed points a vehicle is taken to fly
/// the straight segment at uniform speed, which is what lets the sensor
/// measure how long it stayed in a cell.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct TimedPoint {
    pub at: f64,
    pub pos: Point,
}

impl TimedPoint {
    pub const fn new(at: f64, pos: Point) -> Self {
        Self { at, pos }
    }
}

/// Wraps an angle into (-π, π].
pub fn wrap_angle(a: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    let mut r = a.rem_euclid(two_pi);
    if r > std::f64::consts::PI {
        r -= two_pi;
    }
    r
}

/// Distance from `p` to the segment `a`–`b`.
pub fn dist_point_segment(p: Point, a: Point, b: Point) -> f64 {
    let (abx, aby) = (b.x - a.x, b.y - a.y);
    let len2 = abx * abx + aby * aby;
    if len2 == 0.0 {
        return p.dist(a);
    }
    let t = (((p.x - a.x) * abx + (p.y - a.y) * aby) / len2).clamp(0.0, 1.0);
    p.dist(Point::new(a.x + t * abx, a.y + t * aby))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_angle_stays_in_half_open_range() {
        for k in -20..20 {
            let a = wrap_angle(k as f64 * 0.7);
            assert!(a > -std::f64::consts::PI - 1e-12 && a <= std::f64::consts::PI + 1e-12);
        }
        assert!((wrap_angle(3.0 * std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
    }

    #[test]
    fn segment_distance_clamps_to_endpoints() {
        let a = Point::new(0.0, 0.0);
        let b = Point::new(1.0, 0.0);
        assert_eq!(dist_point_segment(Point::new(0.5, 2.0), a, b), 2.0);
        assert_eq!(dist_point_segment(Point::new(-3.0, 4.0), a, b), 5.0);
    }
}
