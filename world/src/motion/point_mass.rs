//! The paper's 3-DOF point-mass aircraft (§4) under LQR control.
//!
//! State `s = [u v w x y h]`: inertial velocities (`w` positive down, as in
//! the paper's `ẇ = … + g`), position and altitude. Controls
//! `c = [C_L, C_T, φ]`. With `ψ = atan2(v, u)`, `γ = asin(−w/V)`,
//! `L = qS·C_L`, `D = qS·C_D`, `T = qS·C_T`, `q = ½ρ(h)V²`:
//!
//! `u̇ = −a_u1 (D−T)/m − a_u2 L/m`, `v̇ = −a_v1 (D−T)/m − a_v2 L/m`,
//! `ẇ = −a_w1 (D−T)/m − a_w2 L/m + g`, `ẋ = u`, `ẏ = v`, `ḣ = −w`,
//!
//! with the paper's direction cosines `a_··`. Positive bank turns toward
//! +ψ (counter-clockwise). Integration is RK4 at `substeps` per tick.
//!
//! **Choices the paper leaves open** (each documented where it is made):
//! - Drag polar `C_D = C_D0 + k·C_L²`, defaults `C_D0 = 0.03`, `k = 0.033`
//!   (the 2 m span, 0.33 m² UAV has aspect ratio 12.1; with an Oswald
//!   factor of 0.8, `k = 1/(π·0.8·12.1) ≈ 0.033`).
//! - Thrust is `T = qS·C_T`, `0 ≤ C_T ≤ C_Tmax`; `C_L` in `[0, C_Lmax]`.
//! - The controller is in [`super::lqr`]'s terms; see [`Tracker`].

use super::Motion;
use super::lqr;
use super::rk4;
use crate::aircraft::{Airframe, G, isa_density};
use crate::geometry::{Point, Pose, TimedPoint, wrap_angle};
use nalgebra::{Matrix3, Matrix3x6, Matrix6, Matrix6x3, Vector3, Vector6};
use std::f64::consts::FRAC_PI_2;

/// The 6-state vector `[u v w x y h]`.
pub type State = Vector6<f64>;
/// The controls `[C_L, C_T, φ]`.
pub type Controls = Vector3<f64>;

/// Airframe and limits of a point-mass vehicle (SI units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    pub mass: f64,
    pub s_ref: f64,
    pub cl_max: f64,
    pub ct_max: f64,
    pub cd0: f64,
    pub k: f64,
}

impl Params {
    /// Time derivative of the state under constant controls.
    pub fn derivative(&self, s: &State, c: &Controls) -> State {
        let (u, v, w) = (s[0], s[1], s[2]);
        let vel = (u * u + v * v + w * w).sqrt().max(1e-9);
        let psi = v.atan2(u);
        let gamma = (-w / vel).clamp(-1.0, 1.0).asin();
        let (cl, ct, phi) = (c[0], c[1], c[2]);
        let qs = 0.5 * isa_density(s[5]) * vel * vel * self.s_ref;
        let lift = qs * cl;
        let d_minus_t = qs * (self.cd0 + self.k * cl * cl - ct);
        let (sg, cg) = gamma.sin_cos();
        let (sp, cp) = psi.sin_cos();
        let (sf, cf) = phi.sin_cos();
        let m = self.mass;
        Vector6::new(
            -cg * cp * d_minus_t / m - (cf * sg * cp + sf * sp) * lift / m,
            -cg * sp * d_minus_t / m - (cf * sg * sp - sf * cp) * lift / m,
            sg * d_minus_t / m - cf * cg * lift / m + G,
            u,
            v,
            -w,
        )
    }

    /// The airframe at altitude `h`, for the turn formulas.
    pub fn airframe(&self, h: f64) -> Airframe {
        Airframe {
            mass: self.mass,
            s_ref: self.s_ref,
            rho: isa_density(h),
        }
    }
}

