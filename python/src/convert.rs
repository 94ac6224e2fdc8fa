//! Between numpy and the library: vectors checked against the length the model expects (a `ValueError`
//! naming the argument and that length), and matrices out as 2-D arrays.

use nalgebra::DMatrix;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// Reads `value` (any sequence or array of numbers) as a vector of `names.len()` finite values; the
/// error names `arg`, the expected length and the coordinates.
pub(crate) fn vector(arg: &str, value: &Bound<'_, PyAny>, names: &[String]) -> PyResult<Vec<f64>> {
    let v = floats(arg, value)?;
    let shape = v.shape().to_vec();
    if shape.len() != 1 || shape[0] != names.len() {
        return Err(PyValueError::new_err(format!(
            "`{arg}` has shape {}, expected length {} (one per coordinate: {})",
            shape_text(&shape),
            names.len(),
            names.join(", ")
        )));
    }
    let v: Vec<f64> = v.as_array().iter().copied().collect();
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "`{arg}`: entry {i} (`{}`) is {}, not finite",
            names[i], v[i]
        )));
    }
    Ok(v)
}

/// An optional vector: `None` stays `None`.
pub(crate) fn optional_vector(
    arg: &str,
    value: Option<&Bound<'_, PyAny>>,
    names: &[String],
) -> PyResult<Option<Vec<f64>>> {
    value
        .filter(|v| !v.is_none())
        .map(|v| vector(arg, v, names))
        .transpose()
}

/// Reads `value` as a finite `rows × cols` matrix; the error names `arg` and the expected shape.
pub(crate) fn matrix(
    arg: &str,
    value: &Bound<'_, PyAny>,
    rows: usize,
    cols: usize,
) -> PyResult<DMatrix<f64>> {
    let v = floats(arg, value)?;
    let shape = v.shape().to_vec();
    if shape != [rows, cols] {
        return Err(PyValueError::new_err(format!(
            "`{arg}` has shape {}, expected ({rows}, {cols})",
            shape_text(&shape)
        )));
    }
    let a = v.as_array();
    let m = DMatrix::from_fn(rows, cols, |i, j| a[[i, j]]);
    if m.iter().any(|x| !x.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "`{arg}` has a non-finite entry"
        )));
    }
    Ok(m)
}

/// The size n of a square matrix argument (its number of rows; the shape itself is checked by
/// [`matrix`]).
pub(crate) fn square_size(arg: &str, value: &Bound<'_, PyAny>) -> PyResult<usize> {
    Ok(floats(arg, value)?.shape().first().copied().unwrap_or(0))
}

/// The number of columns of a matrix argument (0 for one that is not 2-D; [`matrix`] then says so).
pub(crate) fn columns(arg: &str, value: &Bound<'_, PyAny>) -> PyResult<usize> {
    Ok(floats(arg, value)?.shape().get(1).copied().unwrap_or(0))
}

/// The shape of an array of floats of `value`, as numpy's `asarray(value, dtype=float)` makes it.
fn floats<'py>(arg: &str, value: &Bound<'py, PyAny>) -> PyResult<PyReadonlyArrayDyn<'py, f64>> {
    let py = value.py();
    let np = py.import("numpy")?;
    let kwargs = pyo3::types::PyDict::new(py);
    kwargs.set_item("dtype", np.getattr("float64")?)?;
    let array = np
        .call_method("asarray", (value,), Some(&kwargs))
        .map_err(|e| PyValueError::new_err(format!("`{arg}`: not an array of numbers ({e})")))?;
    array
        .extract::<PyReadonlyArrayDyn<'py, f64>>()
        .map_err(|e| PyValueError::new_err(format!("`{arg}`: not an array of numbers ({e})")))
}

/// `(3,)`, `(2, 4)`: numpy's way of printing a shape.
fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        s => format!(
            "({})",
            s.iter()
                .map(|n| n.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// A matrix as a 2-D numpy array.
pub(crate) fn to_array2<'py>(py: Python<'py>, m: &DMatrix<f64>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((m.nrows(), m.ncols()), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// A vector as a 1-D numpy array.
pub(crate) fn to_array1<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}

/// The gravity of `gravity=True` (as the command line's `--gravity on`): −9.81 m/s² along the root
/// frame's z.
pub(crate) fn gravity(on: bool) -> [f64; 3] {
    if on { [0.0, 0.0, -9.81] } else { [0.0; 3] }
}
