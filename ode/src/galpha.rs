//! Generalized-α (Chung & Hulbert, "A time integration algorithm for structural dynamics with improved
//! numerical dissipation: the generalized-α method", J. Appl. Mech. 60, 1993) at a fixed step, for a
//! second-order system M(q, t) q̈ = f(q, q̇, t) ([`SecondOrderSystem`]), in the form of Arnold & Brüls
//! ("Convergence of the generalized-α scheme for constrained mechanical systems", Multibody Syst. Dyn. 18,
//! 2007) that keeps second order on nonlinear systems.
//!
//! # Why
//!
//! A sampled control loop wants a fixed step, and a model with many shapes has modes far above what the
//! step resolves. Generalized-α is implicit, unconditionally stable on linear systems and second order,
//! and damps the unresolved modes by a chosen amount: the spectral radius ρ∞ ∈ [0, 1] of its
//! amplification matrix as ωh → ∞ (ρ∞ = 1: no numerical damping, the trapezoidal rule on linear
//! systems; ρ∞ = 0: the unresolved modes are annihilated in one step), while the resolved ones are
//! damped only at third order in ωh. It is the method of most multibody codes (Exudyn among them).
//!
//! # The method
//!
//! With the physical acceleration q̈ₙ and the acceleration-like variable aₙ (a₀ = q̈₀), a step of h solves
//! r(tₙ₊₁, qₙ₊₁, vₙ₊₁, q̈ₙ₊₁) = 0 with
//!
//! * (1 − α_m) aₙ₊₁ + α_m aₙ = (1 − α_f) q̈ₙ₊₁ + α_f q̈ₙ,
//! * qₙ₊₁ = qₙ + h vₙ + h²(½ − β) aₙ + h² β aₙ₊₁,
//! * vₙ₊₁ = vₙ + h(1 − γ) aₙ + h γ aₙ₊₁,
//!
//! by a modified Newton iteration in the increment Δq of qₙ₊₁ (then Δv = γ′Δq, Δq̈ = β′Δq) with the
//! iteration matrix
//!
//! S = β′ M + γ′ C_t + K_t,  β′ = (1 − α_m)/(β h² (1 − α_f)),  γ′ = γ/(β h).
//!
//! On a linear system M q̈ + C q̇ + K q = F this is Chung & Hulbert's M a_{n+1−α_m} + C v_{n+1−α_f} +
//! K q_{n+1−α_f} = F_{n+1−α_f}, with the same amplification matrix. Parameters:
//!
//! * [`AlphaParameters::chung_hulbert`]: α_m = (2ρ∞ − 1)/(ρ∞ + 1), α_f = ρ∞/(ρ∞ + 1), γ = ½ − α_m + α_f,
//!   β = ¼(1 − α_m + α_f)², second order and the least low-frequency damping for the given ρ∞;
//! * [`AlphaParameters::hht`]: Hilber-Hughes-Taylor, α_m = 0, α_f = α ∈ [0, ⅓], γ = ½ + α,
//!   β = ¼(1 + α)², ρ∞ = (1 − α)/(1 + α).
//!
//! # The iteration
//!
//! Predictor q̈ₙ₊₁ = q̈ₙ. S is formed from the tangent blocks ([`SecondOrderSystem::tangent`]) and reused
//! across steps; it is re-formed (without new blocks) when h changes. Convergence after iteration k
//! needs both
//!
//! * the increment: η‖Δq_k‖ ≤ 1, with η = θ/(1 − θ) from the contraction rate θ = ‖Δq_k‖/‖Δq_{k−1}‖
//!   (η = 1 at k = 0), an estimate of the error left (Hairer & Wanner II §IV.8);
//! * the residual: ‖rᵢ/‖Sᵢ‖∞‖ ≤ 1, the residual seen as a position through the rows of S;
//!
//! both in the weighted RMS norm with weights atol + rtol·|qᵢ|. θ ≥ 1 or [`GeneralizedAlpha::max_iterations`]
//! iterations without convergence restart the step from the predictor with fresh tangent blocks; if they
//! were fresh already, the step fails with [`GeneralizedAlphaError::NewtonFailed`] naming the time. A
//! step that converged with θ above [`GeneralizedAlpha::refresh_contraction`] refreshes the blocks at the
//! next step.
//!
//! # Two faces
//!
//! [`GeneralizedAlpha::start`] and [`GeneralizedAlpha::advance`] run a [`SecondOrderSystem`] one step at a
//! time (a sampled loop: read [`GeneralizedAlpha::q`], [`GeneralizedAlpha::v`] after each step). The same
//! type also implements `differential-equations`' [`OrdinaryNumericalMethod`] and [`Interpolation`] for a
//! first-order system y = (q, v) with q' = v (checked at the start): then r = a − f_v(t, q, v)
//! (M = I) and the tangent blocks are −∂f_v/∂q, −∂f_v/∂v from [`ODE::jacobian`]; its dense output is
//! the cubic Hermite interpolant of q (with v) and of v (with q̈).
//!
//! Written by hand: neither `differential-equations` (0.7) nor diffsol has a method for second-order
//! systems with numerical damping.

