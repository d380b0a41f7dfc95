//! Reading an output directory: `frames.csv`, `series.csv` and `run.json`.

use std::fs;
use std::io;
use std::path::Path;

use crate::bed::Bed;
use crate::csv::{
    BEYOND_LIMIT, Table, check_times, input_error, parse_frames, parse_series, read_frames,
    within_limit,
};
pub use crate::csv::{MAX_MAGNITUDE, Series};
use crate::{PlotError, Projection};

pub use cable_runtime::End;
use cable_scenario::output::{self as files, FRAMES_CSV, RUN_JSON, SERIES_CSV};

/// One run's output, as read from its directory.
#[derive(Debug, Clone, PartialEq)]
pub struct RunData {
    /// `name` from `run.json`.
    pub name: String,
    /// `scenario.end.kind` from `run.json`.
    pub end: End,
    /// `status` from `run.json`, when there is one (`completed`, ...).
    pub status: Option<String>,
    /// `scenario.simulation.frame_dt` from `run.json`, when there is one.
    pub frame_dt_recorded: Option<f64>,
    /// The time of each row of `frames.csv`, in s.
    pub t: Vec<f64>,
    /// Nodes per row (links + 1): node 0 is the hang-off, the last one the
    /// terminal mass or anchor.
    pub nodes: usize,
    /// Row after row, node after node, in metres: `x, z` for a planar run,
    /// `x, y, z` for a 3D one (x and y horizontal, z up), as the length
    /// tells ([`RunData::dimensions`]).
    pub positions: Vec<f64>,
    /// The columns of `series.csv` after `t`, by header name, and its times.
    pub series: Series,
    /// `scenario.seabed` from `run.json` (its depth and slope), if the run has one.
    pub seabed: Option<Bed>,
}

