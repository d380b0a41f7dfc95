//! `cable static`: the static equilibrium of a scenario's cable, its shape,
//! tensions and residual.
//!
//! Nothing is written unless the solve converged; the output directory is
//! written aside and renamed into place whole (see [`crate::output`]).

use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use cable_runtime::analysis::statics::{Equilibrium, StaticsError};
use cable_runtime::{CableParams, End, Motion};
use cable_scenario::output::{self as files, Csv};
use cable_scenario::{RunFlags, Scenario, ScenarioError, Shape};
use clap::{Arg, ArgMatches, Command};

use crate::run;

/// The subcommand's name.
pub const NAME: &str = "static";

/// Everything that can go wrong in `cable static` and `cable modes`.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A bad scenario or argument (exit 2).
    #[error(transparent)]
    Input(#[from] run::Error),
    /// The static solve failed (exit 2); nothing is written.
    #[error("{scenario}: {cause}; nothing written")]
    Statics {
        /// The scenario's name.
        scenario: String,
        /// Why.
        cause: StaticsError,
    },
    /// The modes could not be computed (exit 2).
    #[error("{scenario}: {cause}")]
    Modes {
        /// The scenario's name.
        scenario: String,
        /// Why.
        cause: cable_runtime::analysis::modes::ModesError,
    },
    /// The outputs cannot be written (exit 1).
    #[error("{path}: {cause}")]
    Output {
        /// File or directory.
        path: String,
        /// What failed.
        cause: io::Error,
    },
    /// The output directory may not be replaced (exit 2) or cannot be written (exit 1).
    #[error(transparent)]
    Target(#[from] crate::output::Error),
}

impl Error {
    /// 2 for bad input or no equilibrium, 1 when the output cannot be written.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Input(e) => e.exit_code(),
            Error::Statics { .. } | Error::Modes { .. } => 2,
            Error::Output { .. } => 1,
            Error::Target(e) => e.exit_code(),
        }
    }
}

/// The scenario argument, `--links` and `--out`, shared with `cable modes`.
pub fn common_args(cmd: Command) -> Command {
    cmd.arg(
        Arg::new("scenario")
            .value_name("PRESET|FILE")
            .required(true)
            .help("A preset name (see `cable presets`) or a scenario TOML file"),
    )
    .arg(
        Arg::new("links")
            .long("links")
            .value_name("N")
            .value_parser(clap::value_parser!(usize))
            .help("Override cable.links"),
    )
    .arg(
        Arg::new("out")
            .long("out")
            .value_name("DIR")
            .value_parser(clap::value_parser!(PathBuf))
            .help("Output directory [default: out/<name>-static or out/<name>-modes]"),
    )
}

/// The clap definition of `cable static`.
pub fn command() -> Command {
    common_args(
        Command::new(NAME)
            .about("Solve the static equilibrium: shape, tensions and residual")
            .long_about(
                "Solves the static equilibrium K q + G(q) = 0 of a scenario's cable \
                 (Newton's method with a line search, from the spring-free equilibrium, \
                 with continuation in the joint springs where needed, or from a taut \
                 start moving the anchor into place; only stable equilibria are \
                 followed). A fixed end is \
                 held exactly at its anchor: initial.anchor for shape = \"static\", \
                 otherwise where the initial shape ends. A held platform keeps \
                 y = initial.y; a heaving one is solved for.\n\n\
                 Writes into DIR (default out/<name>-static):\n  \
                 shape.csv     node,x,z (node,x,y,z in 3D, in the world frame): the \
                 nodes P_0..P_n, m, z up\n  \
                 tensions.csv  joint,x,z,fx,fz,tension,axial,direction (with y and fy in \
                 3D): the force the part above node P_(joint-1) exerts on the cable below \
                 it, N (axial: along the link, positive in tension; direction: rad from \
                 the upward vertical, in the shape's vertical plane)\n  \
                 static.json   residuals, iterations, platform y, top and anchor forces \
                 (the anchor's axial force, negative where it pushes), stability (in 3D \
                 out of the plane too), q (and the touchdown, with a seabed), in the \
                 shape's vertical plane (x along it, z up; in 3D under a prescribed \
                 path, from the hang-off's start P_0(0), its plane_origin)\n  \
                 shape.png     the shape from the side (a 3D shape in its vertical plane), \
                 the seabed and the touchdown marked\n\n\
                 ERRORS: exit code 2 when the solve cannot converge (for example an \
                 anchor farther away than the cable is long, or a slack line: one longer \
                 than the way from the hang-off straight down to a flat bed and along it to \
                 the anchor, which the message names), with the residual reached; nothing \
                 is written then.\n\n\
                 The directory is written aside and renamed into place whole, with a \
                 .cable-output manifest; an existing DIR is replaced only if it is empty \
                 or an earlier output of cable holding nothing but the files its manifest \
                 lists.\n\n\
                 EXIT CODES: 0 ok; 1 the output cannot be written; 2 bad input or usage, \
                 no equilibrium, or a DIR that cable did not write (nothing written); \
                 130, 143, 129 interrupted by SIGINT, SIGTERM, SIGHUP (nothing left behind).",
            ),
    )
}

