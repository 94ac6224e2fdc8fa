//! RODAS4: the L-stable, stiffly accurate Rosenbrock method of order 4 (embedded order 3, 6 stages) of
//! Hairer & Wanner, *Solving Ordinary Differential Equations II* (2nd ed., Springer 1996), §IV.7, Table 7.2
//! and their code `rodas.f` (METH = 1), with its step-size control and its dense output of order 3.
//!
//! Written by hand because the `differential-equations` crate (0.7), whose DOP853 the simulator uses, has
//! no Rosenbrock method; its Radau5 did not converge with the tolerance on the rig. [`Rodas4`] implements
//! that crate's [`OrdinaryNumericalMethod`] and [`Interpolation`] traits, so it runs any of its
//! [`ODE`]s and plugs into the simulator's driver unchanged.
//!
//! # The method
//!
//! With W = I/(γh) − J, J = ∂f/∂y at (t₀, y₀) and f_t = ∂f/∂t there, each stage i = 1…6 solves
//!
//! W kᵢ = f(t₀ + αᵢh, y₀ + Σ_{j<i} a_ij k_j) + Σ_{j<i} (c_ij/h) k_j + h dᵢ f_t,
//!
//! and y₁ = y₀ + Σ a_6j k_j + k₆ (stiffly accurate: the last stage is the solution); the error estimate is k₆
//! (the difference to the embedded third-order solution). The coefficients are those of `rodas.f` (the
//! transformed a_ij = α_ijΓ⁻¹, c_ij = diag(γ⁻¹) − Γ⁻¹ of Hairer-Wanner (7.25)). The Jacobian is the system's
//! own ([`ODE::jacobian`]; the crate's default is forward differences), formed once per step and kept
//! after a rejected step (the point (t₀, y₀) is the same); f_t is a central difference in t.
//!
//! The simulator supplies its exact Jacobian (`chain::StateFunction::jacobian`: one jet pass of the
//! inverse dynamics over all the directions at once, closed forms for the drives), about half the cost of
//! the forward differences it replaced on the rig (4.6 µs against 10.3 µs with the hub prescribed, 7.0 µs
//! against 12.5 µs with it free, `chain/benches/simulate.rs`, group `rig_state_jacobian`). The forward
//! differences' error (~1e-8 relative) had not shown in the order of convergence either (`ode/tests/rodas.rs` and `chain/tests/simulate_methods.rs`:
//! 4.0 on closed forms, and the rig's error falling 80× per 100× in rtol).
//!
//! Step control: err = ‖k₆‖ in the weighted RMS norm with weights atol + rtol·max(|y₀|, |y₁|); the step is
//! accepted if err ≤ 1, and the next step is h·min(6, max(0.2, 0.9·err^(−1/4))) (no growth right after a
//! rejection), as in `rodas.f`.

use differential_equations::error::Error;
use differential_equations::interpolate::Interpolation;
use differential_equations::ode::{ODE, OrdinaryNumericalMethod};
use differential_equations::stats::Evals;
use differential_equations::status::Status;

use crate::lu::Lu;
use crate::stepper::{Core, core_accessors};

/// γ (the diagonal of Γ).
const GAMMA: f64 = 0.25;
/// Stage times αᵢ (α₅ = α₆ = 1).
const ALPHA: [f64; 4] = [0.0, 0.386, 0.21, 0.63];
/// γᵢ = Σ_j γ_ij, the coefficients of h·f_t (zero for stages 5 and 6).
const D: [f64; 4] = [0.25, -0.1043, 0.1035, -0.3620000000000023e-01];
/// a_ij, row i (stages 2…5; stage 6 adds k₅ with a_65 = 1 to stage 5's argument).
const A: [&[f64]; 5] = [
    &[],
    &[1.544],
    &[0.9466785280815826, 0.2557011698983284],
    &[3.314825187068521, 2.896124015972201, 0.9986419139977817],
    &[
        1.221224509226641,
        6.019134481288629,
        12.53708332932087,
        -0.687886036105895,
    ],
];
/// c_ij, row i (stages 2…6).
const C: [&[f64]; 6] = [
    &[],
    &[-5.6688],
    &[-2.430093356833875, -0.2063599157091915],
    &[-0.1073529058151375, -9.594562251023355, -20.47028614809616],
    &[
        7.496443313967647,
        -10.24680431464352,
        -33.99990352819905,
        11.7089089320616,
    ],
    &[
        8.083246795921522,
        -7.981132988064893,
        -31.52159432874371,
        16.31930543123136,
        -6.058818238834054,
    ],
];
/// Dense output: the coefficients of the two correction terms (`rodas.f`, D21…D35).
const DENSE: [[f64; 5]; 2] = [
    [
        10.12623508344586,
        -7.487995877610167,
        -34.80091861555747,
        -7.992771707568823,
        1.025137723295662,
    ],
    [
        -0.6762803392801253,
        6.087714651680015,
        16.43084320892478,
        24.76722511418386,
        -6.594389125716872,
    ],
];

/// The RODAS4 integrator state (see the module docs). Build with [`Rodas4::new`].
#[derive(Debug, Clone)]
pub struct Rodas4 {
    core: Core,
    /// Step budget (accepted and rejected).
    pub max_steps: usize,
    /// Largest step (s); default unlimited.
    pub h_max: f64,
    /// Right-hand-side evaluations one [`ODE::jacobian`] call costs, for the statistics (`None`: n + 1,
    /// the crate's forward differences).
    pub jacobian_cost: Option<usize>,
    /// LU factors of W.
    lu: Lu,
    k: [Vec<f64>; 6],
    /// The current stage's argument y₀ + Σ a_ij k_j.
    arg: Vec<f64>,
    /// Dense output: the two correction vectors.
    cont: [Vec<f64>; 2],
}

