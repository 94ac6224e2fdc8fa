//! Algebraic Riccati equations: structure-preserving doubling, refined by Newton's method.
//!
//! Both equations carry an optional cross weight N (n × m); R (m × m) must be symmetric positive
//! definite and Q (n × n) symmetric:
//!
//! * continuous (CARE): AᵀX + XA − (XB + N)R⁻¹(BᵀX + Nᵀ) + Q = 0, gain K = R⁻¹(BᵀX + Nᵀ);
//! * discrete (DARE): AᵀXA − X − (AᵀXB + N)(R + BᵀXB)⁻¹(BᵀXA + Nᵀ) + Q = 0,
//!   gain K = (R + BᵀXB)⁻¹(BᵀXA + Nᵀ).
//!
//! The solution returned is the stabilizing one: A − BK has all its eigenvalues in the open left half
//! plane, or in the open unit disc. It exists and is unique when (A, B) is stabilizable and, for
//! Q₀ ≥ 0, (Q₀, A₀) has no unobservable mode on the stability boundary, where A₀ = A − BR⁻¹Nᵀ and
//! Q₀ = Q − NR⁻¹Nᵀ (detectability of (Q₀, A₀) is sufficient, not necessary).
//!
//! # Algorithm
//!
//! 1. **Reduction.** With the Cholesky factor R = LLᵀ: G = BR⁻¹Bᵀ, A₀ and Q₀ as above. Both equations
//!    become X = A₀ᵀX(I + GX)⁻¹A₀ + Q₀ (discrete) or A₀ᵀX + XA₀ − XGX + Q₀ = 0 (continuous).
//! 2. **Cayley transform (continuous only).** For a shift γ > 0, with A_γ = A₀ − γI and
//!    V = A_γ + G A_γ⁻ᵀ Q₀, the Hamiltonian pencil maps to a symplectic pencil in standard form with
//!    E₀ = I + 2γV⁻¹, G₀ = 2γV⁻¹GA_γ⁻ᵀ, H₀ = 2γV⁻ᵀQ₀A_γ⁻¹ (Chu, Fan, Lin 2005, *Linear Algebra Appl.*
//!    396, 55–80). Its stable eigenvalues are (μ + γ)/(μ − γ) for the closed-loop eigenvalues μ, and its
//!    stabilizing solution is the CARE's X. G₀ and H₀ are positive semidefinite whenever G and Q₀ are.
//!    γ is chosen from √(‖A₀‖²_F + ‖G‖_F‖Q₀‖_F) (exact for n = 1, an upper estimate of the eigenvalue
//!    magnitudes otherwise) and a few multiples of it, as the first with κ₁(A_γ) and κ₁(V) below 10³.
//!    For the DARE, E₀ = A₀, G₀ = G, H₀ = Q₀.
//! 3. **Doubling (SDA).** With W_k = I + G_kH_k:
//!    E_{k+1} = E_kW_k⁻¹E_k, G_{k+1} = G_k + E_kW_k⁻¹G_kE_kᵀ, H_{k+1} = H_k + E_kᵀH_kW_k⁻¹E_k
//!    (Chu, Fan, Lin, Wang 2004, *Int. J. Control* 77, 767–788). H_k converges quadratically to X when
//!    no eigenvalue lies on the boundary: step k accounts for 2ᵏ steps of the fixed-point iteration,
//!    so lightly damped or finely sampled systems need only a few more steps.
//! 4. **Newton refinement.** Kleinman (1968) for the CARE, Hewer (1971) for the DARE, in the original
//!    (unreduced) equation: with A_c = A − BK(X) solve A_cᵀΔ + ΔA_c + Res(X) = 0, or
//!    A_cᵀΔA_c − Δ + Res(X) = 0, by [`solve_lyapunov`] or [`solve_stein`], and step to X + Δ; the
//!    iterate with the smallest relative residual is kept, and the refinement stops after two steps
//!    without improvement.
//! 5. **Recovery.** The doubling is a finite-horizon recursion with zero terminal cost, so when
//!    (Q₀, A₀) has an unobservable mode outside the stability region (Q = 0 with A unstable, say) it
//!    converges to a solution that is not stabilizing. Then, if no cause is found (below), the doubling
//!    is rerun with Q₀ + 10⁻⁶ s I (s = max(‖Q₀‖_F, ‖A₀‖²_F/‖G‖_F)), which is detectable, and Newton's
//!    method on the original equation (up to 60 steps) removes the regularisation: from a stabilizing
//!    gain its iterates stay stabilizing and decrease monotonically to the stabilizing solution, with
//!    no detectability assumption.
//! 6. **Checks.** A − BK must be stable, and the relative residual at most
//!    [`RiccatiOptions::residual_tolerance`].
//!
//! Non-stabilizable input is caught before the iteration by a strict PBH test (an eigenvalue of A
//! outside the open stability region, to rounding, with |wᴴB| ≤ 10⁻¹⁰‖w‖‖B‖ for its left eigenvectors
//! w). When the iteration fails, the same test with loose tolerances, and its dual on (Q₀, A₀) for
//! boundary modes, name the cause.
//!
//! # Relative residual
//!
//! ‖Res(X)‖_F / (‖Q‖_F + ‖AᵀX‖_F + ‖XA‖_F + ‖(XB + N)K‖_F) for the CARE and
//! ‖Res(X)‖_F / (‖Q‖_F + ‖X‖_F + ‖AᵀXA‖_F + ‖(AᵀXB + N)K‖_F) for the DARE, Res being the left-hand side.

use super::{ControlError, Time, check_matrix, norm1, symmetric, symmetrize};
use nalgebra::linalg::{Cholesky, SVD, Schur};
use nalgebra::{Complex, DMatrix, DVector, Dyn};

