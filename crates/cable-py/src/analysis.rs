//! `cable.static` and `cable.modes`: the data `cable static` and `cable modes`
//! write (crates/cable-cli/src/statics.rs, modes.rs), as NumPy arrays and a
//! dict for static.json, computed the same way.

use cable_cli::run;
use cable_cli::statics::{Error as StaticError, placed, plane_heading, tidy, turned};
use cable_runtime::CableParams;
use cable_runtime::analysis::modes::{self as modal, Mode};
use cable_runtime::analysis::statics::{Equilibrium, Options};
use cable_scenario::Scenario;
use cable_scenario::output as files;
use numpy::IntoPyArray;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::output;
use crate::guard::guarded;
use crate::scenario::{PyScenario, scenario_error, single_error};

/// The planar parameters and the heading (degrees) of the plane the
/// equilibrium lies in, as `cable static` finds them.
fn prepare(py: Python<'_>, sc: &PyScenario) -> PyResult<(CableParams, f64)> {
    let s = &sc.inner;
    let params = s
        .planar_params()
        .map_err(|e| single_error(py, &sc.origin, None, e.to_string()))?;
    let heading = plane_heading(s).map_err(|e| match e {
        StaticError::Input(run::Error::Scenario(e)) => scenario_error(py, &e),
        other => PyValueError::new_err(other.to_string()),
    })?;
    Ok((params, heading))
}

fn solve(
    py: Python<'_>,
    s: &Scenario,
    params: &CableParams,
    current: bool,
) -> PyResult<Equilibrium> {
    let options = Options {
        current,
        ..Default::default()
    };
    py.detach(|| {
        guarded(|| {
            cable_runtime::analysis::statics::solve_with(params, s.initial.y, s.anchor(), &options)
                .map_err(|cause| PyValueError::new_err(format!("{}: {cause}", s.name)))
        })
    })
}

fn json<'py>(py: Python<'py>, value: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?
        .call_method1("loads", (value.to_string(),))
}

/// Columns as a dict of arrays, in order.
fn columns<'py>(
    py: Python<'py>,
    names: &[&str],
    rows: &[Vec<f64>],
) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    for (j, name) in names.iter().enumerate() {
        let column: Vec<f64> = rows.iter().map(|r| r[j]).collect();
        dict.set_item(*name, output(py, column, &[rows.len()])?)?;
    }
    Ok(dict)
}

/// The static equilibrium, as `cable static` writes it: `nodes` (shape.csv's
/// positions, (n + 1, 2 or 3)), `tensions` (tensions.csv's columns as
/// arrays), `info` (static.json as a dict). Raises ValueError when there is
/// no equilibrium (the CLI's exit 2, bad input).
#[pyfunction(name = "static")]
pub fn statics<'py>(py: Python<'py>, scenario: &PyScenario) -> PyResult<Bound<'py, PyDict>> {
    let s = &scenario.inner;
    if s.static_leaves_plane() {
        return in_space(py, s);
    }
    let (params, heading) = prepare(py, scenario)?;
    let mut eq = solve(py, s, &params, true)?;
    s.check_out_of_plane(&params, &mut eq);
    let nodes = eq.nodes(&params);
    let three = s.dimensions() == 3;
    let (turn, place) = (turned(heading), placed(s, heading));
    let d = if three { 3 } else { 2 };
    let mut flat = Vec::with_capacity(nodes.len() * d);
    for &[x, z] in &nodes {
        if three {
            flat.extend(place([x, z]));
        } else {
            flat.extend([tidy(x), tidy(z)]);
        }
    }
    let t = &eq.tensions;
    let rows: Vec<Vec<f64>> = (1..=params.n())
        .map(|k| {
            let [x, z] = nodes[k - 1];
            let [fx, fz] = t.joints[k - 1];
            let mut row = vec![k as f64];
            if three {
                row.extend(place([x, z]));
                row.extend(turn([fx, fz]));
            } else {
                row.extend([tidy(x), tidy(z), tidy(fx), tidy(fz)]);
            }
            row.extend([t.tension(k), tidy(t.axial(&eq.q, k)), tidy(t.direction(k))]);
            row
        })
        .collect();
    let names: &[&str] = if three {
        &files::STATIC_TENSIONS_COLUMNS_3D
    } else {
        &files::STATIC_TENSIONS_COLUMNS
    };
    let info = cable_cli::statics::static_json(s, &params, &eq, &nodes, heading);
    let out = PyDict::new(py);
    out.set_item("nodes", output(py, flat, &[nodes.len(), d])?)?;
    out.set_item("tensions", columns(py, names, &rows)?)?;
    out.set_item("q", output(py, eq.q.clone(), &[eq.q.len()])?)?;
    out.set_item("info", json(py, &info)?)?;
    Ok(out)
}

