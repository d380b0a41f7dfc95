//! `cable sweep`: a base scenario run for every combination of the values
//! given to some of its keys, in parallel (rayon), into one summary.csv.
//!
//! Each case is [`run_case`]: the run core reduced to a [`SummaryRow`]. The
//! rows are in case order and, wall time apart, the same whatever `--jobs`
//! and `--shard`. `--shard I/N` runs the cases `k ≡ I (mod N)` and writes
//! `summary-I-of-N.csv`, so the shards of a job array share one `--out`, and
//! their rows together are the unsharded summary's.

mod case;
pub mod values;

pub use case::{
    Base, CaseStatus, SUMMARY_COLUMNS, SummaryRow, csv_line, run_case, set_key, summary_header,
    toml_value,
};
pub use values::{Axis, Shard, parse_set, parse_values, product};

use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use clap::{Arg, ArgAction, ArgMatches, Command};
use rayon::prelude::*;

use crate::simulation::Error as RunError;
use cable_scenario::RunFlags;

/// The subcommand's name.
pub const NAME: &str = "sweep";

/// The file in a sweep's directory that says `cable sweep` made it.
pub const MARKER: &str = ".cable-sweep";

/// Exit code of a sweep some of whose cases failed or are invalid (its
/// summary written).
pub const INCOMPLETE: u8 = 4;

/// Why a sweep failed.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Before any case ran: bad usage or base (2), or output (1).
    #[error(transparent)]
    Run(#[from] RunError),
    /// Every case ran and the summary is written, but some did not complete (4).
    #[error("{failed} failed and {invalid} invalid of {cases} cases; see {summary}")]
    Incomplete {
        /// Blown up or unwritable.
        failed: usize,
        /// Not run: their scenario is invalid.
        invalid: usize,
        /// The cases run.
        cases: usize,
        /// The summary written.
        summary: String,
    },
}

impl Error {
    /// 2 for bad usage, 1 for output that cannot be written, [`INCOMPLETE`]
    /// when some case did not complete.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Run(e) => e.exit_code(),
            Error::Incomplete { .. } => INCOMPLETE,
        }
    }
}

/// `cable sweep`.
pub fn command() -> Command {
    Command::new(NAME)
        .about("Run a scenario for every combination of some keys' values, into summary.csv")
        .long_about(
            "Runs the base scenario (a preset or a TOML file) once for every combination \
             of the values given with --set, in parallel, and writes DIR/summary.csv: one \
             row per case, in case order, with\n  \
             case  the case's index (0-based; the first --set varies slowest)\n  \
             KEY…  the values set, one column per --set\n  \
             status  completed, failed (blew up, or its files could not be written) or \
             invalid (its scenario is not valid; not run)\n  \
             max_top_tension, min_top_tension  N, series.csv's top_tension\n  \
             max_anchor_tension  N, for a fixed end (empty otherwise)\n  \
             max_tip_excursion  m, the largest distance of the end node from where it \
             was at t = 0\n  \
             frames, t_end  the frames simulated and the last one's time, s\n  \
             wall_time_s  the case's wall time (the only column that varies between runs)\n  \
             error  why it failed or is invalid\n\
             The extremes are over the frames simulated (up to the blow-up of a failed \
             case). A failed or invalid case never stops the sweep.\n\n\
             VALUES is a comma list of TOML values (0.5, 3, true, \"text\", an array \
             [0.0, 0.05] or inline table, whose own commas do not split; a bare word \
             is a string), integer ranges a..b with both ends included (1..200 is 200 \
             values; a..=b is the same) and number ranges a..b:step (0.5..1.5:0.25). \
             A sweep has at most 1000000 cases, and a key may not be set beside the \
             table that holds it (end.mass with end).\n\n\
             --shard I/N runs only the cases k with k mod N = I and writes \
             DIR/summary-I-of-N.csv instead: with a Slurm job array, --array=0-(N-1) and \
             --shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT. The shards' rows \
             together are the whole summary's (each file has the header).\n\n\
             DIR is created, or must be empty or a directory of cable sweep (it has \
             .cable-sweep); the summary is written aside and renamed into place. With \
             --keep each case's files are in DIR/cases/K as `cable run --no-pictures` \
             writes them (a failed case's marked incomplete).\n\n\
             EXIT CODES: 0 every case completed; 4 some failed or are invalid (the \
             summary is written); 1 the output cannot be written; 2 bad usage, base or \
             key (nothing run); 130, 143, 129 interrupted (nothing half-written left).",
        )
        .arg(
            Arg::new("scenario")
                .value_name("PRESET|FILE")
                .required(true)
                .help("The base scenario: a preset name or a scenario TOML file"),
        )
        .arg(
            Arg::new("set")
                .long("set")
                .value_name("KEY=VALUES")
                .action(ArgAction::Append)
                .help("A dotted key of the scenario and its values, e.g. water.current=0.5,1.0"),
        )
        .arg(
            Arg::new("jobs")
                .long("jobs")
                .short('j')
                .value_name("N")
                .value_parser(clap::value_parser!(u16).range(1..))
                .help("Cases run at once [default: the number of CPUs]"),
        )
        .arg(
            Arg::new("shard")
                .long("shard")
                .value_name("I/N")
                .help("Run only the cases k with k mod N = I"),
        )
        .arg(
            Arg::new("out")
                .long("out")
                .value_name("DIR")
                .help("Output directory [default: out/<name>-sweep]"),
        )
        .arg(
            Arg::new("keep")
                .long("keep")
                .action(ArgAction::SetTrue)
                .help("Keep each case's files, in DIR/cases/K"),
        )
        .arg(
            Arg::new("quiet")
                .long("quiet")
                .short('q')
                .action(ArgAction::SetTrue)
                .help("No progress on stderr"),
        )
}

