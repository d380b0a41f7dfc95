//! `frames.png`: the configurations at a fixed interval, overlaid and coloured
//! by time, as in the paper's Figs. 4 and 5.

use plotters::prelude::*;

use crate::bed::Bed;
use crate::chart::{self, Area, Chart, Frame, Pass, message};
use crate::data::{End, RunData};
use crate::style::{self, colour, seconds, time_colour};
use crate::{FRAMES_PNG, PlotError, PlotOptions, View, raster};

/// At most this many blocks in the colour bar; more times get a gradient.
const MAX_BLOCKS: usize = 32;

/// The most configurations `frames.png` overlays (and the times it looks
/// a row up for): far more than can be told apart.
pub const MAX_OVERLAY: usize = 100_000;

/// How many intervals after the first configuration `frames.png` overlays
/// between `t0` and `t1` (NaN for no interval): its configurations less one,
/// refused from [`MAX_OVERLAY`] on.
pub fn overlay_steps(t0: f64, t1: f64, interval: f64) -> f64 {
    (t1 - t0) / interval + 1e-6
}

/// The rows nearest `t0, t0 + interval, ...` up to the last row; an error
/// (naming `frames`, the path of `frames.csv`) if there would be more than
/// [`MAX_OVERLAY`] of those times.
pub fn overlay_rows(run: &RunData, interval: f64, frames: &str) -> Result<Vec<usize>, PlotError> {
    let t0 = run.t[0];
    let t1 = run.t[run.rows() - 1];
    let times = overlay_steps(t0, t1, interval);
    if times.is_nan() || times >= MAX_OVERLAY as f64 {
        return Err(PlotError::Options(format!(
            "an interval of {} over t = {t0} s (data row 1) to {t1} s (data row {}) of {frames} \
             is more than {MAX_OVERLAY} configurations for {FRAMES_PNG}: choose a longer interval",
            seconds(interval),
            run.rows()
        )));
    }
    let count = times.floor() as usize;
    let mut rows: Vec<usize> = (0..=count)
        .map(|k| run.nearest_row(t0 + k as f64 * interval))
        .collect();
    rows.dedup();
    Ok(rows)
}

/// Draws `frames.png` of the rows `rows` ([`overlay_rows`]): its bytes, the
/// times shown and the pixel map. `big` is room for the picture at
/// [`style::SUPERSAMPLE`] times its size (kept from one picture to the
/// next: a fresh one costs page faults).
pub fn render(
    run: &RunData,
    rows: &[usize],
    interval: f64,
    opts: &PlotOptions,
    big: &mut Vec<u8>,
) -> Result<(Vec<u8>, Vec<f64>, View), PlotError> {
    let times: Vec<f64> = rows.iter().map(|&i| run.t[i]).collect();
    let (w, h) = opts.frames_size;
    let s = style::SUPERSAMPLE;
    let small = w as usize * h as usize * 3;
    let big = raster::sized(big, small * (s * s) as usize, small);
    let draw_error = |message| PlotError::Draw {
        file: FRAMES_PNG,
        message,
    };
    // The mesh at the final size in the end of `big`, doubled into all of
    // it, then the rest at the large size (see `chart::Pass`).
    let tail = big.len() - small;
    draw(run, rows, interval, &mut big[tail..], (w, h), 1, Pass::Mesh).map_err(draw_error)?;
    raster::upsample_in_place(big, w, h, s);
    let view = draw(run, rows, interval, big, (w, h), s, Pass::Rest).map_err(draw_error)?;
    let rgb = raster::shrink(big, w * s, h * s, s);
    let png = raster::encode_png(FRAMES_PNG, rgb, w, h)?;
    Ok((png, times, view.shrunk(s)))
}

