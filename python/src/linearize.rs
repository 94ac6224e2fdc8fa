//! `Robot.linearize(...)`: A, B, C, D about an operating point as `flexrobot linearize` computes them
//! (the same default inputs and outputs), and `lqr`, the regulator gains of the `control` crate.

use crate::convert::{matrix, optional_vector, to_array1, to_array2};
use crate::errors;
use crate::operating_point::{operating_point, settle};
use crate::robot::Robot;
use flexrobot::chain::{DiscreteSystem, EndPoint, LinearSystem, Linearization};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A linear model ẋ = Ax + Bu, y = Cx + Du about an operating point (deviations from x0, u0, y0), with
/// the names of its states, inputs and outputs; with `dt`, also its zero-order-hold discretization.
#[pyclass(module = "flexrobot", frozen)]
pub(crate) struct LinearModel {
    system: LinearSystem,
    discrete: Option<DiscreteSystem>,
}

#[pymethods]
impl LinearModel {
    /// A, nx × nx.
    #[getter(A)]
    fn a<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_array2(py, &self.system.a)
    }
    /// B, nx × nu.
    #[getter(B)]
    fn b<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_array2(py, &self.system.b)
    }
    /// C, ny × nx.
    #[getter(C)]
    fn c<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_array2(py, &self.system.c)
    }
    /// D, ny × nu.
    #[getter(D)]
    fn d<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_array2(py, &self.system.d)
    }
    /// The state names (`q:motor`, `qd:beam.w1`, `i:motor`).
    #[getter]
    fn states(&self) -> Vec<String> {
        self.system.state_names.clone()
    }
    /// The input names (`u:motor`, `tau:shoulder`).
    #[getter]
    fn inputs(&self) -> Vec<String> {
        self.system.input_names.clone()
    }
    /// The output names (`q:motor`, `tip_w:beam`).
    #[getter]
    fn outputs(&self) -> Vec<String> {
        self.system.output_names.clone()
    }
    /// The operating point's state x0.
    #[getter]
    fn x0<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_array1(py, &self.system.state0)
    }
    /// The operating point's input u0.
    #[getter]
    fn u0<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_array1(py, &self.system.input0)
    }
    /// The operating point's output y0.
    #[getter]
    fn y0<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_array1(py, &self.system.output0)
    }
    /// f(x0, u0): zero at an equilibrium.
    #[getter]
    fn xdot0<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_array1(py, &self.system.state_derivative0)
    }
    /// The sample time of the discretization (None without `dt`).
    #[getter]
    fn dt(&self) -> Option<f64> {
        self.discrete.as_ref().map(|d| d.sample_time)
    }
    /// Φ = e^{A dt} of the discretization (None without `dt`).
    #[getter(Phi)]
    fn phi<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        self.discrete.as_ref().map(|d| to_array2(py, &d.phi))
    }
    /// Γ = ∫₀^dt e^{As} ds B of the discretization (None without `dt`).
    #[getter(Gamma)]
    fn gamma<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        self.discrete.as_ref().map(|d| to_array2(py, &d.gamma))
    }

    /// A python-control `StateSpace` (needs the `control` package): continuous, or with `discrete=True`
    /// the zero-order-hold model (Φ, Γ, C, D, dt), names included.
    #[pyo3(signature = (*, discrete = false))]
    fn to_control<'py>(&self, py: Python<'py>, discrete: bool) -> PyResult<Bound<'py, PyAny>> {
        let control = py.import("control")?;
        let s = &self.system;
        let kwargs = PyDict::new(py);
        kwargs.set_item("states", s.state_names.clone())?;
        kwargs.set_item("inputs", s.input_names.clone())?;
        kwargs.set_item("outputs", s.output_names.clone())?;
        let (a, b, dt) = if discrete {
            let d = self.discrete.as_ref().ok_or_else(|| {
                errors::bad("to_control(discrete=True): linearize with dt to discretize")
            })?;
            (&d.phi, &d.gamma, Some(d.sample_time))
        } else {
            (&s.a, &s.b, None)
        };
        let mut args = vec![
            to_array2(py, a).into_any(),
            to_array2(py, b).into_any(),
            to_array2(py, &s.c).into_any(),
            to_array2(py, &s.d).into_any(),
        ];
        if let Some(dt) = dt {
            args.push(dt.into_pyobject(py)?.into_any());
        }
        control.call_method("ss", pyo3::types::PyTuple::new(py, args)?, Some(&kwargs))
    }

    fn __repr__(&self) -> String {
        format!(
            "LinearModel({:?}: {} states, {} inputs, {} outputs)",
            self.system.robot,
            self.system.nx(),
            self.system.input_names.len(),
            self.system.output_names.len()
        )
    }
}

/// Splits name lists: a list of names, each of which may hold several comma-separated ones.
fn names(given: Option<Vec<String>>) -> Vec<String> {
    flexrobot::run::split_names(&given.unwrap_or_default())
}

