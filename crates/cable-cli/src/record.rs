//! A run kept in memory ([`simulate`]), with the numbers `cable run` writes,
//! and its `run.json` record; [`Recorded::save`] writes `cable run`'s files.

use std::fs;
use std::io;
use std::path::Path;
use std::time::Instant;

use cable_runtime::integrate::Stats;
use cable_scenario::Scenario;
use cable_scenario::output::{self as files, Csv};

use crate::models::ModelInfo;
use crate::simulation::{Columns, Error, Halt, Hooks, Outcome, Prepared, Sink, output_error};

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Status {
    /// It reached the end time.
    Completed,
    /// The integration blew up (a value went non-finite, the step size
    /// collapsed): the integrator's message and, where it says, the time.
    Failed {
        /// The integrator's error.
        cause: String,
        /// When, s.
        t: Option<f64>,
    },
}

impl Status {
    /// `completed` or `failed`, as run.json says.
    pub fn name(&self) -> &'static str {
        match self {
            Status::Completed => "completed",
            Status::Failed { .. } => "failed",
        }
    }
}

/// A whole run in memory: the numbers of frames.csv, series.csv and
/// tensions.csv, bit for bit as they read back from the files, and run.json.
#[derive(Debug, Clone)]
pub struct Recorded {
    /// What the frames hold.
    pub columns: Columns,
    /// Frame times as frames.csv writes them (rounded to
    /// [`Columns::decimals`]), s.
    pub t: Vec<f64>,
    /// frames × (n + 1) × dims node coordinates, row-major, m.
    pub nodes: Vec<f64>,
    /// series.csv's columns, by name and in its order (`t` first).
    pub series: Vec<(&'static str, Vec<f64>)>,
    /// frames × (n + 1): `T1, …, Tn, T_end`, N, when recorded.
    pub tensions: Option<Vec<f64>>,
    /// run.json.
    pub info: serde_json::Value,
    /// Steps and evaluations.
    pub stats: Stats,
    /// Completed, or failed (the frames up to the failure are kept).
    pub status: Status,
}

impl Recorded {
    /// The number of frames.
    pub fn frames(&self) -> usize {
        self.t.len()
    }

    /// series.csv's column `name`.
    pub fn series(&self, name: &str) -> Option<&[f64]> {
        self.series
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| v.as_slice())
    }

    /// Frame `k`'s row, as [`Columns`] lays it out.
    fn row(&self, k: usize, row: &mut Vec<f64>) {
        let c = &self.columns;
        row.clear();
        row.push(self.t[k]);
        let nodes = c.node_values();
        row.extend_from_slice(&self.nodes[k * nodes..(k + 1) * nodes]);
        row.extend(self.series.iter().skip(1).map(|(_, v)| v[k]));
        if let Some(t) = &self.tensions {
            let w = c.tension_values();
            row.extend_from_slice(&t[k * w..(k + 1) * w]);
        }
    }

    /// Writes `cable run --no-pictures`'s files (frames.csv, series.csv,
    /// tensions.csv when recorded, run.json and the manifest) into `out`,
    /// aside and renamed into place, under the same rules as `cable run`
    /// (`out` replaces only an earlier output of `cable`); with `pictures`,
    /// also its pictures. A failed run's manifest says it is not complete.
    pub fn save(
        &self,
        out: &Path,
        pictures: Option<&cable_plot::PlotOptions>,
    ) -> Result<(), Error> {
        let aside = crate::output::begin(out, "run")?;
        let mut writers = crate::writers::Writers::create(aside.path(), &self.columns)?;
        let mut row = Vec::with_capacity(self.columns.width());
        for k in 0..self.frames() {
            self.row(k, &mut row);
            writers.frame(&row).map_err(output_error(aside.path()))?;
        }
        writers.finish().map_err(output_error(aside.path()))?;
        let path = aside.path().join(files::RUN_JSON);
        fs::write(&path, json_text(&self.info)).map_err(output_error(&path))?;
        let drawn = pictures.map(|o| crate::plot::render_pictures(aside.path(), out, o, true));
        aside.publish(self.status == Status::Completed)?;
        match drawn {
            Some(Err(e)) => Err(Error::Pictures(e.to_string())),
            _ => Ok(()),
        }
    }
}

/// The frames in memory, split into the files' columns as they arrive.
struct Recorder {
    columns: Columns,
    t: Vec<f64>,
    nodes: Vec<f64>,
    series: Vec<Vec<f64>>,
    tensions: Vec<f64>,
    time: Csv,
}

