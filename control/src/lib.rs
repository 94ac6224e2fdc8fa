//! # control: controller-synthesis numerics: Riccati equations, LQR, steady-state Kalman filter, ZOH
//!
//! Design-time numerics in `f64` on nalgebra's `DMatrix<f64>`: this is not the generic model path, so it
//! pivots, factorises and branches on values freely. n is the number of states, m of inputs, p of
//! outputs.
//!
//! | function | computes |
//! |---|---|
//! | [`solve_care`] | the stabilizing X of AᵀX + XA − (XB + N)R⁻¹(BᵀX + Nᵀ) + Q = 0 |
//! | [`solve_dare`] | the stabilizing X of AᵀXA − X − (AᵀXB + N)(R + BᵀXB)⁻¹(BᵀXA + Nᵀ) + Q = 0 |
//! | [`solve_lyapunov`], [`solve_stein`] | AᵀX + XA + C = 0 and AᵀXA − X + C = 0 (Bartels–Stewart) |
//! | [`lqr`], [`dlqr`] | the state feedback u = −Kx minimising the quadratic cost |
//! | [`dkalman`] | the steady-state Kalman filter of x_{k+1} = Ax_k + Bu_k + w_k, y_k = Cx_k + Du_k + v_k |
//! | [`expm`], [`zoh`] | e^A, and the zero-order-hold discretisation (Φ, Γ) of (A, B) |
//! | [`lqg_servo`] | a discrete LQG servo with integral action ([`DiscreteController`]: `step(r, y) -> u`) |
//!
//! The Riccati solvers use the structure-preserving doubling algorithm (SDA; Chu, Fan, Lin, Wang 2004 for
//! the discrete equation, Chu, Fan, Lin 2005 for the continuous one after a Cayley transform), then refine
//! by Newton's method (Kleinman 1968; Hewer 1971), each step one Lyapunov or Stein solve. Every solution
//! reports its relative residual, and is returned only when the closed loop is stable. Failures are typed
//! [`ControlError`]s; no input makes these functions panic.
//!
//! ```
//! use control::{lqr, zoh, dlqr};
//! use nalgebra::{DMatrix, dmatrix};
//!
//! // Double integrator x'' = u with cost ∫ x² + u² dt: K = [1, √2].
//! let a = dmatrix![0.0, 1.0; 0.0, 0.0];
//! let b = dmatrix![0.0; 1.0];
//! let design = lqr(&a, &b, &dmatrix![1.0, 0.0; 0.0, 0.0], &dmatrix![1.0], None).unwrap();
//! assert!((design.k[(0, 0)] - 1.0).abs() < 1e-12 && (design.k[(0, 1)] - 2f64.sqrt()).abs() < 1e-12);
//! assert!(design.relative_residual < 1e-12);
//!
//! // The same plant sampled at 10 ms, and its discrete regulator.
//! let (phi, gamma) = zoh(&a, &b, 0.01).unwrap();
//! let discrete = dlqr(&phi, &gamma, &DMatrix::identity(2, 2), &dmatrix![1.0], None).unwrap();
//! assert!(discrete.closed_loop_eigenvalues.iter().all(|z| z.norm() < 1.0));
//! ```

#![warn(missing_docs)]

mod discretize;
mod kalman;
mod lqg;
mod lqr;
mod riccati;

pub use discretize::{expm, zoh};
pub use kalman::{KalmanFilter, dkalman, dkalman_with};
pub use lqg::{
    DiscreteController, LqgError, LqgWeights, SampledPlant, ServoReference, lqg_servo,
    lqg_servo_with,
};
pub use lqr::{Lqr, dlqr, dlqr_with, lqr, lqr_with};
pub use riccati::{
    RiccatiOptions, RiccatiSolution, solve_care, solve_care_with, solve_dare, solve_dare_with,
    solve_lyapunov, solve_stein,
};

use nalgebra::{Complex, DMatrix};
use thiserror::Error;

