//! `cable run`, `cable check`, `cable presets`, `cable init`: scenarios from
//! presets or TOML files, simulated into an output directory.
//!
//! Outputs are written into a directory beside the target and renamed into
//! place at the end (see [`crate::output`]), so a rerun never leaves a mix of
//! old and new files, and `--out` replaces only an earlier output of `cable`.

use std::fs;
use std::io;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use cable_runtime::CableModel;
use cable_runtime::integrate::{IntegrateError, Stats, Stopped};
use cable_runtime::model::params::Motion;
use cable_runtime::simulate;
use cable_runtime::space::{self, SpatialCable};
use cable_scenario::output::{self as files, frame_decimals};
use cable_scenario::{
    MAX_FRAMES, MAX_LINKS, MAX_OUTPUT_BYTES, MAX_RK4_STEPS, PRESETS, RunFlags, Scenario,
    ScenarioError, preset_toml,
};
use clap::{Arg, ArgAction, ArgMatches, Command};

/// Why a command failed; each kind has its exit code.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The scenario is malformed or non-physical (exit 2, nothing written).
    ///
    /// Transparent, so that the message is not repeated as its own cause.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A command-line value that is not allowed (exit 2).
    #[error("{0}")]
    Usage(String),
    /// The outputs cannot be written (exit 1).
    #[error("{path}: {cause}")]
    Output {
        /// File or directory.
        path: String,
        /// What failed.
        cause: io::Error,
    },
    /// The output directory may not be replaced (exit 2) or cannot be written (exit 1).
    #[error(transparent)]
    Target(#[from] crate::output::Error),
    /// The pictures could not be drawn (exit 1); the run's data was written.
    #[error("the run's data is written, but its pictures are not: {0}")]
    Pictures(String),
    /// The simulation blew up (exit 3): the cause and time, and where the
    /// frames up to then are kept.
    #[error("the simulation blew up: {reason}; {kept}")]
    BlowUp {
        /// The integrator's error, with the time.
        reason: String,
        /// Where the frames up to then are, or why they are not kept.
        kept: String,
    },
}

impl Error {
    /// 2 for bad input, 1 for output that cannot be written, 3 for a blow-up.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Scenario(_) | Error::Usage(_) => 2,
            Error::Target(e) => e.exit_code(),
            Error::Output { .. } | Error::Pictures(_) => 1,
            Error::BlowUp { .. } => 3,
        }
    }
}

pub(crate) fn output_error(path: &Path) -> impl FnOnce(io::Error) -> Error + '_ {
    move |cause| Error::Output {
        path: path.display().to_string(),
        cause,
    }
}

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
             under DIR.failed (or in DIR with --keep-partial, unless DIR holds a complete \
             earlier run), run.json says `failed`, and the exit code is 3.\n\n\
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
             quantities derived from them and the run's size: {}",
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
    load_with(arg, &RunFlags::default())
}

