//! `cable accel`: the accelerations `q̈` of Eq. 9 at states read from a CSV file.
//!
//! The whole input is read, checked and evaluated before anything is written,
//! so a bad row leaves no partial output behind: nothing on stdout, and no
//! `--out` file (that one is written beside its target and renamed into place,
//! see [`crate::output`], and only ever replaces a regular file).

use std::fmt::Write as _;
use std::fs;
use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};

use cable_runtime::{CableModel, CableParams, End, ParamError};
use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use clap::{Arg, ArgAction, ArgMatches, Command};

/// The subcommand's name.
pub const NAME: &str = "accel";

/// The most links `--links` accepts: the runtime's one limit.
pub use cable_runtime::model::params::MAX_LINKS;

/// The clap definition of `cable accel`.
pub fn command() -> Command {
    Command::new(NAME)
        .about("Accelerations of Eq. 9 at states read from a CSV file")
        .long_about(format!(
            "Computes the accelerations (ÿ, θ̈_1..θ̈_n) of Eq. 9 at t = 0, with the \
             paper's parameters for n links and the given end, at every state of a \
             CSV file.\n\n\
             INPUT: a CSV file with a header row naming the columns. It needs \
             y, th1..thN, yd, thd1..thdN (y in m, positive down; angles in rad; \
             rates per s), in any order; any other columns (n, end, ydd, set, ...) \
             are ignored. Fields are separated by commas; blank lines are skipped. \
             The files in tests/data/reference/acc_*.csv have this format.\n\n\
             MODEL: the compiled-in generated model when one matches ({COMPILED}), \
             otherwise the dynamic model for any n.\n\n\
             OUTPUT: a header `ydd,thdd1..thddN`, then one row per state, in the \
             order of the input, each number in the shortest form that reads back \
             to the same f64. Nothing is written unless every row is good.\n\n\
             ERRORS: exit code 2, with a message naming the file, the data row \
             (1-based, blank lines not counted), the file line and the column, for \
             a missing column, a row with too few or too many fields, a value that \
             is not a number or not finite, and an empty file; also for an --out \
             that is not a regular file (a directory, a device, a symbolic link), \
             which is never replaced. Exit code 1 when the output cannot be written; \
             130, 143, 129 when interrupted by SIGINT, SIGTERM, SIGHUP (nothing left \
             behind).",
            COMPILED = crate::models::COMPILED
        ))
        .after_help(
            "Example:\n  cable accel --links 2 --end free \
             --states tests/data/reference/acc_free_n2.csv --out qdd.csv",
        )
        .arg(
            Arg::new("links")
                .long("links")
                .short('n')
                .value_name("N")
                .required(true)
                .value_parser(parse_links)
                .help(format!("Number of links n, 1 to {MAX_LINKS}")),
        )
        .arg(
            Arg::new("end")
                .long("end")
                .value_name("END")
                .required(true)
                .value_parser(
                    PossibleValuesParser::new([
                        PossibleValue::new("free").help("a free 60 kg steel terminal mass"),
                        PossibleValue::new("fixed")
                            .help("held at the ground by an 8e8 kg neutrally buoyant anchor"),
                    ])
                    .try_map(|s| s.parse::<End>()),
                )
                .help("How the far end of the cable is held"),
        )
        .arg(
            Arg::new("dimensions")
                .long("dimensions")
                .value_name("D")
                .default_value("2")
                .value_parser(clap::value_parser!(u8).range(2..=3))
                .help(
                    "3: the cable in space. States are then px,py,pz (the hang-off, m), \
                     e1x,e1y,e1z..enx,eny,enz (unit link directions), and their rates \
                     pxd..enzd; the output is pxdd..enzdd",
                ),
        )
        .arg(
            Arg::new("states")
                .long("states")
                .value_name("FILE.csv")
                .required(true)
                .value_parser(clap::value_parser!(PathBuf))
                .help("CSV file of states: columns y, th1..thN, yd, thd1..thdN (`-` for stdin)"),
        )
        .arg(
            Arg::new("out")
                .long("out")
                .short('o')
                .value_name("FILE")
                .value_parser(clap::value_parser!(PathBuf))
                .help("Write the accelerations here instead of stdout (a regular file, replaced whole, never half-written)"),
        )
        .arg(
            Arg::new("verbose")
                .long("verbose")
                .short('v')
                .action(ArgAction::SetTrue)
                .help("Report the model used and the number of states on stderr"),
        )
}

