//! `Robot.mass_matrix`, `.bias`, `.inverse_dynamics`, `.forward_dynamics`: the quantities of
//! `flexrobot dynamics` at one state (docs/model.md, the equations of motion M(q) q̈ + h(q, q̇) = τ).

use crate::convert::{to_array1, to_array2, vector};
use crate::errors;
use crate::robot::Robot;
use flexrobot::chain::{self, ChainWorkspace};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

/// Refuses a result with a non-finite entry, as the command line does.
fn finite(v: &[f64]) -> PyResult<()> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(errors::failed("a result is not finite at this state"))
    }
}

#[pymethods]
impl Robot {
    /// The mass matrix M(q), nq × nq, at the coordinates `q` (length nq, `Robot.coordinates` order).
    #[pyo3(signature = (q))]
    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let model = self.model(false)?;
        let q = vector("q", q, model.coordinate_names())?;
        let m = py.detach(|| {
            let mut ws = ChainWorkspace::<f64>::new(&model);
            chain::mass_matrix(&model, &mut ws, &q).clone()
        });
        finite(m.as_slice())?;
        Ok(to_array2(py, &m))
    }

    /// The bias vector h(q, q̇) (Coriolis, centrifugal, elastic, damping and, with `gravity`, gravity
    /// forces), length nq.
    #[pyo3(signature = (q, qd, *, gravity = true))]
    fn bias<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        gravity: bool,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let model = self.model(gravity)?;
        let names = model.coordinate_names();
        let (q, qd) = (vector("q", q, names)?, vector("qd", qd, names)?);
        let h = py.detach(|| {
            let mut ws = ChainWorkspace::<f64>::new(&model);
            chain::bias_forces(&model, &mut ws, &q, &qd).clone()
        });
        finite(h.as_slice())?;
        Ok(to_array1(py, h.as_slice()))
    }

    /// The inverse dynamics τ = M(q) q̈ + h(q, q̇), length nq.
    #[pyo3(signature = (q, qd, qdd, *, gravity = true))]
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
        gravity: bool,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let model = self.model(gravity)?;
        let names = model.coordinate_names();
        let (q, qd, qdd) = (
            vector("q", q, names)?,
            vector("qd", qd, names)?,
            vector("qdd", qdd, names)?,
        );
        let tau = py.detach(|| {
            let mut ws = ChainWorkspace::<f64>::new(&model);
            chain::inverse_dynamics(&model, &mut ws, &q, &qd, &qdd).clone()
        });
        finite(tau.as_slice())?;
        Ok(to_array1(py, tau.as_slice()))
    }

    /// The forward dynamics q̈ = M(q)⁻¹ (τ − h(q, q̇)), length nq (τ zero on modal coordinates).
    #[pyo3(signature = (q, qd, tau, *, gravity = true))]
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        gravity: bool,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let model = self.model(gravity)?;
        let names = model.coordinate_names();
        let (q, qd, tau) = (
            vector("q", q, names)?,
            vector("qd", qd, names)?,
            vector("tau", tau, names)?,
        );
        let qdd = py.detach(|| {
            let mut ws = ChainWorkspace::<f64>::new(&model);
            chain::forward_dynamics(&model, &mut ws, &q, &qd, &tau)
                .cloned()
                .map_err(|e| e.to_string())
        });
        let qdd = qdd.map_err(errors::failed)?;
        finite(qdd.as_slice())?;
        Ok(to_array1(py, qdd.as_slice()))
    }
}
