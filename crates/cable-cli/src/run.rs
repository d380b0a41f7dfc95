//! `cable run`, `cable check`, `cable presets`, `cable init`: scenarios from
//! presets or TOML files, simulated into an output directory.
//!
//! Outputs are written into a directory beside the target and renamed into
//! place at the end (see [`crate::output`]), so a rerun never leaves a mix of
//! old and new files, and `--out` replaces only an earlier output of `cable`.

use std::fs;
use std::path::{Path, PathBuf};
use std::time::Instant;

use cable_scenario::output as files;
use cable_scenario::{
    MAX_FRAMES, MAX_LINKS, MAX_OUTPUT_BYTES, MAX_RK4_STEPS, Overrides, PRESETS, RunFlags, Scenario,
    preset_toml,
};
use clap::{Arg, ArgAction, ArgMatches, Command};

use crate::record::{json_text, run_json};
use crate::simulation::{Halt, Hooks, Prepared, Status, prepare, stream};
use crate::writers::Writers;

pub use crate::simulation::Error;
pub(crate) use crate::simulation::output_error;

fn scenario_arg() -> Arg {
    Arg::new("scenario")
        .value_name("PRESET|FILE")
        .required(true)
        .help("A preset name (see `cable presets`) or a scenario TOML file")
}

/// `cable run`.
pub fn run_command() -> Command {
    Command::new("run")
        .about("Simulate a scenario and write frames, series and run.json")
        .long_about(format!(
            "Simulates a scenario (a preset or a TOML file) and writes into DIR \
             (default out/<name>):\n  \
             frames.csv  t,x0,z0,…,xn,zn: every node in metres, x horizontal, z up, \
             at every frame\n  \
             series.csv  t,y,yd,tip_x,tip_z,kinetic,potential,dissipated,top_tension \
             (and anchor_tension for a fixed end, N) at every frame\n  \
             tensions.csv  with --tensions: t,T1..Tn,T_end, the tension at every joint \
             and at the end node, N, at every frame\n  \
             run.json    the scenario as run, the model, integrator statistics, \
             wall times, version, status (completed, or failed with the cause and time)\n  \
             .cable-output  the manifest: the kind of output and the files cable wrote\n\
             The directory is written aside and renamed into place at the end. An \
             existing DIR is replaced only if it is empty or an earlier output of cable \
             holding nothing but the files its .cable-output lists; anything else is \
             refused with exit code 2.\n\n\
             When the simulation blows up (a value goes non-finite, the step size \
             collapses), the cause and time are printed, the frames up to then are kept \
             under DIR.failed (or in DIR with --keep-partial), never over a complete \
             earlier run, run.json says `failed`, and the exit code is 3.\n\n\
             EXIT CODES: 0 ok; 1 the output cannot be written; 2 bad input or usage \
             (nothing written); 3 the simulation blew up; 130, 143, 129 interrupted by \
             SIGINT, SIGTERM, SIGHUP (nothing left behind).\n\n\
             Bad input (exit 2, nothing written) is a scenario that `cable check` \
             rejects (every problem is listed, one line each) or a run that is too \
             large: {}",
            limits_help()
        ))
        .arg(scenario_arg())
        .args(crate::plot::picture_args())
        .arg(
            Arg::new("no-pictures")
                .long("no-pictures")
                .action(ArgAction::SetTrue)
                .help("Do not draw frames.png, series.png, animation.gif and viewer.html"),
        )
        .arg(
            Arg::new("out")
                .long("out")
                .value_name("DIR")
                .help("Output directory [default: out/<name>]"),
        )
        .arg(
            Arg::new("links")
                .long("links")
                .value_name("N")
                .value_parser(clap::value_parser!(usize))
                .help("Override cable.links"),
        )
        .arg(
            Arg::new("duration")
                .long("duration")
                .value_name("S")
                .value_parser(clap::value_parser!(f64))
                .allow_negative_numbers(true)
                .help("Override simulation.duration, s"),
        )
        .arg(
            Arg::new("frame-dt")
                .long("frame-dt")
                .value_name("S")
                .value_parser(clap::value_parser!(f64))
                .allow_negative_numbers(true)
                .help("Override simulation.frame_dt, s"),
        )
        .arg(
            Arg::new("keep-partial")
                .long("keep-partial")
                .action(ArgAction::SetTrue)
                .help(
                    "After a blow-up, keep the frames up to it in DIR itself, not in DIR.failed \
                     (never over a complete earlier run)",
                ),
        )
        .arg(
            Arg::new("tensions")
                .long("tensions")
                .action(ArgAction::SetTrue)
                .help("Also write tensions.csv: the tension at every joint at every frame"),
        )
        .arg(
            Arg::new("allow-large-output")
                .long("allow-large-output")
                .action(ArgAction::SetTrue)
                .help("Write however many bytes of CSV the run takes (no output size limit)"),
        )
        .arg(
            Arg::new("quiet")
                .long("quiet")
                .short('q')
                .action(ArgAction::SetTrue)
                .help("No progress on stderr"),
        )
}