/// `--links`: a whole number from 1 to [`MAX_LINKS`].
fn parse_links(s: &str) -> Result<usize, String> {
    let n: usize = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a whole number of links"))?;
    match n {
        0 => Err("a cable needs at least one link, got 0".to_owned()),
        n if n > MAX_LINKS => Err(format!("at most {MAX_LINKS} links are supported, got {n}")),
        n => Ok(n),
    }
}

/// Where a bad value sits: the file, its 1-based data row and file line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct At {
    /// The file as given on the command line (`<stdin>` for `-`).
    pub file: String,
    /// 1-based data row: the header and blank lines are not counted.
    pub row: usize,
    /// 1-based line of the file.
    pub line: usize,
}

impl std::fmt::Display for At {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}: data row {} (line {})",
            self.file, self.row, self.line
        )
    }
}

/// Everything that can go wrong in `cable accel`.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Arguments that clap should have rejected already.
    #[error("{0}")]
    Usage(&'static str),
    /// The states file cannot be opened or read.
    #[error("{file}: cannot read the states file: {cause}")]
    Read {
        /// The file.
        file: String,
        /// Why (not a `source`: the message already says it).
        cause: io::Error,
    },
    /// A line is not valid UTF-8.
    #[error("{file}: line {line} is not valid UTF-8 text")]
    NotUtf8 {
        /// The file.
        file: String,
        /// 1-based line.
        line: usize,
    },
    /// Nothing but blank lines.
    #[error("{file}: the file is empty: expected a header row naming the columns {columns}")]
    Empty {
        /// The file.
        file: String,
        /// The columns needed ([`columns_needed`]).
        columns: String,
    },
    /// The first line holds numbers, not column names.
    #[error(
        "{file}: line {line}: missing header row: the first line holds numbers, \
         but it must name the columns ({columns})"
    )]
    NoHeader {
        /// The file.
        file: String,
        /// 1-based line of the would-be header.
        line: usize,
        /// The columns needed ([`columns_needed`]).
        columns: String,
    },
    /// A needed column is not in the header.
    #[error("{file}: line {line} (header): missing column `{column}` ({given} needs {columns})")]
    MissingColumn {
        /// The file.
        file: String,
        /// 1-based line of the header.
        line: usize,
        /// The column's name.
        column: String,
        /// The options that set the columns: `--links N`, with `--dimensions 3`.
        given: String,
        /// The columns needed ([`columns_needed`]).
        columns: String,
    },
    /// A needed column is named twice.
    #[error(
        "{file}: line {line} (header): column `{column}` appears twice (fields {first} and {second})"
    )]
    DuplicateColumn {
        /// The file.
        file: String,
        /// 1-based line of the header.
        line: usize,
        /// The column's name.
        column: String,
        /// 1-based field of its first occurrence.
        first: usize,
        /// 1-based field of its second occurrence.
        second: usize,
    },
    /// A data row ends before the header does.
    #[error(
        "{at}, column `{column}`: too few fields: the row has {found}, \
         but the header has {expected}"
    )]
    TooFewFields {
        /// Where.
        at: At,
        /// The first column the row lacks.
        column: String,
        /// Fields in the row.
        found: usize,
        /// Fields in the header.
        expected: usize,
    },
    /// A data row goes on after the header ends.
    #[error("{at}: too many fields: the row has {found}, but the header has {expected}")]
    TooManyFields {
        /// Where.
        at: At,
        /// Fields in the row.
        found: usize,
        /// Fields in the header.
        expected: usize,
    },
    /// A value that does not parse as a number.
    #[error("{at}, column `{column}`: {} is not a number", quoted(.value))]
    NotANumber {
        /// Where.
        at: At,
        /// The column's name.
        column: String,
        /// The field as written.
        value: String,
    },
    /// A number that is infinite or NaN.
    #[error("{at}, column `{column}`: {} is not a finite number", quoted(.value))]
    NotFinite {
        /// Where.
        at: At,
        /// The column's name.
        column: String,
        /// The field as written.
        value: String,
    },
    /// The model gives an infinite or NaN acceleration at a state (huge inputs).
    #[error("{at}: the acceleration `{column}` is not finite at this state ({value})")]
    ResultNotFinite {
        /// Where.
        at: At,
        /// The output column.
        column: String,
        /// The value computed.
        value: f64,
    },
    /// The paper's parameters rejected by a model (a bug, not bad input).
    #[error("cannot build the model: {0}")]
    Model(#[from] ParamError),
    /// `--out` is not a file that may be replaced (exit 2), or cannot be written (exit 1).
    #[error(transparent)]
    Target(#[from] crate::output::Error),
    /// The output cannot be written.
    #[error("{file}: cannot write the output: {cause}")]
    Write {
        /// The output file (`<stdout>` for stdout).
        file: String,
        /// Why (not a `source`: the message already says it).
        cause: io::Error,
    },
}

impl Error {
    /// 2 for bad input, 1 for output that cannot be written or an internal error.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Write { .. } | Error::Model(_) => 1,
            Error::Target(e) => e.exit_code(),
            _ => 2,
        }
    }
}

