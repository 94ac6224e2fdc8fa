//! A discrete LQG servo with integral action: LQR on the plant augmented with integrators, a steady-state
//! Kalman filter in one-step-predictor form, and a reference input.
//!
//! Plant, sampled with a zero-order hold at T_s (for instance by [`crate::zoh`]), n states,
//! m inputs, p measurements:
//!
//! ```text
//! x[k+1] = Φ x[k] + Γ u[k]        y[k] = C x[k]
//! ```
//!
//! **Integral state.** n_I outputs z = H y (H, n_I × p, a combination of the *measurements*, so the
//! integrated output is C_e x with C_e = HC) are integrated by the forward-Euler sum
//! x_I[k+1] = x_I[k] + T_s (r[k] − H y[k]). At an equilibrium of the loop x_I is constant, so H y = r:
//! zero steady-state error for constant references and constant disturbances, whatever the model error,
//! because the integrator sees the measured output (integrating the estimate C_e x̂ would not reject a
//! disturbance the model lacks: the estimate is then biased).
//!
//! **Regulator.** The discrete LQR ([`crate::dlqr`]) of the augmented plant
//!
//! ```text
//! Φ_a = [[Φ, 0], [−T_s C_e, I]]    Γ_a = [Γ; 0]    cost Σ x_aᵀ Q x_a + uᵀ R u,  x_a = [x; x_I]
//! ```
//!
//! gives K_a = [K_x, K_I].
//!
//! **Estimator.** The steady-state Kalman filter ([`crate::dkalman`]) of (Φ, C) with process-
//! noise covariance Qn and measurement-noise covariance Rn, in the one-step-predictor form
//! x̂[k+1] = Φ x̂[k] + Γ u[k] + L (y[k] − C x̂[k]) (x̂[k] = x̂[k|k−1]: the estimate before y[k] arrives).
//!
//! **Reference input** ([`ServoReference`]). The equilibrium (x*, u*) of the plant at which C_e x* = r
//! solves [[Φ − I, Γ], [C_e, 0]] [N_x; N_u] = [0; I] (square when m = n_I); the control law is
//!
//! ```text
//! u[k] = −K_x (x̂[k] − N_x r[k]) − K_I x_I[k] + N_u r[k]
//! ```
//!
//! with (N_x, N_u) from that equilibrium ([`ServoReference::Equilibrium`]: a step moves the set point at
//! once; Franklin, Powell & Workman, *Digital Control of Dynamic Systems*, 3rd ed., §8.4) or zero
//! ([`ServoReference::IntegratorOnly`]: r enters only through the integrators). The reference enters
//! from outside the loop, so it changes no eigenvalue.
//!
//! **Separation principle.** With e = x − x̂, the loop (plant, integrator, estimator) has the state
//! [x_a; e] and the block-triangular matrix [[Φ_a − Γ_a K_a, Γ K_x ⊕ 0], [0, Φ − LC]], so its
//! eigenvalues are eig(Φ_a − Γ_a K_a) ∪ eig(Φ − LC) (`control/tests/lqg.rs` checks this).

use super::kalman::{KalmanFilter, dkalman_with};
use super::lqr::{Lqr, dlqr_with};
use super::riccati::RiccatiOptions;
use super::{ControlError, check_matrix};
use nalgebra::{Complex, DMatrix, DVector};
use thiserror::Error;

