//! Reading an output directory: `frames.csv`, `series.csv` and `run.json`.

use std::fs;
use std::io::{self, Read, Seek, SeekFrom};
use std::path::Path;

use crate::PlotError;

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

/// The largest magnitude of a number the pictures take (metres, seconds,
/// joules, newtons). Within it every range, span and sum drawn is finite
/// and wide enough to tell its ends apart, and millimetres fit the viewer's
/// integers; beyond it a number is not a cable's.
pub const MAX_MAGNITUDE: f64 = 1e12;

/// What follows a number beyond [`MAX_MAGNITUDE`] in an error.
const BEYOND_LIMIT: &str = "is beyond ±1e12, too large to draw";

/// Whether `v` is a number within [`MAX_MAGNITUDE`] (NaN is not).
fn within_limit(v: f64) -> bool {
    v.abs() <= MAX_MAGNITUDE
}

fn input_error(path: &str, message: impl Into<String>) -> PlotError {
    PlotError::Input {
        path: path.to_string(),
        message: message.into(),
    }
}

type RunJson = (String, End, Option<String>, Option<f64>);

/// `frames.csv` read: the times, the nodes a row, the positions.
type Table = (Vec<f64>, usize, Vec<f64>);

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

/// The lines of `text`, the first being line `first` of its file, with their
/// line numbers; blank lines are skipped.
fn numbered_lines(text: &str, first: usize) -> impl Iterator<Item = (usize, &str)> {
    text.lines()
        .enumerate()
        .map(move |(i, l)| (first + i, l.trim_end_matches('\r')))
        .filter(|(_, l)| !l.trim().is_empty())
}

/// The header line of a CSV text and the rest after it.
fn split_header(text: &str) -> (&str, &str) {
    let (header, rest) = text.split_once('\n').unwrap_or((text, ""));
    (header.trim_end_matches('\r'), rest)
}

/// The index of the first `,` in `bytes` from `start` on, or its length
/// (eight bytes at a time: a zero byte of `word ^ ",,,,,,,,"` is a comma).
fn comma(bytes: &[u8], start: usize) -> usize {
    const COMMAS: u64 = 0x2c2c_2c2c_2c2c_2c2c;
    const LOW: u64 = 0x0101_0101_0101_0101;
    const HIGH: u64 = 0x8080_8080_8080_8080;
    let mut i = start;
    while i + 8 <= bytes.len() {
        let w = u64::from_le_bytes(bytes[i..i + 8].try_into().expect("8 bytes")) ^ COMMAS;
        let zero = w.wrapping_sub(LOW) & !w & HIGH;
        if zero != 0 {
            return i + (zero.trailing_zeros() / 8) as usize;
        }
        i += 8;
    }
    bytes[i..]
        .iter()
        .position(|&b| b == b',')
        .map_or(bytes.len(), |p| i + p)
}