/// The cases of a sweep this process runs: index and settings.
pub type Cases = Vec<(usize, Vec<(String, String)>)>;

/// The cases of `axes` over `base` that `shard` runs; a key that `base` has
/// not is a usage error.
pub fn plan(base: &Base, axes: &[Axis], shard: Shard) -> Result<Cases, RunError> {
    Ok(plan_all(base, axes)?
        .into_iter()
        .filter(|(k, _)| shard.runs(*k))
        .collect())
}

/// Every case of `axes` over `base`, whatever the shard.
fn plan_all(base: &Base, axes: &[Axis]) -> Result<Cases, RunError> {
    let axes: Vec<Axis> = axes
        .iter()
        .map(|a| whole_numbers(base, a))
        .collect::<Result<_, _>>()
        .map_err(RunError::Usage)?;
    let axes = axes.as_slice();
    for (i, axis) in axes.iter().enumerate() {
        if axes[..i].iter().any(|a| a.key == axis.key) {
            return Err(RunError::Usage(format!(
                "--set {}: the key is set twice",
                axis.key
            )));
        }
        // `end.mass` beside `end = {…}`: one would overwrite the other, and
        // the rows would be labelled with a value that did not run.
        let within = |inner: &str, outer: &str| {
            inner
                .strip_prefix(outer)
                .is_some_and(|rest| rest.starts_with('.'))
        };
        if let Some(other) = axes[..i]
            .iter()
            .find(|a| within(&a.key, &axis.key) || within(&axis.key, &a.key))
        {
            return Err(RunError::Usage(format!(
                "--set {}: it overlaps --set {}: set the table's keys one by one, or the table alone",
                axis.key, other.key
            )));
        }
        base.check_key(&axis.key, &axis.values[0])
            .map_err(RunError::Usage)?;
    }
    let cases = product(axes).map_err(RunError::Usage)?;
    base_fault(base, &cases).map_err(RunError::Usage)?;
    Ok(cases.into_iter().enumerate().collect())
}

/// The most cases [`base_fault`] validates; beyond, an even spread of them.
const FAULT_SAMPLE: usize = 2000;

