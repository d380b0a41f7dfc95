//! Reading an output directory: `frames.csv`, `series.csv` and `run.json`.

use std::fs;
use std::path::Path;

use crate::PlotError;

/// How the far end of the cable is held (`scenario.end.kind` in `run.json`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum End {
    /// A free terminal mass.
    Free,
    /// Fixed at the ground by an anchor.
    Fixed,
}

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
    /// Row after row, node after node, `x` then `z` in metres.
    pub positions: Vec<f64>,
    /// The columns of `series.csv` after `t`, by header name, and its times.
    pub series: Series,
}

/// The columns of `series.csv`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// The `t` column.
    pub t: Vec<f64>,
    /// Every other column, in file order.
    pub columns: Vec<(String, Vec<f64>)>,
}

impl Series {
    /// The column called `name`, if there is one.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_slice())
    }
}

impl RunData {
    /// Reads `dir/frames.csv`, `dir/series.csv` and `dir/run.json`.
    pub fn load(dir: &Path) -> Result<RunData, PlotError> {
        let read = |name: &str| {
            let path = dir.join(name);
            fs::read_to_string(&path).map_err(|e| PlotError::Input {
                path: path.display().to_string(),
                message: format!("cannot read it: {e}"),
            })
        };
        let run_json = read("run.json")?;
        let frames = read("frames.csv")?;
        let series = read("series.csv")?;
        let shown = |name: &str| dir.join(name).display().to_string();
        RunData::parse(
            (&shown("run.json"), &run_json),
            (&shown("frames.csv"), &frames),
            (&shown("series.csv"), &series),
        )
    }

    /// Parses the three files' texts, each given with the name its errors use.
    pub fn parse(
        run_json: (&str, &str),
        frames: (&str, &str),
        series: (&str, &str),
    ) -> Result<RunData, PlotError> {
        let (name, end, status, frame_dt_recorded) = parse_run_json(run_json.0, run_json.1)?;
        let (t, nodes, positions) = parse_frames(frames.0, frames.1)?;
        let series = parse_series(series.0, series.1)?;
        Ok(RunData {
            name,
            end,
            status,
            frame_dt_recorded,
            t,
            nodes,
            positions,
            series,
        })
    }

    /// Rows of `frames.csv`.
    pub fn rows(&self) -> usize {
        self.t.len()
    }

    /// Row `i`: `x0, z0, x1, z1, ...`.
    pub fn frame(&self, i: usize) -> &[f64] {
        &self.positions[i * 2 * self.nodes..(i + 1) * 2 * self.nodes]
    }

    /// Node `k` of row `i`.
    pub fn node(&self, i: usize, k: usize) -> (f64, f64) {
        let f = self.frame(i);
        (f[2 * k], f[2 * k + 1])
    }

    /// The last node of row `i`: the terminal mass or the anchor.
    pub fn tip(&self, i: usize) -> (f64, f64) {
        self.node(i, self.nodes - 1)
    }

