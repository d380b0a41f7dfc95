//! No Rust panic crosses into Python as an abort or a `BaseException`: work
//! that may panic runs in [`guarded`], which turns a panic into
//! `cable.InternalError` (a `RuntimeError`) carrying the panic's message.

use std::panic::{AssertUnwindSafe, catch_unwind};

use pyo3::create_exception;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;

create_exception!(
    cable,
    InternalError,
    PyRuntimeError,
    "A bug in cable: Rust code panicked. The message says where; please report it."
);

/// Runs `f`; a panic becomes `InternalError`.
pub fn guarded<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(result) => result,
        Err(payload) => {
            let message = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic with no message".into());
            Err(InternalError::new_err(format!(
                "internal error (a bug in cable, please report it): {message}"
            )))
        }
    }
}

/// For the tests: panics inside Rust, with the GIL released as in a run.
#[pyfunction(name = "_panic")]
pub fn panic_for_tests(py: Python<'_>, message: String) -> PyResult<()> {
    guarded(|| py.detach(|| panic!("{message}")))
}

/// The CLI's output module, on its first use, hands SIGINT, SIGTERM and
/// SIGHUP to a thread that removes half-written outputs and exits the
/// process: right for `cable`, wrong inside an interpreter, where Ctrl-C is
/// `KeyboardInterrupt`. It is told, here, never to: Python keeps its own
/// handlers whichever thread imports the package first (putting them back
/// after the CLI's was possible from the main thread only, and a dask
/// worker's import left Ctrl-C exiting the whole process).
pub fn keep_python_signals() {
    cable_cli::output::leave_signals();
}