/// A scenario with `--links` set before it is validated.
pub fn load(m: &ArgMatches) -> Result<(String, Scenario, CableParams), Error> {
    let arg = m.get_one::<String>("scenario").expect("required");
    let s = run::load_with(arg, &RunFlags::default(), &run::overrides(m))?;
    // A 3D scenario's equilibrium lies in a vertical plane (the current's,
    // or the initial shape's): it is solved there, then turned into it.
    let params = s
        .planar_params()
        .map_err(|e| run::Error::Scenario(ScenarioError::single(arg, None, e.to_string())))?;
    Ok((arg.clone(), s, params))
}

/// The heading, degrees, of the vertical plane a 3D scenario's planar
/// equilibrium lies in ([`Scenario::static_plane_heading`]): a free end's in
/// a current is the current's (it hangs downstream), an anchored line's its
/// own. An anchored line whose bed slopes across that plane has no planar
/// equilibrium, even in still water (exit 2; `cable static` solves it in
/// space).
pub fn plane_heading(s: &Scenario) -> Result<f64, Error> {
    if s.bed_slopes_across() && s.end_kind() == End::Fixed {
        return Err(run::Error::Scenario(ScenarioError::single(
            &s.name,
            Some("seabed.slope"),
            format!(
                "the seabed slopes across the vertical plane of the anchored cable (heading \
                 {}°), so its equilibrium, in still water too, leaves that plane: `cable \
                 static` solves it in space, but the modes about it are not supported yet",
                s.static_plane_heading()
            ),
        ))
        .into());
    }
    Ok(s.static_plane_heading())
}

/// A vector `[x, z]` of the solving plane in the world frame: turned about
/// `z` to `heading` (degrees), `[x, 0, z]` at heading 0.
pub fn turned(heading: f64) -> impl Fn([f64; 2]) -> [f64; 3] {
    let (sn, cs) = heading.to_radians().sin_cos();
    move |[x, z]| [tidy(cs * x), tidy(sn * x), tidy(z)]
}

/// Where the solving plane's origin is in the world: a 3D shape under a
/// prescribed path is solved with the hang-off's start `P_0(0)` there; the
/// origin otherwise.
pub fn plane_origin(s: &Scenario) -> [f64; 3] {
    match s.prescribed_start() {
        Ok(Some((p0, _))) if s.dimensions() == 3 => p0,
        _ => [0.0; 3],
    }
}

/// A point `[x, z]` of the solving plane in the world frame: [`turned`],
/// then moved by the plane's origin ([`plane_origin`]).
pub fn placed(s: &Scenario, heading: f64) -> impl Fn([f64; 2]) -> [f64; 3] {
    let (turn, origin) = (turned(heading), plane_origin(s));
    move |v| {
        let w = turn(v);
        [0, 1, 2].map(|i| tidy(w[i] + origin[i]))
    }
}

/// The static equilibrium of a loaded scenario: in its current (the steady
/// deflected shape) or, without `current`, in still water.
pub fn solve(s: &Scenario, params: &CableParams, current: bool) -> Result<Equilibrium, Error> {
    let options = cable_runtime::analysis::statics::Options {
        current,
        ..Default::default()
    };
    cable_runtime::analysis::statics::solve_with(params, s.initial.y, s.anchor(), &options).map_err(
        |cause| Error::Statics {
            scenario: s.name.clone(),
            cause,
        },
    )
}

