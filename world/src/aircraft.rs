//! Flight mechanics of a small fixed-wing UAV in steady flight (paper §4):
//! the ISA atmosphere, the turn limits set by `C_Lmax`, and the side-force
//! view of the same turn used by the simplified model.
//!
//! Two descriptions of one coordinated level turn at speed `V`:
//! - by lift coefficient: `n = ρV²S·C_L / (2mg)`, `R = V² / (g√(n²−1))`,
//!   `ψ̇ = g√(n²−1) / V`;
//! - by side force: `F_y = √((½ρV²S·C_L)² − (mg)²) = mg√(n²−1)`,
//!   `R = mV² / F_y`, `ψ̇ = F_y / (mV)`.
//!
//! Both give the same radius; the bank angle is `φ = atan(Vψ̇/g)`, which
//! equals `acos(1/n)`. SI units throughout (m, kg, s, N).

/// Standard gravity, m/s² (the ISA value; the paper does not say which it
/// used, and its rounded figures do not tell 9.80665 from 9.81).
pub const G: f64 = 9.806_65;

/// ISA sea-level density, kg/m³.
pub const RHO_SEA_LEVEL: f64 = 1.225;

/// ISA density at geometric altitude `h` metres, valid in the troposphere
/// (0–11 km): `T = 288.15 − 0.0065·h`, `ρ = ρ₀ (T/T₀)^(g/(L·R) − 1)`.
/// Altitudes are clamped to that band; UAVs of this study fly at 0–200 m.
pub fn isa_density(h: f64) -> f64 {
    const T0: f64 = 288.15;
    const LAPSE: f64 = 0.0065;
    const R_AIR: f64 = 287.052_87;
    let t = T0 - LAPSE * h.clamp(0.0, 11_000.0);
    RHO_SEA_LEVEL * (t / T0).powf(G / (LAPSE * R_AIR) - 1.0)
}

/// The airframe and flight condition that set the turn limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Airframe {
    /// Mass, kg.
    pub mass: f64,
    /// Reference wing area, m².
    pub s_ref: f64,
    /// Air density, kg/m³.
    pub rho: f64,
}

impl Airframe {
    /// Weight `mg`, N.
    pub fn weight(&self) -> f64 {
        self.mass * G
    }

    /// Dynamic pressure times wing area, `½ρV²S`, N per unit coefficient.
    pub fn q_s(&self, v: f64) -> f64 {
        0.5 * self.rho * v * v * self.s_ref
    }

    /// Load factor `n = L/(mg)` at lift coefficient `cl` and speed `v`.
    pub fn load_factor(&self, v: f64, cl: f64) -> f64 {
        self.q_s(v) * cl / self.weight()
    }

    /// Lift coefficient that gives load factor `n` at speed `v`.
    pub fn cl_for_load_factor(&self, v: f64, n: f64) -> f64 {
        n * self.weight() / self.q_s(v)
    }

    /// Side force of a level coordinated turn at `cl` (paper footnote 20):
    /// `F_y = √(L² − (mg)²)`; zero when the lift cannot even hold the weight.
    pub fn side_force(&self, v: f64, cl: f64) -> f64 {
        let l = self.q_s(v) * cl;
        let w = self.weight();
        (l * l - w * w).max(0.0).sqrt()
    }

    /// Lift coefficient that yields side force `fy` in a level turn:
    /// `C_L = √(F_y² + (mg)²) / (½ρV²S)`.
    pub fn cl_for_side_force(&self, v: f64, fy: f64) -> f64 {
        fy.hypot(self.weight()) / self.q_s(v)
    }

    /// Minimum level-turn radius at `cl_max`; infinite when the wing cannot
    /// turn level at all (`n ≤ 1`).
    pub fn turn_radius(&self, v: f64, cl_max: f64) -> f64 {
        turn_radius_from_load_factor(v, self.load_factor(v, cl_max))
    }

    /// Maximum level turn rate at `cl_max`, rad/s.
    pub fn turn_rate(&self, v: f64, cl_max: f64) -> f64 {
        turn_rate_from_load_factor(v, self.load_factor(v, cl_max))
    }
}

/// `R_turn = V² / (g√(n²−1))`, infinite for `n ≤ 1`.
pub fn turn_radius_from_load_factor(v: f64, n: f64) -> f64 {
    let s = (n * n - 1.0).max(0.0).sqrt();
    if s == 0.0 {
        f64::INFINITY
    } else {
        v * v / (G * s)
    }
}

/// `ψ̇_max = g√(n²−1) / V`, zero for `n ≤ 1`.
pub fn turn_rate_from_load_factor(v: f64, n: f64) -> f64 {
    G * (n * n - 1.0).max(0.0).sqrt() / v
}

