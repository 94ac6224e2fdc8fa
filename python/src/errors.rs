//! The Python exceptions: one per error family of the library, each carrying the CLI's message and, where the
//! library names a place, that place as attributes (`.line`, `.element`, `.time`, `.coordinate`).

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

create_exception!(
    _core,
    LoadError,
    PyValueError,
    "A robot file that cannot be read or is not a valid robot (the message names the element and line)."
);
create_exception!(
    _core,
    SimulationError,
    PyRuntimeError,
    "A run that could not be completed (the message names the time and coordinate)."
);

/// Adds the exception types to the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("LoadError", py.get_type::<LoadError>())?;
    m.add("SimulationError", py.get_type::<SimulationError>())?;
    Ok(())
}

/// A load error as a Python `LoadError` with the command line's message (`PATH: line N: ...`).
pub(crate) fn load_error(
    _py: Python<'_>,
    path: &std::path::Path,
    e: &flexrobot::chain::LoadError,
) -> PyErr {
    match e {
        // The reading error names the path already.
        flexrobot::chain::LoadError::Io { .. } => LoadError::new_err(e.to_string()),
        e => LoadError::new_err(format!("{}: {e}", path.display())),
    }
}
