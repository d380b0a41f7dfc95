//! `animation.gif`: the motion, decimated to a steady frame rate.
//!
//! The axes are drawn once; each frame copies them, adds the cable, the
//! markers and the time, maps the pixels onto a fixed palette (a 6×6×6 colour
//! cube and a grey ramp: every colour drawn here is on it) and stores only the
//! rectangle that changed since the previous frame, with unchanged pixels
//! transparent. That keeps the file small and the encoding quick.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::chart::{self, Area, Chart, Frame, message};
use crate::data::{End, RunData};
use crate::style::{self, FONT, colour};
use crate::{ANIMATION_GIF, Animation, PlotError, PlotOptions, Progress, Stage, View};

/// The rendered GIF file.
pub struct Output {
    /// Its bytes.
    pub bytes: Vec<u8>,
    /// How it samples the run.
    pub animation: Animation,
    /// Where metres land in each frame.
    pub view: View,
}

/// Threads that compress frames.
const COMPRESSORS: usize = 2;

/// The palette index that marks "as in the previous frame".
const TRANSPARENT: u8 = 255;
const HEADER: u32 = 30;
const FOOTER: u32 = 24;
const LAYOUT: Frame = Frame {
    margin: 10,
    x_labels: 34,
    y_labels: 52,
};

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
    let mut frames = (span / step + 1e-6).floor() as usize + 1;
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

/// Draws `animation.gif`.
pub fn render(
    run: &RunData,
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
    let b = run.bounds(0..run.rows());
    let x = style::padded(b.0, b.1, 0.04, 1.0);
    let z = style::padded(b.2, b.3, 0.04, 1.0);

    // The background: title, axes, decimation note.
    let mut background = vec![255u8; w as usize * h as usize * 3];
    let (view, time_x) =
        draw_background(run, &animation, &mut background, (w, h), x, z).map_err(draw_error)?;
    let (x, z) = (view.x_range, view.z_range);

    let palette = Palette::new();
    let frames = rows.len();
    let mut out = Vec::new();
    // Drawing and finding what changed happen here; LZW compression on
    // `COMPRESSORS` threads, frame k on thread k % COMPRESSORS; the writer
    // takes the compressed frames back in order.
    let channel = || std::sync::mpsc::sync_channel::<gif::Frame<'static>>(4);
    let (send, inputs): (Vec<_>, Vec<_>) = (0..COMPRESSORS).map(|_| channel()).unzip();
    let (outputs, compressed): (Vec<_>, Vec<_>) = (0..COMPRESSORS).map(|_| channel()).unzip();
    std::thread::scope(|scope| {
        for (input, output) in inputs.into_iter().zip(outputs) {
            scope.spawn(move || {
                for mut frame in input {
                    frame.make_lzw_pre_encoded();
                    if output.send(frame).is_err() {
                        break;
                    }
                }
            });
        }
        let writer = scope.spawn(|| write_gif(&mut out, (w, h), &palette.rgb, compressed));
        let drawn = (|| {
            let mut with_trail = background.clone();
            let mut rgb = background.clone();
            let mut previous = background.clone();
            let mut last_tip: Option<(f64, f64)> = None;
            for (k, &row) in rows.iter().enumerate() {
                let tip = run.tip(row);
                if let Some(from) = last_tip {
                    draw_trail(&mut with_trail, (w, h), x, z, from, tip)?;
                }
                last_tip = Some(tip);
                rgb.copy_from_slice(&with_trail);
                draw_frame(run, row, &mut rgb, (w, h), (x, z), time_x)?;
                let frame = if k == 0 {
                    let mut indexed = vec![0u8; w as usize * h as usize];
                    palette.map(&rgb, &mut indexed);
                    gif::Frame {
                        width: w as u16,
                        height: h as u16,
                        buffer: std::borrow::Cow::Owned(indexed),
                        ..gif::Frame::default()
                    }
                } else {
                    changed(&palette, &previous, &rgb, (w, h))
                };
                let frame = gif::Frame {
                    delay: animation.delay_cs,
                    ..frame
                };
                if send[k % COMPRESSORS].send(frame).is_err() {
                    // The writer stopped on an error, which it returns.
                    break;
                }
                std::mem::swap(&mut previous, &mut rgb);
                if k % 25 == 0 || k + 1 == frames {
                    progress(Progress {
                        stage: Stage::Animation,
                        done: k + 1,
                        total: frames,
                    });
                }
            }
            drop(send);
            Ok(())
        })();
        let written = writer.join().unwrap_or_else(|_| {
            Err(gif::EncodingError::Io(std::io::Error::other(
                "the GIF writer panicked",
            )))
        });
        drawn.map_err(draw_error)?;
        written.map_err(gif_error)
    })?;
    Ok(Output {
        bytes: out,
        animation,
        view,
    })
}