/// [`statics`] of an anchored 3D line whose equilibrium leaves its plane,
/// solved in space as `cable static` does (`info["solved_in_space"]`).
fn in_space<'py>(py: Python<'py>, s: &Scenario) -> PyResult<Bound<'py, PyDict>> {
    let solved = py.detach(|| {
        guarded(|| {
            cable_cli::statics3::solve(s).map_err(|e| match e {
                StaticError::Statics { scenario, cause } => {
                    PyValueError::new_err(format!("{scenario}: {cause}"))
                }
                other => PyValueError::new_err(other.to_string()),
            })
        })
    })?;
    let flat: Vec<f64> = solved.nodes.iter().flatten().copied().collect();
    let out = PyDict::new(py);
    out.set_item("nodes", output(py, flat, &[solved.nodes.len(), 3])?)?;
    out.set_item(
        "tensions",
        columns(py, &files::STATIC_TENSIONS_COLUMNS_3D, &solved.tensions)?,
    )?;
    out.set_item("q", output(py, solved.eq.q.clone(), &[solved.eq.q.len()])?)?;
    out.set_item("info", json(py, &solved.json)?)?;
    Ok(out)
}

/// The lowest `count` natural modes about the still-water equilibrium, as
/// `cable modes` writes them: `modes` (modes.csv's columns; `main_dof` a
/// list of names), `dofs` (mode_shapes.csv's row names), `q` (the static
/// q), `shapes` ((rows, count): mode_shapes.csv's mode columns), `nodes`
/// (the static nodes) and `node_shapes` ((count, n + 1, 2 or 3): each
/// mode's node displacements, mode_nodes.csv's dx, (dy,) dz).
#[pyfunction]
#[pyo3(signature = (scenario, count = 10))]
pub fn modes<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    count: i64,
) -> PyResult<Bound<'py, PyDict>> {
    let s = &scenario.inner;
    // Taken signed, so that −1 is this message, not an OverflowError that
    // names no argument.
    let count = match usize::try_from(count) {
        Ok(c) if c >= 1 => c,
        _ => {
            return Err(PyValueError::new_err(format!(
                "count must be at least 1, not {count}"
            )));
        }
    };
    let (params, heading) = prepare(py, scenario)?;
    let eq = solve(py, s, &params, false)?;
    let three = s.dimensions() == 3;
    let failed = |cause: modal::ModesError| PyValueError::new_err(format!("{}: {cause}", s.name));
    let all: Vec<(Mode, bool)> = py.detach(|| {
        guarded(|| {
            let mut all: Vec<(Mode, bool)> = modal::natural_modes(&params, &eq)
                .map_err(failed)?
                .into_iter()
                .map(|m| (m, false))
                .collect();
            if three {
                let outside = cable_runtime::analysis::modes3::out_of_plane_modes(&params, &eq)
                    .map_err(failed)?;
                all.extend(outside.into_iter().map(|m| (m, true)));
                all.sort_by(|a, b| a.0.omega2.total_cmp(&b.0.omega2));
            }
            Ok(all)
        })
    })?;
    let count = count.min(all.len());
    let shown = &all[..count];
    let name = |m: &Mode, out: bool| {
        if out {
            format!("psi{}", m.main_dof)
        } else {
            files::dof_name(m.main_dof)
        }
    };
    let table = PyDict::new(py);
    let col = |f: &dyn Fn(&Mode) -> f64| -> PyResult<Bound<'py, PyAny>> {
        output(py, shown.iter().map(|(m, _)| f(m)).collect(), &[count])
    };
    let numbers: Vec<i64> = (1..=count as i64).collect();
    table.set_item("mode", numbers.into_pyarray(py))?;
    table.set_item("omega", col(&Mode::omega)?)?;
    table.set_item("period", col(&Mode::period)?)?;
    table.set_item("frequency", col(&Mode::frequency)?)?;
    table.set_item(
        "main_dof",
        shown.iter().map(|(m, o)| name(m, *o)).collect::<Vec<_>>(),
    )?;
    table.set_item("share", col(&|m| m.share)?)?;

    // mode_shapes.csv: in-plane rows, then (3D) psi_i out of the plane.
    let mut dofs: Vec<String> = (0..eq.q.len()).map(files::dof_name).collect();
    let mut q: Vec<f64> = eq.q.iter().map(|v| tidy(*v)).collect();
    let mut shapes: Vec<Vec<f64>> = (0..eq.q.len())
        .map(|j| {
            shown
                .iter()
                .map(|(m, out)| if *out { 0.0 } else { tidy(m.shape[j]) })
                .collect()
        })
        .collect();
    for j in (1..eq.q.len()).filter(|_| three) {
        dofs.push(format!("psi{j}"));
        q.push(0.0);
        shapes.push(
            shown
                .iter()
                .map(|(m, out)| if *out { tidy(m.shape[j]) } else { 0.0 })
                .collect(),
        );
    }
    let rows = shapes.len();
    let d = if three { 3 } else { 2 };
    let nodes = eq.nodes(&params);
    let (sn, cs) = heading.to_radians().sin_cos();
    let world = |[a, b, c]: [f64; 3]| [tidy(cs * a - sn * b), tidy(sn * a + cs * b), tidy(c)];
    let pick = |v: [f64; 3]| -> Vec<f64> {
        if three {
            world(v).to_vec()
        } else {
            vec![tidy(v[0]), tidy(v[2])]
        }
    };
    let place = placed(s, heading);
    let static_nodes: Vec<f64> = nodes
        .iter()
        .flat_map(|&[x, z]| {
            if three {
                place([x, z]).to_vec()
            } else {
                vec![tidy(x), tidy(z)]
            }
        })
        .collect();
    let mut moved = Vec::with_capacity(count * nodes.len() * d);
    for (md, out) in shown {
        let shape: Vec<[f64; 3]> = if *out {
            let mut y = 0.0;
            std::iter::once([0.0; 3])
                .chain(params.links.iter().enumerate().map(|(i, l)| {
                    y += l.length * md.shape[i + 1];
                    [0.0, y, 0.0]
                }))
                .collect()
        } else {
            md.node_shape(&params, &eq.q)
                .into_iter()
                .map(|[dx, dz]| [dx, 0.0, dz])
                .collect()
        };
        moved.extend(shape.into_iter().flat_map(pick));
    }
    let out = PyDict::new(py);
    out.set_item("modes", table)?;
    out.set_item("dofs", dofs)?;
    out.set_item("q", output(py, q, &[rows])?)?;
    out.set_item("shapes", output(py, shapes.concat(), &[rows, count])?)?;
    out.set_item("nodes", output(py, static_nodes, &[nodes.len(), d])?)?;
    out.set_item("node_shapes", output(py, moved, &[count, nodes.len(), d])?)?;
    out.set_item("stable", eq.stable)?;
    Ok(out)
}
