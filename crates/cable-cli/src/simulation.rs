//! The run core: one scenario simulated, every frame's numbers computed once
//! and handed to a [`Sink`]. `cable run` streams them into its CSV files
//! ([`crate::writers::Writers`]), [`simulate`] keeps them in memory
//! ([`Recorded`]), `cable sweep` reduces them to a summary row; so the three
//! give the same bits.

use std::io;
use std::time::{Duration, Instant};

use cable_runtime::integrate::{IntegrateError, Stats, Stopped};
use cable_runtime::model::params::Motion;
use cable_runtime::physics::tension::TensionRecovery;
use cable_runtime::simulate::{self, Frame};
use cable_runtime::space::{self, SpatialCable};
use cable_runtime::{CableModel, CableParams, End};
use cable_scenario::output::{self as files, frame_decimals};
use cable_scenario::{Scenario, ScenarioError};

use crate::models::ModelInfo;
pub use crate::record::{Options, Recorded, Status, simulate};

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
    /// [`Hooks::cancel`] asked the run to stop (exit 130, as SIGINT).
    #[error("interrupted at t = {t} s")]
    Cancelled {
        /// The last frame's time, s.
        t: f64,
    },
}

impl Error {
    /// 2 for bad input, 1 for output that cannot be written, 3 for a blow-up,
    /// 130 for a cancelled run.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Scenario(_) | Error::Usage(_) => 2,
            Error::Target(e) => e.exit_code(),
            Error::Output { .. } | Error::Pictures(_) => 1,
            Error::BlowUp { .. } => 3,
            Error::Cancelled { .. } => 130,
        }
    }
}

/// An [`Error::Output`] for `path`.
pub(crate) fn output_error(path: &std::path::Path) -> impl FnOnce(io::Error) -> Error + '_ {
    move |cause| Error::Output {
        path: path.display().to_string(),
        cause,
    }
}

/// The model a run integrates: planar or in space.
pub enum Model {
    /// `x–z`, nodes `[x, z]`.
    Planar(Box<dyn CableModel>),
    /// In space, nodes `[x, y, z]`.
    Spatial(Box<dyn SpatialCable>),
}

impl std::fmt::Debug for Model {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Model::Planar(_) => "Model::Planar",
            Model::Spatial(_) => "Model::Spatial",
        })
    }
}

impl Model {
    /// The parameters it was built from.
    pub fn params(&self) -> &CableParams {
        match self {
            Model::Planar(m) => m.params(),
            Model::Spatial(m) => m.params(),
        }
    }
}

/// What a run's frames hold, in the output files' order. A frame is one row
/// of [`Columns::width`] numbers: `t`, the nodes' coordinates (frames.csv),
/// series.csv's values after `t`, then `T1, …, Tn, T_end` when tensions are
/// recorded (tensions.csv).
#[derive(Debug, Clone, PartialEq)]
pub struct Columns {
    /// 2 (`x, z` per node) or 3 (`x, y, z`).
    pub dims: usize,
    /// `n`: the nodes are `P_0..P_n`.
    pub links: usize,
    /// series.csv's header, `t` first.
    pub series: Vec<&'static str>,
    /// Whether the rows end with the tensions.
    pub tensions: bool,
    /// Whether the end is anchored (series.csv has `anchor_tension`).
    pub anchored: bool,
    /// The decimals frame times are written with ([`frame_decimals`]).
    pub decimals: Option<usize>,
}

impl Columns {
    /// The nodes' coordinates in a row: `dims · (n + 1)`.
    pub fn node_values(&self) -> usize {
        self.dims * (self.links + 1)
    }

    /// series.csv's values after `t`.
    pub fn series_values(&self) -> usize {
        self.series.len() - 1
    }

    /// `T1, …, Tn, T_end`, or none.
    pub fn tension_values(&self) -> usize {
        if self.tensions { self.links + 1 } else { 0 }
    }