/// A solve's error about a static start's own anchor (out of reach, too
/// near) located at `initial.anchor`'s line in the file `arg`, as `cable
/// check` and `run` report it; any other error as it is.
fn at_the_anchor(arg: &str, s: &Scenario, e: Error) -> Error {
    match &e {
        Error::Statics { cause, .. }
            if cause.is_about_the_anchor()
                && s.initial.shape == Shape::Static
                && s.source_dir.is_some() =>
        {
            let located = crate::simulation::static_start_error(s, arg, cause, cause.to_string());
            Error::Input(run::Error::Scenario(located))
        }
        _ => e,
    }
}

/// `--out`, or `out/<name>-<tag>`, checked to be absent, empty or an earlier
/// output of `cable` (see [`crate::output::inspect_dir`]); nothing is written yet.
pub fn out_dir(m: &ArgMatches, s: &Scenario, tag: &str) -> Result<PathBuf, Error> {
    let out = m
        .get_one::<PathBuf>("out")
        .cloned()
        .unwrap_or_else(|| Path::new("out").join(format!("{}-{tag}", s.name)));
    crate::output::inspect_dir(&out)?;
    Ok(out)
}

/// What an output directory published before its summary is printed holds,
/// for the error when stdout cannot be written.
pub fn kept_note(out: &Path) -> String {
    format!(
        "; the output in {} is written whole and kept",
        out.display()
    )
}

/// `v` with `-0` written as `0`.
pub fn tidy(v: f64) -> f64 {
    v + 0.0
}

/// Writes `text` (or any bytes) to `dir/name`.
pub fn write(dir: &Path, name: &str, text: impl AsRef<[u8]>) -> Result<(), Error> {
    let path = dir.join(name);
    fs::write(&path, text).map_err(|cause| Error::Output {
        path: path.display().to_string(),
        cause,
    })
}

/// One line on how the cable is held.
pub fn describe(params: &CableParams, eq: &Equilibrium) -> String {
    let end = match (params.end, eq.anchor) {
        (_, Some([x, z])) => format!("{} end held at ({x:.6}, {z:.6}) m", params.end),
        (End::Free, None) => format!(
            "free end{}",
            if params.terminal.mass > 0.0 {
                format!(" with {} kg", params.terminal.mass)
            } else {
                String::new()
            }
        ),
        (End::Fixed, None) => "fixed end".into(),
    };
    let platform = match params.platform.motion {
        Motion::Fixed => "platform held",
        Motion::Prescribed(_) => "platform held at its prescribed y(0)",
        Motion::Path(_) => "hang-off held at its prescribed P_0(0)",
        Motion::Heave => "platform heaves",
    };
    format!("{} links, {end}, {platform}", params.n())
}

/// A note for scenarios in a current where the answer is the still-water
/// one: for `cable modes` (`what` = "the modes"), which are about the
/// still-water equilibrium, and for `cable static` with the paper's drag law,
/// which acts on the joint rates only and has no force on a cable at rest.
pub fn still_water_note(s: &Scenario, params: &CableParams, modes: bool) -> Option<String> {
    if params.hydro.current == cable_runtime::Current::default() {
        return None;
    }
    let morison = matches!(params.hydro.drag, cable_runtime::DragLaw::Morison { .. });
    match (modes, morison) {
        (true, _) => Some(format!(
            "note: `{}` has a current; the modes are about the still-water equilibrium \
             (`cable static` solves the steady shape in the current)",
            s.name
        )),
        (false, false) => Some(format!(
            "note: `{}` has a current, but its drag law is the paper's, which acts on the \
             joint rates only: at rest the current exerts no force, and the shape is the \
             still-water one (use `[drag] model = \"morison\"` for drag in the current)",
            s.name
        )),
        (false, true) => None,
    }
}

