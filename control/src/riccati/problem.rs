//! The validated problem and its solution: reduction, the doubling with its fallbacks, Newton refinement,
//! and the checks of the result (steps 1, 4 and 5 of the module documentation).

use super::{ControlError, Time, check_matrix, symmetric, symmetrize};
use nalgebra::linalg::Cholesky;
use nalgebra::{DMatrix, DVector};

use super::doubling::{cayley, doubling, unreached_mode};
use super::lyapunov::{solve_lyapunov, solve_stein};
use super::schur::eigenvalues;
use super::{
    DoublingFailure, Evaluation, PBH_LOOSE, PBH_STRICT, Pencil, Problem, RECOVERY_NEWTON_STEPS,
    REGULARISATION, Reduced, RiccatiOptions, RiccatiSolution,
};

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

pub(super) fn check_options(options: &RiccatiOptions) -> Result<(), ControlError> {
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