#[cfg(doc)]
use differential_equations::interpolate::Interpolation;
#[cfg(doc)]
use differential_equations::ode::{ODE, OrdinaryNumericalMethod};
use differential_equations::stats::Evals;
use differential_equations::status::Status;

use crate::lu::Lu;
use crate::tangent::{SecondOrderSystem, Tangent};

mod first_order;
use first_order::FirstOrderScratch;

/// The parameters α_m, α_f, β, γ (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AlphaParameters {
    alpha_m: f64,
    alpha_f: f64,
    beta: f64,
    gamma: f64,
}

impl AlphaParameters {
    /// Chung & Hulbert's optimal parameters for the spectral radius ρ∞ ∈ [0, 1] at ωh → ∞.
    pub fn chung_hulbert(rho_infinity: f64) -> Result<Self, GeneralizedAlphaError> {
        if !(0.0..=1.0).contains(&rho_infinity) {
            return Err(GeneralizedAlphaError::SpectralRadius(rho_infinity));
        }
        let alpha_m = (2.0 * rho_infinity - 1.0) / (rho_infinity + 1.0);
        let alpha_f = rho_infinity / (rho_infinity + 1.0);
        Ok(Self::second_order(alpha_m, alpha_f))
    }

    /// Hilber-Hughes-Taylor with α ∈ [0, ⅓] (α_m = 0, α_f = α; ρ∞ = (1 − α)/(1 + α)).
    pub fn hht(alpha: f64) -> Result<Self, GeneralizedAlphaError> {
        if !(0.0..=1.0 / 3.0).contains(&alpha) {
            return Err(GeneralizedAlphaError::HhtAlpha(alpha));
        }
        Ok(Self::second_order(0.0, alpha))
    }

    /// γ = ½ − α_m + α_f (second order) and β = ¼(1 − α_m + α_f)² (unconditional stability).
    fn second_order(alpha_m: f64, alpha_f: f64) -> Self {
        let gamma = 0.5 - alpha_m + alpha_f;
        Self {
            alpha_m,
            alpha_f,
            beta: 0.25 * (gamma + 0.5) * (gamma + 0.5),
            gamma,
        }
    }

    /// α_m.
    pub fn alpha_m(&self) -> f64 {
        self.alpha_m
    }

    /// α_f.
    pub fn alpha_f(&self) -> f64 {
        self.alpha_f
    }

    /// β.
    pub fn beta(&self) -> f64 {
        self.beta
    }

    /// γ.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }
}

/// A generalized-α failure, naming the time where it applies.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GeneralizedAlphaError {
    /// ρ∞ outside [0, 1].
    #[error("generalized-α: the spectral radius ρ∞ = {0} is outside [0, 1]")]
    SpectralRadius(f64),
    /// HHT's α outside [0, ⅓].
    #[error("HHT-α: α = {0} is outside [0, 1/3]")]
    HhtAlpha(f64),
    /// A step that is not positive and finite.
    #[error("generalized-α: the step {0} s is not positive and finite")]
    Step(f64),
    /// A tolerance that is not positive and finite.
    #[error(
        "generalized-α: the tolerances rtol = {rtol}, atol = {atol} must be positive and finite"
    )]
    Tolerance {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
    },
    /// A vector of the wrong length.
    #[error("generalized-α: {what} has {len} components, the system has {expected}")]
    Dimension {
        /// Which vector.
        what: &'static str,
        /// Its length.
        len: usize,
        /// The system's n_q.
        expected: usize,
    },
    /// [`GeneralizedAlpha::advance`] before [`GeneralizedAlpha::start`].
    #[error("generalized-α: advance called before start")]
    NotStarted,
    /// A singular mass matrix at the start.
    #[error("generalized-α: the mass matrix is singular at t = {time} s")]
    SingularMass {
        /// Time (s).
        time: f64,
    },
    /// A singular or non-finite iteration matrix S.
    #[error("generalized-α: the iteration matrix is singular at t = {time} s")]
    SingularIterationMatrix {
        /// Time (s).
        time: f64,
    },
    /// The Newton iteration did not converge, even with fresh tangent blocks.
    #[error(
        "generalized-α: Newton's iteration did not converge in the step to t = {time} s \
         ({iterations} iterations, residual ∞-norm {residual:e})"
    )]
    NewtonFailed {
        /// The step's end time (s).
        time: f64,
        /// Iterations of the last attempt.
        iterations: usize,
        /// ‖r‖∞ at the last iteration (in the residual's units; NaN if it was not finite).
        residual: f64,
    },
}

