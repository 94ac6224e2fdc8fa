//! The first-order face of generalized-α: `differential-equations`' [`OrdinaryNumericalMethod`] and
//! [`Interpolation`] on y = (q, v) with q' = v, through the second-order view r = a − f_v(t, q, v) (M = I,
//! tangent blocks −∂f_v/∂q, −∂f_v/∂v from [`ODE::jacobian`]).

use std::cell::RefCell;

use differential_equations::error::Error;
use differential_equations::interpolate::Interpolation;
use differential_equations::linalg::Matrix;
use differential_equations::ode::{ODE, OrdinaryNumericalMethod};
use differential_equations::stats::Evals;
use differential_equations::status::Status;

use super::{AlphaStats, GeneralizedAlpha, GeneralizedAlphaError};
use crate::tangent::{SecondOrderSystem, Tangent};

/// The scratch of the first-order face: the state (q, v), f and ∂f/∂y.
#[derive(Debug, Clone)]
pub(super) struct FirstOrderScratch {
    y: Vec<f64>,
    dy: Vec<f64>,
    jac: Matrix<f64>,
}

/// A first-order system y = (q, v), q' = v, as a second-order one with M = I.
struct FirstOrder<'a, F: ?Sized> {
    ode: &'a F,
    nq: usize,
    scratch: RefCell<&'a mut FirstOrderScratch>,
}

impl<F: ODE<f64, Vec<f64>> + ?Sized> SecondOrderSystem for FirstOrder<'_, F> {
    fn dim(&self) -> usize {
        self.nq
    }

    fn residual(&self, t: f64, q: &[f64], v: &[f64], a: &[f64], r: &mut [f64]) {
        let s = &mut **self.scratch.borrow_mut();
        s.y[..self.nq].copy_from_slice(q);
        s.y[self.nq..].copy_from_slice(v);
        self.ode.diff(t, &s.y, &mut s.dy);
        for ((r, a), f) in r.iter_mut().zip(a).zip(&s.dy[self.nq..]) {
            *r = a - f;
        }
    }

    fn tangent(&self, t: f64, q: &[f64], v: &[f64], _a: &[f64], tangent: &mut Tangent) {
        let s = &mut **self.scratch.borrow_mut();
        let nq = self.nq;
        s.y[..nq].copy_from_slice(q);
        s.y[nq..].copy_from_slice(v);
        self.ode.jacobian(t, &s.y, &mut s.jac);
        let (m, c, k) = tangent.blocks_mut();
        for i in 0..nq {
            for j in 0..nq {
                m[i * nq + j] = if i == j { 1.0 } else { 0.0 };
                k[i * nq + j] = -s.jac[(nq + i, j)];
                c[i * nq + j] = -s.jac[(nq + i, nq + j)];
            }
        }
    }
}

impl GeneralizedAlpha {
    /// Runs `f` on the first-order face's system view of `ode`.
    fn with_first_order<F, R>(
        &mut self,
        ode: &F,
        f: impl FnOnce(&mut Self, &FirstOrder<F>) -> R,
    ) -> R
    where
        F: ODE<f64, Vec<f64>> + ?Sized,
    {
        let n = self.y.len();
        let mut scratch = self.first.take().unwrap_or_else(|| FirstOrderScratch {
            y: vec![0.0; n],
            dy: vec![0.0; n],
            jac: Matrix::zeros(n, n),
        });
        let r = f(
            self,
            &FirstOrder {
                ode,
                nq: n / 2,
                scratch: RefCell::new(&mut scratch),
            },
        );
        self.first = Some(scratch);
        r
    }
}

fn bad_input(e: GeneralizedAlphaError) -> Error<f64, Vec<f64>> {
    Error::BadInput { msg: e.to_string() }
}

impl OrdinaryNumericalMethod<f64, Vec<f64>> for GeneralizedAlpha {
    /// Starts on y₀ = (q₀, v₀): checks that y has an even length 2n_q and that f's first n_q components
    /// are v, then [`GeneralizedAlpha::start`].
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
        if !n.is_multiple_of(2) || n == 0 || tf <= t0 {
            return Err(Error::BadInput {
                msg: format!(
                    "generalized-α needs a state (q, v) of even length and tf > t0 (length {n}, \
                     interval [{t0}, {tf}])"
                ),
            });
        }
        let nq = n / 2;
        if self.first.as_ref().is_some_and(|s| s.y.len() != n) {
            self.first = None;
        }
        self.y = y0.clone();
        self.y_prev = y0.clone();
        let mut dy = vec![0.0; n];
        ode.diff(t0, y0, &mut dy);
        if let Some(i) = (0..nq).find(|&i| {
            (dy[i] - y0[nq + i]).abs() > 1e-12 * (1.0 + y0[nq + i].abs()) || !dy[i].is_finite()
        }) {
            return Err(Error::BadInput {
                msg: format!(
                    "generalized-α needs q' = v: component {i} of f at t = {t0} s is {}, the rate \
                     y[{}] is {}",
                    dy[i],
                    nq + i,
                    y0[nq + i]
                ),
            });
        }
        self.h = self.step.min(tf - t0);
        let before = AlphaStats::default();
        self.with_first_order(ode, |m, sys| m.start(sys, t0, &y0[..nq], &y0[nq..]))
            .map_err(bad_input)?;
        self.status = Status::Initialized;
        let mut evals = self.evals_since(before);
        evals.function += 1;
        Ok(evals)
    }

    fn step<F>(&mut self, ode: &F) -> Result<Evals, Error<f64, Vec<f64>>>
    where
        F: ODE<f64, Vec<f64>> + ?Sized,
    {
        let before = self.stats;
        let h = self.h;
        self.with_first_order(ode, |m, sys| m.advance_by(sys, h))
            .map_err(bad_input)?;
        let nq = self.n;
        std::mem::swap(&mut self.y_prev, &mut self.y);
        self.y[..nq].copy_from_slice(&self.q);
        self.y[nq..].copy_from_slice(&self.v);
        self.status = Status::Solving;
        Ok(self.evals_since(before))
    }

    fn t(&self) -> f64 {
        self.t
    }

    fn y(&self) -> &Vec<f64> {
        &self.y
    }

    fn t_prev(&self) -> f64 {
        self.t_prev
    }

    fn y_prev(&self) -> &Vec<f64> {
        &self.y_prev
    }

    fn h(&self) -> f64 {
        self.h
    }

    fn set_h(&mut self, h: f64) {
        self.h = h;
    }

    fn status(&self) -> &Status<f64, Vec<f64>> {
        &self.status
    }

    fn set_status(&mut self, status: Status<f64, Vec<f64>>) {
        self.status = status;
    }
}

impl Interpolation<f64, Vec<f64>> for GeneralizedAlpha {
    /// (q, v) at `t_interp` within the last step ([`GeneralizedAlpha::state_at`]).
    fn interpolate(&mut self, t_interp: f64) -> Result<Vec<f64>, Error<f64, Vec<f64>>> {
        let nq = self.n;
        let mut y = vec![0.0; 2 * nq];
        let (q, v) = y.split_at_mut(nq);
        self.state_at(t_interp, q, v).ok_or(Error::OutOfBounds {
            t_interp,
            t_prev: self.t_prev,
            t_curr: self.t,
        })?;
        Ok(y)
    }
}
