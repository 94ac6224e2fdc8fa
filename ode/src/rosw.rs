//! ROS34PW2: the stiffly accurate, L-stable Rosenbrock-W method of order 3 (4 stages, embedded order 2) of
//! Rang & Angermann, "New Rosenbrock W-methods of order 3 for partial differential algebraic equations of
//! index 1", BIT Numer. Math. 45 (2005) 761-787, with a Jacobian that may be approximate and is reused
//! across steps.
//!
//! # Why a W-method
//!
//! A Rosenbrock method such as RODAS4 ([`crate::rodas`]) is of order 4 only with the exact Jacobian
//! J = ∂f/∂y at every step: forming it (one jet pass of the dynamics over all 2n directions in the
//! simulator) and factoring W = I/(γh) − J is most of a step's cost once an arm has many modal
//! coordinates. A W-method keeps its order with *any* matrix A in place of J (Steihaug & Wolfbrandt 1979;
//! Hairer & Wanner II §IV.7, "W-methods"): its coefficients satisfy the order conditions of the trees in
//! f' and A separately. A stale or structured A then costs accuracy only through the step-size
//! controller, not through the order, and stability needs A only to capture the stiff part of f. For a
//! flexible arm that part is the modal stiffness and damping, constant, seen through M(q):
//! A = [[0, I], [−M⁻¹K, −M⁻¹D]] is exact where it matters and needs no derivative of the dynamics.
//!
//! Among the W-methods, ROS34PW2 is chosen for being at once of W-order 3 (all eight conditions of order
//! ≤ 3 with A arbitrary hold to rounding, `tests/rosw.rs`), L-stable (R(∞) = 0) and stiffly accurate
//! (the solution is the last stage's argument plus the last stage), so that fast modes are damped rather
//! than carried, and it satisfies the Prothero-Robinson conditions of order 3 (no order reduction on
//! stiff forcing). ROS34PW3 reaches order 4 with the exact J but is only A-stable (|R(∞)| ≈ 0.63) and not
//! stiffly accurate; ROS3PW is of order 3 with 3 stages but its W-order is 2; RODASP is not a W-method.
//!
//! # The method
//!
//! With c = 1/(γh), A ≈ J and f_t ≈ ∂f/∂t at (t₀, y₀), each stage i = 1…4 solves, for uᵢ = Σ_{j≤i} γ_ij k_j,
//!
//! (cI − A) uᵢ = f(t₀ + αᵢh, y₀ + Σ_{j<i} a_ij u_j) + Σ_{j<i} (c_ij/h) u_j + h dᵢ f_t,
//!
//! and y₁ = y₀ + Σ mᵢ uᵢ; the error estimate is Σ (mᵢ − m̂ᵢ) uᵢ, the difference to the embedded
//! second-order solution. a = αΓ⁻¹, c_ij = −(Γ⁻¹)_ij (j < i), m = bᵀΓ⁻¹, m̂ = b̂ᵀΓ⁻¹, αᵢ = Σ_j α_ij and
//! dᵢ = Σ_{j≤i} γ_ij (Hairer & Wanner II, (7.25)) are computed at compile time from the paper's α_ij,
//! γ_ij, bᵢ, b̂ᵢ (its Table of ROS34PW2), which are written below as published.
//!
//! # The Jacobian strategy
//!
//! A comes from a [`JacobianSource`]: [`SystemJacobian`] takes the system's own
//! [`ODE::jacobian`] (exact in flexrobot's simulator); a
//! model-specific source may write a cheaper structured approximation, either dense or as the tangent
//! blocks of a second-order system ([`Structure::SecondOrder`], [`crate::tangent`]). In the second-order
//! form, for y = (q, v, z) with q' = v and n_q coordinates, A = [[0, I, 0], [−M⁻¹K_t, −M⁻¹C_t, 0], [0, 0, 0]]
//! (the trailing states z, such as integrals, are treated explicitly) and each stage needs one solve
//! with the n_q×n_q matrix S = c²M + cC_t + K_t:
//!
//! S x = M(b_v + c b_q) + C_t b_q,  u_q = x,  u_v = c x − b_q,  u_z = b_z/c,
//!
//! for the right-hand side b = (b_q, b_v, b_z): the factorisation is of n_q, not 2n_q + n_z, rows, and
//! M⁻¹ is never formed.
//!
//! A is refreshed (with f_t, a central difference in t, unless the source says the system is
//! autonomous) at the first step, when [`Ros34pw2::max_jacobian_age`] accepted steps have used it, and
//! after a step that was rejected with an A from an earlier point. The factorisation is kept while h is
//! unchanged: a proposed step between h and [`Ros34pw2::keep_step_ratio`]·h is replaced by h when A is
//! to be reused.
//!
//! Step control: err = ‖Σ (mᵢ − m̂ᵢ) uᵢ‖ in the weighted RMS norm with weights atol + rtol·max(|y₀|, |y₁|);
//! accepted if err ≤ 1; the next step is h·min(5, max(1/6, 0.9·err^(−1/3))) (no growth right after a
//! rejection). Dense output: the cubic Hermite interpolant of y₀, y₁ and f at both ends, of the method's
//! order 3 (local error O(h⁴)).
//!
//! Written by hand: neither `differential-equations` (0.7: explicit, DIRK, implicit Runge-Kutta and BDF
//! methods) nor diffsol (BDF, SDIRK/ESDIRK) has a Rosenbrock-W method.