/// Writes the compressed frames, taking them from the compressors in turn.
fn write_gif(
    out: &mut Vec<u8>,
    (w, h): (u32, u32),
    palette: &[u8],
    compressed: Vec<std::sync::mpsc::Receiver<gif::Frame<'static>>>,
) -> Result<(), gif::EncodingError> {
    let mut encoder = gif::Encoder::new(out, w as u16, h as u16, palette)?;
    encoder.set_repeat(gif::Repeat::Infinite)?;
    for k in 0.. {
        let Ok(frame) = compressed[k % compressed.len()].recv() else {
            break;
        };
        encoder.write_lzw_pre_encoded_frame(&frame)?;
    }
    encoder.into_inner()?;
    Ok(())
}

/// The part of `current` that differs from `previous` (both RGB), mapped onto
/// the palette, with the pixels that did not change transparent (a 1×1
/// transparent frame if nothing changed).
fn changed(
    palette: &Palette,
    previous: &[u8],
    current: &[u8],
    (w, h): (u32, u32),
) -> gif::Frame<'static> {
    let (w, h) = (w as usize, h as usize);
    let (mut x0, mut x1, mut y0, mut y1) = (w, 0, h, 0);
    for y in 0..h {
        let a = &previous[3 * y * w..3 * (y + 1) * w];
        let b = &current[3 * y * w..3 * (y + 1) * w];
        if a == b {
            continue;
        }
        let first = a.iter().zip(b).position(|(p, q)| p != q).unwrap_or(0) / 3;
        let last = w
            - 1
            - a.iter()
                .rev()
                .zip(b.iter().rev())
                .position(|(p, q)| p != q)
                .unwrap_or(0)
                / 3;
        x0 = x0.min(first);
        x1 = x1.max(last);
        y0 = y0.min(y);
        y1 = y;
    }
    if x0 > x1 {
        return gif::Frame {
            width: 1,
            height: 1,
            transparent: Some(TRANSPARENT),
            buffer: std::borrow::Cow::Owned(vec![TRANSPARENT]),
            ..gif::Frame::default()
        };
    }
    let mut sub = Vec::with_capacity((x1 - x0 + 1) * (y1 - y0 + 1));
    for y in y0..=y1 {
        let a = &previous[3 * (y * w + x0)..3 * (y * w + x1 + 1)];
        let b = &current[3 * (y * w + x0)..3 * (y * w + x1 + 1)];
        sub.extend(a.chunks_exact(3).zip(b.chunks_exact(3)).map(|(p, q)| {
            if p == q {
                TRANSPARENT
            } else {
                palette.index(q[0], q[1], q[2])
            }
        }));
    }
    gif::Frame {
        left: x0 as u16,
        top: y0 as u16,
        width: (x1 - x0 + 1) as u16,
        height: (y1 - y0 + 1) as u16,
        transparent: Some(TRANSPARENT),
        buffer: std::borrow::Cow::Owned(sub),
        ..gif::Frame::default()
    }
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
    ChartBuilder::on(plot)
        .margin(LAYOUT.margin)
        .x_label_area_size(LAYOUT.x_labels)
        .y_label_area_size(LAYOUT.y_labels)
        .build_cartesian_2d(x.0..x.1, z.0..z.1)
        .map_err(message)
}

fn draw_background(
    run: &RunData,
    animation: &Animation,
    rgb: &mut [u8],
    (w, h): (u32, u32),
    x: (f64, f64),
    z: (f64, f64),
) -> Result<(View, i32), String> {
    let root = BitMapBackend::with_buffer(rgb, (w, h)).into_drawing_area();
    root.fill(&WHITE).map_err(message)?;
    let (head, plot, foot) = bands(&root, h);
    let (mut chart, view) = chart::equal_aspect(&plot, LAYOUT, x, z)?;
    chart::draw_mesh(&mut chart, "x (m)", "z (m)", 12, (10, 8), 1)?;
    // The time goes above the platform, where the picture changes anyway
    // (only the rectangle that changed is stored), the name beside it.
    let font: TextStyle = style::bold(17.0).into();
    let width = |s: &str| {
        head.estimate_text_size(s, &font)
            .map(|(w, _)| w as i32)
            .map_err(message)
    };
    let w = w as i32;
    let half = width("t = 000.00 s")? / 2 + 4;
    let platform = view.to_pixel(run.node(0, 0).0, 0.0).0.round() as i32;
    let time_x = platform.clamp(half + 4, w - half - 4);
    let end = match run.end {
        End::Free => "free end",
        End::Fixed => "fixed end",
    };
    let name = format!("{} ({end})", run.name);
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
    Ok((view, time_x))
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
    (w, h): (u32, u32),
    x: (f64, f64),
    z: (f64, f64),
    from: (f64, f64),
    to: (f64, f64),
) -> Result<(), String> {
    let root = BitMapBackend::with_buffer(rgb, (w, h)).into_drawing_area();
    let (_, plot, _) = bands(&root, h);
    let mut chart = chart_on(&plot, x, z)?;
    chart
        .draw_series(LineSeries::new([from, to], colour::TRAIL.stroke_width(1)))
        .map_err(message)?;
    root.present().map_err(message)
}