/// `static.json` of an equilibrium of `s` (in its solving plane, turned to
/// `heading` degrees in 3D): the same for `cable static` and the Python front.
pub fn static_json(
    s: &Scenario,
    params: &CableParams,
    eq: &Equilibrium,
    nodes: &[[f64; 2]],
    heading: f64,
) -> serde_json::Value {
    let t = &eq.tensions;
    serde_json::json!({
        "name": s.name,
        "cable_version": env!("CARGO_PKG_VERSION"),
        "converged": true,
        "links": params.n(),
        "end": params.end.name(),
        "residual": {
            "scaled": eq.residual,
            "force_n_m": eq.force_residual,
            "position_m": eq.position_residual,
        },
        "iterations": eq.iterations,
        "continuation_steps": eq.continuation_steps,
        "stable": eq.stable,
        "platform": { "y": eq.q[0], "solved": eq.platform_free },
        "top_tension": t.top_tension(),
        "hang_off_force": t.hang_off(),
        "end_tension": t.end_tension(),
        "anchor": eq.anchor,
        "anchor_force": eq.anchor_force,
        "anchor_tension": eq.anchor_tension(),
        "anchor_axial": anchor_axial(params, eq),
        "q": eq.q,
        "current": {
            "surface_m_s": params.hydro.current.surface,
            "shear_per_s": params.hydro.current.shear,
        },
        "initial_shape_was_static": s.initial.shape == Shape::Static,
        "touchdown": touchdown(params, nodes).map(|(node, [x, z], bottom)| serde_json::json!({
            "node": node, "x": x, "z": z, "length_on_bottom_m": bottom,
        })),
        "dimensions": s.dimensions(),
        "plane_heading_deg": heading,
        // Where the plane's origin is in the world (shape.csv's frame).
        "plane_origin": plane_origin(s),
        // In the shape's plane (for `cable plot` to draw shape.png again).
        "seabed": params.seabed.as_ref().map(|b| serde_json::json!({
            "depth": b.depth, "slope": b.slope,
        })),
    })
}

/// Where a static line first touches the seabed: the first node in contact
/// (from the hang-off), its position `[x, z]`, and the length of line from
/// it to the end. `None` without a seabed or contact. A fixed end's own node
/// is the anchor, held where the file puts it (on the bed's surface to
/// rounding): a line lifted clear of the bed has no touchdown there.
fn touchdown(params: &CableParams, nodes: &[[f64; 2]]) -> Option<(usize, [f64; 2], f64)> {
    let bed = params.seabed.as_ref()?;
    let last = nodes.len() - usize::from(params.end == cable_runtime::End::Fixed);
    let j = (1..last).find(|&j| {
        let [x, z] = nodes[j];
        bed.penetration([x, 0.0, z]) > 0.0
    })?;
    // `+ 0.0`: an empty sum is −0 (the end node alone on the bed).
    let below: f64 = params.links[j..].iter().map(|l| l.length).sum::<f64>() + 0.0;
    Some((j, nodes[j], below))
}

/// `shape.png`: the static shape from the side (in its own vertical plane,
/// for a 3D scenario), with the seabed and the touchdown.
fn shape_png(
    s: &Scenario,
    params: &CableParams,
    eq: &Equilibrium,
    nodes: &[[f64; 2]],
) -> Result<Vec<u8>, cable_plot::PlotError> {
    let caption = cable_plot::shape::Caption {
        links: params.n(),
        end: params.end,
        anchor: eq.anchor,
        top_tension: eq.tensions.top_tension(),
        anchor_tension: eq.anchor_tension(),
        touchdown: touchdown(params, nodes).map(|(_, [x, _], length)| (x, length)),
        heading: (s.dimensions() == 3).then(|| plane_heading(s).unwrap_or(0.0)),
    };
    let shape = cable_plot::shape::StaticShape {
        name: s.name.clone(),
        caption: caption.text(),
        end: params.end,
        nodes: nodes.to_vec(),
        bed: params.seabed.as_ref().map(|b| cable_plot::Bed {
            depth: b.depth,
            slope: b.slope,
        }),
    };
    cable_plot::shape::render(&shape, cable_plot::shape::SIZE).map(|(png, _)| png)
}

