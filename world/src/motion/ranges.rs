//! Range checks of the motion models' parameters ([`MotionSpec::check`]).
//!
//! The ranges are wide enough for any small UAV a user might model and
//! narrow enough that no value can make the integrators or the turn
//! formulas produce NaN, infinity or a vehicle that cannot fly at the
//! scenario's speed.

use super::MotionSpec;
use crate::aircraft::isa_density;
use crate::check::{Checked, FieldError, in_range, int_in, num, positive};

/// Heaviest vehicle accepted, kg.
const MAX_MASS: f64 = 1e5;
/// Largest force, N, and wing area, m².
const MAX_FORCE: f64 = 1e7;
const MAX_AREA: f64 = 1e3;
/// Control updates per tick: 20 is the default; more than 1000 only burns time.
const MAX_SUBSTEPS: u32 = 1000;

impl MotionSpec {
    /// Checks every parameter and that the vehicle can fly at `speed`
    /// length units per tick: a finite turn radius for the turn-limited
    /// models, and level flight within `C_Lmax` and `C_Tmax` for the
    /// point mass. Field paths are relative to the `[motion]` table.
    pub fn check(&self, speed: f64) -> Checked {
        match *self {
            MotionSpec::Kinematic => Ok(()),
            MotionSpec::SideForce {
                mass,
                f_ymax,
                tick_seconds,
                substeps,
                ..
            } => {
                positive("mass", mass, MAX_MASS, "kg")?;
                positive("f_ymax", f_ymax, MAX_FORCE, "N")?;
                positive("tick_seconds", tick_seconds, 3600.0, "s")?;
                int_in("substeps", substeps, 1, MAX_SUBSTEPS)?;
                self.finite_turn("f_ymax", f_ymax, speed)
            }
            MotionSpec::PointMass {
                mass,
                s_ref,
                cl_max,
                ct_max,
                altitude,
                cd0,
                k,
                capture_radius,
                tick_seconds,
                substeps,
                ..
            } => {
                positive("mass", mass, MAX_MASS, "kg")?;
                positive("s_ref", s_ref, MAX_AREA, "m²")?;
                positive("cl_max", cl_max, 5.0, "")?;
                positive("ct_max", ct_max, 10.0, "")?;
                in_range(
                    "altitude",
                    altitude,
                    0.0,
                    11_000.0,
                    "m (the ISA troposphere)",
                )?;
                in_range("cd0", cd0, 0.0, 1.0, "")?;
                in_range("k", k, 0.0, 10.0, "")?;
                in_range("capture_radius", capture_radius, 0.0, 1e6, "m")?;
                positive("tick_seconds", tick_seconds, 3600.0, "s")?;
                int_in("substeps", substeps, 1, MAX_SUBSTEPS)?;
                // Level flight at the survey speed: the lift coefficient it
                // needs must be below C_Lmax (else the wing cannot even hold
                // altitude, let alone turn) and the thrust that balances the
                // drag there below C_Tmax.
                let v = speed / tick_seconds;
                let q_s = 0.5 * isa_density(altitude) * v * v * s_ref;
                let cl_level = mass * crate::aircraft::G / q_s;
                if !(cl_level.is_finite() && cl_level < cl_max) {
                    return Err(FieldError::new(
                        "cl_max",
                        num(cl_max),
                        format!(
                            "is below the {cl_level:.3} that level flight needs at {v} m/s: the vehicle cannot turn"
                        ),
                    ));
                }
                let ct_level = cd0 + k * cl_level * cl_level;
                if ct_level > ct_max {
                    return Err(FieldError::new(
                        "ct_max",
                        num(ct_max),
                        format!("is below the {ct_level:.3} that level flight at {v} m/s needs"),
                    ));
                }
                self.finite_turn("cl_max", cl_max, speed)
            }
        }
    }

    /// The turn radius at `speed` must be a finite number, at most 1e9
    /// length units (a radius beyond that means the vehicle cannot turn).
    fn finite_turn(&self, field: &str, value: f64, speed: f64) -> Checked {
        match self.turn_radius(speed) {
            Some(r) if !(r.is_finite() && r <= 1e9) => Err(FieldError::new(
                field,
                num(value),
                format!(
                    "gives a turn radius of {} at this speed; the vehicle could not turn",
                    num(r)
                ),
            )),
            _ => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn side(f_ymax: f64) -> MotionSpec {
        MotionSpec::SideForce {
            mass: 1.0,
            f_ymax,
            controller: Default::default(),
            tick_seconds: 1.0,
            substeps: 20,
        }
    }

    fn point_mass(cl_max: f64, cd0: f64, k: f64) -> MotionSpec {
        MotionSpec::PointMass {
            mass: 0.475,
            s_ref: 0.33,
            cl_max,
            ct_max: 0.1,
            altitude: 200.0,
            cd0,
            k,
            capture_radius: 2.69,
            tick_seconds: 1.0,
            substeps: 20,
        }
    }

    #[test]
    fn the_papers_vehicles_pass() {
        assert_eq!(side(5.0).check(5.0), Ok(()));
        assert_eq!(point_mass(1.2, 0.03, 0.033).check(5.37), Ok(()));
        assert_eq!(point_mass(0.9, 0.03, 0.033).check(5.37), Ok(()));
    }

    #[test]
    fn values_that_wreck_a_run_are_named() {
        let field = |m: MotionSpec, v: f64| m.check(v).unwrap_err().field;
        assert_eq!(field(side(1e-300), 5.0), "f_ymax");
        assert_eq!(field(side(f64::NAN), 5.0), "f_ymax");
        assert_eq!(field(point_mass(1.2, f64::NAN, 0.033), 5.37), "cd0");
        assert_eq!(field(point_mass(1.2, 0.03, -5.0), 5.37), "k");
        // Too slow to fly level at C_Lmax 1.2.
        assert_eq!(field(point_mass(1.2, 0.03, 0.033), 2.0), "cl_max");
        assert_eq!(field(point_mass(1.2, 0.5, 0.033), 5.37), "ct_max");
    }
}
