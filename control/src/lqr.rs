//! Linear-quadratic regulators, continuous and discrete, from the Riccati solvers.

use super::ControlError;
use super::riccati::{RiccatiOptions, RiccatiSolution, solve_care_with, solve_dare_with};
use nalgebra::{Complex, DMatrix, DVector};

/// A linear-quadratic regulator: the state feedback u = −Kx and its Riccati solution.
#[derive(Debug, Clone, PartialEq)]
pub struct Lqr {
    /// K, m × n: u = −Kx.
    pub k: DMatrix<f64>,
    /// X, n × n, symmetric: the optimal cost from x₀ is x₀ᵀXx₀.
    pub x: DMatrix<f64>,
    /// The eigenvalues of A − BK, length n, in no particular order.
    pub closed_loop_eigenvalues: DVector<Complex<f64>>,
    /// The relative residual of X in its Riccati equation (see [`crate::solve_care`]).
    pub relative_residual: f64,
}

impl From<RiccatiSolution> for Lqr {
    fn from(s: RiccatiSolution) -> Self {
        Lqr {
            k: s.gain,
            x: s.x,
            closed_loop_eigenvalues: s.closed_loop_eigenvalues,
            relative_residual: s.relative_residual,
        }
    }
}

/// The continuous-time LQR of x' = Ax + Bu: the u = −Kx that minimises
/// J = ∫₀^∞ (xᵀQx + uᵀRu + 2xᵀNu) dt.
///
/// K = R⁻¹(BᵀX + Nᵀ) with X the stabilizing solution of
/// AᵀX + XA − (XB + N)R⁻¹(BᵀX + Nᵀ) + Q = 0 ([`crate::solve_care`]: doubling after a Cayley
/// transform, Newton–Kleinman refinement).
///
/// * `a`: A, n × n; `b`: B, n × m (SI units of the model);
/// * `q`: Q, n × n symmetric; `r`: R, m × m symmetric positive definite;
/// * `n`: N, n × m, or `None`.
///
/// The same conventions as MATLAB's and python-control's `lqr(A, B, Q, R, N)`. Errors as for
/// [`crate::solve_care`].
///
/// ```
/// use control::lqr;
/// use nalgebra::dmatrix;
///
/// // Double integrator, Q = diag(q₁, q₂), R = r: K = [√(q₁/r), √(q₂/r + 2√(q₁/r))].
/// let (q1, q2, r) = (4.0_f64, 1.0_f64, 0.25_f64);
/// let a = dmatrix![0.0, 1.0; 0.0, 0.0];
/// let b = dmatrix![0.0; 1.0];
/// let d = lqr(&a, &b, &dmatrix![q1, 0.0; 0.0, q2], &dmatrix![r], None).unwrap();
/// let k1 = (q1 / r).sqrt();
/// assert!((d.k[(0, 0)] - k1).abs() < 1e-12);
/// assert!((d.k[(0, 1)] - (q2 / r + 2.0 * k1).sqrt()).abs() < 1e-12);
/// assert!(d.closed_loop_eigenvalues.iter().all(|s| s.re < 0.0));
/// ```
pub fn lqr(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n: Option<&DMatrix<f64>>,
) -> Result<Lqr, ControlError> {
    lqr_with(a, b, q, r, n, &RiccatiOptions::default())
}

/// [`lqr`] with explicit Riccati options.
pub fn lqr_with(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n: Option<&DMatrix<f64>>,
    options: &RiccatiOptions,
) -> Result<Lqr, ControlError> {
    solve_care_with(a, b, q, r, n, options).map(Lqr::from)
}

