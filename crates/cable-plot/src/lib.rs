//! Pictures of a `cable run` output directory.
//!
//! [`render`] reads `frames.csv`, `series.csv` and `run.json` from a run's
//! output directory and writes four pictures beside them:
//!
//! - `frames.png`: the configurations every 2 s (free end) or 1 s (fixed end),
//!   overlaid as in the paper's Figs. 4 and 5: metres on both axes at equal
//!   aspect, each configuration coloured by its time with a colour bar, the
//!   platform and the terminal mass or anchor marked.
//! - `series.png`: the trajectory and position of the terminal mass (of the
//!   middle node for a fixed end, whose last node does not move), the platform
//!   heave, the energies and their sum, and (when `series.csv` has columns
//!   named `*tension*`) the tensions against time.
//! - `animation.gif`: the motion at real time by default ([`PlotOptions::speed`]),
//!   decimated to [`PlotOptions::gif_fps`], with the time on every frame and the
//!   decimation written under the picture.
//! - `viewer.html`: one self-contained page (the data embedded as JSON, no
//!   network) that plays every frame on a canvas, with play/pause, a scrub
//!   slider, a speed control, the time and the frame number.
//!
//! A 3D run (`frames.csv` headed `t,x0,y0,z0,…`, `run.json` saying
//! `"dimensions": 3`; x and y horizontal, z up) is drawn in the views of
//! [`Projection`], orthographic, each at equal scale: `frames.png` shows
//! the side (x–z) and the plan (x–y) next to each other and the oblique view
//! ([`OBLIQUE_VIEW`]) in a box ticked in metres; `series.png` adds the
//! trajectory seen from above, the tip's y and, when its path is prescribed,
//! the hang-off's position; `animation.gif` plays the oblique view; and
//! `viewer.html` starts at the oblique view and turns as the mouse drags it.
//! A planar run is drawn as it always was.
//!
//! With a seabed (`run.json`'s `scenario.seabed`: [`Bed`]), every picture
//! draws it and marks the touchdown, the first node on the bed (see
//! [`bed`]): `frames.png` from the side as its line over sandy ground (in
//! a 3D run's plan view not at all, in its oblique view as a ruled patch
//! under the box), with each configuration's touchdown; `animation.gif` and
//! `viewer.html` likewise, with the touchdown of the frame shown. The axes
//! reach down to a bed near the cable. [`shape::render`] draws the
//! `shape.png` of `cable static` the same way.
//!
//! Everything is drawn in Rust (plotters into an RGB buffer, the font embedded,
//! `png` and `gif` for the files): no system libraries. Each file is written
//! beside its target (`.frames.png.tmp-PID`, ...) and all four are renamed
//! into place only once every one of them has been drawn and written: a
//! reader never sees half of one, and a render that fails (bad data, a full
//! disk) leaves the previous pictures, or none, never some new ones beside
//! old ones, and no temporary file.

mod anim;
mod aside;
mod axes3;
pub mod bed;
mod chart;
mod csv;
mod data;
mod frames;
mod frames3;
mod gif_frame;
mod glyphs;
mod lzw;
mod projection;
mod raster;
mod series;
pub mod shape;
mod style;
mod viewer;

use std::fmt;
use std::io;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

pub use bed::Bed;
pub use data::{DIMENSIONS, End, MAX_MAGNITUDE, RunData, Series};
pub use frames::{MAX_OVERLAY, overlay_steps};
pub use projection::{OBLIQUE_VIEW, Pane, Projection};

/// The file names written into the output directory.
pub use cable_scenario::output::{ANIMATION_GIF, FRAMES_PNG, SERIES_PNG, VIEWER_HTML};

/// What to draw and how big.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotOptions {
    /// Simulated seconds per second of animation (`1.0`: real time).
    pub speed: f64,
    /// Seconds between the configurations in `frames.png`; `None` for the
    /// paper's choice, 2 s for a free end and 1 s for a fixed end.
    pub interval: Option<f64>,
    /// Frames per second of `animation.gif` (at most; GIF delays are whole
    /// hundredths of a second, and no frame is shown twice). 12.5 by default:
    /// smooth enough for the slow motion of a cable, and each frame costs
    /// time to draw and compress.
    pub gif_fps: f64,
    /// The most frames `animation.gif` may have; a longer run is played faster
    /// (the speed actually used is in [`Animation::speed`] and on the picture).
    pub max_gif_frames: usize,
    /// Width and height of `frames.png` in pixels.
    pub frames_size: (u32, u32),
    /// Width and height of `series.png` in pixels.
    pub series_size: (u32, u32),
    /// Width and height of `animation.gif` in pixels.
    pub gif_size: (u32, u32),
}