use differential_equations::error::Error;
use differential_equations::interpolate::Interpolation;
use differential_equations::linalg::Matrix;
use differential_equations::ode::{ODE, OrdinaryNumericalMethod};
use differential_equations::stats::Evals;
use differential_equations::status::Status;

use crate::lu::Lu;
use crate::stepper::{Core, core_accessors};
use crate::tangent::Tangent;

/// γ = 0.43586652150845900, the root of x³ − 3x² + 3x/2 − 1/6 that makes the stiffly accurate method
/// L-stable.
const GAMMA: f64 = 0.435_866_521_508_459;
/// α_ij (row i, j < i), Rang & Angermann (2005), ROS34PW2.
#[allow(clippy::excessive_precision)] // the paper's digits, as published
const ALPHA: [[f64; 4]; 4] = [
    [0.0; 4],
    [0.871_733_043_016_918_01, 0.0, 0.0, 0.0],
    [
        0.844_570_600_153_694_23,
        -0.112_990_642_364_841_85,
        0.0,
        0.0,
    ],
    [0.0, 0.0, 1.0, 0.0],
];
/// γ_ij (row i, j < i; the diagonal is γ), Rang & Angermann (2005), ROS34PW2.
#[allow(clippy::excessive_precision)] // the paper's digits, as published
const GAMMA_IJ: [[f64; 4]; 4] = [
    [0.0; 4],
    [-0.871_733_043_016_918_01, 0.0, 0.0, 0.0],
    [
        -0.903_380_570_130_440_82,
        0.054_180_672_388_095_326,
        0.0,
        0.0,
    ],
    [
        0.242_123_807_060_953_46,
        -1.223_250_583_904_514_7,
        0.545_260_255_335_102_14,
        0.0,
    ],
];
/// bᵢ (order 3; b = last row of α + Γ: stiffly accurate).
#[allow(clippy::excessive_precision)] // the paper's digits, as published
const B: [f64; 4] = [
    0.242_123_807_060_953_46,
    -1.223_250_583_904_514_7,
    1.545_260_255_335_102,
    0.435_866_521_508_459,
];
/// b̂ᵢ (the embedded method of order 2).
#[allow(clippy::excessive_precision)] // the paper's digits, as published
const B_HAT: [f64; 4] = [
    0.378_109_031_458_193_69,
    -0.096_042_292_212_423_178,
    0.5,
    0.217_933_260_754_229_5,
];

/// The coefficients of the implementation form (module docs).
struct Transformed {
    a: [[f64; 4]; 4],
    c: [[f64; 4]; 4],
    m: [f64; 4],
    e: [f64; 4],
    alpha: [f64; 4],
    d: [f64; 4],
}

