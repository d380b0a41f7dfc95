//! Reading an output directory: `frames.csv`, `series.csv` and `run.json`.

use std::fs;
use std::io;
use std::path::Path;

use crate::PlotError;
use crate::csv::{
    BEYOND_LIMIT, Table, check_times, input_error, parse_frames, parse_series, read_frames,
    within_limit,
};
pub use crate::csv::{MAX_MAGNITUDE, Series};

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
    /// Row after row, node after node, `x` then `z` in metres.
    pub positions: Vec<f64>,
    /// The columns of `series.csv` after `t`, by header name, and its times.
    pub series: Series,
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
        RunData::assemble(run_json, frames, series)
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
        let (frames, series) = std::thread::scope(|scope| {
            let series = scope.spawn(|| parse_series(series.0, series.1));
            let frames = parse_frames(frames.0, frames.1);
            (frames, Some(series.join()))
        });
        RunData::assemble(run_json, frames, series)
    }

    /// The run from `run.json` (parsed) and `frames.csv` and `series.csv`
    /// (parsed, or why not): the error of `frames.csv` before that of
    /// `series.csv`.
    fn assemble(
        (name, end, status, frame_dt_recorded): RunJson,
        frames: Result<Table, PlotError>,
        series: Option<std::thread::Result<Result<Series, PlotError>>>,
    ) -> Result<RunData, PlotError> {
        let (t, nodes, positions) = frames?;
        let series = series_result(series)?;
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
        let expected = self.nodes.checked_mul(2 * self.t.len());
        if expected != Some(self.positions.len()) {
            return Err(input_error(
                &frames,
                format!(
                    "{} positions for {} rows of {} nodes, not {}",
                    self.positions.len(),
                    self.t.len(),
                    self.nodes,
                    2 * self.nodes as u128 * self.t.len() as u128
                ),
            ));
        }
        for (i, &t) in self.t.iter().enumerate() {
            number(&frames, i, &"t", t)?;
        }
        check_times(&frames, &self.t)?;
        for (j, &v) in self.positions.iter().enumerate() {
            if !within_limit(v) {
                let (row, k) = (j / (2 * self.nodes), j % (2 * self.nodes));
                let column = files::node_columns(k / 2)[k % 2].clone();
                number(&frames, row, &column, v)?;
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

type RunJson = (String, End, Option<String>, Option<f64>);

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
    Ok((name, end, status, frame_dt))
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
    fn a_large_file_read_in_halves_is_read_whole_and_errors_keep_their_lines() {
        let mut frames = String::from("t,x0,z0,x1,z1\n");
        for i in 0..60_000 {
            frames.push_str(&format!("{i},0,-0.125,1.5,-{i}.25\n"));
        }
        assert!(frames.len() > 1 << 20);
        let run = parse(&frames, SERIES).unwrap();
        assert_eq!(run.rows(), 60_000);
        assert_eq!(run.positions.len(), 60_000 * 4);
        for i in [0, 29_999, 30_000, 59_999] {
            assert_eq!(run.t[i], i as f64);
            assert_eq!(run.tip(i), (1.5, -(i as f64) - 0.25));
        }
        // Line 50 002 is data row 50 001, in the second half.
        let bad = frames.replace("\n50000,0,", "\n50000,oops,");
        let err = parse(&bad, SERIES).unwrap_err();
        assert_eq!(
            err.to_string(),
            "frames.csv: line 50002, column `x0`: `oops` is not a number"
        );
        // An error in each half: the first is named.
        let bad = bad.replace("\n10000,0,", "\n10000,0,0,");
        let err = parse(&bad, SERIES).unwrap_err();
        assert_eq!(
            err.to_string(),
            "frames.csv: line 10002: more than the header's 5 fields"
        );
        // Spaces around a number are allowed, and named if it is bad.
        let spaced = frames.replace("\n40000,0,", "\n40000, 0 ,");
        assert_eq!(parse(&spaced, SERIES).unwrap().rows(), 60_000);
        let err = parse(&frames.replace("\n40000,0,", "\n40000, x ,"), SERIES).unwrap_err();
        assert!(
            err.to_string()
                .contains("line 40002, column `x0`: ` x ` is not"),
            "{err}"
        );
    }

    /// A fresh directory holding the three files.
    fn write_dir(tag: &str, frames: &[u8], series: &str) -> std::path::PathBuf {
        let dir =
            std::env::temp_dir().join(format!("cable-plot-data-{}-{tag}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        fs::write(dir.join("run.json"), RUN).unwrap();
        fs::write(dir.join("frames.csv"), frames).unwrap();
        fs::write(dir.join("series.csv"), series).unwrap();
        dir
    }

    #[test]
    fn loading_a_directory_is_parsing_its_texts() {
        let mut large = String::from("t,x0,z0,x1,z1\r\n");
        for i in 0..60_000 {
            large.push_str(&format!("{i},0,-0.125,1.5,-{i}.25\r\n"));
            if i % 7_000 == 0 {
                large.push_str("\n  \n");
            }
        }
        let no_last_break = "t,x0,z0,x1,z1\n0,0,0,1,0\n1,0,0,0,-1";
        for (k, frames) in [FRAMES, &large, no_last_break].into_iter().enumerate() {
            let dir = write_dir(&format!("same-{k}"), frames.as_bytes(), SERIES);
            let loaded = RunData::load(&dir).unwrap();
            let parsed = parse(frames, SERIES).unwrap();
            assert_eq!(
                loaded,
                RunData {
                    name: parsed.name.clone(),
                    ..parsed
                },
                "case {k}"
            );
            fs::remove_dir_all(&dir).unwrap();
        }
        // Errors, with the line numbers of the whole file.
        let shown = |dir: &Path| dir.join("frames.csv").display().to_string();
        let bad = large.replace("\n50000,0,", "\n50000,oops,");
        let dir = write_dir("bad", bad.as_bytes(), SERIES);
        let err = RunData::load(&dir).unwrap_err().to_string();
        let line = 2 + bad[..bad.find("50000,oops").unwrap()].matches('\n').count() - 1;
        assert_eq!(
            err,
            format!(
                "{}: line {line}, column `x0`: `oops` is not a number",
                shown(&dir)
            )
        );
        fs::remove_dir_all(&dir).unwrap();
        // A file that is not UTF-8 cannot be read, wherever that is and
        // whatever else is wrong with it.
        for header in ["t,x0,z0,x1,z1", "wrong"] {
            let mut bytes = format!("{header}\n").into_bytes();
            bytes.extend_from_slice(&large.as_bytes()[16..]);
            let at = bytes.len() - 100;
            bytes[10_000] = b'x';
            bytes[at] = 0xff;
            let dir = write_dir("utf8", &bytes, SERIES);
            let err = RunData::load(&dir).unwrap_err().to_string();
            assert_eq!(
                err,
                format!(
                    "{}: cannot read it: stream did not contain valid UTF-8",
                    shown(&dir)
                )
            );
            fs::remove_dir_all(&dir).unwrap();
        }
        // A missing file is named.
        let dir = write_dir("missing", b"", SERIES);
        fs::remove_file(dir.join("frames.csv")).unwrap();
        let err = RunData::load(&dir).unwrap_err().to_string();
        assert!(
            err.starts_with(&format!("{}: cannot read it: ", shown(&dir))),
            "{err}"
        );
        fs::remove_dir_all(&dir).unwrap();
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