/// Why an LQG design or a controller step failed. Each variant names the matrix, the pair or the
/// argument at fault.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum LqgError {
    /// A matrix or vector argument has the wrong shape.
    #[error("{what}: expected {expected:?} (rows, columns), got {got:?}")]
    DimensionMismatch {
        /// The argument (`"Φ"`, `"Γ"`, `"C"`, `"H"`, `"Q"`, `"R"`, `"Qn"`, `"Rn"`, `"r"`, `"y"`).
        what: &'static str,
        /// The shape it must have, (rows, columns).
        expected: (usize, usize),
        /// The shape it has.
        got: (usize, usize),
    },
    /// An argument has a NaN or infinite entry.
    #[error("{what} has a non-finite entry")]
    NonFinite {
        /// The argument.
        what: &'static str,
    },
    /// The sample time is not positive and finite (s).
    #[error("sample time {0} s must be positive and finite")]
    SampleTime(f64),
    /// The augmented plant (Φ_a, Γ_a) is not stabilizable: `eigenvalue` is a mode on or outside the unit
    /// circle that no input reaches (for instance an integrated output with a plant zero at z = 1).
    #[error(
        "the augmented plant (Φ_a, Γ_a) is not stabilizable: the mode z = {eigenvalue} is not stable and \
         no input reaches it"
    )]
    NotStabilizable {
        /// The uncontrollable mode of Φ_a.
        eigenvalue: Complex<f64>,
    },
    /// (C, Φ) is not detectable: `eigenvalue` is a mode on or outside the unit circle no measurement sees.
    #[error(
        "(C, Φ) is not detectable: the mode z = {eigenvalue} is not stable and no measurement sees it"
    )]
    NotDetectable {
        /// The unobservable mode of Φ.
        eigenvalue: Complex<f64>,
    },
    /// The regulator's DARE on (Φ_a, Γ_a, Q, R) failed otherwise.
    #[error("the regulator design on (Φ_a, Γ_a, Q, R) failed: {0}")]
    Regulator(ControlError),
    /// The Kalman filter's DARE on (Φ, C, Qn, Rn) failed otherwise.
    #[error("the Kalman filter design on (Φ, C, Qn, Rn) failed: {0}")]
    Estimator(ControlError),
    /// [[Φ − I, Γ], [C_e, 0]] is singular (or not square: m ≠ n_I), so no equilibrium tracks r.
    #[error(
        "the reference equilibrium matrix [[Φ − I, Γ], [H C, 0]] is singular or not square (m = {inputs}, \
         n_I = {integrated}): no plant equilibrium tracks the reference"
    )]
    NoEquilibrium {
        /// m.
        inputs: usize,
        /// n_I.
        integrated: usize,
    },
}

/// A sampled plant x\[k+1\] = Φx\[k\] + Γu\[k\], y\[k\] = Cx\[k\] (n states, m inputs, p measurements), for
/// instance from [`crate::zoh`] at `sample_time`.
#[derive(Debug, Clone, Copy)]
pub struct SampledPlant<'a> {
    /// Φ, n × n.
    pub phi: &'a DMatrix<f64>,
    /// Γ, n × m.
    pub gamma: &'a DMatrix<f64>,
    /// C, p × n.
    pub c: &'a DMatrix<f64>,
    /// T_s (s), the sample time Φ and Γ were computed with.
    pub sample_time: f64,
}

/// How the reference r enters the control law.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum ServoReference {
    /// Only through the integrators: u = −K_x x̂ − K_I x_I, x_I⁺ = x_I + T_s(r − Hy). The classical
    /// integral servo: the loop's response to r has no zero from a feed-forward, and at the new
    /// equilibrium x_I = −K_I⁺K_x N_x r, so the error's integral over a step response is not forced to
    /// vanish (no overshoot is needed to unwind the integrator).
    IntegratorOnly,
    /// Also through the plant equilibrium: u = −K_x(x̂ − N_x r) − K_I x_I + N_u r (m = n_I). A step moves
    /// the set point at once; the integrator ends where it started, so ∫(r − Hy) dt = 0 over a step
    /// response: the rise is fast but must be paid back by an overshoot of equal area.
    Equilibrium,
}