/// Γ⁻¹ by forward substitution, then a = αΓ⁻¹, c = −Γ⁻¹ below the diagonal, m = bᵀΓ⁻¹, e = (b − b̂)ᵀΓ⁻¹.
const fn transformed() -> Transformed {
    let mut g = [[0.0; 4]; 4];
    let mut i = 0;
    while i < 4 {
        g[i][i] = 1.0 / GAMMA;
        let mut j = 0;
        while j < i {
            let mut s = 0.0;
            let mut k = j;
            while k < i {
                s += GAMMA_IJ[i][k] * g[k][j];
                k += 1;
            }
            g[i][j] = -s / GAMMA;
            j += 1;
        }
        i += 1;
    }
    let mut t = Transformed {
        a: [[0.0; 4]; 4],
        c: [[0.0; 4]; 4],
        m: [0.0; 4],
        e: [0.0; 4],
        alpha: [0.0; 4],
        d: [0.0; 4],
    };
    let mut i = 0;
    while i < 4 {
        let mut j = 0;
        while j < i {
            let mut s = 0.0;
            let mut k = j;
            while k < i {
                s += ALPHA[i][k] * g[k][j];
                k += 1;
            }
            t.a[i][j] = s;
            t.c[i][j] = -g[i][j];
            t.alpha[i] += ALPHA[i][j];
            t.d[i] += GAMMA_IJ[i][j];
            j += 1;
        }
        t.d[i] += GAMMA;
        let mut k = 0;
        while k < 4 {
            t.m[i] += B[k] * g[k][i];
            t.e[i] += (B[k] - B_HAT[k]) * g[k][i];
            k += 1;
        }
        i += 1;
    }
    t
}

const COEFFICIENTS: Transformed = transformed();

/// The form of a [`JacobianSource`]'s approximation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Structure {
    /// A full n×n matrix A ≈ ∂f/∂y.
    Dense,
    /// The tangent blocks of a second-order system with `positions` coordinates, the state being
    /// (q, v, z) with q' = v (module docs).
    SecondOrder {
        /// n_q, the number of coordinates q (and of rates v).
        positions: usize,
    },
}

/// Where a [`JacobianSource`] writes its approximation.
#[derive(Debug)]
#[non_exhaustive]
pub enum Refresh<'a> {
    /// The dense matrix A ≈ ∂f/∂y, n×n ([`Structure::Dense`]).
    Dense(&'a mut Matrix<f64>),
    /// M, C_t, K_t, n_q×n_q ([`Structure::SecondOrder`]).
    SecondOrder(&'a mut Tangent),
}

/// What [`Ros34pw2`]'s approximate Jacobian comes from (module docs).
pub trait JacobianSource {
    /// The form of the approximation; asked once, at the start of an integration.
    fn structure(&self) -> Structure;

    /// Writes the approximation at (t, y), where f(t, y) = `dy`, into `out` (of the form
    /// [`Self::structure`] gave). `y` is a `Vec`, as [`ODE::jacobian`] wants it.
    #[allow(clippy::ptr_arg)]
    fn refresh<F: ODE<f64, Vec<f64>> + ?Sized>(
        &mut self,
        ode: &F,
        t: f64,
        y: &Vec<f64>,
        dy: &[f64],
        out: Refresh<'_>,
    );

    /// Right-hand-side evaluations one refresh costs, for the statistics (n: the state's length).
    fn evaluations(&self, n: usize) -> usize {
        let _ = n;
        0
    }

    /// Whether f does not depend on t (then f_t = 0 and no time difference is taken).
    fn autonomous(&self) -> bool {
        false
    }
}

/// The system's own [`ODE::jacobian`], dense (exact where the system overrides it, forward differences
/// otherwise).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SystemJacobian {
    /// Right-hand-side evaluations one [`ODE::jacobian`] call costs, for the statistics (`None`: n + 1,
    /// the forward differences of `differential-equations`).
    pub cost: Option<usize>,
}

impl JacobianSource for SystemJacobian {
    fn structure(&self) -> Structure {
        Structure::Dense
    }

    fn refresh<F: ODE<f64, Vec<f64>> + ?Sized>(
        &mut self,
        ode: &F,
        t: f64,
        y: &Vec<f64>,
        _dy: &[f64],
        out: Refresh<'_>,
    ) {
        if let Refresh::Dense(j) = out {
            ode.jacobian(t, y, j);
        }
    }

    fn evaluations(&self, n: usize) -> usize {
        self.cost.unwrap_or(n + 1)
    }
}