/// Counts of the work done (since the start).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct AlphaStats {
    /// Steps taken.
    pub steps: usize,
    /// Residual evaluations.
    pub residuals: usize,
    /// Newton iterations (each one solve with S).
    pub iterations: usize,
    /// Tangent-block evaluations.
    pub tangents: usize,
    /// Factorisations of S (or of M at the start).
    pub factorizations: usize,
}

/// The generalized-α integrator (module docs). Build with [`GeneralizedAlpha::new`].
#[derive(Debug, Clone)]
pub struct GeneralizedAlpha {
    params: AlphaParameters,
    /// The nominal step (s).
    step: f64,
    /// The current step (s): the nominal one unless [`OrdinaryNumericalMethod::set_h`] changed it.
    h: f64,
    rtol: f64,
    atol: f64,
    /// Newton iterations per attempt (default 8).
    pub max_iterations: usize,
    /// A step that converged with a contraction rate above this refreshes the tangent blocks at the next
    /// step (default 0.25).
    pub refresh_contraction: f64,
    n: usize,
    t: f64,
    q: Vec<f64>,
    v: Vec<f64>,
    qdd: Vec<f64>,
    a: Vec<f64>,
    t_prev: f64,
    q_prev: Vec<f64>,
    v_prev: Vec<f64>,
    qdd_prev: Vec<f64>,
    tangent: Tangent,
    lu: Lu,
    row_norms: Vec<f64>,
    factored_for: Option<f64>,
    refresh_next: bool,
    started: bool,
    q1: Vec<f64>,
    v1: Vec<f64>,
    x: Vec<f64>,
    r: Vec<f64>,
    dq: Vec<f64>,
    stats: AlphaStats,
    /// The first-order face: its scratch, the state y = (q, v) and the previous one, and the status.
    first: Option<FirstOrderScratch>,
    y: Vec<f64>,
    y_prev: Vec<f64>,
    status: Status<f64, Vec<f64>>,
}

impl GeneralizedAlpha {
    /// Generalized-α with the step h (s) and Newton tolerances rtol = 1e-8, atol = 1e-10 (on q).
    pub fn new(params: AlphaParameters, h: f64) -> Result<Self, GeneralizedAlphaError> {
        if !(h > 0.0 && h.is_finite()) {
            return Err(GeneralizedAlphaError::Step(h));
        }
        Ok(Self {
            params,
            step: h,
            h,
            rtol: 1e-8,
            atol: 1e-10,
            max_iterations: 8,
            refresh_contraction: 0.25,
            n: 0,
            t: 0.0,
            q: Vec::new(),
            v: Vec::new(),
            qdd: Vec::new(),
            a: Vec::new(),
            t_prev: 0.0,
            q_prev: Vec::new(),
            v_prev: Vec::new(),
            qdd_prev: Vec::new(),
            tangent: Tangent::new(0),
            lu: Lu::default(),
            row_norms: Vec::new(),
            factored_for: None,
            refresh_next: false,
            started: false,
            q1: Vec::new(),
            v1: Vec::new(),
            x: Vec::new(),
            r: Vec::new(),
            dq: Vec::new(),
            stats: AlphaStats::default(),
            first: None,
            y: Vec::new(),
            y_prev: Vec::new(),
            status: Status::Uninitialized,
        })
    }

