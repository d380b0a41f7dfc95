//! `shape.png` of `cable static`: the static shape seen from the side (in
//! the shape's vertical plane), the seabed and the touchdown marked.

use plotters::prelude::*;

use crate::bed::Bed;
use crate::chart::{self, Frame, Pass, message};
use crate::data::End;
use crate::frames::{draw_bed_side, draw_touchdown};
use crate::style::{self, colour};
use crate::{PlotError, View, raster};

pub use cable_scenario::output::SHAPE_PNG;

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
        bed.touchdown(self.nodes.len(), |k| {
            let [x, z] = self.nodes[k];
            [x, 0.0, z]
        })
    }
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
    let (head, plot) = root.split_vertically(64 * s);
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
    head.draw(&Text::new(
        shape.caption.clone(),
        (20 * si, 40 * si),
        style::regular(16.0 * sf).color(&RGBColor(80, 80, 80)),
    ))
    .map_err(message)?;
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

#[cfg(test)]
mod tests {
    use super::*;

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
