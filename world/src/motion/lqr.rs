//! Finite-horizon discrete linear-quadratic regulator, solved by dynamic
//! programming (the backward Riccati recursion), as the paper controls its
//! 3-DOF model. For `x_{k+1} = A x_k + B u_k` and the cost
//! `x_Nᵀ Q_f x_N + Σ_{k<N} (x_kᵀ Q x_k + u_kᵀ R u_k)`:
//!
//! `P_N = Q_f`,
//! `K_k = (R + BᵀP_{k+1}B)⁻¹ BᵀP_{k+1}A`,
//! `P_k = Q + Aᵀ P_{k+1} (A − B K_k)`,
//!
//! and the optimal law is `u_k = −K_k x_k`.

use nalgebra::{SMatrix, SVector};

/// The gains `K_0 … K_{N−1}` of an `horizon`-step problem (time order).
///
/// # Panics
/// When `R + BᵀPB` is singular, i.e. `R` is not positive definite.
pub fn finite_horizon<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    q: &SMatrix<f64, N, N>,
    r: &SMatrix<f64, M, M>,
    q_final: &SMatrix<f64, N, N>,
    horizon: usize,
) -> Vec<SMatrix<f64, M, N>> {
    let mut p = *q_final;
    let mut gains = Vec::with_capacity(horizon);
    for _ in 0..horizon {
        let (k, next) = riccati_step(a, b, q, r, &p);
        gains.push(k);
        p = next;
    }
    gains.reverse();
    gains
}

/// One backward step: the gain for `P_{k+1} = p` and `P_k`.
fn riccati_step<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    q: &SMatrix<f64, N, N>,
    r: &SMatrix<f64, M, M>,
    p: &SMatrix<f64, N, N>,
) -> (SMatrix<f64, M, N>, SMatrix<f64, N, N>) {
    let bt_p = b.transpose() * p;
    let s = r + bt_p * b;
    let k = s
        .try_inverse()
        .expect("R + BᵀPB must be invertible: R positive definite")
        * bt_p
        * a;
    let next = q + a.transpose() * p * (a - b * k);
    // Keep P symmetric against rounding drift.
    (k, (next + next.transpose()) * 0.5)
}

/// The stationary (infinite-horizon) gain, by running the recursion until
/// the gain stops changing (relative change below `1e-12`, at most
/// `max_steps` steps).
pub fn stationary<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    q: &SMatrix<f64, N, N>,
    r: &SMatrix<f64, M, M>,
    max_steps: usize,
) -> SMatrix<f64, M, N> {
    let mut p = *q;
    let mut k = SMatrix::<f64, M, N>::zeros();
    for _ in 0..max_steps {
        let (k_new, next) = riccati_step(a, b, q, r, &p);
        let done = (k_new - k).norm() <= 1e-12 * k_new.norm().max(1e-300);
        k = k_new;
        p = next;
        if done {
            break;
        }
    }
    k
}

/// Spectral radius of a square matrix (largest eigenvalue modulus).
pub fn spectral_radius<const N: usize>(m: &SMatrix<f64, N, N>) -> f64 {
    // Const-generic sizes lack the typenum bound Schur needs: go dynamic.
    nalgebra::DMatrix::from_column_slice(N, N, m.as_slice())
        .complex_eigenvalues()
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max)
}

/// Applies `u = −K x`.
pub fn control<const N: usize, const M: usize>(
    k: &SMatrix<f64, M, N>,
    x: &SVector<f64, N>,
) -> SVector<f64, M> {
    -(k * x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix1, Matrix2, Vector2};

    /// Discrete double integrator with step `h`.
    fn double_integrator(h: f64) -> (Matrix2<f64>, Vector2<f64>) {
        (Matrix2::new(1.0, h, 0.0, 1.0), Vector2::new(h * h / 2.0, h))
    }

    /// Scalar case against the closed form of the Riccati step.
    #[test]
    fn scalar_recursion_matches_the_formula() {
        let (a, b, q, r, qf) = (1.2, 0.5, 1.0, 2.0, 3.0);
        let gains = finite_horizon(
            &Matrix1::new(a),
            &Matrix1::new(b),
            &Matrix1::new(q),
            &Matrix1::new(r),
            &Matrix1::new(qf),
            2,
        );
        let k1 = b * qf * a / (r + b * qf * b);
        let p1 = q + a * qf * (a - b * k1);
        let k0 = b * p1 * a / (r + b * p1 * b);
        assert!((gains[1][0] - k1).abs() < 1e-12);
        assert!((gains[0][0] - k0).abs() < 1e-12);
    }

    /// An unstable-open-loop double integrator is stabilised, and a long
    /// finite horizon starts with the stationary gain.
    #[test]
    fn long_horizon_converges_to_a_stabilising_gain() {
        let (a, b) = double_integrator(0.1);
        let q = Matrix2::identity();
        let r = Matrix1::new(0.1);
        let k = stationary(&a, &b, &q, &r, 10_000);
        assert!(spectral_radius(&(a - b * k)) < 1.0);
        assert!(spectral_radius(&a) >= 1.0);
        let g = finite_horizon(&a, &b, &q, &r, &Matrix2::zeros(), 2000);
        assert!((g[0] - k).norm() < 1e-9 * k.norm());
    }

    /// The optimal law must not cost more than a hand-picked stabilising
    /// one from the same start (dynamic programming is optimal).
    #[test]
    fn lqr_cost_beats_a_hand_tuned_gain() {
        let (a, b) = double_integrator(0.1);
        let (q, r, qf) = (
            Matrix2::identity(),
            Matrix1::new(0.1),
            Matrix2::identity() * 5.0,
        );
        let n = 50;
        let gains = finite_horizon(&a, &b, &q, &r, &qf, n);
        let cost = |gain: &dyn Fn(usize) -> nalgebra::Matrix1x2<f64>| {
            let mut x = Vector2::new(1.0, -0.5);
            let mut j = 0.0;
            for k in 0..n {
                let u = control(&gain(k), &x);
                j += (x.transpose() * q * x)[0] + (u.transpose() * r * u)[0];
                x = a * x + b * u;
            }
            j + (x.transpose() * qf * x)[0]
        };
        let optimal = cost(&|k| gains[k]);
        let hand = cost(&|_| nalgebra::Matrix1x2::new(2.0, 2.5));
        assert!(optimal <= hand, "LQR {optimal} vs hand {hand}");
    }
}
