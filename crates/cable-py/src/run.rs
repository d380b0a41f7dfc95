//! `cable.run` and `cable.Run`: a scenario simulated in memory by the CLI's
//! run core (`cable_cli::simulation::simulate`), with the GIL released; its
//! frames handed to NumPy without a copy (read-only, so that `save` writes
//! the run as it was; the series, small, are also kept on the Rust side and
//! shown through a read-only mapping, so that neither replacing an entry
//! nor editing an array changes what `save` writes). Ctrl-C stops it with `KeyboardInterrupt`: the
//! cancellation hook takes the GIL every [`SIGNAL_POLL`] to ask Python
//! whether a signal came.

use std::sync::Mutex;
use std::time::{Duration, Instant};

use cable_cli::simulation::{self, Columns, Error, Hooks, Options, Recorded, Status};
use cable_scenario::RunFlags;
use pyo3::exceptions::{PyRuntimeError, PyRuntimeWarning, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::output;
use crate::guard::guarded;
use crate::scenario::{PyScenario, scenario_error};

/// How often a run asks Python whether Ctrl-C was pressed.
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// A finished (or blown-up) run: its frames as NumPy arrays, run.json as a dict.
#[pyclass(name = "Run", module = "cable", frozen)]
#[derive(Debug)]
pub struct PyRun {
    columns: Columns,
    stats: cable_runtime::integrate::Stats,
    status: Status,
    info_json: serde_json::Value,
    /// series.csv's columns as recorded: what `save` writes, whatever
    /// becomes of the arrays handed to Python.
    recorded_series: Vec<(&'static str, Vec<f64>)>,
    /// Frame times, (frames,), s.
    #[pyo3(get)]
    t: Py<PyAny>,
    /// Node coordinates, (frames, n + 1, 2 or 3), m.
    #[pyo3(get)]
    nodes: Py<PyAny>,
    /// series.csv's columns by name, each (frames,): a read-only mapping
    /// (`types.MappingProxyType`) of read-only arrays.
    #[pyo3(get)]
    series: Py<PyAny>,
    /// `T1..Tn, T_end`, (frames, n + 1), N, when asked for; else None.
    #[pyo3(get)]
    tensions: Option<Py<PyAny>>,
    /// run.json as a dict.
    #[pyo3(get)]
    info: Py<PyAny>,
}

/// `values` read-only in NumPy, of `shape`.
fn frozen<'py>(py: Python<'py>, values: Vec<f64>, shape: &[usize]) -> PyResult<Bound<'py, PyAny>> {
    let array = output(py, values, shape)?;
    array.getattr("flags")?.setattr("writeable", false)?;
    Ok(array)
}

fn run_error(py: Python<'_>, e: Error, interrupted: Option<PyErr>) -> PyErr {
    match e {
        Error::Scenario(e) => scenario_error(py, &e),
        Error::Cancelled { t } => interrupted.unwrap_or_else(|| {
            pyo3::exceptions::PyKeyboardInterrupt::new_err(format!("interrupted at t = {t} s"))
        }),
        Error::Usage(message) => PyValueError::new_err(message),
        other => PyRuntimeError::new_err(other.to_string()),
    }
}

/// Simulates `scenario` as `cable run` does; `progress` prints the
/// simulated time on stderr in tenths, `tensions` records every joint's
/// tension. A blow-up returns the frames up to it with `status == "failed"`
/// and a RuntimeWarning.
#[pyfunction]
#[pyo3(signature = (scenario, progress = true, tensions = false))]
pub fn run(
    py: Python<'_>,
    scenario: &PyScenario,
    progress: bool,
    tensions: bool,
) -> PyResult<PyRun> {
    let flags = RunFlags {
        tensions,
        allow_large_output: false,
    };
    scenario.validated(py, &flags)?;
    let s = &scenario.inner;
    let source = scenario.origin.as_str();
    let interrupted: Mutex<Option<PyErr>> = Mutex::new(None);
    let duration = s.simulation.duration;
    let name = s.name.clone();
    let recorded = py.detach(|| {
        guarded(|| {
            let last = Mutex::new(Instant::now());
            let cancel = || {
                let mut last = last.lock().unwrap_or_else(|e| e.into_inner());
                if last.elapsed() < SIGNAL_POLL {
                    return false;
                }
                *last = Instant::now();
                Python::attach(|py| match py.check_signals() {
                    Ok(()) => false,
                    Err(e) => {
                        *interrupted.lock().unwrap_or_else(|e| e.into_inner()) = Some(e);
                        true
                    }
                })
            };
            let mut shown = -1i64;
            let mut show = |t: f64| {
                let tenth = ((t / duration).clamp(0.0, 1.0) * 10.0).floor() as i64;
                if tenth > shown {
                    shown = tenth;
                    Python::attach(|py| {
                        let line =
                            format!("{name}: t = {t:.2} s of {duration} s ({}%)\n", tenth * 10);
                        let _ = py
                            .import("sys")
                            .and_then(|sys| sys.getattr("stderr"))
                            .and_then(|err| err.call_method1("write", (line,)));
                    });
                }
            };
            let hooks = Hooks {
                cancel: Some(&cancel),
                progress: if progress { Some(&mut show) } else { None },
            };
            Ok(simulation::simulate(
                s,
                Options {
                    source: Some(source),
                    tensions,
                    hooks,
                },
            ))
        })
    })?;
    let interrupted = interrupted.into_inner().unwrap_or_else(|e| e.into_inner());
    let recorded = recorded.map_err(|e| run_error(py, e, interrupted))?;
    PyRun::new(py, recorded)
}

