//! The Python package `cable` (module `cable._cable`, wrapped by
//! `python/cable/__init__.py`): scenarios, the model's terms, statics and
//! modes, and runs, with NumPy arrays handed over without a copy.
//!
//! - [`scenario`]: `Scenario` and `ScenarioError`;
//! - [`model`]: `Model`, the terms of Eq. 9 one state or a batch at a time;
//! - [`run`]: `run` and `Run`, the CLI's run core in memory;
//! - [`sweep`]: one case of `cable.sweep`, as `cable sweep` runs it;
//! - [`coupled`]: `Coupled`, the coupling stepper for vessel simulators;
//! - [`analysis`]: `static` and `modes`, the CLI's `cable static` / `cable modes` data;
//! - [`arrays`]: NumPy in and out, with the expected shapes in errors;
//! - [`guard`]: Rust panics turned into Python exceptions.

pub mod analysis;
pub mod arrays;
pub mod coupled;
pub mod guard;
pub mod model;
pub mod run;
pub mod scenario;
pub mod sweep;

use pyo3::prelude::*;

/// The extension module `cable._cable`.
#[pymodule(name = "_cable")]
fn cable_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    guard::keep_python_signals();
    m.add("ScenarioError", py.get_type::<scenario::ScenarioError>())?;
    m.add("InternalError", py.get_type::<guard::InternalError>())?;
    m.add_class::<scenario::PyScenario>()?;
    m.add_class::<model::PyModel>()?;
    m.add_class::<run::PyRun>()?;
    m.add_class::<coupled::PyCoupled>()?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::presets, m)?)?;
    m.add_function(wrap_pyfunction!(analysis::statics, m)?)?;
    m.add_function(wrap_pyfunction!(analysis::modes, m)?)?;
    m.add_function(wrap_pyfunction!(guard::panic_for_tests, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::run_case, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::check_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::toml_text, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