/// `cable check`.
pub fn check_command() -> Command {
    Command::new("check")
        .about("Validate a scenario file without running it")
        .long_about(format!(
            "Validates a scenario file (or a preset) without running it: exit code 0 and a \
             one-line summary, or exit code 2 with every problem found, one line each, as \
             FILE:LINE: `FIELD`: MESSAGE. Besides each value's range it checks the \
             quantities derived from them and the run's size, and builds the model and its \
             start as `run` does (a static initial shape solved, the accelerations at t = 0 \
             finite): {}",
            limits_help()
        ))
        .arg(scenario_arg())
}

/// `cable presets`.
pub fn presets_command() -> Command {
    Command::new("presets").about("List the built-in scenarios")
}

/// `cable init`.
pub fn init_command() -> Command {
    Command::new("init")
        .about("Print a preset as a commented scenario file to edit")
        .arg(
            Arg::new("preset")
                .value_name("PRESET")
                .required(true)
                .help("A preset name (see `cable presets`)"),
        )
}

/// The limits `check` and `run` hold a scenario to, for their help.
fn limits_help() -> String {
    format!(
        "at most {MAX_LINKS} links, {MAX_RK4_STEPS:.0e} RK4 steps (duration / dt), \
         {MAX_FRAMES:.0e} frames (duration / frame_dt) and an estimated {MAX_OUTPUT_BYTES} \
         bytes of CSV (frames x values per frame x {} bytes; `[output] max_bytes` sets \
         another limit, `run --allow-large-output` lifts it).",
        cable_scenario::BYTES_PER_VALUE
    )
}

/// A preset by name, else a file.
pub fn load(arg: &str) -> Result<Scenario, Error> {
    load_with(arg, &RunFlags::default(), &Overrides::default())
}

/// [`load`] for a run with `flags`, `overrides` set in place of the
/// scenario's values before it is validated (so that a flag can mend a file,
/// and every check is of the run as it will be).
pub(crate) fn load_with(
    arg: &str,
    flags: &RunFlags,
    overrides: &Overrides,
) -> Result<Scenario, Error> {
    if let Some(text) = preset_toml(arg) {
        if Path::new(arg).is_file() {
            // A file that shares a preset's name is not what runs: say so.
            eprintln!(
                "note: `{arg}` is a preset; the file of that name here is not read \
                 (give it as ./{arg} to use it)"
            );
        }
        return Ok(Scenario::from_toml_overridden(text, arg, flags, overrides)?);
    }
    let path = Path::new(arg);
    if !path.exists() {
        let names: Vec<&str> = PRESETS.iter().map(|(n, _)| *n).collect();
        return Err(Error::Usage(format!(
            "`{}` is neither a preset ({}) nor an existing file",
            cable_scenario::span::clip(arg),
            names.join(", ")
        )));
    }
    Ok(Scenario::from_file_overridden(path, flags, overrides)?)
}

/// `--links`, `--duration`, `--frame-dt`, where the command has them.
pub(crate) fn overrides(m: &ArgMatches) -> Overrides {
    let has = |id: &str| m.try_contains_id(id).unwrap_or(false);
    Overrides {
        links: has("links")
            .then(|| m.get_one::<usize>("links").copied())
            .flatten(),
        duration: has("duration")
            .then(|| m.get_one::<f64>("duration").copied())
            .flatten(),
        frame_dt: has("frame-dt")
            .then(|| m.get_one::<f64>("frame-dt").copied())
            .flatten(),
    }
}