/// The weights and covariances of an LQG servo design, with shapes in terms of n (states), m (inputs),
/// p (measurements) and n_I (integrated outputs).
#[derive(Debug, Clone, PartialEq)]
pub struct LqgWeights {
    /// Q, (n + n_I) × (n + n_I), symmetric positive semidefinite: the state weight on [x; x_I].
    pub q: DMatrix<f64>,
    /// R, m × m, symmetric positive definite: the input weight.
    pub r: DMatrix<f64>,
    /// Qn, n × n, symmetric positive semidefinite: the process-noise covariance E\[wwᵀ\] of the sampled
    /// plant x\[k+1\] = Φx\[k\] + Γu\[k\] + w\[k\].
    pub qn: DMatrix<f64>,
    /// Rn, p × p, symmetric positive definite: the measurement-noise covariance E\[vvᵀ\] of y = Cx + v.
    pub rn: DMatrix<f64>,
}

/// A designed discrete LQG servo with its running state (module documentation for the equations).
///
/// [`DiscreteController::step`] is called once per sample with the reference and the measurements and
/// returns the input to hold until the next sample; it allocates nothing.
#[derive(Debug, Clone)]
pub struct DiscreteController {
    sample_time: f64,
    phi: DMatrix<f64>,
    gamma: DMatrix<f64>,
    c: DMatrix<f64>,
    h: DMatrix<f64>,
    k_x: DMatrix<f64>,
    k_i: DMatrix<f64>,
    n_x: DMatrix<f64>,
    n_u: DMatrix<f64>,
    regulator: Lqr,
    filter: KalmanFilter,
    // Running state and scratch (sized at design, reused).
    x_hat: DVector<f64>,
    x_i: DVector<f64>,
    dx: DVector<f64>,
    innovation: DVector<f64>,
    next: DVector<f64>,
    u: DVector<f64>,
}

/// Designs the LQG servo of the sampled plant (Φ, Γ, C) with integrators on the measured outputs H y
/// (module documentation), with the default Riccati options.
///
/// * `plant`: Φ, Γ, C and T_s;
/// * `h`: H, n_I × p;
/// * `weights`: Q, R, Qn, Rn;
/// * `reference`: how r enters the control law.
///
/// # Errors
/// [`LqgError::DimensionMismatch`] or [`LqgError::NonFinite`] naming the argument,
/// [`LqgError::SampleTime`], [`LqgError::NotStabilizable`] (of (Φ_a, Γ_a)),
/// [`LqgError::NotDetectable`] (of (C, Φ)), [`LqgError::Regulator`] or [`LqgError::Estimator`] for
/// other Riccati failures (not symmetric, not positive definite, no stabilizing solution),
/// [`LqgError::NoEquilibrium`] (with [`ServoReference::Equilibrium`] only).
///
/// ```
/// use control::{LqgWeights, SampledPlant, ServoReference, lqg_servo, zoh};
/// use nalgebra::{DMatrix, dmatrix};
///
/// // A double integrator x'' = u, position measured and integrated, sampled at 10 ms.
/// let ts = 0.01;
/// let (phi, gamma) = zoh(&dmatrix![0.0, 1.0; 0.0, 0.0], &dmatrix![0.0; 1.0], ts).unwrap();
/// let weights = LqgWeights {
///     q: DMatrix::from_diagonal(&nalgebra::dvector![100.0, 1.0, 100.0]) * ts,
///     r: dmatrix![1.0] * ts,
///     qn: dmatrix![1e-8, 0.0; 0.0, 1e-6],
///     rn: dmatrix![1e-6],
/// };
/// let h = dmatrix![1.0]; // integrate the measured position
/// let reference = ServoReference::Equilibrium;
/// let c = dmatrix![1.0, 0.0];
/// let plant = SampledPlant { phi: &phi, gamma: &gamma, c: &c, sample_time: ts };
/// let mut ctl = lqg_servo(plant, &h, &weights, reference).unwrap();
/// let mut x = nalgebra::dvector![0.0, 0.0];
/// for _ in 0..3000 {
///     let u = ctl.step(&[1.0], &[x[0]]).unwrap()[0] + 0.5; // a constant input disturbance
///     x = &phi * &x + &gamma * u;
/// }
/// assert!((x[0] - 1.0).abs() < 1e-9); // integral action: no steady-state error
/// ```
pub fn lqg_servo(
    plant: SampledPlant<'_>,
    h: &DMatrix<f64>,
    weights: &LqgWeights,
    reference: ServoReference,
) -> Result<DiscreteController, LqgError> {
    lqg_servo_with(plant, h, weights, reference, &RiccatiOptions::default())
}

