//! Minimum-length paths from a pose to a point with free final heading,
//! for a vehicle at constant speed whose turn radius is at least `R`
//! (paper §4, "Minimum Length Trajectory Control").
//!
//! The paper takes Erzberger & Lee's pose-to-pose Dubins paths and lets
//! the turn radius at the target go to zero. What remains are two
//! families (Bui, Souères, Boissonnat & Laumond, 1994):
//! - **CS**: turn at the minimum radius until the target is dead ahead,
//!   then fly straight to it;
//! - **CC**: turn one way, then the other way along a circle through the
//!   target. This is the only way to reach a target lying inside the turn
//!   circle on its own side without a long loop, and it can also beat CS
//!   just outside that circle.
//!
//! [`shortest`] computes both families in closed form (tangent lengths and
//! circle–circle intersections) and returns the shorter; the tests check
//! it against an independent sampled search. The geometry lives in the
//! world because the minimum-distance controller flies these paths; the
//! agents' Actual Distance Policy uses the same function for its lengths.

use crate::geometry::{Point, Pose};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Arcs closer than this to a full turn (radians) are taken as no turn:
/// after flying a tangent the target is dead ahead up to rounding, and
/// rounding must not schedule a 360° loop. The lateral error this allows
/// at distance `d` is `1e-7·d`. A CC path's first arc snapped so ends
/// within `3e-7·R` of its target (the second circle moves by at most
/// `2R·1e-7`): this, not [`ON_CIRCLE_EPS`], is what lets a target up to
/// about `1e-7·R` inside a turn circle take the on-circle path (shorter
/// than the exact one, which loops), how far depending on where on the
/// circle it lies; from `1e-6·R` inside every path ends on its target.
const FULL_TURN_EPS: f64 = 1e-7;

/// A target this close (relative to `R`) inside a turn circle counts as on
/// it for that circle's own paths (CS, and CC turning that way first). A
/// vehicle flying the last arc of a path keeps its target on the circle
/// only up to rounding, and a target rounded inside would make every
/// short path infeasible and send the vehicle round a long loop. The
/// CC paths of the other side reach such targets through
/// [`FULL_TURN_EPS`], which allows more (see there).
const ON_CIRCLE_EPS: f64 = 1e-9;

/// The two families of minimum-length free-final-heading paths.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Arc, then straight (`tail` is the straight length).
    TurnStraight,
    /// Arc, then an arc the other way ending on the target (`tail` is the
    /// second arc's angle in radians).
    TurnTurn,
}

/// A minimum-length path, as the controller flies it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Path {
    pub kind: Kind,
    /// Direction of the first arc: `+1` left (counter-clockwise), `-1`
    /// right; `0` when the path has no first arc.
    pub turn: f64,
    /// Angle of the first arc, radians in `[0, 2π)`.
    pub arc: f64,
    /// Straight length (`TurnStraight`) or second arc angle (`TurnTurn`).
    pub tail: f64,
    /// Total length.
    pub length: f64,
}

/// Centre of the turn circle on side `s` (`+1` left, `-1` right).
pub fn circle_centre(from: &Pose, s: f64, r: f64) -> Point {
    let (sin, cos) = from.heading.sin_cos();
    Point::new(from.pos.x - s * r * sin, from.pos.y + s * r * cos)
}

fn angle_of(from: Point, to: Point) -> f64 {
    (to.y - from.y).atan2(to.x - from.x)
}

/// Signed angle `s·(to − from)` wrapped into `[0, 2π)`, near-full turns
/// taken as zero.
fn arc_angle(s: f64, from: f64, to: f64) -> f64 {
    let a = (s * (to - from)).rem_euclid(TAU);
    if a > TAU - FULL_TURN_EPS { 0.0 } else { a }
}

/// The CS path turning to side `s`; `None` when the target lies inside
/// that turn circle.
pub fn turn_straight(from: &Pose, to: Point, s: f64, r: f64) -> Option<Path> {
    let c = circle_centre(from, s, r);
    let d = c.dist(to);
    if d < r * (1.0 - ON_CIRCLE_EPS) {
        return None;
    }
    let straight = (d * d - r * r).max(0.0).sqrt();
    // Leaving point: the tangent through the target, in the direction of
    // travel, touches the circle at angle θ − s·atan2(L, R) about c.
    let leave = angle_of(c, to) - s * straight.atan2(r);
    let start = from.heading - s * FRAC_PI_2;
    let arc = arc_angle(s, start, leave);
    Some(Path {
        kind: Kind::TurnStraight,
        turn: if arc == 0.0 { 0.0 } else { s },
        arc,
        tail: straight,
        length: r * arc + straight,
    })
}

/// The CC paths whose first arc turns to side `s`: the second circle is
/// tangent to the first where the first arc ends and must pass through the
/// target, so its centre lies at `2R` from the first centre and at `R`
/// from the target (up to two solutions).
pub fn turn_turn(from: &Pose, to: Point, s: f64, r: f64) -> impl Iterator<Item = Path> {
    let c1 = circle_centre(from, s, r);
    let start = from.heading - s * FRAC_PI_2;
    turn_turn_on(c1, start, to, s, r)
}

