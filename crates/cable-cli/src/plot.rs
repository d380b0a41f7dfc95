//! `cable plot`: the pictures of an output directory, drawn (again) from its
//! `frames.csv`, `series.csv` and `run.json`.
//!
//! The drawing is `cable_plot::render`; this module adds the command line,
//! progress on stderr and the closing summary. [`render_pictures`],
//! [`picture_args`] and [`options`] are there for `cable run` to share.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use cable_plot::{PlotError, PlotOptions, Progress, Rendered, Stage};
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
             Each file is written aside and renamed into place.\n\n\
             ERRORS: exit code 2 for a missing or malformed input file (named, with \
             the line and column) or a bad option; 1 when a picture cannot be written.",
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

fn positive(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("`{s}` is not a positive number")),
    }
}

/// `cable plot`.
pub fn run(m: &ArgMatches) -> Result<(), PlotError> {
    let dir = m.get_one::<PathBuf>("dir").expect("DIR is required");
    if !dir.is_dir() {
        return Err(PlotError::Input {
            path: dir.display().to_string(),
            message: "is not a directory".into(),
        });
    }
    render_pictures(dir, &options(m), m.get_flag("quiet")).map(|_| ())
}

/// Draws the pictures into `dir`, with progress and a summary on stderr
/// unless `quiet` (a bar on a terminal, a line every 10 % otherwise).
pub fn render_pictures(dir: &Path, opts: &PlotOptions, quiet: bool) -> Result<Rendered, PlotError> {
    let reporter = Reporter::new(quiet);
    let rendered = cable_plot::render_with_progress(dir, opts, &|p| reporter.report(p));
    reporter.done();
    let rendered = rendered?;
    if !quiet {
        let a = &rendered.animation;
        let t = &rendered.timings;
        eprintln!(
            "pictures in {}: frames.png ({} configurations every {} s), series.png, \
             animation.gif ({} frames at {} fps, {}× real time), viewer.html ({} frames); \
             {:.2} s",
            dir.display(),
            rendered.overlay_times.len(),
            rendered.interval,
            a.frames,
            a.fps,
            (a.speed * 1000.0).round() / 1000.0,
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