/// [`load`] for a run with `flags`.
fn load_with(arg: &str, flags: &RunFlags) -> Result<Scenario, Error> {
    if let Some(text) = preset_toml(arg) {
        return Ok(Scenario::from_toml_with(text, arg, flags)?);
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
    Ok(Scenario::from_file_with(path, flags)?)
}

/// Applies command-line overrides, then validates again.
fn apply_overrides(
    s: &mut Scenario,
    m: &ArgMatches,
    source: &str,
    flags: &RunFlags,
) -> Result<(), Error> {
    let mut changed = Vec::new();
    if let Some(&n) = m.get_one::<usize>("links") {
        s.cable.links = n;
        changed.push("--links");
    }
    if let Some(&d) = m.get_one::<f64>("duration") {
        s.simulation.duration = d;
        changed.push("--duration");
    }
    if let Some(&f) = m.get_one::<f64>("frame-dt") {
        s.simulation.frame_dt = f;
        changed.push("--frame-dt");
    }
    if changed.is_empty() {
        return Ok(());
    }
    let file = format!("{source} with {}", changed.join(" "));
    s.validate_with(flags)
        .map_err(|problems| ScenarioError::from_problems(&file, None, problems))?;
    Ok(())
}

/// `cable check`: exit 0 and a one-line summary, or the error.
pub fn check(m: &ArgMatches) -> Result<(), Error> {
    let arg = m.get_one::<String>("scenario").expect("required");
    let s = load(arg)?;
    println!(
        "{arg}: ok: `{}`, {} links, {} end, {} s in frames of {} s",
        s.name,
        s.cable.links,
        s.end_kind(),
        s.simulation.duration,
        s.simulation.frame_dt
    );
    Ok(())
}

/// `cable presets`.
pub fn presets() -> Result<(), Error> {
    for (name, about) in PRESETS {
        println!("{name:<12} {about}");
    }
    Ok(())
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
    print!("{text}");
    Ok(())
}

/// `cable run`.
pub fn run(m: &ArgMatches) -> Result<(), Error> {
    let arg = m.get_one::<String>("scenario").expect("required");
    let flags = RunFlags {
        tensions: m.get_flag("tensions"),
        allow_large_output: m.get_flag("allow-large-output"),
    };
    let mut scenario = load_with(arg, &flags)?;
    apply_overrides(&mut scenario, m, arg, &flags)?;
    let params = scenario
        .params()
        .map_err(|e| ScenarioError::single(arg, None, e.to_string()))?;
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
    let three = scenario.dimensions() == 3;
    // Solved once, here, so that a static shape that has no equilibrium is bad
    // input (exit 2, nothing written).
    let initial = if three {
        scenario.initial_state_3d()
    } else {
        scenario.initial_state()
    }
    .map_err(|e| {
        ScenarioError::single(
            arg,
            Some("initial.shape"),
            format!("no static initial shape: {e}"),
        )
    })?;
    let quiet = m.get_flag("quiet");
    let options = RunOptions {
        initial,
        quiet,
        keep_partial: m.get_flag("keep-partial"),
        tensions: m.get_flag("tensions") || scenario.output.tensions,
        pictures: (scenario.output.pictures && !m.get_flag("no-pictures"))
            .then(|| crate::plot::options(m)),
    };
    let usage = |e: cable_runtime::ParamError| Error::Usage(e.to_string());
    if three {
        let (model, info) = crate::models::best_3d(&params).map_err(usage)?;
        execute(
            Chain::Spatial(model.as_ref()),
            info,
            &scenario,
            &out,
            &options,
        )
    } else {
        let (model, info) = crate::models::best(&params).map_err(usage)?;
        execute(
            Chain::Planar(model.as_ref()),
            info,
            &scenario,
            &out,
            &options,
        )
    }
}

/// The model a run integrates: planar or in space.
#[derive(Clone, Copy)]
enum Chain<'a> {
    Planar(&'a dyn CableModel),
    Spatial(&'a dyn SpatialCable),
}

impl Chain<'_> {
    fn params(&self) -> &cable_runtime::CableParams {
        match self {
            Chain::Planar(m) => m.params(),
            Chain::Spatial(m) => m.params(),
        }
    }
}

/// The run's start and what `cable run` writes besides frames, series and run.json.
struct RunOptions {
    /// `(q(0), q̇(0))`.
    initial: (Vec<f64>, Vec<f64>),
    quiet: bool,
    /// After a blow-up, the partial frames in place rather than in `OUT.failed`.
    keep_partial: bool,
    tensions: bool,
    /// `None` with `--no-pictures`.
    pictures: Option<cable_plot::PlotOptions>,
}

use crate::models::ModelInfo;
use crate::writers::{Layout, Writers};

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

fn execute(
    model: Chain<'_>,
    info: ModelInfo,
    scenario: &Scenario,
    out: &Path,
    options: &RunOptions,
) -> Result<(), Error> {
    use crate::output::{self, Existing};
    let started = Instant::now();
    let quiet = options.quiet;
    let aside = output::begin(out, "run")?;
    match write_outputs(model, info, scenario, aside.path(), options, started)? {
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
            let kept = match aside.publish_to(&target, false) {
                Ok(()) => format!("the frames up to then are in {}{note}", target.display()),
                Err(e) => format!("the frames up to then are not kept: {e}"),
            };
            Err(Error::BlowUp { reason, kept })
        }
    }
}