/// Options of the Riccati solvers; [`Default`] gives the values stated per field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RiccatiOptions {
    /// Maximum number of doubling steps (default 100). Step k stands for 2ᵏ fixed-point steps, so the
    /// limit is reached only when an eigenvalue lies on, or within rounding of, the stability boundary.
    pub max_doubling_steps: usize,
    /// The doubling stops when ‖H_{k+1} − H_k‖_F ≤ `doubling_tolerance`·‖H_{k+1}‖_F (default 10⁻¹⁴),
    /// or when that relative change is below 10⁻⁹ and no longer decreasing (rounding level).
    pub doubling_tolerance: f64,
    /// Maximum number of Newton refinement steps (default 4; 0 turns refinement off). The recovery
    /// (step 5 of the module documentation) takes up to 60 whatever this is.
    pub max_newton_steps: usize,
    /// The largest relative residual accepted (default 10⁻⁸); above it the solver returns
    /// [`ControlError::NoConvergence`].
    pub residual_tolerance: f64,
}

impl Default for RiccatiOptions {
    fn default() -> Self {
        RiccatiOptions {
            max_doubling_steps: 100,
            doubling_tolerance: 1e-14,
            max_newton_steps: 4,
            residual_tolerance: 1e-8,
        }
    }
}

/// The stabilizing solution of an algebraic Riccati equation.
#[derive(Debug, Clone, PartialEq)]
pub struct RiccatiSolution {
    /// X, n × n, symmetric.
    pub x: DMatrix<f64>,
    /// K, m × n: R⁻¹(BᵀX + Nᵀ) (continuous) or (R + BᵀXB)⁻¹(BᵀXA + Nᵀ) (discrete).
    pub gain: DMatrix<f64>,
    /// The eigenvalues of A − BK, length n, in no particular order.
    pub closed_loop_eigenvalues: DVector<Complex<f64>>,
    /// ‖Res(X)‖_F over the sum of the norms of its terms (see the module documentation).
    pub relative_residual: f64,
    /// Doubling steps taken (both runs when the recovery, step 5 of the module documentation, ran).
    pub doubling_steps: usize,
    /// Newton steps up to the returned iterate (the one with the smallest residual).
    pub newton_steps: usize,
}

/// Solves the continuous-time algebraic Riccati equation AᵀX + XA − (XB + N)R⁻¹(BᵀX + Nᵀ) + Q = 0 for
/// its stabilizing solution, with the default [`RiccatiOptions`].
///
/// * `a`: A, n × n; `b`: B, n × m;
/// * `q`: Q, n × n symmetric; `r`: R, m × m symmetric positive definite;
/// * `n`: the cross weight N, n × m, or `None` for zero.
///
/// Method: Cayley transform and structure-preserving doubling, then Newton–Kleinman refinement (module
/// documentation). Errors: [`ControlError::DimensionMismatch`], [`ControlError::NonFinite`],
/// [`ControlError::NotSymmetric`], [`ControlError::NotPositiveDefinite`] for the input;
/// [`ControlError::NotStabilizable`], [`ControlError::NoStabilizingSolution`],
/// [`ControlError::NoConvergence`], [`ControlError::Singular`] for the problem.
///
/// ```
/// use control::solve_care;
/// use nalgebra::dmatrix;
///
/// // x' = ax + bu, cost ∫ qx² + ru² dt: X = (a + √(a² + b²q/r)) r/b².
/// let (a, b, q, r) = (1.0_f64, 2.0_f64, 3.0_f64, 0.5_f64);
/// let s = solve_care(&dmatrix![a], &dmatrix![b], &dmatrix![q], &dmatrix![r], None).unwrap();
/// let exact = (a + (a * a + b * b * q / r).sqrt()) * r / (b * b);
/// assert!((s.x[(0, 0)] - exact).abs() < 1e-14 * exact);
/// ```
pub fn solve_care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n: Option<&DMatrix<f64>>,
) -> Result<RiccatiSolution, ControlError> {
    solve_care_with(a, b, q, r, n, &RiccatiOptions::default())
}

/// [`solve_care`] with explicit options.
pub fn solve_care_with(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n: Option<&DMatrix<f64>>,
    options: &RiccatiOptions,
) -> Result<RiccatiSolution, ControlError> {
    Problem::new(Time::Continuous, a, b, q, r, n)?.solve(options)
}

/// Solves the discrete-time algebraic Riccati equation
/// AᵀXA − X − (AᵀXB + N)(R + BᵀXB)⁻¹(BᵀXA + Nᵀ) + Q = 0 for its stabilizing solution, with the default
/// [`RiccatiOptions`].
///
/// Arguments and errors as for [`solve_care`]; in addition [`ControlError::NotPositiveDefinite`] names
/// `R + BᵀXB` should that fail to be positive definite at an iterate. A may be singular. Method:
/// structure-preserving doubling, then Hewer's Newton refinement (module documentation).
///
/// ```
/// use control::solve_dare;
/// use nalgebra::dmatrix;
///
/// // x⁺ = ax + bu: b²X² + (r − a²r − qb²)X − qr = 0.
/// let (a, b, q, r) = (1.5_f64, 0.5_f64, 2.0_f64, 1.0_f64);
/// let s = solve_dare(&dmatrix![a], &dmatrix![b], &dmatrix![q], &dmatrix![r], None).unwrap();
/// let p = r - a * a * r - q * b * b;
/// let exact = (-p + (p * p + 4.0 * b * b * q * r).sqrt()) / (2.0 * b * b);
/// assert!((s.x[(0, 0)] - exact).abs() < 1e-13 * exact);
/// ```
pub fn solve_dare(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n: Option<&DMatrix<f64>>,
) -> Result<RiccatiSolution, ControlError> {
    solve_dare_with(a, b, q, r, n, &RiccatiOptions::default())
}

/// [`solve_dare`] with explicit options.
pub fn solve_dare_with(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n: Option<&DMatrix<f64>>,
    options: &RiccatiOptions,
) -> Result<RiccatiSolution, ControlError> {
    Problem::new(Time::Discrete, a, b, q, r, n)?.solve(options)
}

/// Tolerances of the PBH tests.
#[derive(Debug, Clone, Copy)]
struct Pbh {
    /// Eigenvalues within `band` of the boundary count as on it: relative to ‖A‖_F for continuous time,
    /// absolute on |λ| for discrete time.
    band: f64,
    /// Singular values of A − λI below `null`·‖A‖_F span its (left) null space (at least one vector is
    /// always taken).
    null: f64,
    /// The mode is unreached when σ_k(WᴴB)/‖B‖_F ≤ `reach` (W: the k null vectors).
    reach: f64,
}

