//! `animation.gif`: the motion, decimated to a steady frame rate.
//!
//! The title, axes and note are drawn once, as the background; the path of
//! the tip is added to it frame by frame. A frame draws only the cable (two
//! pixels thick, here), the markers (plotters) and the time (glyphs kept from
//! the first frame), over the pixels the last frame drew, put back from the
//! background. Only those pixels are compared with what is shown: the ones
//! that changed, mapped onto a fixed palette (a 6×6×6 colour cube and a grey
//! ramp: every colour drawn here is on it), make the frame, a rectangle whose
//! other pixels are transparent, compressed by [`lzw`]. So a frame costs in
//! proportion to the cable's length, not to the picture's size.

use plotters::prelude::*;

use crate::axes3::{self, Box3};
use crate::bed::Bed;
use crate::chart::{self, Area, Chart, Frame, message};
use crate::data::{End, RunData};
use crate::gif_frame::{Palette, Rect, TRANSPARENT, changed, compare, thick_line, unpack};
use crate::glyphs::Label;
use crate::projection::Projection;
use crate::style::{self, FONT, colour};
use crate::{
    ANIMATION_GIF, Animation, PlotError, PlotOptions, Progress, Stage, View, frames, frames3, lzw,
};

/// The rendered GIF file.
pub struct Output {
    /// Its bytes.
    pub bytes: Vec<u8>,
    /// How it samples the run.
    pub animation: Animation,
    /// Where metres land in each frame.
    pub view: View,
    /// How the world is projected on them: a 3D run is shown in its
    /// oblique view, a planar run from the side.
    pub projection: Projection,
}

/// The axes drawn behind the frames, and the seabed on them when it is
/// near enough the cable to be drawn.
enum Axes {
    /// A planar run's: x and z on a chart's mesh.
    Planar(Option<Bed>),
    /// A 3D run's, drawn as the projection shows it: the box around it.
    Oblique(Box3, Projection, Option<Bed>),
}

const HEADER: u32 = 30;
/// The row of the top of the time.
const TIME_TOP: i32 = 6;
const FOOTER: u32 = 24;
const LAYOUT: Frame = Frame {
    margin: 10,
    x_labels: 34,
    y_labels: 52,
};
/// Pixels added around what a frame draws when bounding it: plotters'
/// rounding and a margin.
const PAD: f64 = 3.0;
/// The largest marker's half size in pixels (the platform's box is 7 across
/// its middle, the anchor's triangle 7 from its centre).
const MARKER: f64 = 8.0;

/// How the GIF samples the run, and the rows it shows.
pub fn plan(run: &RunData, opts: &PlotOptions) -> (Animation, Vec<usize>) {
    let t0 = run.t[0];
    let span = run.t[run.rows() - 1] - t0;
    let dt = run.frame_dt();
    let mut delay_cs = ((100.0 / opts.gif_fps).round() as u16).max(2);
    let mut speed = opts.speed;
    // No frame of the run is shown twice: slow motion lowers the frame rate.
    if dt > 0.0 && speed * f64::from(delay_cs) / 100.0 < dt * (1.0 - 1e-9) {
        delay_cs = ((dt / speed * 100.0 - 1e-9).ceil() as u16).max(2);
    }
    let mut step = speed * f64::from(delay_cs) / 100.0;
    // Saturating: at a speed of 1e-300 the frames would be more than a usize
    // holds (and are capped next).
    let mut frames = ((span / step + 1e-6).floor() as usize).saturating_add(1);
    if frames > opts.max_gif_frames {
        frames = opts.max_gif_frames;
        step = if frames > 1 {
            span / (frames - 1) as f64
        } else {
            span.max(step)
        };
        speed = step * 100.0 / f64::from(delay_cs);
    }
    let rows = (0..frames)
        .map(|k| run.nearest_row(t0 + k as f64 * step))
        .collect();
    let animation = Animation {
        frames,
        delay_cs,
        fps: 100.0 / f64::from(delay_cs),
        step,
        speed,
    };
    (animation, rows)
}

/// Where things go in every frame.
struct Layout {
    size: (u32, u32),
    view: View,
    /// The column the time is centred on.
    time_x: i32,
}

impl Layout {
    fn pixel(&self, p: (f64, f64)) -> (f64, f64) {
        self.view.to_pixel(p.0, p.1)
    }