fn draw_frame(
    run: &RunData,
    row: usize,
    rgb: &mut [u8],
    (w, h): (u32, u32),
    (x, z): ((f64, f64), (f64, f64)),
    time_x: i32,
) -> Result<(), String> {
    let root = BitMapBackend::with_buffer(rgb, (w, h)).into_drawing_area();
    let (head, plot, _) = bands(&root, h);
    let mut chart = chart_on(&plot, x, z)?;
    chart
        .draw_series(LineSeries::new(
            (0..run.nodes).map(|k| run.node(row, k)),
            colour::CABLE.stroke_width(2),
        ))
        .map_err(message)?;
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
    let centred = TextStyle::from(style::bold(17.0)).pos(Pos::new(HPos::Center, VPos::Top));
    head.draw(&Text::new(
        format!("t = {:.2} s", run.t[row]),
        (time_x, 6),
        centred,
    ))
    .map_err(message)?;
    root.present().map_err(message)
}

/// The fixed palette: a 6×6×6 colour cube (indices 0..216), a grey ramp
/// (216..255) and the transparent index 255.
struct Palette {
    rgb: Vec<u8>,
    /// Cube level of each channel value.
    level: [u8; 256],
    /// Palette index of each grey value.
    grey: [u8; 256],
}

impl Palette {
    fn new() -> Palette {
        let mut rgb = Vec::with_capacity(768);
        for r in 0..6u8 {
            for g in 0..6u8 {
                for b in 0..6u8 {
                    rgb.extend([r * 51, g * 51, b * 51]);
                }
            }
        }
        let mut greys: Vec<(u8, u8)> = (0..6u8).map(|i| (i * 51, i * 43)).collect();
        for i in 1..40u32 {
            let v = (i * 255 / 40) as u8;
            rgb.extend([v, v, v]);
            greys.push((v, (215 + i) as u8));
        }
        rgb.extend([255, 0, 255]); // transparent
        let mut level = [0u8; 256];
        let mut grey = [0u8; 256];
        for v in 0..256usize {
            level[v] = ((v + 25) / 51) as u8;
            grey[v] = greys
                .iter()
                .min_by_key(|(g, _)| (i32::from(*g) - v as i32).abs())
                .map_or(0, |&(_, index)| index);
        }
        Palette { rgb, level, grey }
    }

    fn index(&self, r: u8, g: u8, b: u8) -> u8 {
        let (lo, hi) = (r.min(g).min(b), r.max(g).max(b));
        if hi - lo < 12 {
            let mean = (u16::from(r) + u16::from(g) + u16::from(b)) / 3;
            self.grey[mean as usize]
        } else {
            let l = |v: u8| self.level[v as usize];
            l(r) * 36 + l(g) * 6 + l(b)
        }
    }

    fn map(&self, rgb: &[u8], out: &mut [u8]) {
        for (o, p) in out.iter_mut().zip(rgb.chunks_exact(3)) {
            *o = self.index(p[0], p[1], p[2]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_palette_holds_the_colours_drawn() {
        let p = Palette::new();
        assert_eq!(p.rgb.len(), 768);
        for c in [
            colour::CABLE,
            colour::TRAIL,
            colour::PLATFORM,
            colour::MASS,
            colour::ANCHOR,
            WHITE,
            BLACK,
        ] {
            let i = usize::from(p.index(c.0, c.1, c.2));
            assert_eq!(&p.rgb[3 * i..3 * i + 3], &[c.0, c.1, c.2], "{c:?}");
        }
        let i = usize::from(p.index(128, 128, 128));
        assert!((i32::from(p.rgb[3 * i]) - 128).abs() <= 4);
    }
}
