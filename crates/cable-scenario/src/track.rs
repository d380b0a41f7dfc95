//! `platform.track`: a CSV file of the hang-off's path in space, `t,x,y,z`
//! (s, m, world frame, `z` up), read into the runtime's [`Track`] (a natural
//! cubic spline through its rows). Every error names the file and the row.

use std::io::Read;
use std::path::{Path, PathBuf};

use cable_runtime::model::params::{Track, TrackError};

use crate::schema::Scenario;
use crate::span::clip;

/// The largest track file, bytes (64 MiB).
pub const MAX_TRACK_BYTES: u64 = 64 << 20;

/// The most rows a track may have.
pub const MAX_TRACK_ROWS: usize = 1_000_000;

/// The header a track file starts with.
pub const TRACK_HEADER: &str = "t,x,y,z";

impl Scenario {
    /// Where `platform.track` is read from: relative to
    /// [`Scenario::source_dir`] (the scenario file's directory), else as
    /// written. `None` without a track.
    pub fn track_path(&self) -> Option<PathBuf> {
        let track = Path::new(self.platform.track.as_ref()?);
        Some(match &self.source_dir {
            Some(dir) => dir.join(track),
            None => track.to_path_buf(),
        })
    }

    /// The track file read and splined, `None` without a track; the error
    /// names the file and, for a bad row, the row.
    pub fn read_track(&self) -> Result<Option<Track>, String> {
        match self.track_path() {
            Some(path) => read_track(&path).map(Some),
            None => Ok(None),
        }
    }
}

/// The longest path an error message shows whole, in characters.
const MAX_PATH_SHOWN: usize = 240;

/// `path` as an error message shows it: whole unless it is very long.
pub(crate) fn shown(path: &Path) -> String {
    let text = path.display().to_string();
    match text.char_indices().nth(MAX_PATH_SHOWN) {
        None => text,
        Some((end, _)) => format!("{}… ({} characters)", &text[..end], text.chars().count()),
    }
}

/// A track file read and splined.
pub fn read_track(path: &Path) -> Result<Track, String> {
    let file = shown(path);
    let meta = std::fs::metadata(path).map_err(|e| format!("{file}: cannot read the file: {e}"))?;
    if !meta.is_file() {
        return Err(format!("{file}: not a regular file"));
    }
    if meta.len() > MAX_TRACK_BYTES {
        return Err(too_large(&file, meta.len()));
    }
    let mut text = String::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(MAX_TRACK_BYTES + 1).read_to_string(&mut text))
        .map_err(|e| format!("{file}: cannot read the file: {e}"))?;
    if text.len() as u64 > MAX_TRACK_BYTES {
        return Err(too_large(&file, text.len() as u64));
    }
    parse_track(&text, &file)
}

fn too_large(file: &str, bytes: u64) -> String {
    format!("{file}: {bytes} bytes, more than the {MAX_TRACK_BYTES} a track file may have")
}

/// A track from the text of its file (`file` names it in errors): the
/// header `t,x,y,z`, then one row of four numbers a line; blank lines are
/// skipped.
pub fn parse_track(text: &str, file: &str) -> Result<Track, String> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim_start_matches('\u{feff}').trim()))
        .filter(|(_, l)| !l.is_empty());
    let Some((line, header)) = lines.next() else {
        return Err(format!(
            "{file}: empty: it needs the header `{TRACK_HEADER}` and at least 2 rows"
        ));
    };
    let columns: Vec<&str> = header.split(',').map(str::trim).collect();
    if columns != ["t", "x", "y", "z"] {
        return Err(format!(
            "{file}, line {line}: the header must be `{TRACK_HEADER}`, got `{}`",
            clip(header)
        ));
    }
    let mut times = Vec::new();
    let mut points = Vec::new();
    let mut line_of = Vec::new();
    for (row, (line, text)) in lines.enumerate() {
        let row = row + 1;
        let at = format!("{file}, row {row} (line {line})");
        if row > MAX_TRACK_ROWS {
            return Err(format!(
                "{at}: more than the {MAX_TRACK_ROWS} rows a track may have"
            ));
        }
        let fields: Vec<&str> = text.split(',').map(str::trim).collect();
        if fields.len() != 4 {
            return Err(format!(
                "{at}: {} values, `{}`; a row is four numbers, {TRACK_HEADER}",
                fields.len(),
                clip(text)
            ));
        }
        let mut v = [0.0; 4];
        for ((slot, field), column) in v.iter_mut().zip(&fields).zip(["t", "x", "y", "z"]) {
            *slot = field
                .parse::<f64>()
                .map_err(|_| format!("{at}: {column} = `{}` is not a number", clip(field)))?;
            if !slot.is_finite() {
                return Err(format!("{at}: {column} = {slot} is not a finite number"));
            }
        }
        times.push(v[0]);
        points.push([v[1], v[2], v[3]]);
        line_of.push(line);
    }
    Track::new(times, points).map_err(|e| match e {
        TrackError::TooShort(n) => format!("{file}: a track needs at least 2 rows, found {n}"),
        TrackError::NotFinite { row, column, value } => format!(
            "{file}, row {row} (line {}): {column} = {value} is not a finite number",
            line_of[row - 1]
        ),
        TrackError::Unsorted { row, t, previous } => format!(
            "{file}, row {row} (line {}): t = {t} does not come after the previous row's \
             t = {previous}; the times must increase",
            line_of[row - 1]
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_good_track_reads_and_bad_ones_name_the_row() {
        let good = "\u{feff}t, x, y, z\r\n0,0,0,0\r\n\r\n1,1,0.5,-0.2\r\n2,2,1,0\r\n";
        let track = parse_track(good, "t.csv").unwrap();
        assert_eq!(track.span(), (0.0, 2.0));
        for (text, wanted) in [
            ("", "t.csv: empty"),
            (
                "t,x,y\n0,0,0\n",
                "t.csv, line 1: the header must be `t,x,y,z`",
            ),
            ("t,x,y,z\n0,0,0,0\n", "at least 2 rows, found 1"),
            (
                "t,x,y,z\n0,0,0,0\n1,0,0\n",
                "t.csv, row 2 (line 3): 3 values",
            ),
            (
                "t,x,y,z\n0,0,0,0\n1,a,0,0\n",
                "row 2 (line 3): x = `a` is not a number",
            ),
            (
                "t,x,y,z\n0,0,0,0\n\n1,0,nan,0\n",
                "row 2 (line 4): y = NaN is not a finite",
            ),
            (
                "t,x,y,z\n0,0,0,0\n1,0,0,inf\n",
                "row 2 (line 3): z = inf is not a finite",
            ),
            (
                "t,x,y,z\n0,0,0,0\n1,0,0,0\n1,0,0,0\n",
                "row 3 (line 4): t = 1 does not come",
            ),
        ] {
            let e = parse_track(text, "t.csv").unwrap_err();
            assert!(e.contains(wanted), "{text:?}: {e}");
        }
    }

    #[test]
    fn a_missing_file_or_a_device_is_refused() {
        let e = read_track(Path::new("/no/such/track.csv")).unwrap_err();
        assert!(
            e.starts_with("/no/such/track.csv: cannot read the file"),
            "{e}"
        );
        #[cfg(unix)]
        {
            let e = read_track(Path::new("/dev/zero")).unwrap_err();
            assert_eq!(e, "/dev/zero: not a regular file");
        }
    }
}