impl Rodas4 {
    /// RODAS4 with relative and absolute tolerances and a budget of 10⁷ steps.
    pub fn new(rtol: f64, atol: f64) -> Self {
        Self {
            core: Core::new(rtol, atol),
            max_steps: 10_000_000,
            h_max: f64::INFINITY,
            jacobian_cost: None,
            lu: Lu::default(),
            k: Default::default(),
            arg: Vec::new(),
            cont: Default::default(),
        }
    }

    /// Forms W = I/(γh) − J and factors it; `false` if W is singular.
    fn factor(&mut self) -> bool {
        let n = self.core.n;
        let fac = 1.0 / (GAMMA * self.core.h);
        let w = self.lu.matrix_mut();
        for i in 0..n {
            for j in 0..n {
                w[i * n + j] = -self.core.jac[(i, j)];
            }
            w[i * n + i] += fac;
        }
        self.lu.factor()
    }
}

impl OrdinaryNumericalMethod<f64, Vec<f64>> for Rodas4 {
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
        let evals = self.core.start(ode, (t0, tf), y0, self.h_max, "RODAS4")?;
        let n = y0.len();
        self.lu = Lu::new(n);
        self.k = std::array::from_fn(|_| vec![0.0; n]);
        self.arg = vec![0.0; n];
        self.cont = std::array::from_fn(|_| vec![0.0; n]);
        Ok(evals)
    }

    fn step<F>(&mut self, ode: &F) -> Result<Evals, Error<f64, Vec<f64>>>
    where
        F: ODE<f64, Vec<f64>> + ?Sized,
    {
        let mut evals = Evals::default();
        let (h, _) =
            self.core
                .begin_attempt(ode, self.max_steps, self.jacobian_cost, &mut evals)?;
        let n = self.core.n;
        if !self.factor() {
            // W singular: retry with half the step.
            self.core.reject(0.5 * h);
            return Ok(evals);
        }
        evals.decompositions += 1;
        // Stages 1…6; stage i's argument is y₀ + Σ a_ij k_j at t₀ + αᵢh (stage 6: stage 5's + k₅).
        for i in 0..6 {
            if i == 0 {
                self.k[0].copy_from_slice(&self.core.dy);
            } else {
                if i < 5 {
                    let a = A[i];
                    for r in 0..n {
                        let mut v = self.core.y[r];
                        for (j, aij) in a.iter().enumerate() {
                            v += aij * self.k[j][r];
                        }
                        self.arg[r] = v;
                    }
                } else {
                    for r in 0..n {
                        self.arg[r] += self.k[4][r];
                    }
                }
                let ti = self.core.t + if i < 4 { ALPHA[i] * h } else { h };
                ode.diff(ti, &self.arg, &mut self.core.fval);
                evals.function += 1;
                let c = C[i];
                for r in 0..n {
                    let mut v = self.core.fval[r];
                    for (j, cij) in c.iter().enumerate() {
                        v += cij / h * self.k[j][r];
                    }
                    self.k[i][r] = v;
                }
            }
            if i < 4 {
                for r in 0..n {
                    self.k[i][r] += h * D[i] * self.core.ft[r];
                }
            }
            self.lu.solve(&mut self.k[i]);
        }
        // y₁ = stage-6 argument + k₆ (into `arg`); error estimate k₆.
        let mut err = 0.0;
        for r in 0..n {
            let y1 = self.arg[r] + self.k[5][r];
            self.arg[r] = y1;
            err += (self.k[5][r] / self.core.weight(self.core.y[r], y1)).powi(2);
        }
        let err = (err / n.max(1) as f64).sqrt();
        evals.solves += 6;
        if !err.is_finite() {
            self.core.reject(0.2 * h);
            return Ok(evals);
        }
        let fac = (err.powf(0.25) / 0.9).clamp(1.0 / 6.0, 5.0);
        let h_new = (h / fac).min(self.h_max);
        if err <= 1.0 {
            // Dense output before y₀ is overwritten: y(s) = (1−s)y₀ + s(y₁ + (1−s)(d₂ + s d₃)).
            for (m, d) in DENSE.iter().enumerate() {
                for r in 0..n {
                    let mut v = 0.0;
                    for (j, dj) in d.iter().enumerate() {
                        v += dj * self.k[j][r];
                    }
                    self.cont[m][r] = v;
                }
            }
            evals.function += self.core.accept(ode, &self.arg, h, h_new);
        } else {
            self.core.reject(h_new);
        }
        Ok(evals)
    }

    core_accessors!();
}

impl Interpolation<f64, Vec<f64>> for Rodas4 {
    /// The dense output of the last accepted step, of order 3: y(s) = (1−s)y₀ + s(y₁ + (1−s)(d₂ + s d₃)),
    /// s = (t − t₀)/h (`rodas.f`, CONTRO).
    fn interpolate(&mut self, t_interp: f64) -> Result<Vec<f64>, Error<f64, Vec<f64>>> {
        let (h, th) = self.core.within_last_step(t_interp)?;
        let s = th / h;
        Ok((0..self.core.n)
            .map(|r| {
                let (y0, y1) = (self.core.y_prev[r], self.core.y[r]);
                (1.0 - s) * y0 + s * (y1 + (1.0 - s) * (self.cont[0][r] + s * self.cont[1][r]))
            })
            .collect())
    }
}
