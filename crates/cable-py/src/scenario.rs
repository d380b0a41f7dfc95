//! `cable.Scenario`: a validated scenario, read from a preset, a file or TOML
//! text, changed one dotted field at a time into a new scenario; and
//! `cable.ScenarioError`, which carries the CLI's message and the first
//! problem's `file`, `line` and `field`.

use std::path::PathBuf;

use cable_scenario::{PRESETS, RunFlags, Scenario, preset_toml};
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyList, PyTuple};

create_exception!(
    cable,
    ScenarioError,
    PyValueError,
    "A scenario that cannot be read or run. `file`, `line` (1-based or None) and `field` \
     (dotted, or None) locate the first problem; `diagnostics` lists every problem as \
     (line, field, message); str() is the CLI's message."
);

/// The Python exception for `e`, with its attributes set.
pub fn scenario_error(py: Python<'_>, e: &cable_scenario::ScenarioError) -> PyErr {
    let err = ScenarioError::new_err(e.to_string());
    let (file, diagnostics) = match e {
        cable_scenario::ScenarioError::Unreadable { file, .. } => (file.clone(), &[][..]),
        cable_scenario::ScenarioError::Invalid { file, diagnostics } => {
            (file.clone(), diagnostics.as_slice())
        }
    };
    let first = diagnostics.first();
    let set = || -> PyResult<()> {
        let value = err.value(py);
        value.setattr("file", file)?;
        value.setattr("line", first.and_then(|d| d.line))?;
        value.setattr("field", first.and_then(|d| d.field.clone()))?;
        let list: Vec<(Option<usize>, Option<String>, String)> = diagnostics
            .iter()
            .map(|d| (d.line, d.field.clone(), d.message.clone()))
            .collect();
        value.setattr("diagnostics", list)?;
        Ok(())
    };
    match set() {
        Ok(()) => err,
        Err(other) => other,
    }
}

/// One problem, with no line.
pub fn single_error(py: Python<'_>, file: &str, field: Option<&str>, message: String) -> PyErr {
    scenario_error(
        py,
        &cable_scenario::ScenarioError::single(file, field, message),
    )
}

/// A scenario, validated; immutable (`set` returns a new one).
#[pyclass(name = "Scenario", module = "cable", frozen, eq)]
#[derive(Debug, Clone)]
pub struct PyScenario {
    pub inner: Scenario,
    /// Where it came from (a preset's name, a file, `<string>`), for errors.
    pub origin: String,
}

/// Equal when they run the same, wherever they came from.
impl PartialEq for PyScenario {
    fn eq(&self, other: &Self) -> bool {
        self.inner == other.inner
    }
}

impl PyScenario {
    /// Validates again for a run with `flags` (tensions, large output).
    pub fn validated(&self, py: Python<'_>, flags: &RunFlags) -> PyResult<()> {
        self.inner.validate_with(flags).map_err(|problems| {
            scenario_error(
                py,
                &cable_scenario::ScenarioError::from_problems(&self.origin, None, problems),
            )
        })
    }
}

/// Names and one-line descriptions of the built-in scenarios, as `cable presets`.
#[pyfunction]
pub fn presets() -> Vec<(&'static str, &'static str)> {
    PRESETS.to_vec()
}

#[pymethods]
impl PyScenario {
    /// A built-in scenario by name (see `cable.presets()`).
    #[staticmethod]
    fn preset(py: Python<'_>, name: &str) -> PyResult<Self> {
        let text = preset_toml(name).ok_or_else(|| {
            let names: Vec<&str> = PRESETS.iter().map(|(n, _)| *n).collect();
            single_error(
                py,
                name,
                None,
                format!("no preset named `{name}`; presets: {}", names.join(", ")),
            )
        })?;
        Self::from_toml(py, text, Some(name))
    }

