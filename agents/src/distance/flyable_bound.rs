//! An upper bound on the flyable length (free final heading, turn radius
//! `R`; [`surveil_world::dubins`]) from one pose to every point of a box,
//! from the pose's heading and the box's place, much tighter than the
//! pose-free `d + (2π + 1)·R` of [`crate::distance::Flyable::upper`].
//!
//! **Why it holds.** The shortest path is never longer than the turn-then-
//! straight (CS) path on either turn circle that leaves the point outside.
//! For circle `s` (centre `c`) and a point `q` at `ρ = |cq| ≥ R`, the CS
//! path is `R·arc + √(ρ² − R²)` with
//! `arc = (s·(bearing(c, q) − start) − atan2(√(ρ² − R²), R)) mod 2π`
//! (`start` the pose's angle about `c`). Over a box that stays outside the
//! circle, the bearing from `c` spans an interval narrower than π (ends
//! at two corners) and `ρ` lies between the box's least and greatest
//! distance from `c`, so the unreduced angle lies in an interval of width
//! below 3π/2: where that interval does not cross a multiple of 2π, `arc`
//! is at most its upper end; otherwise at most 2π. A box whose interval
//! crosses for both circles (one straddling the heading line ahead, say)
//! is split once into quarters, each bounded alone. Rounding is covered by
//! margins of 1e-9 (angles, relative lengths), far beyond the few ulps of
//! the closed forms.

use super::span::Span;
use std::f64::consts::{FRAC_PI_2, PI, TAU};
use surveil_world::dubins::circle_centre;
use surveil_world::{Point, Pose};

/// Margin on angles (radians) and on lengths (relative, and absolute).
const EPS: f64 = 1e-9;

/// At least the flyable length from `from` to every point of `span`, and
/// never above `generic` (the caller's pose-free bound).
pub fn upper_over(from: &Pose, span: &Span, r: f64, generic: f64) -> f64 {
    if r <= 0.0 {
        return generic;
    }
    let whole = circles_bound(from, span, r);
    if whole.is_finite() {
        return whole.min(generic);
    }
    // Neither circle bounds the whole box: bound each quarter alone.
    let mid = Point::new(0.5 * (span.lo.x + span.hi.x), 0.5 * (span.lo.y + span.hi.y));
    let quarters = [
        Span {
            lo: span.lo,
            hi: mid,
        },
        Span {
            lo: Point::new(mid.x, span.lo.y),
            hi: Point::new(span.hi.x, mid.y),
        },
        Span {
            lo: Point::new(span.lo.x, mid.y),
            hi: Point::new(mid.x, span.hi.y),
        },
        Span {
            lo: mid,
            hi: span.hi,
        },
    ];
    let mut worst: f64 = 0.0;
    for q in &quarters {
        worst = worst.max(circles_bound(from, q, r));
        if worst >= generic {
            return generic;
        }
    }
    worst
}

/// The better of the two circles' CS bounds over the box, or ∞ when
/// neither bounds it below a full turn.
fn circles_bound(from: &Pose, span: &Span, r: f64) -> f64 {
    [1.0, -1.0]
        .into_iter()
        .map(|s| cs_bound(from, span, s, r))
        .fold(f64::INFINITY, f64::min)
}

/// At least the CS length on circle `s` to every point of the box; ∞ when
/// the box reaches into the circle or its arcs may wrap past a full turn.
fn cs_bound(from: &Pose, span: &Span, s: f64, r: f64) -> f64 {
    let c = circle_centre(from, s, r);
    let near = span.min_dist(c);
    if near < r * (1.0 + 1e-6) {
        return f64::INFINITY;
    }
    let far = span.max_dist(c);
    let tail_max = (far * far - r * r).sqrt();
    let tail_min = (near * near - r * r).max(0.0).sqrt();
    // Bearings from `c` relative to the bearing of the box's middle.
    let mid = Point::new(0.5 * (span.lo.x + span.hi.x), 0.5 * (span.lo.y + span.hi.y));
    let a_mid = angle(c, mid);
    let (mut rel_lo, mut rel_hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for q in span.corners() {
        let rel = wrap_pi(angle(c, q) - a_mid);
        rel_lo = rel_lo.min(rel);
        rel_hi = rel_hi.max(rel);
    }
    let start = from.heading - s * FRAC_PI_2;
    // s·(bearing − start) over the box.
    let (b_lo, b_hi) = if s > 0.0 {
        (a_mid + rel_lo - start, a_mid + rel_hi - start)
    } else {
        (start - a_mid - rel_hi, start - a_mid - rel_lo)
    };
    let lo = b_lo - tail_max.atan2(r) - EPS;
    let hi = b_hi - tail_min.atan2(r) + EPS;
    let lo_wrapped = lo.rem_euclid(TAU);
    let arc_max = lo_wrapped + (hi - lo);
    if arc_max >= TAU {
        return f64::INFINITY;
    }
    (r * arc_max + tail_max) * (1.0 + EPS) + EPS
}

fn angle(from: Point, to: Point) -> f64 {
    (to.y - from.y).atan2(to.x - from.x)
}

/// `a` in `(−π, π]`.
fn wrap_pi(a: f64) -> f64 {
    let w = a.rem_euclid(TAU);
    if w > PI { w - TAU } else { w }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::distance::{Flyable, Metric};
    use proptest::prelude::*;
    use surveil_world::dubins::length;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(400))]

        /// The bound is at least the flyable length to every point of a
        /// fine lattice of random boxes (ahead, behind, beside, touching
        /// the turn circles, straddling the heading line), and never above
        /// the pose-free bound.
        #[test]
        fn bounds_every_point_of_the_box(
            px in -10.0..10.0f64, py in -10.0..10.0f64, h in -4.0..4.0f64,
            x in -12.0..12.0f64, y in -12.0..12.0f64, w in 0.0..8.0f64, hh in 0.0..8.0f64,
            r in 0.05..4.0f64,
        ) {
            let from = Pose { pos: Point::new(px, py), heading: h };
            let span = Span { lo: Point::new(x, y), hi: Point::new(x + w, y + hh) };
            let m = Flyable { radius: r };
            let generic = m.upper(span.max_dist(from.pos));
            let b = upper_over(&from, &span, r, generic);
            prop_assert!(b <= generic);
            let n = 12;
            for i in 0..=n {
                for j in 0..=n {
                    let q = Point::new(x + w * i as f64 / n as f64, y + hh * j as f64 / n as f64);
                    let d = length(&from, q, r);
                    prop_assert!(d <= b, "length {d} > bound {b} at {q:?}");
                }
            }
        }
    }

    /// Far ahead the bound is within a fraction of a radius of the line's
    /// farthest point, where the pose-free bound adds 7.3 radii.
    #[test]
    fn a_box_far_ahead_is_bounded_nearly_by_the_line() {
        let from = Pose {
            pos: Point::new(0.0, 0.0),
            heading: 0.0,
        };
        let span = Span {
            lo: Point::new(40.0, 2.0),
            hi: Point::new(44.0, 6.0),
        };
        let far = span.max_dist(from.pos);
        let b = upper_over(&from, &span, 1.0, Flyable { radius: 1.0 }.upper(far));
        assert!(b < far + 0.5, "{b} vs {far}");
    }
}
