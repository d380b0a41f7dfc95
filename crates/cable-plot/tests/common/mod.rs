//! Shared by the tests: a small known run written as an output directory,
//! temporary directories, and PNG and GIF decoding.

#![allow(dead_code)]

use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Seconds between the rows of the known run.
pub const DT: f64 = 0.02;
/// Rows of the known run: t = 0, 0.02, ..., 2 s.
pub const ROWS: usize = 101;
/// Links of the known run.
pub const LINKS: usize = 4;
/// Length of its cable in metres.
pub const LENGTH: f64 = 50.0;

/// The cable's angle from the horizontal (degrees, z up) at time `t`: a
/// straight cable at -30° until 0.7 s, straight down until 1.4 s, then -150°.
pub fn angle_at(t: f64) -> f64 {
    if t < 0.7 {
        -30.0
    } else if t < 1.4 {
        -90.0
    } else {
        -150.0
    }
}

/// The point a fraction `u` of the way along the straight cable at `angle`.
pub fn along(angle: f64, u: f64) -> (f64, f64) {
    let a = angle.to_radians();
    (u * LENGTH * a.cos(), u * LENGTH * a.sin())
}

/// Writes `frames.csv`, `series.csv` and `run.json` of the known run into
/// `dir`: a straight cable hung from (0, 0), at the angles of [`angle_at`].
pub fn write_known_run(dir: &Path, end: &str) {
    let mut frames = String::from("t");
    for k in 0..=LINKS {
        write!(frames, ",x{k},z{k}").unwrap();
    }
    frames.push('\n');
    let mut series = String::from("t,y,yd,tip_x,tip_z,kinetic,potential,dissipated,top_tension\n");
    for i in 0..ROWS {
        let t = i as f64 * DT;
        let t = (t * 1000.0).round() / 1000.0;
        write!(frames, "{t}").unwrap();
        for k in 0..=LINKS {
            let (x, z) = along(angle_at(t), k as f64 / LINKS as f64);
            write!(frames, ",{x},{z}").unwrap();
        }
        frames.push('\n');
        let (x, z) = along(angle_at(t), 1.0);
        writeln!(
            series,
            "{t},0,0,{x},{z},{},{},{},{}",
            1000.0 * t,
            5000.0 - 1500.0 * t,
            500.0 * t,
            20000.0 + 1000.0 * t
        )
        .unwrap();
    }
    fs::write(dir.join("frames.csv"), frames).unwrap();
    fs::write(dir.join("series.csv"), series).unwrap();
    fs::write(
        dir.join("run.json"),
        format!(
            r#"{{"name":"known","status":"completed","frames":{ROWS},"scenario":{{"name":"known","end":{{"kind":"{end}"}}}}}}"#
        ),
    )
    .unwrap();
}

/// Links of the helix, a 3D run.
pub const HELIX_LINKS: usize = 24;
/// Rows of the helix: t = 0, 0.05, ..., 3 s.
pub const HELIX_ROWS: usize = 61;
/// Seconds between the rows of the helix.
pub const HELIX_DT: f64 = 0.05;
/// The helix's radius at its bottom, and its depth, in metres.
pub const HELIX_RADIUS: f64 = 10.0;
pub const HELIX_DEPTH: f64 = 40.0;

/// The point a fraction `u` of the way down the helix at time `t`: a cone
/// of one and a half turns hung from the origin, turning about z at 1 rad/s.
pub fn helix(t: f64, u: f64) -> [f64; 3] {
    let angle = 3.0 * std::f64::consts::PI * u + t;
    let r = HELIX_RADIUS * u;
    [r * angle.cos(), r * angle.sin(), -HELIX_DEPTH * u]
}

/// The time of row `i` of the helix.
pub fn helix_time(i: usize) -> f64 {
    (i as f64 * HELIX_DT * 1000.0).round() / 1000.0
}

