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
    let tolerances =
        [1e-10, 1e-9, 1e-8, 1e-7, 1e-6].map(|e| (e, if e < 1e-6 { 3e-7 } else { 1e-12 }));
    for (eps, tol) in tolerances {
        let inside = r * (1.0 - eps);
        let miss = |a: f64| {
            let t = Point::new(c.x + inside * a.cos(), c.y + inside * a.sin());
            end_of(&p, &shortest(&p, t, r), r).dist(t) / r
        };
        let worst = (1..720)
            .map(|i| miss(TAU * i as f64 / 720.0))
            .fold(0.0, f64::max);
        assert!(worst <= tol, "{eps:e} inside: ends {worst:e}·R away");
        let snapped = worst > 1e-9;
        assert!(
            snapped || !(1e-8..=1e-7).contains(&eps),
            "{eps:e}: {worst:e}"
        );
    }
}