    /// `(x_min, x_max, z_min, z_max)` over the nodes of the given rows.
    pub fn bounds(&self, rows: impl IntoIterator<Item = usize>) -> (f64, f64, f64, f64) {
        let mut b = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for i in rows {
            for p in self.frame(i).chunks_exact(2) {
                b.0 = b.0.min(p[0]);
                b.1 = b.1.max(p[0]);
                b.2 = b.2.min(p[1]);
                b.3 = b.3.max(p[1]);
            }
        }
        b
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

fn input_error(path: &str, message: impl Into<String>) -> PlotError {
    PlotError::Input {
        path: path.to_string(),
        message: message.into(),
    }
}

type RunJson = (String, End, Option<String>, Option<f64>);

fn parse_run_json(path: &str, text: &str) -> Result<RunJson, PlotError> {
    let json: serde_json::Value =
        serde_json::from_str(text).map_err(|e| input_error(path, format!("not JSON: {e}")))?;
    let kind = json
        .pointer("/scenario/end/kind")
        .and_then(|v| v.as_str())
        .ok_or_else(|| input_error(path, "has no string `scenario.end.kind`"))?;
    let end = match kind {
        "free" => End::Free,
        "fixed" => End::Fixed,
        other => {
            return Err(input_error(
                path,
                format!("`scenario.end.kind` is `{other}`, expected `free` or `fixed`"),
            ));
        }
    };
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
        .filter(|dt| dt.is_finite() && *dt > 0.0);
    Ok((name, end, status, frame_dt))
}

/// The data lines of a CSV text after its header, with their 1-based line
/// numbers; blank lines are skipped.
fn data_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines()
        .enumerate()
        .skip(1)
        .map(|(i, l)| (i + 1, l.trim_end_matches('\r')))
        .filter(|(_, l)| !l.trim().is_empty())
}

/// Parses one row of `width` numbers into `out`.
fn parse_row(
    path: &str,
    header: &[&str],
    line_no: usize,
    line: &str,
    out: &mut Vec<f64>,
) -> Result<(), PlotError> {
    let mut count = 0;
    for field in line.split(',') {
        let Some(column) = header.get(count) else {
            return Err(input_error(
                path,
                format!(
                    "line {line_no}: more than the header's {} fields",
                    header.len()
                ),
            ));
        };
        let value: f64 = field.trim().parse().map_err(|_| {
            input_error(
                path,
                format!("line {line_no}, column `{column}`: `{field}` is not a number"),
            )
        })?;
        if !value.is_finite() {
            return Err(input_error(
                path,
                format!("line {line_no}, column `{column}`: `{field}` is not finite"),
            ));
        }
        out.push(value);
        count += 1;
    }
    if count != header.len() {
        return Err(input_error(
            path,
            format!(
                "line {line_no}: {count} fields, the header has {}",
                header.len()
            ),
        ));
    }
    Ok(())
}

fn check_times(path: &str, t: &[f64]) -> Result<(), PlotError> {
    if let Some(i) = t.windows(2).position(|w| w[1] <= w[0]) {
        return Err(input_error(
            path,
            format!(
                "the times do not increase: t = {} is followed by t = {} (data row {})",
                t[i],
                t[i + 1],
                i + 2
            ),
        ));
    }
    Ok(())
}

fn parse_frames(path: &str, text: &str) -> Result<(Vec<f64>, usize, Vec<f64>), PlotError> {
    let header_line = text.lines().next().unwrap_or("").trim_end_matches('\r');
    let header: Vec<&str> = header_line.split(',').map(str::trim).collect();
    let nodes = (header.len().saturating_sub(1)) / 2;
    let expected = |k: usize| [format!("x{k}"), format!("z{k}")];
    let well_formed = header.first() == Some(&"t")
        && header.len() >= 5
        && header.len() % 2 == 1
        && (0..nodes).all(|k| {
            let [x, z] = expected(k);
            header[1 + 2 * k] == x && header[2 + 2 * k] == z
        });
    if !well_formed {
        return Err(input_error(
            path,
            "line 1: the header must be `t,x0,z0,x1,z1,...,xn,zn` with n >= 1",
        ));
    }
    let width = header.len();
    let mut t = Vec::new();
    let mut positions = Vec::with_capacity(text.len() / 18);
    let mut row = Vec::with_capacity(width);
    for (line_no, line) in data_lines(text) {
        row.clear();
        parse_row(path, &header, line_no, line, &mut row)?;
        t.push(row[0]);
        positions.extend_from_slice(&row[1..]);
    }
    if t.is_empty() {
        return Err(input_error(path, "has no data rows"));
    }
    check_times(path, &t)?;
    Ok((t, nodes, positions))
}

fn parse_series(path: &str, text: &str) -> Result<Series, PlotError> {
    let header_line = text.lines().next().unwrap_or("").trim_end_matches('\r');
    let header: Vec<&str> = header_line.split(',').map(str::trim).collect();
    if header.first() != Some(&"t") || header.iter().any(|h| h.is_empty()) {
        return Err(input_error(
            path,
            "line 1: the header must start with `t` and name every column",
        ));
    }
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); header.len()];
    let mut row = Vec::with_capacity(header.len());
    for (line_no, line) in data_lines(text) {
        row.clear();
        parse_row(path, &header, line_no, line, &mut row)?;
        for (c, v) in columns.iter_mut().zip(&row) {
            c.push(*v);
        }
    }
    let mut columns = header
        .iter()
        .map(|h| h.to_string())
        .zip(columns)
        .collect::<Vec<_>>();
    let (_, t) = columns.remove(0);
    check_times(path, &t)?;
    Ok(Series { t, columns })
}

