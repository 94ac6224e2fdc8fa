//! Whose fault an error of the library is, as the command line and the Python package both report it:
//! bad input (the command line's exit 2, Python's `ValueError`) or a failure of the computation or the
//! run (exit 1, `RuntimeError` or the package's `SimulationError`).

use chain::{LinearizeError, ModesError, SimulationError, StaticEquilibriumError};

/// Bad input, or a failure of what was computed from good input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FailureKind {
    /// The set-up or the values given are wrong (exit 2).
    BadInput,
    /// The computation or the run failed (exit 1).
    Computation,
}

/// A linearization's error: a mass matrix that is not positive definite, or a non-finite value the
/// computation produced (not one given), is the computation's; every other error is bad input.
pub fn linearize_failure_kind(e: &LinearizeError) -> FailureKind {
    let computation = match e {
        LinearizeError::NotPositiveDefinite { .. } => true,
        LinearizeError::NonFinite { quantity, .. } => !quantity.is_given(),
        _ => false,
    };
    if computation {
        FailureKind::Computation
    } else {
        FailureKind::BadInput
    }
}

/// A modal analysis's error: its linearization's as [`linearize_failure_kind`]; an eigen-decomposition
/// that did not converge, or a stop on request, the computation's; every other error bad input.
pub fn modes_failure_kind(e: &ModesError) -> FailureKind {
    match e {
        ModesError::Linearize(e) => linearize_failure_kind(e),
        ModesError::NoConvergence { .. } | ModesError::Cancelled { .. } => FailureKind::Computation,
        _ => FailureKind::BadInput,
    }
}

/// A static equilibrium's error (`--from-equilibrium`): coordinates of the wrong length or a non-finite
/// pose given are bad input; no equilibrium found is the computation's.
pub fn equilibrium_failure_kind(e: &StaticEquilibriumError) -> FailureKind {
    match e {
        StaticEquilibriumError::Dimension { .. }
        | StaticEquilibriumError::NonFinite {
            quantity: "position",
            ..
        } => FailureKind::BadInput,
        _ => FailureKind::Computation,
    }
}

/// A simulation's error: a set-up error (a joint, end point, motor, option, initial state or controller
/// that is wrong, or nothing to simulate) is bad input; a run that did not finish, or whose output could
/// not be written, the computation's.
pub fn simulation_failure_kind(e: &SimulationError) -> FailureKind {
    let input = matches!(
        e,
        SimulationError::UnknownJoint { .. }
            | SimulationError::EndPoint { .. }
            | SimulationError::NoMotor { .. }
            | SimulationError::InvalidOption { .. }
            | SimulationError::InitialState { .. }
            | SimulationError::NothingToSimulate { .. }
            | SimulationError::Controller { .. }
    );
    if input {
        FailureKind::BadInput
    } else {
        FailureKind::Computation
    }
}