/// Before the iteration: only what is certain to rounding.
const PBH_STRICT: Pbh = Pbh {
    band: 100.0 * f64::EPSILON,
    null: 1e-12,
    reach: 1e-10,
};
/// After a failure, to name its cause: defective eigenvalues move by ~ε^{1/k}.
const PBH_LOOSE: Pbh = Pbh {
    band: 1e-5,
    null: 1e-6,
    reach: 1e-6,
};

/// Relative size of the identity added to Q₀ in the recovery (step 5).
const REGULARISATION: f64 = 1e-6;
/// Newton steps allowed in the recovery (step 5).
const RECOVERY_NEWTON_STEPS: usize = 60;

/// A validated Riccati problem in the original variables.
pub(crate) struct Problem {
    time: Time,
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    q: DMatrix<f64>,
    r: DMatrix<f64>,
    n: DMatrix<f64>,
    r_chol: Cholesky<f64, Dyn>,
}

/// The reduced data of step 1: A₀, G = BR⁻¹Bᵀ, Q₀.
struct Reduced {
    a0: DMatrix<f64>,
    g: DMatrix<f64>,
    q0: DMatrix<f64>,
}

/// A symplectic pencil in standard form, [[E, 0], [−H, I]] − λ[[I, G], [0, Eᵀ]], G and H symmetric.
struct Pencil {
    e: DMatrix<f64>,
    g: DMatrix<f64>,
    h: DMatrix<f64>,
}

/// X evaluated in the original equation.
#[derive(Clone)]
struct Evaluation {
    gain: DMatrix<f64>,
    residual: DMatrix<f64>,
    relative_residual: f64,
    a_closed: DMatrix<f64>,
}

/// Why the doubling stopped without converging.
enum DoublingFailure {
    /// I + G_kH_k was singular.
    Singular,
    /// An iterate had a non-finite entry at this step.
    NonFinite(usize),
    /// The step limit was reached; the last H.
    NotConverged(usize, DMatrix<f64>),
}

impl Problem {
    /// Checks shapes, finiteness, the symmetry of Q and R and the definiteness of R.
    pub(crate) fn new(
        time: Time,
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        q: &DMatrix<f64>,
        r: &DMatrix<f64>,
        n: Option<&DMatrix<f64>>,
    ) -> Result<Self, ControlError> {
        let ns = a.nrows();
        check_matrix("A", a, (ns, ns))?;
        let m = b.ncols();
        check_matrix("B", b, (ns, m))?;
        check_matrix("Q", q, (ns, ns))?;
        check_matrix("R", r, (m, m))?;
        let n = match n {
            Some(n) => {
                check_matrix("N", n, (ns, m))?;
                n.clone()
            }
            None => DMatrix::zeros(ns, m),
        };
        let q = symmetric("Q", q)?;
        let r = symmetric("R", r)?;
        let r_chol =
            Cholesky::new(r.clone()).ok_or(ControlError::NotPositiveDefinite { what: "R" })?;
        Ok(Problem {
            time,
            a: a.clone(),
            b: b.clone(),
            q,
            r,
            n,
            r_chol,
        })
    }

    /// Solves the equation (steps 1–6 of the module documentation).
    pub(crate) fn solve(&self, options: &RiccatiOptions) -> Result<RiccatiSolution, ControlError> {
        check_options(options)?;
        let ns = self.a.nrows();
        let m = self.b.ncols();
        if ns == 0 {
            return Ok(RiccatiSolution {
                x: DMatrix::zeros(0, 0),
                gain: DMatrix::zeros(m, 0),
                closed_loop_eigenvalues: DVector::zeros(0),
                relative_residual: 0.0,
                doubling_steps: 0,
                newton_steps: 0,
            });
        }
        if let Some(eigenvalue) = unreached_mode(&self.a, &self.b, self.time, false, PBH_STRICT)? {
            return Err(ControlError::NotStabilizable { eigenvalue });
        }
        let reduced = self.reduce()?;
        let (x, mut steps) = self.doubling_solution(&reduced, options)?;
        let (mut x, mut eval, mut newton_steps) = self.refine(x, options.max_newton_steps, 2)?;
        let mut closed_loop_eigenvalues = eigenvalues(&eval.a_closed, "A − BK")?;
        if let Some(&eigenvalue) = closed_loop_eigenvalues
            .iter()
            .find(|z| !self.time.is_stable(**z))
        {
            if let Some(cause) = self.diagnose(&reduced) {
                return Err(cause);
            }
            // Step 5: (Q₀, A₀) has an unobservable mode outside the stability region, so the doubling
            // (a finite-horizon recursion from zero terminal cost) converged to a non-stabilizing
            // solution. Regularise Q₀ to make it detectable, solve, and let Newton's method, which keeps
            // a stabilizing gain stabilizing and converges monotonically to the stabilizing solution
            // (Kleinman 1968, Hewer 1971), remove the regularisation.
            let failure = ControlError::NoStabilizingSolution { eigenvalue };
            let scale = if reduced.g.norm() > 0.0 {
                reduced
                    .q0
                    .norm()
                    .max(reduced.a0.norm_squared() / reduced.g.norm())
            } else {
                reduced.q0.norm()
            };
            if !(scale > 0.0 && scale.is_finite()) {
                return Err(failure);
            }
            let regularised = Reduced {
                q0: &reduced.q0 + DMatrix::identity(ns, ns) * (REGULARISATION * scale),
                ..reduced
            };
            let Ok((x_reg, more_steps)) = self.doubling_solution(&regularised, options) else {
                return Err(failure);
            };
            steps += more_steps;
            (x, eval, newton_steps) = self.refine(x_reg, RECOVERY_NEWTON_STEPS, 5)?;
            closed_loop_eigenvalues = eigenvalues(&eval.a_closed, "A − BK")?;
            if closed_loop_eigenvalues
                .iter()
                .any(|z| !self.time.is_stable(*z))
            {
                return Err(failure);
            }
        }
        if eval.relative_residual.is_nan() || eval.relative_residual > options.residual_tolerance {
            return Err(ControlError::NoConvergence {
                iterations: steps,
                residual: eval.relative_residual,
            });
        }
        Ok(RiccatiSolution {
            x,
            gain: eval.gain,
            closed_loop_eigenvalues,
            relative_residual: eval.relative_residual,
            doubling_steps: steps,
            newton_steps,
        })
    }

