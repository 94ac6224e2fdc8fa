//! The steady-state discrete Kalman filter, from the filter DARE (the dual of the regulator's).
//!
//! Model, with white zero-mean noises w_k (process) and v_k (measurement):
//!
//! ```text
//! x_{k+1} = A x_k + B u_k + w_k        E[w wᵀ] = Qn  (n × n)
//! y_k     = C x_k + D u_k + v_k        E[v vᵀ] = Rn  (p × p, positive definite)
//!                                      E[w vᵀ] = Nn  (n × p)
//! ```
//!
//! Noise entering through an input matrix G (x_{k+1} = … + G w_k, E[w wᵀ] = Q_w, E[w vᵀ] = N_w) is
//! passed as Qn = G Q_w Gᵀ and Nn = G N_w.
//!
//! P, the steady-state covariance of the one-step prediction error x_k − x̂_{k|k−1}, is the stabilizing
//! solution of the filter DARE
//!
//! ```text
//! P = A P Aᵀ − (A P Cᵀ + Nn)(C P Cᵀ + Rn)⁻¹(C P Aᵀ + Nnᵀ) + Qn,
//! ```
//!
//! which is the regulator DARE of [`crate::solve_dare`] for (Aᵀ, Cᵀ, Qn, Rn, Nn); its gain is
//! Lᵀ and its closed loop (A − LC)ᵀ.
//!
//! * **Predictor (one-step, the form returned first):**
//!   x̂_{k+1|k} = A x̂_{k|k−1} + B u_k + L (y_k − C x̂_{k|k−1} − D u_k), with
//!   L = (A P Cᵀ + Nn)(C P Cᵀ + Rn)⁻¹. The estimation error obeys e_{k+1} = (A − LC) e_k + w_k − L v_k.
//! * **Current estimator (measurement update):**
//!   x̂_{k|k} = x̂_{k|k−1} + M (y_k − C x̂_{k|k−1} − D u_k), with M = P Cᵀ (C P Cᵀ + Rn)⁻¹ and the
//!   filtered covariance Z = (I − MC) P. For Nn = 0 the time update is x̂_{k+1|k} = A x̂_{k|k} + B u_k and
//!   L = AM; in general L = AM + Nn (C P Cᵀ + Rn)⁻¹.
//!
//! These are the conventions of MATLAB's `kalman` for a discrete plant (L, M, P, Z) and of
//! python-control's `dlqe` (L, P).

use super::riccati::{Problem, RiccatiOptions};
use super::{ControlError, Time, check_matrix, symmetric, symmetrize};
use nalgebra::linalg::Cholesky;
use nalgebra::{Complex, DMatrix, DVector};

/// A steady-state discrete Kalman filter (module documentation for the equations).
#[derive(Debug, Clone, PartialEq)]
pub struct KalmanFilter {
    /// L, n × p: the predictor gain (A P Cᵀ + Nn)(C P Cᵀ + Rn)⁻¹.
    pub predictor_gain: DMatrix<f64>,
    /// M, n × p: the current-estimator (measurement-update) gain P Cᵀ (C P Cᵀ + Rn)⁻¹.
    pub current_gain: DMatrix<f64>,
    /// P, n × n: the steady-state one-step prediction error covariance (a priori).
    pub p: DMatrix<f64>,
    /// Z, n × n: the steady-state filtered error covariance (I − MC) P (a posteriori).
    pub z: DMatrix<f64>,
    /// The eigenvalues of A − LC (the predictor's error dynamics), length n.
    pub estimator_eigenvalues: DVector<Complex<f64>>,
    /// The relative residual of P in the filter DARE (as in [`crate::solve_dare`]).
    pub relative_residual: f64,
}

/// The steady-state Kalman filter of x_{k+1} = Ax_k + Bu_k + w_k, y_k = Cx_k + Du_k + v_k, with the
/// default [`RiccatiOptions`].
///
/// * `a`: A, n × n; `c`: C, p × n;
/// * `qn`: Qn = E\[wwᵀ\], n × n symmetric; `rn`: Rn = E\[vvᵀ\], p × p symmetric positive definite;
/// * `nn`: Nn = E\[wvᵀ\], n × p, or `None`.
///
/// B and D do not enter the gains. Errors: as for [`crate::solve_dare`], with
/// [`ControlError::NotDetectable`] in place of `NotStabilizable`, and
/// [`ControlError::NoStabilizingSolution`] for a mode on the unit circle that the process noise does
/// not excite.
///
/// ```
/// use control::dkalman;
/// use nalgebra::dmatrix;
///
/// // A scalar random walk x⁺ = x + w observed as y = x + v: P² = q(P + r), L = M = P/(P + r).
/// let (q, r) = (0.01_f64, 0.1_f64);
/// let f = dkalman(&dmatrix![1.0], &dmatrix![1.0], &dmatrix![q], &dmatrix![r], None).unwrap();
/// let p = 0.5 * (q + (q * q + 4.0 * q * r).sqrt());
/// assert!((f.p[(0, 0)] - p).abs() < 1e-14);
/// assert!((f.predictor_gain[(0, 0)] - p / (p + r)).abs() < 1e-14);
/// ```
pub fn dkalman(
    a: &DMatrix<f64>,
    c: &DMatrix<f64>,
    qn: &DMatrix<f64>,
    rn: &DMatrix<f64>,
    nn: Option<&DMatrix<f64>>,
) -> Result<KalmanFilter, ControlError> {
    dkalman_with(a, c, qn, rn, nn, &RiccatiOptions::default())
}

/// [`dkalman`] with explicit Riccati options.
pub fn dkalman_with(
    a: &DMatrix<f64>,
    c: &DMatrix<f64>,
    qn: &DMatrix<f64>,
    rn: &DMatrix<f64>,
    nn: Option<&DMatrix<f64>>,
    options: &RiccatiOptions,
) -> Result<KalmanFilter, ControlError> {
    let n = a.nrows();
    let p = c.nrows();
    check_matrix("A", a, (n, n))?;
    check_matrix("C", c, (p, n))?;
    check_matrix("Qn", qn, (n, n))?;
    check_matrix("Rn", rn, (p, p))?;
    if let Some(nn) = nn {
        check_matrix("Nn", nn, (n, p))?;
    }
    let qn = symmetric("Qn", qn)?;
    let rn = symmetric("Rn", rn)?;
    if Cholesky::new(rn.clone()).is_none() {
        return Err(ControlError::NotPositiveDefinite { what: "Rn" });
    }
    let dual = Problem::new(Time::Discrete, &a.transpose(), &c.transpose(), &qn, &rn, nn)?;
    let solution = dual.solve(options).map_err(|e| match e {
        ControlError::NotStabilizable { eigenvalue } => ControlError::NotDetectable { eigenvalue },
        other => other,
    })?;
    let pm = solution.x;
    let cp = c * &pm;
    let innovation = symmetrize(&(&cp * c.transpose() + &rn));
    let innovation = Cholesky::new(innovation).ok_or(ControlError::NotPositiveDefinite {
        what: "C P Cᵀ + Rn",
    })?;
    // M = P Cᵀ S⁻¹ = (S⁻¹ C P)ᵀ.
    let current_gain = innovation.solve(&cp).transpose();
    let z = symmetrize(&(&pm - &current_gain * &cp));
    Ok(KalmanFilter {
        predictor_gain: solution.gain.transpose(),
        current_gain,
        p: pm,
        z,
        estimator_eigenvalues: solution.closed_loop_eigenvalues,
        relative_residual: solution.relative_residual,
    })
}