/// The ROS34PW2 integrator state (module docs). Build with [`Ros34pw2::new`] (the system's Jacobian) or
/// [`Ros34pw2::with_source`].
#[derive(Debug, Clone)]
pub struct Ros34pw2<S: JacobianSource = SystemJacobian> {
    /// The integration state; `core.jac` is A in the dense form, `core.ft` is f_t.
    core: Core,
    source: S,
    /// Step budget (accepted and rejected).
    pub max_steps: usize,
    /// Largest step (s); default unlimited.
    pub h_max: f64,
    /// Accepted steps one approximation serves before it is refreshed (1: every step, as a Rosenbrock
    /// method; default 20).
    pub max_jacobian_age: usize,
    /// A proposed step in [h, `keep_step_ratio`·h] is replaced by h while A is reused, so that W's
    /// factorisation is kept (default 1.2).
    pub keep_step_ratio: f64,
    structure: Structure,
    tangent: Tangent,
    lu: Lu,
    /// The step W is factored for (`None`: not factored for the current A).
    factored_for: Option<f64>,
    /// Accepted steps that have used the current A (`None`: there is none yet).
    jacobian_age: Option<usize>,
    /// Whether the next attempt refreshes A (after a rejection with a stale one).
    refresh_next: bool,
    u: [Vec<f64>; 4],
    arg: Vec<f64>,
    /// f(t₀, y₀) of the last accepted step, for the dense output.
    f_prev: Vec<f64>,
    /// Scratch of n_q for the reduced solves.
    reduced: [Vec<f64>; 2],
}

impl Ros34pw2<SystemJacobian> {
    /// ROS34PW2 with the system's own Jacobian, relative and absolute tolerances and a budget of 10⁷
    /// steps.
    pub fn new(rtol: f64, atol: f64) -> Self {
        Self::with_source(rtol, atol, SystemJacobian::default())
    }
}

impl<S: JacobianSource> Ros34pw2<S> {
    /// ROS34PW2 with the approximate Jacobian of `source`.
    pub fn with_source(rtol: f64, atol: f64, source: S) -> Self {
        Self {
            core: Core::new(rtol, atol),
            source,
            max_steps: 10_000_000,
            h_max: f64::INFINITY,
            max_jacobian_age: 20,
            keep_step_ratio: 1.2,
            structure: Structure::Dense,
            tangent: Tangent::new(0),
            lu: Lu::default(),
            factored_for: None,
            jacobian_age: None,
            refresh_next: false,
            u: Default::default(),
            arg: Vec::new(),
            f_prev: Vec::new(),
            reduced: Default::default(),
        }
    }

    /// The Jacobian source.
    pub fn source(&self) -> &S {
        &self.source
    }

    /// The Jacobian source, mutably (to change what it approximates between integrations).
    pub fn source_mut(&mut self) -> &mut S {
        &mut self.source
    }

    /// A (and f_t) at the current point; returns the evaluations used.
    fn refresh<F: ODE<f64, Vec<f64>> + ?Sized>(&mut self, ode: &F) -> usize {
        let out = match self.structure {
            Structure::SecondOrder { .. } => Refresh::SecondOrder(&mut self.tangent),
            Structure::Dense => Refresh::Dense(&mut self.core.jac),
        };
        self.source
            .refresh(ode, self.core.t, &self.core.y, &self.core.dy, out);
        let mut evaluations = self.source.evaluations(self.core.n);
        if !self.source.autonomous() {
            self.core.time_derivative(ode);
            evaluations += 2;
        }
        evaluations
    }

    /// Forms and factors the stage matrix for the step h; `false` if it is singular or not finite.
    fn factor(&mut self, h: f64) -> bool {
        let c = 1.0 / (GAMMA * h);
        match self.structure {
            Structure::SecondOrder { .. } => {
                self.tangent.is_finite()
                    && self
                        .tangent
                        .factor_combination(c * c, c, &mut self.lu, None)
            }
            Structure::Dense => {
                let n = self.core.n;
                let w = self.lu.matrix_mut();
                for i in 0..n {
                    for j in 0..n {
                        w[i * n + j] = -self.core.jac[(i, j)];
                    }
                    w[i * n + i] += c;
                }
                self.lu.factor()
            }
        }
    }

    /// x ← (cI − A)⁻¹ x for stage `i`, in the form of the approximation.
    fn solve(&mut self, i: usize, c: f64) {
        let x = &mut self.u[i];
        let Structure::SecondOrder { positions: nq } = self.structure else {
            self.lu.solve(x);
            return;
        };
        let (bq, rest) = x.split_at_mut(nq);
        let (bv, bz) = rest.split_at_mut(nq);
        let [s1, s2] = &mut self.reduced;
        for ((s, v), q) in s1.iter_mut().zip(bv.iter()).zip(bq.iter()) {
            *s = v + c * q;
        }
        self.tangent.mass_damping_product(s1, bq, s2);
        self.lu.solve(s2);
        for ((q, v), x) in bq.iter_mut().zip(bv.iter_mut()).zip(s2.iter()) {
            *v = c * x - *q;
            *q = *x;
        }
        for z in bz {
            *z /= c;
        }
    }

