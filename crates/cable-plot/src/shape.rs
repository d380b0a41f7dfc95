//! `shape.png` of `cable static`: the static shape seen from the side (in
//! the shape's vertical plane), the seabed and the touchdown marked.

use std::fs;
use std::path::Path;

use plotters::prelude::*;

use crate::bed::Bed;
use crate::chart::{self, Frame, Pass, message};
use crate::data::End;
use crate::frames::{draw_bed_side, draw_touchdown};
use crate::style::{self, colour};
use crate::{PlotError, View, raster};

pub use cable_scenario::output::SHAPE_PNG;
use cable_scenario::output::{SHAPE_CSV, STATIC_JSON};

use crate::csv::input_error;

/// The size of `shape.png` that `cable static` draws, pixels.
pub const SIZE: (u32, u32) = (1200, 800);

/// A static shape to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticShape {
    /// The scenario's name, in the title.
    pub name: String,
    /// The line under the title (how the cable is held, its tensions).
    pub caption: String,
    /// How the far end is held.
    pub end: End,
    /// The nodes `[x, z]` from the hang-off, metres in the shape's plane
    /// (x horizontal, z up).
    pub nodes: Vec<[f64; 2]>,
    /// The seabed in that plane (its elevation at `y = 0`), if any.
    pub bed: Option<Bed>,
}

impl StaticShape {
    /// The touchdown (see [`crate::bed`]): the first node on the bed.
    pub fn touchdown(&self) -> Option<usize> {
        let bed = self.bed.as_ref()?;
        // A fixed end's own node is the anchor, not a touchdown.
        let nodes = self.nodes.len() - usize::from(self.end == End::Fixed);
        bed.touchdown(nodes, |k| {
            let [x, z] = self.nodes[k];
            [x, 0.0, z]
        })
    }
}

/// What the line under the title of `shape.png` says.
#[derive(Debug, Clone, PartialEq)]
pub struct Caption {
    /// Links of the cable.
    pub links: usize,
    /// How the far end is held.
    pub end: End,
    /// Where a held end is, `[x, z]` in the shape's plane.
    pub anchor: Option<[f64; 2]>,
    /// The tension at the hang-off, N.
    pub top_tension: f64,
    /// The anchor's tension, N, for a held end.
    pub anchor_tension: Option<f64>,
    /// The touchdown's `x` and the length of line on the bottom, m.
    pub touchdown: Option<(f64, f64)>,
    /// The heading of a 3D shape's vertical plane, degrees.
    pub heading: Option<f64>,
}

impl Caption {
    /// The line.
    pub fn text(&self) -> String {
        let held = self
            .anchor
            .map(|[x, z]| format!(" held at ({x:.2}, {z:.2}) m"))
            .unwrap_or_default();
        let anchor = self
            .anchor_tension
            .map(|a| format!(", anchor tension {a:.1} N"))
            .unwrap_or_default();
        let bottom = self
            .touchdown
            .map(|(x, length)| format!("; touchdown at x = {x:.1} m, {length:.1} m on the bottom"))
            .unwrap_or_default();
        let plane = self
            .heading
            .map(|h| format!("; in its plane, heading {h}°"))
            .unwrap_or_default();
        format!(
            "{} links, {} end{held}; top tension {:.1} N{anchor}{bottom}{plane}",
            self.links, self.end, self.top_tension
        )
    }
}