    /// Steps 2–3: the Cayley transform (continuous time) and the doubling iteration; a failure is
    /// named by [`Problem::diagnose`] where it can be.
    fn doubling_solution(
        &self,
        reduced: &Reduced,
        options: &RiccatiOptions,
    ) -> Result<(DMatrix<f64>, usize), ControlError> {
        let pencil = match self.time {
            Time::Continuous => cayley(reduced)?,
            Time::Discrete => Pencil {
                e: reduced.a0.clone(),
                g: reduced.g.clone(),
                h: reduced.q0.clone(),
            },
        };
        doubling(pencil, options).map_err(|failure| {
            let fallback = match failure {
                DoublingFailure::Singular => ControlError::Singular {
                    what: "I + G_k H_k in the doubling iteration",
                },
                DoublingFailure::NonFinite(k) => ControlError::NoConvergence {
                    iterations: k,
                    residual: f64::INFINITY,
                },
                DoublingFailure::NotConverged(k, h) => ControlError::NoConvergence {
                    iterations: k,
                    residual: self
                        .evaluate(&symmetrize(&h))
                        .map_or(f64::INFINITY, |e| e.relative_residual),
                },
            };
            self.diagnose(reduced).unwrap_or(fallback)
        })
    }

    /// Step 4: Newton's method from `x`, at most `max_steps` steps; returns the iterate with the smallest
    /// relative residual, its evaluation and the number of steps taken to it. Stops at rounding level,
    /// after `patience` steps without improvement, or when a step cannot be computed.
    fn refine(
        &self,
        x: DMatrix<f64>,
        max_steps: usize,
        patience: usize,
    ) -> Result<(DMatrix<f64>, Evaluation, usize), ControlError> {
        let mut eval = self.evaluate(&x)?;
        let mut best = (x.clone(), eval.clone(), 0);
        let mut current = x;
        let mut stalled = 0;
        for step in 1..=max_steps {
            if best.1.relative_residual <= f64::EPSILON || stalled >= patience {
                break;
            }
            let delta = match self.time {
                Time::Continuous => solve_lyapunov(&eval.a_closed, &eval.residual),
                Time::Discrete => solve_stein(&eval.a_closed, &eval.residual),
            };
            let Ok(delta) = delta else { break };
            current = symmetrize(&(&current + delta));
            let Ok(next) = self.evaluate(&current) else {
                break;
            };
            eval = next;
            if eval.relative_residual < best.1.relative_residual {
                best = (current.clone(), eval.clone(), step);
                stalled = 0;
            } else {
                stalled += 1;
            }
        }
        Ok(best)
    }

    /// Step 1: G = FFᵀ with F = BL⁻ᵀ, A₀ = A − FÑᵀ and Q₀ = Q − ÑÑᵀ with Ñ = NL⁻ᵀ.
    fn reduce(&self) -> Result<Reduced, ControlError> {
        let l = self.r_chol.l();
        let singular = ControlError::Singular {
            what: "the Cholesky factor of R",
        };
        let ft = l
            .solve_lower_triangular(&self.b.transpose())
            .ok_or(singular.clone())?;
        let nt = l
            .solve_lower_triangular(&self.n.transpose())
            .ok_or(singular)?;
        let g = symmetrize(&(ft.transpose() * &ft));
        let a0 = &self.a - ft.transpose() * &nt;
        let q0 = symmetrize(&(&self.q - nt.transpose() * &nt));
        Ok(Reduced { a0, g, q0 })
    }

    /// K(X), the residual of the original equation, its relative size and A − BK.
    fn evaluate(&self, x: &DMatrix<f64>) -> Result<Evaluation, ControlError> {
        if x.iter().any(|v| !v.is_finite()) {
            return Err(ControlError::NonFinite {
                what: "the Riccati iterate X",
            });
        }
        let (gain, residual, denominator) = match self.time {
            Time::Continuous => {
                let xb_n = x * &self.b + &self.n;
                let gain = self.r_chol.solve(&xb_n.transpose());
                let atx = self.a.transpose() * x;
                let quadratic = xb_n * &gain;
                let residual = &atx + atx.transpose() - &quadratic + &self.q;
                let atx_norm = atx.norm();
                (
                    gain,
                    residual,
                    self.q.norm() + 2.0 * atx_norm + quadratic.norm(),
                )
            }
            Time::Discrete => {
                let btx = self.b.transpose() * x;
                let s = symmetrize(&(&self.r + &btx * &self.b));
                let s_chol = Cholesky::new(s)
                    .ok_or(ControlError::NotPositiveDefinite { what: "R + BᵀXB" })?;
                let rhs = &btx * &self.a + self.n.transpose();
                let gain = s_chol.solve(&rhs);
                let atxa = self.a.transpose() * x * &self.a;
                let quadratic = rhs.transpose() * &gain;
                let residual = &atxa - x - &quadratic + &self.q;
                (
                    gain,
                    residual,
                    self.q.norm() + x.norm() + atxa.norm() + quadratic.norm(),
                )
            }
        };
        let residual = symmetrize(&residual);
        let norm = residual.norm();
        let relative_residual = if denominator > 0.0 {
            norm / denominator
        } else {
            norm
        };
        let a_closed = &self.a - &self.b * &gain;
        Ok(Evaluation {
            gain,
            residual,
            relative_residual,
            a_closed,
        })
    }

    /// After a failure, its cause if one is found: a loose PBH test for stabilizability
    /// ([`ControlError::NotStabilizable`]), then for unobservable boundary modes of (Q₀, A₀)
    /// ([`ControlError::NoStabilizingSolution`]).
    fn diagnose(&self, reduced: &Reduced) -> Option<ControlError> {
        if let Ok(Some(eigenvalue)) = unreached_mode(&self.a, &self.b, self.time, false, PBH_LOOSE)
        {
            return Some(ControlError::NotStabilizable { eigenvalue });
        }
        // Observability of (Q₀, A₀) is controllability of (A₀ᵀ, Q₀).
        if let Ok(Some(eigenvalue)) = unreached_mode(
            &reduced.a0.transpose(),
            &reduced.q0,
            self.time,
            true,
            PBH_LOOSE,
        ) {
            return Some(ControlError::NoStabilizingSolution { eigenvalue });
        }
        None
    }
}

