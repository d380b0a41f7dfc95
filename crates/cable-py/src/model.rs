//! `cable.Model`: the terms of Eq. 9 (docs/model.md; docs/model3d.md in
//! space) for a scenario's cable, at one state `[dof]` or a batch `[k, dof]`,
//! the loop over a batch in Rust with the GIL released.

use cable_runtime::generated::{Cable60, Cable80, Space80};
use cable_runtime::space::{DynamicCable3, SpatialCable};
use cable_runtime::{CableModel, CableParams, DynamicCable, End, ParamError};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{self, output, read, states};
use crate::guard::guarded;
use crate::scenario::{PyScenario, single_error};

/// A planar or spatial model, shareable across threads.
#[allow(missing_debug_implementations)] // the models are not Debug
pub enum Chain {
    Planar(Box<dyn CableModel + Send + Sync>),
    Spatial(Box<dyn SpatialCable + Send + Sync>),
}

/// The model the CLI's `cable run` picks among those this package carries:
/// the checked-in generated ones (`Cable60`, `Cable80`, `Space80`) where
/// they match, else the dynamic model for any `n`.
pub fn choose(params: &CableParams, dimensions: u8) -> Result<(Chain, &'static str), ParamError> {
    let plain = params.seabed.is_none() && params.needs_ocean().is_none();
    Ok(if dimensions == 3 {
        if params.n() == 80 {
            (Chain::Spatial(Box::new(Space80::new(params)?)), "Space80")
        } else {
            (
                Chain::Spatial(Box::new(DynamicCable3::new(params)?)),
                "DynamicCable3",
            )
        }
    } else {
        match (params.n(), params.end, plain) {
            (60, End::Free, true) => (Chain::Planar(Box::new(Cable60::new(params)?)), "Cable60"),
            (80, End::Fixed, true) => (Chain::Planar(Box::new(Cable80::new(params)?)), "Cable80"),
            _ => (
                Chain::Planar(Box::new(DynamicCable::new(params)?)),
                "DynamicCable",
            ),
        }
    })
}

/// The terms of a scenario's equations of motion.
#[pyclass(name = "Model", module = "cable", frozen)]
pub struct PyModel {
    chain: Chain,
    name: &'static str,
    dof: usize,
    links: usize,
}

impl std::fmt::Debug for PyModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Model({}, dof = {})", self.name, self.dof)
    }
}

impl PyModel {
    fn dims(&self) -> usize {
        match self.chain {
            Chain::Planar(_) => 2,
            Chain::Spatial(_) => 3,
        }
    }
}

#[pymethods]
impl PyModel {
    #[new]
    fn new(py: Python<'_>, scenario: &PyScenario) -> PyResult<Self> {
        let s = &scenario.inner;
        let params = s
            .params()
            .map_err(|e| single_error(py, &scenario.origin, None, e.to_string()))?;
        let (chain, name) = guarded(|| {
            choose(&params, s.dimensions()).map_err(|e| PyValueError::new_err(e.to_string()))
        })?;
        let links = params.n();
        let dof = match chain {
            Chain::Planar(_) => links + 1,
            Chain::Spatial(ref m) => m.coordinates(),
        };
        Ok(PyModel {
            chain,
            name,
            dof,
            links,
        })
    }

    /// Length of q: n + 1 planar (`y, θ_1..θ_n`), 3 (n + 1) in space.
    #[getter]
    fn dof(&self) -> usize {
        self.dof
    }

    /// Number of links n.
    #[getter]
    fn links(&self) -> usize {
        self.links
    }

    /// 2 or 3.
    #[getter]
    fn dimensions(&self) -> usize {
        self.dims()
    }