    /// The numbers of one frame.
    pub fn width(&self) -> usize {
        1 + self.node_values() + self.series_values() + self.tension_values()
    }

    /// frames.csv's header.
    pub fn frames_header(&self) -> String {
        if self.dims == 3 {
            files::frames_header_3d(self.links)
        } else {
            files::frames_header(self.links)
        }
    }

    /// A row cut into `(t, nodes, series after t, tensions)`.
    pub fn split<'r>(&self, row: &'r [f64]) -> (f64, &'r [f64], &'r [f64], &'r [f64]) {
        let (nodes, rest) = row[1..].split_at(self.node_values());
        let (series, tensions) = rest.split_at(self.series_values());
        (row[0], nodes, series, tensions)
    }
}

/// Where a run's frames go, one row at a time (see [`Columns`]).
pub trait Sink {
    /// One frame's numbers; an error stops the run.
    fn frame(&mut self, row: &[f64]) -> io::Result<()>;
}

/// A run ready to start: the model chosen, the initial state solved.
#[derive(Debug)]
pub struct Prepared<'s> {
    /// The scenario, validated.
    pub scenario: &'s Scenario,
    /// The model integrated.
    pub model: Model,
    /// Which one it is, for run.json.
    pub info: ModelInfo,
    /// `(q(0), q̇(0))`.
    pub initial: (Vec<f64>, Vec<f64>),
    /// What the frames hold.
    pub columns: Columns,
}

/// A static start's failure `cause`, said by `message`, as an error of the
/// scenario `source`: at the line of the field it is the fault of
/// ([`cable_scenario::build::static_start_field`]) when `source` is the file
/// read.
pub fn static_start_error(
    scenario: &Scenario,
    source: &str,
    cause: &cable_runtime::analysis::statics::StaticsError,
    message: String,
) -> ScenarioError {
    let text = scenario
        .source_dir
        .as_ref()
        .and_then(|_| std::fs::read_to_string(source).ok());
    let problem = cable_scenario::Problem {
        field: cable_scenario::build::static_start_field(cause).into(),
        message,
    };
    ScenarioError::from_problems(source, text.as_deref(), vec![problem])
}

/// Builds the model and solves the initial state of `scenario`: `source`
/// names it in errors (a file, a preset). Tensions are recorded with
/// `tensions` or the scenario's `output.tensions`. Errors are bad input.
pub fn prepare<'s>(
    scenario: &'s Scenario,
    source: &str,
    tensions: bool,
) -> Result<Prepared<'s>, Error> {
    let params = scenario
        .params()
        .map_err(|e| ScenarioError::single(source, None, e.to_string()))?;
    let three = scenario.dimensions() == 3;
    // Solved here, so that a static shape that has no equilibrium is bad
    // input (exit 2, nothing written).
    let initial = if three {
        scenario.initial_state_3d()
    } else {
        scenario.initial_state()
    }
    .map_err(|e| {
        static_start_error(
            scenario,
            source,
            &e,
            format!("no static initial shape: {e}"),
        )
    })?;
    let usage = |e: cable_runtime::ParamError| Error::Usage(e.to_string());
    let (model, info) = if three {
        let (m, info) = crate::models::best_3d(&params).map_err(usage)?;
        (Model::Spatial(m), info)
    } else {
        let (m, info) = crate::models::best(&params).map_err(usage)?;
        (Model::Planar(m), info)
    };
    starts_finite(&model, &initial, source)?;
    let end = scenario.end_kind();
    let sim = &scenario.simulation;
    let columns = Columns {
        dims: if three { 3 } else { 2 },
        links: params.n(),
        series: match &model {
            Model::Planar(_) => files::series_columns(end).to_vec(),
            Model::Spatial(m) => {
                files::series_columns_3d(end, matches!(m.params().platform.motion, Motion::Path(_)))
            }
        },
        tensions: tensions || scenario.output.tensions,
        anchored: end == End::Fixed,
        decimals: frame_decimals(sim.frame_dt, sim.duration),
    };
    Ok(Prepared {
        scenario,
        model,
        info,
        initial,
        columns,
    })
}