/// `cable static`.
pub fn run(m: &ArgMatches) -> Result<(), Error> {
    let (arg, s, params) = load(m)?;
    if s.static_leaves_plane() {
        return crate::statics3::run(m, &s);
    }
    if let Some(note) = still_water_note(&s, &params, false) {
        eprintln!("{note}");
    }
    let out = out_dir(m, &s, "static")?;
    let mut eq = solve(&s, &params, true).map_err(|e| at_the_anchor(&arg, &s, e))?;
    let sideways = s.check_out_of_plane(&params, &mut eq);
    let aside = crate::output::begin(&out, "static")?;
    let dir = aside.path();
    let nodes = eq.nodes(&params);
    let three = s.dimensions() == 3;
    let heading = plane_heading(&s)?;
    let (turn, place) = (turned(heading), placed(&s, heading));
    let mut csv = Csv::new();
    if three {
        csv.header(&files::SHAPE_COLUMNS_3D);
    } else {
        csv.header(&files::SHAPE_COLUMNS);
    }
    for (i, &[x, z]) in nodes.iter().enumerate() {
        csv.int(i);
        if three {
            place([x, z]).iter().for_each(|v| csv.display(*v));
        } else {
            csv.display(tidy(x));
            csv.display(tidy(z));
        }
        csv.end_row();
    }
    write(dir, files::SHAPE_CSV, csv.as_str())?;
    let t = &eq.tensions;
    csv.clear();
    if three {
        csv.header(&files::STATIC_TENSIONS_COLUMNS_3D);
    } else {
        csv.header(&files::STATIC_TENSIONS_COLUMNS);
    }
    for k in 1..=params.n() {
        let [x, z] = nodes[k - 1];
        let [fx, fz] = t.joints[k - 1];
        csv.int(k);
        if three {
            let mut values = place([x, z]).to_vec();
            values.extend(turn([fx, fz]));
            values.iter().for_each(|v| csv.display(*v));
        } else {
            for v in [tidy(x), tidy(z), tidy(fx), tidy(fz)] {
                csv.display(v);
            }
        }
        csv.display(t.tension(k));
        csv.display(tidy(t.axial(&eq.q, k)));
        csv.display(tidy(t.direction(k)));
        csv.end_row();
    }
    write(dir, files::STATIC_TENSIONS_CSV, csv.as_str())?;
    let json = static_json(&s, &params, &eq, &nodes, heading);
    write(
        dir,
        files::STATIC_JSON,
        &(serde_json::to_string_pretty(&json).unwrap_or_default() + "\n"),
    )?;
    let png = shape_png(&s, &params, &eq, &nodes).map_err(|e| Error::Output {
        path: out.join(files::SHAPE_PNG).display().to_string(),
        cause: io::Error::other(e.to_string()),
    })?;
    write(dir, files::SHAPE_PNG, png)?;
    aside.publish(true)?;
    // The summary on stdout, after the directory is in place: if stdout
    // cannot take it, the directory is whole and stays.
    let mut text = String::new();
    macro_rules! report {
        ($($arg:tt)*) => {{
            text.push_str(&format!($($arg)*));
            text.push('\n');
        }};
    }
    report!("{}: static equilibrium, {}", s.name, describe(&params, &eq));
    // A free end has no anchor to measure.
    let anchor = if s.end_kind() == End::Fixed {
        "the anchor above, "
    } else {
        ""
    };
    match s.prescribed_start() {
        // In 3D the shape is solved with the hang-off's start at the origin:
        // its y there is 0, whatever the path's start.
        Ok(Some((p0, _))) if three => {
            // A sine's −0 at t = 0 printed as 0.
            let [x, y, z] = p0.map(tidy);
            report!(
                "  hang-off held at its prescribed start P_0(0) = ({x:.6}, {y:.6}, {z:.6}) m, \
                 from which {anchor}static.json's geometry is measured (shape.csv and \
                 tensions.csv are in the world frame)"
            )
        }
        // In the plane too the shape is solved from the hang-off's start:
        // printing that frame's y = 0 as the platform's would hide y(0).
        Ok(Some((p0, _))) => report!(
            "  platform held at its prescribed y(0) = {:.6} m (down), from which {anchor}shape.csv, \
             tensions.csv and static.json's geometry are measured",
            tidy(-p0[2])
        ),
        _ => report!(
            "  platform y = {:.6} m ({})",
            eq.q[0],
            if eq.platform_free { "solved" } else { "held" }
        ),
    }
    let anchor = eq
        .anchor_tension()
        .map(|a| match anchor_axial(&params, &eq) {
            Some(axial) if axial < 0.0 => format!(
                ", anchor force {a:.3} N, pushing: the last link is in compression \
                 (axial {axial:.3} N)"
            ),
            _ => format!(", anchor tension {a:.3} N"),
        })
        .unwrap_or_default();
    report!("  top tension {:.3} N{anchor}", t.top_tension());
    if let Some(td) = touchdown(&params, &nodes) {
        report!(
            "  on the seabed from node {} at ({:.3}, {:.3}) m: {:.3} m of line on the bottom",
            td.0,
            td.1[0],
            td.1[1],
            td.2
        );
        if let Some(bed) = params
            .seabed
            .as_ref()
            .filter(|b| b.friction > 0.0 || b.friction_axial > 0.0)
        {
            // At rest the friction's share is undetermined (any pull within
            // μ times the weight on the bottom holds): the solve leaves it out.
            report!(
                "  friction (μ = {}, along the line {}) is not in the static solve: at rest it may \
                 hold any pull within μ × the weight on the bottom, and the shape is the \
                 frictionless one",
                bed.friction,
                bed.friction_axial
            );
        }
    }
    let current = params.hydro.current;
    if current != cable_runtime::Current::default()
        && matches!(params.hydro.drag, cable_runtime::DragLaw::Morison { .. })
    {
        let shear = if current.shear != 0.0 {
            format!(" + {}·D", current.shear)
        } else {
            String::new()
        };
        let [x, z] = nodes[params.n()];
        report!(
            "  in the current U = {}{shear} m/s: end node at ({:.3}, {:.3}) m",
            current.surface,
            tidy(x),
            tidy(z)
        );
    }
    report!(
        "  residual {:.2e} (scaled; {:.2e} N m, {:.2e} m), {} Newton iterations, \
         {} continuation step{}, {}",
        eq.residual,
        eq.force_residual,
        eq.position_residual,
        eq.iterations,
        eq.continuation_steps,
        if eq.continuation_steps == 1 { "" } else { "s" },
        match (eq.stable, sideways) {
            (true, _) => "stable".to_string(),
            (false, Some(w2)) => format!("UNSTABLE out of its plane (ω² = {w2:.4e} rad²/s²)"),
            (false, None) => "UNSTABLE".to_string(),
        }
    );
    report!(
        "  wrote {}/{{shape.csv,tensions.csv,static.json,shape.png}}",
        out.display()
    );
    crate::output::print(&text, &kept_note(&out))?;
    match (eq.stable, sideways) {
        (true, _) => {}
        (false, Some(w2)) => eprintln!(
            "warning: {}: this equilibrium in its vertical plane is unstable out of it: its \
             lowest out-of-plane mode has ω² = {w2:.4e} rad²/s² (`cable modes` lists them). \
             On a bed this is line pushed along the bottom in compression, which only \
             friction could hold; the static solve leaves friction out",
            s.name
        ),
        (false, None) => eprintln!(
            "warning: {}: this equilibrium is unstable (the stiffness is not positive definite)",
            s.name
        ),
    }
    Ok(())
}

