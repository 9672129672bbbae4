//! The paper's two-cell analysis (§2, "Optimum Policy Structure"): two
//! cells one unit apart on a line, the UAV at distance `x` from cell 1,
//! speed `V`, ages `T1`, `T2`. The derived rule is
//! - `T1 ≤ x/V`: ignore cell 1 (go right);
//! - `T2 ≤ (1-x)/V`: ignore cell 2 (go left);
//! - otherwise go left iff `T1 - x/V ≥ T2 - (1-x)/V`.
//!
//! The target policy with `w0 = -1/V` must make that choice, and, checked
//! independently of the rule, its choice must never have a higher peak of
//! the max-age curve than the other (the paper's `M_left`, `M_right`).

use surveil_agents::decide::{BuildArgs, Context};
use surveil_agents::distance::DistanceSpec;
use surveil_world::rng::{Purpose, stream};
use surveil_world::{AgeMap, Grid, Point, Pose};

#[derive(Clone, Copy, Debug, PartialEq)]
enum Side {
    Left,
    Right,
}

/// The paper's rule; `None` when both cells are ignored (either is fine)
/// or when the general case is an exact tie.
fn derived_rule(x: f64, v: f64, t1: f64, t2: f64) -> Option<Side> {
    let ignore1 = t1 <= x / v;
    let ignore2 = t2 <= (1.0 - x) / v;
    match (ignore1, ignore2) {
        (true, true) => None,
        (true, false) => Some(Side::Right),
        (false, true) => Some(Side::Left),
        (false, false) => {
            let d = (t1 - x / v) - (t2 - (1.0 - x) / v);
            if d.abs() < 1e-9 {
                None
            } else if d > 0.0 {
                Some(Side::Left)
            } else {
                Some(Side::Right)
            }
        }
    }
}

/// Peaks of the max-age curve for going left or right first, then
/// shuttling (cell 1 at distance `x`, cell 2 at `1 - x`, period `2/V`).
fn peaks(x: f64, v: f64, t1: f64, t2: f64) -> (f64, f64) {
    let left = (t1 + x / v).max(t2 + (1.0 + x) / v).max(2.0 / v);
    let right = (t2 + (1.0 - x) / v).max(t1 + (2.0 - x) / v).max(2.0 / v);
    (left, right)
}

/// What the target policy chooses on a 2×1 grid of unit cells.
fn policy_choice(x: f64, v: f64, t1: i64, t2: i64, heading: f64) -> Side {
    let grid = Grid::new(2, 1, 1.0);
    let now = 1000;
    let map = AgeMap::from_last_seen(vec![now - t1, now - t2]);
    let spec = surveil_agents::PolicySpec::new(surveil_agents::policy::TargetSpec {
        w0: None,
        distance: DistanceSpec::Euclidean,
        search: Default::default(),
    });
    let mut policy = spec.build(BuildArgs {
        uav: 0,
        speed: v,
        rng: stream(0, 0, 0, Purpose::Policy),
        seed: 0,
        trial: 0,
        fleet: None,
        priorities: None,
        scale: surveil_agents::scale::SwarmScale {
            bound: 1.0,
            spacing: 1.0,
        },
    });
    let ctx = Context {
        grid: &grid,
        map: &map,
        now,
        me: 0,
        pose: Pose {
            pos: Point::new(grid.centre(0).x + x, 0.5),
            heading,
        },
        peers: &[],
        speed: v,
        r_sensor: 0.5,
        sensing: Default::default(),
        membership_changed: false,
        pose_as_heard: None,
        heard: None,
    };
    let to = policy.decide(&ctx);
    if to == grid.centre(0) {
        Side::Left
    } else {
        assert_eq!(to, grid.centre(1), "the policy must pick one of the cells");
        Side::Right
    }
}

#[test]
fn target_policy_follows_the_two_cell_rule() {
    let mut checked = 0;
    let mut by_case = [0usize; 3];
    for v in [0.05f64, 0.1, 0.25] {
        let span = (1.5 / v).ceil() as i64;
        for xi in 1..40 {
            let x = xi as f64 / 40.0 + 0.003; // avoid x/V landing on whole ticks
            for t1 in 0..=span {
                for t2 in 0..=span {
                    let (tf1, tf2) = (t1 as f64, t2 as f64);
                    // Heading pointing at neither cell, so ties show.
                    let got = policy_choice(x, v, t1, t2, std::f64::consts::FRAC_PI_2);
                    let (m_left, m_right) = peaks(x, v, tf1, tf2);
                    let m_got = if got == Side::Left { m_left } else { m_right };
                    assert!(
                        m_got <= m_left.min(m_right) + 1e-9,
                        "x {x} V {v} T1 {t1} T2 {t2}: chose {got:?} with peak {m_got}, \
                         left {m_left} right {m_right}"
                    );
                    if let Some(want) = derived_rule(x, v, tf1, tf2) {
                        assert_eq!(got, want, "x {x} V {v} T1 {t1} T2 {t2}");
                        checked += 1;
                        let case = match (tf1 <= x / v, tf2 <= (1.0 - x) / v) {
                            (false, false) => 0,
                            (true, _) => 1,
                            _ => 2,
                        };
                        by_case[case] += 1;
                    }
                }
            }
        }
    }
    // Every branch of the rule was exercised many times.
    assert!(checked > 10_000, "only {checked} cases");
    assert!(by_case.iter().all(|&n| n > 500), "{by_case:?}");
}

/// When both cells are ignored the values tie at zero and the paper's
/// tie-break decides: the least heading change.
#[test]
fn both_ignored_goes_the_way_the_uav_points() {
    let (x, v) = (0.4, 0.1);
    assert_eq!(derived_rule(x, v, 2.0, 3.0), None);
    assert_eq!(policy_choice(x, v, 2, 3, 0.0), Side::Right);
    assert_eq!(policy_choice(x, v, 2, 3, std::f64::consts::PI), Side::Left);
}
