//! EXPRB43: the exponential Rosenbrock method of order 4 with an embedded method of order 3 of Hochbruck,
//! Ostermann & Schweitzer ("Exponential Rosenbrock-type methods", SIAM J. Numer. Anal. 47, 2009; Hochbruck &
//! Ostermann, "Exponential integrators", Acta Numerica 19, 2010, §2.4), for lightly damped flexible
//! structures.
//!
//! # Why
//!
//! A flexible link's modal coordinates ring at their natural frequencies for as long as the run lasts, and
//! the highest one is stiff. An explicit method's step is bounded by the fastest mode's stability limit;
//! an implicit one (RODAS4) must resolve every period of the ringing to its tolerance. An exponential
//! method integrates the linearisation at the start of each step exactly, oscillation included, so its
//! step is limited only by how fast the *nonlinear remainder* f(t, u) − J u − v t changes: for the paper
//! rig's spin-up (a 22.85 Hz and a 143 Hz mode ringing under gravity) steps of about 0.1 s, 111 of them
//! for 10 s at rtol 1e-6, where DOP853 takes 3,184 (`chain/benches/simulate.rs`). Where the motion itself is
//! nonlinear, the gain shrinks: in the benchmark's torque step (the hub free, slewing to 1.1 rad/s with the
//! tip 0.1 m deflected, then stopped by friction) it takes 1,804 steps for 10 s at rtol 1e-6. Without the
//! Coulomb friction the same step takes 1,079: steps of 3 ms while the torque acts, 20 ms at the end, set by
//! the coupling of the large rotation with the beam's swing, the hub rate oscillating by ±0.2 rad/s at
//! about 2 Hz (centrifugal and Coriolis terms, quadratic in the rates, are not in the step's linearisation
//! beyond first order). The other 725 come from the smoothed Coulomb law, at the start from rest and after
//! the hub stops, when its rate oscillates inside the narrow band |q̇| < ω_c (measured with
//! `chain/examples/rig_accuracy.rs` and runs cut at t = 1, 3, 5 s).
//!
//! # The method
//!
//! For u' = f(t, u), with F = f(tₙ, uₙ), J = ∂f/∂u and v = ∂f/∂t at (tₙ, uₙ), Z = hJ and the φ-functions of
//! [`crate::phi`], the non-autonomous form of Hochbruck & Ostermann (2010, §2.4) with c₂ = ½, c₃ = 1:
//!
//! * U₂ = uₙ + (h/2) φ₁(Z/2) F + (h/2)² φ₂(Z/2) v,
//! * U₃ = uₙ + h φ₁(Z) F + h² φ₂(Z) v + h φ₁(Z) D₂,
//! * uₙ₊₁ = uₙ + h φ₁(Z) F + h² φ₂(Z) v + h φ₃(Z)(16 D₂ − 2 D₃) + h φ₄(Z)(−48 D₂ + 12 D₃),
//!
//! where Dᵢ = f(tₙ + cᵢh, Uᵢ) − F − J(Uᵢ − uₙ) − cᵢh v is the change of the nonlinear remainder. The
//! coefficients solve the stiff order conditions Σ bᵢ cᵢ² = 2φ₃, Σ bᵢ cᵢ³ = 6φ₄; dropping the φ₄ term gives
//! the embedded third-order solution, so the error estimate is h φ₄(Z)(−48 D₂ + 12 D₃). The method is
//! exact for every affine system u' = Ju + b + v t, whatever the step.
//!
//! It is not the method for stiff *forcing*: in Prothero-Robinson's y' = λ(y − g(t)) + g'(t) with
//! λ = −10⁶ the remainder −λg(t) is itself stiff and the error estimate behaves as h³ (thousands of
//! steps where RODAS4 takes two dozen). It wants J exact: with forward differences the Dᵢ pick up
//! δJ·(Uᵢ − uₙ), which the error estimate sees (the affine test system of `tests/exprb.rs` then takes
//! hundreds of steps instead of a dozen; on the rig the difference is small).
//!
//! Dense output (order 4 in the same expansion): at tₙ + θh, the same formula with θh for h in the φ
//! arguments and factors,
//!
//! u(θ) = uₙ + θh φ₁(θZ) F + θ²h² φ₂(θZ) v + θ³h φ₃(θZ)(16 D₂ − 2 D₃) + θ⁴h φ₄(θZ)(−48 D₂ + 12 D₃),
//!
//! which is uₙ₊₁ at θ = 1. It follows from D₂ ≈ (h²/8) r̈ + (h³/48) r⃛ and D₃ ≈ (h²/2) r̈ + (h³/6) r⃛ for the
//! remainder r along the solution, matched against the variation-of-constants formula at θh.
//!
//! J comes from the system ([`ODE::jacobian`]; the flexrobot simulator's is exact, `chain::StateFunction::jacobian`),
//! v from a central difference in t, both once per step and kept after a rejection. Step control as in
//! [`crate::rodas`]: err = ‖h φ₄(Z)(−48 D₂ + 12 D₃)‖ in the weighted RMS norm with weights
//! atol + rtol·max(|uₙ|, |uₙ₊₁|), accepted if err ≤ 1, next step h·min(5, max(1/6, 0.9·err^(−1/4))).