/// A field value for a message: quoted and escaped, long ones shortened.
fn quoted(value: &str) -> String {
    const MAX: usize = 40;
    if value.chars().count() <= MAX {
        format!("{value:?}")
    } else {
        let head: String = value.chars().take(MAX).collect();
        format!("{head:?}… ({} characters)", value.chars().count())
    }
}

/// Runs `cable accel` with parsed arguments.
pub fn run(m: &ArgMatches) -> Result<(), Error> {
    let (Some(&links), Some(&end), Some(states)) = (
        m.get_one::<usize>("links"),
        m.get_one::<End>("end"),
        m.get_one::<PathBuf>("states"),
    ) else {
        // clap enforces `required(true)`; this only keeps the code panic-free.
        return Err(Error::Usage(
            "`cable accel` needs --links, --end and --states; see `cable accel --help`",
        ));
    };
    let out = m.get_one::<PathBuf>("out");
    if let Some(out) = out
        && states.as_os_str() != "-"
        && let (Ok(a), Ok(b)) = (fs::canonicalize(out), fs::canonicalize(states))
        && a == b
    {
        return Err(Error::Usage(
            "--out names the --states file, which the accelerations would replace; \
             choose another --out",
        ));
    }

    let dims = m.get_one::<u8>("dimensions").copied().unwrap_or(2);
    let (name, text) = read_states(states)?;
    let table = Table::parse(&name, &text, links, dims)?;
    let params = CableParams::paper(links, end);
    let model = if dims == 3 {
        Model::spatial(&params)?
    } else {
        Model::for_params(&params)?
    };
    let csv = evaluate(&model, &table)?;
    if m.get_flag("verbose") {
        eprintln!(
            "cable accel: {} states from {}, {} links, {end} end, model {}",
            table.states.len(),
            table.file,
            links,
            model.name()
        );
    }
    match out {
        Some(path) if path.as_os_str() != "-" => write_atomically(path, csv.as_bytes()),
        _ => write_stdout(csv.as_bytes()),
    }
}