/// Parses one row of numbers, a field for each name of `header`, into
/// `out`; an error is what follows `line N` in its message.
fn parse_row(header: &[&str], line: &str, out: &mut Vec<f64>) -> Result<(), String> {
    let mut count = 0;
    let mut start = 0;
    let bytes = line.as_bytes();
    while start <= bytes.len() {
        let end = comma(bytes, start);
        let field = &line[start..end];
        start = end + 1;
        let Some(column) = header.get(count) else {
            return Err(format!(": more than the header's {} fields", header.len()));
        };
        // Most fields have no spaces around them: trimmed only if need be.
        let value = field
            .parse::<f64>()
            .or_else(|_| field.trim().parse::<f64>())
            .map_err(|_| format!(", column `{column}`: `{field}` is not a number"))?;
        if !value.is_finite() {
            return Err(format!(", column `{column}`: `{field}` is not finite"));
        }
        if !within_limit(value) {
            return Err(format!(", column `{column}`: `{field}` {BEYOND_LIMIT}"));
        }
        out.push(value);
        count += 1;
    }
    if count != header.len() {
        return Err(format!(": {count} fields, the header has {}", header.len()));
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

/// The names of the columns of `frames.csv` from its first line, and the
/// nodes, if they are `t,x0,z0,...,xn,zn`.
fn frames_header<'a>(path: &str, line: &'a str) -> Result<(Vec<&'a str>, usize), PlotError> {
    let header: Vec<&str> = line.split(',').map(str::trim).collect();
    let nodes = (header.len().saturating_sub(1)) / 2;
    let well_formed = header.first() == Some(&files::series::T)
        && header.len() >= 5
        && header.len() % 2 == 1
        && (0..nodes).all(|k| {
            let [x, z] = files::node_columns(k);
            header[1 + 2 * k] == x && header[2 + 2 * k] == z
        });
    if !well_formed {
        return Err(input_error(
            path,
            "line 1: the header must be `t,x0,z0,x1,z1,...,xn,zn` with n >= 1",
        ));
    }
    Ok((header, nodes))
}

/// `frames.csv` from its text.
fn parse_frames(path: &str, text: &str) -> Result<Table, PlotError> {
    let (header_line, body) = split_header(text);
    let (header, nodes) = frames_header(path, header_line)?;
    // A large file is read in two halves, the first on a second thread.
    let half = if body.len() > SPLIT {
        body[body.len() / 2..]
            .find('\n')
            .map_or(body.len(), |i| body.len() / 2 + i + 1)
    } else {
        0
    };
    let (first, second) = body.as_bytes().split_at(half);
    let parts = parse_parts(&header, (first, first.len()), second, body.len());
    let parts = parts.map_err(|e| input_error(path, format!("cannot read it: {e}")))?;
    frames_from(path, nodes, parts)
}

/// Reads and parses the file `file` (`frames.csv`, named `path` in
/// errors): the outer error is a read error (the file cannot be opened or
/// is not UTF-8), the inner one what is wrong with its content.
fn read_frames(path: &str, file: &Path) -> io::Result<Result<Table, PlotError>> {
    let mut f = fs::File::open(file)?;
    let length = f.metadata()?.len();
    // The first line.
    let mut start = Vec::new();
    let header_end = loop {
        let from = start.len();
        start.resize(from + (64 << 10), 0);
        let n = read_some(&mut f, &mut start[from..])?;
        start.truncate(from + n);
        if let Some(i) = start.iter().position(|&b| b == b'\n') {
            break i;
        }
        if n == 0 {
            break start.len();
        }
    };
    let header_line = std::str::from_utf8(&start[..header_end]).map_err(|_| not_utf8())?;
    let body_start = (header_end + 1).min(start.len()) as u64;
    let body_length = length.saturating_sub(body_start) as usize;
    let header_line = header_line.trim_end_matches('\r');
    let (header, nodes) = match frames_header(path, header_line) {
        Ok(h) => h,
        Err(e) => {
            // The whole file must still be UTF-8 (a read error comes first).
            f.seek(SeekFrom::Start(body_start))?;
            if let Err(PartError::Read(read)) = parse_part(&[], f, 0) {
                return Err(read);
            }
            return Ok(Err(e));
        }
    };
    // Where the second half starts: after the line break nearest the middle.
    let middle = body_start + body_length as u64 / 2;
    let mut half = length;
    if body_length > SPLIT {
        f.seek(SeekFrom::Start(middle))?;
        let mut probe = vec![0; 64 << 10];
        let n = read_some(&mut f, &mut probe)?;
        if let Some(i) = probe[..n].iter().position(|&b| b == b'\n') {
            half = middle + i as u64 + 1;
        }
    }
    f.seek(SeekFrom::Start(body_start))?;
    let mut second = fs::File::open(file)?;
    second.seek(SeekFrom::Start(half))?;
    let first_length = (half - body_start) as usize;
    let parts = parse_parts(
        &header,
        (f.take(first_length as u64), first_length),
        second,
        body_length,
    )?;
    Ok(frames_from(path, nodes, parts))
}

/// Reads into `buf` until it is full or the input ends: the bytes read.
fn read_some(source: &mut impl Read, buf: &mut [u8]) -> io::Result<usize> {
    let mut n = 0;
    while n < buf.len() {
        match source.read(&mut buf[n..]) {
            Ok(0) => break,
            Ok(k) => n += k,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(n)
}

/// What `read_to_string` says of a file that is not UTF-8.
fn not_utf8() -> io::Error {
    io::Error::new(
        io::ErrorKind::InvalidData,
        "stream did not contain valid UTF-8",
    )
}

/// Files larger than this are read in two halves at once.
const SPLIT: usize = 1 << 20;

/// The two parts of `frames.csv`, parsed.
type Parts = (Result<Part, PartError>, Result<Part, PartError>);

/// The rows of `frames.csv` after its header, in two parts (the first
/// `first.1` bytes long) parsed at once, the first on a second thread.
/// `room`: the length of both, to size the vectors for the whole.
fn parse_parts(
    header: &[&str],
    first: (impl Read + Send, usize),
    second: impl Read,
    room: usize,
) -> io::Result<Parts> {
    let (a, b) = std::thread::scope(|scope| {
        let a = scope.spawn(|| parse_part(header, first.0, room));
        let b = parse_part(header, second, room - first.1);
        (a.join(), b)
    });
    let a = a.unwrap_or_else(|panic| std::panic::resume_unwind(panic));
    // A read error in either part comes before any row's.
    for part in [&a, &b] {
        if let Err(PartError::Read(e)) = part {
            return Err(io::Error::new(e.kind(), e.to_string()));
        }
    }
    Ok((a, b))
}

/// The table of `frames.csv` from its two parts, or the first error in it.
fn frames_from(path: &str, nodes: usize, (a, b): Parts) -> Result<Table, PlotError> {
    let row_error = |first: usize, e: PartError| match e {
        PartError::Row { line, detail } => {
            input_error(path, format!("line {}{detail}", first + line))
        }
        PartError::Read(e) => input_error(path, format!("cannot read it: {e}")),
    };
    let mut a = a.map_err(|e| row_error(2, e))?;
    let b = b.map_err(|e| row_error(2 + a.lines, e))?;
    a.t.extend_from_slice(&b.t);
    a.positions.extend_from_slice(&b.positions);
    if a.t.is_empty() {
        return Err(input_error(path, "has no data rows"));
    }
    check_times(path, &a.t)?;
    Ok((a.t, nodes, a.positions))
}

/// Rows parsed from a part of `frames.csv`.
struct Part {
    t: Vec<f64>,
    positions: Vec<f64>,
    /// The lines of the part (blank ones too).
    lines: usize,
}

/// Why a part of `frames.csv` could not be parsed.
enum PartError {
    /// It cannot be read, or is not UTF-8.
    Read(io::Error),
    /// Its line `line` (from 0) is wrong: `detail` follows `line N`.
    Row { line: usize, detail: String },
}

impl From<io::Error> for PartError {
    fn from(e: io::Error) -> PartError {
        PartError::Read(e)
    }
}

/// Parses the rows of `source`, which starts at the start of a line, a
/// piece at a time; `room`: about how many bytes of rows the vectors are
/// for. An empty `header` only checks that it is UTF-8. After a bad row
/// the rest is still read: a read error comes first.
fn parse_part(header: &[&str], mut source: impl Read, room: usize) -> Result<Part, PartError> {
    const PIECE: usize = 256 << 10;
    let width = header.len().max(1);
    let mut part = Part {
        t: Vec::with_capacity(room / (width * 16) + 1),
        positions: Vec::with_capacity(room / 16),
        lines: 0,
    };
    let mut failed = None;
    let mut row = Vec::with_capacity(width);
    let mut buf = Vec::with_capacity(PIECE + (8 << 10));
    loop {
        let from = buf.len();
        buf.resize(from + PIECE, 0);
        let n = read_some(&mut source, &mut buf[from..])?;
        buf.truncate(from + n);
        let end = n == 0;
        // The whole lines read so far (all of it at the end).
        let whole = if end {
            buf.len()
        } else {
            match buf.iter().rposition(|&b| b == b'\n') {
                Some(i) => i + 1,
                None => continue,
            }
        };
        let text = std::str::from_utf8(&buf[..whole]).map_err(|_| not_utf8())?;
        if failed.is_none() && !header.is_empty() {
            for line in text.lines() {
                let line_no = part.lines;
                part.lines += 1;
                let line = line.trim_end_matches('\r');
                if line.trim().is_empty() {
                    continue;
                }
                row.clear();
                if let Err(detail) = parse_row(header, line, &mut row) {
                    failed = Some(PartError::Row {
                        line: line_no,
                        detail,
                    });
                    break;
                }
                part.t.push(row[0]);
                part.positions.extend_from_slice(&row[1..]);
            }
        }
        buf.drain(..whole);
        if end {
            break;
        }
    }
    match failed {
        Some(e) => Err(e),
        None => Ok(part),
    }
}

fn parse_series(path: &str, text: &str) -> Result<Series, PlotError> {
    let (header_line, body) = split_header(text);
    let header: Vec<&str> = header_line.split(',').map(str::trim).collect();
    if header.first() != Some(&files::series::T) || header.iter().any(|h| h.is_empty()) {
        return Err(input_error(
            path,
            "line 1: the header must start with `t` and name every column",
        ));
    }
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); header.len()];
    let mut row = Vec::with_capacity(header.len());
    for (line_no, line) in numbered_lines(body, 2) {
        row.clear();
        parse_row(&header, line, &mut row)
            .map_err(|detail| input_error(path, format!("line {line_no}{detail}")))?;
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
    fn commas_are_found_at_every_offset() {
        for len in 0..40 {
            for at in 0..=len {
                let mut bytes = vec![b'7'; len];
                if at < len {
                    bytes[at] = b',';
                }
                for start in 0..=at.min(len) {
                    assert_eq!(comma(&bytes, start), at, "{len} {at} {start}");
                }
            }
        }
        // Bytes next to a comma's value (0x2b, 0x2d) and high bytes are not commas.
        assert_eq!(comma(b"+-\xff\x80+-.-0,1", 0), 9);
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