    /// The Newton iteration's tolerances on q (weights atol + rtol·|qᵢ|).
    pub fn with_tolerances(mut self, rtol: f64, atol: f64) -> Result<Self, GeneralizedAlphaError> {
        let ok = |x: f64| x > 0.0 && x.is_finite();
        if !(ok(rtol) && ok(atol)) {
            return Err(GeneralizedAlphaError::Tolerance { rtol, atol });
        }
        (self.rtol, self.atol) = (rtol, atol);
        Ok(self)
    }

    /// The parameters.
    pub fn parameters(&self) -> &AlphaParameters {
        &self.params
    }

    /// Time (s).
    pub fn t(&self) -> f64 {
        self.t
    }

    /// The coordinates q.
    pub fn q(&self) -> &[f64] {
        &self.q
    }

    /// The rates v = q̇.
    pub fn v(&self) -> &[f64] {
        &self.v
    }

    /// The acceleration q̈ (satisfying r = 0 to the Newton tolerance).
    pub fn acceleration(&self) -> &[f64] {
        &self.qdd
    }

    /// Work counts since the start.
    pub fn stats(&self) -> AlphaStats {
        self.stats
    }

    /// Starts at (t₀, q₀, v₀): evaluates the tangent blocks and solves M q̈₀ = f for the initial
    /// acceleration (a₀ = q̈₀).
    pub fn start<S: SecondOrderSystem + ?Sized>(
        &mut self,
        sys: &S,
        t0: f64,
        q0: &[f64],
        v0: &[f64],
    ) -> Result<(), GeneralizedAlphaError> {
        let n = sys.dim();
        for (what, len) in [("q₀", q0.len()), ("v₀", v0.len())] {
            if len != n {
                return Err(GeneralizedAlphaError::Dimension {
                    what,
                    len,
                    expected: n,
                });
            }
        }
        let z = || vec![0.0; n];
        if self.n != n || self.q.len() != n {
            self.n = n;
            (self.qdd, self.a, self.q1, self.v1, self.x) = (z(), z(), z(), z(), z());
            (self.q_prev, self.v_prev, self.qdd_prev) = (z(), z(), z());
            (self.r, self.dq, self.row_norms) = (z(), z(), z());
            self.tangent = Tangent::new(n);
            self.lu = Lu::new(n);
        }
        self.q = q0.to_vec();
        self.v = v0.to_vec();
        (self.t, self.t_prev) = (t0, t0);
        self.stats = AlphaStats::default();
        sys.tangent(t0, q0, v0, &self.x, &mut self.tangent);
        self.stats.tangents += 1;
        self.stats.factorizations += 1;
        if !(self.tangent.is_finite() && self.tangent.factor_mass(&mut self.lu)) {
            return Err(GeneralizedAlphaError::SingularMass { time: t0 });
        }
        // q̈₀ by Newton's iteration on r(q̈) = 0 with ∂r/∂q̈ = M: one correction if M is exact.
        self.qdd.fill(0.0);
        let mut converged = false;
        for _ in 0..self.max_iterations {
            sys.residual(t0, q0, v0, &self.qdd, &mut self.r);
            self.stats.residuals += 1;
            self.dq.copy_from_slice(&self.r);
            self.lu.solve(&mut self.dq);
            let mut norm = 0.0;
            for (x, d) in self.qdd.iter_mut().zip(&self.dq) {
                norm += (d / (self.atol + self.rtol * x.abs())).powi(2);
                *x -= d;
            }
            let norm = (norm / n.max(1) as f64).sqrt();
            if !norm.is_finite() {
                break;
            }
            if norm <= 1.0 {
                converged = true;
                break;
            }
        }
        if !converged {
            return Err(GeneralizedAlphaError::NewtonFailed {
                time: t0,
                iterations: self.max_iterations,
                residual: self.r.iter().fold(0.0, |m: f64, x| m.max(x.abs())),
            });
        }
        self.a.copy_from_slice(&self.qdd);
        self.q_prev.copy_from_slice(&self.q);
        self.v_prev.copy_from_slice(&self.v);
        self.qdd_prev.copy_from_slice(&self.qdd);
        self.factored_for = None;
        self.refresh_next = false;
        self.started = true;
        Ok(())
    }