/// [`turn_turn`] from the first circle's centre `c1` and the pose's angle
/// `start` about it.
fn turn_turn_on(c1: Point, start: f64, to: Point, s: f64, r: f64) -> impl Iterator<Item = Path> {
    let d1 = c1.dist(to);
    // At most two solutions, kept on the stack: this runs for every cell
    // and peer of a flyable-distance decision.
    let (solutions, count) = if d1 < r * (1.0 - ON_CIRCLE_EPS) || d1 > 3.0 * r {
        ([0.0; 2], 0)
    } else {
        let cos_delta = ((3.0 * r * r + d1 * d1) / (4.0 * r * d1)).clamp(-1.0, 1.0);
        let delta = cos_delta.acos();
        let theta = angle_of(c1, to);
        ([theta - delta, theta + delta], 2)
    };
    solutions.into_iter().take(count).map(move |phi| {
        let arc = arc_angle(s, start, phi);
        let c2 = Point::new(c1.x + 2.0 * r * phi.cos(), c1.y + 2.0 * r * phi.sin());
        let second = arc_angle(-s, phi + PI, angle_of(c2, to));
        Path {
            kind: Kind::TurnTurn,
            turn: s,
            arc,
            tail: second,
            length: r * (arc + second),
        }
    })
}

/// The minimum-length path from `from` to `to` with free final heading and
/// minimum turn radius `r` (`r = 0`: the straight line).
pub fn shortest(from: &Pose, to: Point, r: f64) -> Path {
    let straight = from.pos.dist(to);
    if r <= 0.0 || straight == 0.0 {
        return Path {
            kind: Kind::TurnStraight,
            turn: 0.0,
            arc: 0.0,
            tail: straight,
            length: straight,
        };
    }
    let mut best: Option<Path> = None;
    let mut offer = |p: Path| {
        if best.is_none_or(|b| p.length < b.length) {
            best = Some(p);
        }
    };
    for s in [1.0, -1.0] {
        if let Some(p) = turn_straight(from, to, s, r) {
            offer(p);
        }
        turn_turn(from, to, s, r).for_each(&mut offer);
    }
    // A target is always outside at least one of the two tangent circles
    // (their interiors are disjoint), so some CS path exists.
    best.expect("one turn circle always leaves the target outside")
}

/// Length of [`shortest`], bit for bit, computed with less work: the
/// minimum of the same candidate lengths, each by the same arithmetic,
/// taken on the target's side first, skipping a turn-then-straight
/// candidate whose straight leg alone already reaches the minimum (its
/// length `r·arc + leg` cannot be below `leg`). The minimum of a set does
/// not depend on the order it is taken in. The distance policies call
/// this for every cell and peer; the controller flies [`shortest`].
pub fn length(from: &Pose, to: Point, r: f64) -> f64 {
    Prepared::new(from, r).length(to)
}

/// A pose's turn circles, computed once for the lengths to many points
/// ([`length`] is `Prepared::new(from, r).length(to)`).
#[derive(Clone, Copy, Debug)]
pub struct Prepared {
    pos: Point,
    sin: f64,
    cos: f64,
    r: f64,
    /// Per side `[+1, −1]`: the circle's centre and the pose's angle
    /// about it.
    centre: [Point; 2],
    start: [f64; 2],
}

impl Prepared {
    pub fn new(from: &Pose, r: f64) -> Self {
        // What `circle_centre` computes, with one `sin_cos` for both sides.
        let (sin, cos) = from.heading.sin_cos();
        let side = |s: f64| Point::new(from.pos.x - s * r * sin, from.pos.y + s * r * cos);
        Prepared {
            pos: from.pos,
            sin,
            cos,
            r,
            centre: [side(1.0), side(-1.0)],
            start: [from.heading - FRAC_PI_2, from.heading + FRAC_PI_2],
        }
    }

    /// [`length`] to `to`.
    pub fn length(&self, to: Point) -> f64 {
        self.length_at(to, self.pos.dist(to))
    }

    /// [`length`] to `to`, given `straight = from.pos.dist(to)` (which the
    /// caller has often computed already).
    pub fn length_at(&self, to: Point, straight: f64) -> f64 {
        let (r, sin, cos) = (self.r, self.sin, self.cos);
        if r <= 0.0 || straight == 0.0 {
            return straight;
        }
        let left = cos * (to.y - self.pos.y) - sin * (to.x - self.pos.x) >= 0.0;
        let sides = if left { [0, 1] } else { [1, 0] };
        let mut best = f64::INFINITY;
        for i in sides {
            let s = if i == 0 { 1.0 } else { -1.0 };
            let c = self.centre[i];
            let d = c.dist(to);
            if d < r * (1.0 - ON_CIRCLE_EPS) {
                continue; // no CS and no CC path on this side
            }
            let leg = (d * d - r * r).max(0.0).sqrt();
            if leg < best {
                let leave = angle_of(c, to) - s * leg.atan2(r);
                best = best.min(r * arc_angle(s, self.start[i], leave) + leg);
            }
            if d <= 3.0 * r {
                for p in turn_turn_on(c, self.start[i], to, s, r) {
                    best = best.min(p.length);
                }
            }
        }
        best
    }
}

#[cfg(test)]
#[path = "dubins_tests.rs"]
mod tests;