use crate::phi::PhiFunctions;
use differential_equations::error::Error;
use differential_equations::interpolate::Interpolation;
use differential_equations::ode::{ODE, OrdinaryNumericalMethod};
use differential_equations::stats::Evals;
use differential_equations::status::Status;

use crate::stepper::{Core, core_accessors};

/// The EXPRB43 integrator state (see the module docs). Build with [`Exprb43::new`].
#[derive(Debug, Clone)]
pub struct Exprb43 {
    /// The integration state; `core.jac` is J and `core.ft` is v = ∂f/∂t at (t, y).
    core: Core,
    /// Step budget (accepted and rejected).
    pub max_steps: usize,
    /// Largest step (s); default unlimited.
    pub h_max: f64,
    /// Right-hand-side evaluations one [`ODE::jacobian`] call costs, for the statistics (`None`: n + 1,
    /// the crate's forward differences).
    pub jacobian_cost: Option<usize>,
    /// J, row-major (a copy of `jac`, for contiguous products).
    jac_rm: Vec<f64>,
    /// Z = hJ, row-major.
    z: Vec<f64>,
    phi: PhiFunctions,
    /// The last accepted step's data for the dense output: J (row-major), F, v, 16D₂ − 2D₃, −48D₂ + 12D₃.
    dense_jac: Vec<f64>,
    dense_f: Vec<f64>,
    dense_v: Vec<f64>,
    dense_d3: Vec<f64>,
    dense_d4: Vec<f64>,
    /// φ-functions for the dense output (a second set, so the step's own are kept): φ_k(θh·J) at the
    /// θh of `dense_at`.
    dense_phi: PhiFunctions,
    /// The θh (s) of `dense_phi` in the last accepted step, and the advances since its direct computation.
    dense_at: Option<(f64, usize)>,
    /// φ_k(δ·J) for the spacing δ (s) of consecutive outputs in the last accepted step, to advance
    /// `dense_phi` from one output to the next ([`PhiFunctions::advance`]).
    spacing_phi: PhiFunctions,
    spacing: Option<f64>,
    stage: Vec<f64>,
    /// The exponential Rosenbrock-Euler part uₙ + hφ₁F + h²φ₂v of the current attempt.
    euler: Vec<f64>,
    d2: Vec<f64>,
    d3: Vec<f64>,
    w3: Vec<f64>,
    w4: Vec<f64>,
}

impl Exprb43 {
    /// EXPRB43 with relative and absolute tolerances and a budget of 10⁷ steps.
    pub fn new(rtol: f64, atol: f64) -> Self {
        Self {
            core: Core::new(rtol, atol),
            max_steps: 10_000_000,
            h_max: f64::INFINITY,
            jacobian_cost: None,
            jac_rm: Vec::new(),
            z: Vec::new(),
            phi: PhiFunctions::new(0),
            dense_jac: Vec::new(),
            dense_f: Vec::new(),
            dense_v: Vec::new(),
            dense_d3: Vec::new(),
            dense_d4: Vec::new(),
            dense_phi: PhiFunctions::new(0),
            dense_at: None,
            spacing_phi: PhiFunctions::new(0),
            spacing: None,
            stage: Vec::new(),
            euler: Vec::new(),
            d2: Vec::new(),
            d3: Vec::new(),
            w3: Vec::new(),
            w4: Vec::new(),
        }
    }

    /// D = f(t + ch, U) − F − J(U − uₙ) − ch v, with f(t + ch, U) in `fval` and U in `stage`.
    fn remainder_change(&self, ch: f64, out: &mut [f64]) {
        let n = self.core.n;
        for (r, o) in out.iter_mut().enumerate() {
            let row = &self.jac_rm[r * n..(r + 1) * n];
            let mut ju = 0.0;
            for ((j, u), y) in row.iter().zip(&self.stage).zip(&self.core.y) {
                ju += j * (u - y);
            }
            *o = self.core.fval[r] - self.core.dy[r] - ju - ch * self.core.ft[r];
        }
    }
}