/// The shape of a `cable static` output directory, read from its
/// `shape.csv` and `static.json` (which has the seabed in the shape's
/// plane), to draw its `shape.png` again.
pub fn load(dir: &Path) -> Result<StaticShape, PlotError> {
    let shown = |name: &str| dir.join(name).display().to_string();
    let read = |name: &str| {
        fs::read_to_string(dir.join(name))
            .map_err(|e| input_error(&shown(name), format!("cannot read it: {e}")))
    };
    let json_path = shown(STATIC_JSON);
    let json: serde_json::Value = serde_json::from_str(&read(STATIC_JSON)?)
        .map_err(|e| input_error(&json_path, format!("not JSON: {e}")))?;
    let field = |key: &str| json.get(key).filter(|v| !v.is_null());
    let number = |v: Option<&serde_json::Value>, key: &str| {
        v.and_then(serde_json::Value::as_f64)
            .filter(|v| v.is_finite())
            .ok_or_else(|| input_error(&json_path, format!("`{key}` is not a finite number")))
    };
    let end = field("end")
        .and_then(serde_json::Value::as_str)
        .and_then(|e| e.parse::<End>().ok())
        .ok_or_else(|| input_error(&json_path, "`end` is not `free` or `fixed`"))?;
    let pair = |key: &str| -> Result<Option<[f64; 2]>, PlotError> {
        match field(key) {
            None => Ok(None),
            Some(v) => Ok(Some([
                number(v.get(0), &format!("{key}[0]"))?,
                number(v.get(1), &format!("{key}[1]"))?,
            ])),
        }
    };
    let bed = match field("seabed") {
        None => None,
        Some(b) => Some(Bed {
            depth: number(b.get("depth"), "seabed.depth")?,
            slope: [
                number(b.pointer("/slope/0"), "seabed.slope[0]")?,
                number(b.pointer("/slope/1"), "seabed.slope[1]")?,
            ],
        }),
    };
    let three = field("dimensions").and_then(serde_json::Value::as_u64) == Some(3);
    let heading = number(field("plane_heading_deg"), "plane_heading_deg").unwrap_or(0.0);
    let (sn, cs) = heading.to_radians().sin_cos();
    // The plane's origin in the world (a 3D shape under a prescribed path is
    // solved from the hang-off's start); the world's origin if not given.
    let mut origin = [0.0; 3];
    if let Some(o) = field("plane_origin") {
        for (i, v) in origin.iter_mut().enumerate() {
            *v = number(o.get(i), &format!("plane_origin[{i}]"))?;
        }
    }
    // The nodes, back in the shape's plane.
    let csv_path = shown(SHAPE_CSV);
    let mut nodes = Vec::new();
    for (i, line) in read(SHAPE_CSV)?.lines().enumerate().skip(1) {
        let values: Result<Vec<f64>, _> = line.split(',').map(str::parse::<f64>).collect();
        let columns: &[&str] = if three { &["x", "y", "z"] } else { &["x", "z"] };
        let v = match values {
            Ok(v) if v.len() == columns.len() + 1 => v,
            _ => {
                return Err(input_error(
                    &csv_path,
                    format!(
                        "line {}: expected node,x,{}z of numbers",
                        i + 1,
                        if three { "y," } else { "" }
                    ),
                ));
            }
        };
        if let Some(k) = v[1..].iter().position(|x| !x.is_finite()) {
            let value = line.split(',').nth(k + 1).unwrap_or_default();
            return Err(input_error(
                &csv_path,
                format!(
                    "line {}, column `{}`: `{value}` is not finite",
                    i + 1,
                    columns[k]
                ),
            ));
        }
        let node = if three {
            let (x, y) = (v[1] - origin[0], v[2] - origin[1]);
            [cs * x + sn * y, v[3] - origin[2]]
        } else {
            [v[1], v[2]]
        };
        nodes.push(node);
    }
    if let Some(links) = field("links").and_then(serde_json::Value::as_u64)
        && nodes.len() as u64 != links + 1
    {
        return Err(input_error(
            &csv_path,
            format!(
                "{} nodes, but {STATIC_JSON} has {links} links ({} nodes)",
                nodes.len(),
                links + 1
            ),
        ));
    }
    // A shape solved in space (`solved_in_space`) has its anchor and
    // touchdown in the world: seen across the plane, as `cable static` drew it.
    let in_space = field("solved_in_space").and_then(serde_json::Value::as_bool) == Some(true);
    let across = |[x, y, z]: [f64; 3]| {
        let (x, y) = (x - origin[0], y - origin[1]);
        [cs * x + sn * y, z - origin[2]]
    };
    let triple = |v: &serde_json::Value, key: &str| -> Result<[f64; 3], PlotError> {
        Ok([
            number(v.get(0).or(v.get("x")), &format!("{key}.x"))?,
            number(v.get(1).or(v.get("y")), &format!("{key}.y"))?,
            number(v.get(2).or(v.get("z")), &format!("{key}.z"))?,
        ])
    };
    let anchor = match (in_space, field("anchor")) {
        (true, Some(a)) => Some(across(triple(a, "anchor")?)),
        _ => pair("anchor")?,
    };
    let caption = Caption {
        links: nodes.len().saturating_sub(1),
        end,
        anchor,
        top_tension: number(field("top_tension"), "top_tension")?,
        anchor_tension: field("anchor_tension").and_then(serde_json::Value::as_f64),
        touchdown: match field("touchdown") {
            None => None,
            // In the shape's plane, as `cable static` finds it.
            Some(td) => Some((
                if in_space {
                    across(triple(td, "touchdown")?)[0]
                } else {
                    number(td.get("x"), "touchdown.x")?
                },
                number(td.get("length_on_bottom_m"), "touchdown.length_on_bottom_m")?,
            )),
        },
        heading: (three && !in_space).then_some(heading),
    };
    let caption = if in_space {
        format!("{}; in space, side view at {heading}°", caption.text())
    } else {
        caption.text()
    };
    Ok(StaticShape {
        name: field("name")
            .and_then(serde_json::Value::as_str)
            .unwrap_or("static")
            .to_string(),
        caption,
        end,
        nodes,
        bed,
    })
}