/// A problem of the base that every case keeps (a negative stiffness with
/// only the friction swept), as a usage error: no case could run, so the
/// sweep refuses before anything runs instead of writing a summary of
/// invalid rows. A problem some case's values mend (the key swept, or one
/// it depends on) leaves the sweep to run, that case's row its own.
fn base_fault(base: &Base, cases: &[Vec<(String, String)>]) -> Result<(), String> {
    let flags = RunFlags {
        tensions: false,
        allow_large_output: true,
    };
    let problems = |settings: &[(String, String)]| -> Vec<(Option<String>, String)> {
        match base.with(settings, &flags) {
            Err(RunError::Scenario(e)) => e
                .diagnostics()
                .iter()
                .map(|d| (d.field.clone(), d.message.clone()))
                .collect(),
            _ => Vec::new(),
        }
    };
    let mut kept = base.problems(&flags);
    let step = cases.len().div_ceil(FAULT_SAMPLE).max(1);
    for case in cases.iter().step_by(step) {
        if kept.is_empty() {
            return Ok(());
        }
        let here = problems(case);
        kept.retain(|d| here.contains(&(d.field.clone(), d.message.clone())));
    }
    match kept.first() {
        None => Ok(()),
        Some(d) => Err(format!(
            "{}{}: {}{} (the base's, whatever the --set values; nothing run)",
            base.source(),
            d.line.map(|l| format!(":{l}")).unwrap_or_default(),
            d.field
                .as_ref()
                .map(|f| format!("`{f}`: "))
                .unwrap_or_default(),
            d.message
        )),
    }
}

/// `axis` with its numbers written as integers where its key takes whole
/// numbers only (`cable.links=10..20:5` reads 10.0, 15.0, 20.0: 10, 15,
/// 20); a number that is not whole is refused before anything runs.
fn whole_numbers(base: &Base, axis: &Axis) -> Result<Axis, String> {
    let floats: Vec<usize> = (0..axis.values.len())
        .filter(|&i| matches!(toml_value(&axis.values[i]), toml::Value::Float(_)))
        .collect();
    if floats.is_empty() || !base.takes_integers(&axis.key) {
        return Ok(axis.clone());
    }
    let mut values = axis.values.clone();
    for i in floats {
        let toml::Value::Float(v) = toml_value(&values[i]) else {
            continue;
        };
        // Whole and within f64's exact integers (2^53).
        if v.fract() != 0.0 || v.abs() > 9_007_199_254_740_992.0 {
            return Err(format!(
                "--set {}: `{}` takes whole numbers, but {} is not one (a range a..b:step \
                 over it needs a whole start, end and step)",
                axis.key, axis.key, values[i]
            ));
        }
        values[i] = format!("{}", v as i64);
    }
    Ok(Axis {
        key: axis.key.clone(),
        values,
    })
}