/// The model that `cable accel` evaluates: the CLI's choice (the compiled-in
/// generated model where one fits, else `DynamicCable`), and its name.
pub struct Model {
    model: Chain,
    info: crate::models::ModelInfo,
}

/// A planar model or one in space.
enum Chain {
    Planar(Box<dyn CableModel>),
    Spatial(Box<dyn cable_runtime::space::SpatialCable>),
}

impl std::fmt::Debug for Model {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Model")
            .field("info", &self.info)
            .finish_non_exhaustive()
    }
}

impl Model {
    /// A compiled-in generated model when one fits, else [`DynamicCable`](cable_runtime::DynamicCable).
    pub fn for_params(params: &CableParams) -> Result<Self, Error> {
        let (model, info) = crate::models::best(params)?;
        Ok(Model {
            model: Chain::Planar(model),
            info,
        })
    }

    /// The compiled-in generated 3D model when one fits, else `DynamicCable3`.
    pub fn spatial(params: &CableParams) -> Result<Self, Error> {
        let (model, info) = crate::models::best_3d(params)?;
        Ok(Model {
            model: Chain::Spatial(model),
            info,
        })
    }

    /// 2 or 3.
    pub fn dimensions(&self) -> u8 {
        match self.model {
            Chain::Planar(_) => 2,
            Chain::Spatial(_) => 3,
        }
    }

    /// The model's type name.
    pub fn name(&self) -> &'static str {
        self.info.name
    }

    /// Number of links `n`.
    pub fn links(&self) -> usize {
        match &self.model {
            Chain::Planar(m) => m.links(),
            Chain::Spatial(m) => m.links(),
        }
    }

    /// `q̈` at time `t`.
    pub fn accelerations(&self, t: f64, q: &[f64], qd: &[f64], qdd: &mut [f64]) {
        match &self.model {
            Chain::Planar(m) => m.accelerations(t, q, qd, qdd),
            Chain::Spatial(m) => m.accelerations(t, q, qd, qdd),
        }
    }
}

/// Reads the whole states file (`-`: stdin); returns its display name and text.
fn read_states(path: &Path) -> Result<(String, String), Error> {
    let stdin = path.as_os_str() == "-";
    let name = if stdin {
        "<stdin>".to_owned()
    } else {
        path.display().to_string()
    };
    let mut bytes = Vec::new();
    let read = if stdin {
        io::stdin().lock().read_to_end(&mut bytes).map(|_| ())
    } else {
        fs::File::open(path).and_then(|mut f| f.read_to_end(&mut bytes).map(|_| ()))
    };
    if let Err(cause) = read {
        return Err(Error::Read { file: name, cause });
    }
    match String::from_utf8(bytes) {
        Ok(text) => Ok((name, text)),
        Err(e) => {
            let good = &e.as_bytes()[..e.utf8_error().valid_up_to()];
            let line = 1 + good.iter().filter(|&&b| b == b'\n').count();
            Err(Error::NotUtf8 { file: name, line })
        }
    }
}

/// One data row, already converted: `q = (y, θ_1..θ_n)`, `q̇` likewise.
#[derive(Debug, Clone, PartialEq)]
struct State {
    line: usize,
    q: Vec<f64>,
    qd: Vec<f64>,
}

/// The states of a file, checked.
#[derive(Debug, Clone, PartialEq)]
struct Table {
    file: String,
    states: Vec<State>,
}

/// `y, th1..thn`, then `yd, thd1..thdn`; in 3D `px, py, pz, e1x, …, enz`
/// and the same with `d` appended.
fn state_columns(n: usize, dims: u8) -> (Vec<String>, Vec<String>) {
    if dims == 3 {
        let q: Vec<String> = ["px", "py", "pz"]
            .iter()
            .map(|c| c.to_string())
            .chain((1..=n).flat_map(|i| ["x", "y", "z"].map(|a| format!("e{i}{a}"))))
            .collect();
        let qd = q.iter().map(|c| format!("{c}d")).collect();
        return (q, qd);
    }
    let q = std::iter::once("y".to_owned())
        .chain((1..=n).map(|i| format!("th{i}")))
        .collect();
    let qd = std::iter::once("yd".to_owned())
        .chain((1..=n).map(|i| format!("thd{i}")))
        .collect();
    (q, qd)
}