#[pymethods]
impl Robot {
    /// Linearizes the robot about an operating point, as `flexrobot linearize` does: `at` is the dict
    /// of `--at STATE.json`, `q`, `qd`, `tau` vectors of nq values; `inputs` (default: each joint's
    /// voltage if it has a DC motor, else its torque) and `outputs` (default: joint angles and tip
    /// deflections) take the command line's names; `prescribe` holds joints at their operating motion;
    /// `dt` adds the zero-order-hold discretization. Returns a `LinearModel`.
    #[pyo3(signature = (
        at = None, *, q = None, qd = None, tau = None, inputs = None, outputs = None, prescribe = None,
        end_point = None, gravity = true, dt = None, from_equilibrium = false
    ))]
    #[allow(clippy::too_many_arguments)]
    fn linearize(
        &self,
        py: Python<'_>,
        at: Option<&Bound<'_, PyDict>>,
        q: Option<&Bound<'_, PyAny>>,
        qd: Option<&Bound<'_, PyAny>>,
        tau: Option<&Bound<'_, PyAny>>,
        inputs: Option<Vec<String>>,
        outputs: Option<Vec<String>>,
        prescribe: Option<Vec<String>>,
        end_point: Option<&str>,
        gravity: bool,
        dt: Option<f64>,
        from_equilibrium: bool,
    ) -> PyResult<LinearModel> {
        let lin_err = |e: flexrobot::chain::LinearizeError| errors::linearize_error(&e);
        let model = self.model(gravity)?;
        let prescribe = prescribe.unwrap_or_default();
        let mut lin = Linearization::new(&model);
        flexrobot::run::set_up_inputs(&mut lin, &prescribe, &names(inputs)).map_err(lin_err)?;
        if let Some(spec) = end_point {
            EndPoint::parse(spec)
                .map_err(flexrobot::chain::LinearizeError::from)
                .and_then(|p| lin.end_point(p).map(|_| ()))
                .map_err(|e| errors::bad(format!("end_point: {e}")))?;
        }
        flexrobot::run::set_up_outputs(&model, &mut lin, &names(outputs)).map_err(lin_err)?;
        let mut op = operating_point(&model, at, q)?;
        let coordinates = model.coordinate_names();
        if let Some(qd) = optional_vector("qd", qd, coordinates)? {
            op.qd = qd;
        }
        if let Some(tau) = optional_vector("tau", tau, coordinates)? {
            op = flexrobot::run::with_joint_torques(&model, op, &tau).map_err(|c| {
                errors::bad(format!(
                    "tau: `{c}` is a modal coordinate; its generalised force must be 0"
                ))
            })?;
        }
        if from_equilibrium {
            settle(&model, &mut op)?;
        }
        let system = py.detach(|| lin.linearize(&op)).map_err(lin_err)?;
        let discrete = dt
            .map(|dt| system.discretize(dt))
            .transpose()
            .map_err(|e| errors::bad(format!("dt: {e}")))?;
        Ok(LinearModel { system, discrete })
    }
}

/// What `lqr` returns: the gain K, the Riccati solution X and the closed-loop eigenvalues.
type Regulator<'py> = (
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyAny>,
);

/// The linear-quadratic regulator of the `control` crate: the gain K of u = −Kx for ẋ = Ax + Bu
/// minimising ∫ xᵀQx + uᵀRu dt, or with `dt` given (A, B then Φ, Γ) for x⁺ = Ax + Bu minimising
/// Σ xᵀQx + uᵀRu. Returns (K, X, closed-loop eigenvalues).
#[pyfunction]
#[pyo3(signature = (a, b, q, r, *, discrete = false))]
fn lqr<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
    q: &Bound<'py, PyAny>,
    r: &Bound<'py, PyAny>,
    discrete: bool,
) -> PyResult<Regulator<'py>> {
    let n = crate::convert::square_size("a", a)?;
    let a = matrix("a", a, n, n)?;
    let m = crate::convert::columns("b", b)?;
    let b = matrix("b", b, n, m)?;
    let q = matrix("q", q, n, n)?;
    let r = matrix("r", r, m, m)?;
    let solved = py.detach(|| {
        if discrete {
            flexrobot::control::dlqr(&a, &b, &q, &r, None)
        } else {
            flexrobot::control::lqr(&a, &b, &q, &r, None)
        }
    });
    let l = solved.map_err(|e| errors::failed(format!("lqr: {e}")))?;
    let complex = pyo3::types::PyList::empty(py);
    for z in l.closed_loop_eigenvalues.iter() {
        complex.append(pyo3::types::PyComplex::from_doubles(py, z.re, z.im))?;
    }
    let np = py.import("numpy")?;
    let eigenvalues = np.call_method1("asarray", (complex,))?;
    Ok((to_array2(py, &l.k), to_array2(py, &l.x), eigenvalues))
}

/// Adds `LinearModel` and `lqr`.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<LinearModel>()?;
    m.add_function(wrap_pyfunction!(lqr, m)?)?;
    Ok(())
}