/// Draws one pass of the picture, `w × h` pixels drawn `s` times larger, on
/// `rgb` (white, or the mesh for [`Pass::Rest`]).
fn draw(
    run: &RunData,
    rows: &[usize],
    interval: f64,
    rgb: &mut [u8],
    (w, h): (u32, u32),
    s: u32,
    pass: Pass,
) -> Result<View, String> {
    let root = BitMapBackend::with_buffer(rgb, (w * s, h * s)).into_drawing_area();
    let (head, body) = root.split_vertically(64 * s);
    let (t_first, t_last) = (run.t[rows[0]], run.t[rows[rows.len() - 1]]);
    if pass == Pass::Rest {
        draw_head(run, rows, interval, &head, s, PLANAR_AXES)?;
    }

    let side_width = 200.min(w / 3) * s;
    let (plot, side) = body.split_horizontally(w * s - side_width);
    let b = run.bounds(rows.iter().copied());
    let b = run.seabed.map_or(b, |bed| bed.extend_planar(b));
    let x = style::padded(b.0, b.1, 0.04, 1.0);
    let z = style::padded(b.2, b.3, 0.04, 1.0);
    let layout = Frame {
        margin: 15,
        x_labels: 55,
        y_labels: 80,
    }
    .scaled(s);
    let (mut chart, view) = chart::equal_aspect(&plot, layout, x, z)?;
    if pass == Pass::Mesh {
        chart::draw_mesh(&mut chart, "x (m)", "z (m)", 18, (12, 12), s)?;
        root.present().map_err(message)?;
        return Ok(view);
    }

    let fraction = |t: f64| {
        if t_last > t_first {
            (t - t_first) / (t_last - t_first)
        } else {
            0.0
        }
    };
    if let Some(bed) = &run.seabed {
        draw_bed_side(&mut chart, bed, &view, s)?;
    }
    let touchdowns = run.touchdowns(rows);
    draw_configurations(&mut chart, run, rows, &touchdowns, &fraction, s)?;
    draw_side(&side, legend(run), &times_of(run, rows), fraction, s)?;
    root.present().map_err(message)?;
    Ok(view)
}

/// The axes of a planar run, as the line under the title names them.
const PLANAR_AXES: &str = "x horizontal, z up, origin at the hang-off";

/// What the legend beside the colour bar shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Legend {
    /// The terminal mass or the anchor.
    pub end: End,
    /// The seabed and the touchdown marker.
    pub seabed: bool,
}

/// The legend of `run`'s pictures.
pub fn legend(run: &RunData) -> Legend {
    Legend {
        end: run.end,
        seabed: run.seabed.is_some(),
    }
}

/// The seabed seen from the side, on a chart whose pixel map is `view`:
/// the sandy ground below its line, and the line.
pub fn draw_bed_side(
    chart: &mut Chart<'_, '_>,
    bed: &Bed,
    view: &View,
    s: u32,
) -> Result<(), String> {
    let (line, ground) = bed.side(view.x_range, view.z_range);
    if ground.len() >= 3 {
        chart
            .draw_series([Polygon::new(ground, colour::SEABED.filled())])
            .map_err(message)?;
    }
    if let Some([a, b]) = line {
        chart
            .draw_series(LineSeries::new(
                [a, b],
                colour::SEABED_LINE.stroke_width(2 * s),
            ))
            .map_err(message)?;
    }
    Ok(())
}

/// The touchdown marker at `p` on `chart`: a diamond in
/// [`colour::TOUCHDOWN`], edged in `edge`; `s` pixels per final pixel.
pub fn draw_touchdown(
    chart: &mut Chart<'_, '_>,
    p: (f64, f64),
    edge: RGBColor,
    s: u32,
) -> Result<(), String> {
    let r = 6 * s as i32;
    let diamond = vec![(0, -r), (r, 0), (0, r), (-r, 0)];
    let mut outline = diamond.clone();
    outline.push((0, -r));
    let marker = EmptyElement::at(p)
        + Polygon::new(diamond, colour::TOUCHDOWN.filled())
        + PathElement::new(outline, edge.stroke_width(s));
    chart.draw_series([marker]).map_err(message)?;
    Ok(())
}

