//! `avalanche_simsol._native`: the thin PyO3 layer over the Rust core. Every value it takes goes
//! through the core's parameter table ([`avalanche_simsol::scenario::Inputs`]), every number it
//! returns comes from the core's output table ([`avalanche_simsol::outputs::OUTPUTS`]); the work
//! runs with the GIL released; no panic leaves it (each entry point is inside [`guard`], each
//! member of a batch inside its own `catch_unwind`). The public API is the Python package
//! around it (`avalanche_simsol/__init__.py`).

mod batch;
mod hazard;
mod scenario;
mod solve;
mod tables;

use pyo3::exceptions::{PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use std::any::Any;
use std::panic::{AssertUnwindSafe, catch_unwind};

pyo3::create_exception!(
    _native,
    InternalError,
    PyRuntimeError,
    "A bug in avalanche_simsol: the Rust core panicked. The message says where; please report it with the inputs."
);
pyo3::create_exception!(
    _native,
    SimulationError,
    PyRuntimeError,
    "A run that could not reach its end time: its step limit or time limit was used up, or the integrator failed. \
     The message says where it stopped and what to change."
);

/// Runs `f`, turning a panic into [`InternalError`] instead of letting it reach Python.
pub(crate) fn guard<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|p| Err(InternalError::new_err(internal_message(p.as_ref()))))
}

/// The text of a caught panic, for an [`InternalError`] or a batch member's status.
pub(crate) fn internal_message(payload: &(dyn Any + Send)) -> String {
    let what = avalanche_simsol::panic_message(payload);
    format!("internal error in avalanche_simsol (a bug: please report it with the inputs that caused it): {what}")
}

pub(crate) fn value_error(message: String) -> PyErr {
    PyValueError::new_err(message)
}

pub(crate) fn type_error(message: String) -> PyErr {
    PyTypeError::new_err(message)
}

/// Panics inside the guard of an entry point, to prove that a panic reaches Python as
/// `InternalError` (tests/python/test_python_errors.py). Not part of the API.
#[pyfunction]
fn _panic_for_test(message: String) -> PyResult<()> {
    guard(|| panic!("{message}"))
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("InternalError", m.py().get_type::<InternalError>())?;
    m.add("SimulationError", m.py().get_type::<SimulationError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<scenario::PyScenario>()?;
    m.add_class::<solve::PyRun>()?;
    m.add_function(wrap_pyfunction!(tables::parameters, m)?)?;
    m.add_function(wrap_pyfunction!(tables::columns, m)?)?;
    m.add_function(wrap_pyfunction!(tables::mode_names, m)?)?;
    m.add_function(wrap_pyfunction!(solve::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(batch::simulate_many, m)?)?;
    m.add_function(wrap_pyfunction!(batch::station_outputs, m)?)?;
    m.add_function(wrap_pyfunction!(batch::_member_panics_for_test, m)?)?;
    m.add_function(wrap_pyfunction!(_panic_for_test, m)?)?;
    hazard::register(m)?;
    Ok(())
}