/// `cable sweep`.
pub fn run(m: &ArgMatches) -> Result<(), Error> {
    let arg = m.get_one::<String>("scenario").expect("required");
    let axes = m
        .get_many::<String>("set")
        .into_iter()
        .flatten()
        .map(|s| parse_set(s))
        .collect::<Result<Vec<_>, _>>()
        .map_err(RunError::Usage)?;
    let shard = match m.get_one::<String>("shard") {
        Some(s) => Shard::parse(s).map_err(RunError::Usage)?,
        None => Shard::ALL,
    };
    let jobs = match m.get_one::<u16>("jobs") {
        Some(&j) => usize::from(j),
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let base = Base::load(arg)?;
    let cases = plan(&base, &axes, shard)?;
    // Every shard's count, the product `plan` bounded.
    let all: usize = axes.iter().map(|a| a.values.len()).product();
    let out = match m.get_one::<String>("out") {
        Some(o) => PathBuf::from(o),
        None => Path::new("out").join(format!("{}-sweep", base.name())),
    };
    prepare_dir(&out)?;
    // `--shard 0/1`, a job array of one task, names its summary as every
    // other shard does, for the merge that follows.
    let sharded = m.get_one::<String>("shard").is_some();
    let summary = out.join(if sharded {
        format!("summary-{}-of-{}.csv", shard.index, shard.count)
    } else {
        "summary.csv".to_owned()
    });
    let keep = m.get_flag("keep").then(|| out.join("cases"));
    let quiet = m.get_flag("quiet");
    let progress = Mutex::new(crate::progress::Progress::new(
        "{bar:40} {pos}/{len} cases, {elapsed} elapsed, ~{eta} left",
        cases.len() as u64,
        quiet,
    ));
    let done = Mutex::new(0usize);
    let rows = run_cases(&base, &cases, jobs, keep.as_deref(), &|row| {
        report(&progress, &done, cases.len(), row);
    })?;
    if let Ok(p) = progress.lock() {
        p.done();
    }
    remove_stale_cases(&out.join("cases"), all, shard, keep.is_some())?;
    if !sharded {
        remove_shard_summaries(&out)?;
    }
    let keys: Vec<&str> = axes.iter().map(|a| a.key.as_str()).collect();
    write_summary(&summary, &keys, &rows)?;
    let failed = rows
        .iter()
        .filter(|r| r.status == CaseStatus::Failed)
        .count();
    let invalid = rows
        .iter()
        .filter(|r| r.status == CaseStatus::Invalid)
        .count();
    if !quiet {
        eprintln!(
            "{}: {} cases, {} completed, {failed} failed, {invalid} invalid",
            summary.display(),
            rows.len(),
            rows.len() - failed - invalid
        );
    }
    if failed + invalid > 0 {
        return Err(Error::Incomplete {
            failed,
            invalid,
            cases: rows.len(),
            summary: summary.display().to_string(),
        });
    }
    Ok(())
}

/// Runs `cases` of `base` on `jobs` threads (each case on one), calling
/// `done` as each ends; the rows in the order of `cases`. With `keep`, case
/// `K`'s files go to `keep/K`.
pub fn run_cases(
    base: &Base,
    cases: &[(usize, Vec<(String, String)>)],
    jobs: usize,
    keep: Option<&Path>,
    done: &(dyn Fn(&SummaryRow) + Sync),
) -> Result<Vec<SummaryRow>, RunError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| RunError::Usage(format!("--jobs {jobs}: {e}")))?;
    Ok(pool.install(|| {
        cases
            .par_iter()
            .map(|(k, settings)| {
                let dir = keep.map(|d| d.join(k.to_string()));
                let row = run_case(base, *k, settings, dir.as_deref());
                done(&row);
                row
            })
            .collect()
    }))
}

/// One case done: the bar, or a line at every tenth; a line for each case
/// that did not complete.
fn report(
    progress: &Mutex<crate::progress::Progress>,
    done: &Mutex<usize>,
    total: usize,
    row: &SummaryRow,
) {
    let Ok(mut p) = progress.lock() else { return };
    let Ok(mut n) = done.lock() else { return };
    *n += 1;
    if let Some(bar) = &p.bar {
        bar.set_position(*n as u64);
        if row.status != CaseStatus::Completed {
            bar.println(format!(
                "case {}: {}: {}",
                row.case,
                row.status.name(),
                row.error
            ));
        }
        return;
    }
    let count = *n;
    p.tenths(count as f64 / total as f64, |percent| {
        format!("{count} of {total} cases done ({percent}%)")
    });
}

/// Creates `out` or checks that it is empty or a sweep's directory, and
/// marks it.
fn prepare_dir(out: &Path) -> Result<(), RunError> {
    let refused = |reason: String| {
        RunError::Target(crate::output::Error::Refused {
            path: out.display().to_string(),
            reason,
        })
    };
    let io_err = |path: &Path| {
        let path = path.display().to_string();
        move |cause| RunError::Output { path, cause }
    };
    match fs::symlink_metadata(out) {
        Ok(meta) if !meta.is_dir() => {
            return Err(refused("exists and is not a directory".into()));
        }
        Ok(_) => {
            let marked = out.join(MARKER).is_file();
            let empty = fs::read_dir(out).map_err(io_err(out))?.next().is_none();
            if !marked && !empty {
                return Err(refused(format!(
                    "is not empty and has no {MARKER}, so it is not a directory of cable \
                     sweep; cable writes only into its own"
                )));
            }
        }
        Err(e) if e.kind() == io::ErrorKind::NotFound => {
            fs::create_dir_all(out).map_err(io_err(out))?;
        }
        Err(e) => return Err(io_err(out)(e)),
    }
    let marker = out.join(MARKER);
    match fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&marker)
    {
        Ok(mut f) => f.write_all(b"cable-sweep/1\n").map_err(io_err(&marker))?,
        // Another shard's, or an earlier sweep's.
        Err(e) if e.kind() == io::ErrorKind::AlreadyExists => {}
        Err(e) => return Err(io_err(&marker)(e)),
    }
    Ok(())
}