/// Simulates into `dir`; `Some(cause)` when the simulation blew up (the frames
/// up to then and run.json are written all the same).
fn write_outputs(
    model: Chain<'_>,
    info: ModelInfo,
    scenario: &Scenario,
    dir: &Path,
    options: &RunOptions,
    started: Instant,
) -> Result<Option<String>, Error> {
    let (quiet, tensions) = (options.quiet, options.tensions);
    let (q0, qd0) = &options.initial;
    let sim = &scenario.simulation;
    let layout = match model {
        Chain::Planar(_) => Layout::Planar,
        Chain::Spatial(m) => Layout::Spatial {
            moving: matches!(m.params().platform.motion, Motion::Path(_)),
        },
    };
    let mut writers = Writers::create(
        dir,
        model.params(),
        layout,
        scenario.end_kind(),
        tensions,
        frame_decimals(sim.frame_dt, sim.duration),
    )?;
    let mut progress = Progress::new(scenario.simulation.duration, quiet);
    let mut output_time = Duration::ZERO;
    let sim_start = Instant::now();
    let (integrator, schedule) = (scenario.integrator(), scenario.schedule());
    let outcome = match model {
        Chain::Planar(m) => simulate::run_counted(m, &integrator, schedule, q0, qd0, |frame| {
            let t0 = Instant::now();
            let r = writers.frame(m, &frame);
            progress.at(frame.t);
            output_time += t0.elapsed();
            r
        }),
        Chain::Spatial(m) => space::run_counted(m, &integrator, schedule, q0, qd0, |frame| {
            let t0 = Instant::now();
            let r = writers.frame_3d(m, &frame);
            progress.at(frame.t);
            output_time += t0.elapsed();
            r
        }),
    };
    let integrate_time = sim_start.elapsed();
    progress.done();
    let frames = writers.finish().map_err(output_error(dir))?;
    let (stats, failure) = match outcome {
        Ok(stats) => (stats, None),
        Err(Stopped {
            error: IntegrateError::Observer { source, .. },
            ..
        }) => return Err(output_error(dir)(source)),
        Err(Stopped { error, stats }) => (stats, Some((error.to_string(), failure_time(&error)))),
    };
    let record = RunRecord {
        name: &scenario.name,
        version: env!("CARGO_PKG_VERSION"),
        failure: failure.as_ref().map(|(cause, t)| (cause.as_str(), *t)),
        model_kind: info.kind,
        model_name: info.name,
        frames,
        stats,
        simulation_s: integrate_time.saturating_sub(output_time).as_secs_f64(),
        total_s: started.elapsed().as_secs_f64(),
        scenario,
    };
    let path = dir.join(files::RUN_JSON);
    fs::write(&path, record.to_json()).map_err(output_error(&path))?;
    if !quiet {
        eprintln!(
            "{}: {} frames, model {} ({}), {} steps ({} rejected), {} evaluations, \
             simulation {:.3} s, total {:.3} s",
            scenario.name,
            frames,
            info.name,
            info.kind,
            stats.accepted,
            stats.rejected,
            stats.rhs_evals,
            record.simulation_s,
            record.total_s
        );
    }
    Ok(failure.map(|(cause, _)| cause))
}

/// When the integration stopped, where the error says.
fn failure_time<E>(e: &IntegrateError<E>) -> Option<f64> {
    match e {
        IntegrateError::NonFinite { t, .. }
        | IntegrateError::StepTooSmall { t, .. }
        | IntegrateError::TooManySteps { t, .. }
        | IntegrateError::Observer { t, .. } => Some(*t),
        IntegrateError::Invalid { .. } | IntegrateError::Dimension { .. } => None,
    }
}

/// What `run.json` records.
struct RunRecord<'a> {
    name: &'a str,
    version: &'a str,
    /// `None` for a completed run; the cause and time of a blow-up.
    failure: Option<(&'a str, Option<f64>)>,
    model_kind: &'a str,
    model_name: &'a str,
    frames: usize,
    stats: Stats,
    simulation_s: f64,
    total_s: f64,
    scenario: &'a Scenario,
}

impl RunRecord<'_> {
    fn to_json(&self) -> String {
        let mut value = serde_json::json!({
            "name": self.name,
            "cable_version": self.version,
            "status": if self.failure.is_some() { "failed" } else { "completed" },
            "model": { "kind": self.model_kind, "type": self.model_name },
            "dimensions": self.scenario.dimensions(),
            "frames": self.frames,
            "integrator": {
                "accepted_steps": self.stats.accepted,
                "rejected_steps": self.stats.rejected,
                "rhs_evaluations": self.stats.rhs_evals,
            },
            "wall_time_s": { "simulation": self.simulation_s, "total": self.total_s },
            "scenario": self.scenario,
        });
        if let (Some((cause, t)), Some(map)) = (self.failure, value.as_object_mut()) {
            map.insert(
                "failure".into(),
                serde_json::json!({ "cause": cause, "t": t }),
            );
        }
        serde_json::to_string_pretty(&value).unwrap_or_default() + "\n"
    }
}