/// The bytes of `shape.png`, `size` pixels, and where metres land in it.
pub fn render(shape: &StaticShape, size: (u32, u32)) -> Result<(Vec<u8>, View), PlotError> {
    let draw_error = |message| PlotError::Draw {
        file: SHAPE_PNG,
        message,
    };
    if shape.nodes.is_empty() || !(200..=8000).contains(&size.0) || !(150..=8000).contains(&size.1)
    {
        return Err(draw_error(format!(
            "{} nodes in a picture of {}x{} pixels",
            shape.nodes.len(),
            size.0,
            size.1
        )));
    }
    style::register_fonts();
    let (w, h) = size;
    let s = style::SUPERSAMPLE;
    let small = w as usize * h as usize * 3;
    let mut big = Vec::new();
    let big = raster::sized(&mut big, small * (s * s) as usize, small);
    // As frames.png: the mesh at the final size in the end of the buffer,
    // doubled into all of it, then the rest at the large size.
    let tail = big.len() - small;
    draw(shape, &mut big[tail..], (w, h), 1, Pass::Mesh).map_err(draw_error)?;
    raster::upsample_in_place(big, w, h, s);
    let view = draw(shape, big, (w, h), s, Pass::Rest).map_err(draw_error)?;
    let rgb = raster::shrink(big, w * s, h * s, s);
    let png = raster::encode_png(SHAPE_PNG, rgb, w, h)?;
    Ok((png, view.shrunk(s)))
}

