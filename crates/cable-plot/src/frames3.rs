//! `frames.png` of a 3D run: the configurations overlaid and coloured by
//! time, as for a planar run, in three views of the same box around them:
//! the side (x–z) and the plan (x–y) next to each other, and under them the
//! oblique view ([`OBLIQUE_VIEW`]) with the box drawn and its axes ticked.
//! Each view is at equal scale.

use plotters::prelude::*;

use crate::axes3::{self, Box3};
use crate::bed::Bed;
use crate::chart::{self, Area, Chart, Frame, Pass, message};
use crate::data::RunData;
use crate::frames::{draw_bed_side, draw_configurations, draw_head, draw_side, legend, times_of};
use crate::projection::{OBLIQUE_VIEW, Pane, Projection};
use crate::style::{self, colour};
use crate::{FRAMES_PNG, PlotError, PlotOptions, raster};

/// The views, left to right and top to bottom, with their titles and the
/// names of their axes (none for the oblique view: its box has them).
fn views() -> [(Projection, String, Option<[&'static str; 2]>); 3] {
    let (azimuth, elevation) = OBLIQUE_VIEW;
    [
        (
            Projection::SIDE,
            "side (x–z), looking along +y".into(),
            Some(["x (m)", "z (m)"]),
        ),
        (
            Projection::PLAN,
            "plan (x–y), looking down".into(),
            Some(["x (m)", "y (m)"]),
        ),
        (
            Projection::oblique_view(),
            format!(
                "oblique, azimuth {}°, elevation {}°",
                style::tick(azimuth),
                style::tick(elevation)
            ),
            None,
        ),
    ]
}

/// What the line under the title says of the axes.
const AXES: &str = "3D: x and y horizontal, z up, origin at the hang-off";

/// Pixels kept on every side of the oblique view's box for its labels.
const OBLIQUE_MARGIN: u32 = 60;
/// The oblique view's picture plane grown by this fraction of the box's
/// span on each side.
const OBLIQUE_PAD: f64 = 0.02;

/// How the three views share the picture.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Arrangement {
    /// The side and plan views next to each other, the oblique view under
    /// them.
    TwoRows,
    /// All three next to each other.
    OneRow,
}

/// The arrangement in which the smallest of the views' scales (pixels a
/// metre) is largest, for views whose picture planes span `spans` metres
/// across and up (side, plan, oblique), in a plotting area of `size` pixels.
fn arrangement(spans: [(f64, f64); 3], (w, h): (u32, u32)) -> Arrangement {
    let (w, h) = (f64::from(w), f64::from(h));
    let smallest = |panes: [(f64, f64); 3]| {
        let mut smallest = f64::INFINITY;
        for (k, ((pw, ph), (across, up))) in panes.into_iter().zip(spans).enumerate() {
            // The title, and the tick labels of a chart or the room kept
            // around the oblique view's box.
            let (room_x, room_y, grow) = if k < 2 {
                (90.0, 91.0, 1.0)
            } else {
                let m = f64::from(2 * OBLIQUE_MARGIN);
                (m, 26.0 + m, 1.0 + 2.0 * OBLIQUE_PAD)
            };
            let scale = ((pw - room_x) / (across * grow)).min((ph - room_y) / (up * grow));
            smallest = smallest.min(scale);
        }
        smallest
    };
    let two_rows = smallest([(w / 2.0, h / 2.0), (w / 2.0, h / 2.0), (w, h / 2.0)]);
    let one_row = smallest([(w / 3.0, h); 3]);
    if one_row > two_rows {
        Arrangement::OneRow
    } else {
        Arrangement::TwoRows
    }
}

/// The bytes of `frames.png`, the times it shows and its views.
type Picture = (Vec<u8>, Vec<f64>, Vec<Pane>);

/// Draws `frames.png` of the rows `rows` of a 3D run (as
/// `frames::render` draws a planar run's): its bytes, the times shown and
/// the three views ([`views`]), side, plan and oblique.
pub fn render(
    run: &RunData,
    rows: &[usize],
    interval: f64,
    opts: &PlotOptions,
    big: &mut Vec<u8>,
) -> Result<Picture, PlotError> {
    let times = times_of(run, rows);
    let bounds = run.bounds_3d(rows.iter().copied());
    let bed = run.seabed.filter(|b| b.is_near_bounds(bounds));
    let scene = Scene {
        run,
        rows,
        interval,
        cube: Box3::around(bed.map_or(bounds, |b| b.extend(bounds))),
        flat: views().map(|(p, _, _)| run.projected(rows, &p)),
        bed,
        touchdowns: run.touchdowns(rows),
    };
    let (w, h) = opts.frames_size;
    let s = style::SUPERSAMPLE;
    let small = w as usize * h as usize * 3;
    let big = raster::sized(big, small * (s * s) as usize, small);
    let draw_error = |message| PlotError::Draw {
        file: FRAMES_PNG,
        message,
    };
    // As for a planar run: the mesh at the final size in the end of `big`,
    // doubled into all of it, then the rest at the large size.
    let tail = big.len() - small;
    scene
        .draw(&mut big[tail..], (w, h), 1, Pass::Mesh)
        .map_err(draw_error)?;
    raster::upsample_in_place(big, w, h, s);
    let panes = scene.draw(big, (w, h), s, Pass::Rest).map_err(draw_error)?;
    let rgb = raster::shrink(big, w * s, h * s, s);
    let png = raster::encode_png(FRAMES_PNG, rgb, w, h)?;
    let panes = panes
        .into_iter()
        .map(|p| Pane {
            view: p.view.shrunk(s),
            ..p
        })
        .collect();
    Ok((png, times, panes))
}

/// What the picture shows.
struct Scene<'a> {
    run: &'a RunData,
    rows: &'a [usize],
    interval: f64,
    /// The box every view holds.
    cube: Box3,
    /// The rows as each of [`views`] shows them.
    flat: [RunData; 3],
    /// The seabed, when it is near enough the cable to be drawn.
    bed: Option<Bed>,
    /// The touchdown of each of `rows`.
    touchdowns: Vec<Option<usize>>,
}

