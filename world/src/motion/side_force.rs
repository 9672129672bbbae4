//! The simplified model of paper §4: constant speed `V`, side force as the
//! only input,
//! `ẋ = V cos ψ`, `ẏ = V sin ψ`, `ψ̇ = F_y / (mV)`, `|F_y| ≤ F_ymax`,
//! so the turn radius is at least `R = mV² / F_ymax`.
//!
//! Within a sub-step the side force is constant, so the motion is an exact
//! circular arc or segment: nothing is integrated numerically. Two
//! controllers turn the commanded point into a side force:
//! - [`Controller::Pursuit`]: turn toward the target's bearing at the
//!   maximum rate until pointing at it, then fly straight. A naive
//!   baseline: a target inside its turn circle is orbited for ever, and
//!   under the target policy (which keeps choosing that cell) a run can
//!   lock into such an orbit;
//! - [`Controller::MinDistance`]: the paper's minimum-distance controller,
//!   flying the minimum-length free-final-heading path of
//!   [`crate::dubins`], re-planned at the start of every sub-step. The
//!   paper flies it under both the EDP and the ADP ("we follow the
//!   shortest path to the cell"), which is why it is the default.
//!
//! Past the target (reached within a tick) the vehicle holds its heading:
//! a fixed wing cannot stop, and the next command will turn it.

use super::Motion;
use crate::dubins::{self, Kind};
use crate::geometry::{Point, Pose, TimedPoint, wrap_angle};
use serde::{Deserialize, Serialize};

/// How the side-force vehicle chooses its turn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Controller {
    /// Turn toward the target at the maximum rate, then straight.
    Pursuit,
    /// Fly the minimum-length path with free final heading.
    #[default]
    MinDistance,
}

/// Largest arc angle between two reported path points, radians: the
/// chord then stays within `R·(1 − cos 0.1) ≈ 0.005 R` of the arc, far
/// below a sensor radius.
const MAX_ARC_PER_POINT: f64 = 0.2;

/// Arcs shorter than this (radians) are skipped: they are rounding left
/// over where one segment of a path ends and the next begins.
const ARC_EPS: f64 = 1e-9;

/// A vehicle under the side-force model.
pub struct SideForce {
    pose: Pose,
    /// Speed, length units per second.
    v: f64,
    /// Mass, kg (only `F_y = m·V·ψ̇` needs it).
    mass: f64,
    /// Maximum turn rate `F_ymax / (mV)`, rad/s.
    rate_max: f64,
    tick_seconds: f64,
    substeps: u32,
    controller: Controller,
    /// Largest |F_y| ever commanded, N (for tests and diagnostics).
    peak_side_force: f64,
    /// Seconds flown since the start of the current tick, to time the
    /// reported points.
    clock: f64,
}

impl SideForce {
    /// A vehicle at `start` flying `speed` length units per tick of
    /// `tick_seconds`, with `substeps` control updates per tick.
    pub fn new(
        start: Pose,
        speed: f64,
        mass: f64,
        f_ymax: f64,
        controller: Controller,
        tick_seconds: f64,
        substeps: u32,
    ) -> Self {
        let v = speed / tick_seconds;
        Self {
            pose: start,
            v,
            mass,
            rate_max: f_ymax / (mass * v),
            tick_seconds,
            substeps: substeps.max(1),
            controller,
            peak_side_force: 0.0,
            clock: 0.0,
        }
    }

    /// Minimum turn radius `V / ψ̇_max = mV² / F_ymax`.
    pub fn turn_radius(&self) -> f64 {
        self.v / self.rate_max
    }

    /// Maximum turn rate `F_ymax/(mV)`, rad/s.
    pub fn max_turn_rate(&self) -> f64 {
        self.rate_max
    }

    /// Largest side force commanded so far, N.
    pub fn peak_side_force(&self) -> f64 {
        self.peak_side_force
    }