    /// The four stages of an attempt of length h: u₁…u₄ (evaluations of f: three).
    fn stages<F: ODE<f64, Vec<f64>> + ?Sized>(&mut self, ode: &F, h: f64) {
        let k = &COEFFICIENTS;
        let c = 1.0 / (GAMMA * h);
        let autonomous = self.source.autonomous();
        for i in 0..4 {
            let (done, rest) = self.u.split_at_mut(i);
            let ui = &mut rest[0];
            if i == 0 {
                ui.copy_from_slice(&self.core.dy);
            } else {
                for (r, a) in self.arg.iter_mut().enumerate() {
                    let mut v = self.core.y[r];
                    for (j, uj) in done.iter().enumerate() {
                        v += k.a[i][j] * uj[r];
                    }
                    *a = v;
                }
                ode.diff(self.core.t + k.alpha[i] * h, &self.arg, ui);
                for (j, uj) in done.iter().enumerate() {
                    let cij = k.c[i][j] / h;
                    for (x, u) in ui.iter_mut().zip(uj) {
                        *x += cij * u;
                    }
                }
            }
            if !autonomous {
                let hd = h * k.d[i];
                for (x, ft) in ui.iter_mut().zip(&self.core.ft) {
                    *x += hd * ft;
                }
            }
            self.solve(i, c);
        }
    }
}

impl<S: JacobianSource> OrdinaryNumericalMethod<f64, Vec<f64>> for Ros34pw2<S> {
    fn init<F>(
        &mut self,
        ode: &F,
        t0: f64,
        tf: f64,
        y0: &Vec<f64>,
    ) -> Result<Evals, Error<f64, Vec<f64>>>
    where
        F: ODE<f64, Vec<f64>> + ?Sized,
    {
        let n = y0.len();
        self.structure = self.source.structure();
        let solved = match self.structure {
            Structure::SecondOrder { positions } => {
                if 2 * positions > n || positions == 0 {
                    return Err(Error::BadInput {
                        msg: format!(
                            "ROS34PW2: a second-order Jacobian of {positions} coordinates needs a state of at \
                             least {} components (q, v), the state has {n}",
                            2 * positions
                        ),
                    });
                }
                positions
            }
            Structure::Dense => n,
        };
        let evals = self.core.start(ode, (t0, tf), y0, self.h_max, "ROS34PW2")?;
        let nq = match self.structure {
            Structure::SecondOrder { positions } => positions,
            Structure::Dense => 0,
        };
        self.tangent = Tangent::new(nq);
        self.lu = Lu::new(solved);
        self.reduced = std::array::from_fn(|_| vec![0.0; nq]);
        self.u = std::array::from_fn(|_| vec![0.0; n]);
        self.arg = vec![0.0; n];
        self.f_prev = vec![0.0; n];
        self.factored_for = None;
        self.jacobian_age = None;
        self.refresh_next = false;
        Ok(evals)
    }

    fn step<F>(&mut self, ode: &F) -> Result<Evals, Error<f64, Vec<f64>>>
    where
        F: ODE<f64, Vec<f64>> + ?Sized,
    {
        let mut evals = Evals::default();
        let h = self.core.count_attempt(self.max_steps)?;
        let stale = match self.jacobian_age {
            None => true,
            Some(age) => self.refresh_next || age >= self.max_jacobian_age.max(1),
        };
        if stale {
            evals.function += self.refresh(ode);
            evals.jacobian += 1;
            self.jacobian_age = Some(0);
            self.factored_for = None;
            self.refresh_next = false;
        }
        let age = self.jacobian_age.unwrap_or(0);
        if self.factored_for != Some(h) {
            if !self.factor(h) {
                // Singular or not finite: retry with half the step (and a fresh A if this one is old).
                self.factored_for = None;
                self.refresh_next = age > 0;
                self.core.reject(0.5 * h);
                return Ok(evals);
            }
            self.factored_for = Some(h);
            evals.decompositions += 1;
        }
        self.stages(ode, h);
        evals.function += 3;
        evals.solves += 4;
        // y₁ (into `arg`) and the weighted norm of the error estimate.
        let k = &COEFFICIENTS;
        let n = self.core.n;
        let mut err = 0.0;
        for r in 0..n {
            let (mut y1, mut e) = (self.core.y[r], 0.0);
            for (j, u) in self.u.iter().enumerate() {
                y1 += k.m[j] * u[r];
                e += k.e[j] * u[r];
            }
            self.arg[r] = y1;
            err += (e / self.core.weight(self.core.y[r], y1)).powi(2);
        }
        let err = (err / n.max(1) as f64).sqrt();
        if !err.is_finite() {
            self.refresh_next = age > 0;
            self.core.reject(0.2 * h);
            return Ok(evals);
        }
        let fac = (err.cbrt() / 0.9).clamp(1.0 / 6.0, 5.0);
        let mut h_new = (h / fac).min(self.h_max);
        if err <= 1.0 {
            let age = age + 1;
            self.jacobian_age = Some(age);
            let reused = age < self.max_jacobian_age.max(1);
            if reused && h_new >= h && h_new <= self.keep_step_ratio * h {
                h_new = h;
            }
            self.f_prev.copy_from_slice(&self.core.dy);
            evals.function += self.core.accept(ode, &self.arg, h, h_new);
        } else {
            self.refresh_next = age > 0;
            self.core.reject(h_new);
        }
        Ok(evals)
    }

