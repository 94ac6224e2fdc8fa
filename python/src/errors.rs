//! The Python exceptions: one per error family of the library, each carrying the CLI's message and, where the
//! library names a place, that place as attributes (`.line`, `.element`, `.time`, `.coordinate`).

use flexrobot::run::FailureKind;
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyUserWarning, PyValueError};
use pyo3::prelude::*;

create_exception!(
    _core,
    LoadError,
    PyValueError,
    "A robot file that cannot be read or is not a valid robot. `.line` and `.element` name the place in \
     the file (None where the error has none); the message is the command line's."
);
create_exception!(
    _core,
    SimulationError,
    PyRuntimeError,
    "A run that could not be completed. `.time` (s) and `.coordinate` name where it stopped (None where \
     the error has none); the message is the command line's."
);
create_exception!(
    _core,
    DeflectionRangeWarning,
    PyUserWarning,
    "A run whose flexible link's tip deflected beyond the range its beam model was measured \
     over (5 % of the link's length, docs/model.md §6.9): issued once per such link by `Robot.simulate`, \
     whose `Trajectory.warnings` holds the same warnings with their link, peak, time and limit."
);

/// Adds the exception and warning types to the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("LoadError", py.get_type::<LoadError>())?;
    m.add("SimulationError", py.get_type::<SimulationError>())?;
    m.add(
        "DeflectionRangeWarning",
        py.get_type::<DeflectionRangeWarning>(),
    )?;
    Ok(())
}

/// A load error as a Python `LoadError` with the command line's message (`PATH: line N: ...`), its line
/// and element as attributes.
pub(crate) fn load_error(
    py: Python<'_>,
    path: &std::path::Path,
    e: &flexrobot::chain::LoadError,
) -> PyErr {
    let message = match e {
        // The reading error names the path already.
        flexrobot::chain::LoadError::Io { .. } => e.to_string(),
        e => format!("{}: {e}", path.display()),
    };
    let err = LoadError::new_err(message);
    let value = err.value(py);
    let set = value
        .setattr("line", e.line())
        .and_then(|()| value.setattr("element", e.element()))
        .and_then(|()| value.setattr("path", path.display().to_string()));
    match set {
        Ok(()) => err,
        Err(e) => e,
    }
}

/// A simulation error: bad input (the command line's exit 2) as `ValueError`, a run that did not finish
/// as `SimulationError` with `.time` and `.coordinate`; the message is the command line's, with the
/// keyword argument's name for an option.
pub(crate) fn simulation_error(py: Python<'_>, e: &flexrobot::chain::SimulationError) -> PyErr {
    use flexrobot::chain::{SimulationError as E, SimulationOption as O};
    let input = flexrobot::run::simulation_failure_kind(e) == FailureKind::BadInput;
    if let E::InvalidOption {
        option,
        value,
        reason,
    } = e
    {
        let arg = match option {
            O::TEnd => "t_end",
            O::Dt => "dt_out",
            O::Step => "fixed_step",
            O::RhoInfinity => "rho_inf",
            O::Method => "method",
            O::Rtol => "rtol",
            O::Atol => "atol",
            O::DeflectionLimit => "deflection_limit",
            O::SampleTime => "sample_time",
            other => other.name(),
        };
        return PyValueError::new_err(format!("{arg} {value}: {reason}"));
    }
    if input {
        return PyValueError::new_err(e.to_string());
    }
    let err = SimulationError::new_err(format!("simulation failed: {e}"));
    let value = err.value(py);
    let set = value
        .setattr("time", e.time())
        .and_then(|()| value.setattr("coordinate", e.coordinate()));
    match set {
        Ok(()) => err,
        Err(e) => e,
    }
}

/// Bad input: a `ValueError` with `message`.
pub(crate) fn bad(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}

/// A computation that failed: a `RuntimeError` with `message`.
pub(crate) fn failed(message: impl Into<String>) -> PyErr {
    PyRuntimeError::new_err(message.into())
}

/// An error of `kind` ([`FailureKind`]): bad input as `ValueError`, a failure of the computation as
/// `RuntimeError`, with `message`.
pub(crate) fn of_kind(kind: FailureKind, message: impl Into<String>) -> PyErr {
    match kind {
        FailureKind::BadInput => bad(message),
        FailureKind::Computation => failed(message),
    }
}

/// A linearization error as the command line sorts it ([`flexrobot::run::linearize_failure_kind`]).
pub(crate) fn linearize_error(e: &flexrobot::chain::LinearizeError) -> PyErr {
    of_kind(flexrobot::run::linearize_failure_kind(e), e.to_string())
}

/// A modal analysis error as the command line sorts it ([`flexrobot::run::modes_failure_kind`]).
pub(crate) fn modes_error(e: &flexrobot::chain::ModesError) -> PyErr {
    of_kind(flexrobot::run::modes_failure_kind(e), e.to_string())
}