/// Trimmed straight and level flight at speed `v`, altitude `h`, heading 0.
pub fn trim(p: &Params, v: f64, h: f64) -> (State, Controls) {
    let af = p.airframe(h);
    let cl = af.cl_for_load_factor(v, 1.0);
    let s = State::new(v, 0.0, 0.0, 0.0, 0.0, h);
    (s, Controls::new(cl, p.cd0 + p.k * cl * cl, 0.0))
}

/// Continuous-time Jacobians `(∂f/∂s, ∂f/∂c)` at `(s, c)`, by central
/// differences (step `1e-6` relative): exact enough for a regulator and
/// immune to algebra slips in hand-derived partials.
pub fn linearise(p: &Params, s: &State, c: &Controls) -> (Matrix6<f64>, Matrix6x3<f64>) {
    let mut a = Matrix6::zeros();
    let mut b = Matrix6x3::zeros();
    for j in 0..6 {
        let e = 1e-6 * s[j].abs().max(1.0);
        let (mut hi, mut lo) = (*s, *s);
        hi[j] += e;
        lo[j] -= e;
        a.set_column(
            j,
            &((p.derivative(&hi, c) - p.derivative(&lo, c)) / (2.0 * e)),
        );
    }
    for j in 0..3 {
        let e = 1e-6 * c[j].abs().max(1.0);
        let (mut hi, mut lo) = (*c, *c);
        hi[j] += e;
        lo[j] -= e;
        b.set_column(
            j,
            &((p.derivative(s, &hi) - p.derivative(s, &lo)) / (2.0 * e)),
        );
    }
    (a, b)
}

/// The LQR tracking controller of one vehicle.
///
/// Each tick it picks the tracked point `V·Δt` from the vehicle toward
/// the commanded target (the paper's rule) and a reference that flies
/// straight to it at `V`, at the trim altitude. The gains come from a
/// finite-horizon LQR over the tick (one step per sub-step) on the
/// linearisation about trimmed level flight at heading 0; since the
/// dynamics are symmetric about the vertical, they serve any heading once
/// the error is rotated into the frame of the reference, which is held
/// for the tick. In that frame the velocity error is taken as speed
/// error plus cross-track velocity (see `Tracker::controls`), so a
/// vehicle still turning toward the reference is not pushed to speed up.
///
/// Choices the paper leaves open:
/// - A target ahead of the beam is tracked toward, as the paper says,
///   unless it lies inside the turn circle on its own side deeper than
///   the capture radius: any controller that turns toward such a target
///   orbits it for ever without reaching it (measured: at C_Lmax 1.0 and
///   0.9 in the Fig. 15 setting every run locked into such an orbit), so
///   the vehicle turns away first, as the shortest free-heading path
///   ([`crate::dubins`], at the `C_Lmax` turn radius) does. A target
///   behind the beam is tracked on the beam, on the side of that path's
///   first turn: a linear regulator would answer a point behind it by
///   braking, not turning. See [`tracked_bearing`].
/// - Lift is bank-compensated, `C_L = (C_L0 + δC_L)/cos φ`, the usual
///   coordinated-turn feed-forward, and altitude has priority over turn
///   rate: the bank is limited so that this lift fits within `C_Lmax`.
///   In level trim that limit is `acos(C_L0/C_Lmax)`, the sustained-turn
///   bank of the formulas in [`crate::aircraft`].
pub struct Tracker {
    gains: Vec<Matrix3x6<f64>>,
    trim: Controls,
}

/// The discrete LQR problem of one sub-step: the RK4 map of the
/// linearisation about level trim at heading 0, and the weights.
pub struct Design {
    pub ad: Matrix6<f64>,
    pub bd: Matrix6x3<f64>,
    pub q: Matrix6<f64>,
    pub r: Matrix3<f64>,
    pub q_final: Matrix6<f64>,
    pub trim: Controls,
}

impl Design {
    /// The problem at speed `v`, altitude `alt`, sub-step `h` seconds.
    pub fn new(p: &Params, v: f64, alt: f64, h: f64) -> Self {
        let (s0, trim) = trim(p, v, alt);
        let (a, b) = linearise(p, &s0, &trim);
        let (ad, bd) = rk4::linear_map(&a, &b, h);
        let (q, r, q_final) = weights(v, h);
        Self {
            ad,
            bd,
            q,
            r,
            q_final,
            trim,
        }
    }
}

