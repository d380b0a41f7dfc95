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
use plotters::style::FontDesc;

use crate::chart::{self, Area, Chart, Frame, message};
use crate::data::{End, RunData};
use crate::style::{self, FONT, colour};
use crate::{ANIMATION_GIF, Animation, PlotError, PlotOptions, Progress, Stage, View, lzw};

/// The rendered GIF file.
pub struct Output {
    /// Its bytes.
    pub bytes: Vec<u8>,
    /// How it samples the run.
    pub animation: Animation,
    /// Where metres land in each frame.
    pub view: View,
}

/// The palette index that marks "as in the previous frame".
const TRANSPARENT: u8 = 255;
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

/// A rectangle of pixels: columns `x0..x1`, rows `y0..y1`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Rect {
    x0: i32,
    y0: i32,
    x1: i32,
    y1: i32,
}

impl Rect {
    const EMPTY: Rect = Rect {
        x0: i32::MAX,
        y0: i32::MAX,
        x1: i32::MIN,
        y1: i32::MIN,
    };

    /// The pixels within `pad` of the points.
    fn around(points: impl IntoIterator<Item = (f64, f64)>, pad: f64) -> Rect {
        let mut r = Rect::EMPTY;
        for (x, y) in points {
            r = r.union(Rect {
                x0: (x - pad).floor() as i32,
                y0: (y - pad).floor() as i32,
                x1: (x + pad).ceil() as i32 + 1,
                y1: (y + pad).ceil() as i32 + 1,
            });
        }
        r
    }

    fn union(self, o: Rect) -> Rect {
        Rect {
            x0: self.x0.min(o.x0),
            y0: self.y0.min(o.y0),
            x1: self.x1.max(o.x1),
            y1: self.y1.max(o.y1),
        }
    }

    /// As `usize` ranges within a `w × h` picture (empty ranges if outside).
    fn clipped(self, (w, h): (u32, u32)) -> (std::ops::Range<usize>, std::ops::Range<usize>) {
        let clamp = |v: i32, hi: u32| v.clamp(0, hi as i32) as usize;
        let (x0, x1) = (clamp(self.x0, w), clamp(self.x1, w));
        let (y0, y1) = (clamp(self.y0, h), clamp(self.y1, h));
        (x0..x1.max(x0), y0..y1.max(y0))
    }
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
    /// besides the cable: the platform, the terminal mass or anchor, and the
    /// time (`label_width` pixels wide).
    fn boxes(&self, run: &RunData, row: usize, label_width: i32) -> [Rect; 3] {
        let marker = |p| Rect::around([self.pixel(p)], MARKER + PAD);
        let half = label_width / 2 + PAD as i32 + 1;
        let time = Rect {
            x0: self.time_x - half,
            y0: 0,
            x1: self.time_x + half + 1,
            y1: HEADER as i32,
        };
        [marker(run.node(row, 0)), marker(run.tip(row)), time]
    }
}

/// A pixel of a glyph: offset from the pen position, and weight (of 256;
/// 256 sets the pixel black).
type GlyphPixel = (i32, i32, u64);

/// The time written on each frame, drawn from glyphs rasterised once.
///
/// Plotters rasterises every glyph of every string it draws; here each
/// character's pixels (plotters' own, at the pen position plotters uses) are
/// kept and blended in as plotters' bitmap backend blends black into a
/// pixel, so a label comes out the same, pixel for pixel, for a fraction of
/// the work.
struct Label {
    font: FontDesc<'static>,
    /// The widths of the texts laid out so far (the labels of successive
    /// frames share most of their beginnings).
    widths: std::collections::HashMap<String, i32>,
    /// Each character drawn so far and its pixels.
    glyphs: Vec<(char, Vec<GlyphPixel>)>,
}

impl Label {
    fn new() -> Label {
        Label {
            font: style::bold(17.0),
            widths: std::collections::HashMap::new(),
            glyphs: Vec::new(),
        }
    }

    /// The width of `text` in pixels, as plotters lays it out.
    fn width(&mut self, text: &str) -> Result<i32, String> {
        if let Some(&w) = self.widths.get(text) {
            return Ok(w);
        }
        let (w, _) = self.font.box_size(text).map_err(message)?;
        self.widths.insert(text.to_string(), w as i32);
        Ok(w as i32)
    }