fn check_options(options: &RiccatiOptions) -> Result<(), ControlError> {
    if !(options.doubling_tolerance > 0.0 && options.doubling_tolerance.is_finite()) {
        return Err(ControlError::OutOfRange {
            what: "RiccatiOptions::doubling_tolerance",
            value: options.doubling_tolerance,
        });
    }
    if options.residual_tolerance.is_nan() || options.residual_tolerance <= 0.0 {
        return Err(ControlError::OutOfRange {
            what: "RiccatiOptions::residual_tolerance",
            value: options.residual_tolerance,
        });
    }
    Ok(())
}

/// Step 2: the Cayley transform of the Hamiltonian to (E₀, G₀, H₀).
fn cayley(reduced: &Reduced) -> Result<Pencil, ControlError> {
    let Reduced { a0, g, q0: h } = reduced;
    let n = a0.nrows();
    let identity = DMatrix::<f64>::identity(n, n);
    let base = (a0.norm_squared() + g.norm() * h.norm()).sqrt();
    let base = if base.is_finite() && base > 0.0 {
        base
    } else {
        1.0
    };
    let rcond = |m: &DMatrix<f64>, inv: &DMatrix<f64>| 1.0 / (norm1(m) * norm1(inv));
    let mut best: Option<(f64, f64, DMatrix<f64>, DMatrix<f64>)> = None;
    for factor in [1.0, 1.7, 0.6, 3.0, 0.35, 5.0] {
        let gamma = base * factor;
        let a_gamma = a0 - &identity * gamma;
        let Some(a_inv) = a_gamma.clone().try_inverse() else {
            continue;
        };
        let v = &a_gamma + g * a_inv.transpose() * h;
        let Some(v_inv) = v.clone().try_inverse() else {
            continue;
        };
        let score = rcond(&a_gamma, &a_inv).min(rcond(&v, &v_inv));
        if !score.is_finite() {
            continue;
        }
        if best.as_ref().is_none_or(|b| score > b.0) {
            best = Some((score, gamma, a_inv, v_inv));
        }
        if score >= 1e-3 {
            break;
        }
    }
    let singular = ControlError::Singular {
        what: "the Cayley transform (A₀ − γI or V) for every shift γ tried",
    };
    let (score, gamma, a_inv, v_inv) = best.ok_or(singular.clone())?;
    if score < 1e3 * f64::EPSILON {
        return Err(singular);
    }
    let two_gamma = 2.0 * gamma;
    let e0 = identity + &v_inv * two_gamma;
    let g0 = symmetrize(&(&v_inv * g * a_inv.transpose() * two_gamma));
    let h0 = symmetrize(&(v_inv.transpose() * h * a_inv * two_gamma));
    Ok(Pencil {
        e: e0,
        g: g0,
        h: h0,
    })
}

/// Step 3: the doubling iteration from (E₀, G₀, H₀); returns lim H_k and the number of steps.
fn doubling(
    pencil: Pencil,
    options: &RiccatiOptions,
) -> Result<(DMatrix<f64>, usize), DoublingFailure> {
    let Pencil {
        mut e,
        mut g,
        mut h,
    } = pencil;
    let n = e.nrows();
    let identity = DMatrix::<f64>::identity(n, n);
    let mut previous = f64::INFINITY;
    for k in 1..=options.max_doubling_steps {
        let lu = (&identity + &g * &h).lu();
        let (Some(w_e), Some(w_g)) = (lu.solve(&e), lu.solve(&g)) else {
            return Err(DoublingFailure::Singular);
        };
        let e_next = &e * &w_e;
        let g_next = symmetrize(&(&g + &e * w_g * e.transpose()));
        let h_next = symmetrize(&(&h + e.transpose() * &h * w_e));
        if [&e_next, &g_next, &h_next]
            .iter()
            .any(|m| m.iter().any(|v| !v.is_finite()))
        {
            return Err(DoublingFailure::NonFinite(k));
        }
        let scale = h_next.norm();
        let change = (&h_next - &h).norm();
        let change = if scale > 0.0 { change / scale } else { change };
        e = e_next;
        g = g_next;
        h = h_next;
        if change <= options.doubling_tolerance || (change < 1e-9 && change >= 0.5 * previous) {
            return Ok((h, k));
        }
        previous = change;
    }
    Err(DoublingFailure::NotConverged(options.max_doubling_steps, h))
}

/// A PBH test of (A, B): the first eigenvalue of A not in the open stability region (`boundary_only`:
/// on its boundary), both to within `tol.band`, whose left eigenvectors B does not reach.
fn unreached_mode(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    time: Time,
    boundary_only: bool,
    tol: Pbh,
) -> Result<Option<Complex<f64>>, ControlError> {
    let n = a.nrows();
    let scale = a.norm();
    let candidate = |z: &Complex<f64>| match (time, boundary_only) {
        (Time::Continuous, false) => z.re >= -tol.band * scale,
        (Time::Continuous, true) => z.re.abs() <= tol.band * scale,
        (Time::Discrete, false) => z.norm() >= 1.0 - tol.band,
        (Time::Discrete, true) => (z.norm() - 1.0).abs() <= tol.band,
    };
    let b_norm = b.norm();
    let bc = b.map(|v| Complex::new(v / b_norm.max(f64::MIN_POSITIVE), 0.0));
    for z in eigenvalues(a, "A")?
        .iter()
        .filter(|z| z.im >= 0.0 && candidate(z))
    {
        if b_norm == 0.0 {
            return Ok(Some(*z));
        }
        let shifted = DMatrix::from_fn(n, n, |i, j| {
            Complex::new(a[(i, j)], 0.0) - if i == j { *z } else { Complex::new(0.0, 0.0) }
        });
        let Some(svd) = SVD::try_new(shifted, true, false, f64::EPSILON, 1000 * n.max(1)) else {
            continue;
        };
        let Some(u) = svd.u else { continue };
        let k = svd
            .singular_values
            .iter()
            .filter(|s| **s <= tol.null * scale)
            .count()
            .max(1);
        if b.ncols() < k {
            return Ok(Some(*z));
        }
        let w = u.columns(n - k, k);
        let reach = w.adjoint() * &bc;
        let Some(s) = SVD::try_new(reach, false, false, f64::EPSILON, 1000 * n.max(1)) else {
            continue;
        };
        if s.singular_values[k - 1] <= tol.reach {
            return Ok(Some(*z));
        }
    }
    Ok(None)
}