/// Why a synthesis computation failed. `what` names the argument or the intermediate quantity at fault.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ControlError {
    /// A matrix argument has the wrong shape.
    #[error("{what}: expected {expected:?} (rows, columns), got {got:?}")]
    DimensionMismatch {
        /// The argument (`"A"`, `"B"`, `"Q"`, …).
        what: &'static str,
        /// The shape it must have, (rows, columns).
        expected: (usize, usize),
        /// The shape it has.
        got: (usize, usize),
    },
    /// A matrix argument has a NaN or infinite entry.
    #[error("{what} has a non-finite entry")]
    NonFinite {
        /// The argument.
        what: &'static str,
    },
    /// A weight or covariance is not symmetric: ‖M − Mᵀ‖_F > 10⁻⁸‖M‖_F. Within that tolerance it is
    /// replaced by (M + Mᵀ)/2.
    #[error("{what} is not symmetric (‖M − Mᵀ‖_F/‖M‖_F = {relative_asymmetry:e})")]
    NotSymmetric {
        /// The argument.
        what: &'static str,
        /// ‖M − Mᵀ‖_F / ‖M‖_F.
        relative_asymmetry: f64,
    },
    /// A matrix that must be positive definite (the input weight R, a measurement-noise covariance, or
    /// R + BᵀXB in the discrete equation) is not (its Cholesky factorisation fails).
    #[error("{what} is not positive definite")]
    NotPositiveDefinite {
        /// The matrix.
        what: &'static str,
    },
    /// A scalar argument or an intermediate norm is outside the range the algorithm supports.
    #[error("{what} = {value:e} is out of range")]
    OutOfRange {
        /// The quantity (`"sample time"`, `"‖A‖₁"`, …).
        what: &'static str,
        /// Its value.
        value: f64,
    },
    /// (A, B) is not stabilizable: `eigenvalue` is an eigenvalue of A that is not in the open left half
    /// plane (continuous) or the open unit disc (discrete) and that no input reaches (PBH test: wᴴB = 0
    /// for a left eigenvector w).
    #[error(
        "(A, B) is not stabilizable: the mode λ = {eigenvalue} is not stable and no input reaches it"
    )]
    NotStabilizable {
        /// The uncontrollable, non-stable eigenvalue of A.
        eigenvalue: Complex<f64>,
    },
    /// (C, A) is not detectable (the Kalman filter's dual of [`ControlError::NotStabilizable`]):
    /// `eigenvalue` is a non-stable eigenvalue of A that no output sees (Cv = 0 for an eigenvector v).
    #[error(
        "(C, A) is not detectable: the mode λ = {eigenvalue} is not stable and no output sees it"
    )]
    NotDetectable {
        /// The unobservable, non-stable eigenvalue of A.
        eigenvalue: Complex<f64>,
    },
    /// The equation has no stabilizing solution although (A, B) is stabilizable. For Q₀ ≥ 0 this happens
    /// when a mode of A₀ on the stability boundary (imaginary axis or unit circle) is not weighted by
    /// Q₀: (Q₀, A₀) has an unobservable boundary mode, which is then an eigenvalue of the Hamiltonian or
    /// symplectic pencil. For the Kalman filter: a boundary mode that the process noise does not excite.
    /// Here A₀ = A − BR⁻¹Nᵀ and Q₀ = Q − NR⁻¹Nᵀ. `eigenvalue` is that mode, or else the closed-loop
    /// eigenvalue that is not stable.
    #[error(
        "no stabilizing solution: the mode λ = {eigenvalue} lies on or beyond the stability boundary"
    )]
    NoStabilizingSolution {
        /// The boundary eigenvalue, or the non-stable closed-loop eigenvalue.
        eigenvalue: Complex<f64>,
    },
    /// The doubling iteration did not converge, or the refined solution's relative residual is above
    /// [`RiccatiOptions::residual_tolerance`].
    #[error("no convergence after {iterations} iterations (relative residual {residual:e})")]
    NoConvergence {
        /// Doubling steps taken.
        iterations: usize,
        /// The relative residual of the last iterate (∞ if it is not finite).
        residual: f64,
    },
    /// A matrix that must be inverted is singular to working precision.
    #[error("{what} is singular to working precision")]
    Singular {
        /// The matrix.
        what: &'static str,
    },
    /// The QR algorithm for a real Schur form did not converge.
    #[error("the Schur decomposition of {what} did not converge")]
    SchurFailure {
        /// The matrix.
        what: &'static str,
    },
}

/// Continuous or discrete time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Time {
    Continuous,
    Discrete,
}

impl Time {
    /// Whether `z` is strictly inside the stability region.
    pub(crate) fn is_stable(self, z: Complex<f64>) -> bool {
        match self {
            Time::Continuous => z.re < 0.0,
            Time::Discrete => z.norm() < 1.0,
        }
    }
}

/// `m` must be `expected` (rows, columns) and finite.
pub(crate) fn check_matrix(
    what: &'static str,
    m: &DMatrix<f64>,
    expected: (usize, usize),
) -> Result<(), ControlError> {
    if m.shape() != expected {
        return Err(ControlError::DimensionMismatch {
            what,
            expected,
            got: m.shape(),
        });
    }
    if m.iter().any(|v| !v.is_finite()) {
        return Err(ControlError::NonFinite { what });
    }
    Ok(())
}

/// `m` (already shape- and finiteness-checked, square) must be symmetric to 10⁻⁸ relative; returns
/// (M + Mᵀ)/2.
pub(crate) fn symmetric(
    what: &'static str,
    m: &DMatrix<f64>,
) -> Result<DMatrix<f64>, ControlError> {
    let asymmetry = (m - m.transpose()).norm();
    let norm = m.norm();
    if asymmetry > 1e-8 * norm {
        return Err(ControlError::NotSymmetric {
            what,
            relative_asymmetry: asymmetry / norm,
        });
    }
    Ok(symmetrize(m))
}

/// (M + Mᵀ)/2.
pub(crate) fn symmetrize(m: &DMatrix<f64>) -> DMatrix<f64> {
    (m + m.transpose()) * 0.5
}

/// The 1-norm (largest absolute column sum).
pub(crate) fn norm1(m: &DMatrix<f64>) -> f64 {
    m.column_iter()
        .map(|c| c.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}
