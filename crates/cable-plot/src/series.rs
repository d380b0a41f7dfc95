//! `series.png`: the trajectory and position of the terminal mass (the middle
//! node for a fixed end), the platform heave, the energies and any tensions
//! (columns named `*tension*`) against time. Of a 3D run, the trajectory
//! from the side and from above, the position's x, y and z, and the
//! hang-off's when it follows a prescribed path.

use cable_scenario::output::series as columns;
use plotters::prelude::*;

use crate::chart::{self, Area, Frame, Pass, message};
use crate::data::{End, RunData, Series};
use crate::style::{self, colour};
use crate::{PlotError, PlotOptions, SERIES_PNG, raster};

/// One line of a panel.
struct Line {
    label: String,
    points: Vec<(f64, f64)>,
}

/// One panel of the grid.
struct Panel {
    title: String,
    x_desc: String,
    y_desc: String,
    lines: Vec<Line>,
    /// Metres against metres: equal aspect, start and end marked.
    trajectory: bool,
}

/// Draws `series.png`, in `big` (as for `frames::render`).
pub fn render(run: &RunData, opts: &PlotOptions, big: &mut Vec<u8>) -> Result<Vec<u8>, PlotError> {
    let (w, h) = opts.series_size;
    let s = style::SUPERSAMPLE;
    let small = w as usize * h as usize * 3;
    let big = raster::sized(big, small * (s * s) as usize, small);
    let draw_error = |message| PlotError::Draw {
        file: SERIES_PNG,
        message,
    };
    // As for frames.png: the mesh at the final size, doubled, then the rest.
    let panels = panels(run);
    let tail = big.len() - small;
    draw(run, &panels, &mut big[tail..], (w, h), 1, Pass::Mesh).map_err(draw_error)?;
    raster::upsample_in_place(big, w, h, s);
    draw(run, &panels, big, (w, h), s, Pass::Rest).map_err(draw_error)?;
    let rgb = raster::shrink(big, w * s, h * s, s);
    raster::encode_png(SERIES_PNG, rgb, w, h)
}

fn panels(run: &RunData) -> Vec<Panel> {
    let s = &run.series;
    // The free end's terminal mass; for a fixed end, whose last node does
    // not move, the middle node.
    let (node, whose) = match run.end {
        End::Free => (run.nodes - 1, "the terminal mass".to_string()),
        End::Fixed => (run.nodes / 2, format!("mid-cable node {}", run.nodes / 2)),
    };
    let three = run.dimensions() == 3;
    let path: Vec<[f64; 3]> = (0..run.rows()).map(|i| run.point(i, node)).collect();
    let trajectory = |title: String, y_desc: &str, axis: usize| Panel {
        title,
        x_desc: "x (m)".into(),
        y_desc: y_desc.into(),
        lines: vec![Line {
            label: "path".into(),
            points: path.iter().map(|p| (p[0], p[axis])).collect(),
        }],
        trajectory: true,
    };
    let mut panels = if three {
        vec![
            trajectory(format!("Trajectory of {whose}, side (x–z)"), "z (m)", 2),
            trajectory(format!("Trajectory of {whose}, plan (x–y)"), "y (m)", 1),
        ]
    } else {
        vec![trajectory(format!("Trajectory of {whose}"), "z (m)", 2)]
    };
    let heave = match s.column(columns::Y) {
        Some(y) => against_t(s, y, 1.0),
        None => (0..run.rows())
            .map(|i| (run.t[i], -run.node(i, 0).1))
            .collect(),
    };
    panels.push(Panel {
        title: "Platform heave".into(),
        x_desc: "t (s)".into(),
        y_desc: "y (m, positive down)".into(),
        lines: vec![Line {
            label: "y".into(),
            points: heave,
        }],
        trajectory: false,
    });
    let axes: &[(&str, usize)] = if three {
        &[("x", 0), ("y", 1), ("z", 2)]
    } else {
        &[("x", 0), ("z", 2)]
    };
    panels.push(Panel {
        title: format!("Position of {whose}"),
        x_desc: "t (s)".into(),
        y_desc: "m".into(),
        lines: axes
            .iter()
            .map(|&(label, axis)| Line {
                label: label.into(),
                points: run
                    .t
                    .iter()
                    .zip(&path)
                    .map(|(&t, p)| (t, p[axis]))
                    .collect(),
            })
            .collect(),
        trajectory: false,
    });
    panels.extend(energy(s));
    panels.extend(tension(s));
    if three {
        panels.extend(hang_off(s));
    }
    panels
}