impl Tracker {
    /// Solves the problem over `substeps` steps (one tick).
    pub fn design(d: &Design, substeps: usize) -> Self {
        Self {
            gains: lqr::finite_horizon(&d.ad, &d.bd, &d.q, &d.r, &d.q_final, substeps),
            trim: d.trim,
        }
    }

    /// The discrete closed-loop map over one tick, `Π (A − B K_k)`, on the
    /// linearised model (for stability checks).
    pub fn tick_map(&self, d: &Design) -> Matrix6<f64> {
        self.gains
            .iter()
            .fold(Matrix6::identity(), |m, k| (d.ad - d.bd * k) * m)
    }

    /// The controls at sub-step `k` for state `s`, reference `r` flying
    /// along heading `frame`.
    fn controls(&self, p: &Params, k: usize, s: &State, r: &State, frame: f64) -> Controls {
        let mut e = rotate(&(s - r), -frame);
        // Velocity error as speed error and cross-track velocity: a vehicle
        // still turning toward the frame lags along it, and that lag is no
        // reason to fly faster than the constant survey speed.
        let v_h = s[0].hypot(s[1]);
        e[0] = v_h - r[0].hypot(r[1]);
        e[1] = v_h * wrap_angle(s[1].atan2(s[0]) - frame).sin();
        let d = lqr::control(&self.gains[k], &e);
        let cl_level = (self.trim[0] + d[0]).max(0.0);
        let phi_lim = (cl_level / p.cl_max).clamp(0.0, 1.0).acos();
        let phi = d[2].clamp(-phi_lim, phi_lim);
        let cl = (cl_level / phi.cos()).clamp(0.0, p.cl_max);
        let ct = (self.trim[1] + d[1]).clamp(0.0, p.ct_max);
        Controls::new(cl, ct, phi)
    }
}

/// LQR weights (Bryson's rule: one over the square of the acceptable
/// size). Running costs are per second, so they are scaled by `h`.
/// The terminal cost asks to be within 0.2 m of the tracked point with
/// the reference velocity; along the way altitude (0.5 m) and vertical
/// speed matter most, position only loosely (a turn must be allowed to
/// bulge), and the controls are limited to about a quarter of their
/// ranges (C_L 0.3, C_T 0.05, φ 0.5 rad).
fn weights(v: f64, h: f64) -> (Matrix6<f64>, Matrix3<f64>, Matrix6<f64>) {
    let inv2 = |x: f64| 1.0 / (x * x);
    let q = Matrix6::from_diagonal(&Vector6::new(
        inv2(0.05 * v),
        inv2(0.5 * v),
        inv2(0.3),
        inv2(10.0 * v),
        inv2(2.0),
        inv2(0.5),
    )) * h;
    let r = Matrix3::from_diagonal(&Vector3::new(inv2(0.3), inv2(0.05), inv2(0.5))) * h;
    let qf = Matrix6::from_diagonal(&Vector6::new(
        inv2(0.05 * v),
        inv2(0.2 * v),
        inv2(0.3),
        inv2(v),
        inv2(0.2),
        inv2(0.5),
    ));
    (q, r, qf)
}

/// Bearing of the tracked point relative to the heading, in
/// `[−π/2, π/2]` (see [`Tracker`]). Toward the target when it is ahead of
/// the beam and turning toward it reaches it: either the target lies
/// outside the turn circle on its side, or the orbit on that circle passes
/// within `capture` of it. Otherwise the beam, on the side the shortest
/// free-heading path turns to first.
pub fn tracked_bearing(pose: &Pose, target: Point, r_turn: f64, capture: f64) -> f64 {
    if pose.pos.dist2(target) < 1e-18 {
        return 0.0;
    }
    let err = wrap_angle(pose.pos.bearing_to(target) - pose.heading);
    let toward = if err < 0.0 { -1.0 } else { 1.0 };
    if err.abs() <= FRAC_PI_2 {
        let inside = r_turn - crate::dubins::circle_centre(pose, toward, r_turn).dist(target);
        if inside <= capture {
            return err;
        }
    }
    let first = crate::dubins::shortest(pose, target, r_turn).turn;
    let side = if first != 0.0 { first } else { toward };
    side * FRAC_PI_2
}

