//! The Rust half of `cable.sweep` (python/cable/_sweep.py): one case of a
//! sweep, run by `cable_cli::sweep::run_case` (the same row as `cable sweep`
//! writes), from plain strings, so that a task pickles to any executor.

use cable_cli::sweep::{Axis, Base, Shard, plan, run_case as cli_case};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::guard::guarded;
use crate::scenario::scenario_error;

/// One case: `base` (scenario TOML text, named `source` in errors, its
/// relative paths read from `source_dir`) with `settings` (key, TOML value
/// text) applied, simulated and summarised. Never raises for a bad case:
/// its row says `invalid` or `failed`.
#[pyfunction(name = "_run_case")]
#[pyo3(signature = (base, source, case, settings, source_dir = None))]
pub fn run_case<'py>(
    py: Python<'py>,
    base: &str,
    source: &str,
    case: usize,
    settings: Vec<(String, String)>,
    source_dir: Option<std::path::PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let base = load(py, base, source, source_dir)?;
    let row = py.detach(|| guarded(|| Ok(cli_case(&base, case, &settings, None))))?;
    let dict = PyDict::new(py);
    dict.set_item("case", row.case)?;
    dict.set_item("status", row.status.name())?;
    dict.set_item("max_top_tension", row.max_top_tension)?;
    dict.set_item("min_top_tension", row.min_top_tension)?;
    dict.set_item("max_anchor_tension", row.max_anchor_tension)?;
    dict.set_item("max_tip_excursion", row.max_tip_excursion)?;
    dict.set_item("frames", row.frames)?;
    dict.set_item("t_end", row.t_end)?;
    dict.set_item("wall_time_s", row.wall_time_s)?;
    dict.set_item("error", row.error)?;
    Ok(dict)
}

/// The base of a sweep from its TOML text.
fn load(
    py: Python<'_>,
    base: &str,
    source: &str,
    source_dir: Option<std::path::PathBuf>,
) -> PyResult<Base> {
    match source_dir {
        None => Base::from_toml(base, source).map_err(|e| error(py, e)),
        Some(dir) => {
            let mut scenario = cable_scenario::Scenario::parse(base, source)
                .map_err(|e| scenario_error(py, &e))?;
            scenario.source_dir = Some(dir);
            Base::from_scenario(&scenario).map_err(|e| error(py, e))
        }
    }
}

fn error(py: Python<'_>, e: cable_cli::simulation::Error) -> PyErr {
    match e {
        cable_cli::simulation::Error::Scenario(e) => scenario_error(py, &e),
        other => pyo3::exceptions::PyValueError::new_err(other.to_string()),
    }
}

/// Checks a sweep before any case runs, as `cable sweep` does: each key is
/// one of the base's, none is set twice or beside its own table, and the
/// base has no problem that every case keeps. `axes`: (key, TOML value texts).
#[pyfunction(name = "_check_sweep")]
#[pyo3(signature = (base, source, axes, source_dir = None))]
pub fn check_sweep(
    py: Python<'_>,
    base: &str,
    source: &str,
    axes: Vec<(String, Vec<String>)>,
    source_dir: Option<std::path::PathBuf>,
) -> PyResult<()> {
    let base = load(py, base, source, source_dir)?;
    let axes: Vec<Axis> = axes
        .into_iter()
        .map(|(key, values)| Axis { key, values })
        .collect();
    if axes.iter().any(|a| a.values.is_empty()) {
        return Ok(());
    }
    py.detach(|| guarded(|| Ok(plan(&base, &axes, Shard::ALL).map(|_| ()))))?
        .map_err(|e| error(py, e))
}

/// A Python value as the TOML text `cable sweep --set` takes for it.
#[pyfunction(name = "_toml_text")]
pub fn toml_text(value: &Bound<'_, PyAny>) -> PyResult<String> {
    crate::scenario::to_toml_value(value)
        .map(|v| v.to_string())
        .map_err(pyo3::exceptions::PyTypeError::new_err)
}