/// The discrete-time LQR of x_{k+1} = Ax_k + Bu_k: the u_k = −Kx_k that minimises
/// J = Σ_{k≥0} (x_kᵀQx_k + u_kᵀRu_k + 2x_kᵀNu_k).
///
/// K = (R + BᵀXB)⁻¹(BᵀXA + Nᵀ) with X the stabilizing solution of
/// AᵀXA − X − (AᵀXB + N)(R + BᵀXB)⁻¹(BᵀXA + Nᵀ) + Q = 0 ([`crate::solve_dare`]: doubling,
/// Hewer's Newton refinement). Arguments as for [`lqr`], with (A, B) the sampled model, for instance
/// from [`crate::zoh`]. The conventions of MATLAB's and python-control's `dlqr`.
///
/// ```
/// use control::{dlqr, zoh};
/// use nalgebra::dmatrix;
///
/// let (phi, gamma) = zoh(&dmatrix![0.0, 1.0; 0.0, 0.0], &dmatrix![0.0; 1.0], 1e-3).unwrap();
/// let d = dlqr(&phi, &gamma, &dmatrix![1e-3, 0.0; 0.0, 1e-3], &dmatrix![1e-3], None).unwrap();
/// assert!(d.closed_loop_eigenvalues.iter().all(|z| z.norm() < 1.0));
/// assert!(d.relative_residual < 1e-12);
/// ```
pub fn dlqr(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n: Option<&DMatrix<f64>>,
) -> Result<Lqr, ControlError> {
    dlqr_with(a, b, q, r, n, &RiccatiOptions::default())
}

/// [`dlqr`] with explicit Riccati options.
pub fn dlqr_with(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n: Option<&DMatrix<f64>>,
    options: &RiccatiOptions,
) -> Result<Lqr, ControlError> {
    solve_dare_with(a, b, q, r, n, options).map(Lqr::from)
}

#[cfg(test)]
mod tests {
    //! Closed forms of the double integrator (continuous) and the scalar DARE.
    use super::*;
    use nalgebra::dmatrix;

    #[test]
    fn double_integrator_riccati_solution_is_the_closed_form() {
        // x'' = u, Q = diag(q₁, q₂), R = r: with k₁ = √(q₁/r), k₂ = √(q₂/r + 2k₁),
        // X = r [[k₁k₂, k₁], [k₁, k₂]] and K = [k₁, k₂] (AᵀX + XA − XBBᵀX/r + Q = 0 entry by entry:
        // (1,1) x₁₂² = q₁r, (2,2) x₂₂² = r(q₂ + 2x₁₂), (1,2) x₁₁ = x₁₂x₂₂/r).
        for (q1, q2, r) in [
            (1.0_f64, 0.0_f64, 1.0_f64),
            (100.0, 3.0, 0.01),
            (1e-4, 1e2, 10.0),
        ] {
            let d = lqr(
                &dmatrix![0.0, 1.0; 0.0, 0.0],
                &dmatrix![0.0; 1.0],
                &dmatrix![q1, 0.0; 0.0, q2],
                &dmatrix![r],
                None,
            )
            .unwrap();
            let k1 = (q1 / r).sqrt();
            let k2 = (q2 / r + 2.0 * k1).sqrt();
            let x = dmatrix![k1 * k2, k1; k1, k2] * r;
            assert!(
                (&d.x - &x).norm() <= 1e-12 * x.norm(),
                "{q1} {q2} {r}: {} vs {x}",
                d.x
            );
            assert!(
                (d.k[(0, 0)] - k1).abs() <= 1e-12 * k1 && (d.k[(0, 1)] - k2).abs() <= 1e-12 * k2
            );
        }
    }

    #[test]
    fn scalar_dlqr_is_the_closed_form() {
        // b²X² + (r − a²r − qb²)X − qr = 0, K = abX/(r + b²X).
        for (a, b, q, r) in [
            (0.5_f64, 1.0_f64, 1.0_f64, 1.0_f64),
            (2.0, 0.1, 3.0, 0.2),
            (-1.0, 1.0, 1e-3, 1e3),
        ] {
            let d = dlqr(&dmatrix![a], &dmatrix![b], &dmatrix![q], &dmatrix![r], None).unwrap();
            let p = r - a * a * r - q * b * b;
            let x = (-p + (p * p + 4.0 * b * b * q * r).sqrt()) / (2.0 * b * b);
            let k = a * b * x / (r + b * b * x);
            assert!(
                (d.x[(0, 0)] - x).abs() <= 1e-12 * x,
                "{a}: {} vs {x}",
                d.x[(0, 0)]
            );
            assert!((d.k[(0, 0)] - k).abs() <= 1e-12 * k.abs().max(1e-300));
        }
    }
}
