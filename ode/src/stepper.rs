//! What the hand-written adaptive one-step methods share ([`crate::rodas::Rodas4`], [`crate::exprb::Exprb43`],
//! [`crate::rosw::Ros34pw2`]): the
//! integration state, the start with its initial step, the Jacobian and a central-difference ∂f/∂t at a
//! step's start, the error weights, accepting or rejecting an attempt, and the accessors of
//! `differential-equations`' [`OrdinaryNumericalMethod`](differential_equations::ode::OrdinaryNumericalMethod).

use differential_equations::error::Error;
use differential_equations::linalg::Matrix;
use differential_equations::ode::ODE;
use differential_equations::stats::Evals;
use differential_equations::status::Status;

/// The state of a step-by-step integration and the scratch every method needs.
#[derive(Debug, Clone)]
pub(crate) struct Core {
    pub(crate) rtol: f64,
    pub(crate) atol: f64,
    pub(crate) n: usize,
    pub(crate) t: f64,
    pub(crate) y: Vec<f64>,
    /// f(t, y).
    pub(crate) dy: Vec<f64>,
    pub(crate) t_prev: f64,
    pub(crate) y_prev: Vec<f64>,
    pub(crate) h: f64,
    pub(crate) status: Status<f64, Vec<f64>>,
    /// Attempts so far (accepted and rejected).
    pub(crate) steps: usize,
    /// Whether J and f_t belong to the current (t, y) (after a rejection).
    pub(crate) jacobian_current: bool,
    /// Whether the previous attempt was rejected.
    pub(crate) rejected: bool,
    /// J = ∂f/∂y at (t, y).
    pub(crate) jac: Matrix<f64>,
    /// f_t = ∂f/∂t at (t, y).
    pub(crate) ft: Vec<f64>,
    pub(crate) fval: Vec<f64>,
    pub(crate) tmp: Vec<f64>,
}

impl Core {
    pub(crate) fn new(rtol: f64, atol: f64) -> Self {
        Self {
            rtol,
            atol,
            n: 0,
            t: 0.0,
            y: Vec::new(),
            dy: Vec::new(),
            t_prev: 0.0,
            y_prev: Vec::new(),
            h: 0.0,
            status: Status::Uninitialized,
            steps: 0,
            jacobian_current: false,
            rejected: false,
            jac: Matrix::zeros(0, 0),
            ft: Vec::new(),
            fval: Vec::new(),
            tmp: Vec::new(),
        }
    }

    /// Weight of component i: atol + rtol·max(|a_i|, |b_i|).
    pub(crate) fn weight(&self, a: f64, b: f64) -> f64 {
        self.atol + self.rtol * a.abs().max(b.abs())
    }

    /// Checks the tolerances and the interval, sizes the state for `y0`, evaluates f(t₀, y₀) and sets the
    /// initial step of Hairer, Nørsett & Wanner (I, §II.4), h₀ = 0.01·‖y₀‖/‖f₀‖ in the weighted norm,
    /// within [1e-6·(tf − t₀), min(tf − t₀, h_max)].
    pub(crate) fn start<F: ODE<f64, Vec<f64>> + ?Sized>(
        &mut self,
        ode: &F,
        (t0, tf): (f64, f64),
        y0: &[f64],
        h_max: f64,
        method: &str,
    ) -> Result<Evals, Error<f64, Vec<f64>>> {
        if !(self.rtol > 0.0 && self.atol > 0.0) || tf <= t0 {
            return Err(Error::BadInput {
                msg: format!("{method} needs positive tolerances and tf > t0"),
            });
        }
        let n = y0.len();
        self.n = n;
        self.t = t0;
        self.t_prev = t0;
        self.y = y0.to_vec();
        self.y_prev = y0.to_vec();
        self.dy = vec![0.0; n];
        self.jac = Matrix::zeros(n, n);
        self.ft = vec![0.0; n];
        self.fval = vec![0.0; n];
        self.tmp = vec![0.0; n];
        self.steps = 0;
        self.jacobian_current = false;
        self.rejected = false;
        ode.diff(t0, &self.y, &mut self.dy);
        let (mut ny, mut nf) = (0.0, 0.0);
        for (y, f) in self.y.iter().zip(&self.dy) {
            let w = self.weight(*y, *y);
            ny += (y / w).powi(2);
            nf += (f / w).powi(2);
        }
        let (ny, nf) = ((ny / n.max(1) as f64).sqrt(), (nf / n.max(1) as f64).sqrt());
        let h0 = if ny < 1e-5 || nf < 1e-5 {
            1e-6
        } else {
            0.01 * ny / nf
        };
        self.h = h0.min(tf - t0).min(h_max).max(1e-6 * (tf - t0));
        self.status = Status::Initialized;
        Ok(Evals {
            function: 1,
            ..Default::default()
        })
    }

    /// J = ∂f/∂y from the system and f_t by a central difference in t; returns the evaluations used, with
    /// `cost` the evaluations one [`ODE::jacobian`] call costs (`None`: n + 1, forward differences).
    pub(crate) fn jacobian<F: ODE<f64, Vec<f64>> + ?Sized>(
        &mut self,
        ode: &F,
        cost: Option<usize>,
    ) -> usize {
        ode.jacobian(self.t, &self.y, &mut self.jac);
        self.time_derivative(ode);
        cost.unwrap_or(self.n + 1) + 2
    }