/// out += c · M x, M n×n row-major.
fn mul_add(m: &[f64], x: &[f64], c: f64, out: &mut [f64]) {
    let n = x.len();
    for (r, o) in out.iter_mut().enumerate() {
        let row = &m[r * n..(r + 1) * n];
        let mut v = 0.0;
        for (a, b) in row.iter().zip(x) {
            v += a * b;
        }
        *o += c * v;
    }
}

impl OrdinaryNumericalMethod<f64, Vec<f64>> for Exprb43 {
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
        let evals = self.core.start(ode, (t0, tf), y0, self.h_max, "EXPRB43")?;
        let n = y0.len();
        let v = || vec![0.0; n];
        self.z = vec![0.0; n * n];
        self.jac_rm = vec![0.0; n * n];
        if self.phi.dim() != n {
            self.phi = PhiFunctions::new(n);
            self.dense_phi = PhiFunctions::new(n);
            self.spacing_phi = PhiFunctions::new(n);
        }
        (self.dense_at, self.spacing) = (None, None);
        self.dense_jac = vec![0.0; n * n];
        self.dense_f = v();
        self.dense_v = v();
        self.dense_d3 = v();
        self.dense_d4 = v();
        self.stage = v();
        self.euler = v();
        self.d2 = v();
        self.d3 = v();
        self.w3 = v();
        self.w4 = v();
        Ok(evals)
    }

    fn step<F>(&mut self, ode: &F) -> Result<Evals, Error<f64, Vec<f64>>>
    where
        F: ODE<f64, Vec<f64>> + ?Sized,
    {
        let mut evals = Evals::default();
        let (h, fresh) =
            self.core
                .begin_attempt(ode, self.max_steps, self.jacobian_cost, &mut evals)?;
        let n = self.core.n;
        if fresh {
            for r in 0..n {
                for c in 0..n {
                    self.jac_rm[r * n + c] = self.core.jac[(r, c)];
                }
            }
        }
        for (z, j) in self.z.iter_mut().zip(&self.jac_rm) {
            *z = h * j;
        }
        if !self.phi.compute(&self.z) {
            self.core.reject(0.2 * h);
            return Ok(evals);
        }
        evals.decompositions += 1;
        // Stage 2 at t + h/2.
        self.stage.copy_from_slice(&self.core.y);
        mul_add(self.phi.half(1), &self.core.dy, 0.5 * h, &mut self.stage);
        mul_add(
            self.phi.half(2),
            &self.core.ft,
            0.25 * h * h,
            &mut self.stage,
        );
        ode.diff(self.core.t + 0.5 * h, &self.stage, &mut self.core.fval);
        evals.function += 1;
        let mut d2 = std::mem::take(&mut self.d2);
        self.remainder_change(0.5 * h, &mut d2);
        self.d2 = d2;
        // The exponential Rosenbrock-Euler part uₙ + hφ₁F + h²φ₂v, kept in `tmp`.
        self.euler.copy_from_slice(&self.core.y);
        mul_add(self.phi.full(1), &self.core.dy, h, &mut self.euler);
        mul_add(self.phi.full(2), &self.core.ft, h * h, &mut self.euler);
        // Stage 3 at t + h.
        self.stage.copy_from_slice(&self.euler);
        mul_add(self.phi.full(1), &self.d2, h, &mut self.stage);
        ode.diff(self.core.t + h, &self.stage, &mut self.core.fval);
        evals.function += 1;
        let mut d3 = std::mem::take(&mut self.d3);
        self.remainder_change(h, &mut d3);
        self.d3 = d3;
        for r in 0..n {
            self.w3[r] = 16.0 * self.d2[r] - 2.0 * self.d3[r];
            self.w4[r] = -48.0 * self.d2[r] + 12.0 * self.d3[r];
        }
        // uₙ₊₁ (into `stage`) and the error estimate hφ₄ w₄ (into `fval`).
        self.stage.copy_from_slice(&self.euler);
        mul_add(self.phi.full(3), &self.w3, h, &mut self.stage);
        self.core.fval.fill(0.0);
        mul_add(self.phi.full(4), &self.w4, h, &mut self.core.fval);
        let mut err = 0.0;
        for r in 0..n {
            let y1 = self.stage[r] + self.core.fval[r];
            err += (self.core.fval[r] / self.core.weight(self.core.y[r], y1)).powi(2);
            self.stage[r] = y1;
        }
        let err = (err / n.max(1) as f64).sqrt();
        if !err.is_finite() {
            self.core.reject(0.2 * h);
            return Ok(evals);
        }
        let fac = (err.powf(0.25) / 0.9).clamp(1.0 / 5.0, 6.0);
        let h_new = (h / fac).min(self.h_max);
        if err <= 1.0 {
            // Dense-output data of this step, before uₙ is overwritten.
            self.dense_jac.copy_from_slice(&self.jac_rm);
            self.dense_f.copy_from_slice(&self.core.dy);
            self.dense_v.copy_from_slice(&self.core.ft);
            self.dense_d3.copy_from_slice(&self.w3);
            self.dense_d4.copy_from_slice(&self.w4);
            (self.dense_at, self.spacing) = (None, None);
            evals.function += self.core.accept(ode, &self.stage, h, h_new);
        } else {
            self.core.reject(h_new);
        }
        Ok(evals)
    }

    core_accessors!();
}