/// The eigenvalues of the square matrix `a` from its real Schur form, in Schur order.
pub(crate) fn eigenvalues(
    a: &DMatrix<f64>,
    what: &'static str,
) -> Result<DVector<Complex<f64>>, ControlError> {
    let (_, t) = real_schur(a, what)?;
    let mut out = DVector::from_element(a.nrows(), Complex::new(0.0, 0.0));
    for (i, size) in schur_blocks(&t) {
        if size == 1 {
            out[i] = Complex::new(t[(i, i)], 0.0);
        } else {
            let (p, q, r, s) = (t[(i, i)], t[(i, i + 1)], t[(i + 1, i)], t[(i + 1, i + 1)]);
            let half_trace = 0.5 * (p + s);
            let half_diff = 0.5 * (p - s);
            let disc = half_diff * half_diff + q * r;
            let root = if disc < 0.0 {
                Complex::new(0.0, (-disc).sqrt())
            } else {
                Complex::new(disc.sqrt(), 0.0)
            };
            out[i] = Complex::new(half_trace, 0.0) + root;
            out[i + 1] = Complex::new(half_trace, 0.0) - root;
        }
    }
    Ok(out)
}

/// A = UTUᵀ with U orthogonal and T upper quasi-triangular (1 × 1 and 2 × 2 diagonal blocks).
///
/// nalgebra's Francis QR has no exceptional shifts and can stall (on a cyclic permutation matrix, for
/// one); it is then retried on QᵀAQ for fixed pseudo-random orthogonal Q.
pub(crate) fn real_schur(
    a: &DMatrix<f64>,
    what: &'static str,
) -> Result<(DMatrix<f64>, DMatrix<f64>), ControlError> {
    let n = a.nrows();
    let max_iterations = 60 * n + 100;
    if let Some(s) = Schur::try_new(a.clone(), f64::EPSILON, max_iterations) {
        return Ok(s.unpack());
    }
    for seed in 1..=3_u64 {
        let mut state = 0x9E37_79B9_7F4A_7C15_u64.wrapping_mul(seed);
        let random = DMatrix::from_fn(n, n, |_, _| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1_u64 << 53) as f64 - 0.5
        });
        let q = random.qr().q();
        if let Some(s) = Schur::try_new(q.transpose() * a * &q, f64::EPSILON, max_iterations) {
            let (u, t) = s.unpack();
            return Ok((q * u, t));
        }
    }
    Err(ControlError::SchurFailure { what })
}

/// The diagonal blocks (first index, size 1 or 2) of a real Schur form.
fn schur_blocks(t: &DMatrix<f64>) -> Vec<(usize, usize)> {
    let n = t.nrows();
    let mut blocks = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        if i + 1 < n && t[(i + 1, i)] != 0.0 {
            blocks.push((i, 2));
            i += 2;
        } else {
            blocks.push((i, 1));
            i += 1;
        }
    }
    blocks
}

/// Solves the continuous Lyapunov equation AᵀX + XA + C = 0 (the observability-Gramian form).
///
/// * `a`: A, n × n; `c`: C, n × n (X is symmetric when C is).
///
/// Bartels–Stewart (1972): with the real Schur form A = UTUᵀ, Y = UᵀXU solves TᵀY + YT = −UᵀCU, which
/// is solved block by block (1 × 1 and 2 × 2 diagonal blocks, each a Kronecker system of order ≤ 4) in
/// O(n³). It has a unique solution iff λᵢ + λⱼ ≠ 0 for all eigenvalues of A; otherwise, to working
/// precision, [`ControlError::Singular`].
///
/// ```
/// use control::solve_lyapunov;
/// use nalgebra::dmatrix;
///
/// let a = dmatrix![-1.0, 2.0; 0.0, -3.0];
/// let c = dmatrix![1.0, 0.0; 0.0, 1.0];
/// let x = solve_lyapunov(&a, &c).unwrap();
/// assert!((a.transpose() * &x + &x * &a + c).norm() < 1e-14);
/// ```
pub fn solve_lyapunov(a: &DMatrix<f64>, c: &DMatrix<f64>) -> Result<DMatrix<f64>, ControlError> {
    let n = a.nrows();
    check_matrix("A", a, (n, n))?;
    check_matrix("C", c, (n, n))?;
    let (u, t) = real_schur(a, "A")?;
    let f = -(u.transpose() * c * &u);
    let scale = t.norm().max(f64::MIN_POSITIVE);
    let blocks = schur_blocks(&t);
    let mut y = DMatrix::<f64>::zeros(n, n);
    for &(i0, p) in &blocks {
        for &(j0, q) in &blocks {
            let mut rhs = f.view((i0, j0), (p, q)).clone_owned();
            if i0 > 0 {
                rhs -= t.view((0, i0), (i0, p)).transpose() * y.view((0, j0), (i0, q));
            }
            if j0 > 0 {
                rhs -= y.view((i0, 0), (p, j0)) * t.view((0, j0), (j0, q));
            }
            // (I_q ⊗ T_iiᵀ + T_jjᵀ ⊗ I_p) vec(Y_ij) = vec(rhs), column-major vec.
            let mut k = DMatrix::<f64>::zeros(p * q, p * q);
            for col in 0..q {
                for row in 0..p {
                    for s in 0..p {
                        k[(row + col * p, s + col * p)] += t[(i0 + s, i0 + row)];
                    }
                    for s in 0..q {
                        k[(row + col * p, row + s * p)] += t[(j0 + s, j0 + col)];
                    }
                }
            }
            let block = solve_small(k, &rhs, scale, "the Lyapunov operator (λᵢ + λⱼ ≈ 0)")?;
            y.view_mut((i0, j0), (p, q)).copy_from(&block);
        }
    }
    Ok(&u * y * u.transpose())
}

