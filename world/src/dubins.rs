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
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Pose after flying `t` along a circle of radius `r` to side `s`.
    fn arc_end(p: &Pose, s: f64, r: f64, a: f64) -> Pose {
        let c = circle_centre(p, s, r);
        let phi = p.heading - s * FRAC_PI_2 + s * a;
        Pose {
            pos: Point::new(c.x + r * phi.cos(), c.y + r * phi.sin()),
            heading: p.heading + s * a,
        }
    }

    /// Root of `g` on `[lo, hi]` by bisection (sign change assumed).
    fn bisect(g: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
        let glo = g(lo);
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            if (g(mid) > 0.0) == (glo > 0.0) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// Independent oracle: samples the first arc angle on a fine grid, in
    /// both directions, and finds by sign change + bisection every angle
    /// where (CS) the target comes dead ahead or (CC) the reverse circle
    /// passes through the target, then measures those paths by flying them.
    fn brute_force(from: &Pose, to: Point, r: f64) -> f64 {
        let n = 4000;
        let mut best = f64::INFINITY;
        for s in [1.0, -1.0] {
            let lateral = |a: f64| {
                let e = arc_end(from, s, r, a);
                let (sin, cos) = e.heading.sin_cos();
                cos * (to.y - e.pos.y) - sin * (to.x - e.pos.x)
            };
            let gap = |a: f64| {
                let e = arc_end(from, s, r, a);
                circle_centre(&e, -s, r).dist(to) - r
            };
            let ahead = |a: f64| {
                let e = arc_end(from, s, r, a);
                let (sin, cos) = e.heading.sin_cos();
                cos * (to.x - e.pos.x) + sin * (to.y - e.pos.y)
            };
            for i in 0..n {
                let (lo, hi) = (TAU * i as f64 / n as f64, TAU * (i + 1) as f64 / n as f64);
                if lateral(lo) == 0.0 || lateral(lo).signum() != lateral(hi).signum() {
                    let a = if lateral(lo) == 0.0 {
                        lo
                    } else {
                        bisect(lateral, lo, hi)
                    };
                    if ahead(a) >= 0.0 {
                        best = best.min(r * a + arc_end(from, s, r, a).pos.dist(to));
                    }
                }
                if gap(lo).signum() != gap(hi).signum() {
                    let a = bisect(gap, lo, hi);
                    let e = arc_end(from, s, r, a);
                    let c2 = circle_centre(&e, -s, r);
                    let b = (-s * (angle_of(c2, to) - angle_of(c2, e.pos))).rem_euclid(TAU);
                    best = best.min(r * (a + b));
                }
            }
        }
        best
    }

    #[test]
    fn straight_ahead_needs_no_turn() {
        let p = Pose::default();
        let path = shortest(&p, Point::new(10.0, 0.0), 2.0);
        assert_eq!(path.kind, Kind::TurnStraight);
        assert!(path.arc.abs() < 1e-9 && (path.length - 10.0).abs() < 1e-9);
    }

    /// Abeam at distance 2R the target sits on the left turn circle: half
    /// a turn (πR) reaches it, no shorter path exists.
    #[test]
    fn abeam_at_twice_the_radius_is_a_half_turn() {
        let r = 1.5;
        let p = Pose::default();
        let len = length(&p, Point::new(0.0, 2.0 * r), r);
        assert!((len - PI * r).abs() < 1e-9, "{len}");
    }

    /// A point just beside the UAV, inside its left turn circle, cannot be
    /// reached by turning left then straight: the path turns right first.
    #[test]
    fn target_inside_the_left_circle_starts_with_a_right_turn() {
        let p = Pose::default();
        let path = shortest(&p, Point::new(0.2, 0.5), 1.0);
        assert_eq!(path.kind, Kind::TurnTurn);
        assert_eq!(path.turn, -1.0);
        assert!((path.length - brute_force(&p, Point::new(0.2, 0.5), 1.0)).abs() < 1e-6);
    }

    fn pose_and_target() -> impl Strategy<Value = (Pose, Point, f64)> {
        (
            -10.0..10.0f64,
            -10.0..10.0f64,
            -PI..PI,
            -10.0..10.0f64,
            -10.0..10.0f64,
            0.2..5.0f64,
        )
            .prop_map(|(x, y, h, tx, ty, r)| {
                (
                    Pose {
                        pos: Point::new(x, y),
                        heading: h,
                    },
                    Point::new(tx, ty),
                    r,
                )
            })
    }

    proptest! {
        /// `length` is `shortest`'s length bit for bit, also on the turn
        /// circles, dead ahead and dead astern.
        #[test]
        fn length_is_the_shortest_paths_length((p, t, r) in pose_and_target(), k in 0u8..4) {
            let t = match k {
                0 => t,
                1 => {
                    // On the left turn circle, towards `t`.
                    let c = circle_centre(&p, 1.0, r);
                    let d = c.dist(t).max(1e-12);
                    Point::new(c.x + r * (t.x - c.x) / d, c.y + r * (t.y - c.y) / d)
                }
                2 => Point::new(p.pos.x + 3.0 * p.heading.cos(), p.pos.y + 3.0 * p.heading.sin()),
                _ => Point::new(p.pos.x - 3.0 * p.heading.cos(), p.pos.y - 3.0 * p.heading.sin()),
            };
            prop_assert_eq!(length(&p, t, r).to_bits(), shortest(&p, t, r).length.to_bits());
        }

        #[test]
        fn never_shorter_than_the_straight_line((p, t, r) in pose_and_target()) {
            prop_assert!(length(&p, t, r) >= p.pos.dist(t) - 1e-9);
        }

        #[test]
        fn matches_the_sampled_search((p, t, r) in pose_and_target()) {
            let got = length(&p, t, r);
            let want = brute_force(&p, t, r);
            prop_assert!((got - want).abs() <= 1e-6 * want.max(1.0), "closed form {got}, search {want}");
        }

        #[test]
        fn flying_the_path_ends_on_the_target((p, t, r) in pose_and_target()) {
            let end = end_of(&p, &shortest(&p, t, r), r);
            prop_assert!(end.dist(t) < 1e-6 * r.max(1.0), "ends {end:?}, target {t:?}");
        }
    }

    /// Where flying `path` from `p` ends.
    fn end_of(p: &Pose, path: &Path, r: f64) -> Point {
        let e = arc_end(
            p,
            if path.turn == 0.0 { 1.0 } else { path.turn },
            r,
            path.arc,
        );
        match path.kind {
            Kind::TurnStraight => {
                let (sin, cos) = e.heading.sin_cos();
                Point::new(e.pos.x + path.tail * cos, e.pos.y + path.tail * sin)
            }
            Kind::TurnTurn => arc_end(&e, -path.turn, r, path.tail).pos,
        }
    }

    /// The tolerances as their docs state them, on targets `ε·R` inside
    /// the left turn circle all round it: up to `1e-7·R` inside, paths end
    /// within `3e-7·R` of the target, and at `1e-8` and `1e-7` some take
    /// the on-circle path (ending off it by more than rounding); from
    /// `1e-6·R` every path ends on it.
    #[test]
    fn targets_just_inside_a_turn_circle_end_within_the_stated_tolerance() {
        let (p, r) = (Pose::default(), 2.0);
        let c = circle_centre(&p, 1.0, r);
        for (eps, tol) in [
            (1e-10, 3e-7),
            (1e-9, 3e-7),
            (1e-8, 3e-7),
            (1e-7, 3e-7),
            (1e-6, 1e-12),
        ] {
            let worst = (1..720)
                .map(|i| {
                    let a = TAU * i as f64 / 720.0 - FRAC_PI_2;
                    let t = Point::new(
                        c.x + r * (1.0 - eps) * a.cos(),
                        c.y + r * (1.0 - eps) * a.sin(),
                    );
                    end_of(&p, &shortest(&p, t, r), r).dist(t) / r
                })
                .fold(0.0, f64::max);
            assert!(worst <= tol, "{eps:e} inside: ends {worst:e}·R away");
            assert!(
                worst > 1e-9 || !(1e-8..=1e-7).contains(&eps),
                "{eps:e}: {worst:e}"
            );
        }
    }
}
