//! `wmr._native`: the Rust side of the `wmr` Python package. Scenarios, runs, Monte Carlo
//! studies, tuning and identification ([`identify`]) call the `wmr` crates directly, with the
//! GIL released while Rust runs; laws written in Python run inside the same simulator through
//! the controller adapters of [`laws`]. The package's Python layer (`python/wmr/__init__.py`)
//! turns the raw results (numpy columns, the JSON and CSV text of the result files) into its
//! documented classes.

// The library errors are large; one is returned once per call into Rust, never per step.
#![allow(clippy::result_large_err)]
#![warn(missing_docs)]

mod distributed;
mod errors;
mod estimator;
mod identify;
mod interrupt;
mod laws;
mod scenario;
mod studies;

use pyo3::prelude::*;

/// The extension module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    numpy_api(m.py())?;
    m.add("ConfigError", m.py().get_type::<errors::ConfigError>())?;
    m.add_class::<scenario::PyScenario>()?;
    m.add_class::<laws::PySetup>()?;
    m.add_class::<estimator::PyEstimator>()?;
    m.add_function(wrap_pyfunction!(studies::run, m)?)?;
    m.add_function(wrap_pyfunction!(studies::montecarlo, m)?)?;
    m.add_function(wrap_pyfunction!(studies::tune, m)?)?;
    m.add_function(wrap_pyfunction!(studies::plugins, m)?)?;
    m.add_function(wrap_pyfunction!(studies::builtins, m)?)?;
    m.add_function(wrap_pyfunction!(identify::identify, m)?)?;
    m.add_function(wrap_pyfunction!(distributed::montecarlo_runs, m)?)?;
    m.add_function(wrap_pyfunction!(distributed::montecarlo_part, m)?)?;
    m.add_function(wrap_pyfunction!(distributed::montecarlo_merge, m)?)?;
    m.add_function(wrap_pyfunction!(distributed::tune_scores, m)?)?;
    m.add_class::<distributed::TuneSearch>()?;
    Ok(())
}

/// Loads numpy's C API now, while importing the module. rust-numpy loads it on first use and
/// panics if that fails; loading runs Python code (numpy's version check), where a pending
/// Ctrl-C raises `KeyboardInterrupt`: the first array of a process, made after a run, would
/// panic. Here the error is the import's own `KeyboardInterrupt`, and no later use runs
/// Python code.
fn numpy_api(py: Python<'_>) -> PyResult<()> {
    numpy::get_array_module(py)?;
    let _empty = numpy::PyArray1::<f64>::zeros(py, 0, false);
    Ok(())
}
