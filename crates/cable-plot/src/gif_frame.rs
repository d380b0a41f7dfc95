//! A frame of `animation.gif` as the pixels that changed since the one
//! before: the cable's line, drawn a pixel at a time and each pixel kept,
//! where the pixels changed, found a few bytes at a time, and their indices
//! on the fixed palette every colour drawn is on.

use plotters::style::RGBColor;

/// The palette index that marks "as in the previous frame".
pub const TRANSPARENT: u8 = 255;

/// A rectangle of pixels: columns `x0..x1`, rows `y0..y1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    pub x0: i32,
    pub y0: i32,
    pub x1: i32,
    pub y1: i32,
}

impl Rect {
    pub const EMPTY: Rect = Rect {
        x0: i32::MAX,
        y0: i32::MAX,
        x1: i32::MIN,
        y1: i32::MIN,
    };

    /// The pixels within `pad` of the points.
    pub fn around(points: impl IntoIterator<Item = (f64, f64)>, pad: f64) -> Rect {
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

    pub fn union(self, o: Rect) -> Rect {
        Rect {
            x0: self.x0.min(o.x0),
            y0: self.y0.min(o.y0),
            x1: self.x1.max(o.x1),
            y1: self.y1.max(o.y1),
        }
    }

    /// As `usize` ranges within a `w × h` picture (empty ranges if outside).
    pub fn clipped(self, (w, h): (u32, u32)) -> (std::ops::Range<usize>, std::ops::Range<usize>) {
        let clamp = |v: i32, hi: u32| v.clamp(0, hi as i32) as usize;
        let (x0, x1) = (clamp(self.x0, w), clamp(self.x1, w));
        let (y0, y1) = (clamp(self.y0, h), clamp(self.y1, h));
        (x0..x1.max(x0), y0..y1.max(y0))
    }
}

impl Default for Rect {
    fn default() -> Rect {
        Rect::EMPTY
    }
}

/// A pixel `(x, y)` as one number, `y << 16 | x`.
pub fn pack(x: usize, y: usize) -> u32 {
    (y << 16 | x) as u32
}

/// The pixel packed by [`pack`].
pub fn unpack(p: u32) -> (usize, usize) {
    ((p & 0xffff) as usize, (p >> 16) as usize)
}

/// Finds where `current` differs from `shown` (both RGB, `w × h`) among
/// the given pixels (see [`pack`]) and within the given boxes, and makes
/// `shown` the same there: the pixels that changed, in `changes`.
pub fn compare(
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
pub fn changed(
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
pub fn first_difference(a: &[u8], b: &[u8]) -> usize {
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

/// A line from pixel `a` to pixel `b`, two pixels thick across it, in
/// `colour`, within `clip` (columns, rows); `w` pixels a line. The pixels set
/// are added to `set` (see [`pack`]).
pub fn thick_line(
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
pub struct Palette {
    /// The colours, three bytes each.
    pub rgb: Vec<u8>,
    /// Cube level of each channel value.
    level: [u8; 256],
    /// Palette index of each grey value.
    grey: [u8; 256],
}

impl Palette {
    pub fn new() -> Palette {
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

    pub fn index(&self, r: u8, g: u8, b: u8) -> u8 {
        let (lo, hi) = (r.min(g).min(b), r.max(g).max(b));
        if hi - lo < 12 {
            let mean = (u16::from(r) + u16::from(g) + u16::from(b)) / 3;
            self.grey[mean as usize]
        } else {
            let l = |v: u8| self.level[v as usize];
            l(r) * 36 + l(g) * 6 + l(b)
        }
    }

    pub fn map(&self, rgb: &[u8], out: &mut [u8]) {
        for (o, p) in out.iter_mut().zip(rgb.chunks_exact(3)) {
            *o = self.index(p[0], p[1], p[2]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::style::colour;
    use plotters::style::{BLACK, WHITE};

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