impl RunData {
    /// Reads `dir/frames.csv`, `dir/series.csv` and `dir/run.json`.
    ///
    /// Errors come as [`RunData::parse`] of the three texts would give them
    /// (a file that cannot be read first), but `frames.csv`, megabytes long,
    /// is read in pieces, its two halves at once, without being held whole.
    pub fn load(dir: &Path) -> Result<RunData, PlotError> {
        let shown = |name: &str| dir.join(name).display().to_string();
        let read_error = |name: &'static str| {
            move |e: io::Error| PlotError::Input {
                path: shown(name),
                message: format!("cannot read it: {e}"),
            }
        };
        let read =
            |name: &'static str| fs::read_to_string(dir.join(name)).map_err(read_error(name));
        let run_json = read(RUN_JSON)?;
        let failed = parse_run_json(&shown(RUN_JSON), &run_json)
            .is_ok_and(|j| j.status.as_deref() == Some("failed"));
        if failed {
            // A run that blew up: its last frames may hold values no picture
            // can take (the blow-up itself); it is drawn up to them.
            let (frames, series) = (read(FRAMES_CSV)?, read(SERIES_CSV)?);
            let rows = drawable_rows(&frames).min(drawable_rows(&series));
            return RunData::parse(
                (&shown(RUN_JSON), &run_json),
                (&shown(FRAMES_CSV), first_rows(&frames, rows)),
                (&shown(SERIES_CSV), first_rows(&series, rows)),
            );
        }
        let series_text = read(SERIES_CSV);
        let frames_path = shown(FRAMES_CSV);
        let (frames, series) = std::thread::scope(|scope| {
            let parsed = series_text.as_ref().ok().map(|text| {
                let path = shown(SERIES_CSV);
                scope.spawn(move || parse_series(&path, text))
            });
            let frames = read_frames(&frames_path, &dir.join(FRAMES_CSV));
            (frames, parsed.map(|p| p.join()))
        });
        let frames = frames.map_err(read_error(FRAMES_CSV))?;
        series_text?;
        let run_json = parse_run_json(&shown(RUN_JSON), &run_json)?;
        RunData::assemble(run_json, (&frames_path, frames), series)
    }

    /// Parses the three files' texts, each given with the name its errors use.
    pub fn parse(
        run_json: (&str, &str),
        frames: (&str, &str),
        series: (&str, &str),
    ) -> Result<RunData, PlotError> {
        let run_json = parse_run_json(run_json.0, run_json.1)?;
        // `series.csv` beside the first half of `frames.csv` (parse_frames),
        // on a second thread; errors in file order.
        let (frames_table, series) = std::thread::scope(|scope| {
            let series = scope.spawn(|| parse_series(series.0, series.1));
            let frames = parse_frames(frames.0, frames.1);
            (frames, Some(series.join()))
        });
        RunData::assemble(run_json, (frames.0, frames_table), series)
    }

    /// The run from `run.json` (parsed) and `frames.csv` (named `frames.0`
    /// in errors) and `series.csv` (parsed, or why not): the error of
    /// `frames.csv` before that of `series.csv`, and `run.json`'s
    /// [`DIMENSIONS`] checked against the header of `frames.csv` between them.
    fn assemble(
        json: RunJson,
        frames: (&str, Result<Table, PlotError>),
        series: Option<std::thread::Result<Result<Series, PlotError>>>,
    ) -> Result<RunData, PlotError> {
        let (t, nodes, positions) = frames.1?;
        let dimensions = json.dimensions;
        let (links, count) = (json.links, json.frames);
        let run = RunData {
            name: json.name,
            end: json.end,
            status: json.status,
            frame_dt_recorded: json.frame_dt,
            t,
            nodes,
            positions,
            series: Series::default(),
            seabed: json.seabed,
        };
        let found = run.dimensions();
        if dimensions.unwrap_or(2) != found {
            let said = match dimensions {
                Some(d) => format!("`\"{DIMENSIONS}\": {d}`"),
                None => format!("no `{DIMENSIONS}` (a planar run)"),
            };
            let header = if found == 3 {
                "a 3D run's"
            } else {
                "a planar run's"
            };
            return Err(input_error(
                frames.0,
                format!("line 1: the header is {header}, but {RUN_JSON} has {said}"),
            ));
        }
        run.agrees(frames.0, links, count)?;
        let series = series_result(series)?;
        // A run's output records its frames; texts without that are not
        // held to each other's times.
        if count.is_some() {
            run.same_times(frames.0, &series)?;
        }
        Ok(RunData { series, ..run })
    }

    /// `frames.csv` (named `frames` in errors) as `run.json` describes it: a
    /// node more than its `links` a row, and its `frames` rows.
    fn agrees(
        &self,
        frames: &str,
        links: Option<usize>,
        count: Option<usize>,
    ) -> Result<(), PlotError> {
        if let Some(l) = links
            && self.nodes != l + 1
        {
            return Err(input_error(
                frames,
                format!(
                    "line 1: {} nodes a row, but {RUN_JSON}'s scenario has {l} links ({} nodes)",
                    self.nodes,
                    l + 1
                ),
            ));
        }
        match count {
            // A failed run is drawn up to its blow-up (`load`).
            Some(f) if f != self.t.len() && self.status.as_deref() != Some("failed") => {
                Err(input_error(
                    frames,
                    format!("{} data rows, but {RUN_JSON} says {f} frames", self.t.len()),
                ))
            }
            _ => Ok(()),
        }
    }

    /// `series.csv`'s times are `frames.csv`'s, row for row: one is not
    /// another run's.
    fn same_times(&self, frames: &str, series: &Series) -> Result<(), PlotError> {
        let path = std::path::Path::new(frames).with_file_name(SERIES_CSV);
        let path = path.display().to_string();
        if series.t.len() != self.t.len() {
            return Err(input_error(
                &path,
                format!(
                    "{} data rows, but {} has {}",
                    series.t.len(),
                    FRAMES_CSV,
                    self.t.len()
                ),
            ));
        }
        match series.t.iter().zip(&self.t).position(|(a, b)| a != b) {
            Some(i) => Err(input_error(
                &path,
                format!(
                    "data row {}: t = {}, but {FRAMES_CSV} has t = {} there",
                    i + 1,
                    series.t[i],
                    self.t[i]
                ),
            )),
            None => Ok(()),
        }
    }

    /// Checks what the pictures rely on, for a run that need not have been
    /// read from files (its fields are public): at least one row and one
    /// node, a position for each node of each row, the times increasing,
    /// every number finite and within [`MAX_MAGNITUDE`], and each column of
    /// `series` as long as its times. Errors name `dir/frames.csv` or
    /// `dir/series.csv` and the data row (from 1). A run that [`load`] or
    /// [`parse`] gave passes.
    ///
    /// [`load`]: RunData::load
    /// [`parse`]: RunData::parse
    pub fn check(&self, dir: &Path) -> Result<(), PlotError> {
        let frames = dir.join(FRAMES_CSV).display().to_string();
        let series = dir.join(SERIES_CSV).display().to_string();
        let number = |path: &str, row: usize, column: &dyn std::fmt::Display, v: f64| {
            if within_limit(v) {
                return Ok(());
            }
            let what = if v.is_finite() {
                BEYOND_LIMIT
            } else {
                "is not finite"
            };
            Err(input_error(
                path,
                format!("data row {}, column `{column}`: {v} {what}", row + 1),
            ))
        };
        if self.t.is_empty() {
            return Err(input_error(&frames, "has no data rows"));
        }
        if self.nodes == 0 {
            return Err(input_error(
                &frames,
                "has no nodes: a row needs one at least",
            ));
        }
        let d = self.dimensions();
        let expected = self.nodes.checked_mul(d * self.t.len());
        if expected != Some(self.positions.len()) {
            let count = |d: u128| d * self.nodes as u128 * self.t.len() as u128;
            return Err(input_error(
                &frames,
                format!(
                    "{} positions for {} rows of {} nodes, not {} (x, z) or {} (x, y, z)",
                    self.positions.len(),
                    self.t.len(),
                    self.nodes,
                    count(2),
                    count(3)
                ),
            ));
        }
        for (i, &t) in self.t.iter().enumerate() {
            number(&frames, i, &"t", t)?;
        }
        check_times(&frames, &self.t)?;
        for (j, &v) in self.positions.iter().enumerate() {
            if !within_limit(v) {
                let (row, k) = (j / (d * self.nodes), j % (d * self.nodes));
                let column = if d == 2 {
                    files::node_columns(k / 2)[k % 2].clone()
                } else {
                    files::node_columns_3d(k / 3)[k % 3].clone()
                };
                number(&frames, row, &column, v)?;
            }
        }
        if let Some(bed) = &self.seabed {
            let values = [
                ("depth", bed.depth),
                ("slope[0]", bed.slope[0]),
                ("slope[1]", bed.slope[1]),
            ];
            if let Some((field, v)) = values.into_iter().find(|&(_, v)| !within_limit(v)) {
                return Err(input_error(
                    &dir.join(RUN_JSON).display().to_string(),
                    format!(
                        "`scenario.seabed.{field}`: {v} is not a finite number within {MAX_MAGNITUDE:e}"
                    ),
                ));
            }
        }
        for (i, &t) in self.series.t.iter().enumerate() {
            number(&series, i, &"t", t)?;
        }
        check_times(&series, &self.series.t)?;
        for (name, values) in &self.series.columns {
            if values.len() != self.series.t.len() {
                return Err(input_error(
                    &series,
                    format!(
                        "column `{name}` has {} values for {} times",
                        values.len(),
                        self.series.t.len()
                    ),
                ));
            }
            for (i, &v) in values.iter().enumerate() {
                number(&series, i, name, v)?;
            }
        }
        Ok(())
    }

    /// Rows of `frames.csv`.
    pub fn rows(&self) -> usize {
        self.t.len()
    }

    /// The coordinates of a node: 2 (`x, z`) for a planar run, 3 (`x, y, z`)
    /// for a 3D one, which has three numbers in `positions` for each node of
    /// each row (anything else is taken for a planar run, which
    /// [`RunData::check`] then refuses unless it has two).
    pub fn dimensions(&self) -> usize {
        let three = self
            .nodes
            .checked_mul(self.t.len())
            .and_then(|n| n.checked_mul(3));
        if !self.positions.is_empty() && three == Some(self.positions.len()) {
            3
        } else {
            2
        }
    }

    /// Row `i`: `x0, z0, x1, z1, ...` (planar) or `x0, y0, z0, ...` (3D).
    pub fn frame(&self, i: usize) -> &[f64] {
        let n = self.dimensions() * self.nodes;
        &self.positions[i * n..(i + 1) * n]
    }

    /// Node `k` of row `i`: `(x, z)`, as the side view shows it (a 3D
    /// run's `y` left out).
    pub fn node(&self, i: usize, k: usize) -> (f64, f64) {
        let d = self.dimensions();
        let f = self.frame(i);
        (f[d * k], f[d * k + d - 1])
    }

    /// Node `k` of row `i`: `[x, y, z]` (`y` is 0 in a planar run).
    pub fn point(&self, i: usize, k: usize) -> [f64; 3] {
        let f = self.frame(i);
        match self.dimensions() {
            3 => [f[3 * k], f[3 * k + 1], f[3 * k + 2]],
            _ => [f[2 * k], 0.0, f[2 * k + 1]],
        }
    }

    /// The last node of row `i`: the terminal mass or the anchor, `(x, z)`.
    pub fn tip(&self, i: usize) -> (f64, f64) {
        self.node(i, self.nodes - 1)
    }

    /// `(x_min, x_max, z_min, z_max)` over the nodes of the given rows.
    pub fn bounds(&self, rows: impl IntoIterator<Item = usize>) -> (f64, f64, f64, f64) {
        let d = self.dimensions();
        let mut b = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for i in rows {
            for p in self.frame(i).chunks_exact(d) {
                b.0 = b.0.min(p[0]);
                b.1 = b.1.max(p[0]);
                b.2 = b.2.min(p[d - 1]);
                b.3 = b.3.max(p[d - 1]);
            }
        }
        b
    }

    /// `(min, max)` of `x`, `y` and `z` over the nodes of the given rows
    /// (`y` is 0 in a planar run).
    pub fn bounds_3d(&self, rows: impl IntoIterator<Item = usize>) -> [(f64, f64); 3] {
        let mut b = [(f64::INFINITY, f64::NEG_INFINITY); 3];
        for i in rows {
            for k in 0..self.nodes {
                for (r, v) in b.iter_mut().zip(self.point(i, k)) {
                    *r = (r.0.min(v), r.1.max(v));
                }
            }
        }
        b
    }

    /// A planar run of the rows `rows` of this one, in that order, as
    /// `projection` shows them: each node's `(x, z)` is where it lands on
    /// the picture plane. Its `frame_dt_recorded` is this run's
    /// [`frame_dt`](RunData::frame_dt); it has no series.
    pub fn projected(&self, rows: &[usize], projection: &Projection) -> RunData {
        let mut positions = Vec::with_capacity(rows.len() * self.nodes * 2);
        for &i in rows {
            for k in 0..self.nodes {
                let (u, v) = projection.project(self.point(i, k));
                positions.extend([u, v]);
            }
        }
        RunData {
            name: self.name.clone(),
            end: self.end,
            status: self.status.clone(),
            frame_dt_recorded: Some(self.frame_dt()),
            t: rows.iter().map(|&i| self.t[i]).collect(),
            nodes: self.nodes,
            positions,
            series: Series::default(),
            seabed: self.seabed,
        }
    }

    /// The touchdown of each of `rows` (see [`crate::bed`]): the first node
    /// on the seabed, if there is a seabed and a node on it.
    pub fn touchdowns(&self, rows: &[usize]) -> Vec<Option<usize>> {
        // A fixed end's own node is the anchor, not a touchdown.
        let nodes = self.nodes - usize::from(self.end == End::Fixed);
        match &self.seabed {
            Some(bed) => rows
                .iter()
                .map(|&i| bed.touchdown(nodes, |k| self.point(i, k)))
                .collect(),
            None => vec![None; rows.len()],
        }
    }

    /// The row whose time is nearest `t` (the times increase).
    pub fn nearest_row(&self, t: f64) -> usize {
        let i = self.t.partition_point(|&ti| ti < t);
        if i == 0 {
            0
        } else if i == self.t.len() || t - self.t[i - 1] <= self.t[i] - t {
            i - 1
        } else {
            i
        }
    }

    /// Seconds between rows: `frame_dt` of `run.json` where it has one, else
    /// the median step rounded to a nanosecond (0 for a single row).
    pub fn frame_dt(&self) -> f64 {
        if let Some(dt) = self.frame_dt_recorded {
            return dt;
        }
        let mut steps: Vec<f64> = self.t.windows(2).map(|w| w[1] - w[0]).collect();
        if steps.is_empty() {
            return 0.0;
        }
        let mid = steps.len() / 2;
        let median = *steps.select_nth_unstable_by(mid, f64::total_cmp).1;
        (median * 1e9).round() / 1e9
    }
}

