//! How a UAV moves during one tick. There are three motion models:
//! - [`kinematic`]: constant speed straight toward the target, no turn limit;
//! - [`side_force`]: constant speed, turn rate limited by the maximum side
//!   force (the paper's simplified model), with a pursuit or a
//!   minimum-distance controller;
//! - [`point_mass`]: the paper's 3-DOF point-mass aircraft, integrated by
//!   [`rk4`] and flown by the [`lqr`] tracker.
//!
//! A model owns the state of one vehicle; the world holds one per UAV and
//! asks it to fly one tick toward the point the agent commanded.
//!
//! Units: the kinematic model is unit-free. The physical models work in
//! metres, kilograms and seconds; a tick lasts `tick_seconds` (default
//! 1 s, the paper's time step), so the scenario's speed per tick is
//! `V·tick_seconds`.

pub mod kinematic;
pub mod lqr;
pub mod point_mass;
pub mod ranges;
pub mod rk4;
pub mod side_force;

use crate::aircraft::isa_density;
use crate::geometry::{Point, Pose, TimedPoint};
use serde::{Deserialize, Serialize};

pub use side_force::Controller;

/// One vehicle's motion over ticks.
pub trait Motion: Send {
    /// Current pose.
    fn pose(&self) -> Pose;
    /// Flies one tick toward `target`, appending to `path` the timed
    /// positions along the way: the first at `at = 0` (the start), the last
    /// at `at = 1` (the end), `at` never decreasing, and between two
    /// consecutive points the straight segment flown at uniform speed. The
    /// sensor credits a cell by the time spent in it
    /// ([`crate::sensor`]), so the instants matter as much as the places:
    /// a vehicle that stops on its target mid-tick reports when it
    /// arrived and that it stayed there until the end.
    fn advance(&mut self, target: Point, path: &mut Vec<TimedPoint>);
}

/// One second per tick: the paper's time step.
fn one_second() -> f64 {
    1.0
}

/// Twenty control updates per tick: 0.05 s steps keep the RK4 error of
/// the 3-DOF model far below a centimetre per tick, and a side-force
/// vehicle at the tightest Table 2 limit (3 rad/s) turns 0.15 rad between
/// updates.
fn twenty() -> u32 {
    20
}

/// `C_D0 = 0.03`: a clean small airframe (see [`point_mass`]).
fn default_cd0() -> f64 {
    0.03
}

/// `k = 0.033`: aspect ratio 12.1 with Oswald factor 0.8 (see [`point_mass`]).
fn default_k() -> f64 {
    0.033
}

/// The motion model a scenario chooses, with its parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "model", rename_all = "kebab-case", deny_unknown_fields)]
pub enum MotionSpec {
    /// Straight at constant speed toward the target, any turn allowed.
    #[default]
    Kinematic,
    /// Constant speed, `ψ̇ = F_y/(mV)` with `|F_y| ≤ f_ymax`.
    SideForce {
        /// Mass, kg.
        mass: f64,
        /// Maximum side force, N.
        f_ymax: f64,
        /// How the vehicle turns toward its target.
        #[serde(default)]
        controller: Controller,
        #[serde(default = "one_second")]
        tick_seconds: f64,
        #[serde(default = "twenty")]
        substeps: u32,
    },
    /// The 3-DOF point-mass aircraft under LQR control.
    PointMass {
        /// Mass, kg.
        mass: f64,
        /// Reference wing area, m².
        s_ref: f64,
        cl_max: f64,
        ct_max: f64,
        /// Flight altitude, m (sets the ISA density).
        altitude: f64,
        /// Zero-lift drag coefficient.
        #[serde(default = "default_cd0")]
        cd0: f64,
        /// Induced-drag factor of the polar `C_D = C_D0 + k C_L²`.
        #[serde(default = "default_k")]
        k: f64,
        /// How close to a target counts as reaching it, m; a scenario
        /// sets its sensor radius (default 0: the exact point).
        #[serde(default)]
        capture_radius: f64,
        #[serde(default = "one_second")]
        tick_seconds: f64,
        #[serde(default = "twenty")]
        substeps: u32,
    },
}