/// `cable check`: exit 0 and a one-line summary, or the error.
pub fn check(m: &ArgMatches) -> Result<(), Error> {
    let arg = m.get_one::<String>("scenario").expect("required");
    let s = load(arg)?;
    // The model built and its start solved as `run` does: a static start
    // with no equilibrium, or accelerations at t = 0 beyond double
    // precision, are bad input here too, not only once a run begins.
    crate::simulation::prepare(&s, arg, false)?;
    let line = format!(
        "{arg}: ok: `{}`, {} links, {} end, {} s in frames of {} s\n",
        s.name,
        s.cable.links,
        s.end_kind(),
        s.simulation.duration,
        s.simulation.frame_dt
    );
    Ok(crate::output::print(&line, "")?)
}

/// `cable presets`.
pub fn presets() -> Result<(), Error> {
    Ok(crate::output::print(&presets_text(), "")?)
}

/// The presets, one a line: the name, padded to the longest, and what it is.
fn presets_text() -> String {
    let width = PRESETS.iter().map(|(n, _)| n.chars().count()).max();
    PRESETS
        .iter()
        .map(|(name, about)| format!("{name:<w$}  {about}\n", w = width.unwrap_or(0)))
        .collect()
}

/// `cable init`.
pub fn init(m: &ArgMatches) -> Result<(), Error> {
    let name = m.get_one::<String>("preset").expect("required");
    let text = preset_toml(name).ok_or_else(|| {
        let names: Vec<&str> = PRESETS.iter().map(|(n, _)| *n).collect();
        Error::Usage(format!(
            "no preset named `{name}`; presets: {}",
            names.join(", ")
        ))
    })?;
    Ok(crate::output::print(text, "")?)
}

/// `cable run`.
pub fn run(m: &ArgMatches) -> Result<(), Error> {
    let arg = m.get_one::<String>("scenario").expect("required");
    let flags = RunFlags {
        tensions: m.get_flag("tensions"),
        allow_large_output: m.get_flag("allow-large-output"),
    };
    let scenario = load_with(arg, &flags, &overrides(m))?;
    let out = m
        .get_one::<String>("out")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new("out").join(&scenario.name));
    if out.file_name().is_none() {
        return Err(Error::Usage(format!(
            "--out {}: name a directory to write (not `.`, `..` or a root)",
            out.display()
        )));
    }
    let prepared = prepare(&scenario, arg, m.get_flag("tensions"))?;
    let pictures = scenario.output.pictures && !m.get_flag("no-pictures");
    if pictures {
        // Before anything is simulated or written: the frames will span
        // t = 0 to the duration.
        let end = match scenario.end_kind() {
            cable_runtime::End::Free => cable_plot::End::Free,
            cable_runtime::End::Fixed => cable_plot::End::Fixed,
        };
        let duration = scenario.simulation.duration;
        crate::plot::check_interval(m, end, 0.0, duration, "of the run").map_err(Error::Usage)?;
    }
    let options = RunOptions {
        quiet: m.get_flag("quiet"),
        keep_partial: m.get_flag("keep-partial"),
        pictures: pictures.then(|| crate::plot::options(m)),
    };
    execute(&prepared, &out, &options)
}

/// What `cable run` writes besides frames, series and run.json.
struct RunOptions {
    quiet: bool,
    /// After a blow-up, the partial frames in place rather than in `OUT.failed`.
    keep_partial: bool,
    /// `None` with `--no-pictures`.
    pictures: Option<cable_plot::PlotOptions>,
}

/// Simulated time against the duration.
struct Progress {
    shown: crate::progress::Progress,
    duration: f64,
}

impl Progress {
    fn new(duration: f64, quiet: bool) -> Self {
        Progress {
            shown: crate::progress::Progress::new(
                "{bar:40} {msg} simulated, {elapsed} elapsed, ~{eta} left",
                1000,
                quiet,
            ),
            duration,
        }
    }

