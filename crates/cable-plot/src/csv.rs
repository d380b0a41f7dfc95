//! Reading the CSV files of a run: rows of numbers, each checked as it is
//! parsed (a number, finite, within [`MAX_MAGNITUDE`]), `frames.csv` in
//! pieces and in two halves at once.

use std::fs;
use std::io::{self, Read, Seek, SeekFrom};
use std::path::Path;

use crate::PlotError;

use cable_scenario::output as files;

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

/// The largest magnitude of a number the pictures take (metres, seconds,
/// joules, newtons). Within it every range, span and sum drawn is finite
/// and wide enough to tell its ends apart, and millimetres fit the viewer's
/// integers; beyond it a number is not a cable's.
pub const MAX_MAGNITUDE: f64 = 1e12;

/// What follows a number beyond [`MAX_MAGNITUDE`] in an error.
pub const BEYOND_LIMIT: &str = "is beyond ±1e12, too large to draw";

/// Whether `v` is a number within [`MAX_MAGNITUDE`] (NaN is not).
pub fn within_limit(v: f64) -> bool {
    v.abs() <= MAX_MAGNITUDE
}

pub fn input_error(path: &str, message: impl Into<String>) -> PlotError {
    PlotError::Input {
        path: path.to_string(),
        message: message.into(),
    }
}

/// `frames.csv` read: the times, the nodes a row, the positions.
pub type Table = (Vec<f64>, usize, Vec<f64>);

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

pub fn check_times(path: &str, t: &[f64]) -> Result<(), PlotError> {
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
/// nodes, if they are `t,x0,z0,...,xn,zn` (a planar run) or
/// `t,x0,y0,z0,...,xn,yn,zn` (a 3D run).
fn frames_header<'a>(path: &str, line: &'a str) -> Result<(Vec<&'a str>, usize), PlotError> {
    let header: Vec<&str> = line.split(',').map(str::trim).collect();
    let node_is = |k: usize, dimensions: usize| {
        let names = &header[1 + dimensions * k..1 + dimensions * (k + 1)];
        if dimensions == 2 {
            files::node_columns(k) == names
        } else {
            files::node_columns_3d(k) == names
        }
    };
    for dimensions in [2, 3] {
        let nodes = header.len().saturating_sub(1) / dimensions;
        if header.first() == Some(&files::series::T)
            && nodes >= 2
            && header.len() == 1 + dimensions * nodes
            && (0..nodes).all(|k| node_is(k, dimensions))
        {
            return Ok((header, nodes));
        }
    }
    Err(input_error(
        path,
        "line 1: the header must be `t,x0,z0,x1,z1,...,xn,zn` (a planar run) or \
         `t,x0,y0,z0,x1,y1,z1,...,xn,yn,zn` (a 3D run) with n >= 1",
    ))
}

/// `frames.csv` from its text.
pub fn parse_frames(path: &str, text: &str) -> Result<Table, PlotError> {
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
pub fn read_frames(path: &str, file: &Path) -> io::Result<Result<Table, PlotError>> {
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

pub fn parse_series(path: &str, text: &str) -> Result<Series, PlotError> {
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
}