impl MotionSpec {
    /// Builds the model for one vehicle starting at `start`, flying at
    /// `speed` length units per tick.
    pub fn build(&self, start: Pose, speed: f64) -> Box<dyn Motion> {
        match *self {
            MotionSpec::Kinematic => Box::new(kinematic::Kinematic::new(start, speed)),
            MotionSpec::SideForce {
                mass,
                f_ymax,
                controller,
                tick_seconds,
                substeps,
            } => Box::new(side_force::SideForce::new(
                start,
                speed,
                mass,
                f_ymax,
                controller,
                tick_seconds,
                substeps,
            )),
            MotionSpec::PointMass {
                altitude,
                tick_seconds,
                substeps,
                capture_radius,
                ..
            } => Box::new(
                point_mass::PointMass::new(
                    start,
                    speed,
                    self.point_mass_params().expect("point-mass spec"),
                    altitude,
                    tick_seconds,
                    substeps,
                )
                .with_capture_radius(capture_radius),
            ),
        }
    }

    /// The airframe of a point-mass spec.
    fn point_mass_params(&self) -> Option<point_mass::Params> {
        match *self {
            MotionSpec::PointMass {
                mass,
                s_ref,
                cl_max,
                ct_max,
                cd0,
                k,
                ..
            } => Some(point_mass::Params {
                mass,
                s_ref,
                cl_max,
                ct_max,
                cd0,
                k,
            }),
            _ => None,
        }
    }

    /// Minimum turn radius in length units at `speed` per tick, for
    /// distance models that need it (the Dubins distance of the ADP);
    /// `None` for the kinematic model, which turns on the spot.
    /// Side force: `mV²/F_ymax`; point mass: `V²/(g√(n_max²−1))` at ISA
    /// density (infinite if the wing cannot turn level at `C_Lmax`).
    pub fn turn_radius(&self, speed: f64) -> Option<f64> {
        match *self {
            MotionSpec::Kinematic => None,
            MotionSpec::SideForce {
                mass,
                f_ymax,
                tick_seconds,
                ..
            } => {
                let v = speed / tick_seconds;
                Some(crate::aircraft::turn_radius_from_side_force(
                    mass, v, f_ymax,
                ))
            }
            MotionSpec::PointMass {
                mass,
                s_ref,
                cl_max,
                altitude,
                tick_seconds,
                ..
            } => {
                let af = crate::aircraft::Airframe {
                    mass,
                    s_ref,
                    rho: isa_density(altitude),
                };
                Some(af.turn_radius(speed / tick_seconds, cl_max))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_read_from_toml_with_defaults() {
        let s: MotionSpec =
            toml_like(r#"{"model":"side-force","mass":1.0,"f_ymax":5.0,"controller":"pursuit"}"#);
        assert_eq!(s.turn_radius(5.0), Some(5.0));
        match s {
            MotionSpec::SideForce {
                tick_seconds,
                substeps,
                controller,
                ..
            } => {
                assert_eq!((tick_seconds, substeps), (1.0, 20));
                assert_eq!(controller, Controller::Pursuit);
            }
            _ => panic!("wrong variant"),
        }
        let p: MotionSpec = toml_like(
            r#"{"model":"point-mass","mass":0.475,"s_ref":0.33,"cl_max":1.2,"ct_max":0.1,"altitude":200.0}"#,
        );
        let r = p.turn_radius(5.37).unwrap();
        assert!((2.6..2.8).contains(&r), "{r}");
        assert_eq!(MotionSpec::Kinematic.turn_radius(1.0), None);
    }

    fn toml_like(json: &str) -> MotionSpec {
        serde_json::from_str(json).unwrap()
    }
}
