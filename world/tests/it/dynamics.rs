//! Cross-checks of the aircraft models against each other and against the
//! turn formulas of paper §4: the 3-DOF point mass in a sustained turn, the
//! side-force model in the same turn, and the LQR tracker's closed loop.

use nalgebra::{Matrix3, Vector3};
use surveil_world::aircraft::{Airframe, isa_density, turn_radius_from_load_factor};
use surveil_world::geometry::dist_point_segment;
use surveil_world::motion::lqr::{self, spectral_radius};
use surveil_world::motion::point_mass::{Controls, Design, Params, PointMass, Tracker};
use surveil_world::motion::side_force::{Controller, SideForce};
use surveil_world::motion::{Motion, MotionSpec};
use surveil_world::{Point, Pose};

/// The paper's 2 m span UAV (0.475 kg, 0.33 m², C_Tmax 0.1, 5.37 m/s,
/// 200 m) with the C_Lmax of the first curve of Fig. 15.
const V: f64 = 5.37;
const ALT: f64 = 200.0;

fn two_metre(cl_max: f64) -> Params {
    Params {
        mass: 0.475,
        s_ref: 0.33,
        cl_max,
        ct_max: 0.1,
        cd0: 0.03,
        k: 0.033,
    }
}

fn airframe() -> Airframe {
    Airframe {
        mass: 0.475,
        s_ref: 0.33,
        rho: isa_density(ALT),
    }
}

/// Controls of the coordinated level turn at `cl`: bank `acos(1/n)`,
/// thrust equal to drag.
fn coordinated_turn(p: &Params, cl: f64) -> Controls {
    let n = airframe().load_factor(V, cl);
    Controls::new(cl, p.cd0 + p.k * cl * cl, (1.0 / n).acos())
}

/// Least-squares circle through points (Kåsa fit): centre and radius.
fn fit_circle(pts: &[Point]) -> (Point, f64) {
    let mut m = Matrix3::zeros();
    let mut rhs = Vector3::zeros();
    for p in pts {
        let row = Vector3::new(p.x, p.y, 1.0);
        m += row * row.transpose();
        rhs += row * -(p.x * p.x + p.y * p.y);
    }
    let sol = m.lu().solve(&rhs).expect("points span a circle");
    let (cx, cy) = (-sol[0] / 2.0, -sol[1] / 2.0);
    (Point::new(cx, cy), (cx * cx + cy * cy - sol[2]).sqrt())
}

/// Flying the coordinated-turn controls open loop, the 3-DOF model traces
/// a level circle whose radius is `V²/(g√(n²−1))` to within 1 %.
#[test]
fn steady_turn_radius_matches_the_formula() {
    for cl in [1.2, 1.0, 0.9] {
        let p = two_metre(cl);
        let mut m = PointMass::new(Pose::default(), V, p, ALT, 1.0, 20);
        let c = coordinated_turn(&p, cl);
        let mut pts = vec![];
        for _ in 0..400 {
            m.step_open_loop(&c);
            pts.push(m.pose().pos);
        }
        let (_, r) = fit_circle(&pts);
        let want = turn_radius_from_load_factor(V, airframe().load_factor(V, cl));
        assert!((r - want).abs() < 0.01 * want, "C_L {cl}: {r} vs {want}");
        let s = m.state();
        assert!((s[5] - ALT).abs() < 0.01, "altitude drifted to {}", s[5]);
        assert!((s.fixed_rows::<3>(0).norm() - V).abs() < 0.01 * V);
    }
}

/// The side-force model with `F_y` from footnote 20 flies the same turn as
/// the 3-DOF model at that `C_L`: same positions at the same instants.
#[test]
fn side_force_model_matches_the_point_mass_in_a_sustained_turn() {
    let cl = 1.0;
    let p = two_metre(cl);
    let mut pm = PointMass::new(Pose::default(), V, p, ALT, 1.0, 20);
    let fy = airframe().side_force(V, cl);
    let mut sf = SideForce::new(Pose::default(), V, p.mass, fy, Controller::Pursuit, 1.0, 20);
    let c = coordinated_turn(&p, cl);
    let mut scratch = vec![];
    for _ in 0..200 {
        pm.step_open_loop(&c);
        sf.fly(sf.max_turn_rate(), 0.05, &mut scratch);
        let gap = pm.pose().pos.dist(sf.pose().pos);
        assert!(gap < 1e-3 * sf.turn_radius(), "positions {gap} m apart");
    }
}

