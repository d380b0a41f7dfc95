//! `cable plot`: the pictures of an output directory, drawn (again) from its
//! `frames.csv`, `series.csv` and `run.json`.
//!
//! The drawing is `cable_plot::render`; this module adds the command line,
//! progress on stderr and the closing summary. [`render_pictures`],
//! [`picture_args`] and [`options`] are there for `cable run` to share.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use cable_plot::{PlotError, PlotOptions, Progress, Rendered, RunData, Stage};
use clap::{Arg, ArgAction, ArgMatches, Command};

/// The subcommand's name.
pub const NAME: &str = "plot";

/// The clap definition of `cable plot`.
pub fn command() -> Command {
    Command::new(NAME)
        .about("Draw the pictures of an output directory: frames.png, series.png, animation.gif, viewer.html")
        .long_about(
            "Reads DIR/frames.csv, DIR/series.csv and DIR/run.json (as written by \
             `cable run`) and writes into DIR:\n  \
             frames.png     the configurations every 2 s (free end) or 1 s (fixed end), \
             overlaid and coloured by time, equal aspect, platform and terminal mass \
             or anchor marked\n  \
             series.png     tip trajectory, platform heave, tip position, energies \
             (and tensions, when series.csv has them) against time\n  \
             animation.gif  the motion at --speed (real time by default), 12.5 \
             frames per second at most, the time on every frame\n  \
             viewer.html    a self-contained page (no network) that plays every frame, \
             with play/pause, a scrub slider, a speed control, the time and the frame number\n\
             With a [seabed] in run.json's scenario, each picture draws the bed and marks \
             the touchdown (the first node within 1 mm of the bed or in it).\n\
             Of an output of `cable static` (shape.csv and static.json, no frames.csv) \
             it draws shape.png again.\n\
             The pictures are drawn in a directory beside DIR and renamed into it \
             when all are done; a picture already in DIR is replaced only if cable drew \
             it (DIR's .cable-output lists it), and the new ones are added to that list.\n\n\
             EXIT CODES: 0 ok; 1 a picture cannot be drawn or written; 2 a missing or \
             malformed input file (named, with the line and column), a bad option, or \
             a picture in DIR that cable did not draw (nothing written); 130, 143, 129 \
             interrupted by SIGINT, SIGTERM, SIGHUP (nothing left behind).",
        )
        .after_help("Example:\n  cable run paper-free --out out/pf && cable plot out/pf --speed 2")
        .arg(
            Arg::new("dir")
                .value_name("DIR")
                .required(true)
                .value_parser(clap::value_parser!(PathBuf))
                .help("An output directory of `cable run`"),
        )
        .args(picture_args())
        .arg(
            Arg::new("quiet")
                .long("quiet")
                .short('q')
                .action(ArgAction::SetTrue)
                .help("No progress or summary on stderr"),
        )
}

/// `--speed X` and `--interval S`, for any command that draws the pictures.
pub fn picture_args() -> [Arg; 2] {
    [
        Arg::new("speed")
            .long("speed")
            .value_name("X")
            .value_parser(positive)
            .help("Simulated seconds per second of animation.gif [default: 1, real time]"),
        Arg::new("interval")
            .long("interval")
            .value_name("S")
            .value_parser(positive)
            .help(
                "Seconds between the configurations of frames.png [default: 2 free end, 1 fixed]",
            ),
    ]
}

/// The options given by [`picture_args`].
pub fn options(m: &ArgMatches) -> PlotOptions {
    PlotOptions {
        speed: m.get_one::<f64>("speed").copied().unwrap_or(1.0),
        interval: m.get_one::<f64>("interval").copied(),
        ..PlotOptions::default()
    }
}