    /// One step of the nominal length h.
    pub fn advance<S: SecondOrderSystem + ?Sized>(
        &mut self,
        sys: &S,
    ) -> Result<(), GeneralizedAlphaError> {
        self.advance_by(sys, self.step)
    }

    /// Forms and factors S for the step h; `false` if it is singular or not finite.
    fn factor(&mut self, h: f64) -> bool {
        let p = &self.params;
        let bp = (1.0 - p.alpha_m) / (p.beta * h * h * (1.0 - p.alpha_f));
        let gp = p.gamma / (p.beta * h);
        self.stats.factorizations += 1;
        let ok = self.tangent.is_finite()
            && self
                .tangent
                .factor_combination(bp, gp, &mut self.lu, Some(&mut self.row_norms));
        self.factored_for = ok.then_some(h);
        ok
    }

    /// Tangent blocks at (t, q, v, q̈) into `tangent`.
    fn evaluate_tangent<S: SecondOrderSystem + ?Sized>(
        &mut self,
        sys: &S,
        t: f64,
        at_predictor: bool,
    ) {
        let (q, v, a) = if at_predictor {
            (&self.q1, &self.v1, &self.x)
        } else {
            (&self.q, &self.v, &self.qdd)
        };
        sys.tangent(t, q, v, a, &mut self.tangent);
        self.stats.tangents += 1;
        self.factored_for = None;
    }

    /// The predictor: q̈ₙ₊₁ = q̈ₙ and the q, v it implies, into `x`, `q1`, `v1`.
    fn predict(&mut self, h: f64) {
        let p = &self.params;
        for i in 0..self.n {
            let x = self.qdd[i];
            let a1 = (p.alpha_f * self.qdd[i] + (1.0 - p.alpha_f) * x - p.alpha_m * self.a[i])
                / (1.0 - p.alpha_m);
            self.x[i] = x;
            self.v1[i] = self.v[i] + h * ((1.0 - p.gamma) * self.a[i] + p.gamma * a1);
            self.q1[i] =
                self.q[i] + h * self.v[i] + h * h * ((0.5 - p.beta) * self.a[i] + p.beta * a1);
        }
    }

    /// The modified Newton iteration from the predictor: `Ok(θ_max)` on convergence, `Err((iterations,
    /// ‖r‖∞))` otherwise.
    fn iterate<S: SecondOrderSystem + ?Sized>(
        &mut self,
        sys: &S,
        t1: f64,
        h: f64,
    ) -> Result<f64, (usize, f64)> {
        let p = self.params;
        let bp = (1.0 - p.alpha_m) / (p.beta * h * h * (1.0 - p.alpha_f));
        let gp = p.gamma / (p.beta * h);
        let n = self.n.max(1) as f64;
        let mut previous: Option<f64> = None;
        let mut theta_max: f64 = 0.0;
        for k in 0..self.max_iterations {
            sys.residual(t1, &self.q1, &self.v1, &self.x, &mut self.r);
            self.stats.residuals += 1;
            let r_inf = self.r.iter().fold(0.0, |m: f64, x| m.max(x.abs()));
            if !r_inf.is_finite() {
                return Err((k + 1, f64::NAN));
            }
            let mut r_norm = 0.0;
            for ((r, s), q) in self.r.iter().zip(&self.row_norms).zip(&self.q1) {
                r_norm += (r / s / (self.atol + self.rtol * q.abs())).powi(2);
            }
            let r_norm = (r_norm / n).sqrt();
            for (d, r) in self.dq.iter_mut().zip(&self.r) {
                *d = -r;
            }
            self.lu.solve(&mut self.dq);
            self.stats.iterations += 1;
            let mut d_norm = 0.0;
            for i in 0..self.n {
                let d = self.dq[i];
                d_norm += (d / (self.atol + self.rtol * self.q1[i].abs())).powi(2);
                self.q1[i] += d;
                self.v1[i] += gp * d;
                self.x[i] += bp * d;
            }
            let d_norm = (d_norm / n).sqrt();
            let eta = match previous {
                Some(prev) if prev > 0.0 => {
                    let theta = d_norm / prev;
                    theta_max = theta_max.max(theta);
                    if theta >= 1.0 {
                        return Err((k + 1, r_inf));
                    }
                    theta / (1.0 - theta)
                }
                _ => 1.0,
            };
            if eta * d_norm <= 1.0 && r_norm <= 1.0 {
                return Ok(theta_max);
            }
            previous = Some(d_norm);
            if k + 1 == self.max_iterations {
                return Err((k + 1, r_inf));
            }
        }
        Err((self.max_iterations, f64::NAN))
    }