/// Writes the three files of the helix, a 3D run, into `dir`: its nodes at
/// [`helix`], `series.csv` with the 3D columns (the hang-off's too when
/// `moving`), `run.json` with `"dimensions": 3`.
pub fn write_helix_run(dir: &Path, end: &str, moving: bool) {
    use cable_scenario::output::{frames_header_3d, series_columns_3d};
    let kind = end.parse().expect("free or fixed");
    let columns = series_columns_3d(kind, moving);
    let mut frames = frames_header_3d(HELIX_LINKS) + "\n";
    let mut series = columns.join(",") + "\n";
    for i in 0..HELIX_ROWS {
        let t = helix_time(i);
        write!(frames, "{t}").unwrap();
        for k in 0..=HELIX_LINKS {
            let [x, y, z] = helix(t, k as f64 / HELIX_LINKS as f64);
            write!(frames, ",{x},{y},{z}").unwrap();
        }
        frames.push('\n');
        let [x, y, z] = helix(t, 1.0);
        let mut row = vec![t, 0.0, 0.0, x, y, z, 100.0 * t, 5000.0 - 10.0 * t, 3.0 * t];
        row.push(20_000.0 + 100.0 * t);
        if kind == cable_runtime::End::Fixed {
            row.push(15_000.0);
        }
        if moving {
            row.extend([0.5 * t, -0.25 * t, 0.1 * t.sin()]);
        }
        assert_eq!(row.len(), columns.len());
        let row: Vec<String> = row.iter().map(f64::to_string).collect();
        series.push_str(&(row.join(",") + "\n"));
    }
    fs::write(dir.join("frames.csv"), frames).unwrap();
    fs::write(dir.join("series.csv"), series).unwrap();
    fs::write(
        dir.join("run.json"),
        format!(
            r#"{{"name":"helix","status":"completed","dimensions":3,"frames":{HELIX_ROWS},"scenario":{{"name":"helix","end":{{"kind":"{end}"}}}}}}"#
        ),
    )
    .unwrap();
}

/// A fresh directory under the system temp dir, removed on drop.
pub struct TempDir(pub PathBuf);

impl TempDir {
    pub fn new(tag: &str) -> Self {
        static COUNT: AtomicUsize = AtomicUsize::new(0);
        let n = COUNT.fetch_add(1, Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!("cable-plot-{}-{tag}-{n}", std::process::id()));
        if dir.exists() {
            fs::remove_dir_all(&dir).unwrap();
        }
        fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }

    pub fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

/// An RGB picture.
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub rgb: Vec<u8>,
}

impl Image {
    /// The pixel at column `x`, row `y` (`None` outside).
    pub fn at(&self, x: i64, y: i64) -> Option<[u8; 3]> {
        if x < 0 || y < 0 || x >= i64::from(self.width) || y >= i64::from(self.height) {
            return None;
        }
        let i = (y as usize * self.width as usize + x as usize) * 3;
        Some([self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]])
    }

    /// The pixels within `r` of (x, y), rounded to the nearest pixel.
    pub fn around(&self, (x, y): (f64, f64), r: i64) -> Vec<[u8; 3]> {
        let (x, y) = (x.round() as i64, y.round() as i64);
        let mut out = Vec::new();
        for dy in -r..=r {
            for dx in -r..=r {
                out.extend(self.at(x + dx, y + dy));
            }
        }
        out
    }

    /// The coordinates of every pixel for which `keep` holds.
    pub fn find(&self, keep: impl Fn([u8; 3]) -> bool) -> Vec<(f64, f64)> {
        let mut out = Vec::new();
        for y in 0..self.height {
            for x in 0..self.width {
                if keep(self.at(i64::from(x), i64::from(y)).unwrap()) {
                    out.push((f64::from(x), f64::from(y)));
                }
            }
        }
        out
    }
}

/// How far a colour is from grey: 0 for white, black and greys.
pub fn saturation(c: [u8; 3]) -> u8 {
    c.iter().max().unwrap() - c.iter().min().unwrap()
}

/// The sum of the channel differences.
pub fn distance(a: [u8; 3], b: [u8; 3]) -> u32 {
    a.iter()
        .zip(&b)
        .map(|(&p, &q)| u32::from(p.abs_diff(q)))
        .sum()
}

pub fn luminance(c: [u8; 3]) -> f64 {
    0.299 * f64::from(c[0]) + 0.587 * f64::from(c[1]) + 0.114 * f64::from(c[2])
}

/// Decodes a PNG file into RGB (dropping alpha).
pub fn read_png(path: &Path) -> Image {
    let file = fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut decoder = png::Decoder::new(std::io::BufReader::new(file));
    decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    let rgb = buf[..info.buffer_size()]
        .chunks_exact(channels)
        .flat_map(|p| match channels {
            1 | 2 => [p[0], p[0], p[0]],
            _ => [p[0], p[1], p[2]],
        })
        .collect();
    Image {
        width: info.width,
        height: info.height,
        rgb,
    }
}

/// A decoded GIF: every frame composited as a viewer shows it.
pub struct Gif {
    pub width: u32,
    pub height: u32,
    /// Hundredths of a second of each frame.
    pub delays: Vec<u16>,
    pub frames: Vec<Image>,
}