    /// Reads and validates a scenario file; relative paths in it are read
    /// from its directory.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let inner = Scenario::from_file(&path).map_err(|e| scenario_error(py, &e))?;
        Ok(PyScenario {
            inner,
            origin: path.display().to_string(),
        })
    }

    /// Parses and validates TOML text; `file` names it in errors.
    #[staticmethod]
    #[pyo3(signature = (text, file = None))]
    fn from_toml(py: Python<'_>, text: &str, file: Option<&str>) -> PyResult<Self> {
        let origin = file.unwrap_or("<string>").to_string();
        let inner = Scenario::from_toml(text, &origin).map_err(|e| scenario_error(py, &e))?;
        Ok(PyScenario { inner, origin })
    }

    /// The scenario as TOML, as it will run.
    fn to_toml(&self) -> String {
        self.inner.to_toml()
    }

    /// A new scenario with the dotted `field` set to `value` (bool, int,
    /// float, str, a list of them, or a NumPy array, taken as a list),
    /// validated again; `None` removes the field (an optional one then takes
    /// its default or is absent). Or with every `{field: value}` of a dict
    /// set, then validated once (for fields that must change together).
    #[pyo3(signature = (field, *value))]
    fn set(
        &self,
        py: Python<'_>,
        field: &Bound<'_, PyAny>,
        value: &Bound<'_, PyTuple>,
    ) -> PyResult<Self> {
        let changes: Vec<(String, Bound<'_, PyAny>)> = match (field.cast::<PyDict>(), value.len()) {
            (Ok(dict), 0) => dict
                .iter()
                .map(|(k, v)| Ok((k.extract::<String>()?, v)))
                .collect::<PyResult<_>>()?,
            (Err(_), 1) => vec![(field.extract::<String>()?, value.get_item(0)?)],
            _ => {
                return Err(pyo3::exceptions::PyTypeError::new_err(
                    "set(field, value) or set({field: value, ...})",
                ));
            }
        };
        let mut text = self.inner.to_toml();
        let mut shown = Vec::new();
        for (field, value) in &changes {
            if value.is_none() {
                shown.push(format!("{field} removed"));
                let file = format!("{} with {}", self.origin, shown.join(", "));
                text = with_field(&text, field, None)
                    .map_err(|why| single_error(py, &file, Some(field), why))?;
                continue;
            }
            let value = to_toml_value(value).map_err(|why| {
                single_error(
                    py,
                    &self.origin,
                    Some(field),
                    format!("cannot set it: {why}"),
                )
            })?;
            shown.push(format!("{field} = {value}"));
            let file = format!("{} with {}", self.origin, shown.join(", "));
            text = with_field(&text, field, Some(value))
                .map_err(|why| single_error(py, &file, Some(field), why))?;
        }
        let file = format!("{} with {}", self.origin, shown.join(", "));
        let mut inner = Scenario::parse(&text, &file).map_err(|e| {
            // The line would be of the regenerated text: leave it out.
            let e = match e {
                cable_scenario::ScenarioError::Invalid {
                    file,
                    mut diagnostics,
                } => {
                    diagnostics.iter_mut().for_each(|d| d.line = None);
                    cable_scenario::ScenarioError::Invalid { file, diagnostics }
                }
                other => other,
            };
            scenario_error(py, &e)
        })?;
        inner.source_dir = self.inner.source_dir.clone();
        let out = PyScenario {
            inner,
            origin: file,
        };
        out.validated(py, &RunFlags::default())?;
        Ok(out)
    }

    /// `(q(0), q̇(0))` as `cable run` starts them (a static initial shape is
    /// solved for): arrays of the model's dof.
    fn initial_state<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let (q, qd) = initial(py, self)?;
        let n = q.len();
        Ok((
            crate::arrays::output(py, q, &[n])?,
            crate::arrays::output(py, qd, &[n])?,
        ))
    }

    /// The directory its relative paths (`platform.track`) are read from:
    /// the file's for `load`, else None (the current directory).
    #[getter]
    fn source_dir(&self) -> Option<String> {
        self.inner
            .source_dir
            .as_ref()
            .map(|d| d.display().to_string())
    }

    /// The scenario's name.
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// The number of links n.
    #[getter]
    fn links(&self) -> usize {
        self.inner.cable.links
    }

    /// 2 for a planar model, 3 for the cable in space.
    #[getter]
    fn dimensions(&self) -> u8 {
        self.inner.dimensions()
    }

    /// `free` or `fixed`.
    #[getter]
    fn end(&self) -> &'static str {
        self.inner.end_kind().name()
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario({:?}: {} links, {} end, {}D, {} s)",
            self.inner.name,
            self.inner.cable.links,
            self.inner.end_kind().name(),
            self.inner.dimensions(),
            self.inner.simulation.duration
        )
    }

    /// Pickled as its TOML text, origin and source directory (for executors
    /// in other processes).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let me = slf.get();
        let restore = py.get_type::<PyScenario>().getattr("_restore")?;
        let dir = me
            .inner
            .source_dir
            .as_ref()
            .map(|d| d.display().to_string());
        let args = (me.inner.to_toml(), me.origin.clone(), dir).into_pyobject(py)?;
        PyTuple::new(py, [restore, args.into_any()])
    }

    /// The inverse of `__reduce__`.
    #[staticmethod]
    fn _restore(
        py: Python<'_>,
        text: &str,
        origin: &str,
        source_dir: Option<PathBuf>,
    ) -> PyResult<Self> {
        let mut inner = Scenario::parse(text, origin).map_err(|e| scenario_error(py, &e))?;
        inner.source_dir = source_dir;
        let out = PyScenario {
            inner,
            origin: origin.to_string(),
        };
        out.validated(py, &RunFlags::default())?;
        Ok(out)
    }
}