    /// The pixel plotters puts the point `p` (metres) on, as its charts map
    /// values: `floor` towards the far end of each axis, with its 1e-3 slack.
    fn backend(&self, (x, z): (f64, f64)) -> (i32, i32) {
        let map = |v: f64, (lo, hi): (f64, f64), (from, to): (f64, f64)| {
            let length = to - from;
            let u = (v - lo) / (hi - lo);
            let offset = if length > 0.0 {
                (length * u + 1e-3).floor()
            } else {
                (length * u - 1e-3).ceil()
            };
            from as i32 + offset as i32
        };
        let v = &self.view;
        (map(x, v.x_range, v.px), map(z, v.z_range, v.py))
    }

    /// The time written on a frame.
    fn label(t: f64) -> String {
        format!("t = {t:.2} s")
    }

    /// Boxes around what [`draw_frame`] and [`Label::draw`] draw for `row`
    /// besides the cable: the platform, the terminal mass or anchor, the
    /// time (`label_width` pixels wide) and the touchdown (node `touchdown`).
    fn boxes(
        &self,
        run: &RunData,
        row: usize,
        label_width: i32,
        touchdown: Option<usize>,
    ) -> [Rect; 4] {
        let marker = |p| Rect::around([self.pixel(p)], MARKER + PAD);
        let half = label_width / 2 + PAD as i32 + 1;
        let time = Rect {
            x0: self.time_x - half,
            y0: 0,
            x1: self.time_x + half + 1,
            y1: HEADER as i32,
        };
        let touchdown = touchdown.map_or(Rect::EMPTY, |k| marker(run.node(row, k)));
        [
            marker(run.node(row, 0)),
            marker(run.tip(row)),
            time,
            touchdown,
        ]
    }
}