/// Solves the discrete Lyapunov (Stein) equation AᵀXA − X + C = 0.
///
/// * `a`: A, n × n; `c`: C, n × n (X is symmetric when C is).
///
/// Bartels–Stewart as in [`solve_lyapunov`], for TᵀYT − Y = −UᵀCU, keeping the finished block rows of
/// YT so that the whole solve is O(n³). It has a unique solution iff λᵢλⱼ ≠ 1 for all eigenvalues of A;
/// otherwise, to working precision, [`ControlError::Singular`].
///
/// ```
/// use control::solve_stein;
/// use nalgebra::dmatrix;
///
/// let a = dmatrix![0.5, 1.0; 0.0, -0.8];
/// let c = dmatrix![2.0, 0.0; 0.0, 1.0];
/// let x = solve_stein(&a, &c).unwrap();
/// assert!((a.transpose() * &x * &a - &x + c).norm() < 1e-14);
/// ```
pub fn solve_stein(a: &DMatrix<f64>, c: &DMatrix<f64>) -> Result<DMatrix<f64>, ControlError> {
    let n = a.nrows();
    check_matrix("A", a, (n, n))?;
    check_matrix("C", c, (n, n))?;
    let (u, t) = real_schur(a, "A")?;
    let f = -(u.transpose() * c * &u);
    let scale = 1.0 + t.norm_squared();
    let blocks = schur_blocks(&t);
    let mut y = DMatrix::<f64>::zeros(n, n);
    // Z = YT, block row by block row as Y's rows are finished.
    let mut z = DMatrix::<f64>::zeros(n, n);
    for &(i0, p) in &blocks {
        for &(j0, q) in &blocks {
            let mut rhs = f.view((i0, j0), (p, q)).clone_owned();
            if i0 > 0 {
                rhs -= t.view((0, i0), (i0, p)).transpose() * z.view((0, j0), (i0, q));
            }
            if j0 > 0 {
                rhs -= t.view((i0, i0), (p, p)).transpose()
                    * (y.view((i0, 0), (p, j0)) * t.view((0, j0), (j0, q)));
            }
            // (T_jjᵀ ⊗ T_iiᵀ − I) vec(Y_ij) = vec(rhs).
            let mut k = DMatrix::<f64>::zeros(p * q, p * q);
            for col in 0..q {
                for row in 0..p {
                    for tc in 0..q {
                        for s in 0..p {
                            k[(row + col * p, s + tc * p)] =
                                t[(j0 + tc, j0 + col)] * t[(i0 + s, i0 + row)];
                        }
                    }
                    k[(row + col * p, row + col * p)] -= 1.0;
                }
            }
            let block = solve_small(k, &rhs, scale, "the Stein operator (λᵢλⱼ ≈ 1)")?;
            y.view_mut((i0, j0), (p, q)).copy_from(&block);
        }
        let row = y.view((i0, 0), (p, n)) * &t;
        z.view_mut((i0, 0), (p, n)).copy_from(&row);
    }
    Ok(&u * y * u.transpose())
}

/// Solves the Kronecker system `k` vec(Y) = vec(`rhs`) of order ≤ 4 by LU with full pivoting; a pivot
/// at or below ε·`scale` counts as singular. (A badly scaled 2 × 2 Schur block makes this system far
/// more ill-conditioned than its eigenvalues λᵢ + λⱼ suggest, so the test is only for true singularity;
/// the residual checks of the callers judge the accuracy.)
fn solve_small(
    k: DMatrix<f64>,
    rhs: &DMatrix<f64>,
    scale: f64,
    what: &'static str,
) -> Result<DMatrix<f64>, ControlError> {
    let (p, q) = rhs.shape();
    let lu = k.full_piv_lu();
    let u = lu.u();
    let smallest = (0..p * q)
        .map(|i| u[(i, i)].abs())
        .fold(f64::INFINITY, f64::min);
    if smallest.is_nan() || smallest <= f64::EPSILON * scale {
        return Err(ControlError::Singular { what });
    }
    let v = DVector::from_column_slice(rhs.as_slice());
    let solution = lu.solve(&v).ok_or(ControlError::Singular { what })?;
    Ok(DMatrix::from_column_slice(p, q, solution.as_slice()))
}

#[cfg(test)]
mod tests {
    //! Lyapunov and Stein solves against the Kronecker form (vec(AXB) = (Bᵀ ⊗ A)vec X, the textbook
    //! identity, e.g. Horn & Johnson, *Topics in Matrix Analysis*, §4.3), the Schur fallback, and SDA
    //! against closed forms.
    use super::*;

