//! NumPy in and out. Inputs are read as contiguous float64 (anything
//! `numpy.asarray` takes); a wrong shape is a `ValueError` naming the shape
//! expected. Outputs are Rust `Vec`s handed to NumPy, which then owns them:
//! no copy.

use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{IntoPyArray, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// A float64 array read from Python, C-contiguous, borrowed read-only.
#[derive(Debug)]
pub struct Input<'py> {
    array: PyReadonlyArrayDyn<'py, f64>,
    pub shape: Vec<usize>,
}

impl Input<'_> {
    /// The values in C order.
    pub fn values(&self) -> &[f64] {
        self.array.as_slice().expect("made C-contiguous by `read`")
    }
}

/// `obj` as a contiguous float64 array, without a copy when it is one;
/// `name` says which argument in errors.
pub fn read<'py>(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<Input<'py>> {
    let py = obj.py();
    let array = match obj.cast::<PyArrayDyn<f64>>() {
        Ok(a) if a.is_c_contiguous() => a.clone(),
        _ => {
            let np = py.import("numpy")?;
            let converted = np
                .call_method1("ascontiguousarray", (obj, "float64"))
                .map_err(|e| {
                    PyValueError::new_err(format!("{name}: not an array of numbers: {e}"))
                })?;
            converted.cast_into::<PyArrayDyn<f64>>()?
        }
    };
    let shape = array.shape().to_vec();
    let array = array.try_readonly()?;
    Ok(Input { array, shape })
}

/// One state (`[dof]`) or a batch (`[k, dof]`): the number of states and
/// whether it was a batch.
pub fn states(input: &Input<'_>, name: &str, dof: usize) -> PyResult<(usize, bool)> {
    match input.shape.as_slice() {
        [d] if *d == dof => Ok((1, false)),
        [k, d] if *d == dof => Ok((*k, true)),
        shape => Err(PyValueError::new_err(format!(
            "{name} has shape {}; expected ({dof},) for one state or (k, {dof}) for k states",
            show(shape)
        ))),
    }
}

/// `(2, 3)` as Python prints it.
pub fn show(shape: &[usize]) -> String {
    match shape {
        [one] => format!("({one},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(usize::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// The name of `obj`'s Python type (`NoneType`, `ndarray`), for messages.
pub fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_default()
}

/// `values` as an array of `shape`, owned by NumPy (no copy).
pub fn output<'py>(
    py: Python<'py>,
    values: Vec<f64>,
    shape: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    let array = ArrayD::from_shape_vec(IxDyn(shape), values)
        .map_err(|e| PyValueError::new_err(format!("internal shape error: {e}")))?;
    Ok(array.into_pyarray(py).into_any())
}