    fn at(&mut self, t: f64) {
        let fraction = (t / self.duration).clamp(0.0, 1.0);
        if let Some(bar) = &self.shown.bar {
            bar.set_position((fraction * 1000.0) as u64);
            bar.set_message(format!("{t:.2} of {} s", self.duration));
        }
        let duration = self.duration;
        self.shown.tenths(fraction, |percent| {
            format!("t = {t:.2} s of {duration} s ({percent}%)")
        });
    }

    fn done(&self) {
        self.shown.done();
    }
}

/// `OUT.failed`, beside `out`.
fn failed_sibling(out: &Path) -> PathBuf {
    let mut name = out.file_name().unwrap_or_default().to_owned();
    name.push(".failed");
    out.with_file_name(name)
}

fn execute(p: &Prepared<'_>, out: &Path, options: &RunOptions) -> Result<(), Error> {
    use crate::output::{self, Existing};
    let started = Instant::now();
    let quiet = options.quiet;
    let aside = output::begin(out, "run")?;
    match write_outputs(p, aside.path(), quiet, started)? {
        None => {
            // Pictures are drawn before publishing, so the directory appears whole;
            // if they fail, the run's data is still published and the error reported.
            let pictures = options
                .pictures
                .as_ref()
                .map(|opts| crate::plot::render_pictures(aside.path(), out, opts, quiet));
            aside.publish(true)?;
            match pictures {
                Some(Err(e)) => Err(Error::Pictures(e.to_string())),
                _ => Ok(()),
            }
        }
        Some(reason) => {
            // Never a complete output replaced by a partial one.
            let complete_there =
                matches!(output::inspect_dir(out), Ok(Existing::Output(m)) if m.complete);
            let (target, note) = if !options.keep_partial {
                (failed_sibling(out), String::new())
            } else if complete_there {
                (
                    failed_sibling(out),
                    format!(
                        " ({} holds a complete earlier run, which is kept; \
                         --keep-partial does not replace it)",
                        out.display()
                    ),
                )
            } else {
                (out.to_owned(), String::new())
            };
            // `publish_to` never puts a partial output over a complete one
            // (at `OUT.failed` too, if an output named so is complete).
            let kept = match aside.publish_to(&target, false) {
                Ok(()) => format!("the frames up to then are in {}{note}", target.display()),
                Err(e) => format!("the frames up to then are not kept: {e}"),
            };
            Err(Error::BlowUp { reason, kept })
        }
    }
}

/// Simulates into `dir`, streaming the frames to the CSV files; `Some(cause)`
/// when the simulation blew up (the frames up to then and run.json are
/// written all the same).
fn write_outputs(
    p: &Prepared<'_>,
    dir: &Path,
    quiet: bool,
    started: Instant,
) -> Result<Option<String>, Error> {
    let mut writers = Writers::create(dir, &p.columns)?;
    let mut progress = Progress::new(p.scenario.simulation.duration, quiet);
    let mut at = |t| progress.at(t);
    let hooks = Hooks {
        cancel: None,
        progress: Some(&mut at),
    };
    let streamed = stream(p, &mut writers, hooks);
    progress.done();
    let frames = writers.finish().map_err(output_error(dir))?;
    let outcome = match streamed {
        Ok(outcome) => outcome,
        Err(Halt::Sink(cause)) => return Err(output_error(dir)(cause)),
        Err(Halt::Cancelled { t }) => return Err(Error::Cancelled { t }),
    };
    debug_assert_eq!(frames, outcome.frames);
    let record = run_json(p, &outcome, started.elapsed().as_secs_f64());
    let path = dir.join(files::RUN_JSON);
    fs::write(&path, json_text(&record)).map_err(output_error(&path))?;
    if !quiet {
        let info = p.info;
        let stats = outcome.stats;
        eprintln!(
            "{}: {} frames, model {} ({}), {} steps ({} rejected), {} evaluations, \
             simulation {:.3} s, total {:.3} s",
            p.scenario.name,
            frames,
            info.name,
            info.kind,
            stats.accepted,
            stats.rejected,
            stats.rhs_evals,
            outcome.simulation.as_secs_f64(),
            record["wall_time_s"]["total"].as_f64().unwrap_or_default(),
        );
    }
    Ok(match outcome.status {
        Status::Completed => None,
        Status::Failed { cause, .. } => Some(cause),
    })
}