/// Maps a shape or finiteness failure of [`check_matrix`] to the LQG error.
fn checked(what: &'static str, m: &DMatrix<f64>, expected: (usize, usize)) -> Result<(), LqgError> {
    check_matrix(what, m, expected).map_err(|e| match e {
        ControlError::DimensionMismatch {
            what,
            expected,
            got,
        } => LqgError::DimensionMismatch {
            what,
            expected,
            got,
        },
        _ => LqgError::NonFinite { what },
    })
}

/// [`lqg_servo`] with explicit Riccati options (for both equations).
pub fn lqg_servo_with(
    plant: SampledPlant<'_>,
    h: &DMatrix<f64>,
    weights: &LqgWeights,
    reference: ServoReference,
    options: &RiccatiOptions,
) -> Result<DiscreteController, LqgError> {
    let SampledPlant {
        phi,
        gamma,
        c,
        sample_time,
    } = plant;
    let n = phi.nrows();
    let m = gamma.ncols();
    let p = c.nrows();
    let ni = h.nrows();
    checked("Φ", phi, (n, n))?;
    checked("Γ", gamma, (n, m))?;
    checked("C", c, (p, n))?;
    checked("H", h, (ni, p))?;
    checked("Q", &weights.q, (n + ni, n + ni))?;
    checked("R", &weights.r, (m, m))?;
    checked("Qn", &weights.qn, (n, n))?;
    checked("Rn", &weights.rn, (p, p))?;
    if !(sample_time.is_finite() && sample_time > 0.0) {
        return Err(LqgError::SampleTime(sample_time));
    }
    if reference == ServoReference::Equilibrium && m != ni {
        return Err(LqgError::NoEquilibrium {
            inputs: m,
            integrated: ni,
        });
    }
    let c_e = h * c;
    let (phi_a, gamma_a) = augmented_plant(phi, gamma, &c_e, sample_time);
    let regulator = dlqr_with(&phi_a, &gamma_a, &weights.q, &weights.r, None, options).map_err(
        |e| match e {
            ControlError::NotStabilizable { eigenvalue } => {
                LqgError::NotStabilizable { eigenvalue }
            }
            other => LqgError::Regulator(other),
        },
    )?;
    let filter =
        dkalman_with(phi, c, &weights.qn, &weights.rn, None, options).map_err(|e| match e {
            ControlError::NotDetectable { eigenvalue } => LqgError::NotDetectable { eigenvalue },
            other => LqgError::Estimator(other),
        })?;
    let (n_x, n_u) = match reference {
        ServoReference::IntegratorOnly => (DMatrix::zeros(n, ni), DMatrix::zeros(m, ni)),
        ServoReference::Equilibrium => reference_equilibrium(phi, gamma, &c_e)?,
    };
    let k_x = regulator.k.columns(0, n).clone_owned();
    let k_i = regulator.k.columns(n, ni).clone_owned();
    Ok(DiscreteController {
        sample_time,
        phi: phi.clone(),
        gamma: gamma.clone(),
        c: c.clone(),
        h: h.clone(),
        k_x,
        k_i,
        n_x,
        n_u,
        regulator,
        filter,
        x_hat: DVector::zeros(n),
        x_i: DVector::zeros(ni),
        dx: DVector::zeros(n),
        innovation: DVector::zeros(p),
        next: DVector::zeros(n),
        u: DVector::zeros(m),
    })
}