    /// One step of length h (module docs).
    fn advance_by<S: SecondOrderSystem + ?Sized>(
        &mut self,
        sys: &S,
        h: f64,
    ) -> Result<(), GeneralizedAlphaError> {
        if !self.started {
            return Err(GeneralizedAlphaError::NotStarted);
        }
        if !(h > 0.0 && h.is_finite()) {
            return Err(GeneralizedAlphaError::Step(h));
        }
        let t1 = self.t + h;
        let mut fresh = false;
        if self.refresh_next {
            self.evaluate_tangent(sys, self.t, false);
            (fresh, self.refresh_next) = (true, false);
        }
        if self.factored_for != Some(h) && !self.factor(h) {
            if fresh {
                return Err(GeneralizedAlphaError::SingularIterationMatrix { time: self.t });
            }
            self.evaluate_tangent(sys, self.t, false);
            fresh = true;
            if !self.factor(h) {
                return Err(GeneralizedAlphaError::SingularIterationMatrix { time: self.t });
            }
        }
        let theta = loop {
            self.predict(h);
            match self.iterate(sys, t1, h) {
                Ok(theta) => break theta,
                Err((iterations, residual)) => {
                    if fresh {
                        return Err(GeneralizedAlphaError::NewtonFailed {
                            time: t1,
                            iterations,
                            residual,
                        });
                    }
                    // Fresh blocks at the predictor, then the step again.
                    self.predict(h);
                    self.evaluate_tangent(sys, t1, true);
                    fresh = true;
                    if !self.factor(h) {
                        return Err(GeneralizedAlphaError::SingularIterationMatrix { time: t1 });
                    }
                }
            }
        };
        self.refresh_next = theta > self.refresh_contraction;
        // Commit: aₙ₊₁ from the converged q̈ₙ₊₁, then the state.
        let p = &self.params;
        for i in 0..self.n {
            self.a[i] = (p.alpha_f * self.qdd[i] + (1.0 - p.alpha_f) * self.x[i]
                - p.alpha_m * self.a[i])
                / (1.0 - p.alpha_m);
        }
        std::mem::swap(&mut self.q_prev, &mut self.q);
        std::mem::swap(&mut self.v_prev, &mut self.v);
        std::mem::swap(&mut self.qdd_prev, &mut self.qdd);
        self.q.copy_from_slice(&self.q1);
        self.v.copy_from_slice(&self.v1);
        self.qdd.copy_from_slice(&self.x);
        self.t_prev = self.t;
        self.t = t1;
        self.stats.steps += 1;
        Ok(())
    }

    /// q and v at t within the last step by the cubic Hermite interpolants (q with v, v with q̈), into
    /// `q` and `v`; `None` outside the step.
    pub fn state_at(&self, t: f64, q: &mut [f64], v: &mut [f64]) -> Option<()> {
        let h = self.t - self.t_prev;
        if !(t >= self.t_prev && t <= self.t) || h <= 0.0 {
            return None;
        }
        let s = (t - self.t_prev) / h;
        let (s2, s3) = (s * s, s * s * s);
        let (h00, h10, h01, h11) = (
            2.0 * s3 - 3.0 * s2 + 1.0,
            s3 - 2.0 * s2 + s,
            3.0 * s2 - 2.0 * s3,
            s3 - s2,
        );
        for i in 0..self.n.min(q.len()).min(v.len()) {
            q[i] = h00 * self.q_prev[i]
                + h * h10 * self.v_prev[i]
                + h01 * self.q[i]
                + h * h11 * self.v[i];
            v[i] = h00 * self.v_prev[i]
                + h * h10 * self.qdd_prev[i]
                + h01 * self.v[i]
                + h * h11 * self.qdd[i];
        }
        Some(())
    }

    /// The stats' growth since `before`, as `differential-equations`' counts.
    fn evals_since(&self, before: AlphaStats) -> Evals {
        let s = self.stats;
        Evals {
            function: s.residuals - before.residuals,
            jacobian: s.tangents - before.tangents,
            newton: s.iterations - before.iterations,
            decompositions: s.factorizations - before.factorizations,
            solves: s.iterations - before.iterations,
        }
    }
}