/// The values of a column of `s` against its times, divided by `scale`.
fn against_t(s: &Series, values: &[f64], scale: f64) -> Vec<(f64, f64)> {
    s.t.iter()
        .zip(values)
        .map(|(&t, &v)| (t, v / scale))
        .collect()
}

/// The energies and their sum, if `s` has any.
fn energy(s: &Series) -> Option<Panel> {
    let energies: Vec<(&str, &[f64])> = [columns::KINETIC, columns::POTENTIAL, columns::DISSIPATED]
        .iter()
        .filter_map(|&name| s.column(name).map(|v| (name, v)))
        .collect();
    if energies.is_empty() {
        return None;
    }
    let mut totals = None;
    if energies.len() == 3 {
        totals = Some(
            (0..s.t.len())
                .map(|i| energies.iter().map(|(_, v)| v[i]).sum::<f64>())
                .collect::<Vec<f64>>(),
        );
    }
    let max = energies
        .iter()
        .flat_map(|(_, v)| v.iter())
        .chain(totals.iter().flatten())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let (scale, prefix) = style::si_scale(max);
    let mut lines: Vec<Line> = energies
        .iter()
        .map(|(name, v)| Line {
            label: (*name).into(),
            points: against_t(s, v, scale),
        })
        .collect();
    if let Some(total) = &totals {
        lines.push(Line {
            label: "sum".into(),
            points: against_t(s, total, scale),
        });
    }
    Some(Panel {
        title: "Energy".into(),
        x_desc: "t (s)".into(),
        y_desc: format!("{prefix}J"),
        lines,
        trajectory: false,
    })
}

/// The columns of `s` named `*tension*`, if it has any.
fn tension(s: &Series) -> Option<Panel> {
    let tensions: Vec<(&str, &[f64])> = s
        .columns
        .iter()
        .filter(|(name, _)| name.contains("tension"))
        .map(|(name, v)| (name.as_str(), v.as_slice()))
        .collect();
    if tensions.is_empty() {
        return None;
    }
    let max = tensions
        .iter()
        .flat_map(|(_, v)| v.iter())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let (scale, prefix) = style::si_scale(max);
    Some(Panel {
        title: "Tension".into(),
        x_desc: "t (s)".into(),
        y_desc: format!("{prefix}N"),
        lines: tensions
            .iter()
            .map(|(name, v)| Line {
                label: name.replace('_', " "),
                points: against_t(s, v, scale),
            })
            .collect(),
        trajectory: false,
    })
}

/// The hang-off's x, y and z of a 3D run whose hang-off follows a
/// prescribed path (those of its columns `s` has).
fn hang_off(s: &Series) -> Option<Panel> {
    let lines: Vec<Line> = [
        ("x", columns::HANG_OFF_X),
        ("y", columns::HANG_OFF_Y),
        ("z", columns::HANG_OFF_Z),
    ]
    .into_iter()
    .filter_map(|(label, name)| {
        s.column(name).map(|v| Line {
            label: label.into(),
            points: against_t(s, v, 1.0),
        })
    })
    .collect();
    (!lines.is_empty()).then(|| Panel {
        title: "Position of the hang-off (prescribed)".into(),
        x_desc: "t (s)".into(),
        y_desc: "m".into(),
        lines,
        trajectory: false,
    })
}

