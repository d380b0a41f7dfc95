//! `cable.Coupled`: the coupling stepper of `cable_runtime::coupling`
//! (docs/coupling.md) for a vessel simulator in Python: hang-off kinematics
//! in, the cable's force on the vessel out, NumPy arrays both ways.

use cable_runtime::coupling::{Coupled, CouplingError};
use pyo3::exceptions::{PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;

use crate::arrays::{output, read, type_name};
use crate::guard::guarded;
use crate::scenario::{PyScenario, initial};

fn error(e: CouplingError) -> PyErr {
    match e {
        CouplingError::Integrate(_) | CouplingError::Statics(_) | CouplingError::Stiffness(_) => {
            PyRuntimeError::new_err(e.to_string())
        }
        other => PyValueError::new_err(other.to_string()),
    }
}

/// A cable stepped by a vessel simulator. Vectors are world-frame, z up,
/// SI: `[x, y, z]` for a 3D scenario, `[x, z]` for a planar one (whose
/// hang-off moves vertically only: x and its rates 0).
#[pyclass(name = "Coupled", module = "cable")]
#[derive(Debug)]
pub struct PyCoupled {
    inner: Coupled,
}

/// A real number, or a TypeError naming the argument (PyO3's own names none).
fn number(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<f64> {
    obj.extract::<f64>().map_err(|_| {
        PyTypeError::new_err(format!(
            "{name} must be a real number, not {}",
            type_name(obj)
        ))
    })
}

fn vector(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<f64>> {
    let input = read(obj, name)?;
    if input.shape.len() != 1 {
        return Err(PyValueError::new_err(format!(
            "{name} has shape {}; expected a vector",
            crate::arrays::show(&input.shape)
        )));
    }
    Ok(input.values().to_vec())
}

#[pymethods]
impl PyCoupled {
    /// The scenario's cable at its initial state at t = 0, with its
    /// integrator; the platform's own motion is replaced by the kinematics
    /// given to `step`.
    #[new]
    fn new(py: Python<'_>, scenario: &PyScenario) -> PyResult<Self> {
        // The initial shape's errors as the CLI's.
        initial(py, scenario)?;
        let s = &scenario.inner;
        let inner = py.detach(|| guarded(|| s.coupled().map_err(error)))?;
        Ok(PyCoupled { inner })
    }

    /// Advances from `t` to `t + dt` (or repeats the last step when `t` is
    /// that step's start) with the hang-off at `pos`, `vel`, `acc` at
    /// `t + dt`; returns the force the cable exerts on the vessel at `t + dt`, N.
    /// `t` is matched to rounding (a few ulps, docs/coupling.md), so that a
    /// loop's `k * dt` is the cable's time.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
        dt: &Bound<'py, PyAny>,
        pos: &Bound<'py, PyAny>,
        vel: &Bound<'py, PyAny>,
        acc: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (t, dt) = (number(t, "t")?, number(dt, "dt")?);
        let (pos, vel, acc) = (
            vector(pos, "pos")?,
            vector(vel, "vel")?,
            vector(acc, "acc")?,
        );
        let inner = &mut self.inner;
        let force = py.detach(|| guarded(|| inner.step(t, dt, &pos, &vel, &acc).map_err(error)))?;
        let d = force.len();
        output(py, force, &[d])
    }

    /// The whole state, to restore exactly with `set_state`.
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let s = self.inner.state();
        let n = s.len();
        output(py, s, &[n])
    }

    /// Restores a state from `state()`; the step before it cannot be repeated.
    fn set_state(&mut self, state: &Bound<'_, PyAny>) -> PyResult<()> {
        let s = vector(state, "state")?;
        guarded(|| self.inner.set_state(&s).map_err(error))
    }

    /// The fairlead's quasi-static stiffness −∂F/∂P, N/m, (d, d).
    fn stiffness<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let inner = &self.inner;
        let k = py.detach(|| guarded(|| inner.stiffness().map_err(error)))?;
        let d = self.inner.dimensions();
        output(py, k, &[d, d])
    }

    /// The line's damping −∂F/∂V, N s/m, (d, d).
    fn damping<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let inner = &self.inner;
        let c = py.detach(|| guarded(|| inner.damping().map_err(error)))?;
        let d = self.inner.dimensions();
        output(py, c, &[d, d])
    }

    /// The time the state is at, s.
    #[getter]
    fn time(&self) -> f64 {
        self.inner.time()
    }

    /// 2 or 3: the length of every kinematic vector and force.
    #[getter]
    fn dimensions(&self) -> usize {
        self.inner.dimensions()
    }

    /// The force on the vessel at `time`, N.
    #[getter]
    fn force<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let f = self.inner.force();
        let d = f.len();
        output(py, f, &[d])
    }

    /// The generalised coordinates q at `time`.
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let q = self.inner.q().to_vec();
        let n = q.len();
        output(py, q, &[n])
    }

    /// The nodes P_0..P_n at `time`, (n + 1, 3), world frame, m.
    #[getter]
    fn nodes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let nodes = self.inner.nodes();
        let n = nodes.len();
        output(py, nodes.as_flattened().to_vec(), &[n, 3])
    }

    fn __repr__(&self) -> String {
        format!(
            "Coupled({} links, {}D, t = {} s)",
            self.inner.params().n(),
            self.inner.dimensions(),
            self.inner.time()
        )
    }
}
