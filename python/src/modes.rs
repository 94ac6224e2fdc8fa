//! `Robot.modes(...)`: natural frequencies, damping ratios and mode shapes about an operating point, as
//! `flexrobot modes` computes them ([`chain::modal_analysis`]).

use crate::convert::to_array1;
use crate::errors;
use crate::operating_point::{operating_point, settle};
use crate::robot::Robot;
use flexrobot::chain::{ModalAnalysis, ModeMethod, ModeOptions, modal_analysis};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyComplex, PyDict, PyList};

/// The modes of a robot about an operating point, in the order `flexrobot modes` lists them.
#[pyclass(module = "flexrobot", frozen)]
pub(crate) struct Modes {
    analysis: ModalAnalysis,
}

/// A list of complex numbers as a numpy complex array.
fn complex_array<'py>(
    py: Python<'py>,
    values: impl Iterator<Item = (f64, f64)>,
) -> PyResult<Bound<'py, PyAny>> {
    let list = PyList::empty(py);
    for (re, im) in values {
        list.append(PyComplex::from_doubles(py, re, im))?;
    }
    py.import("numpy")?
        .call_method1("asarray", (list, "complex128"))
}

#[pymethods]
impl Modes {
    /// The robot's name.
    #[getter]
    fn robot(&self) -> String {
        self.analysis.robot.clone()
    }
    /// The coordinates of the shapes' entries.
    #[getter]
    fn coordinates(&self) -> Vec<String> {
        self.analysis.coordinates.clone()
    }
    /// The eigenproblem solved: `symmetric` or `general`.
    #[getter]
    fn method(&self) -> String {
        format!("{:?}", self.analysis.method).to_lowercase()
    }
    /// Natural (undamped) frequencies (Hz).
    #[getter]
    fn frequency_hz<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v: Vec<f64> = self.analysis.modes.iter().map(|m| m.frequency_hz).collect();
        to_array1(py, &v)
    }
    /// Damped frequencies (Hz).
    #[getter]
    fn damped_frequency_hz<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v: Vec<f64> = self
            .analysis
            .modes
            .iter()
            .map(|m| m.damped_frequency_hz)
            .collect();
        to_array1(py, &v)
    }
    /// Damping ratios of the assembled modes.
    #[getter]
    fn damping_ratio<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v: Vec<f64> = self
            .analysis
            .modes
            .iter()
            .map(|m| m.damping_ratio)
            .collect();
        to_array1(py, &v)
    }
    /// Whether each mode is a rigid-body mode (λ = 0).
    #[getter]
    fn rigid_body(&self) -> Vec<bool> {
        self.analysis.modes.iter().map(|m| m.rigid_body).collect()
    }
    /// The eigenvalues λ (1/s), complex.
    #[getter]
    fn eigenvalues<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        complex_array(
            py,
            self.analysis
                .modes
                .iter()
                .map(|m| (m.eigenvalue.re, m.eigenvalue.im)),
        )
    }
    /// The mode shapes, complex, modes × coordinates.
    #[getter]
    fn shapes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let n = self.analysis.coordinates.len();
        let flat = complex_array(
            py,
            self.analysis
                .modes
                .iter()
                .flat_map(|m| m.shape.iter().map(|z| (z.re, z.im))),
        )?;
        flat.call_method1("reshape", (self.analysis.modes.len(), n))
    }
    /// Per mode, the kinetic-energy fractions by group (`{"beam w": 0.97, ...}`), largest first.
    #[getter]
    fn energy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty(py);
        for m in &self.analysis.modes {
            let d = PyDict::new(py);
            for (g, f) in &m.energy {
                d.set_item(g.to_string(), f)?;
            }
            list.append(d)?;
        }
        Ok(list)
    }
    /// Per mode, the group holding most of its kinetic energy and that fraction.
    #[getter]
    fn dominant(&self) -> Vec<(String, f64)> {
        self.analysis
            .modes
            .iter()
            .map(|m| {
                let (g, f) = m.dominant();
                (g.to_string(), f)
            })
            .collect()
    }

    fn __len__(&self) -> usize {
        self.analysis.modes.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "Modes({:?}: {} modes, {})",
            self.analysis.robot,
            self.analysis.modes.len(),
            self.method()
        )
    }
}

#[pymethods]
impl Robot {
    /// The modes about an operating point (rest by default; `at` and `q` as for `linearize`), as
    /// `flexrobot modes` computes them: `spin` {joint: rad/s} spins joints steadily, `free` leaves joints
    /// free (others are held), `eigen` is "auto", "symmetric" or "general". Returns `Modes`.
    #[pyo3(signature = (
        at = None, *, q = None, spin = None, free = None, eigen = "auto", gravity = true,
        from_equilibrium = false
    ))]
    #[allow(clippy::too_many_arguments)]
    fn modes(
        &self,
        py: Python<'_>,
        at: Option<&Bound<'_, PyDict>>,
        q: Option<&Bound<'_, PyAny>>,
        spin: Option<Vec<(String, f64)>>,
        free: Option<Vec<String>>,
        eigen: &str,
        gravity: bool,
        from_equilibrium: bool,
    ) -> PyResult<Modes> {
        let model = self.model(gravity)?;
        let spin = spin.unwrap_or_default();
        if let Some((j, w)) = spin.iter().find(|(_, w)| !w.is_finite()) {
            return Err(errors::bad(format!(
                "spin[{j:?}]: `{w}` is not a finite number"
            )));
        }
        let method = match eigen {
            "auto" => ModeMethod::Auto,
            "symmetric" => ModeMethod::Symmetric,
            "general" => ModeMethod::General,
            m => {
                return Err(errors::bad(format!(
                    "eigen {m:?}: expected auto, symmetric or general"
                )));
            }
        };
        let mut op = operating_point(&model, at, q)?;
        if from_equilibrium {
            settle(&model, &mut op)?;
        }
        let options = ModeOptions {
            operating_point: Some(op),
            spin,
            free: free.unwrap_or_default(),
            method,
        };
        let analysis = py
            .detach(|| modal_analysis(&model, &options))
            .map_err(|e| errors::modes_error(&e))?;
        Ok(Modes { analysis })
    }
}

/// Adds `Modes`.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Modes>()?;
    Ok(())
}