impl Scene<'_> {
    /// Draws one pass of the picture, `w × h` pixels drawn `s` times
    /// larger, on `rgb` (white, or the mesh for [`Pass::Rest`]): the panes.
    fn draw(
        &self,
        rgb: &mut [u8],
        (w, h): (u32, u32),
        s: u32,
        pass: Pass,
    ) -> Result<Vec<Pane>, String> {
        let root = BitMapBackend::with_buffer(rgb, (w * s, h * s)).into_drawing_area();
        let (head, body) = root.split_vertically(64 * s);
        if pass == Pass::Rest {
            draw_head(self.run, self.rows, self.interval, &head, s, AXES)?;
        }
        let side_width = 200.min(w / 3) * s;
        let (plot, side) = body.split_horizontally(w * s - side_width);
        let (pw, ph) = plot.dim_in_pixel();
        let spans = views().map(|(p, _, _)| {
            let (u, v) = self.cube.plane_ranges(&p);
            (u.1 - u.0, v.1 - v.0)
        });
        let areas = match arrangement(spans, (pw / s, ph / s)) {
            Arrangement::TwoRows => {
                let (top, bottom) = plot.split_vertically(ph / 2);
                let (left, right) = top.split_horizontally(pw / 2);
                vec![left, right, bottom]
            }
            Arrangement::OneRow => plot.split_evenly((1, 3)),
        };
        let times = &self.flat[0].t;
        let (t_first, t_last) = (times[0], times[times.len() - 1]);
        let fraction = |t: f64| {
            if t_last > t_first {
                (t - t_first) / (t_last - t_first)
            } else {
                0.0
            }
        };
        let mut panes = Vec::with_capacity(3);
        for (k, ((_, title, _), area)) in views().into_iter().zip(&areas).enumerate() {
            let (head, body) = area.split_vertically(26 * s);
            if pass == Pass::Rest {
                head.draw(&Text::new(
                    title,
                    (16 * s as i32, 6 * s as i32),
                    style::bold(16.0 * f64::from(s)),
                ))
                .map_err(message)?;
            }
            let pane = self.draw_pane((&root, &body), k, &fraction, s, pass)?;
            panes.push(pane);
        }
        if pass == Pass::Rest {
            draw_side(&side, legend(self.run), times, fraction, s)?;
        }
        root.present().map_err(message)?;
        Ok(panes)
    }

    /// The `k`th of [`views`] on `body` (of `root`): its axes (a chart's
    /// mesh, or the box for the oblique view) in the [`Pass::Mesh`], the
    /// configurations in the [`Pass::Rest`].
    fn draw_pane(
        &self,
        (root, body): (&Area<'_>, &Area<'_>),
        k: usize,
        fraction: &dyn Fn(f64) -> f64,
        s: u32,
        pass: Pass,
    ) -> Result<Pane, String> {
        let (projection, _, names) = &views()[k];
        let (u, v) = self.cube.plane_ranges(projection);
        let (layout, u, v) = match names {
            Some(_) => (
                Frame {
                    margin: 10,
                    x_labels: 45,
                    y_labels: 70,
                },
                u,
                v,
            ),
            // Room around the box for its tick labels and the axes' names.
            None => (
                Frame {
                    margin: OBLIQUE_MARGIN,
                    x_labels: 0,
                    y_labels: 0,
                },
                style::padded(u.0, u.1, OBLIQUE_PAD, 1.0),
                style::padded(v.0, v.1, OBLIQUE_PAD, 1.0),
            ),
        };
        let (mut chart, view) = chart::equal_aspect(body, layout.scaled(s), u, v)?;
        let pane = Pane {
            projection: *projection,
            view,
        };
        match (pass, *names) {
            (Pass::Mesh, Some([x, y])) => chart::draw_mesh(&mut chart, x, y, 15, (8, 8), s)?,
            (Pass::Mesh, None) => {
                axes3::draw(root, &self.cube, projection, &|p| pane.to_pixel(p), 13, s)?
            }
            (Pass::Rest, _) => {
                if let Some(bed) = &self.bed {
                    self.draw_bed(&mut chart, bed, k, &pane, s)?;
                }
                let flat = &self.flat[k];
                let rows: Vec<usize> = (0..flat.rows()).collect();
                draw_configurations(&mut chart, flat, &rows, &self.touchdowns, fraction, s)?;
            }
        }
        Ok(pane)
    }
}