    /// The Rust type that computes the terms (`Cable60`, `DynamicCable`, ...).
    #[getter]
    fn model(&self) -> &'static str {
        self.name
    }

    /// q̈ at `(t, q, q̇)`: q and qd of shape (dof,) or (k, dof); t a number
    /// or k numbers. The result has q's shape.
    #[pyo3(signature = (q, qd, t = None))]
    fn accelerations<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        t: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let dof = self.dof;
        let q = read(q, "q")?;
        let qd = read(qd, "qd")?;
        let (k, batch) = states(&q, "q", dof)?;
        if qd.shape != q.shape {
            return Err(PyValueError::new_err(format!(
                "qd has shape {}; expected q's shape {}",
                arrays::show(&qd.shape),
                arrays::show(&q.shape)
            )));
        }
        let times = match t {
            None => vec![0.0],
            Some(t) => match t.extract::<f64>() {
                Ok(t) => vec![t],
                Err(_) => {
                    let t = read(t, "t")?;
                    if t.shape != [k] {
                        return Err(PyValueError::new_err(format!(
                            "t has shape {}; expected a number or ({k},), one time per state",
                            arrays::show(&t.shape)
                        )));
                    }
                    t.values().to_vec()
                }
            },
        };
        let (qv, qdv) = (q.values(), qd.values());
        let mut out = vec![0.0; k * dof];
        let work = |out: &mut [f64]| {
            guarded(|| {
                for (i, qdd) in out.chunks_exact_mut(dof).enumerate() {
                    let t = times[if times.len() == 1 { 0 } else { i }];
                    let (q, qd) = (&qv[i * dof..][..dof], &qdv[i * dof..][..dof]);
                    match &self.chain {
                        Chain::Planar(m) => m.accelerations(t, q, qd, qdd),
                        Chain::Spatial(m) => m.accelerations(t, q, qd, qdd),
                    }
                }
                Ok(())
            })
        };
        if batch {
            py.detach(|| work(&mut out))?;
        } else {
            work(&mut out)?;
        }
        output(py, out, &q.shape)
    }

    /// The mass matrix, (dof, dof): I(q) of a planar model; in 3D `∂²T/∂q̇²`
    /// in the model's rates `[Ṗ_0, ė_1..ė_n]`, from the kinetic energy by
    /// polarisation (it is quadratic in q̇). In 3D it is singular along each
    /// `e_i`: the energy sees `ė_i` normal to `e_i` only.
    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let dof = self.dof;
        let q = read(q, "q")?;
        if q.shape != [dof] {
            return Err(PyValueError::new_err(format!(
                "q has shape {}; expected ({dof},), one state",
                arrays::show(&q.shape)
            )));
        }
        let mut out = vec![0.0; dof * dof];
        guarded(|| {
            match &self.chain {
                Chain::Planar(m) => m.mass_matrix(q.values(), &mut out),
                Chain::Spatial(m) => {
                    let q = q.values();
                    let mut u = vec![0.0; dof];
                    let kinetic = |u: &[f64]| m.energy(q, u).kinetic;
                    let mut own = vec![0.0; dof];
                    for i in 0..dof {
                        u[i] = 1.0;
                        own[i] = kinetic(&u);
                        u[i] = 0.0;
                    }
                    for i in 0..dof {
                        out[i * dof + i] = 2.0 * own[i];
                        for j in i + 1..dof {
                            (u[i], u[j]) = (1.0, 1.0);
                            let mij = kinetic(&u) - own[i] - own[j];
                            (u[i], u[j]) = (0.0, 0.0);
                            out[i * dof + j] = mij;
                            out[j * dof + i] = mij;
                        }
                    }
                }
            }
            Ok(())
        })?;
        output(py, out, &[dof, dof])
    }

    /// The nodes P_0..P_n: (n + 1, 2 or 3) for one state, (k, n + 1, 2 or 3)
    /// for a batch; x, (y,) z up, m.
    fn node_positions<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (dof, d, nodes) = (self.dof, self.dims(), self.links + 1);
        let q = read(q, "q")?;
        let (k, batch) = states(&q, "q", dof)?;
        let qv = q.values();
        let mut out = vec![0.0; k * nodes * d];
        let work = |out: &mut [f64]| {
            guarded(|| {
                for (i, chunk) in out.chunks_exact_mut(nodes * d).enumerate() {
                    let q = &qv[i * dof..][..dof];
                    match &self.chain {
                        Chain::Planar(m) => {
                            let mut p = vec![[0.0; 2]; nodes];
                            m.node_positions(q, &mut p);
                            chunk.copy_from_slice(p.as_flattened());
                        }
                        Chain::Spatial(m) => {
                            let mut p = vec![[0.0; 3]; nodes];
                            m.node_positions(q, &mut p);
                            chunk.copy_from_slice(p.as_flattened());
                        }
                    }
                }
                Ok(())
            })
        };
        // A batch's loop with the GIL released, as in `accelerations`.
        if batch {
            py.detach(|| work(&mut out))?;
        } else {
            work(&mut out)?;
        }
        if batch {
            output(py, out, &[k, nodes, d])
        } else {
            output(py, out, &[nodes, d])
        }
    }

    /// `{"kinetic": ..., "potential": ...}`, J: numbers for one state,
    /// arrays of k for a batch.
    fn energy<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let dof = self.dof;
        let q = read(q, "q")?;
        let qd = read(qd, "qd")?;
        let (k, batch) = states(&q, "q", dof)?;
        if qd.shape != q.shape {
            return Err(PyValueError::new_err(format!(
                "qd has shape {}; expected q's shape {}",
                arrays::show(&qd.shape),
                arrays::show(&q.shape)
            )));
        }
        let (qv, qdv) = (q.values(), qd.values());
        let work = || {
            let (mut kinetic, mut potential) = (Vec::with_capacity(k), Vec::with_capacity(k));
            guarded(|| {
                for i in 0..k {
                    let (q, qd) = (&qv[i * dof..][..dof], &qdv[i * dof..][..dof]);
                    let e = match &self.chain {
                        Chain::Planar(m) => m.energy(q, qd),
                        Chain::Spatial(m) => m.energy(q, qd),
                    };
                    kinetic.push(e.kinetic);
                    potential.push(e.potential);
                }
                Ok(())
            })?;
            Ok::<_, PyErr>((kinetic, potential))
        };
        // A batch's loop with the GIL released, as in `accelerations`.
        let (kinetic, potential) = if batch { py.detach(work)? } else { work()? };
        let dict = PyDict::new(py);
        if batch {
            dict.set_item("kinetic", output(py, kinetic, &[k])?)?;
            dict.set_item("potential", output(py, potential, &[k])?)?;
        } else {
            dict.set_item("kinetic", kinetic[0])?;
            dict.set_item("potential", potential[0])?;
        }
        Ok(dict)
    }

    fn __repr__(&self) -> String {
        format!(
            "Model({}: {} links, {}D, dof = {})",
            self.name,
            self.links,
            self.dims(),
            self.dof
        )
    }
}