/// The most advances of the dense output's φ-functions before they are computed afresh (their round-off
/// grows with each, as with each doubling; 32 advances cost what 32 doublings would).
const MAX_ADVANCES: usize = 32;

impl Exprb43 {
    /// Z = τ·J of the last accepted step into `z`.
    fn scaled_dense_jacobian(&mut self, tau: f64) {
        for (z, j) in self.z.iter_mut().zip(&self.dense_jac) {
            *z = tau * j;
        }
    }

    /// φ_k(θh·J) of the last accepted step into `dense_phi`, for θh = `th` (s), and the θh they hold.
    ///
    /// Outputs come in increasing time, evenly spaced as a rule, and a long step holds many of them (after
    /// the rig's spin-up, steps of seconds hold dozens of 0.1 s outputs, each of which would take about
    /// ten doublings). So the functions at the previous output are advanced by the spacing δ
    /// ([`PhiFunctions::advance`], φ_k(δJ) computed once per step and spacing) instead of computed
    /// afresh. A spacing that matches the cached one to within rounding (8ε of the time) reuses it: the
    /// functions are then those of a θh that differs from `th` by at most that much, which is returned.
    fn dense_functions(&mut self, th: f64, h: f64) -> Result<f64, Error<f64, Vec<f64>>> {
        let non_finite = || Error::BadInput {
            msg: "EXPRB43 dense output: non-finite Jacobian".into(),
        };
        let rounding = 8.0 * f64::EPSILON * (self.core.t.abs() + h);
        if let Some((at, advances)) = self.dense_at
            && th > at + rounding
            && advances < MAX_ADVANCES
        {
            let delta = th - at;
            let spacing = match self.spacing {
                Some(d) if (d - delta).abs() <= rounding => d,
                _ => {
                    self.scaled_dense_jacobian(delta);
                    if !self.spacing_phi.compute(&self.z) {
                        return Err(non_finite());
                    }
                    self.spacing = Some(delta);
                    delta
                }
            };
            self.dense_phi.advance(&self.spacing_phi, at, spacing);
            let reached = at + spacing;
            self.dense_at = Some((reached, advances + 1));
            return Ok(reached);
        }
        self.scaled_dense_jacobian(th);
        if !self.dense_phi.compute(&self.z) {
            return Err(non_finite());
        }
        self.dense_at = Some((th, 0));
        Ok(th)
    }
}

impl Interpolation<f64, Vec<f64>> for Exprb43 {
    /// The dense output of the last accepted step (see the module docs): the step's formula at θh,
    /// θ = (t − tₙ)/h, with the φ-functions of θhJ.
    fn interpolate(&mut self, t_interp: f64) -> Result<Vec<f64>, Error<f64, Vec<f64>>> {
        let (h, th) = self.core.within_last_step(t_interp)?;
        if th == 0.0 {
            return Ok(self.core.y_prev.clone());
        }
        if t_interp == self.core.t {
            return Ok(self.core.y.clone());
        }
        let th = self.dense_functions(th, h)?;
        let theta = th / h;
        let n = self.core.n;
        let mut u = self.core.y_prev.clone();
        let p = &self.dense_phi;
        mul_add(p.full(1), &self.dense_f, th, &mut u);
        mul_add(p.full(2), &self.dense_v, th * th, &mut u);
        mul_add(p.full(3), &self.dense_d3, theta.powi(3) * h, &mut u);
        mul_add(p.full(4), &self.dense_d4, theta.powi(4) * h, &mut u);
        debug_assert_eq!(u.len(), n);
        Ok(u)
    }
}
