//! `flexrobot.load(path) -> Robot`: a robot file read and validated once, as the command line reads it.

use crate::{convert, errors};
use flexrobot::chain::{self, ChainModel, LoadOptions, RobotDescription};
use flexrobot::info::RobotInfo;
use pyo3::prelude::*;
use std::path::PathBuf;

/// A robot read from an extended URDF file. Immutable: every method computes from the file's model.
#[pyclass(module = "flexrobot", frozen)]
pub(crate) struct Robot {
    pub(crate) path: PathBuf,
    pub(crate) description: RobotDescription,
}

impl Robot {
    /// The chain model of the file with gravity on or off (`--gravity on|off`), as every command builds it.
    pub(crate) fn model(&self, gravity: bool) -> PyResult<ChainModel> {
        ChainModel::new(&self.description, convert::gravity(gravity))
            .map_err(|e| errors::bad(format!("{}: {e}", self.path.display())))
    }
}

#[pymethods]
impl Robot {
    /// The generalised coordinates' names, in the order of every vector (`flexrobot info` order): the
    /// joints' coordinates and the flexible links' modal coordinates.
    #[getter]
    fn coordinates(&self) -> PyResult<Vec<String>> {
        Ok(self.model(false)?.coordinate_names().to_vec())
    }

    /// The path the robot was read from.
    #[getter]
    fn path(&self) -> String {
        self.path.display().to_string()
    }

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

/// Reads and validates a robot file as every command of the command line does. `strict` makes every
/// load warning an error (`--strict`); `joint_dynamics=False` ignores the joints' standard `<dynamics
/// damping friction>` (`--joint-dynamics off`). Raises `LoadError` (with `.line` and `.element`).
#[pyfunction]
#[pyo3(signature = (path, *, strict = false, joint_dynamics = true))]
fn load(py: Python<'_>, path: PathBuf, strict: bool, joint_dynamics: bool) -> PyResult<Robot> {
    let options = LoadOptions::default()
        .strict(strict)
        .joint_dynamics(joint_dynamics);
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