/// Decodes a GIF file and composites its frames (each drawn over the last,
/// transparent pixels keeping what was there).
pub fn read_gif(path: &Path) -> Gif {
    let file = fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::Indexed);
    let mut decoder = options.read_info(std::io::BufReader::new(file)).unwrap();
    let (w, h) = (u32::from(decoder.width()), u32::from(decoder.height()));
    let palette = decoder.global_palette().expect("a global palette").to_vec();
    let mut canvas = vec![255u8; w as usize * h as usize * 3];
    let mut delays = Vec::new();
    let mut frames = Vec::new();
    while let Some(frame) = decoder.read_next_frame().unwrap() {
        assert_eq!(frame.dispose, gif::DisposalMethod::Keep);
        let local = frame.palette.clone();
        let palette = local.as_ref().unwrap_or(&palette);
        for fy in 0..usize::from(frame.height) {
            for fx in 0..usize::from(frame.width) {
                let index = frame.buffer[fy * usize::from(frame.width) + fx];
                if Some(index) == frame.transparent {
                    continue;
                }
                let (x, y) = (usize::from(frame.left) + fx, usize::from(frame.top) + fy);
                let at = (y * w as usize + x) * 3;
                let p = usize::from(index) * 3;
                canvas[at..at + 3].copy_from_slice(&palette[p..p + 3]);
            }
        }
        delays.push(frame.delay);
        frames.push(Image {
            width: w,
            height: h,
            rgb: canvas.clone(),
        });
    }
    Gif {
        width: w,
        height: h,
        delays,
        frames,
    }
}

/// Writes an RGB picture as a PNG file (to look at a test's picture).
pub fn write_png(path: &Path, image: &Image) {
    let file = fs::File::create(path).unwrap();
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), image.width, image.height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().unwrap();
    writer.write_image_data(&image.rgb).unwrap();
}

/// A line down to a bed 60 m down and along it, its touchdown moving out by
/// two nodes a second, written as a run with `[seabed]` (or without).
pub mod bed {
    use std::fs;
    use std::path::Path;

    pub const DEPTH: f64 = 60.0;
    pub const NODES: usize = 25;
    pub const ROWS: usize = 5;

    /// The touchdown node of row `i`.
    pub fn touchdown(i: usize) -> usize {
        8 + 2 * i
    }

    /// Node `k` of row `i` along the line, `(r, z)`: straight down to the bed
    /// at node `touchdown(i)`, then on it (exactly), 5 m apart horizontally.
    pub fn node(i: usize, k: usize) -> (f64, f64) {
        let m = touchdown(i);
        let r = 5.0 * k as f64;
        let z = if k < m {
            -DEPTH * k as f64 / m as f64
        } else {
            -DEPTH
        };
        (r, z)
    }

    /// The heading of the 3D line, degrees.
    pub const HEADING: f64 = 30.0;

    pub fn point3(i: usize, k: usize) -> [f64; 3] {
        let (r, z) = node(i, k);
        let (s, c) = HEADING.to_radians().sin_cos();
        [r * c, r * s, z]
    }

    /// Writes the run into `dir`, with `[seabed]` in its `run.json` if `bed`.
    pub fn write_run(dir: &Path, three: bool, bed: bool) {
        let mut frames = String::from("t");
        for k in 0..NODES {
            if three {
                frames += &format!(",x{k},y{k},z{k}");
            } else {
                frames += &format!(",x{k},z{k}");
            }
        }
        frames.push('\n');
        let mut series = String::from("t,y\n");
        for i in 0..ROWS {
            frames += &format!("{i}");
            for k in 0..NODES {
                if three {
                    let [x, y, z] = point3(i, k);
                    frames += &format!(",{x},{y},{z}");
                } else {
                    let (x, z) = node(i, k);
                    frames += &format!(",{x},{z}");
                }
            }
            frames.push('\n');
            series += &format!("{i},0\n");
        }
        let seabed = if bed {
            format!(r#","seabed":{{"depth":{DEPTH},"friction":0.5}}"#)
        } else {
            String::new()
        };
        let dimensions = if three { r#""dimensions":3,"# } else { "" };
        let json = format!(
            r#"{{"name":"bed",{dimensions}"scenario":{{"end":{{"kind":"fixed"}},"simulation":{{"frame_dt":1.0}}{seabed}}}}}"#
        );
        fs::write(dir.join("frames.csv"), frames).unwrap();
        fs::write(dir.join("series.csv"), series).unwrap();
        fs::write(dir.join("run.json"), json).unwrap();
    }
}