/// The columns a state needs, for messages: `y, th1..thN, yd, thd1..thdN`,
/// in 3D `px, py, pz, e1x, e1y, e1z..eNx, eNy, eNz` and the same with `d`.
fn columns_needed(n: usize, dims: u8) -> String {
    if dims == 3 {
        let q = |d: &str| {
            let first = format!("px{d}, py{d}, pz{d}, e1x{d}, e1y{d}, e1z{d}");
            if n == 1 {
                first
            } else {
                format!("{first}..e{n}x{d}, e{n}y{d}, e{n}z{d}")
            }
        };
        return format!("{}, {}", q(""), q("d"));
    }
    format!("y, th1..th{n}, yd, thd1..thd{n}")
}

/// The fields of one CSV line: split at commas, trimmed, surrounding double
/// quotes removed (quoted commas are not supported: the data are numbers).
fn fields(line: &str) -> Vec<&str> {
    line.split(',')
        .map(|f| {
            let f = f.trim();
            f.strip_prefix('"')
                .and_then(|f| f.strip_suffix('"'))
                .unwrap_or(f)
        })
        .collect()
}

impl Table {
    /// Parses and checks every row for `n` links.
    fn parse(file: &str, text: &str, n: usize, dims: u8) -> Result<Self, Error> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l))
            .filter(|(_, l)| !l.trim().is_empty());
        let Some((header_line, header)) = lines.next() else {
            return Err(Error::Empty {
                file: file.to_owned(),
                columns: columns_needed(n, dims),
            });
        };
        let names = fields(header);
        let (q_names, qd_names) = state_columns(n, dims);
        // Numbers and not one known column name: a data row where the header belongs.
        let known = |f: &&str| q_names.iter().chain(&qd_names).any(|c| c == f);
        if !names.iter().any(known) && names.iter().any(|f| f.parse::<f64>().is_ok()) {
            return Err(Error::NoHeader {
                file: file.to_owned(),
                line: header_line,
                columns: columns_needed(n, dims),
            });
        }
        let index = |column: &String| -> Result<usize, Error> {
            let mut at = names
                .iter()
                .enumerate()
                .filter(|(_, f)| **f == column.as_str());
            match (at.next(), at.next()) {
                (Some((i, _)), None) => Ok(i),
                (Some((i, _)), Some((j, _))) => Err(Error::DuplicateColumn {
                    file: file.to_owned(),
                    line: header_line,
                    column: column.clone(),
                    first: i + 1,
                    second: j + 1,
                }),
                (None, _) => Err(Error::MissingColumn {
                    file: file.to_owned(),
                    line: header_line,
                    column: column.clone(),
                    given: if dims == 3 {
                        format!("--links {n} --dimensions 3")
                    } else {
                        format!("--links {n}")
                    },
                    columns: columns_needed(n, dims),
                }),
            }
        };
        let q_at = q_names.iter().map(index).collect::<Result<Vec<_>, _>>()?;
        let qd_at = qd_names.iter().map(index).collect::<Result<Vec<_>, _>>()?;
        if dims == 2 {
            warn_about_extra_links(file, &names, n);
        }

        let mut states = Vec::new();
        for (row, (line, text)) in lines.enumerate() {
            let at = || At {
                file: file.to_owned(),
                row: row + 1,
                line,
            };
            let values = fields(text);
            if values.len() < names.len() {
                return Err(Error::TooFewFields {
                    at: at(),
                    column: names[values.len()].to_owned(),
                    found: values.len(),
                    expected: names.len(),
                });
            }
            if values.len() > names.len() {
                return Err(Error::TooManyFields {
                    at: at(),
                    found: values.len(),
                    expected: names.len(),
                });
            }
            let get = |i: usize| -> Result<f64, Error> {
                let (column, value) = (names[i].to_owned(), values[i].to_owned());
                match value.parse::<f64>() {
                    Ok(v) if v.is_finite() => Ok(v),
                    Ok(_) => Err(Error::NotFinite {
                        at: at(),
                        column,
                        value,
                    }),
                    Err(_) => Err(Error::NotANumber {
                        at: at(),
                        column,
                        value,
                    }),
                }
            };
            states.push(State {
                line,
                q: q_at.iter().map(|&i| get(i)).collect::<Result<_, _>>()?,
                qd: qd_at.iter().map(|&i| get(i)).collect::<Result<_, _>>()?,
            });
        }
        Ok(Table {
            file: file.to_owned(),
            states,
        })
    }
}

