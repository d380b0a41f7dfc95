//! `cable static` for an anchored 3D line whose equilibrium leaves its
//! vertical plane (a current across it, a bed sloping across it): solved in
//! space ([`cable_runtime::analysis::statics3`]), written in the world frame.
//! The files are `cable static`'s, with 3-vectors where the planar solve has
//! pairs; `shape.png` is the view across the anchor's plane.

use cable_runtime::CableParams;
use cable_runtime::analysis::statics3::Equilibrium3;
use cable_scenario::output::{self as files, Csv};
use cable_scenario::{Scenario, Shape};
use clap::ArgMatches;

use crate::statics::{Error, kept_note, out_dir, still_water_note, tidy, write};

/// Where a static line first touches the seabed: the first node in contact
/// (from the hang-off, the anchor's own left out), and the length of line
/// from it to the end.
fn touchdown(params: &CableParams, nodes: &[[f64; 3]]) -> Option<(usize, f64)> {
    let bed = params.seabed.as_ref()?;
    let j = (1..nodes.len() - 1).find(|&j| bed.penetration(nodes[j]) > 0.0)?;
    Some((j, params.links[j..].iter().map(|l| l.length).sum::<f64>()))
}

fn norm(v: [f64; 3]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// `static.json`: the planar solve's keys, 3-vectors in the world frame.
fn static_json(
    s: &Scenario,
    params: &CableParams,
    eq: &Equilibrium3,
    nodes: &[[f64; 3]],
) -> serde_json::Value {
    let n = params.n();
    let c = params.hydro.current;
    serde_json::json!({
        "name": s.name,
        "cable_version": env!("CARGO_PKG_VERSION"),
        "converged": true,
        "links": n,
        "end": params.end.name(),
        "residual": {
            "scaled": eq.residual,
            "force_n_m": eq.force_residual,
            "position_m": eq.position_residual,
        },
        "iterations": eq.iterations,
        "continuation_steps": eq.continuation_steps,
        "stable": eq.stable,
        "platform": { "y": -eq.q[2], "solved": eq.platform_free },
        "top_tension": eq.top_tension(),
        "hang_off_force": eq.hang_off_force().map(tidy),
        "end_tension": norm(eq.joints[n - 1]),
        "anchor": eq.anchor,
        "anchor_force": eq.anchor_force.map(|f| f.map(tidy)),
        "anchor_tension": eq.anchor_tension(),
        "anchor_axial": eq.axial(n),
        "q": eq.q,
        "current": {
            "surface_m_s": c.surface,
            "shear_per_s": c.shear,
            "heading_deg": tidy(c.heading.to_degrees()),
        },
        "initial_shape_was_static": s.initial.shape == Shape::Static,
        "touchdown": touchdown(params, nodes).map(|(node, bottom)| serde_json::json!({
            "node": node,
            "x": nodes[node][0], "y": nodes[node][1], "z": nodes[node][2],
            "length_on_bottom_m": bottom,
        })),
        "dimensions": 3,
        // Solved in space: the shape leaves the anchor's vertical plane.
        "solved_in_space": true,
        "plane_heading_deg": s.static_plane_heading(),
        "plane_origin": crate::statics::plane_origin(s),
        // Under the plane, as the planar solve's (for `cable plot` to draw
        // shape.png again), and in the world.
        "seabed": plane_bed(s, params).map(|b| serde_json::json!({
            "depth": b.depth, "slope": b.slope,
        })),
        "seabed_world": params.seabed.as_ref().map(|b| serde_json::json!({
            "depth": b.depth, "slope": b.slope,
        })),
    })
}

/// The bed's section under the anchor's vertical plane, in that plane's
/// frame (from its origin, [`crate::statics::plane_origin`]).
fn plane_bed(s: &Scenario, params: &CableParams) -> Option<cable_plot::Bed> {
    let b = params.seabed.as_ref()?;
    let (sn, cs) = s.static_plane_heading().to_radians().sin_cos();
    let origin = crate::statics::plane_origin(s);
    Some(cable_plot::Bed {
        depth: origin[2] - b.elevation(origin[0], origin[1]),
        slope: [b.slope[0] * cs + b.slope[1] * sn, 0.0],
    })
}

/// `shape.png`: the shape seen across the anchor's vertical plane (each
/// node's distance along the plane from its origin, and its height), with
/// the bed's section under the plane.
fn shape_png(
    s: &Scenario,
    params: &CableParams,
    eq: &Equilibrium3,
    nodes: &[[f64; 3]],
) -> Result<Vec<u8>, cable_plot::PlotError> {
    let heading = s.static_plane_heading();
    let (sn, cs) = heading.to_radians().sin_cos();
    let origin = crate::statics::plane_origin(s);
    let along = |p: [f64; 3]| (p[0] - origin[0]) * cs + (p[1] - origin[1]) * sn;
    let side: Vec<[f64; 2]> = nodes
        .iter()
        .map(|&p| [along(p), p[2] - origin[2]])
        .collect();
    let caption = cable_plot::shape::Caption {
        links: params.n(),
        end: params.end,
        anchor: eq.anchor.map(|a| [along(a), a[2] - origin[2]]),
        top_tension: eq.top_tension(),
        anchor_tension: eq.anchor_tension(),
        touchdown: touchdown(params, nodes).map(|(j, length)| (side[j][0], length)),
        heading: None,
    };
    let shape = cable_plot::shape::StaticShape {
        name: s.name.clone(),
        caption: format!("{}; in space, side view at {heading}°", caption.text()),
        end: params.end,
        nodes: side,
        bed: plane_bed(s, params),
    };
    cable_plot::shape::render(&shape, cable_plot::shape::SIZE).map(|(png, _)| png)
}

/// The equilibrium in space with what `cable static` writes of it: the
/// nodes (shape.csv), tensions.csv's rows and static.json. The same for the
/// CLI and the Python front.
#[derive(Debug)]
pub struct InSpace {
    /// The scenario's parameters (world frame).
    pub params: CableParams,
    /// The equilibrium.
    pub eq: Equilibrium3,
    /// `P_0..P_n`, world frame.
    pub nodes: Vec<[f64; 3]>,
    /// tensions.csv's rows, [`files::STATIC_TENSIONS_COLUMNS_3D`].
    pub tensions: Vec<Vec<f64>>,
    /// static.json.
    pub json: serde_json::Value,
}

/// Solves a scenario whose equilibrium leaves its plane
/// ([`Scenario::static_leaves_plane`]).
pub fn solve(s: &Scenario) -> Result<InSpace, Error> {
    let params = s.params().map_err(|e| {
        crate::run::Error::Scenario(cable_scenario::ScenarioError::single(
            &s.name,
            None,
            e.to_string(),
        ))
    })?;
    let eq = s.equilibrium_3d().map_err(|cause| Error::Statics {
        scenario: s.name.clone(),
        cause,
    })?;
    let nodes: Vec<[f64; 3]> = eq.nodes(&params).into_iter().map(|p| p.map(tidy)).collect();
    let tensions = (1..=params.n())
        .map(|k| {
            let f = eq.joints[k - 1];
            let mut row = vec![k as f64];
            row.extend(nodes[k - 1].iter().chain(&f).map(|v| tidy(*v)));
            // The force's angle from the upward vertical.
            row.extend([norm(f), tidy(eq.axial(k)), f[0].hypot(f[1]).atan2(f[2])]);
            row
        })
        .collect();
    let json = static_json(s, &params, &eq, &nodes);
    Ok(InSpace {
        params,
        eq,
        nodes,
        tensions,
        json,
    })
}

/// `cable static` of a scenario whose equilibrium leaves its plane.
pub fn run(m: &ArgMatches, s: &Scenario) -> Result<(), Error> {
    let out = out_dir(m, s, "static")?;
    let InSpace {
        params,
        eq,
        nodes,
        tensions,
        json,
    } = solve(s)?;
    if let Some(note) = still_water_note(s, &params, false) {
        eprintln!("{note}");
    }
    let n = params.n();
    let aside = crate::output::begin(&out, "static")?;
    let dir = aside.path();
    let mut csv = Csv::new();
    csv.header(&files::SHAPE_COLUMNS_3D);
    for (i, p) in nodes.iter().enumerate() {
        csv.int(i);
        p.iter().for_each(|v| csv.display(*v));
        csv.end_row();
    }
    write(dir, files::SHAPE_CSV, csv.as_str())?;
    csv.clear();
    csv.header(&files::STATIC_TENSIONS_COLUMNS_3D);
    for row in &tensions {
        csv.int(row[0] as usize);
        row[1..].iter().for_each(|v| csv.display(*v));
        csv.end_row();
    }
    write(dir, files::STATIC_TENSIONS_CSV, csv.as_str())?;
    write(
        dir,
        files::STATIC_JSON,
        &(serde_json::to_string_pretty(&json).unwrap_or_default() + "\n"),
    )?;
    let png = shape_png(s, &params, &eq, &nodes).map_err(|e| Error::Output {
        path: out.join(files::SHAPE_PNG).display().to_string(),
        cause: std::io::Error::other(e.to_string()),
    })?;
    write(dir, files::SHAPE_PNG, png)?;
    aside.publish(true)?;
    let mut text = String::new();
    let mut line = |l: String| {
        text.push_str(&l);
        text.push('\n');
    };
    let a = eq.anchor.unwrap_or_default();
    let p0 = [eq.q[0], eq.q[1], eq.q[2]].map(tidy);
    // A heaving platform's height is solved with the shape, not held.
    let (hang_off, solved) = if eq.platform_free {
        ("hang-off at", ", its heave solved")
    } else {
        ("hang-off held at", "")
    };
    line(format!(
        "{}: static equilibrium in space, {n} links, fixed end held at ({:.6}, {:.6}, {:.6}) m, \
         {hang_off} ({:.6}, {:.6}, {:.6}) m (world frame{solved})",
        s.name, a[0], a[1], a[2], p0[0], p0[1], p0[2]
    ));
    line(format!(
        "  it leaves the anchor's vertical plane (heading {}°): {}",
        s.static_plane_heading(),
        why(s, &params)
    ));
    let anchor = eq.anchor_tension().unwrap_or(0.0);
    line(format!(
        "  top tension {:.3} N, anchor {} {anchor:.3} N",
        eq.top_tension(),
        if eq.axial(n) < 0.0 {
            "force (pushing)"
        } else {
            "tension"
        }
    ));
    let (sn, cs) = s.static_plane_heading().to_radians().sin_cos();
    let origin = crate::statics::plane_origin(s);
    let sideways = nodes
        .iter()
        .map(|p| -(p[0] - origin[0]) * sn + (p[1] - origin[1]) * cs)
        .fold(0.0f64, |m, d| if d.abs() > m.abs() { d } else { m });
    line(format!(
        "  farthest from that plane {:.3} m (positive to its left)",
        tidy(sideways)
    ));
    if let Some((j, bottom)) = touchdown(&params, &nodes) {
        let [x, y, z] = nodes[j];
        line(format!(
            "  on the seabed from node {j} at ({x:.3}, {y:.3}, {z:.3}) m: {bottom:.3} m of line \
             on the bottom (friction is not in the static solve)"
        ));
    }
    line(format!(
        "  residual {:.2e} (scaled; {:.2e} N m, {:.2e} m), {} Newton iterations, {} continuation \
         step{}, {}",
        eq.residual,
        eq.force_residual,
        eq.position_residual,
        eq.iterations,
        eq.continuation_steps,
        if eq.continuation_steps == 1 { "" } else { "s" },
        if eq.stable { "stable" } else { "UNSTABLE" }
    ));
    line(format!(
        "  wrote {}/{{shape.csv,tensions.csv,static.json,shape.png}}",
        out.display()
    ));
    crate::output::print(&text, &kept_note(&out))?;
    if !eq.stable {
        eprintln!(
            "warning: {}: this equilibrium is unstable (it diverges statically)",
            s.name
        );
    }
    Ok(())
}

/// What carries the shape out of its plane.
fn why(s: &Scenario, params: &CableParams) -> String {
    let mut parts = Vec::new();
    if s.has_current() {
        let c = params.hydro.current;
        parts.push(format!(
            "the current, {} m/s at {}°",
            c.surface,
            tidy(c.heading.to_degrees())
        ));
    }
    if let Some(b) = &params.seabed
        && b.slope != [0.0, 0.0]
    {
        parts.push(format!(
            "the bed's gradient [{}, {}]",
            b.slope[0], b.slope[1]
        ));
    }
    parts.join(" and ")
}