/// Draws one pass of the picture, `w × h` pixels drawn `s` times larger, on
/// `rgb` (white, or the mesh for [`Pass::Rest`]).
fn draw(
    run: &RunData,
    panels: &[Panel],
    rgb: &mut [u8],
    (w, h): (u32, u32),
    s: u32,
    pass: Pass,
) -> Result<(), String> {
    let root = BitMapBackend::with_buffer(rgb, (w * s, h * s)).into_drawing_area();
    let (head, body) = root.split_vertically(50 * s);
    let end = match run.end {
        End::Free => "free end",
        End::Fixed => "fixed end",
    };
    let end = if run.dimensions() == 3 {
        format!("3D, {end}")
    } else {
        end.to_string()
    };
    let title = Text::new(
        format!(
            "{}: time series ({end}, {} links, t = {} to {} s)",
            run.name,
            run.nodes - 1,
            style::tick(run.t[0]),
            style::tick(run.t[run.rows() - 1])
        ),
        (20 * s as i32, 12 * s as i32),
        style::bold(22.0 * f64::from(s)),
    );
    if pass == Pass::Rest {
        head.draw(&title).map_err(message)?;
    }
    let cols = 2;
    let rows = panels.len().div_ceil(cols);
    let areas = body.split_evenly((rows, cols));
    for (panel, area) in panels.iter().zip(&areas) {
        draw_panel(panel, area, s, pass)?;
    }
    root.present().map_err(message)
}

fn range_of<'a>(values: impl Iterator<Item = &'a f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
        (lo.min(v), hi.max(v))
    });
    if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) }
}

/// A legend entry drawn in a panel's title row.
enum Key {
    Line(RGBColor),
    Dot(RGBColor),
}

fn draw_panel(panel: &Panel, area: &Area<'_>, s: u32, pass: Pass) -> Result<(), String> {
    let si = s as i32;
    let area = area.margin(4 * s, 4 * s, 10 * s, 14 * s);
    let (head, body) = area.split_vertically(30 * s);
    if pass == Pass::Rest {
        draw_key(panel, &head, s)?;
    }

    let xs = range_of(
        panel
            .lines
            .iter()
            .flat_map(|l| l.points.iter().map(|p| &p.0)),
    );
    let ys = range_of(
        panel
            .lines
            .iter()
            .flat_map(|l| l.points.iter().map(|p| &p.1)),
    );
    let layout = Frame {
        margin: 8,
        x_labels: 45,
        y_labels: 72,
    }
    .scaled(s);
    let mut chart = if panel.trajectory {
        let x = style::padded(xs.0, xs.1, 0.05, 1.0);
        let z = style::padded(ys.0, ys.1, 0.05, 1.0);
        chart::equal_aspect(&body, layout, x, z)?.0
    } else {
        let y = style::padded(ys.0, ys.1, 0.05, 1e-9_f64.max(ys.1.abs() * 1e-6));
        chart::drawable(xs, y)?;
        ChartBuilder::on(&body)
            .margin(layout.margin)
            .x_label_area_size(layout.x_labels)
            .y_label_area_size(layout.y_labels)
            .build_cartesian_2d(xs.0..xs.1, y.0..y.1)
            .map_err(message)?
    };
    if pass == Pass::Mesh {
        return chart::draw_mesh(&mut chart, &panel.x_desc, &panel.y_desc, 15, (10, 8), s);
    }
    for (k, line) in panel.lines.iter().enumerate() {
        let c = colour::LINES[k % colour::LINES.len()];
        chart
            .draw_series(LineSeries::new(
                line.points.iter().copied(),
                c.stroke_width(2 * s),
            ))
            .map_err(message)?;
    }
    if panel.trajectory
        && let (Some(&first), Some(&last)) =
            (panel.lines[0].points.first(), panel.lines[0].points.last())
    {
        let start =
            EmptyElement::at(first) + Circle::new((0, 0), 6 * si, colour::LINES[2].filled());
        let end = EmptyElement::at(last) + Circle::new((0, 0), 6 * si, colour::MASS.filled());
        chart.draw_series([start, end]).map_err(message)?;
    }
    Ok(())
}

