//! The extension module `flexrobot._core`: the Rust side of the Python package. The public Python API is
//! `flexrobot/__init__.py`, which re-exports what this module defines. Every entry point calls the same
//! library functions as the command line, so the two give the same numbers.

use pyo3::prelude::*;

mod convert;
mod dynamics;
mod errors;
mod linearize;
mod modes;
mod operating_point;
mod paper;
mod robot;
mod simulate;
mod study;

/// The module: its exception types first, so that every other part can raise them.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    robot::register(m)?;
    simulate::register(m)?;
    linearize::register(m)?;
    modes::register(m)?;
    paper::register(m)?;
    study::register(m)?;
    Ok(())
}