/// (N_x, N_u) from [[Φ − I, Γ], [C_e, 0]] [N_x; N_u] = [0; I].
fn reference_equilibrium(
    phi: &DMatrix<f64>,
    gamma: &DMatrix<f64>,
    c_e: &DMatrix<f64>,
) -> Result<(DMatrix<f64>, DMatrix<f64>), LqgError> {
    let (n, m, ni) = (phi.nrows(), gamma.ncols(), c_e.nrows());
    let none = LqgError::NoEquilibrium {
        inputs: m,
        integrated: ni,
    };
    if m != ni {
        return Err(none);
    }
    let mut e = DMatrix::<f64>::zeros(n + ni, n + m);
    e.view_mut((0, 0), (n, n))
        .copy_from(&(phi - DMatrix::identity(n, n)));
    e.view_mut((0, n), (n, m)).copy_from(gamma);
    e.view_mut((n, 0), (ni, n)).copy_from(c_e);
    let mut rhs = DMatrix::<f64>::zeros(n + ni, ni);
    rhs.view_mut((n, 0), (ni, ni))
        .copy_from(&DMatrix::identity(ni, ni));
    let solution = e
        .lu()
        .solve(&rhs)
        .filter(|s| s.iter().all(|v| v.is_finite()))
        .ok_or(none)?;
    Ok((
        solution.rows(0, n).clone_owned(),
        solution.rows(n, m).clone_owned(),
    ))
}

/// The plant augmented with the integrators, (Φ_a, Γ_a) = ([[Φ, 0], [−T_s C_e, I]], [Γ; 0]).
fn augmented_plant(
    phi: &DMatrix<f64>,
    gamma: &DMatrix<f64>,
    c_e: &DMatrix<f64>,
    sample_time: f64,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let (n, m, ni) = (phi.nrows(), gamma.ncols(), c_e.nrows());
    let mut phi_a = DMatrix::<f64>::identity(n + ni, n + ni);
    phi_a.view_mut((0, 0), (n, n)).copy_from(phi);
    phi_a
        .view_mut((n, 0), (ni, n))
        .copy_from(&(c_e * -sample_time));
    let mut gamma_a = DMatrix::<f64>::zeros(n + ni, m);
    gamma_a.view_mut((0, 0), (n, m)).copy_from(gamma);
    (phi_a, gamma_a)
}

impl DiscreteController {
    /// One sample: with the reference `r` (length n_I, the units of H y) and the measurements `y`
    /// (length p) at t_k, returns u\[k\] (length m) = −K_x(x̂ − N_x r) − K_I x_I + N_u r, then advances
    /// x̂ ← Φx̂ + Γu + L(y − Cx̂) and x_I ← x_I + T_s(r − Hy). No heap allocation.
    ///
    /// # Errors
    /// [`LqgError::DimensionMismatch`] naming `r` or `y`, [`LqgError::NonFinite`] for a non-finite
    /// entry of either; the state is then left unchanged.
    pub fn step(&mut self, r: &[f64], y: &[f64]) -> Result<&[f64], LqgError> {
        let (n, ni, p) = (self.phi.nrows(), self.h.nrows(), self.c.nrows());
        for (what, v, len) in [("r", r, ni), ("y", y, p)] {
            if v.len() != len {
                return Err(LqgError::DimensionMismatch {
                    what,
                    expected: (len, 1),
                    got: (v.len(), 1),
                });
            }
            if v.iter().any(|x| !x.is_finite()) {
                return Err(LqgError::NonFinite { what });
            }
        }
        // dx = x̂ − N_x r.
        for i in 0..n {
            let mut v = self.x_hat[i];
            for (j, rj) in r.iter().enumerate() {
                v -= self.n_x[(i, j)] * rj;
            }
            self.dx[i] = v;
        }
        // u = −K_x dx − K_I x_I + N_u r.
        for a in 0..self.u.len() {
            let mut v = 0.0;
            for i in 0..n {
                v -= self.k_x[(a, i)] * self.dx[i];
            }
            for (j, rj) in r.iter().enumerate() {
                v += self.n_u[(a, j)] * rj - self.k_i[(a, j)] * self.x_i[j];
            }
            self.u[a] = v;
        }
        // Innovation y − C x̂.
        for (k, yk) in y.iter().enumerate() {
            let mut v = *yk;
            for i in 0..n {
                v -= self.c[(k, i)] * self.x_hat[i];
            }
            self.innovation[k] = v;
        }
        // x̂ ← Φ x̂ + Γ u + L (y − C x̂).
        let l = &self.filter.predictor_gain;
        for i in 0..n {
            let mut v = 0.0;
            for j in 0..n {
                v += self.phi[(i, j)] * self.x_hat[j];
            }
            for (a, ua) in self.u.iter().enumerate() {
                v += self.gamma[(i, a)] * ua;
            }
            for k in 0..p {
                v += l[(i, k)] * self.innovation[k];
            }
            self.next[i] = v;
        }
        std::mem::swap(&mut self.x_hat, &mut self.next);
        // x_I ← x_I + T_s (r − H y).
        for (j, rj) in r.iter().enumerate() {
            let mut z = 0.0;
            for (k, yk) in y.iter().enumerate() {
                z += self.h[(j, k)] * yk;
            }
            self.x_i[j] += self.sample_time * (rj - z);
        }
        Ok(self.u.as_slice())
    }