/// A panel's title, and the legend beside it.
fn draw_key(panel: &Panel, head: &Area<'_>, s: u32) -> Result<(), String> {
    let si = s as i32;
    let title = style::bold(18.0 * f64::from(s));
    head.draw(&Text::new(
        panel.title.clone(),
        (70 * si, 8 * si),
        title.clone(),
    ))
    .map_err(message)?;
    // The legend goes in the title row, right of the title, so that it never
    // hides a line.
    let mut keys: Vec<(String, Key)> = Vec::new();
    if panel.lines.len() > 1 {
        for (k, line) in panel.lines.iter().enumerate() {
            keys.push((
                line.label.clone(),
                Key::Line(colour::LINES[k % colour::LINES.len()]),
            ));
        }
    }
    if panel.trajectory {
        keys.push(("start".into(), Key::Dot(colour::LINES[2])));
        keys.push(("end".into(), Key::Dot(colour::MASS)));
    }
    let key_font = style::regular(14.0 * f64::from(s));
    let (title_w, _) = head
        .estimate_text_size(&panel.title, &title.clone().into())
        .map_err(message)?;
    let mut x = 70 * si + title_w as i32 + 24 * si;
    let y = 17 * si;
    for (label, key) in &keys {
        match key {
            Key::Line(c) => head
                .draw(&PathElement::new(
                    vec![(x, y), (x + 22 * si, y)],
                    c.stroke_width(2 * s),
                ))
                .map_err(message)?,
            Key::Dot(c) => head
                .draw(&Circle::new((x + 11 * si, y), 5 * si, c.filled()))
                .map_err(message)?,
        }
        x += 28 * si;
        head.draw(&Text::new(label.clone(), (x, y - 8 * si), key_font.clone()))
            .map_err(message)?;
        let (lw, _) = head
            .estimate_text_size(label, &key_font.clone().into())
            .map_err(message)?;
        x += lw as i32 + 16 * si;
    }

    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn titles(panels: &[Panel]) -> Vec<&str> {
        panels.iter().map(|p| p.title.as_str()).collect()
    }

    fn labels(panel: &Panel) -> Vec<&str> {
        panel.lines.iter().map(|l| l.label.as_str()).collect()
    }

    #[test]
    fn a_3d_run_shows_its_plan_and_the_tip_s_y() {
        let frames = "t,x0,y0,z0,x1,y1,z1\n0,0,0,0,1,2,-3\n1,0,0,0,-1,0.5,-2\n";
        let series = "t,y,tip_y,kinetic,hang_off_x,hang_off_y,hang_off_z\n\
                      0,0,2,1,0,0,0\n1,0.1,0.5,2,1,-1,0.5\n";
        let run = RunData::parse(
            (
                "run.json",
                r#"{"dimensions":3,"scenario":{"end":{"kind":"free"}}}"#,
            ),
            ("frames.csv", frames),
            ("series.csv", series),
        )
        .unwrap();
        let panels = panels(&run);
        assert_eq!(
            titles(&panels),
            [
                "Trajectory of the terminal mass, side (x–z)",
                "Trajectory of the terminal mass, plan (x–y)",
                "Platform heave",
                "Position of the terminal mass",
                "Energy",
                "Position of the hang-off (prescribed)",
            ]
        );
        assert_eq!(panels[0].lines[0].points, [(1.0, -3.0), (-1.0, -2.0)]);
        assert_eq!(panels[1].lines[0].points, [(1.0, 2.0), (-1.0, 0.5)]);
        assert!(
            panels[1].trajectory
                && (panels[1].x_desc.as_str(), panels[1].y_desc.as_str()) == ("x (m)", "y (m)")
        );
        let position = &panels[3];
        assert_eq!(labels(position), ["x", "y", "z"]);
        assert_eq!(position.lines[1].points, [(0.0, 2.0), (1.0, 0.5)]);
        assert_eq!(labels(&panels[5]), ["x", "y", "z"]);
        assert_eq!(panels[5].lines[1].points, [(0.0, 0.0), (1.0, -1.0)]);
    }

    #[test]
    fn a_planar_run_keeps_its_panels() {
        let run = RunData::parse(
            ("run.json", r#"{"scenario":{"end":{"kind":"fixed"}}}"#),
            (
                "frames.csv",
                "t,x0,z0,x1,z1,x2,z2\n0,0,0,1,-1,2,-2\n1,0,0,1,-2,2,-2\n",
            ),
            ("series.csv", "t,y,hang_off_x\n0,0,1\n1,0.1,2\n"),
        )
        .unwrap();
        let panels = panels(&run);
        assert_eq!(
            titles(&panels),
            [
                "Trajectory of mid-cable node 1",
                "Platform heave",
                "Position of mid-cable node 1",
            ]
        );
        assert_eq!(labels(&panels[2]), ["x", "z"]);
        assert_eq!(panels[2].lines[1].points, [(0.0, -1.0), (1.0, -2.0)]);
    }
}