/// Rotates the horizontal pairs `(u, v)` and `(x, y)` by `a`.
fn rotate(s: &State, a: f64) -> State {
    let (sa, ca) = a.sin_cos();
    State::new(
        ca * s[0] - sa * s[1],
        sa * s[0] + ca * s[1],
        s[2],
        ca * s[3] - sa * s[4],
        sa * s[3] + ca * s[4],
        s[5],
    )
}

/// A vehicle under the 3-DOF model and the LQR tracker.
pub struct PointMass {
    params: Params,
    state: State,
    v: f64,
    alt: f64,
    h: f64,
    /// Level-turn radius at `C_Lmax`, for the choice of turn side.
    r_turn: f64,
    /// How close counts as reaching a target (see [`tracked_bearing`]).
    capture: f64,
    tracker: Tracker,
}

impl PointMass {
    /// A vehicle in trimmed level flight at `start`, flying `speed`
    /// length units (metres) per tick of `tick_seconds`, at `altitude`.
    pub fn new(
        start: Pose,
        speed: f64,
        params: Params,
        altitude: f64,
        tick_seconds: f64,
        substeps: u32,
    ) -> Self {
        let v = speed / tick_seconds;
        let substeps = substeps.max(1) as usize;
        let h = tick_seconds / substeps as f64;
        let (s0, _) = trim(&params, v, altitude);
        let mut state = rotate(&s0, start.heading);
        state[3] = start.pos.x;
        state[4] = start.pos.y;
        Self {
            tracker: Tracker::design(&Design::new(&params, v, altitude, h), substeps),
            params,
            state,
            v,
            alt: altitude,
            h,
            r_turn: params
                .airframe(altitude)
                .turn_radius(v, params.cl_max)
                .min(1e9),
            capture: 0.0,
        }
    }

    /// Sets how close to a target counts as reaching it, in metres
    /// (default 0: the exact point). A scenario sets its sensor radius:
    /// an orbit that sweeps the target cell need not be broken.
    pub fn with_capture_radius(mut self, capture: f64) -> Self {
        self.capture = capture.max(0.0);
        self
    }

    /// The full state `[u v w x y h]`.
    pub fn state(&self) -> State {
        self.state
    }

    /// Flies one RK4 sub-step under constant controls `c`.
    pub fn step_open_loop(&mut self, c: &Controls) {
        let p = self.params;
        self.state = rk4::step(|s| p.derivative(s, c), &self.state, self.h);
    }
}

impl Motion for PointMass {
    fn pose(&self) -> Pose {
        Pose {
            pos: Point::new(self.state[3], self.state[4]),
            heading: self.state[1].atan2(self.state[0]),
        }
    }

    /// Reports the position after every RK4 sub-step, at its instant
    /// `(k+1)/substeps`: the integrator's points are exact in time, and
    /// between them the sensor takes the chord.
    fn advance(&mut self, target: Point, path: &mut Vec<TimedPoint>) {
        let start = self.pose();
        path.push(TimedPoint::new(0.0, start.pos));
        let err = tracked_bearing(&start, target, self.r_turn, self.capture);
        let dir = start.heading + err;
        let (sd, cd) = dir.sin_cos();
        let n = self.tracker.gains.len();
        for k in 0..n {
            let t = k as f64 * self.h;
            let reference = State::new(
                self.v * cd,
                self.v * sd,
                0.0,
                start.pos.x + self.v * t * cd,
                start.pos.y + self.v * t * sd,
                self.alt,
            );
            let c = self
                .tracker
                .controls(&self.params, k, &self.state, &reference, dir);
            self.step_open_loop(&c);
            path.push(TimedPoint::new((k + 1) as f64 / n as f64, self.pose().pos));
        }
    }
}
