//! `cable.static` and `cable.modes`: placeholder until written.
use pyo3::prelude::*;

#[pyfunction(name = "static")]
pub fn statics() -> PyResult<()> {
    Ok(())
}

#[pyfunction]
pub fn modes() -> PyResult<()> {
    Ok(())
}