/// `R_turn = mV² / F_y`.
pub fn turn_radius_from_side_force(mass: f64, v: f64, fy: f64) -> f64 {
    mass * v * v / fy
}

/// Bank angle of a coordinated turn at rate `psi_dot`: `φ = atan(Vψ̇/g)`.
pub fn bank_angle(v: f64, psi_dot: f64) -> f64 {
    (v * psi_dot / G).atan()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's 2 m span UAV (§4): 0.475 kg, 0.33 m², 5.37 m/s, 200 m.
    fn two_metre() -> Airframe {
        Airframe {
            mass: 0.475,
            s_ref: 0.33,
            rho: isa_density(200.0),
        }
    }

    #[test]
    fn isa_density_matches_tables() {
        // ISA tables: 1.2250 at 0 m, 1.2017 at 200 m, 1.1117 at 1000 m.
        assert!((isa_density(0.0) - 1.2250).abs() < 1e-4);
        assert!((isa_density(200.0) - 1.2017).abs() < 1e-4);
        assert!((isa_density(1000.0) - 1.1117).abs() < 1e-4);
    }

    /// The paper quotes R = 2.96 m and 1.82 rad/s but no C_Lmax. Solving
    /// its own formulas backwards gives the C_Lmax they imply at ISA
    /// 200 m: 1.148 from the radius, 1.150 from the rate. The printed pair
    /// is not quite self-consistent (`ψ̇ = V/R` gives 1.814 rad/s from
    /// 2.96 m), so the rate is checked to 0.01 rad/s, not to its rounding.
    #[test]
    fn two_metre_uav_turn_limits_at_the_implied_cl_max() {
        let a = two_metre();
        let v = 5.37;
        let n = (1.0 + (v * v / (G * 2.96)).powi(2)).sqrt();
        let cl_max = a.cl_for_load_factor(v, n);
        assert!((1.145..1.151).contains(&cl_max), "implied C_Lmax {cl_max}");
        let n_rate = (1.0 + (1.82 * v / G).powi(2)).sqrt();
        let cl_from_rate = a.cl_for_load_factor(v, n_rate);
        assert!((cl_from_rate - cl_max).abs() < 0.005, "{cl_from_rate}");
        assert!((a.turn_radius(v, cl_max) - 2.96).abs() < 1e-9);
        assert!((a.turn_rate(v, cl_max) - 1.82).abs() < 0.01);
        // The side-force description gives the same radius.
        let fy = a.side_force(v, cl_max);
        assert!((turn_radius_from_side_force(a.mass, v, fy) - 2.96).abs() < 1e-9);
    }

    /// Table 2's UAV (1 kg, 0.7 m², 5 m/s). The paper pairs F_ymax 5/8/15 N
    /// with C_Lmax 1.03/1.18/1.67 and R 5/3.125/1.67 m without an altitude;
    /// sea-level ISA density reproduces all three C_Lmax to their printed
    /// two decimals (tolerance 0.005, i.e. rounding), and R = mV²/F_y is
    /// exact.
    #[test]
    fn table_two_side_force_lift_and_radius_agree() {
        let a = Airframe {
            mass: 1.0,
            s_ref: 0.7,
            rho: isa_density(0.0),
        };
        let v = 5.0;
        for (fy, cl, r) in [(5.0, 1.03, 5.0), (8.0, 1.18, 3.125), (15.0, 1.67, 1.67)] {
            let cl_got = a.cl_for_side_force(v, fy);
            assert!((cl_got - cl).abs() < 0.005, "F_y {fy}: C_L {cl_got}");
            assert!((a.side_force(v, cl_got) - fy).abs() < 1e-9);
            let r_side = turn_radius_from_side_force(a.mass, v, fy);
            assert!((r_side - r).abs() < 0.005, "F_y {fy}: R {r_side}");
            assert!((a.turn_radius(v, cl_got) - r_side).abs() < 1e-9);
        }
    }

    #[test]
    fn bank_angle_is_acos_of_inverse_load_factor() {
        let a = two_metre();
        let (v, cl) = (5.37, 1.2);
        let n = a.load_factor(v, cl);
        let phi = bank_angle(v, a.turn_rate(v, cl));
        assert!((phi - (1.0 / n).acos()).abs() < 1e-12);
    }

    #[test]
    fn a_wing_that_cannot_hold_its_weight_does_not_turn() {
        let a = two_metre();
        let cl = 0.5 * a.cl_for_load_factor(5.37, 1.0);
        assert_eq!(a.turn_radius(5.37, cl), f64::INFINITY);
        assert_eq!(a.side_force(5.37, cl), 0.0);
    }
}
