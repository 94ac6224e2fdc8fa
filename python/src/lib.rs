//! The extension module `flexrobot._core`: the Rust side of the Python package. The public Python API is
//! `flexrobot/__init__.py`, which re-exports what this module defines. Every entry point calls the same
//! library functions as the command line, so the two give the same numbers.

use pyo3::prelude::*;

mod errors;
mod robot;
mod study;

/// The module: its exception types first, so that every other part can raise them.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    robot::register(m)?;
    study::register(m)?;
    Ok(())
}