/// The key of `run.json` that says how many dimensions a run has: `3` for a
/// 3D run, none (or `2`) for a planar one.
pub const DIMENSIONS: &str = "dimensions";

/// How many data rows of a CSV text come before the first with a field that
/// is not a number within [`MAX_MAGNITUDE`] (blank lines not counted).
fn drawable_rows(text: &str) -> usize {
    text.lines()
        .skip(1)
        .map(|l| l.trim_end_matches('\r'))
        .filter(|l| !l.trim().is_empty())
        .take_while(|l| {
            l.split(',')
                .all(|f| f.trim().parse::<f64>().is_ok_and(within_limit))
        })
        .count()
}

/// The header and the first `rows` data rows of a CSV text.
fn first_rows(text: &str, rows: usize) -> &str {
    let mut seen = 0;
    let mut end = 0;
    for (i, line) in text.split_inclusive('\n').enumerate() {
        if i > 0 && !line.trim().is_empty() {
            if seen == rows {
                break;
            }
            seen += 1;
        }
        end += line.len();
    }
    &text[..end]
}

/// What the pictures take from `run.json`.
struct RunJson {
    name: String,
    end: End,
    status: Option<String>,
    frame_dt: Option<f64>,
    /// [`DIMENSIONS`], if given.
    dimensions: Option<usize>,
    seabed: Option<Bed>,
    /// `scenario.cable.links` and `frames`, if given: `frames.csv` must
    /// agree with them.
    links: Option<usize>,
    frames: Option<usize>,
}

