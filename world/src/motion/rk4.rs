//! The classical fourth-order Runge–Kutta step (the paper integrates its
//! 3-DOF equations with it), on fixed-size nalgebra vectors, plus the
//! exact image of that step on a linear system, used to discretise the
//! linearised model for the LQR so that the controller's model and the
//! simulator's integrator agree.

use nalgebra::{SMatrix, SVector};

/// One RK4 step of `ẏ = f(y)` from `y` over `h` (autonomous systems only:
/// the aircraft equations do not depend on time).
pub fn step<const N: usize>(
    f: impl Fn(&SVector<f64, N>) -> SVector<f64, N>,
    y: &SVector<f64, N>,
    h: f64,
) -> SVector<f64, N> {
    let k1 = f(y);
    let k2 = f(&(y + k1 * (h / 2.0)));
    let k3 = f(&(y + k2 * (h / 2.0)));
    let k4 = f(&(y + k3 * h));
    y + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
}

/// What one RK4 step does to `ẋ = A x + B u` with `u` held over the step:
/// `x⁺ = Ad x + Bd u`, with `Ad = Σ_{k≤4} (hA)^k / k!` and
/// `Bd = h·Σ_{k≤3} (hA)^k / (k+1)! · B`.
pub fn linear_map<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    h: f64,
) -> (SMatrix<f64, N, N>, SMatrix<f64, N, M>) {
    let ha = a * h;
    let mut term = SMatrix::<f64, N, N>::identity();
    let mut ad = term;
    let mut sum_b = term; // Σ (hA)^k/(k+1)!
    for k in 1..=4 {
        term = term * ha / k as f64;
        ad += term;
        if k <= 3 {
            sum_b += term / (k + 1) as f64;
        }
    }
    (ad, sum_b * b * h)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector1, Vector2};

    /// Harmonic oscillator over one period: the global error of a
    /// fourth-order method falls by 2⁴ = 16 when the step halves.
    #[test]
    fn halving_the_step_cuts_the_error_sixteenfold() {
        let f = |y: &Vector2<f64>| Vector2::new(y[1], -y[0]);
        let err = |n: usize| {
            let h = std::f64::consts::TAU / n as f64;
            let mut y = Vector2::new(1.0, 0.0);
            for _ in 0..n {
                y = step(f, &y, h);
            }
            (y - Vector2::new(1.0, 0.0)).norm()
        };
        for n in [16, 32, 64] {
            let ratio = err(n) / err(2 * n);
            assert!((14.0..18.0).contains(&ratio), "n {n}: ratio {ratio}");
        }
    }

    #[test]
    fn exponential_growth_is_accurate() {
        let f = |y: &Vector1<f64>| *y;
        let mut y = Vector1::new(1.0);
        for _ in 0..100 {
            y = step(f, &y, 0.01);
        }
        assert!((y[0] - 1f64.exp()).abs() < 1e-9);
    }

    /// The discrete map must be exactly what `step` does on a linear
    /// system with a held input.
    #[test]
    fn linear_map_equals_an_rk4_step() {
        let a = Matrix2::new(0.3, -1.2, 0.8, -0.5);
        let b = Vector2::new(0.4, -0.7);
        let (x, u, h) = (Vector2::new(0.9, -0.2), 1.3, 0.37);
        let (ad, bd) = linear_map(&a, &b, h);
        let got = ad * x + bd * u;
        let want = step(|y| a * y + b * u, &x, h);
        assert!((got - want).norm() < 1e-12, "{got} vs {want}");
    }
}