    /// Resets the estimate x̂ and the integrators x_I to zero (the plant at rest at the origin).
    pub fn reset(&mut self) {
        self.x_hat.fill(0.0);
        self.x_i.fill(0.0);
    }

    /// The sample time T_s (s).
    pub fn sample_time(&self) -> f64 {
        self.sample_time
    }

    /// The current prediction x̂[k|k−1] (length n).
    pub fn estimate(&self) -> &DVector<f64> {
        &self.x_hat
    }

    /// The integrator states x_I (length n_I).
    pub fn integral(&self) -> &DVector<f64> {
        &self.x_i
    }

    /// K_x, m × n: the state-feedback gain on x̂.
    pub fn state_gain(&self) -> &DMatrix<f64> {
        &self.k_x
    }

    /// K_I, m × n_I: the gain on the integrators.
    pub fn integral_gain(&self) -> &DMatrix<f64> {
        &self.k_i
    }

    /// L, n × p: the Kalman predictor gain.
    pub fn predictor_gain(&self) -> &DMatrix<f64> {
        &self.filter.predictor_gain
    }

    /// (N_x, N_u), n × n_I and m × n_I: the reference equilibrium per unit of r (zero for
    /// [`ServoReference::IntegratorOnly`]).
    pub fn reference_gains(&self) -> (&DMatrix<f64>, &DMatrix<f64>) {
        (&self.n_x, &self.n_u)
    }

    /// C_e = HC, n_I × n: the integrated outputs as rows on the state.
    pub fn integrated_output(&self) -> DMatrix<f64> {
        &self.h * &self.c
    }

    /// (Φ_a, Γ_a): the plant augmented with the integrators.
    pub fn augmented_plant(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        augmented_plant(
            &self.phi,
            &self.gamma,
            &self.integrated_output(),
            self.sample_time,
        )
    }

    /// The regulator design on (Φ_a, Γ_a): K_a = [K_x, K_I], X, eig(Φ_a − Γ_a K_a), the DARE residual.
    pub fn regulator(&self) -> &Lqr {
        &self.regulator
    }

    /// The Kalman filter design on (Φ, C): L, M, P, Z, eig(Φ − LC), the DARE residual.
    pub fn filter(&self) -> &KalmanFilter {
        &self.filter
    }

    /// The eigenvalues of the whole loop: eig(Φ_a − Γ_a K_a) followed by eig(Φ − LC) (the separation
    /// principle, module documentation), length 2n + n_I.
    pub fn closed_loop_eigenvalues(&self) -> Vec<Complex<f64>> {
        self.regulator
            .closed_loop_eigenvalues
            .iter()
            .chain(self.filter.estimator_eigenvalues.iter())
            .copied()
            .collect()
    }
}
