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

mod doubling;
mod lyapunov;
mod problem;
mod schur;
#[cfg(test)]
mod tests;

pub use lyapunov::{solve_lyapunov, solve_stein};

use super::{ControlError, Time, check_matrix, norm1, symmetric, symmetrize};
use nalgebra::linalg::Cholesky;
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