/// A column `th{n+1}` or `thd{n+1}` hints that `--links` is smaller than the file's `n`.
fn warn_about_extra_links(file: &str, names: &[&str], n: usize) {
    let extra = [format!("th{}", n + 1), format!("thd{}", n + 1)];
    if let Some(name) = names.iter().find(|f| extra.iter().any(|e| e == *f)) {
        eprintln!(
            "warning: {file}: the file has a column `{name}`, but --links is {n}: \
             only th1..th{n} and thd1..thd{n} are used"
        );
    }
}

/// The output CSV: header, then `q̈` for every state.
fn evaluate(model: &Model, table: &Table) -> Result<String, Error> {
    let n = model.links();
    let (mut q_names, _) = state_columns(n, model.dimensions());
    for name in &mut q_names {
        *name = if model.dimensions() == 3 {
            format!("{name}dd")
        } else if name == "y" {
            "ydd".to_owned()
        } else {
            name.replacen("th", "thdd", 1)
        };
    }
    let mut out = q_names.join(",");
    out.push('\n');
    let mut qdd = vec![0.0; q_names.len()];
    for (row, state) in table.states.iter().enumerate() {
        model.accelerations(0.0, &state.q, &state.qd, &mut qdd);
        for (k, &v) in qdd.iter().enumerate() {
            if !v.is_finite() {
                return Err(Error::ResultNotFinite {
                    at: At {
                        file: table.file.clone(),
                        row: row + 1,
                        line: state.line,
                    },
                    column: q_names[k].clone(),
                    value: v,
                });
            }
            if k > 0 {
                out.push(',');
            }
            push_f64(&mut out, v);
        }
        out.push('\n');
    }
    Ok(out)
}

/// Appends `v` in the shortest form that parses back to the same bits:
/// plain decimals for ordinary magnitudes, `1.5e-7` style otherwise.
fn push_f64(out: &mut String, v: f64) {
    let a = v.abs();
    // Writing to a `String` cannot fail.
    let _ = if a == 0.0 || (1e-5..1e16).contains(&a) {
        write!(out, "{v}")
    } else {
        write!(out, "{v:e}")
    };
}

/// Writes to stdout; a reader that closed the pipe early is not an error.
fn write_stdout(bytes: &[u8]) -> Result<(), Error> {
    let mut stdout = io::stdout().lock();
    match stdout.write_all(bytes).and_then(|()| stdout.flush()) {
        Err(e) if e.kind() != io::ErrorKind::BrokenPipe => Err(Error::Write {
            file: "<stdout>".to_owned(),
            cause: e,
        }),
        _ => Ok(()),
    }
}