impl PyRun {
    fn new(py: Python<'_>, r: Recorded) -> PyResult<Self> {
        let frames = r.frames();
        let c = &r.columns;
        let series = PyDict::new(py);
        for (name, values) in &r.series {
            series.set_item(*name, frozen(py, values.clone(), &[frames])?)?;
        }
        let series = py
            .import("types")?
            .getattr("MappingProxyType")?
            .call1((series,))?;
        let tensions = match r.tensions {
            Some(t) => Some(frozen(py, t, &[frames, c.tension_values()])?.unbind()),
            None => None,
        };
        if let Status::Failed { cause, t } = &r.status {
            let when = t.map(|t| format!(" at t = {t} s")).unwrap_or_default();
            PyErr::warn(
                py,
                &py.get_type::<PyRuntimeWarning>(),
                &std::ffi::CString::new(format!(
                    "the simulation blew up{when}: {cause}; the frames up to then are kept"
                ))
                .unwrap_or_default(),
                1,
            )?;
        }
        let info = py
            .import("json")?
            .call_method1("loads", (r.info.to_string(),))?
            .unbind();
        Ok(PyRun {
            t: frozen(py, r.t, &[frames])?.unbind(),
            nodes: frozen(py, r.nodes, &[frames, c.links + 1, c.dims])?.unbind(),
            series: series.unbind(),
            recorded_series: r.series,
            tensions,
            info,
            info_json: r.info,
            columns: r.columns,
            stats: r.stats,
            status: r.status,
        })
    }

    /// The run back as the CLI's [`Recorded`] (the arrays copied once).
    fn recorded(&self, py: Python<'_>) -> PyResult<Recorded> {
        let values = |a: &Py<PyAny>| -> PyResult<Vec<f64>> {
            let input = crate::arrays::read(a.bind(py), "run")?;
            Ok(input.values().to_vec())
        };
        Ok(Recorded {
            columns: self.columns.clone(),
            t: values(&self.t)?,
            nodes: values(&self.nodes)?,
            series: self.recorded_series.clone(),
            tensions: self.tensions.as_ref().map(values).transpose()?,
            info: self.info_json.clone(),
            stats: self.stats,
            status: self.status.clone(),
        })
    }
}

#[pymethods]
impl PyRun {
    /// `completed` or `failed`.
    #[getter]
    fn status(&self) -> &'static str {
        self.status.name()
    }

    /// The number of frames.
    #[getter]
    fn frames(&self, py: Python<'_>) -> PyResult<usize> {
        self.t.bind(py).len()
    }

    /// Writes `cable run --no-pictures`'s files into `out` (frames.csv,
    /// series.csv, tensions.csv when recorded, run.json, the manifest),
    /// under the CLI's rules: written aside and renamed into place, and an
    /// existing `out` replaced only if it is an earlier output of cable.
    /// `pictures=True` also draws the CLI's pictures.
    #[pyo3(signature = (out, pictures = false))]
    fn save(&self, py: Python<'_>, out: std::path::PathBuf, pictures: bool) -> PyResult<()> {
        let recorded = self.recorded(py)?;
        let options = pictures.then(cable_plot::PlotOptions::default);
        // A failure to write is an OSError; a panic stays `InternalError`.
        py.detach(|| {
            guarded(|| {
                recorded
                    .save(&out, options.as_ref())
                    .map_err(|e| pyo3::exceptions::PyOSError::new_err(e.to_string()))
            })
        })
    }

    /// Draws the nodes and the series with matplotlib (see `cable._plot`).
    #[pyo3(signature = (**kwargs))]
    fn plot<'py>(
        slf: &Bound<'py, Self>,
        kwargs: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        py.import("cable._plot")?
            .getattr("plot")?
            .call((slf,), kwargs)
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "Run({}: {} frames, {}, {} steps)",
            self.info_json["name"].as_str().unwrap_or_default(),
            self.frames(py)?,
            self.status.name(),
            self.stats.accepted
        ))
    }
}