    /// f_t = ∂f/∂t at (t, y) into `ft` by a central difference in t (two evaluations).
    pub(crate) fn time_derivative<F: ODE<f64, Vec<f64>> + ?Sized>(&mut self, ode: &F) {
        // Central difference (error O(δ²), δ = ε^(1/3)·max(|t|, 1)): a forward one's O(δ) error set a
        // visible floor on the global error (`tests/rodas.rs`, Prothero-Robinson).
        let dt = f64::EPSILON.cbrt() * self.t.abs().max(1.0);
        ode.diff(self.t + dt, &self.y, &mut self.fval);
        ode.diff(self.t - dt, &self.y, &mut self.tmp);
        for ((ft, f1), f0) in self.ft.iter_mut().zip(&self.fval).zip(&self.tmp) {
            *ft = (f1 - f0) / (2.0 * dt);
        }
    }

    /// Starts an attempt: counts it against `max_steps`, checks that the step has not underflowed, and
    /// forms J and f_t unless they belong to (t, y) already (after a rejection), adding the evaluations
    /// to `evals` (`cost` as in [`Self::jacobian`]). Returns h and whether J is new.
    pub(crate) fn begin_attempt<F: ODE<f64, Vec<f64>> + ?Sized>(
        &mut self,
        ode: &F,
        max_steps: usize,
        cost: Option<usize>,
        evals: &mut Evals,
    ) -> Result<(f64, bool), Error<f64, Vec<f64>>> {
        let h = self.count_attempt(max_steps)?;
        let fresh = !self.jacobian_current;
        if fresh {
            evals.function += self.jacobian(ode, cost);
            evals.jacobian += 1;
            self.jacobian_current = true;
        }
        Ok((h, fresh))
    }

    /// Counts an attempt against `max_steps` and checks that the step has not underflowed; returns h.
    pub(crate) fn count_attempt(&mut self, max_steps: usize) -> Result<f64, Error<f64, Vec<f64>>> {
        if self.steps >= max_steps {
            return Err(self.error_with_state(|t, y| Error::MaxSteps { t, y }));
        }
        self.steps += 1;
        let h = self.h;
        if h.abs() < 10.0 * f64::EPSILON * self.t.abs().max(1.0) {
            return Err(self.error_with_state(|t, y| Error::StepSize { t, y }));
        }
        Ok(h)
    }

    /// Accepts the attempt of length h: y ← y₁ at t + h, f evaluated there (one evaluation, returned);
    /// the next step is h_new, no longer than h right after a rejection.
    pub(crate) fn accept<F: ODE<f64, Vec<f64>> + ?Sized>(
        &mut self,
        ode: &F,
        y1: &[f64],
        h: f64,
        h_new: f64,
    ) -> usize {
        std::mem::swap(&mut self.y_prev, &mut self.y);
        self.y.copy_from_slice(y1);
        self.t_prev = self.t;
        self.t += h;
        ode.diff(self.t, &self.y, &mut self.dy);
        self.jacobian_current = false;
        self.h = if self.rejected { h_new.min(h) } else { h_new };
        self.rejected = false;
        self.status = Status::Solving;
        1
    }

    /// Rejects the attempt; the next one has length h_new (J and f_t are kept: the point is the same).
    pub(crate) fn reject(&mut self, h_new: f64) {
        self.h = h_new;
        self.rejected = true;
        self.status = Status::RejectedStep;
    }

    /// For a dense output at `t_interp`: the last accepted step's length h and t_interp − t_prev, or
    /// [`Error::OutOfBounds`] outside that step.
    pub(crate) fn within_last_step(
        &self,
        t_interp: f64,
    ) -> Result<(f64, f64), Error<f64, Vec<f64>>> {
        let h = self.t - self.t_prev;
        if !(t_interp >= self.t_prev && t_interp <= self.t) || h <= 0.0 {
            return Err(Error::OutOfBounds {
                t_interp,
                t_prev: self.t_prev,
                t_curr: self.t,
            });
        }
        Ok((h, t_interp - self.t_prev))
    }

    pub(crate) fn error_with_state(
        &self,
        e: fn(f64, Vec<f64>) -> Error<f64, Vec<f64>>,
    ) -> Error<f64, Vec<f64>> {
        e(self.t, self.y.clone())
    }
}

/// The accessors of `OrdinaryNumericalMethod` for a method whose [`Core`] is the field `core`.
macro_rules! core_accessors {
    () => {
        fn t(&self) -> f64 {
            self.core.t
        }

        fn y(&self) -> &Vec<f64> {
            &self.core.y
        }

        fn t_prev(&self) -> f64 {
            self.core.t_prev
        }

        fn y_prev(&self) -> &Vec<f64> {
            &self.core.y_prev
        }

        fn h(&self) -> f64 {
            self.core.h
        }

        fn set_h(&mut self, h: f64) {
            self.core.h = h;
        }

        fn status(&self) -> &Status<f64, Vec<f64>> {
            &self.core.status
        }

        fn set_status(&mut self, status: Status<f64, Vec<f64>>) {
            self.core.status = status;
        }
    };
}
pub(crate) use core_accessors;
