//! Cartesian charts in metres at equal aspect, shared by the pictures.

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use crate::View;
use crate::style::{self, FONT};

/// A chart in f64 coordinates drawn into an RGB buffer.
pub type Chart<'a, 'b> =
    ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A drawing area of an RGB buffer in pixel coordinates.
pub type Area<'b> = DrawingArea<BitMapBackend<'b>, Shift>;

/// The space around a chart's plotting area, in pixels.
#[derive(Debug, Clone, Copy)]
pub struct Frame {
    /// On every side.
    pub margin: u32,
    /// Below the plot, for the x labels.
    pub x_labels: u32,
    /// Left of the plot, for the y labels.
    pub y_labels: u32,
}

impl Frame {
    /// Every size times `s`.
    pub fn scaled(self, s: u32) -> Frame {
        Frame {
            margin: self.margin * s,
            x_labels: self.x_labels * s,
            y_labels: self.y_labels * s,
        }
    }
}

/// What one drawing pass of a supersampled picture draws.
///
/// Plotters draws a line wider than a pixel as a polygon, a scan line at a
/// time, which makes the grid of a picture drawn at twice its size cost more
/// than everything else in it. So the axes, grid and tick labels are drawn at
/// the final size (lines a pixel wide), each pixel then doubled into the large
/// picture ([`crate::raster::upsample_in_place`]), and the rest drawn over
/// them at twice the size: averaged down, the grid comes back as drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pass {
    /// Axes, grid and tick labels, at the final size.
    Mesh,
    /// Everything else, at the large size.
    Rest,
}

/// Any drawing error as text.
pub fn message<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// An error unless the axis ranges `x` and `z` are finite, in order and of
/// a finite span: plotters asserts on a NaN range (and ±1e308 make one, as
/// their span is infinite). The data are checked before anything is drawn
/// (`RunData::check`), so this is the last line, not the first.
pub fn drawable(x: (f64, f64), z: (f64, f64)) -> Result<(), String> {
    for (name, (lo, hi)) in [("x", x), ("y", z)] {
        if !(lo.is_finite() && hi.is_finite() && lo <= hi && (hi - lo).is_finite()) {
            return Err(format!("the {name} axis from {lo} to {hi} cannot be drawn"));
        }
    }
    Ok(())
}

/// Builds a chart on `area` whose ranges hold `x` and `z` and are grown so
/// that a metre is as many pixels across as up. Nothing is drawn yet.
pub fn equal_aspect<'a, 'b>(
    area: &'a Area<'b>,
    frame: Frame,
    x: (f64, f64),
    z: (f64, f64),
) -> Result<(Chart<'a, 'b>, View), String> {
    let build = |x: (f64, f64), z: (f64, f64)| {
        ChartBuilder::on(area)
            .margin(frame.margin)
            .x_label_area_size(frame.x_labels)
            .y_label_area_size(frame.y_labels)
            .build_cartesian_2d(x.0..x.1, z.0..z.1)
            .map_err(message)
    };
    // The plotting area's size does not depend on the ranges: measure it with
    // a throwaway chart (building one draws nothing).
    let pixels = build((0.0, 1.0), (0.0, 1.0))?
        .plotting_area()
        .dim_in_pixel();
    let (x, z) = style::equal_aspect(x, z, pixels);
    drawable(x, z)?;
    let chart = build(x, z)?;
    let view = view_of(&chart, x, z);
    Ok((chart, view))
}

/// The pixel map of a chart with ranges `x` and `z`.
pub fn view_of(chart: &Chart<'_, '_>, x: (f64, f64), z: (f64, f64)) -> View {
    let lo = chart.backend_coord(&(x.0, z.0));
    let hi = chart.backend_coord(&(x.1, z.1));
    View {
        x_range: x,
        z_range: z,
        px: (f64::from(lo.0), f64::from(hi.0)),
        py: (f64::from(lo.1), f64::from(hi.1)),
    }
}

/// Axes, grid and labels in the common style; `scale` pixels per final pixel
/// (a picture drawn at twice its size and averaged down has `scale` 2).
pub fn draw_mesh(
    chart: &mut Chart<'_, '_>,
    x_desc: &str,
    y_desc: &str,
    label_size: u32,
    ticks: (usize, usize),
    scale: u32,
) -> Result<(), String> {
    let formatter = |v: &f64| style::tick(*v);
    let s = scale.max(1);
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_labels(ticks.0)
        .y_labels(ticks.1)
        .max_light_lines(1)
        .label_style((FONT, label_size * s))
        .axis_desc_style((FONT, (label_size + 2) * s))
        .x_label_formatter(&formatter)
        .y_label_formatter(&formatter)
        .set_all_tick_mark_size(5 * s)
        .axis_style(RGBColor(90, 90, 90).stroke_width(s))
        .bold_line_style(RGBColor(210, 210, 210).stroke_width(s))
        .light_line_style(style::colour::GRID.mix(0.6).stroke_width(s))
        .draw()
        .map_err(message)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_that_overflow_are_refused_before_plotters_sees_them() {
        // ±1e308 padded: the span is infinite, and so are the ends.
        let x = style::padded(-1e308, 1e308, 0.04, 1.0);
        assert!(x.0.is_infinite() && x.1.is_infinite(), "{x:?}");
        let err = drawable(x, (0.0, 1.0)).unwrap_err();
        assert!(err.contains("x axis"), "{err}");
        // Finite ends whose span overflows.
        let err = drawable((0.0, 1.0), (-f64::MAX, f64::MAX)).unwrap_err();
        assert!(err.contains("y axis"), "{err}");
        for bad in [(f64::NAN, 1.0), (0.0, f64::INFINITY), (1.0, 0.0)] {
            assert!(drawable(bad, (0.0, 1.0)).is_err(), "{bad:?}");
        }
        // A zero span is drawn (plotters maps it to the middle).
        drawable((2.0, 2.0), (-1e12, 1e12)).unwrap();
    }
}