/// Writes `path` whole or not at all: a file beside it, then a rename.
fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    let mut aside = crate::output::begin_file(path)?;
    aside
        .file()
        .write_all(bytes)
        .map_err(|cause| Error::Write {
            file: path.display().to_string(),
            cause,
        })?;
    aside.commit()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str, n: usize) -> Result<Table, Error> {
        Table::parse("s.csv", text, n, 2)
    }

    #[test]
    #[cfg(feature = "compiled-models")]
    fn generated_models_are_used_where_they_fit() {
        let name = |n, end| {
            Model::for_params(&CableParams::paper(n, end))
                .map(|m| m.name())
                .ok()
        };
        assert_eq!(name(60, End::Free), Some("Cable60"));
        assert_eq!(name(80, End::Fixed), Some("Cable80"));
        assert_eq!(name(60, End::Fixed), Some("Fixed60"));
        assert_eq!(name(61, End::Fixed), Some("DynamicCable"));
        assert_eq!(name(80, End::Free), Some("Free80"));
        assert_eq!(name(2, End::Free), Some("DynamicCable"));
    }

    #[test]
    fn columns_in_any_order_and_others_ignored() {
        let t = parse("\u{feff}set,thd1,th1,yd,y\r\n\r\nA,4,2,3,1\r\n", 1).ok();
        let want = State {
            line: 3,
            q: vec![1.0, 2.0],
            qd: vec![3.0, 4.0],
        };
        assert_eq!(t.map(|t| t.states), Some(vec![want]));
    }

    #[test]
    fn messages_name_file_row_line_and_column() {
        let e = |text: &str| {
            parse(text, 1)
                .err()
                .map(|e| e.to_string())
                .unwrap_or_default()
        };
        assert_eq!(
            e("y,th1,yd\n"),
            "s.csv: line 1 (header): missing column `thd1` \
             (--links 1 needs y, th1..th1, yd, thd1..thd1)"
        );
        assert_eq!(
            e("y,th1,yd,thd1\n1,2,3,4\n\n1,x y,3,4\n"),
            "s.csv: data row 2 (line 4), column `th1`: \"x y\" is not a number"
        );
        assert_eq!(
            e("y,th1,yd,thd1\n1,2,3,NaN\n"),
            "s.csv: data row 1 (line 2), column `thd1`: \"NaN\" is not a finite number"
        );
        assert_eq!(
            e("y,th1,yd,thd1\n1,2\n"),
            "s.csv: data row 1 (line 2), column `yd`: too few fields: \
             the row has 2, but the header has 4"
        );
        assert_eq!(
            e("y,th1,yd,thd1\n1,2,3,4,5\n"),
            "s.csv: data row 1 (line 2): too many fields: the row has 5, but the header has 4"
        );
        assert_eq!(
            e("y,th1,yd,thd1,th1\n"),
            "s.csv: line 1 (header): column `th1` appears twice (fields 2 and 5)"
        );
        assert!(e(" \n\n").starts_with("s.csv: the file is empty"));
        assert!(e("1,2,3,4\n").starts_with("s.csv: line 1: missing header row"));
        assert!(e("y,th1,yd,thd1\n1,,3,4\n").contains("column `th1`: \"\" is not a number"));
    }

    #[test]
    fn numbers_are_written_to_round_trip() {
        for v in [
            0.0,
            -0.0,
            1.0,
            -0.5133150073381187,
            0.1 + 0.2,
            1e-5,
            9.999999999999999e-6,
            1e16,
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
            -123456.789e-300,
        ] {
            let mut s = String::new();
            push_f64(&mut s, v);
            assert_eq!(s.parse::<f64>().map(f64::to_bits), Ok(v.to_bits()), "{s}");
        }
    }

    #[test]
    fn links_are_checked() {
        assert_eq!(parse_links("3"), Ok(3));
        assert!(parse_links("0").is_err_and(|e| e.contains("at least one link")));
        assert!(parse_links("x").is_err_and(|e| e.contains("not a whole number")));
        assert!(parse_links("-1").is_err());
        assert!(parse_links(&(MAX_LINKS + 1).to_string()).is_err());
    }
}