/// Bad input, not a blow-up: values each in range but together beyond
/// double precision (an end of 1e308 kg) make the accelerations at t = 0
/// non-finite, before any step could go wrong.
fn starts_finite(model: &Model, (q, qd): &(Vec<f64>, Vec<f64>), source: &str) -> Result<(), Error> {
    let mut qdd = vec![0.0; q.len()];
    match model {
        Model::Planar(m) => m.accelerations(0.0, q, qd, &mut qdd),
        Model::Spatial(m) => m.accelerations(0.0, q, qd, &mut qdd),
    }
    let state = q.iter().chain(qd.iter()).position(|v| !v.is_finite());
    let rates = qdd.iter().position(|v| !v.is_finite());
    if state.is_none() && rates.is_none() {
        return Ok(());
    }
    let what = match state {
        Some(k) => format!("the initial state (component {k} of q, q̇)"),
        None => format!(
            "the accelerations at t = 0 (component {} of q̈)",
            rates.unwrap_or_default()
        ),
    };
    Err(ScenarioError::single(
        source,
        None,
        format!(
            "{what} are not finite: some values of the scenario, each in range, are together \
             beyond double precision (a mass, stiffness, density or speed far from a cable's)"
        ),
    )
    .into())
}

/// What a run may be told while it runs. Both are called at every frame, on
/// the thread that simulates.
#[derive(Default)]
pub struct Hooks<'a> {
    /// `true` stops the run with [`Halt::Cancelled`] (Ctrl-C in Python).
    pub cancel: Option<&'a dyn Fn() -> bool>,
    /// The simulated time, s, for a progress bar.
    pub progress: Option<&'a mut dyn FnMut(f64)>,
}

impl std::fmt::Debug for Hooks<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Hooks")
            .field("cancel", &self.cancel.is_some())
            .field("progress", &self.progress.is_some())
            .finish()
    }
}

/// How a run ended that did not stop on its own.
#[derive(Debug)]
pub enum Halt {
    /// The sink's error.
    Sink(io::Error),
    /// [`Hooks::cancel`] said so after the frame at `t`.
    Cancelled {
        /// s.
        t: f64,
    },
}

/// How an integration ended: completed or blown up, and its work.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The frames handed to the sink.
    pub frames: usize,
    /// Steps and evaluations.
    pub stats: Stats,
    /// Completed, or failed with the integrator's error.
    pub status: Status,
    /// The integration's wall time without the frames' output (row building,
    /// the sink, the hooks).
    pub simulation: Duration,
}