    fn glyph(&mut self, c: char) -> Result<&[GlyphPixel], String> {
        let i = match self.glyphs.iter().position(|(g, _)| *g == c) {
            Some(i) => i,
            None => {
                let mut pixels = Vec::new();
                self.font
                    .draw(c.encode_utf8(&mut [0; 4]), (0, 0), |x, y, a| {
                        // As the bitmap backend's `draw_pixel` takes alpha.
                        let alpha = f64::from(a);
                        if alpha >= 1.0 - 1.0 / 256.0 {
                            pixels.push((x, y, 256));
                        } else if alpha > 0.0 {
                            pixels.push((x, y, (alpha * 256.0).floor() as u64));
                        }
                        Ok::<(), ()>(())
                    })
                    .map_err(message)?
                    .map_err(|()| "glyph".to_string())?;
                self.glyphs.push((c, pixels));
                self.glyphs.len() - 1
            }
        };
        Ok(&self.glyphs[i].1)
    }

    /// Draws `text` (`width` pixels wide) in black, centred on column
    /// `centre` with its top at row `top`, as plotters draws a `Text` with
    /// this font anchored at its top centre.
    fn draw(
        &mut self,
        rgb: &mut [u8],
        (w, h): (u32, u32),
        text: &str,
        width: i32,
        (centre, top): (i32, i32),
    ) -> Result<(), String> {
        let left = centre - width / 2;
        // Pen positions first: plotters advances the pen by the laid-out
        // width of the text so far (the label's characters are not kerned).
        let mut pens = Vec::with_capacity(text.len());
        for (i, _) in text.char_indices() {
            pens.push(if i == 0 { 0 } else { self.width(&text[..i])? });
        }
        for (c, pen) in text.chars().zip(pens) {
            for &(x, y, a) in self.glyph(c)? {
                let (x, y) = (left + pen + x, top + y);
                if x >= 0 && x < w as i32 && y >= 0 && y < h as i32 {
                    let at = 3 * (y as usize * w as usize + x as usize);
                    for v in &mut rgb[at..at + 3] {
                        *v = if a == 256 {
                            0
                        } else {
                            *v - (u64::from(*v) * a / 256) as u8
                        };
                    }
                }
            }
        }
        Ok(())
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
    let (mut background, layout) = background(run, &animation, opts).map_err(draw_error)?;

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
        new.boxes = layout.boxes(run, row, label_width);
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
        draw_frame(run, row, &mut work, &layout, &mut new.cable).map_err(draw_error)?;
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
    })
}

/// What a frame draws over the background: the cable's pixels (see
/// [`pack`]), and boxes around the rest.
#[derive(Default)]
struct Drawn {
    cable: Vec<u32>,
    boxes: [Rect; 3],
}

impl Default for Rect {
    fn default() -> Rect {
        Rect::EMPTY
    }
}

/// A pixel `(x, y)` as one number, `y << 16 | x`.
fn pack(x: usize, y: usize) -> u32 {
    (y << 16 | x) as u32
}

/// The pixel packed by [`pack`].
fn unpack(p: u32) -> (usize, usize) {
    ((p & 0xffff) as usize, (p >> 16) as usize)
}

/// Finds where `current` differs from `shown` (both RGB, `w × h`) among
/// the given pixels (see [`pack`]) and within the given boxes, and makes
/// `shown` the same there: the pixels that changed, in `changes`.
fn compare(
    shown: &mut [u8],
    current: &[u8],
    (w, h): (usize, usize),
    pixels: impl Iterator<Item = u32>,
    rects: impl Iterator<Item = Rect>,
    changes: &mut Vec<u32>,
) {
    for p in pixels {
        let (x, y) = unpack(p);
        let at = 3 * (y * w + x);
        if shown[at..at + 3] != current[at..at + 3] {
            shown[at..at + 3].copy_from_slice(&current[at..at + 3]);
            changes.push(p);
        }
    }
    for r in rects {
        let (xs, ys) = r.clipped((w as u32, h as u32));
        for y in ys {
            let start = y * w + xs.start;
            let (a, b) = (
                &mut shown[3 * start..3 * (y * w + xs.end)],
                &current[3 * start..3 * (y * w + xs.end)],
            );
            let mut x = 0;
            while 3 * x < a.len() {
                x += first_difference(&a[3 * x..], &b[3 * x..]) / 3;
                if 3 * x >= a.len() {
                    break;
                }
                a[3 * x..3 * x + 3].copy_from_slice(&b[3 * x..3 * x + 3]);
                changes.push(pack(xs.start + x, y));
                x += 1;
            }
        }
    }
}