/// `(q(0), q̇(0))`, or the CLI's error for a static shape with no equilibrium.
pub fn initial(py: Python<'_>, s: &PyScenario) -> PyResult<(Vec<f64>, Vec<f64>)> {
    let inner = &s.inner;
    py.detach(|| {
        crate::guard::guarded(|| {
            Ok(if inner.dimensions() == 3 {
                inner.initial_state_3d()
            } else {
                inner.initial_state()
            })
        })
    })?
    .map_err(|e| {
        single_error(
            py,
            &s.origin,
            Some(cable_scenario::build::static_start_field(&e)),
            format!("no static initial shape: {e}"),
        )
    })
}

/// A Python value as a TOML value.
pub fn to_toml_value(v: &Bound<'_, PyAny>) -> Result<toml::Value, String> {
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(
            v.extract::<bool>().map_err(|e| e.to_string())?,
        ));
    }
    // A NumPy bool (`np.True_`) is not a Python `bool`, and would read as 1.0.
    let numpy_bool = v.cast::<numpy::PyUntypedArray>().is_err()
        && v.getattr("dtype")
            .and_then(|d| d.getattr("kind"))
            .and_then(|k| k.extract::<String>())
            .is_ok_and(|k| k == "b");
    if numpy_bool {
        return Ok(toml::Value::Boolean(
            v.is_truthy().map_err(|e| e.to_string())?,
        ));
    }
    if let Ok(i) = v.extract::<i64>() {
        return Ok(toml::Value::Integer(i));
    }
    if let Ok(f) = v.extract::<f64>() {
        return Ok(toml::Value::Float(f));
    }
    if let Ok(s) = v.extract::<String>() {
        return Ok(toml::Value::String(s));
    }
    // A NumPy array as its list (of lists), its scalars as Python's.
    if v.cast::<numpy::PyUntypedArray>().is_ok() {
        let list = v.call_method0("tolist").map_err(|e| e.to_string())?;
        return to_toml_value(&list);
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (k, x) in d.iter() {
            let k: String = k.extract().map_err(|_| "a table's keys must be str")?;
            table.insert(k, to_toml_value(&x)?);
        }
        return Ok(toml::Value::Table(table));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let items: Vec<Bound<'_, PyAny>> = v.extract().map_err(|e: PyErr| e.to_string())?;
        return items
            .iter()
            .map(to_toml_value)
            .collect::<Result<Vec<_>, _>>()
            .map(toml::Value::Array);
    }
    Err(format!(
        "a {} is not a TOML value (bool, int, float, str, list or dict)",
        crate::arrays::type_name(v)
    ))
}

/// `text` with the dotted `field` set to `value`: missing tables are made,
/// and an int given for a float field is taken as a float. `None` removes
/// the field (nothing to do if it is absent).
pub fn with_field(text: &str, field: &str, value: Option<toml::Value>) -> Result<String, String> {
    let mut root: toml::Table = toml::from_str(text).map_err(|e| e.to_string())?;
    let parts: Vec<&str> = field.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err("a field is a dotted name like `cable.links`".into());
    }
    let (last, tables) = parts.split_last().expect("split gives one part at least");
    let mut table = &mut root;
    for (i, part) in tables.iter().enumerate() {
        if value.is_none() && !table.contains_key(*part) {
            // Nothing to remove.
            return toml::to_string(&root).map_err(|e| e.to_string());
        }
        let entry = table
            .entry(part.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        table = entry
            .as_table_mut()
            .ok_or_else(|| format!("`{}` is a value, not a table", parts[..=i].join(".")))?;
    }
    let Some(value) = value else {
        table.remove(*last);
        return toml::to_string(&root).map_err(|e| e.to_string());
    };
    let value = match (table.get(*last), value) {
        (Some(toml::Value::Float(_)), toml::Value::Integer(i)) => toml::Value::Float(i as f64),
        (_, v) => v,
    };
    table.insert(last.to_string(), value);
    toml::to_string(&root).map_err(|e| e.to_string())
}