impl Default for PlotOptions {
    fn default() -> Self {
        PlotOptions {
            speed: 1.0,
            interval: None,
            gif_fps: 12.5,
            max_gif_frames: 3000,
            frames_size: (1200, 900),
            series_size: (1400, 1000),
            gif_size: (640, 480),
        }
    }
}

/// What [`render`] wrote.
#[derive(Debug, Clone)]
pub struct Rendered {
    /// `DIR/frames.png`.
    pub frames_png: PathBuf,
    /// `DIR/series.png`.
    pub series_png: PathBuf,
    /// `DIR/animation.gif`.
    pub animation_gif: PathBuf,
    /// `DIR/viewer.html`.
    pub viewer_html: PathBuf,
    /// Rows of `frames.csv` (all of them are in `viewer.html`).
    pub rows: usize,
    /// The times of the configurations overlaid in `frames.png`.
    pub overlay_times: Vec<f64>,
    /// The seconds between them.
    pub interval: f64,
    /// How `animation.gif` was decimated.
    pub animation: Animation,
    /// Where metres land in `frames.png`: in its side view (x right, z up),
    /// the only one of a planar run.
    pub frames_view: View,
    /// The views of `frames.png`: of a planar run its side view; of a 3D
    /// run the side, plan and oblique views.
    pub frames_panes: Vec<Pane>,
    /// Where metres of the picture plane land in each frame of
    /// `animation.gif`.
    pub animation_view: View,
    /// How the world is projected on that plane: [`Projection::SIDE`] for
    /// a planar run, the oblique view for a 3D run.
    pub animation_projection: Projection,
    /// Wall time of each part.
    pub timings: Timings,
}

/// How `animation.gif` samples the run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Animation {
    /// Frames in the GIF.
    pub frames: usize,
    /// Hundredths of a second each frame is shown.
    pub delay_cs: u16,
    /// Frames per second (`100 / delay_cs`).
    pub fps: f64,
    /// Simulated seconds between two GIF frames.
    pub step: f64,
    /// Simulated seconds per second of animation.
    pub speed: f64,
}

/// The map from metres (x right, z up) to pixels of one picture: of a
/// planar run's side view, or of a 3D view's picture plane (see [`Pane`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    /// Metres at the left and right edges of the plotting area.
    pub x_range: (f64, f64),
    /// Metres at the bottom and top edges of the plotting area.
    pub z_range: (f64, f64),
    /// Pixel column of `x_range.0` and of `x_range.1`.
    pub px: (f64, f64),
    /// Pixel row of `z_range.0` (bottom) and of `z_range.1` (top).
    pub py: (f64, f64),
}

impl View {
    /// The pixel (column, row) of the point `(x, z)` in metres.
    pub fn to_pixel(&self, x: f64, z: f64) -> (f64, f64) {
        let u = (x - self.x_range.0) / (self.x_range.1 - self.x_range.0);
        let v = (z - self.z_range.0) / (self.z_range.1 - self.z_range.0);
        (
            self.px.0 + u * (self.px.1 - self.px.0),
            self.py.0 + v * (self.py.1 - self.py.0),
        )
    }

    /// The same map in a picture drawn `s` times larger and averaged down:
    /// the centre of pixel `X` of the large picture is at `(X + 0.5) / s - 0.5`.
    pub fn shrunk(&self, s: u32) -> View {
        let s = f64::from(s);
        let f = |p: f64| (p + 0.5) / s - 0.5;
        View {
            px: (f(self.px.0), f(self.px.1)),
            py: (f(self.py.0), f(self.py.1)),
            ..*self
        }
    }

    /// Metres per pixel horizontally and vertically (equal for an equal aspect).
    pub fn metres_per_pixel(&self) -> (f64, f64) {
        (
            (self.x_range.1 - self.x_range.0) / (self.px.1 - self.px.0).abs(),
            (self.z_range.1 - self.z_range.0) / (self.py.1 - self.py.0).abs(),
        )
    }
}

/// Wall time of each part of [`render`].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Timings {
    /// Reading and checking the three input files.
    pub read: Duration,
    /// `frames.png`.
    pub frames_png: Duration,
    /// `series.png`.
    pub series_png: Duration,
    /// `animation.gif`.
    pub animation_gif: Duration,
    /// `viewer.html`.
    pub viewer_html: Duration,
    /// All of it (the GIF, the page and the PNG files are made on three
    /// threads at once).
    pub total: Duration,
}