/// The last link's axial force at an anchored end (positive in tension,
/// negative where the anchor pushes), or `None` for a free end.
fn anchor_axial(params: &CableParams, eq: &Equilibrium) -> Option<f64> {
    eq.anchor_force?;
    Some(eq.tensions.axial(&eq.q, params.n()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn matches(args: &[&str]) -> ArgMatches {
        command().try_get_matches_from(args).unwrap()
    }

    #[test]
    fn the_command_line_is_well_formed() {
        command().debug_assert();
    }

    #[test]
    fn an_unreachable_anchor_is_exit_2_and_writes_nothing() {
        let dir = std::env::temp_dir().join(format!("cable-static-unit-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        let text = cable_scenario::preset_toml("paper-fixed").unwrap().replace(
            "shape = \"l\"",
            "shape = \"static\"\nanchor = [250.0, -10.0]",
        );
        let file = dir.join("far.toml");
        fs::write(&file, text).unwrap();
        let out = dir.join("out");
        let err = run(&matches(&[
            "static",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]))
        .unwrap_err();
        assert_eq!(err.exit_code(), 2, "{err}");
        let msg = err.to_string();
        assert!(msg.contains("no static equilibrium"), "{msg}");
        assert!(!out.exists(), "nothing written");
        fs::remove_dir_all(&dir).unwrap();
    }
}