fn draw(
    shape: &StaticShape,
    rgb: &mut [u8],
    (w, h): (u32, u32),
    s: u32,
    pass: Pass,
) -> Result<View, String> {
    let (si, sf) = (s as i32, f64::from(s));
    let root = BitMapBackend::with_buffer(rgb, (w * s, h * s)).into_drawing_area();
    // Room for two caption lines whatever the caption: the map from metres
    // to pixels depends on the nodes, the bed and the size alone.
    let caption = caption_lines(&shape.caption);
    let (head, plot) = root.split_vertically(84 * s);
    let mut b = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &[x, z] in &shape.nodes {
        b = (b.0.min(x), b.1.max(x), b.2.min(z), b.3.max(z));
    }
    let b = shape.bed.map_or(b, |bed| bed.extend_planar(b));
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
    head.draw(&Text::new(
        format!("{}: static equilibrium", shape.name),
        (20 * si, 8 * si),
        style::bold(24.0 * sf),
    ))
    .map_err(message)?;
    for (k, line) in caption.iter().enumerate() {
        head.draw(&Text::new(
            line.to_string(),
            (20 * si, (40 + 20 * k as i32) * si),
            style::regular(16.0 * sf).color(&RGBColor(80, 80, 80)),
        ))
        .map_err(message)?;
    }
    if let Some(bed) = &shape.bed {
        draw_bed_side(&mut chart, bed, &view, s)?;
    }
    let node = |k: usize| (shape.nodes[k][0], shape.nodes[k][1]);
    chart
        .draw_series(LineSeries::new(
            (0..shape.nodes.len()).map(node),
            colour::CABLE.stroke_width(2 * s),
        ))
        .map_err(message)?;
    if let Some(k) = shape.touchdown() {
        draw_touchdown(&mut chart, node(k), colour::CABLE, s)?;
    }
    let (bw, bh) = (8 * si, 5 * si);
    let platform = EmptyElement::at(node(0))
        + Rectangle::new([(-bw, -bh), (bw, bh)], colour::PLATFORM.filled());
    chart.draw_series([platform]).map_err(message)?;
    let tip = node(shape.nodes.len() - 1);
    match shape.end {
        End::Free => {
            let mass = EmptyElement::at(tip) + Circle::new((0, 0), 6 * si, colour::MASS.filled());
            chart.draw_series([mass]).map_err(message)?;
        }
        End::Fixed => {
            let anchor = EmptyElement::at(tip)
                + TriangleMarker::new((0, 0), 10 * si, colour::ANCHOR.filled());
            chart.draw_series([anchor]).map_err(message)?;
        }
    }
    root.present().map_err(message)?;
    Ok(view)
}

/// The most characters of the caption on one line: at 16 px a line of
/// ~165 ran off the picture's right edge (a shape solved in space, its
/// view's heading last).
const CAPTION_CHARS: usize = 140;