/// What is being rendered, for progress reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Reading the input files.
    Read,
    /// `frames.png`.
    Frames,
    /// `series.png`.
    Series,
    /// `animation.gif` (reported frame by frame).
    Animation,
    /// `viewer.html`.
    Viewer,
}

impl fmt::Display for Stage {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Stage::Read => "reading",
            Stage::Frames => FRAMES_PNG,
            Stage::Series => SERIES_PNG,
            Stage::Animation => ANIMATION_GIF,
            Stage::Viewer => VIEWER_HTML,
        })
    }
}

/// One progress report: `done` of `total` units of `stage`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Progress {
    /// What is being rendered.
    pub stage: Stage,
    /// Units done (GIF frames for [`Stage::Animation`], else 0 or 1).
    pub done: usize,
    /// Units in all.
    pub total: usize,
}

/// Why the pictures could not be made.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// An input file is missing, unreadable or malformed (exit code 2).
    #[error("{path}: {message}")]
    Input {
        /// The file.
        path: String,
        /// What is wrong, with the line where there is one.
        message: String,
    },
    /// A bad option (exit code 2).
    #[error("{0}")]
    Options(String),
    /// A picture could not be drawn (exit code 1).
    #[error("drawing {file}: {message}")]
    Draw {
        /// The picture.
        file: &'static str,
        /// What failed.
        message: String,
    },
    /// A picture could not be written (exit code 1).
    #[error("{path}: {cause}")]
    Output {
        /// The file.
        path: String,
        /// What failed.
        cause: io::Error,
    },
}

impl PlotError {
    /// 2 for bad input or options, 1 for pictures that could not be drawn or written.
    pub fn exit_code(&self) -> u8 {
        match self {
            PlotError::Input { .. } | PlotError::Options(_) => 2,
            PlotError::Draw { .. } | PlotError::Output { .. } => 1,
        }
    }

    fn draw(file: &'static str) -> impl Fn(&dyn fmt::Display) -> PlotError {
        move |e| PlotError::Draw {
            file,
            message: e.to_string(),
        }
    }
}

/// Reads the output directory `dir` and writes the four pictures into it.
pub fn render(dir: &Path, opts: &PlotOptions) -> Result<Rendered, PlotError> {
    render_with_progress(dir, opts, &|_| {})
}

