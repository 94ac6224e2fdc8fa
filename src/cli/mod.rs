//! The commands that live in their own files (the older ones are still in `main.rs`).

pub mod codegen;
pub mod equations;
pub mod linearize;
pub mod modes;
pub mod paper;
pub mod sweep;

use crate::{Failure, bad, failed};
use chain::{LinearizeError, ModesError};

/// Set-up and input errors are bad input (exit 2); failures of the computation are exit 1.
pub fn linearize_failure(e: LinearizeError) -> Failure {
    let computation = match &e {
        LinearizeError::NotPositiveDefinite { .. } => true,
        LinearizeError::NonFinite { quantity, .. } => !matches!(
            *quantity,
            "position" | "velocity" | "input value" | "current"
        ),
        _ => false,
    };
    if computation {
        failed(e.to_string())
    } else {
        bad(e.to_string())
    }
}

/// As [`linearize_failure`] for a modal analysis.
pub fn modes_failure(e: ModesError) -> Failure {
    match e {
        ModesError::Linearize(e) => linearize_failure(e),
        ModesError::NoConvergence { .. } => failed(e.to_string()),
        other => bad(other.to_string()),
    }
}

/// A matrix as rows of numbers (JSON).
pub fn rows(m: &nalgebra::DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| m.row(i).iter().copied().collect())
        .collect()
}