/// The result of parsing `series.csv` on its thread (`None`: not read).
fn series_result(
    series: Option<std::thread::Result<Result<Series, PlotError>>>,
) -> Result<Series, PlotError> {
    series
        .expect("series.csv was read")
        .unwrap_or_else(|panic| std::panic::resume_unwind(panic))
}

fn parse_run_json(path: &str, text: &str) -> Result<RunJson, PlotError> {
    let json: serde_json::Value =
        serde_json::from_str(text).map_err(|e| input_error(path, format!("not JSON: {e}")))?;
    let kind = json
        .pointer("/scenario/end/kind")
        .and_then(|v| v.as_str())
        .ok_or_else(|| input_error(path, "has no string `scenario.end.kind`"))?;
    let end = kind.parse::<End>().map_err(|_| {
        input_error(
            path,
            format!("`scenario.end.kind` is `{kind}`, expected `free` or `fixed`"),
        )
    })?;
    let name = json
        .get("name")
        .or_else(|| json.pointer("/scenario/name"))
        .and_then(|v| v.as_str())
        .unwrap_or("run")
        .to_string();
    let status = json
        .get("status")
        .and_then(|v| v.as_str())
        .map(str::to_string);
    let frame_dt = json
        .pointer("/scenario/simulation/frame_dt")
        .and_then(|v| v.as_f64())
        .filter(|&dt| within_limit(dt) && dt > 0.0);
    let dimensions = match json.get(DIMENSIONS) {
        None => None,
        Some(v) => match v.as_u64() {
            Some(d @ (2 | 3)) => Some(d as usize),
            _ => {
                return Err(input_error(
                    path,
                    format!("`{DIMENSIONS}` is `{v}`, expected 2 or 3"),
                ));
            }
        },
    };
    let seabed = parse_seabed(path, &json)?;
    let count = |v: Option<&serde_json::Value>| v.and_then(|v| v.as_u64()).map(|v| v as usize);
    Ok(RunJson {
        name,
        end,
        status,
        frame_dt,
        dimensions,
        seabed,
        links: count(json.pointer("/scenario/cable/links")),
        frames: count(json.get("frames")),
    })
}