/// [`render`], calling `progress` as it goes (from three threads: the GIF
/// and the page are made beside the PNG files).
pub fn render_with_progress(
    dir: &Path,
    opts: &PlotOptions,
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<Rendered, PlotError> {
    check_options(opts)?;
    let started = Instant::now();
    progress(Progress {
        stage: Stage::Read,
        done: 0,
        total: 1,
    });
    let run = RunData::load(dir)?;
    progress(Progress {
        stage: Stage::Read,
        done: 1,
        total: 1,
    });
    let mut rendered = render_data(&run, dir, opts, progress)?;
    rendered.timings.read = started.elapsed() - rendered.timings.total;
    rendered.timings.total = started.elapsed();
    Ok(rendered)
}

/// Draws `run` (already read, e.g. with [`RunData::load`]) into `dir`, once
/// [`RunData::check`] has passed it: a number beyond [`MAX_MAGNITUDE`], a
/// NaN or an infinity is an error naming the file and the row, never a
/// panic in the drawing.
pub fn render_data(
    run: &RunData,
    dir: &Path,
    opts: &PlotOptions,
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<Rendered, PlotError> {
    check_options(opts)?;
    run.check(dir)?;
    style::register_fonts();
    let started = Instant::now();
    let interval = opts.interval.unwrap_or(match run.end {
        End::Free => 2.0,
        End::Fixed => 1.0,
    });
    let path = |name: &str| dir.join(name);
    let overlay = frames::overlay_rows(
        run,
        interval,
        &path(cable_scenario::output::FRAMES_CSV)
            .display()
            .to_string(),
    )?;
    let report = |stage, done| {
        progress(Progress {
            stage,
            done,
            total: 1,
        })
    };
    let panicked = |file| PlotError::Draw {
        file,
        message: "the drawing thread panicked".into(),
    };
    // Three threads (the GIF, the page, the two PNG files), which the two
    // cores share out.
    let (pngs, gif, viewer) = std::thread::scope(|scope| {
        let gif = scope.spawn(|| {
            let t = Instant::now();
            let out = anim::render(run, opts, progress)?;
            let file = aside::write(&path(ANIMATION_GIF), &out.bytes)?;
            let pane = Pane {
                projection: out.projection,
                view: out.view,
            };
            Ok::<_, PlotError>((out.animation, pane, t.elapsed(), file))
        });
        let viewer = scope.spawn(|| {
            report(Stage::Viewer, 0);
            let t = Instant::now();
            let file = aside::write_with(&path(VIEWER_HTML), |file| {
                viewer::write(run, interval, file)
            })?;
            let viewer_time = t.elapsed();
            report(Stage::Viewer, 1);
            Ok::<_, PlotError>((viewer_time, file))
        });
        let pngs = (|| {
            // Room for either picture at twice its size, drawn one after the
            // other (allocated once: fresh memory costs a page fault a page).
            let s = style::SUPERSAMPLE as usize;
            let pixels = |(w, h): (u32, u32)| w as usize * h as usize * s * s * 3;
            let mut big =
                Vec::with_capacity(pixels(opts.frames_size).max(pixels(opts.series_size)));
            report(Stage::Frames, 0);
            let t = Instant::now();
            let (png, overlay_times, frames_panes) = if run.dimensions() == 3 {
                frames3::render(run, &overlay, interval, opts, &mut big)?
            } else {
                let (png, times, view) = frames::render(run, &overlay, interval, opts, &mut big)?;
                let side = Pane {
                    projection: Projection::SIDE,
                    view,
                };
                (png, times, vec![side])
            };
            let frames_file = aside::write(&path(FRAMES_PNG), &png)?;
            let frames_time = t.elapsed();
            report(Stage::Frames, 1);
            report(Stage::Series, 0);
            let t = Instant::now();
            let png = series::render(run, opts, &mut big)?;
            let series_file = aside::write(&path(SERIES_PNG), &png)?;
            let series_time = t.elapsed();
            report(Stage::Series, 1);
            Ok::<_, PlotError>((
                overlay_times,
                frames_panes,
                (frames_time, series_time),
                [frames_file, series_file],
            ))
        })();
        let gif = gif.join().unwrap_or_else(|_| Err(panicked(ANIMATION_GIF)));
        let viewer = viewer.join().unwrap_or_else(|_| Err(panicked(VIEWER_HTML)));
        (pngs, gif, viewer)
    });
    // The first error, the files written aside dropped (and removed) with
    // it; else all four put into place at once.
    let (overlay_times, frames_panes, (frames_time, series_time), [frames_file, series_file]) =
        pngs?;
    let (animation, animation_pane, gif_time, gif_file) = gif?;
    let (viewer_time, viewer_file) = viewer?;
    aside::place_all(vec![frames_file, series_file, gif_file, viewer_file])?;
    Ok(Rendered {
        frames_png: path(FRAMES_PNG),
        series_png: path(SERIES_PNG),
        animation_gif: path(ANIMATION_GIF),
        viewer_html: path(VIEWER_HTML),
        rows: run.rows(),
        overlay_times,
        interval,
        animation,
        frames_view: frames_panes[0].view,
        frames_panes,
        animation_view: animation_pane.view,
        animation_projection: animation_pane.projection,
        timings: Timings {
            read: Duration::ZERO,
            frames_png: frames_time,
            series_png: series_time,
            animation_gif: gif_time,
            viewer_html: viewer_time,
            total: started.elapsed(),
        },
    })
}

fn check_options(opts: &PlotOptions) -> Result<(), PlotError> {
    let positive = |v: f64| v.is_finite() && v > 0.0;
    if !positive(opts.speed) {
        return Err(PlotError::Options(format!(
            "speed must be a positive number, not {}",
            opts.speed
        )));
    }
    if let Some(i) = opts.interval.filter(|&i| !positive(i)) {
        return Err(PlotError::Options(format!(
            "interval must be a positive number of seconds, not {i}"
        )));
    }
    if !positive(opts.gif_fps) || opts.gif_fps > 50.0 {
        return Err(PlotError::Options(format!(
            "gif_fps must be in (0, 50], not {}",
            opts.gif_fps
        )));
    }
    if opts.max_gif_frames == 0 {
        return Err(PlotError::Options(
            "max_gif_frames must be at least 1".into(),
        ));
    }
    for (name, (w, h)) in [
        ("frames_size", opts.frames_size),
        ("series_size", opts.series_size),
        ("gif_size", opts.gif_size),
    ] {
        if !(200..=8000).contains(&w) || !(150..=8000).contains(&h) {
            return Err(PlotError::Options(format!(
                "{name} must be 200..=8000 by 150..=8000 pixels, not {w}x{h}"
            )));
        }
    }
    Ok(())
}