/// The configurations of `rows` on `chart`, each in the colour of
/// `fraction` of its time, and over them the touchdown points
/// (`touchdowns`, one for each of `rows`, or none), the platform and the
/// terminal mass or anchor; `s` pixels per final pixel.
pub fn draw_configurations(
    chart: &mut Chart<'_, '_>,
    run: &RunData,
    rows: &[usize],
    touchdowns: &[Option<usize>],
    fraction: &dyn Fn(f64) -> f64,
    s: u32,
) -> Result<(), String> {
    let si = s as i32;
    for &i in rows {
        let c = time_colour(fraction(run.t[i]));
        chart
            .draw_series(LineSeries::new(
                (0..run.nodes).map(|k| run.node(i, k)),
                c.stroke_width(2 * s),
            ))
            .map_err(message)?;
    }
    for (&i, td) in rows.iter().zip(touchdowns) {
        if let Some(k) = *td {
            let c = time_colour(fraction(run.t[i]));
            draw_touchdown(chart, run.node(i, k), c, s)?;
        }
    }
    // Markers on top of every line: the platform (a box at the hang-off) and
    // the terminal mass (a disc), in each configuration's colour.
    let (bw, bh) = (8 * si, 5 * si);
    for &i in rows {
        let c = time_colour(fraction(run.t[i]));
        let platform = EmptyElement::at(run.node(i, 0))
            + Rectangle::new([(-bw, -bh), (bw, bh)], c.filled())
            + Rectangle::new([(-bw, -bh), (bw, bh)], colour::PLATFORM.stroke_width(2 * s));
        chart.draw_series([platform]).map_err(message)?;
        if run.end == End::Free {
            let mass = EmptyElement::at(run.tip(i))
                + Circle::new((0, 0), 6 * si, c.filled())
                + Circle::new((0, 0), 6 * si, colour::MASS.stroke_width(2 * s));
            chart.draw_series([mass]).map_err(message)?;
        }
    }
    if run.end == End::Fixed {
        let anchor = EmptyElement::at(run.tip(rows[0]))
            + TriangleMarker::new((0, 0), 10 * si, colour::ANCHOR.filled());
        chart.draw_series([anchor]).map_err(message)?;
    }
    Ok(())
}

/// The title and the line under it, which ends with `axes`.
pub fn draw_head(
    run: &RunData,
    rows: &[usize],
    interval: f64,
    head: &Area<'_>,
    s: u32,
    axes: &str,
) -> Result<(), String> {
    let (si, sf) = (s as i32, f64::from(s));
    let (t_first, t_last) = (run.t[rows[0]], run.t[rows[rows.len() - 1]]);
    let end = match run.end {
        End::Free => "free end",
        End::Fixed => "fixed end",
    };
    head.draw(&Text::new(
        format!("{}: configurations every {}", run.name, seconds(interval)),
        (20 * si, 8 * si),
        style::bold(24.0 * sf),
    ))
    .map_err(message)?;
    head.draw(&Text::new(
        format!(
            "{end}, {} links, t = {} to {} ({} configurations); {axes}",
            run.nodes - 1,
            style::tick(t_first),
            seconds(t_last),
            rows.len()
        ),
        (20 * si, 40 * si),
        style::regular(16.0 * sf).color(&RGBColor(80, 80, 80)),
    ))
    .map_err(message)
}

pub fn times_of(run: &RunData, rows: &[usize]) -> Vec<f64> {
    rows.iter().map(|&i| run.t[i]).collect()
}