    /// Flies for `t` seconds at turn rate `rate` (rad/s, not checked
    /// against the limit: the controllers never exceed it), appending the
    /// points along the way to `path`, timed as fractions of the tick since
    /// its start (capped at 1: [`Motion::advance`] ends every tick on 1).
    pub fn fly(&mut self, rate: f64, t: f64, path: &mut Vec<TimedPoint>) {
        if t <= 0.0 {
            return;
        }
        self.peak_side_force = self.peak_side_force.max((self.mass * self.v * rate).abs());
        let pieces = ((rate.abs() * t) / MAX_ARC_PER_POINT).ceil().max(1.0) as usize;
        let dt = t / pieces as f64;
        for _ in 0..pieces {
            let (x, y, psi) = (self.pose.pos.x, self.pose.pos.y, self.pose.heading);
            let psi1 = psi + rate * dt;
            self.pose.pos = if rate == 0.0 {
                Point::new(x + self.v * dt * psi.cos(), y + self.v * dt * psi.sin())
            } else {
                let k = self.v / rate;
                Point::new(
                    x + k * (psi1.sin() - psi.sin()),
                    y - k * (psi1.cos() - psi.cos()),
                )
            };
            self.pose.heading = wrap_angle(psi1);
            self.clock += dt;
            let at = (self.clock / self.tick_seconds).min(1.0);
            path.push(TimedPoint::new(at, self.pose.pos));
        }
    }

    /// One control sub-step of `h` seconds toward `target`.
    fn substep(&mut self, target: Point, h: f64, path: &mut Vec<TimedPoint>) {
        let mut left = h;
        let mut rate = 0.0;
        // A sub-step normally holds at most three segments (first arc,
        // second segment, straight on past the target); the bound only
        // guards against rounding ping-pong, after which the last command
        // is held.
        for _ in 0..8 {
            let (r, t) = match self.controller {
                Controller::Pursuit => self.pursuit_segment(target),
                Controller::MinDistance => self.min_distance_segment(target),
            };
            rate = r;
            let t = t.min(left);
            self.fly(rate, t, path);
            left -= t;
            if left <= 1e-12 {
                return;
            }
        }
        self.fly(rate, left, path);
    }

    /// (turn rate, duration) of the next pursuit segment.
    fn pursuit_segment(&self, target: Point) -> (f64, f64) {
        if self.pose.pos.dist(target) < 1e-9 {
            return (0.0, f64::INFINITY);
        }
        let err = wrap_angle(self.pose.pos.bearing_to(target) - self.pose.heading);
        if err.abs() < 1e-9 {
            return (0.0, self.pose.pos.dist(target) / self.v);
        }
        (self.rate_max * err.signum(), err.abs() / self.rate_max)
    }

    /// (turn rate, duration) of the next segment of the shortest path.
    fn min_distance_segment(&self, target: Point) -> (f64, f64) {
        let r = self.turn_radius();
        let p = dubins::shortest(&self.pose, target, r);
        if p.length < 1e-9 {
            return (0.0, f64::INFINITY);
        }
        if p.arc > ARC_EPS {
            return (self.rate_max * p.turn, p.arc / self.rate_max);
        }
        match p.kind {
            Kind::TurnStraight => (0.0, p.tail / self.v),
            Kind::TurnTurn => (-self.rate_max * p.turn, p.tail / self.rate_max),
        }
    }
}

impl Motion for SideForce {
    fn pose(&self) -> Pose {
        self.pose
    }