/// The LQR closed loop is stable on the linearised model, both for the
/// stationary gain and for the one-tick gain schedule actually flown.
#[test]
fn lqr_closed_loop_is_stable_on_the_linearisation() {
    for cl in [1.2, 1.0, 0.9] {
        let d = Design::new(&two_metre(cl), V, ALT, 0.05);
        assert!(
            spectral_radius(&d.ad) >= 1.0 - 1e-9,
            "open loop already stable?"
        );
        let k = lqr::stationary(&d.ad, &d.bd, &d.q, &d.r, 100_000);
        let rho = spectral_radius(&(d.ad - d.bd * k));
        assert!(rho < 1.0, "stationary gain: spectral radius {rho}");
        let tick = Tracker::design(&d, 20).tick_map(&d);
        let rho_tick = spectral_radius(&tick);
        assert!(
            rho_tick < 1.0,
            "one-tick schedule: spectral radius {rho_tick}"
        );
    }
}

fn spec(cl_max: f64) -> MotionSpec {
    MotionSpec::PointMass {
        mass: 0.475,
        s_ref: 0.33,
        cl_max,
        ct_max: 0.1,
        altitude: ALT,
        cd0: 0.03,
        k: 0.033,
        capture_radius: 0.0,
        tick_seconds: 1.0,
        substeps: 20,
    }
}

/// Under LQR control the aircraft reaches targets all around it, passing
/// within 0.5 m (a fifth of the Fig. 15 sensor radius) of each.
#[test]
fn lqr_tracker_reaches_targets_all_around() {
    for cl in [1.2, 0.9] {
        for k in 0..12 {
            let bearing = k as f64 * std::f64::consts::TAU / 12.0;
            let target = Point::new(25.0 * bearing.cos(), 25.0 * bearing.sin());
            let mut m = spec(cl).build(Pose::default(), V);
            let mut path = vec![];
            let mut best = f64::INFINITY;
            for _ in 0..30 {
                path.clear();
                m.advance(target, &mut path);
                let d = path
                    .windows(2)
                    .map(|w| dist_point_segment(target, w[0].pos, w[1].pos))
                    .fold(f64::INFINITY, f64::min);
                best = best.min(d);
            }
            assert!(
                best < 0.5,
                "C_Lmax {cl}, bearing {bearing:.2}: closest {best:.2} m"
            );
        }
    }
}

/// Straight and level: the tracker holds altitude and speed while flying
/// a long leg, and turns no tighter than the formula allows.
#[test]
fn lqr_tracker_holds_trim_and_respects_the_turn_limit() {
    let cl = 1.0;
    let r_min = airframe().turn_radius(V, cl);
    let mut m = PointMass::new(Pose::default(), V, two_metre(cl), ALT, 1.0, 20);
    let mut path = vec![];
    // A target abeam far away: a hard left turn, then a long straight.
    for _ in 0..40 {
        m.advance(Point::new(0.0, 500.0), &mut path);
        let s = m.state();
        assert!((s[5] - ALT).abs() < 1.0, "altitude {}", s[5]);
        let speed = s.fixed_rows::<3>(0).norm();
        assert!((speed - V).abs() < 0.1 * V, "speed {speed}");
    }
    // Curvature from consecutive sub-step points never beats R_min by 1 %.
    for w in path.windows(3) {
        let (a, b, c) = (w[0].pos, w[1].pos, w[2].pos);
        let area2 = ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)).abs();
        if area2 > 1e-12 {
            let r = a.dist(b) * b.dist(c) * c.dist(a) / (2.0 * area2);
            assert!(r > 0.99 * r_min, "turned at radius {r} < {r_min}");
        }
    }
    assert!((m.pose().heading - std::f64::consts::FRAC_PI_2).abs() < 0.05);
}

/// A target inside the turn circle on its own side (one cell abeam, R
/// 4.13 m at C_Lmax 1.0) is reached by turning away first; turning toward
/// it would orbit it for ever, 2.9 m off, just outside the sensor radius.
#[test]
fn lqr_tracker_reaches_a_target_inside_its_turn_circle() {
    let target = Point::new(0.0, 5.37);
    let mut m = spec(1.0).build(Pose::default(), V);
    let mut path = vec![];
    for _ in 0..10 {
        m.advance(target, &mut path);
    }
    let best = path
        .windows(2)
        .map(|w| dist_point_segment(target, w[0].pos, w[1].pos))
        .fold(f64::INFINITY, f64::min);
    assert!(best < 0.5, "closest {best:.2} m");
}