/// The interval `frames.png` is drawn at over `t0..t1` (`over` names them),
/// checked: more than [`cable_plot::MAX_OVERLAY`] configurations is refused
/// before anything is drawn, naming `--interval` as it was typed.
pub fn check_interval(
    m: &ArgMatches,
    end: cable_plot::End,
    t0: f64,
    t1: f64,
    over: &str,
) -> Result<(), String> {
    let interval = options(m).interval.unwrap_or(default_interval(end));
    let steps = cable_plot::overlay_steps(t0, t1, interval);
    if !(steps.is_nan() || steps >= cable_plot::MAX_OVERLAY as f64) {
        return Ok(());
    }
    let given = match m.get_raw("interval").and_then(|mut v| v.next()) {
        Some(typed) => format!("--interval {}", typed.to_string_lossy()),
        None => format!("the default interval of {interval} s"),
    };
    Err(format!(
        "{given}: t = {t0} s to {t1} s {over} at that interval is more than {} \
         configurations for frames.png; choose an interval longer than {} s",
        cable_plot::MAX_OVERLAY,
        (t1 - t0) / cable_plot::MAX_OVERLAY as f64
    ))
}

/// `frames.png`'s interval without `--interval`, as `cable_plot` draws it.
fn default_interval(end: cable_plot::End) -> f64 {
    match end {
        cable_plot::End::Free => 2.0,
        cable_plot::End::Fixed => 1.0,
    }
}

fn positive(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("`{s}` is not a positive number")),
    }
}

/// The pictures, by file name.
pub const PICTURES: [&str; 4] = cable_scenario::output::PICTURES;

/// Everything that can go wrong in `cable plot`.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Bad input (exit 2), or a picture that cannot be drawn (exit 1).
    #[error(transparent)]
    Plot(#[from] PlotError),
    /// A picture in DIR that cable did not draw (exit 2), or one that cannot be written (exit 1).
    #[error(transparent)]
    Target(#[from] crate::output::Error),
}

impl Error {
    /// The exit code of the error inside.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Plot(e) => e.exit_code(),
            Error::Target(e) => e.exit_code(),
        }
    }
}

/// `cable plot`.
pub fn run(m: &ArgMatches) -> Result<(), Error> {
    let dir = m.get_one::<PathBuf>("dir").expect("DIR is required");
    if !dir.is_dir() {
        let message = if std::fs::symlink_metadata(dir).is_err() {
            "does not exist: give the output directory of a `cable run` or `cable static`"
        } else {
            "is not a directory: give the output directory of a `cable run` or `cable static`"
        };
        return Err(PlotError::Input {
            path: dir.display().to_string(),
            message: message.into(),
        }
        .into());
    }
    if is_static_output(dir) {
        return redraw_shape(dir, m.get_flag("quiet"));
    }
    if dir.join(cable_scenario::output::MODES_CSV).is_file()
        && !dir.join(cable_scenario::output::FRAMES_CSV).exists()
    {
        return Err(PlotError::Input {
            path: dir.display().to_string(),
            message: "is an output of `cable modes`, which has no pictures: plot the output \
                      of a `cable run` or `cable static`"
                .into(),
        }
        .into());
    }
    let opts = options(m);
    let aside = crate::output::begin_into(dir, &PICTURES)?;
    let frames = dir.join(cable_scenario::output::FRAMES_CSV);
    let check = |run: &RunData| {
        let rows = run.rows();
        if rows == 0 {
            return Ok(()); // `render_data` says what is wrong
        }
        let over = format!("(data rows 1 to {rows} of {})", frames.display());
        check_interval(m, run.end, run.t[0], run.t[rows - 1], &over).map_err(PlotError::Options)
    };
    render_pictures_into(dir, aside.path(), dir, &opts, m.get_flag("quiet"), &check)?;
    aside.publish_into(&PICTURES)?;
    Ok(())
}

/// Whether `dir` is an output of `cable static`: its `shape.csv` and
/// `static.json`, and no `frames.csv`.
fn is_static_output(dir: &Path) -> bool {
    use cable_scenario::output::{FRAMES_CSV, SHAPE_CSV, STATIC_JSON};
    dir.join(SHAPE_CSV).is_file()
        && dir.join(STATIC_JSON).is_file()
        && !dir.join(FRAMES_CSV).exists()
}