/// Draws `animation.gif`.
///
/// The background (title, axes, note) is drawn once, and the path of the
/// tip is added to it frame by frame. Each frame then only touches the
/// rectangle that holds the last frame's cable, markers and time and the new
/// ones: that part of the background is put back, the new frame drawn over
/// it, and the pixels that differ from the frame before are stored, mapped
/// onto a fixed palette, with the others transparent.
pub fn render(
    run: &RunData,
    opts: &PlotOptions,
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<Output, PlotError> {
    let all: Vec<usize> = (0..run.rows()).collect();
    let touchdowns = run.touchdowns(&all);
    if run.dimensions() == 3 {
        let projection = Projection::oblique_view();
        let bounds = run.bounds_3d(all.iter().copied());
        let bed = run.seabed.filter(|b| b.is_near_bounds(bounds));
        let cube = Box3::around(bed.map_or(bounds, |b| b.extend(bounds)));
        let flat = run.projected(&all, &projection);
        let axes = Axes::Oblique(cube, projection, bed);
        return render_of(&flat, &axes, &touchdowns, opts, progress);
    }
    render_of(run, &Axes::Planar(run.seabed), &touchdowns, opts, progress)
}

/// [`render`] of a planar run (a 3D one projected), with `axes` behind it
/// and the touchdown of each of its rows.
fn render_of(
    run: &RunData,
    axes: &Axes,
    touchdowns: &[Option<usize>],
    opts: &PlotOptions,
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<Output, PlotError> {
    let (animation, rows) = plan(run, opts);
    let (w, h) = opts.gif_size;
    let draw_error = |message| PlotError::Draw {
        file: ANIMATION_GIF,
        message,
    };
    let gif_error = |e: gif::EncodingError| PlotError::Draw {
        file: ANIMATION_GIF,
        message: e.to_string(),
    };
    // The background: title, axes, decimation note; the tip's path is added
    // to it as the frames go.
    let (mut background, layout) =
        background_of(run, &animation, opts, axes).map_err(draw_error)?;

    let palette = Palette::new();
    let frames = rows.len();
    let mut lzw = lzw::Encoder::new(TRANSPARENT);
    let mut out = Vec::new();
    let mut encoder =
        gif::Encoder::new(&mut out, w as u16, h as u16, &palette.rgb).map_err(gif_error)?;
    encoder
        .set_repeat(gif::Repeat::Infinite)
        .map_err(gif_error)?;
    // What the GIF shows so far, and the picture being drawn. A frame only
    // touches the pixels the last frame drew over the background and the
    // ones it draws itself (and where the tip's path grew): those are put
    // back from the background, drawn over and compared with what is shown.
    let mut shown = background.clone();
    let mut work = background.clone();
    let (mut old, mut new) = (Drawn::default(), Drawn::default());
    let mut last_tip: Option<(f64, f64)> = None;
    let mut indices = Vec::new();
    let mut changes = Vec::new();
    let mut time = Label::new();
    let size = (w as usize, h as usize);
    for (k, &row) in rows.iter().enumerate() {
        let label = Layout::label(run.t[row]);
        let label_width = time.width(&label).map_err(draw_error)?;
        new.cable.clear();
        new.boxes = layout.boxes(run, row, label_width, touchdowns[row]);
        let tip = run.tip(row);
        let mut trail = None;
        if let Some(from) = last_tip {
            draw_trail(&mut background, &layout, from, tip).map_err(draw_error)?;
            trail = Some(Rect::around([layout.pixel(from), layout.pixel(tip)], PAD));
        }
        last_tip = Some(tip);
        for &p in &old.cable {
            let (x, y) = unpack(p);
            let at = 3 * (y * size.0 + x);
            work[at..at + 3].copy_from_slice(&background[at..at + 3]);
        }
        for r in old.boxes.iter().chain(&trail) {
            let (xs, ys) = r.clipped((w, h));
            for y in ys {
                let line = 3 * (y * size.0 + xs.start)..3 * (y * size.0 + xs.end);
                work[line.clone()].copy_from_slice(&background[line]);
            }
        }
        draw_frame(
            run,
            row,
            touchdowns[row],
            &mut work,
            &layout,
            &mut new.cable,
        )
        .map_err(draw_error)?;
        time.draw(
            &mut work,
            (w, h),
            &label,
            label_width,
            (layout.time_x, TIME_TOP),
        )
        .map_err(draw_error)?;
        let mut frame = if k == 0 {
            indices.resize(size.0 * size.1, 0);
            palette.map(&work, &mut indices);
            shown.copy_from_slice(&work);
            gif::Frame {
                width: w as u16,
                height: h as u16,
                ..gif::Frame::default()
            }
        } else {
            changes.clear();
            let pixels = old.cable.iter().chain(&new.cable).copied();
            let rects = old.boxes.iter().chain(&new.boxes).chain(&trail).copied();
            compare(&mut shown, &work, size, pixels, rects, &mut changes);
            changed(&palette, &shown, size.0, &changes, &mut indices)
        };
        std::mem::swap(&mut old, &mut new);
        let mut encoded = Vec::with_capacity(indices.len() / 8 + 16);
        lzw.encode(&indices, &mut encoded);
        frame.buffer = std::borrow::Cow::Owned(encoded);
        frame.delay = animation.delay_cs;
        encoder
            .write_lzw_pre_encoded_frame(&frame)
            .map_err(gif_error)?;
        if k % 25 == 0 || k + 1 == frames {
            progress(Progress {
                stage: Stage::Animation,
                done: k + 1,
                total: frames,
            });
        }
    }
    encoder.into_inner().map_err(gif_error)?;
    Ok(Output {
        bytes: out,
        animation,
        view: layout.view,
        projection: match axes {
            Axes::Planar(_) => Projection::SIDE,
            Axes::Oblique(_, projection, _) => *projection,
        },
    })
}

/// What a frame draws over the background: the cable's pixels (see
/// [`pack`](crate::gif_frame::pack)), and boxes around the rest.
#[derive(Default)]
struct Drawn {
    cable: Vec<u32>,
    boxes: [Rect; 4],
}

/// The three bands of the picture: title and time, chart, note.
fn bands<'b>(root: &Area<'b>, h: u32) -> (Area<'b>, Area<'b>, Area<'b>) {
    let (head, rest) = root.split_vertically(HEADER);
    let (plot, foot) = rest.split_vertically(h - HEADER - FOOTER);
    (head, plot, foot)
}

fn chart_on<'a, 'b>(
    plot: &'a Area<'b>,
    x: (f64, f64),
    z: (f64, f64),
) -> Result<Chart<'a, 'b>, String> {
    chart::drawable(x, z)?;
    ChartBuilder::on(plot)
        .margin(LAYOUT.margin)
        .x_label_area_size(LAYOUT.x_labels)
        .y_label_area_size(LAYOUT.y_labels)
        .build_cartesian_2d(x.0..x.1, z.0..z.1)
        .map_err(message)
}

/// [`background_of`] a planar run.
#[cfg(test)]
fn background(
    run: &RunData,
    animation: &Animation,
    opts: &PlotOptions,
) -> Result<(Vec<u8>, Layout), String> {
    background_of(run, animation, opts, &Axes::Planar(run.seabed))
}

/// The first background, with `axes`, and where things go in every frame.
fn background_of(
    run: &RunData,
    animation: &Animation,
    opts: &PlotOptions,
    axes: &Axes,
) -> Result<(Vec<u8>, Layout), String> {
    let (w, h) = opts.gif_size;
    let (x, z) = match axes {
        Axes::Planar(bed) => {
            let b = run.bounds(0..run.rows());
            let b = bed.map_or(b, |bed| bed.extend_planar(b));
            (
                style::padded(b.0, b.1, 0.04, 1.0),
                style::padded(b.2, b.3, 0.04, 1.0),
            )
        }
        Axes::Oblique(cube, projection, _) => {
            let (u, v) = cube.plane_ranges(projection);
            (
                style::padded(u.0, u.1, 0.1, 1.0),
                style::padded(v.0, v.1, 0.1, 1.0),
            )
        }
    };
    let mut rgb = vec![255u8; w as usize * h as usize * 3];
    let layout = draw_background(run, animation, &mut rgb, (w, h), (x, z), axes)?;
    Ok((rgb, layout))
}

/// Draws the title, axes and note on `rgb` (white): where things go in
/// every frame.
fn draw_background(
    run: &RunData,
    animation: &Animation,
    rgb: &mut [u8],
    (w, h): (u32, u32),
    (x, z): ((f64, f64), (f64, f64)),
    axes: &Axes,
) -> Result<Layout, String> {
    let root = BitMapBackend::with_buffer(rgb, (w, h)).into_drawing_area();
    let (head, plot, foot) = bands(&root, h);
    let (mut chart, view) = chart::equal_aspect(&plot, LAYOUT, x, z)?;
    let seen = match axes {
        Axes::Planar(bed) => {
            chart::draw_mesh(&mut chart, "x (m)", "z (m)", 12, (10, 8), 1)?;
            if let Some(bed) = bed {
                frames::draw_bed_side(&mut chart, bed, &view, 1)?;
            }
            ""
        }
        Axes::Oblique(cube, projection, bed) => {
            let pixel = |p| {
                let (u, v) = projection.project(p);
                view.to_pixel(u, v)
            };
            axes3::draw(&root, cube, projection, &pixel, 11, 1)?;
            if let Some(bed) = bed {
                let extent = ((cube.lo[0], cube.hi[0]), (cube.lo[1], cube.hi[1]));
                frames3::draw_patch(&mut chart, bed, extent, projection, 1, false)?;
            }
            ", oblique view"
        }
    };
    // The time goes above the platform, where the picture changes anyway
    // (only the rectangle that changed is stored), the name beside it.
    let font: TextStyle<'static> = style::bold(17.0).into();
    let width = |s: &str| {
        head.estimate_text_size(s, &font)
            .map(|(w, _)| w as i32)
            .map_err(message)
    };
    let size = (w, h);
    let w = w as i32;
    let half = width("t = 000.00 s")? / 2 + 4;
    let platform = view.to_pixel(run.node(0, 0).0, 0.0).0.round() as i32;
    let time_x = platform.clamp(half + 4, w - half - 4);
    let end = match run.end {
        End::Free => "free end",
        End::Fixed => "fixed end",
    };
    let name = format!("{} ({end}{seen})", run.name);
    let name_w = width(&name)?;
    let name_x = if 12 + name_w + 12 <= time_x - half || w - 12 - name_w - 12 < time_x + half {
        12
    } else {
        w - 12 - name_w
    };
    head.draw(&Text::new(name, (name_x, 6), font.clone()))
        .map_err(message)?;
    foot.draw(&Text::new(
        decimation_note(run, animation),
        (12, 4),
        (FONT, 13).into_font().color(&RGBColor(51, 51, 51)),
    ))
    .map_err(message)?;
    root.present().map_err(message)?;
    Ok(Layout { size, view, time_x })
}

/// What the footer says about the decimation.
pub fn decimation_note(run: &RunData, a: &Animation) -> String {
    let speed = if (a.speed - 1.0).abs() < 1e-9 {
        "real time".to_string()
    } else {
        format!("{}× real time", style::tick(a.speed))
    };
    let dt = run.frame_dt();
    let ratio = if dt > 0.0 { a.step / dt } else { 1.0 };
    let sampling = if (ratio - ratio.round()).abs() < 1e-6 {
        let r = ratio.round() as u64;
        if r == 1 {
            "every frame".to_string()
        } else {
            format!("1 frame in {r}")
        }
    } else {
        format!("1 frame every {}", style::seconds(a.step))
    };
    format!(
        "{} fps, {speed}: {sampling} of the run's {} ({} apart); viewer.html has them all",
        style::tick(a.fps),
        run.rows(),
        style::seconds(dt)
    )
}

fn draw_trail(
    rgb: &mut [u8],
    layout: &Layout,
    from: (f64, f64),
    to: (f64, f64),
) -> Result<(), String> {
    let (w, h) = layout.size;
    let root = BitMapBackend::with_buffer(rgb, (w, h)).into_drawing_area();
    let (_, plot, _) = bands(&root, h);
    let mut chart = chart_on(&plot, layout.view.x_range, layout.view.z_range)?;
    chart
        .draw_series(LineSeries::new([from, to], colour::TRAIL.stroke_width(1)))
        .map_err(message)?;
    root.present().map_err(message)
}

/// The cable, the platform and the terminal mass or anchor (the time is
/// drawn by [`Label::draw`]). Everything drawn is within [`Layout::bounds`].
/// The pixels of the cable are added to `cable` (see [`pack`](crate::gif_frame::pack)).
fn draw_frame(
    run: &RunData,
    row: usize,
    touchdown: Option<usize>,
    rgb: &mut [u8],
    layout: &Layout,
    cable: &mut Vec<u32>,
) -> Result<(), String> {
    let (w, h) = layout.size;
    // The cable: two pixels thick through the pixels plotters would put the
    // nodes on (plotters fills the outline of a thick line as a polygon,
    // which costs more than everything else in a frame).
    let v = &layout.view;
    let clip = (
        v.px.0.min(v.px.1) as i32..=v.px.0.max(v.px.1) as i32,
        v.py.0.min(v.py.1) as i32..=v.py.0.max(v.py.1) as i32,
    );
    let mut from = layout.backend(run.node(row, 0));
    for k in 1..run.nodes {
        let to = layout.backend(run.node(row, k));
        thick_line(rgb, w as usize, &clip, from, to, colour::CABLE, cable);
        from = to;
    }
    let root = BitMapBackend::with_buffer(rgb, (w, h)).into_drawing_area();
    let (_, plot, _) = bands(&root, h);
    let mut chart = chart_on(&plot, layout.view.x_range, layout.view.z_range)?;
    if let Some(k) = touchdown {
        let diamond = EmptyElement::at(run.node(row, k))
            + Polygon::new(
                vec![(0, -5), (5, 0), (0, 5), (-5, 0)],
                colour::TOUCHDOWN.filled(),
            );
        chart.draw_series([diamond]).map_err(message)?;
    }
    let platform = EmptyElement::at(run.node(row, 0))
        + Rectangle::new([(-7, -4), (7, 4)], colour::PLATFORM.filled());
    chart.draw_series([platform]).map_err(message)?;
    match run.end {
        End::Free => {
            let mass =
                EmptyElement::at(run.tip(row)) + Circle::new((0, 0), 5, colour::MASS.filled());
            chart.draw_series([mass]).map_err(message)?;
        }
        End::Fixed => {
            let anchor = EmptyElement::at(run.tip(row))
                + TriangleMarker::new((0, 0), 7, colour::ANCHOR.filled());
            chart.draw_series([anchor]).map_err(message)?;
        }
    }
    root.present().map_err(message)
}

#[cfg(test)]
#[path = "anim_tests.rs"]
mod tests;