/// Removes the shards' summaries (`summary-I-of-N.csv`, as cable writes
/// them) of an earlier sweep into `out`, before the whole sweep writes its
/// `summary.csv`: beside it they would be read or merged as this sweep's.
/// A `summary.csv` a sharded sweep finds stays: the README's merge of the
/// shards writes one there, which cable did not write.
fn remove_shard_summaries(out: &Path) -> Result<(), RunError> {
    let io_err = |path: &Path| {
        let path = path.display().to_string();
        move |cause| RunError::Output { path, cause }
    };
    for entry in fs::read_dir(out).map_err(io_err(out))?.flatten() {
        let shard = entry.file_name().to_str().is_some_and(is_shard_summary);
        if shard && entry.file_type().is_ok_and(|t| t.is_file()) {
            fs::remove_file(entry.path()).map_err(io_err(&entry.path()))?;
        }
    }
    Ok(())
}

/// Whether `name` is `summary-I-of-N.csv` (`I < N`) as cable writes it.
fn is_shard_summary(name: &str) -> bool {
    let Some((i, n)) = name
        .strip_prefix("summary-")
        .and_then(|r| r.strip_suffix(".csv"))
        .and_then(|r| r.split_once("-of-"))
    else {
        return false;
    };
    match (i.parse::<usize>(), n.parse::<usize>()) {
        (Ok(index), Ok(count)) => index.to_string() == i && count.to_string() == n && index < count,
        _ => false,
    }
}

/// Removes from `cases` (DIR/cases) the case directories of an earlier sweep
/// that this one does not write, so that DIR holds this sweep's cases alone:
/// those past its `all` cases, or every one without `keep`. Each shard
/// removes only the cases it would run (`k mod N = I`), so that shards
/// sharing DIR do not race. Only what cable wrote goes: a `K` that is not
/// cable's output, and any other name, is left, with a warning; `cases`
/// itself goes once empty.
fn remove_stale_cases(cases: &Path, all: usize, shard: Shard, keep: bool) -> Result<(), RunError> {
    let entries = match fs::read_dir(cases) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(()),
        Err(cause) => {
            return Err(RunError::Output {
                path: cases.display().to_string(),
                cause,
            });
        }
        Ok(entries) => entries,
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(k) = name.to_str().and_then(|n| n.parse::<usize>().ok()) else {
            continue;
        };
        if k.to_string() != name.to_string_lossy() || !shard.runs(k) || (keep && k < all) {
            continue;
        }
        match crate::output::remove_output(&entry.path()) {
            Ok(_) => {}
            Err(crate::output::Error::Refused { path, reason }) => {
                let _ = writeln!(
                    io::stderr(),
                    "warning: {path}: {reason}; not this sweep's, left alone"
                );
            }
            Err(e) => return Err(e.into()),
        }
    }
    if !keep {
        // Only if empty: anything left in it is not this sweep's to remove.
        let _ = fs::remove_dir(cases);
    }
    Ok(())
}

/// summary.csv: the header and the rows, written aside and renamed into place.
fn write_summary(path: &Path, keys: &[&str], rows: &[SummaryRow]) -> Result<(), RunError> {
    let mut text = csv_line(&summary_header(keys));
    text.push('\n');
    for row in rows {
        text.push_str(&row.csv_line());
        text.push('\n');
    }
    let mut file = crate::output::begin_file(path)?;
    file.file()
        .write_all(text.as_bytes())
        .map_err(|cause| RunError::Output {
            path: path.display().to_string(),
            cause,
        })?;
    file.commit()?;
    Ok(())
}