#[cfg(test)]
mod tests {
    use super::*;

    const RUN: &str = r#"{"name":"demo","status":"completed","scenario":{"end":{"kind":"fixed"}}}"#;
    const FRAMES: &str = "t,x0,z0,x1,z1\n0,0,0,1,0\n\n0.5,0,-0.1,0.9,-0.5\r\n1,0,0,0,-1\n";
    const SERIES: &str = "t,y,tip_x\n0,0,1\n0.5,0.1,0.9\n1,0,0\n";

    fn parse(frames: &str, series: &str) -> Result<RunData, PlotError> {
        RunData::parse(
            ("run.json", RUN),
            ("frames.csv", frames),
            ("series.csv", series),
        )
    }

    #[test]
    fn reads_rows_nodes_and_columns() {
        let run = parse(FRAMES, SERIES).unwrap();
        assert_eq!(run.name, "demo");
        assert_eq!(run.end, End::Fixed);
        assert_eq!(run.rows(), 3);
        assert_eq!(run.nodes, 2);
        assert_eq!(run.node(1, 1), (0.9, -0.5));
        assert_eq!(run.tip(2), (0.0, -1.0));
        assert_eq!(run.series.column("tip_x"), Some(&[1.0, 0.9, 0.0][..]));
        assert_eq!(run.bounds(0..3), (0.0, 1.0, -1.0, 0.0));
        assert_eq!(run.frame_dt(), 0.5);
        let mut uneven = run.clone();
        uneven.t = vec![0.0, 0.1, 0.30000000000000004];
        assert_eq!(uneven.frame_dt(), 0.2);
        uneven.frame_dt_recorded = Some(0.25);
        assert_eq!(uneven.frame_dt(), 0.25);
        assert_eq!(run.nearest_row(0.2), 0);
        assert_eq!(run.nearest_row(0.3), 1);
        assert_eq!(run.nearest_row(7.0), 2);
    }

    #[test]
    fn names_the_file_line_and_column_of_a_bad_value() {
        let err = parse("t,x0,z0,x1,z1\n0,0,0,1,0\n0.5,0,zz,1,0\n", SERIES).unwrap_err();
        assert_eq!(
            err.to_string(),
            "frames.csv: line 3, column `z0`: `zz` is not a number"
        );
        assert_eq!(err.exit_code(), 2);
        let err = parse("t,x0,z0,x1,z1\n0,0,0,1\n", SERIES).unwrap_err();
        assert_eq!(
            err.to_string(),
            "frames.csv: line 2: 4 fields, the header has 5"
        );
        let err = parse("t,x0,z0\n0,0,0\n", SERIES).unwrap_err();
        assert!(err.to_string().contains("header"), "{err}");
        let err = parse("t,x0,z0,x1,z1\n", SERIES).unwrap_err();
        assert_eq!(err.to_string(), "frames.csv: has no data rows");
        let err = parse("t,x0,z0,x1,z1\n1,0,0,1,0\n1,0,0,1,0\n", SERIES).unwrap_err();
        assert!(err.to_string().contains("do not increase"), "{err}");
        let err = parse(FRAMES, "t,y\n0,inf\n").unwrap_err();
        assert!(err.to_string().contains("not finite"), "{err}");
    }

    #[test]
    fn needs_the_end_kind() {
        let err = RunData::parse(
            ("run.json", r#"{"name":"x"}"#),
            ("frames.csv", FRAMES),
            ("series.csv", SERIES),
        )
        .unwrap_err();
        assert_eq!(
            err.to_string(),
            "run.json: has no string `scenario.end.kind`"
        );
    }
}
