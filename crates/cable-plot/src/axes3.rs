//! The axes of an oblique view: the box around the cable, and three of its
//! edges carrying x, y and z, ticked in metres.
//!
//! Of the box's bottom corners (z lowest), the one nearest the eye carries
//! x and y along the two bottom edges that meet there, and the one drawn
//! furthest left carries z up its vertical edge. The tick labels stand off
//! each axis away from the box, so they never cross the cable inside it;
//! an axis seen (nearly) end on is left unticked.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::chart::{Area, message};
use crate::projection::Projection;
use crate::style;

/// The box the oblique view shows: the cable's bounds, padded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Box3 {
    /// The lowest x, y and z.
    pub lo: [f64; 3],
    /// The highest x, y and z.
    pub hi: [f64; 3],
}

/// The axes' names, x, y and z.
const NAMES: [&str; 3] = ["x (m)", "y (m)", "z (m)"];

impl Box3 {
    /// `bounds` (`(min, max)` of x, y and z) grown by 4 % on each side, and
    /// each to 1 m at least, as the planar pictures pad theirs.
    pub fn around(bounds: [(f64, f64); 3]) -> Box3 {
        let padded = bounds.map(|(lo, hi)| style::padded(lo, hi, 0.04, 1.0));
        Box3 {
            lo: padded.map(|r| r.0),
            hi: padded.map(|r| r.1),
        }
    }

    /// Corner `c`: bit `i` of `c` picks the high end of axis `i`.
    pub fn corner(&self, c: usize) -> [f64; 3] {
        [0, 1, 2].map(|i| {
            if c >> i & 1 == 1 {
                self.hi[i]
            } else {
                self.lo[i]
            }
        })
    }

    fn centre(&self) -> [f64; 3] {
        [0, 1, 2].map(|i| 0.5 * (self.lo[i] + self.hi[i]))
    }

    /// The twelve edges, as pairs of corners.
    pub fn edges(&self) -> Vec<([f64; 3], [f64; 3])> {
        let mut out = Vec::with_capacity(12);
        for c in 0..8 {
            for i in 0..3 {
                if c >> i & 1 == 0 {
                    out.push((self.corner(c), self.corner(c | 1 << i)));
                }
            }
        }
        out
    }

    /// The range of the picture plane (metres right, metres up) the box
    /// covers in `projection`.
    pub fn plane_ranges(&self, projection: &Projection) -> ((f64, f64), (f64, f64)) {
        let mut u = (f64::INFINITY, f64::NEG_INFINITY);
        let mut v = u;
        for c in 0..8 {
            let (a, b) = projection.project(self.corner(c));
            u = (u.0.min(a), u.1.max(a));
            v = (v.0.min(b), v.1.max(b));
        }
        (u, v)
    }
}

/// One axis, along an edge of the box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    /// 0, 1, 2 for x, y, z.
    pub index: usize,
    /// The edge's low end (its coordinate `index` lowest) and high end.
    pub from: [f64; 3],
    /// See `from`.
    pub to: [f64; 3],
    /// Away from the box, at right angles to the edge: where its labels go.
    pub outward: [f64; 3],
}

/// The edges that carry x, y and z in `projection` (see the module's doc).
pub fn axes(b: &Box3, projection: &Projection) -> [Axis; 3] {
    let eye = projection.towards_viewer();
    let depth = |p: [f64; 3]| p[0] * eye[0] + p[1] * eye[1] + p[2] * eye[2];
    // The bottom corners are 0..4 (bit 2, z, clear).
    let best = |key: &dyn Fn(usize) -> f64| {
        (0..4)
            .max_by(|&a, &c| key(a).total_cmp(&key(c)))
            .expect("four corners")
    };
    let front = best(&|c| depth(b.corner(c)));
    let left = best(&|c| -projection.project(b.corner(c)).0);
    let centre = b.centre();
    let axis = |index: usize, at: usize| {
        let from = b.corner(at & !(1 << index));
        let to = b.corner(at | 1 << index);
        let mut outward = [0.0; 3];
        for i in (0..3).filter(|&i| i != index) {
            outward[i] = (from[i] - centre[i]).signum();
        }
        Axis {
            index,
            from,
            to,
            outward,
        }
    };
    [axis(0, front), axis(1, front), axis(2, left)]
}