/// The caption in at most two lines, the first of at most
/// [`CAPTION_CHARS`], broken after a `; ` where it is longer (a first part
/// longer than a line stands alone).
fn caption_lines(caption: &str) -> Vec<&str> {
    let mut lines = Vec::new();
    let mut rest = caption;
    if rest.chars().count() > CAPTION_CHARS {
        let cut = rest
            .char_indices()
            .take(CAPTION_CHARS + 1)
            .filter(|&(i, _)| rest[i..].starts_with("; "))
            .map(|(i, _)| i)
            .last();
        if let Some(cut) = cut.filter(|&c| c > 0) {
            lines.push(&rest[..=cut]);
            rest = &rest[cut + 2..];
        }
    }
    lines.push(rest);
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_long_caption_breaks_after_a_semicolon() {
        let short = "3 links; top tension 12.5 N";
        assert_eq!(caption_lines(short), [short]);
        let long = format!(
            "{}; {}; in space, side view at 30°",
            "a".repeat(90),
            "b".repeat(40)
        );
        let lines = caption_lines(&long);
        assert_eq!(lines.len(), 2, "{lines:?}");
        assert!(lines[0].ends_with(';') && lines[1] == "in space, side view at 30°");
        assert!(lines.iter().all(|l| l.chars().count() <= CAPTION_CHARS));
    }

    /// The colour of pixel `(x, y)` of a PNG file.
    fn pixel(png: &[u8], (x, y): (usize, usize)) -> [u8; 3] {
        let mut reader = png::Decoder::new(std::io::Cursor::new(png))
            .read_info()
            .unwrap();
        let mut rgb = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut rgb).unwrap();
        let at = 3 * (y * info.width as usize + x);
        [rgb[at], rgb[at + 1], rgb[at + 2]]
    }

    #[test]
    fn a_static_output_is_read_back_and_bad_input_is_named() {
        let dir = std::env::temp_dir().join(format!("cable-shape-load-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        let json = r#"{"name":"m","end":"fixed","anchor":[20.0,-10.0],"top_tension":12.5,
            "anchor_tension":3.0,"touchdown":{"node":2,"x":10.0,"z":-10.0,"length_on_bottom_m":10.0},
            "dimensions":3,"plane_heading_deg":90.0,"seabed":{"depth":10.0,"slope":[0.0,0.0]}}"#;
        fs::write(dir.join(STATIC_JSON), json).unwrap();
        // A 3D shape along +y (heading 90°): back in its plane, x = y.
        fs::write(
            dir.join(SHAPE_CSV),
            "node,x,y,z\n0,0,0,0\n1,0,5,-5\n2,0,10,-10\n3,0,20,-10\n",
        )
        .unwrap();
        let shape = load(&dir).unwrap();
        let xs: Vec<f64> = shape.nodes.iter().map(|n| n[0].round()).collect();
        assert_eq!(xs, [0.0, 5.0, 10.0, 20.0]);
        assert_eq!(shape.touchdown(), Some(2));
        assert_eq!(
            shape.bed,
            Some(Bed {
                depth: 10.0,
                slope: [0.0, 0.0]
            })
        );
        assert_eq!(
            shape.caption,
            "3 links, fixed end held at (20.00, -10.00) m; top tension 12.5 N, anchor tension 3.0 N; \
             touchdown at x = 10.0 m, 10.0 m on the bottom; in its plane, heading 90°"
        );
        fs::write(dir.join(SHAPE_CSV), "node,x,y,z\n0,0,0,0\n1,0,oops,-5\n").unwrap();
        let err = load(&dir).unwrap_err();
        assert_eq!(err.exit_code(), 2);
        assert!(err.to_string().contains("shape.csv: line 3"), "{err}");
        fs::write(dir.join(SHAPE_CSV), "node,x,y,z\n0,0,0,0\n1,0,NaN,-5\n").unwrap();
        let err = load(&dir).unwrap_err().to_string();
        assert!(
            err.contains("line 3, column `y`: `NaN` is not finite"),
            "{err}"
        );
        // static.json's links and shape.csv's nodes agree.
        fs::write(
            dir.join(STATIC_JSON),
            json.replace("\"dimensions\"", "\"links\":3,\"dimensions\""),
        )
        .unwrap();
        fs::write(dir.join(SHAPE_CSV), "node,x,y,z\n0,0,0,0\n1,0,5,-5\n").unwrap();
        let err = load(&dir).unwrap_err().to_string();
        assert!(
            err.contains("2 nodes, but static.json has 3 links (4 nodes)"),
            "{err}"
        );
        fs::write(dir.join(STATIC_JSON), r#"{"end":"fixed","dimensions":3}"#).unwrap();
        fs::write(dir.join(SHAPE_CSV), "node,x,y,z\n0,0,0,0\n").unwrap();
        let err = load(&dir).unwrap_err().to_string();
        assert!(
            err.contains("static.json") && err.contains("top_tension"),
            "{err}"
        );
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_bed_and_the_touchdown_are_where_their_metres_are() {
        // Down from the hang-off to a bed 50 m down at x = 50, then along it.
        let mut nodes: Vec<[f64; 2]> = (0..=10)
            .map(|k| [5.0 * k as f64, -5.0 * k as f64])
            .collect();
        nodes.extend((1..=10).map(|k| [50.0 + 5.0 * k as f64, -50.0]));
        let mut shape = StaticShape {
            name: "bed".into(),
            caption: "a test".into(),
            end: End::Fixed,
            nodes,
            bed: Some(Bed {
                depth: 50.0,
                slope: [0.0, 0.0],
            }),
        };
        assert_eq!(shape.touchdown(), Some(10));
        let (png, view) = render(&shape, (800, 600)).unwrap();
        let round = |(x, y): (f64, f64)| (x.round() as usize, y.round() as usize);
        let c = colour::TOUCHDOWN;
        assert_eq!(
            pixel(&png, round(view.to_pixel(50.0, -50.0))),
            [c.0, c.1, c.2]
        );
        // The ground under the bed, across the picture.
        let s = colour::SEABED;
        for x in [-1.0, 30.0, 99.0] {
            assert_eq!(
                pixel(&png, round(view.to_pixel(x, -51.5))),
                [s.0, s.1, s.2],
                "{x}"
            );
        }
        // No bed: none of its colour, and no touchdown.
        shape.bed = None;
        assert_eq!(shape.touchdown(), None);
        let (png, view) = render(&shape, (800, 600)).unwrap();
        assert_eq!(
            pixel(&png, round(view.to_pixel(33.0, -51.5))),
            [255, 255, 255]
        );
    }
}
