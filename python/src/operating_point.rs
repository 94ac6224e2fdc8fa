//! The operating point of `Robot.linearize` and `Robot.modes`, as `--at STATE.json`, `--q` and
//! `--from-equilibrium` give it: rest, then the dict `at` ({"q": {COORD: v}, "qd": {...}, "inputs":
//! {INPUT: v}, "currents": {JOINT: A}}), then `q` over its coordinates, then the static equilibrium.

use crate::convert::optional_vector;
use crate::errors;
use flexrobot::chain::{
    ChainModel, EquilibriumOptions, Input, OperatingPoint, StaticEquilibriumError,
    static_equilibrium,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The operating point from `at`, then `q` (a vector of nq values) over its coordinates.
pub(crate) fn operating_point(
    model: &ChainModel,
    at: Option<&Bound<'_, PyDict>>,
    q: Option<&Bound<'_, PyAny>>,
) -> PyResult<OperatingPoint> {
    let mut op = OperatingPoint::rest(model);
    if let Some(at) = at {
        for (k, _) in at.iter() {
            let k: String = k.extract()?;
            if !["q", "qd", "inputs", "currents"].contains(&k.as_str()) {
                return Err(errors::bad(format!(
                    "at: unknown member `{k}` (expected q, qd, inputs, currents)"
                )));
            }
        }
        let members = |key: &str| -> PyResult<Vec<(String, f64)>> {
            let Some(m) = at.get_item(key)? else {
                return Ok(Vec::new());
            };
            let m = m
                .cast_into::<PyDict>()
                .map_err(|_| errors::bad(format!("at: `{key}` must map names to numbers")))?;
            m.iter()
                .map(|(n, x)| {
                    let n: String = n.extract()?;
                    x.extract::<f64>()
                        .ok()
                        .filter(|x| x.is_finite())
                        .map(|x| (n.clone(), x))
                        .ok_or_else(|| {
                            errors::bad(format!("at: `{key}.{n}` is not a finite number"))
                        })
                })
                .collect()
        };
        let index =
            |n: &str| OperatingPoint::coordinate(model, n).map_err(|e| errors::linearize_error(&e));
        for (n, x) in members("q")? {
            op.q[index(&n)?] = x;
        }
        for (n, x) in members("qd")? {
            op.qd[index(&n)?] = x;
        }
        for (n, x) in members("inputs")? {
            op = op.with_input(
                Input::parse(&n).map_err(|e| errors::linearize_error(&e))?,
                x,
            );
        }
        op.currents = members("currents")?;
    }
    if let Some(q) = optional_vector("q", q, model.coordinate_names())? {
        op.q = q;
    }
    Ok(op)
}

/// `from_equilibrium`: the modal coordinates of `op` moved to the static equilibrium at its joint
/// coordinates ([`static_equilibrium`]).
pub(crate) fn settle(model: &ChainModel, op: &mut OperatingPoint) -> PyResult<()> {
    let eq = static_equilibrium(model, &op.q, &EquilibriumOptions::default()).map_err(|e| {
        let message = format!("from_equilibrium: {e}");
        match e {
            StaticEquilibriumError::Dimension { .. }
            | StaticEquilibriumError::NonFinite {
                quantity: "position",
                ..
            } => errors::bad(message),
            _ => errors::failed(message),
        }
    })?;
    op.q = eq.q;
    Ok(())
}