/// `scenario.seabed` of `run.json`: its `depth` and `slope` (`[0, 0]` if
/// not given), each finite and within [`MAX_MAGNITUDE`].
fn parse_seabed(path: &str, json: &serde_json::Value) -> Result<Option<Bed>, PlotError> {
    let Some(bed) = json.pointer("/scenario/seabed").filter(|v| !v.is_null()) else {
        return Ok(None);
    };
    let number = |v: Option<&serde_json::Value>, field: &str| {
        v.and_then(|v| v.as_f64())
            .filter(|&v| within_limit(v))
            .ok_or_else(|| {
                input_error(
                    path,
                    format!(
                        "`scenario.seabed.{field}` is {}, expected a finite number",
                        v.map_or("missing".to_string(), |v| format!("`{v}`"))
                    ),
                )
            })
    };
    let depth = number(bed.get("depth"), "depth")?;
    let slope = match bed.get("slope") {
        None => [0.0, 0.0],
        Some(s) => match s.as_array().map(Vec::as_slice) {
            Some([gx, gy]) => [number(Some(gx), "slope[0]")?, number(Some(gy), "slope[1]")?],
            _ => {
                return Err(input_error(
                    path,
                    format!("`scenario.seabed.slope` is `{s}`, expected [∂z/∂x, ∂z/∂y]"),
                ));
            }
        },
    };
    Ok(Some(Bed { depth, slope }))
}
#[cfg(test)]
#[path = "data_tests.rs"]
mod tests;
