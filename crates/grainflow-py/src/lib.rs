//! Python bindings of grainflow: the native module `grainflow._grainflow`, re-exported by
//! the pure-Python package `grainflow` (python/grainflow/__init__.py, typed in
//! `__init__.pyi`).
//!
//! * [`simulation`]: `grainflow.Simulation`, one `grainflow::Simulation` (either engine,
//!   docs/conventions.md §1) driven from Python, its state and measurements as numpy arrays;
//! * [`lab`]: `grainflow.collide` and `grainflow.collision`, the binary-collision
//!   laboratory (chapter Figs. 25-2 to 25-8);
//! * [`convert`]: a Python dict turned into the TOML a scenario file holds.
//!
//! Every error a user can cause (`grainflow::Error`, `InvalidParameter`) is raised as
//! `grainflow.ScenarioError`, a subclass of `ValueError`, with the crate's message (file,
//! key path, value, allowed); failures to read or write a file raise `OSError`.

use pyo3::create_exception;
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;

mod convert;
mod lab;
mod simulation;

create_exception!(
    grainflow,
    ScenarioError,
    PyValueError,
    "A scenario, study or argument the simulator refuses. The message names the file, the \
     key path, the value and what is allowed, as `grainflow run` prints it."
);

/// A crate error as a Python exception: `OSError` for files that could not be read or
/// written, `ScenarioError` for everything else.
pub(crate) fn py_err(e: grainflow::Error) -> PyErr {
    match e {
        grainflow::Error::Io { .. } => PyOSError::new_err(e.to_string()),
        other => ScenarioError::new_err(other.to_string()),
    }
}

/// An invalid parameter (key, value, allowed) as a `ScenarioError`.
pub(crate) fn invalid(e: grainflow::error::InvalidParameter) -> PyErr {
    ScenarioError::new_err(e.to_string())
}

/// The native module.
#[pymodule]
fn _grainflow(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("ScenarioError", m.py().get_type::<ScenarioError>())?;
    m.add_class::<simulation::PySimulation>()?;
    m.add_function(wrap_pyfunction!(lab::collide, m)?)?;
    m.add_function(wrap_pyfunction!(lab::collision, m)?)?;
    m.add("DEFAULT_SCENARIO", grainflow::scenario::DEFAULT_SCENARIO)?;
    Ok(())
}