/// The frame header of the rectangle around `changes` (pixels of `shown`,
/// `w` pixels a line, see [`pack`]), and its pixels in `indices`: those that
/// changed mapped onto the palette, the others transparent. A single
/// transparent pixel if nothing changed.
fn changed(
    palette: &Palette,
    shown: &[u8],
    w: usize,
    changes: &[u32],
    indices: &mut Vec<u8>,
) -> gif::Frame<'static> {
    let (mut x0, mut x1, mut y0, mut y1) = (usize::MAX, 0, usize::MAX, 0);
    for &p in changes {
        let (x, y) = unpack(p);
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x + 1), y0.min(y), y1.max(y + 1));
    }
    indices.clear();
    if changes.is_empty() {
        indices.push(TRANSPARENT);
        return gif::Frame {
            width: 1,
            height: 1,
            transparent: Some(TRANSPARENT),
            ..gif::Frame::default()
        };
    }
    let width = x1 - x0;
    indices.resize(width * (y1 - y0), TRANSPARENT);
    for &p in changes {
        let (x, y) = unpack(p);
        let at = 3 * (y * w + x);
        indices[(y - y0) * width + x - x0] = palette.index(shown[at], shown[at + 1], shown[at + 2]);
    }
    gif::Frame {
        left: x0 as u16,
        top: y0 as u16,
        width: width as u16,
        height: (y1 - y0) as u16,
        transparent: Some(TRANSPARENT),
        ..gif::Frame::default()
    }
}

/// The index of the first byte where `a` and `b` (of the same length)
/// differ, or their length.
fn first_difference(a: &[u8], b: &[u8]) -> usize {
    // 32 bytes at a time, then 8, then one by one.
    let mut i = 0;
    for (p, q) in a.chunks_exact(32).zip(b.chunks_exact(32)) {
        if differ(p, q) {
            break;
        }
        i += 32;
    }
    for (p, q) in a[i..].chunks_exact(8).zip(b[i..].chunks_exact(8)) {
        let x = u64::from_le_bytes(p.try_into().expect("8 bytes"))
            ^ u64::from_le_bytes(q.try_into().expect("8 bytes"));
        if x != 0 {
            return i + (x.trailing_zeros() / 8) as usize;
        }
        i += 8;
    }
    i + a[i..]
        .iter()
        .zip(&b[i..])
        .take_while(|(p, q)| p == q)
        .count()
}