/// A step of 1, 2 or 5 times a power of ten that cuts `span` into about
/// `target` pieces.
pub fn nice_step(span: f64, target: f64) -> f64 {
    let raw = span / target;
    let p = 10f64.powi(raw.log10().floor() as i32);
    let m = raw / p;
    let k = if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    };
    k * p
}

/// The multiples of `step` from `lo` to `hi`.
pub fn ticks(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    if !(step > 0.0 && step.is_finite()) || (hi - lo) / step > 1000.0 {
        return Vec::new();
    }
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// Draws the box (light edges), the axes (dark edges), their ticks every
/// [`nice_step`] of the longest side and their labels on `area`, whose
/// pixels `to_pixel` gives; `label_size` pixels at the final size, drawn
/// `s` times larger.
pub fn draw(
    area: &Area<'_>,
    b: &Box3,
    projection: &Projection,
    to_pixel: &dyn Fn([f64; 3]) -> (f64, f64),
    label_size: u32,
    s: u32,
) -> Result<(), String> {
    let px = |p: [f64; 3]| {
        let (x, y) = to_pixel(p);
        (x.round() as i32, y.round() as i32)
    };
    let line = |a: [f64; 3], c: [f64; 3], colour: RGBColor| {
        area.draw(&PathElement::new(
            vec![px(a), px(c)],
            colour.stroke_width(s),
        ))
        .map_err(message)
    };
    for (a, c) in b.edges() {
        line(a, c, RGBColor(210, 210, 210))?;
    }
    let sf = f64::from(s);
    let font: TextStyle = style::regular(f64::from(label_size) * sf)
        .into_text_style(area)
        .pos(Pos::new(HPos::Center, VPos::Center));
    let name_font: TextStyle = style::regular(f64::from(label_size + 2) * sf)
        .into_text_style(area)
        .pos(Pos::new(HPos::Center, VPos::Center));
    // A label centred `gap` pixels off `at` along the unit vector `dir`,
    // its box's half extent along `dir` added: the extent it takes.
    let label = |text: &str, at: (f64, f64), dir: (f64, f64), gap: f64, font: &TextStyle| {
        let (w, h) = area.estimate_text_size(text, font).map_err(message)?;
        let extent = 0.5 * (dir.0.abs() * f64::from(w) + dir.1.abs() * f64::from(h));
        let (x, y) = (at.0 + dir.0 * (gap + extent), at.1 + dir.1 * (gap + extent));
        area.draw(&Text::new(
            text.to_string(),
            (x.round() as i32, y.round() as i32),
            font.clone(),
        ))
        .map_err(message)?;
        Ok::<f64, String>(2.0 * extent)
    };
    let longest = (0..3).map(|i| b.hi[i] - b.lo[i]).fold(0.0, f64::max);
    let step = nice_step(longest, 5.0);
    for axis in axes(b, projection) {
        line(axis.from, axis.to, RGBColor(90, 90, 90))?;
        // An axis seen end on has no room for its ticks.
        let (p, q) = (to_pixel(axis.from), to_pixel(axis.to));
        if (q.0 - p.0).hypot(q.1 - p.1) < 20.0 * sf {
            continue;
        }
        let mid = [0, 1, 2].map(|i| 0.5 * (axis.from[i] + axis.to[i]));
        let dir = direction(to_pixel(mid), to_pixel(add(mid, axis.outward)));
        let i = axis.index;
        let mut widest: f64 = 0.0;
        for v in ticks(b.lo[i], b.hi[i], step) {
            let mut at = axis.from;
            at[i] = v;
            let p = to_pixel(at);
            let tick = (p.0 + dir.0 * 5.0 * sf, p.1 + dir.1 * 5.0 * sf);
            area.draw(&PathElement::new(
                vec![px(at), (tick.0.round() as i32, tick.1.round() as i32)],
                RGBColor(90, 90, 90).stroke_width(s),
            ))
            .map_err(message)?;
            widest = widest.max(label(&style::tick(v), p, dir, 8.0 * sf, &font)?);
        }
        let gap = 8.0 * sf + widest + 8.0 * sf;
        label(NAMES[i], to_pixel(mid), dir, gap, &name_font)?;
    }
    Ok(())
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// The unit vector from pixel `a` towards pixel `b`; straight down if they
/// (nearly) coincide.
fn direction(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let length = dx.hypot(dy);
    if length > 1e-9 {
        (dx / length, dy / length)
    } else {
        (0.0, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BOX: Box3 = Box3 {
        lo: [-10.0, -5.0, -40.0],
        hi: [10.0, 5.0, 0.0],
    };

    #[test]
    fn the_box_has_its_corners_and_edges() {
        assert_eq!(BOX.corner(0), [-10.0, -5.0, -40.0]);
        assert_eq!(BOX.corner(7), [10.0, 5.0, 0.0]);
        assert_eq!(BOX.corner(0b101), [10.0, -5.0, 0.0]);
        let edges = BOX.edges();
        assert_eq!(edges.len(), 12);
        for (a, b) in edges {
            let differ = (0..3).filter(|&i| a[i] != b[i]).count();
            assert_eq!(differ, 1, "{a:?} {b:?}");
        }
        // Padding: 4 % a side, and 1 m at least.
        let b = Box3::around([(0.0, 100.0), (2.0, 2.0), (-50.0, 0.0)]);
        assert_eq!((b.lo[0], b.hi[0]), (-4.0, 104.0));
        assert!((b.lo[1] - 1.46).abs() < 1e-12 && (b.hi[1] - 2.54).abs() < 1e-12);
        // The side view of the box is its x and z ranges.
        assert_eq!(
            BOX.plane_ranges(&Projection::SIDE),
            ((-10.0, 10.0), (-40.0, 0.0))
        );
    }

    #[test]
    fn the_axes_run_along_the_front_bottom_edges_and_the_left_upright() {
        let p = Projection::oblique_view();
        let [x, y, z] = axes(&BOX, &p);
        // The eye is at -x, -y, above: the front bottom corner is the low one.
        assert_eq!((x.from, x.to), ([-10.0, -5.0, -40.0], [10.0, -5.0, -40.0]));
        assert_eq!((y.from, y.to), ([-10.0, -5.0, -40.0], [-10.0, 5.0, -40.0]));
        // +y runs to the left: the leftmost bottom corner is at (-x, +y).
        assert_eq!((z.from, z.to), ([-10.0, 5.0, -40.0], [-10.0, 5.0, 0.0]));
        assert_eq!(x.outward, [0.0, -1.0, -1.0]);
        assert_eq!(y.outward, [-1.0, 0.0, -1.0]);
        assert_eq!(z.outward, [-1.0, 1.0, 0.0]);
        // Turned half way round, the other corners.
        let [x, _, z] = axes(&BOX, &Projection::oblique(145.0, 25.0));
        assert_eq!(x.from[1], 5.0);
        assert_eq!(z.from[..2], [10.0, -5.0]);
        // The labels stand off below x and y, left of z, in the picture.
        let [x, y, z] = axes(&BOX, &p).map(|a| p.project(a.outward));
        assert!(x.1 < 0.0 && y.1 < 0.0 && z.0 < 0.0, "{x:?} {y:?} {z:?}");
    }

    #[test]
    fn ticks_are_round_and_within_the_range() {
        assert_eq!(nice_step(40.0, 5.0), 10.0);
        assert_eq!(nice_step(9.0, 5.0), 2.0);
        assert_eq!(nice_step(0.3, 5.0), 0.05);
        assert_eq!(
            ticks(-41.6, 1.6, 10.0),
            vec![-40.0, -30.0, -20.0, -10.0, 0.0]
        );
        assert_eq!(ticks(0.2, 0.8, 1.0), Vec::<f64>::new());
        assert!(ticks(0.0, 1e12, 1e-3).is_empty());
        assert!(ticks(0.0, 1.0, f64::NAN).is_empty());
    }
}