/// The colour bar of the times shown, and the legend of the markers.
pub fn draw_side(
    side: &Area<'_>,
    legend: Legend,
    times: &[f64],
    fraction: impl Fn(f64) -> f64,
    s: u32,
) -> Result<(), String> {
    let si = s as i32;
    let (_, h) = side.dim_in_pixel();
    let h = h as i32 / si;
    let label = style::regular(16.0 * f64::from(s));
    // All positions below are in final pixels, scaled when drawn.
    let at = |(x, y): (i32, i32)| (x * si, y * si);
    let text = |s: String, p: (i32, i32)| {
        side.draw(&Text::new(s, at(p), label.clone()))
            .map_err(message)
    };
    let rect = |a: (i32, i32), b: (i32, i32), style: ShapeStyle| {
        side.draw(&Rectangle::new([at(a), at(b)], style))
            .map_err(message)
    };
    text("time".into(), (20, 14))?;
    let (top, bottom) = (44, (h - 190).max(120));
    let (left, right) = (20, 48);
    let n = times.len();
    if n <= MAX_BLOCKS {
        let block = f64::from(bottom - top) / n as f64;
        let every = n.div_ceil(16);
        for (k, &t) in times.iter().enumerate() {
            let y0 = top + (k as f64 * block).round() as i32;
            let y1 = top + ((k + 1) as f64 * block).round() as i32;
            rect((left, y0), (right, y1), time_colour(fraction(t)).filled())?;
            if k % every == 0 || k == n - 1 {
                text(seconds(t), (right + 8, (y0 + y1) / 2 - 8))?;
            }
        }
    } else {
        for y in top..bottom {
            let u = f64::from(y - top) / f64::from(bottom - top - 1).max(1.0);
            rect((left, y), (right, y + 1), time_colour(u).filled())?;
        }
        let (t0, t1) = (times[0], times[n - 1]);
        for k in 0..=5 {
            let u = f64::from(k) / 5.0;
            let y = top + (u * f64::from(bottom - top - 1)).round() as i32;
            text(seconds(t0 + u * (t1 - t0)), (right + 8, y - 8))?;
        }
    }
    rect((left, top), (right, bottom), BLACK.stroke_width(s))?;

    // The legend.
    let mut y = bottom + 36;
    let swatch = time_colour(0.5);
    side.draw(&PathElement::new(
        vec![at((left - 6, y)), at((left + 22, y))],
        swatch.stroke_width(2 * s),
    ))
    .map_err(message)?;
    text("cable".into(), (left + 32, y - 8))?;
    y += 30;
    rect((left, y - 5), (left + 16, y + 5), swatch.filled())?;
    rect(
        (left, y - 5),
        (left + 16, y + 5),
        colour::PLATFORM.stroke_width(2 * s),
    )?;
    text("platform".into(), (left + 32, y - 8))?;
    y += 30;
    match legend.end {
        End::Free => {
            side.draw(&Circle::new(at((left + 8, y)), 6 * si, swatch.filled()))
                .map_err(message)?;
            side.draw(&Circle::new(
                at((left + 8, y)),
                6 * si,
                colour::MASS.stroke_width(2 * s),
            ))
            .map_err(message)?;
            text("terminal mass".into(), (left + 32, y - 8))?;
        }
        End::Fixed => {
            side.draw(&TriangleMarker::new(
                at((left + 8, y)),
                10 * si,
                colour::ANCHOR.filled(),
            ))
            .map_err(message)?;
            text("anchor".into(), (left + 32, y - 8))?;
        }
    }
    if legend.seabed {
        y += 30;
        rect(
            (left - 4, y - 2),
            (left + 20, y + 8),
            colour::SEABED.filled(),
        )?;
        side.draw(&PathElement::new(
            vec![at((left - 4, y - 2)), at((left + 20, y - 2))],
            colour::SEABED_LINE.stroke_width(2 * s),
        ))
        .map_err(message)?;
        text("seabed".into(), (left + 32, y - 8))?;
        y += 30;
        let r = 6 * si;
        let c = at((left + 8, y));
        side.draw(&Polygon::new(
            vec![
                (c.0, c.1 - r),
                (c.0 + r, c.1),
                (c.0, c.1 + r),
                (c.0 - r, c.1),
            ],
            colour::TOUCHDOWN.filled(),
        ))
        .map_err(message)?;
        text("touchdown".into(), (left + 32, y - 8))?;
    }
    Ok(())
}