/// Whether 32 bytes differ (without a call to `memcmp`).
fn differ(p: &[u8], q: &[u8]) -> bool {
    let word = |s: &[u8], k: usize| u64::from_le_bytes(s[8 * k..8 * k + 8].try_into().expect("8"));
    (0..4).fold(0, |d, k| d | (word(p, k) ^ word(q, k))) != 0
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

/// The first background, and where things go in every frame.
fn background(
    run: &RunData,
    animation: &Animation,
    opts: &PlotOptions,
) -> Result<(Vec<u8>, Layout), String> {
    let (w, h) = opts.gif_size;
    let b = run.bounds(0..run.rows());
    let x = style::padded(b.0, b.1, 0.04, 1.0);
    let z = style::padded(b.2, b.3, 0.04, 1.0);
    let mut rgb = vec![255u8; w as usize * h as usize * 3];
    let layout = draw_background(run, animation, &mut rgb, (w, h), x, z)?;
    Ok((rgb, layout))
}

/// Draws the title, axes and note on `rgb` (white): where things go in
/// every frame.
fn draw_background(
    run: &RunData,
    animation: &Animation,
    rgb: &mut [u8],
    (w, h): (u32, u32),
    x: (f64, f64),
    z: (f64, f64),
) -> Result<Layout, String> {
    let root = BitMapBackend::with_buffer(rgb, (w, h)).into_drawing_area();
    let (head, plot, foot) = bands(&root, h);
    let (mut chart, view) = chart::equal_aspect(&plot, LAYOUT, x, z)?;
    chart::draw_mesh(&mut chart, "x (m)", "z (m)", 12, (10, 8), 1)?;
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
/// The pixels of the cable are added to `cable` (see [`pack`]).
fn draw_frame(
    run: &RunData,
    row: usize,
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

/// A line from pixel `a` to pixel `b`, two pixels thick across it, in
/// `colour`, within `clip` (columns, rows); `w` pixels a line. The pixels set
/// are added to `set` (see [`pack`]).
fn thick_line(
    rgb: &mut [u8],
    w: usize,
    clip: &(std::ops::RangeInclusive<i32>, std::ops::RangeInclusive<i32>),
    a: (i32, i32),
    b: (i32, i32),
    colour: RGBColor,
    set: &mut Vec<u32>,
) {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    if dx == 0 && dy == 0 {
        return;
    }
    // Step along the longer axis; across it, the pixels within `half` of
    // the line (1 for a level line, up to √2 at 45°).
    let steep = dy.abs() > dx.abs();
    let ((a0, a1), (b0, _), (d0, d1)) = if steep {
        ((a.1, a.0), (b.1, b.0), (dy, dx))
    } else {
        (a, b, (dx, dy))
    };
    let half = f64::from(d0).hypot(f64::from(d1)) / f64::from(d0.abs());
    let slope = f64::from(d1) / f64::from(d0);
    // `floor` without a call to libm (the lines are within the picture).
    let floor = |v: f64| {
        let i = v as i32;
        if f64::from(i) > v { i - 1 } else { i }
    };
    for m in a0.min(b0)..=a0.max(b0) {
        let centre = f64::from(a1) + f64::from(m - a0) * slope;
        for n in -floor(half - centre)..=floor(centre + half) {
            let (x, y) = if steep { (n, m) } else { (m, n) };
            if clip.0.contains(&x) && clip.1.contains(&y) {
                let at = 3 * (y as usize * w + x as usize);
                rgb[at..at + 3].copy_from_slice(&[colour.0, colour.1, colour.2]);
                set.push(pack(x as usize, y as usize));
            }
        }
    }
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

    /// A cable of 20 links swinging and bending, its tip moving.
    fn swinging() -> RunData {
        let (nodes, rows) = (21, 81);
        let t: Vec<f64> = (0..rows).map(|i| i as f64 * 0.05).collect();
        let mut positions = Vec::new();
        for &t in &t {
            let (mut x, mut z) = (0.0, 0.0);
            for k in 0..nodes {
                positions.extend([x, z]);
                let a = (-90.0 + 70.0 * (1.3 * t).sin() * (k as f64 / 20.0 + 0.2)).to_radians();
                (x, z) = (x + 5.0 * a.cos(), z + 5.0 * a.sin());
            }
        }
        RunData {
            name: "swing".into(),
            end: End::Free,
            status: None,
            frame_dt_recorded: Some(0.05),
            t,
            nodes,
            positions,
            series: crate::data::Series::default(),
        }
    }

    /// The frames of a GIF as a viewer shows them, in RGB.
    fn shown_frames(bytes: &[u8]) -> Vec<Vec<u8>> {
        let mut options = gif::DecodeOptions::new();
        options.set_color_output(gif::ColorOutput::Indexed);
        let mut decoder = options.read_info(bytes).unwrap();
        let w = usize::from(decoder.width());
        let palette = decoder.global_palette().unwrap().to_vec();
        let mut canvas = vec![0u8; w * usize::from(decoder.height()) * 3];
        let mut frames = Vec::new();
        while let Some(f) = decoder.read_next_frame().unwrap() {
            let fw = usize::from(f.width);
            for (i, &index) in f.buffer.iter().enumerate() {
                if Some(index) != f.transparent {
                    let (x, y) = (usize::from(f.left) + i % fw, usize::from(f.top) + i / fw);
                    let p = 3 * usize::from(index);
                    canvas[3 * (y * w + x)..3 * (y * w + x) + 3]
                        .copy_from_slice(&palette[p..p + 3]);
                }
            }
            frames.push(canvas.clone());
        }
        frames
    }

    #[test]
    fn each_frame_is_the_picture_drawn_afresh() {
        style::register_fonts();
        let run = swinging();
        let opts = PlotOptions {
            gif_size: (320, 240),
            gif_fps: 20.0,
            ..PlotOptions::default()
        };
        let out = render(&run, &opts, &|_| {}).unwrap();
        let shown = shown_frames(&out.bytes);
        let (animation, rows) = plan(&run, &opts);
        assert_eq!(shown.len(), rows.len());
        assert!(rows.len() > 40);
        let palette = Palette::new();
        let (mut background, layout) = background(&run, &animation, &opts).unwrap();
        let mut time = Label::new();
        for (k, &row) in rows.iter().enumerate() {
            if k > 0 {
                let (from, to) = (run.tip(rows[k - 1]), run.tip(row));
                draw_trail(&mut background, &layout, from, to).unwrap();
            }
            let mut afresh = background.clone();
            draw_frame(&run, row, &mut afresh, &layout, &mut Vec::new()).unwrap();
            let label = Layout::label(run.t[row]);
            let width = time.width(&label).unwrap();
            time.draw(
                &mut afresh,
                opts.gif_size,
                &label,
                width,
                (layout.time_x, TIME_TOP),
            )
            .unwrap();
            for p in afresh.chunks_exact_mut(3) {
                let i = 3 * usize::from(palette.index(p[0], p[1], p[2]));
                p.copy_from_slice(&palette.rgb[i..i + 3]);
            }
            let differ = afresh
                .chunks(3)
                .zip(shown[k].chunks(3))
                .filter(|(a, b)| a != b)
                .count();
            assert_eq!(
                differ, 0,
                "frame {k}: {differ} pixels differ from the picture drawn afresh"
            );
        }
    }

    #[test]
    fn the_time_is_drawn_as_plotters_draws_it() {
        use plotters::style::text_anchor::{HPos, Pos, VPos};
        style::register_fonts();
        let (w, h) = (220u32, 30u32);
        let mut label = Label::new();
        for t in [0.0, 0.08, 7.89, 9.96, 10.0, 123.45, -1.5, 1234.56, 30.0] {
            let text = Layout::label(t);
            let width = label.width(&text).unwrap();
            for background in [255u8, 180] {
                let blank = vec![background; (w * h * 3) as usize];
                let mut ours = blank.clone();
                label
                    .draw(&mut ours, (w, h), &text, width, (110, TIME_TOP))
                    .unwrap();
                let mut theirs = blank.clone();
                let root = BitMapBackend::with_buffer(&mut theirs, (w, h)).into_drawing_area();
                let font =
                    TextStyle::from(style::bold(17.0)).pos(Pos::new(HPos::Center, VPos::Top));
                root.draw(&Text::new(text.clone(), (110, TIME_TOP), font))
                    .unwrap();
                root.present().unwrap();
                drop(root);
                assert!(ours != blank, "{text}: nothing drawn");
                assert!(
                    ours == theirs,
                    "{text} on {background}: not as plotters draws it"
                );
            }
        }
    }

    #[test]
    fn differences_are_found_at_every_offset() {
        let a = vec![7u8; 100];
        assert_eq!(first_difference(&a, &a), 100);
        for i in 0..100 {
            let mut b = a.clone();
            b[i] = 8;
            assert_eq!(first_difference(&a, &b), i);
            b[(i + 37) % 100] = 9;
            assert_eq!(first_difference(&a, &b), i.min((i + 37) % 100));
            for len in [0, 1, 5, 31, 33, 65] {
                let n = len.min(100);
                let first = first_difference(&a[..n], &b[..n]);
                let expected = (0..n).find(|&k| a[k] != b[k]).unwrap_or(n);
                assert_eq!(first, expected, "length {n}");
            }
        }
    }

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