/// `cable plot` of a `cable static` output: its `shape.png` drawn again
/// from `shape.csv` and `static.json`, and put in place as the pictures of
/// a run are.
fn redraw_shape(dir: &Path, quiet: bool) -> Result<(), Error> {
    use cable_plot::shape::{self, SHAPE_PNG};
    let names = [SHAPE_PNG];
    let aside = crate::output::begin_into(dir, &names)?;
    let (png, _) = shape::render(&shape::load(dir)?, shape::SIZE)?;
    let path = aside.path().join(SHAPE_PNG);
    std::fs::write(&path, png).map_err(|cause| PlotError::Output {
        path: dir.join(SHAPE_PNG).display().to_string(),
        cause,
    })?;
    aside.publish_into(&names)?;
    if !quiet {
        eprintln!("picture in {}: {SHAPE_PNG}", dir.display());
    }
    Ok(())
}

/// Draws the pictures into `dir`, with progress and a summary on stderr
/// unless `quiet` (a bar on a terminal, a line every 10 % otherwise); the
/// summary names `shown`, where the pictures will be once published.
pub fn render_pictures(
    dir: &Path,
    shown: &Path,
    opts: &PlotOptions,
    quiet: bool,
) -> Result<Rendered, PlotError> {
    render_pictures_into(dir, dir, shown, opts, quiet, &|_| Ok(()))
}

/// [`render_pictures`] of the output directory `dir`, the pictures written
/// into `into`, once `check` has passed the data read.
fn render_pictures_into(
    dir: &Path,
    into: &Path,
    shown: &Path,
    opts: &PlotOptions,
    quiet: bool,
    check: &dyn Fn(&RunData) -> Result<(), PlotError>,
) -> Result<Rendered, PlotError> {
    let started = std::time::Instant::now();
    let reporter = Reporter::new(quiet);
    let progress = |p| reporter.report(p);
    let rendered = RunData::load(dir).and_then(|run| {
        check(&run)?;
        if run.status.as_deref() == Some("failed") && !quiet {
            eprintln!(
                "note: the run failed: drawn up to t = {} s, the last frame within drawing \
                 range (see run.json for the cause)",
                run.t.last().copied().unwrap_or(0.0)
            );
        }
        progress(Progress {
            stage: Stage::Read,
            done: 1,
            total: 1,
        });
        cable_plot::render_data(&run, into, opts, &progress)
    });
    reporter.done();
    let mut rendered = rendered?;
    rendered.timings.total = started.elapsed();
    if !quiet {
        let a = &rendered.animation;
        let t = &rendered.timings;
        eprintln!(
            "pictures in {}: frames.png ({} configuration{} every {} s), series.png, \
             animation.gif ({} frames at {} fps, {}× real time), viewer.html ({} frames); \
             {:.2} s",
            shown.display(),
            rendered.overlay_times.len(),
            if rendered.overlay_times.len() == 1 {
                ""
            } else {
                "s"
            },
            cable_runtime::shown(rendered.interval),
            a.frames,
            cable_runtime::shown(a.fps),
            cable_runtime::shown((a.speed * 1000.0).round() / 1000.0),
            rendered.rows,
            t.total.as_secs_f64()
        );
    }
    Ok(rendered)
}

/// Progress from the drawing threads.
struct Reporter {
    shown: Mutex<crate::progress::Progress>,
}

impl Reporter {
    fn new(quiet: bool) -> Self {
        Reporter {
            shown: Mutex::new(crate::progress::Progress::new(
                "{bar:40} {pos}/{len} GIF frames, {msg}, {elapsed} elapsed, ~{eta} left",
                1,
                quiet,
            )),
        }
    }

    fn report(&self, p: Progress) {
        let mut shown = self.shown.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(bar) = &shown.bar {
            match p.stage {
                Stage::Animation => {
                    bar.set_length(p.total as u64);
                    bar.set_position(p.done as u64);
                }
                stage if p.done < p.total => bar.set_message(format!("drawing {stage}")),
                stage => bar.set_message(format!("{stage} done")),
            }
        }
        if p.stage == Stage::Animation && p.total > 0 {
            shown.tenths(p.done as f64 / p.total as f64, |percent| {
                format!(
                    "animation.gif: {} of {} frames ({percent}%)",
                    p.done, p.total
                )
            });
        }
    }

    fn done(&self) {
        self.shown.lock().unwrap_or_else(|e| e.into_inner()).done();
    }
}