impl Scene<'_> {
    /// The seabed in the `k`th of [`views`]: from the side its trace, the
    /// ground below it (and, if it slopes across y, its far edge); from
    /// above nothing (the touchdown is marked); in the oblique view the
    /// patch of it under the box, tinted, outlined and ruled.
    fn draw_bed(
        &self,
        chart: &mut Chart<'_, '_>,
        bed: &Bed,
        k: usize,
        pane: &Pane,
        s: u32,
    ) -> Result<(), String> {
        let (x, y) = (
            (self.cube.lo[0], self.cube.hi[0]),
            (self.cube.lo[1], self.cube.hi[1]),
        );
        match k {
            0 => {
                let (top, low) = bed.seen_from_side(y);
                draw_bed_side(chart, &top, &pane.view, s)?;
                if low < -top.depth {
                    let edge = Bed { depth: -low, ..top };
                    if let (Some([a, b]), _) = edge.side(pane.view.x_range, pane.view.z_range) {
                        chart
                            .draw_series(LineSeries::new(
                                [a, b],
                                colour::SEABED_LINE.mix(0.6).stroke_width(s),
                            ))
                            .map_err(message)?;
                    }
                }
                Ok(())
            }
            1 => Ok(()),
            _ => draw_patch(chart, bed, (x, y), &pane.projection, s, true),
        }
    }
}

/// The patch of `bed` under `x` by `y` on `chart`, whose plane is that of
/// `projection`: a light tint (if `tint`), ruled eight times each way, and
/// its outline. Without the tint every colour is opaque and on the
/// animation's palette.
pub fn draw_patch(
    chart: &mut Chart<'_, '_>,
    bed: &Bed,
    (x, y): ((f64, f64), (f64, f64)),
    projection: &Projection,
    s: u32,
    tint: bool,
) -> Result<(), String> {
    const RULES: usize = 8;
    let corners = bed.patch(x, y).map(|p| projection.project(p));
    let rule = if tint {
        colour::SEABED_LINE.mix(0.45)
    } else {
        colour::SEABED.to_rgba()
    };
    if tint {
        let fill = colour::SEABED.mix(0.45).filled();
        chart
            .draw_series([Polygon::new(corners.to_vec(), fill)])
            .map_err(message)?;
    }
    let at = |u: f64, v: f64| {
        let a = x.0 + u * (x.1 - x.0);
        let b = y.0 + v * (y.1 - y.0);
        projection.project([a, b, bed.elevation(a, b)])
    };
    for r in 1..RULES {
        let f = r as f64 / RULES as f64;
        for line in [[at(f, 0.0), at(f, 1.0)], [at(0.0, f), at(1.0, f)]] {
            chart
                .draw_series(LineSeries::new(line, rule.stroke_width(s)))
                .map_err(message)?;
        }
    }
    let mut outline = corners.to_vec();
    outline.push(corners[0]);
    chart
        .draw_series(LineSeries::new(
            outline,
            colour::SEABED_LINE.stroke_width(s),
        ))
        .map_err(message)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tall_cables_go_in_one_row_and_wide_ones_in_two() {
        // A cable 40 m deep within 10 m of its axis: three tall views side
        // by side draw the smallest of them larger.
        let tall = [(21.0, 42.0), (21.0, 21.0), (29.0, 47.0)];
        assert_eq!(arrangement(tall, (1000, 836)), Arrangement::OneRow);
        // An 80 m span 60 m deep, nearly in its plane: the side and plan
        // over the oblique view.
        let wide = [(84.0, 63.0), (84.0, 10.0), (75.0, 60.0)];
        assert_eq!(arrangement(wide, (1000, 836)), Arrangement::TwoRows);
        // Views titled as they are drawn.
        let names: Vec<String> = views().into_iter().map(|(_, title, _)| title).collect();
        assert_eq!(
            names,
            [
                "side (x–z), looking along +y",
                "plan (x–y), looking down",
                "oblique, azimuth -35°, elevation 25°"
            ]
        );
    }
}