impl Sink for Recorder {
    fn frame(&mut self, row: &[f64]) -> io::Result<()> {
        let (t, nodes, series, tensions) = self.columns.split(row);
        // The time as frames.csv writes it, read back.
        self.time.clear();
        self.time.time(t, self.columns.decimals);
        let t =
            self.time.as_str().parse::<f64>().map_err(|e| {
                io::Error::other(format!("frame time `{}`: {e}", self.time.as_str()))
            })?;
        self.t.push(t);
        self.series[0].push(t);
        self.nodes.extend_from_slice(nodes);
        for (column, &v) in self.series[1..].iter_mut().zip(series) {
            column.push(v);
        }
        self.tensions.extend_from_slice(tensions);
        Ok(())
    }
}

/// How [`simulate`] runs.
#[derive(Debug, Default)]
pub struct Options<'a> {
    /// Names the scenario in errors (a file, a preset); its name if `None`.
    pub source: Option<&'a str>,
    /// Record the tensions at every joint (as `--tensions`; the scenario's
    /// `output.tensions` asks too).
    pub tensions: bool,
    /// Cancellation and progress.
    pub hooks: Hooks<'a>,
}

/// Simulates `scenario` in memory: the run core that `cable run` streams to
/// its files, so the numbers are the files' own. A blow-up is `Ok` with
/// [`Status::Failed`] and the frames up to it; `Err` is bad input or
/// [`Error::Cancelled`].
pub fn simulate(scenario: &Scenario, options: Options<'_>) -> Result<Recorded, Error> {
    let started = Instant::now();
    let Options {
        source,
        tensions,
        hooks,
    } = options;
    let source = source.unwrap_or(&scenario.name);
    let p = crate::simulation::prepare(scenario, source, tensions)?;
    let c = p.columns.clone();
    let mut recorder = Recorder {
        series: vec![Vec::new(); c.series.len()],
        columns: c,
        t: Vec::new(),
        nodes: Vec::new(),
        tensions: Vec::new(),
        time: Csv::new(),
    };
    let outcome = match crate::simulation::stream(&p, &mut recorder, hooks) {
        Ok(outcome) => outcome,
        Err(Halt::Cancelled { t }) => return Err(Error::Cancelled { t }),
        Err(Halt::Sink(cause)) => {
            return Err(Error::Output {
                path: "memory".into(),
                cause,
            });
        }
    };
    let info = run_json(&p, &outcome, started.elapsed().as_secs_f64());
    let Recorder {
        columns,
        t,
        nodes,
        series,
        tensions,
        ..
    } = recorder;
    Ok(Recorded {
        series: columns.series.iter().copied().zip(series).collect(),
        tensions: columns.tensions.then_some(tensions),
        columns,
        t,
        nodes,
        info,
        stats: outcome.stats,
        status: outcome.status,
    })
}

/// run.json: the scenario as run, the model, integrator statistics, wall
/// times (`total_s` from the command's start), version, status.
pub fn run_json(p: &Prepared<'_>, outcome: &Outcome, total_s: f64) -> serde_json::Value {
    record_json(
        p.scenario,
        p.info,
        outcome.frames,
        outcome.stats,
        &outcome.status,
        outcome.simulation.as_secs_f64(),
        total_s,
    )
}

fn record_json(
    scenario: &Scenario,
    info: ModelInfo,
    frames: usize,
    stats: Stats,
    status: &Status,
    simulation_s: f64,
    total_s: f64,
) -> serde_json::Value {
    let mut value = serde_json::json!({
        "name": scenario.name,
        "cable_version": env!("CARGO_PKG_VERSION"),
        "status": status.name(),
        "model": { "kind": info.kind, "type": info.name },
        "dimensions": scenario.dimensions(),
        "frames": frames,
        "integrator": {
            "accepted_steps": stats.accepted,
            "rejected_steps": stats.rejected,
            "rhs_evaluations": stats.rhs_evals,
        },
        "wall_time_s": { "simulation": simulation_s, "total": total_s },
        "scenario": scenario,
    });
    if let (Status::Failed { cause, t }, Some(map)) = (status, value.as_object_mut()) {
        map.insert(
            "failure".into(),
            serde_json::json!({ "cause": cause, "t": t }),
        );
    }
    value
}

/// run.json's text.
pub fn json_text(value: &serde_json::Value) -> String {
    serde_json::to_string_pretty(value).unwrap_or_default() + "\n"
}