    core_accessors!();
}

impl<S: JacobianSource> Interpolation<f64, Vec<f64>> for Ros34pw2<S> {
    /// The cubic Hermite interpolant of the last accepted step (y and f at both ends), of order 3.
    fn interpolate(&mut self, t_interp: f64) -> Result<Vec<f64>, Error<f64, Vec<f64>>> {
        let (h, th) = self.core.within_last_step(t_interp)?;
        let s = th / h;
        let (s2, s3) = (s * s, s * s * s);
        let (h00, h10, h01, h11) = (
            2.0 * s3 - 3.0 * s2 + 1.0,
            s3 - 2.0 * s2 + s,
            3.0 * s2 - 2.0 * s3,
            s3 - s2,
        );
        let c = &self.core;
        Ok((0..c.n)
            .map(|r| {
                h00 * c.y_prev[r] + h * h10 * self.f_prev[r] + h01 * c.y[r] + h * h11 * c.dy[r]
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The W-order conditions up to order 3 (Hairer & Wanner II §IV.7, W-methods; with A arbitrary the
    /// trees of f' and A count separately, gᵢ = Σ_{j≤i} γ_ij): all hold for b, those of order ≤ 2 for b̂;
    /// and stiff accuracy, bᵢ = α_4i + γ_4i.
    #[test]
    fn coefficients_satisfy_the_w_order_conditions() {
        let alpha: Vec<f64> = ALPHA.iter().map(|r| r.iter().sum()).collect();
        let mut g = GAMMA_IJ;
        for (i, row) in g.iter_mut().enumerate() {
            row[i] = GAMMA;
        }
        let gs: Vec<f64> = g.iter().map(|r| r.iter().sum()).collect();
        let sum = |f: &dyn Fn(usize) -> f64| (0..4).map(f).sum::<f64>();
        let conditions = |b: &[f64; 4]| {
            let pair = |x: &[[f64; 4]; 4], v: &[f64]| {
                sum(&|i| b[i] * (0..4).map(|j| x[i][j] * v[j]).sum::<f64>())
            };
            [
                sum(&|i| b[i]) - 1.0,
                sum(&|i| b[i] * alpha[i]) - 0.5,
                sum(&|i| b[i] * gs[i]),
                sum(&|i| b[i] * alpha[i] * alpha[i]) - 1.0 / 3.0,
                pair(&ALPHA, &alpha) - 1.0 / 6.0,
                pair(&g, &alpha),
                pair(&ALPHA, &gs),
                pair(&g, &gs),
            ]
        };
        for (k, c) in conditions(&B).iter().enumerate() {
            assert!(c.abs() < 1e-15, "condition {k} of b: {c}");
        }
        for (k, c) in conditions(&B_HAT).iter().take(3).enumerate() {
            assert!(c.abs() < 1e-15, "condition {k} of b̂: {c}");
        }
        for j in 0..4 {
            let d = ALPHA[3][j] + g[3][j] - B[j];
            assert!(d.abs() < 1e-15, "stiff accuracy, column {j}: {d}");
        }
        // γ solves x³ − 3x² + 3x/2 − 1/6 = 0.
        let p = GAMMA.powi(3) - 3.0 * GAMMA.powi(2) + 1.5 * GAMMA - 1.0 / 6.0;
        assert!(p.abs() < 1e-15);
    }
}