    /// A deterministic pseudo-random matrix with entries in [−1, 1).
    fn random(rows: usize, cols: usize, seed: u64) -> DMatrix<f64> {
        let mut state = seed.wrapping_mul(0x2545_F491_4F6C_DD1D) | 1;
        DMatrix::from_fn(rows, cols, |_, _| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            2.0 * ((state >> 11) as f64 / (1_u64 << 53) as f64) - 1.0
        })
    }

    /// The n² × n² Kronecker solve of `op` vec(X) = −vec(C): the reference for n ≤ 40.
    fn kronecker_solve(op: DMatrix<f64>, c: &DMatrix<f64>) -> DMatrix<f64> {
        let n = c.nrows();
        let v = -DVector::from_column_slice(c.as_slice());
        let x = op.lu().solve(&v).unwrap();
        DMatrix::from_column_slice(n, n, x.as_slice())
    }

    fn kron(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
        a.kronecker(b)
    }

    #[test]
    fn lyapunov_matches_kronecker_and_has_tiny_residual() {
        for (n, seed) in [(1, 1), (2, 2), (5, 3), (9, 4), (16, 5)] {
            // Shift to make A stable with complex eigenvalues (2 × 2 blocks) present.
            let a = random(n, n, seed) * 2.0 - DMatrix::identity(n, n) * (n as f64);
            let c = random(n, n, seed + 100);
            let x = solve_lyapunov(&a, &c).unwrap();
            let id = DMatrix::identity(n, n);
            let op = kron(&id, &a.transpose()) + kron(&a.transpose(), &id);
            let reference = kronecker_solve(op, &c);
            let residual = (a.transpose() * &x + &x * &a + &c).norm()
                / (c.norm() + 2.0 * (a.norm() * x.norm()));
            assert!(
                residual < 1e-15 * (n as f64),
                "n = {n}: residual {residual:e}"
            );
            assert!(
                (&x - &reference).norm() <= 1e-12 * reference.norm(),
                "n = {n}"
            );
        }
    }

    #[test]
    fn stein_matches_kronecker_and_has_tiny_residual() {
        for (n, seed) in [(1, 11), (2, 12), (5, 13), (9, 14), (16, 15)] {
            let mut a = random(n, n, seed);
            let rho = eigenvalues(&a, "A")
                .unwrap()
                .iter()
                .map(|z| z.norm())
                .fold(0.0, f64::max);
            a *= 0.9 / rho;
            let c = random(n, n, seed + 100);
            let x = solve_stein(&a, &c).unwrap();
            let id = DMatrix::identity(n, n);
            let op = kron(&a.transpose(), &a.transpose()) - kron(&id, &id);
            let reference = kronecker_solve(op, &c);
            let residual = (a.transpose() * &x * &a - &x + &c).norm()
                / (c.norm() + x.norm() * (1.0 + a.norm_squared()));
            assert!(
                residual < 1e-15 * (n as f64),
                "n = {n}: residual {residual:e}"
            );
            assert!(
                (&x - &reference).norm() <= 1e-11 * reference.norm(),
                "n = {n}"
            );
        }
    }

    #[test]
    fn singular_lyapunov_and_stein_operators_are_typed_errors() {
        // λ = ±1: λ₁ + λ₂ = 0. λ = 1: λ² = 1.
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
        let c = DMatrix::identity(2, 2);
        assert!(matches!(
            solve_lyapunov(&a, &c),
            Err(ControlError::Singular { .. })
        ));
        assert!(matches!(
            solve_stein(&a, &c),
            Err(ControlError::Singular { .. })
        ));
        let wrong = DMatrix::identity(3, 3);
        assert!(matches!(
            solve_lyapunov(&a, &wrong),
            Err(ControlError::DimensionMismatch { what: "C", .. })
        ));
    }

    #[test]
    fn schur_falls_back_on_the_cyclic_permutation() {
        // nalgebra's QR stalls on the 4-cycle; its eigenvalues are the 4th roots of unity.
        let p = DMatrix::from_row_slice(
            4,
            4,
            &[
                0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 1., 0., 0., 0.,
            ],
        );
        assert!(Schur::try_new(p.clone(), f64::EPSILON, 60 * 4 + 100).is_none());
        let (u, t) = real_schur(&p, "P").unwrap();
        assert!((&u * &t * u.transpose() - &p).norm() < 1e-14);
        let mut moduli: Vec<f64> = eigenvalues(&p, "P")
            .unwrap()
            .iter()
            .map(|z| z.norm())
            .collect();
        moduli.sort_by(f64::total_cmp);
        assert!(moduli.iter().all(|m| (m - 1.0).abs() < 1e-14));
        // Stable and solvable: a Lyapunov equation with the permutation shifted left.
        let a = &p - DMatrix::identity(4, 4) * 2.0;
        let x = solve_lyapunov(&a, &DMatrix::identity(4, 4)).unwrap();
        let residual = (a.transpose() * &x + &x * &a + DMatrix::identity(4, 4)).norm();
        assert!(residual < 1e-13, "{residual:e}");
    }

    #[test]
    fn doubling_alone_reaches_the_scalar_closed_form() {
        // Newton off: the SDA result itself, x' = ax + bu; X = (a + √(a² + b²q/r)) r/b².
        let options = RiccatiOptions {
            max_newton_steps: 0,
            ..RiccatiOptions::default()
        };
        for (a, b, q, r) in [
            (1.0, 1.0, 1.0, 1.0),
            (-2.0, 0.5, 10.0, 0.1),
            (30.0, 2.0, 1e-3, 4.0),
            (0.0, 1.0, 1.0, 1.0),
        ] {
            let s = solve_care_with(
                &DMatrix::from_element(1, 1, a),
                &DMatrix::from_element(1, 1, b),
                &DMatrix::from_element(1, 1, q),
                &DMatrix::from_element(1, 1, r),
                None,
                &options,
            )
            .unwrap();
            let exact: f64 = (a + (a * a + b * b * q / r).sqrt()) * r / (b * b);
            assert!(
                (s.x[(0, 0)] - exact).abs() <= 1e-13 * exact,
                "a = {a}: {} vs {exact}",
                s.x[(0, 0)]
            );
            assert_eq!(s.newton_steps, 0);
        }
    }

    #[test]
    fn zero_states_and_zero_inputs_do_not_panic() {
        let empty = DMatrix::<f64>::zeros(0, 0);
        let s = solve_care(
            &empty,
            &DMatrix::zeros(0, 1),
            &empty,
            &DMatrix::identity(1, 1),
            None,
        )
        .unwrap();
        assert_eq!(s.gain.shape(), (1, 0));
        // No input: stable A gives the Lyapunov solution, unstable A is not stabilizable.
        let a = DMatrix::from_row_slice(2, 2, &[-1.0, 1.0, 0.0, -2.0]);
        let b = DMatrix::zeros(2, 0);
        let s = solve_care(
            &a,
            &b,
            &DMatrix::identity(2, 2),
            &DMatrix::zeros(0, 0),
            None,
        )
        .unwrap();
        let lyap = solve_lyapunov(&a, &DMatrix::identity(2, 2)).unwrap();
        assert!((&s.x - lyap).norm() < 1e-14);
        let s = solve_dare(
            &(&a * 0.3),
            &b,
            &DMatrix::identity(2, 2),
            &DMatrix::zeros(0, 0),
            None,
        )
        .unwrap();
        assert!(s.relative_residual < 1e-15);
        let unstable = -a;
        assert!(matches!(
            solve_care(
                &unstable,
                &b,
                &DMatrix::identity(2, 2),
                &DMatrix::zeros(0, 0),
                None
            ),
            Err(ControlError::NotStabilizable { .. })
        ));
    }
}
