//! `flexrobot.load(path) -> Robot`: a robot file read and validated once, as the command line reads it.

use crate::errors;
use flexrobot::chain::{self, LoadOptions, RobotDescription};
use flexrobot::info::RobotInfo;
use pyo3::prelude::*;
use std::path::PathBuf;

/// A robot read from an extended URDF file. Immutable: every method computes from the file's model.
#[pyclass(module = "flexrobot", frozen)]
pub(crate) struct Robot {
    pub(crate) path: PathBuf,
    pub(crate) description: RobotDescription,
}

#[pymethods]
impl Robot {
    /// The robot's name (the `<robot name>` attribute).
    #[getter]
    fn name(&self) -> &str {
        self.description.name()
    }

    /// The names of the links, in file order.
    #[getter]
    fn links(&self) -> Vec<String> {
        self.description
            .links()
            .iter()
            .map(|l| l.name.clone())
            .collect()
    }

    /// The names of the joints, in file order.
    #[getter]
    fn joints(&self) -> Vec<String> {
        self.description
            .joints()
            .iter()
            .map(|j| j.name.clone())
            .collect()
    }

    /// The warnings of the load (each as the command line prints it).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.description
            .warnings()
            .iter()
            .map(|w| w.to_string())
            .collect()
    }

    /// The data `flexrobot info --json` prints, as a dict.
    fn info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = serde_json::to_string(&RobotInfo::new(&self.description))
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
        py.import("json")?.call_method1("loads", (text,))
    }

    fn __repr__(&self) -> String {
        format!("Robot({:?})", self.path.display().to_string())
    }
}

/// Reads and validates a robot file. `strict` makes every load warning an error (`--strict`).
#[pyfunction]
#[pyo3(signature = (path, *, strict = false))]
fn load(py: Python<'_>, path: PathBuf, strict: bool) -> PyResult<Robot> {
    let options = LoadOptions::default().strict(strict);
    // The error is boxed across the closure: it is large, and the closure's result is moved out of it.
    let loaded = py.detach(|| chain::from_file_with(&path, &options).map_err(Box::new));
    match loaded {
        Ok(description) => Ok(Robot { path, description }),
        Err(e) => Err(errors::load_error(py, &path, &e)),
    }
}

/// Adds `load` and `Robot`.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Robot>()?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    Ok(())
}