/// Integrates `p`, handing every frame to `sink`. A blow-up is an
/// [`Outcome`] with [`Status::Failed`] (the frames up to it were handed over).
pub fn stream(p: &Prepared<'_>, sink: &mut dyn Sink, hooks: Hooks<'_>) -> Result<Outcome, Halt> {
    let Hooks {
        cancel,
        mut progress,
    } = hooks;
    let (q0, qd0) = (&p.initial.0, &p.initial.1);
    let mut framer = Framer::new(p);
    let mut frames = 0;
    let mut output_time = Duration::ZERO;
    let mut observe = |t: f64, row: &[f64]| -> Result<(), Halt> {
        sink.frame(row).map_err(Halt::Sink)?;
        frames += 1;
        if let Some(progress) = progress.as_mut() {
            progress(t);
        }
        if cancel.is_some_and(|c| c()) {
            return Err(Halt::Cancelled { t });
        }
        Ok(())
    };
    let (integrator, schedule) = (p.scenario.integrator(), p.scenario.schedule());
    let start = Instant::now();
    let outcome = match &p.model {
        Model::Planar(m) => {
            let m = m.as_ref();
            simulate::run_counted(m, &integrator, schedule, q0, qd0, |frame| {
                let t0 = Instant::now();
                let row = framer.planar(m, &frame);
                let r = observe(frame.t, row);
                output_time += t0.elapsed();
                r
            })
        }
        Model::Spatial(m) => {
            let m = m.as_ref();
            space::run_counted(m, &integrator, schedule, q0, qd0, |frame| {
                let t0 = Instant::now();
                let row = framer.spatial(m, &frame);
                let r = observe(frame.t, row);
                output_time += t0.elapsed();
                r
            })
        }
    };
    let simulation = start.elapsed().saturating_sub(output_time);
    let (stats, status) = match outcome {
        Ok(stats) => (stats, Status::Completed),
        Err(Stopped {
            error: IntegrateError::Observer { source, .. },
            ..
        }) => return Err(source),
        Err(Stopped { error, stats }) => (
            stats,
            Status::Failed {
                cause: error.to_string(),
                t: failure_time(&error),
            },
        ),
    };
    Ok(Outcome {
        frames,
        stats,
        status,
        simulation,
    })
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

/// Builds each frame's row (see [`Columns`]).
struct Framer {
    row: Vec<f64>,
    columns: Columns,
    /// Planar runs' joint forces, built once.
    recovery: Option<TensionRecovery>,
    moving: bool,
}

impl Framer {
    fn new(p: &Prepared<'_>) -> Self {
        let moving = p.columns.series.contains(&files::series::HANG_OFF_X);
        Framer {
            row: Vec::with_capacity(p.columns.width()),
            recovery: match &p.model {
                Model::Planar(_) => Some(TensionRecovery::new(p.model.params())),
                Model::Spatial(_) => None,
            },
            columns: p.columns.clone(),
            moving,
        }
    }

    /// A planar run's frame.
    fn planar<M: CableModel + ?Sized>(&mut self, model: &M, f: &Frame<'_>) -> &[f64] {
        let row = &mut self.row;
        row.clear();
        row.push(f.t);
        row.extend(f.nodes.iter().flatten());
        let [tip_x, tip_z] = f.nodes[f.nodes.len() - 1];
        let recovery = self.recovery.as_mut().expect("a planar run's recovery");
        let tensions = recovery.of_state(model, f.t, f.q, f.qd);
        row.extend([
            f.q[0],
            f.qd[0],
            tip_x,
            tip_z,
            f.energy.kinetic,
            f.energy.potential,
            f.dissipated,
            tensions.top_tension(),
        ]);
        if self.columns.anchored {
            row.push(tensions.end_tension());
        }
        if self.columns.tensions {
            row.extend((1..=tensions.len()).map(|k| tensions.tension(k)));
            row.push(tensions.end_tension());
        }
        row
    }

    /// A 3D run's frame: `y` is the heave (positive down, `−z` of the hang-off).
    fn spatial<M: SpatialCable + ?Sized>(&mut self, model: &M, f: &Frame<'_, 3>) -> &[f64] {
        let row = &mut self.row;
        row.clear();
        row.push(f.t);
        row.extend(f.nodes.iter().flatten());
        let [tip_x, tip_y, tip_z] = f.nodes[f.nodes.len() - 1];
        let tensions = space::tension::of_state(model, f.t, f.q, f.qd);
        row.extend([
            -f.q[2],
            -f.qd[2],
            tip_x,
            tip_y,
            tip_z,
            f.energy.kinetic,
            f.energy.potential,
            f.dissipated,
            tensions.top_tension(),
        ]);
        if self.columns.anchored {
            row.push(tensions.end_tension());
        }
        if self.moving {
            row.extend(f.nodes[0]);
        }
        if self.columns.tensions {
            row.extend((1..=model.links()).map(|k| tensions.tension(k)));
            row.push(tensions.end_tension());
        }
        row
    }
}
