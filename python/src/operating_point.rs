//! The operating point of `Robot.linearize` and `Robot.modes`, as `--at STATE.json`, `--q` and
//! `--from-equilibrium` give it: rest, then the dict `at` ({"q": {COORD: v}, "qd": {...}, "inputs":
//! {INPUT: v}, "currents": {JOINT: A}}), then `q` over its coordinates, then the static equilibrium.

use crate::convert::optional_vector;
use crate::errors;
use flexrobot::chain::{ChainModel, EquilibriumOptions, OperatingPoint, static_equilibrium};
use flexrobot::run::{StateError, StateMember, operating_point_from_state};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The operating point from `at` ([`operating_point_from_state`]), then `q` (a vector of nq values)
/// over its coordinates.
pub(crate) fn operating_point(
    model: &ChainModel,
    at: Option<&Bound<'_, PyDict>>,
    q: Option<&Bound<'_, PyAny>>,
) -> PyResult<OperatingPoint> {
    let mut op = match at {
        None => OperatingPoint::rest(model),
        Some(at) => {
            let member = |key: &str| -> PyResult<Option<StateMember<PyErr>>> {
                let Some(m) = at.get_item(key)? else {
                    return Ok(None);
                };
                Ok(Some(match m.cast_into::<PyDict>() {
                    Ok(m) => StateMember::Map(
                        m.iter()
                            .map(|(n, x)| Ok((n.extract::<String>()?, x.extract::<f64>().ok())))
                            .collect(),
                    ),
                    Err(_) => StateMember::Other,
                }))
            };
            let keys = at.iter().map(|(k, _)| k.extract::<String>());
            operating_point_from_state(model, keys, member).map_err(|e| match e {
                StateError::Name(e) => errors::linearize_error(&e),
                StateError::Read(e) => e,
                e => errors::bad(format!("at: {e}")),
            })?
        }
    };
    if let Some(q) = optional_vector("q", q, model.coordinate_names())? {
        op.q = q;
    }
    Ok(op)
}

/// `from_equilibrium`: the modal coordinates of `op` moved to the static equilibrium at its joint
/// coordinates ([`static_equilibrium`]).
pub(crate) fn settle(model: &ChainModel, op: &mut OperatingPoint) -> PyResult<()> {
    let eq = static_equilibrium(model, &op.q, &EquilibriumOptions::default()).map_err(|e| {
        errors::of_kind(
            flexrobot::run::equilibrium_failure_kind(&e),
            format!("from_equilibrium: {e}"),
        )
    })?;
    op.q = eq.q;
    Ok(())
}