    /// The points are exact positions at exact instants; an arc is
    /// reported every [`MAX_ARC_PER_POINT`] and the sensor takes the chord
    /// between points (flown at uniform speed). The sub-steps' rounding
    /// remainders (at most 1e-12 s each) are folded into the last point,
    /// which is put at the tick's end.
    fn advance(&mut self, target: Point, path: &mut Vec<TimedPoint>) {
        self.clock = 0.0;
        let first = path.len();
        path.push(TimedPoint::new(0.0, self.pose.pos));
        let h = self.tick_seconds / self.substeps as f64;
        for _ in 0..self.substeps {
            self.substep(target, h, path);
        }
        if path.len() == first + 1 {
            path.push(TimedPoint::new(1.0, self.pose.pos));
        }
        if let Some(last) = path.last_mut() {
            last.at = 1.0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::dist_point_segment;
    use proptest::prelude::*;

    /// Table 2's UAV at F_ymax = 5 N: 1 kg, 5 m/s, R = 5 m.
    fn table_two(controller: Controller, start: Pose) -> SideForce {
        SideForce::new(start, 5.0, 1.0, 5.0, controller, 1.0, 20)
    }

    fn min_dist_to(path: &[TimedPoint], t: Point) -> f64 {
        path.windows(2)
            .map(|w| dist_point_segment(t, w[0].pos, w[1].pos))
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn constant_full_turn_is_a_circle_of_the_minimum_radius() {
        let mut m = table_two(Controller::Pursuit, Pose::default());
        assert!((m.turn_radius() - 5.0).abs() < 1e-12);
        let mut path = vec![];
        // A full circle takes 2πR/V = 2π s.
        m.fly(m.rate_max, std::f64::consts::TAU, &mut path);
        let centre = Point::new(0.0, 5.0);
        for p in &path {
            assert!((p.pos.dist(centre) - 5.0).abs() < 1e-9);
        }
        assert!(m.pose().pos.dist(Point::default()) < 1e-9);
        assert!((m.peak_side_force() - 5.0).abs() < 1e-12);
    }

    #[test]
    fn speed_is_constant_along_the_reported_path() {
        let mut m = table_two(Controller::MinDistance, Pose::default());
        let mut path = vec![];
        m.advance(Point::new(-20.0, 3.0), &mut path);
        let flown: f64 = path.windows(2).map(|w| w[0].pos.dist(w[1].pos)).sum();
        // Chords of arcs are a little shorter than the arcs (≤ 0.2 %).
        assert!(flown <= 5.0 + 1e-9 && flown > 5.0 * 0.998, "{flown}");
        // Timed from 0 to 1 at the constant speed: each chord's length
        // over its duration is V, up to the chord/arc ratio.
        assert_eq!((path[0].at, path.last().unwrap().at), (0.0, 1.0));
        for w in path.windows(2) {
            let dt = w[1].at - w[0].at;
            assert!(dt >= 0.0);
            if dt > 1e-9 {
                let v = w[0].pos.dist(w[1].pos) / dt;
                assert!(v <= 5.0 + 1e-6 && v > 5.0 * 0.998, "speed {v}");
            }
        }
    }

    proptest! {
        /// The minimum-distance controller reaches any target within the
        /// length of its own shortest path (plus one sub-step of slack),
        /// never commanding more than F_ymax.
        #[test]
        fn min_distance_reaches_targets_within_the_limit(
            tx in -30.0..30.0f64, ty in -30.0..30.0f64, h in -3.2..3.2f64,
        ) {
            let start = Pose { pos: Point::default(), heading: h };
            let target = Point::new(tx, ty);
            let mut m = table_two(Controller::MinDistance, start);
            let budget = dubins::length(&start, target, m.turn_radius()) / 5.0;
            let mut path = vec![];
            for _ in 0..(budget.ceil() as usize + 1) {
                m.advance(target, &mut path);
            }
            prop_assert!(min_dist_to(&path, target) < 1e-3, "missed by {}", min_dist_to(&path, target));
            prop_assert!(m.peak_side_force() <= 5.0 + 1e-12);
        }

        /// Pursuit reaches targets outside both turn circles, also within
        /// the limit.
        #[test]
        fn pursuit_reaches_targets_outside_the_turn_circles(
            tx in -30.0..30.0f64, ty in -30.0..30.0f64, h in -3.2..3.2f64,
        ) {
            let start = Pose { pos: Point::default(), heading: h };
            let target = Point::new(tx, ty);
            let mut m = table_two(Controller::Pursuit, start);
            let r = m.turn_radius();
            prop_assume!(dubins::circle_centre(&start, 1.0, r).dist(target) > 1.01 * r);
            prop_assume!(dubins::circle_centre(&start, -1.0, r).dist(target) > 1.01 * r);
            let mut path = vec![];
            for _ in 0..40 {
                m.advance(target, &mut path);
            }
            prop_assert!(min_dist_to(&path, target) < 1e-3);
            prop_assert!(m.peak_side_force() <= 5.0 + 1e-12);
        }
    }

    /// The minimum-distance controller flies the shortest path, so it
    /// arrives no later than pursuit, here in a case where pursuit must
    /// loop: a target close beside the UAV.
    #[test]
    fn min_distance_beats_pursuit_to_a_target_beside_the_uav() {
        let target = Point::new(2.0, 4.0);
        let arrival = |c| {
            let mut m = table_two(c, Pose::default());
            let mut path = vec![];
            for k in 0..60 {
                m.advance(target, &mut path);
                if min_dist_to(&path, target) < 1e-3 {
                    return k;
                }
            }
            usize::MAX
        };
        let (md, pu) = (
            arrival(Controller::MinDistance),
            arrival(Controller::Pursuit),
        );
        assert!(md < pu, "min-distance {md} ticks, pursuit {pu}");
    }
}
