//! `cable modes`: natural frequencies and mode shapes about the static
//! equilibrium of a scenario's cable.

use cable_runtime::analysis::modes::{self, Mode};
use cable_scenario::output::{self as files, Csv};
use clap::{Arg, ArgMatches, Command};

use crate::statics::{self, Error, tidy};

/// The subcommand's name.
pub const NAME: &str = "modes";

/// The clap definition of `cable modes`.
pub fn command() -> Command {
    statics::common_args(
        Command::new(NAME)
            .about("Natural frequencies and mode shapes about the static equilibrium")
            .long_about(
                "Linearises Eq. 9 about the scenario's static equilibrium (see `cable \
                 static`) and solves K_lin v = ω² I v, K_lin = K + ∂G/∂q (with the \
                 anchor's curvature for a fixed end, whose end node is held). Prints \
                 the lowest modes: ω (rad/s), period (s), frequency (Hz) and the main \
                 participating coordinate (largest share of Σ I_jj v_j²).\n\n\
                 Writes into DIR (default out/<name>-modes):\n  \
                 modes.csv        mode,omega,period,frequency,main_dof,share\n  \
                 mode_shapes.csv  dof,q,mode1..modeK: v in generalised coordinates \
                 (m for y, rad for θ_i), normalised to vᵀ I v = 1\n  \
                 mode_nodes.csv   node,x,z,dx1,dz1,..: the static nodes and each mode's \
                 node displacements, m\n\n\
                 The directory is written aside and renamed into place whole, with a \
                 .cable-output manifest; an existing DIR is replaced only if it is empty \
                 or an earlier output of cable holding nothing but the files its manifest \
                 lists.\n\n\
                 EXIT CODES: 0 ok; 1 the output cannot be written; 2 bad input or usage, \
                 no static equilibrium to linearise about, or a DIR that cable did not \
                 write (nothing written); 130, 143, 129 interrupted by SIGINT, SIGTERM, \
                 SIGHUP (nothing left behind).",
            ),
    )
    .arg(
        Arg::new("count")
            .long("count")
            .short('k')
            .value_name("K")
            .default_value("10")
            .value_parser(clap::value_parser!(u32).range(1..))
            .help("How many of the lowest modes to print and write"),
    )
}

fn omega_text(mode: &Mode) -> String {
    if mode.omega2 >= 0.0 {
        format!("{:>12.6}", mode.omega())
    } else {
        format!("{:>12}", format!("ω²={:.2e}", mode.omega2))
    }
}

/// `cable modes`.
pub fn run(m: &ArgMatches) -> Result<(), Error> {
    let (_, s, params) = statics::load(m)?;
    // Before the solve: a bed sloping across the plane has no planar shape.
    statics::plane_heading(&s)?;
    let out = statics::out_dir(m, &s, "modes")?;
    if let Some(note) = statics::still_water_note(&s, &params, true) {
        eprintln!("{note}");
    }
    let eq = statics::solve(&s, &params, false)?;
    let three = s.dimensions() == 3;
    let failed = |cause| Error::Modes {
        scenario: s.name.clone(),
        cause,
    };
    // In 3D, the in-plane modes and those out of the equilibrium's plane,
    // together in ascending order (`out` marks the latter).
    let mut all: Vec<(Mode, bool)> = modes::natural_modes(&params, &eq)
        .map_err(failed)?
        .into_iter()
        .map(|m| (m, false))
        .collect();
    if three {
        let outside =
            cable_runtime::analysis::modes3::out_of_plane_modes(&params, &eq).map_err(failed)?;
        all.extend(outside.into_iter().map(|m| (m, true)));
        all.sort_by(|a, b| a.0.omega2.total_cmp(&b.0.omega2));
    }
    let name = |m: &Mode, out: bool| {
        if out {
            format!("psi{}", m.main_dof)
        } else {
            files::dof_name(m.main_dof)
        }
    };
    let count = (*m.get_one::<u32>("count").expect("default") as usize).min(all.len());
    let shown_all = &all[..count];
    let aside = crate::output::begin(&out, "modes")?;
    let dir = aside.path();

    let mut csv = Csv::new();
    csv.header(&files::MODES_COLUMNS);
    for (i, (mode, out)) in shown_all.iter().enumerate() {
        csv.int(i + 1);
        csv.display(mode.omega());
        csv.display(mode.period());
        csv.display(mode.frequency());
        csv.field(&name(mode, *out));
        csv.display(mode.share);
        csv.end_row();
    }
    statics::write(dir, files::MODES_CSV, csv.as_str())?;

    csv.clear();
    csv.field(&files::mode_shapes_header(count));
    csv.end_row();
    for (j, q) in eq.q.iter().enumerate() {
        csv.field(&files::dof_name(j));
        csv.display(tidy(*q));
        for (mode, out) in shown_all {
            csv.display(if *out { 0.0 } else { tidy(mode.shape[j]) });
        }
        csv.end_row();
    }
    // Out of the plane (3D): psi_i turns link i out of the equilibrium's plane.
    for j in (1..eq.q.len()).filter(|_| three) {
        csv.field(&format!("psi{j}"));
        csv.display(0.0);
        for (mode, out) in shown_all {
            csv.display(if *out { tidy(mode.shape[j]) } else { 0.0 });
        }
        csv.end_row();
    }
    statics::write(dir, files::MODE_SHAPES_CSV, csv.as_str())?;

    let nodes = eq.nodes(&params);
    // Node displacements in the solving plane (x, out of plane, z).
    let moved: Vec<Vec<[f64; 3]>> = shown_all
        .iter()
        .map(|(md, out)| {
            if *out {
                let mut y = 0.0;
                std::iter::once([0.0; 3])
                    .chain(params.links.iter().enumerate().map(|(i, l)| {
                        y += l.length * md.shape[i + 1];
                        [0.0, y, 0.0]
                    }))
                    .collect()
            } else {
                md.node_shape(&params, &eq.q)
                    .into_iter()
                    .map(|[dx, dz]| [dx, 0.0, dz])
                    .collect()
            }
        })
        .collect();
    let heading = statics::plane_heading(&s)?;
    let place = statics::placed(&s, heading);
    let world = |[a, b, c]: [f64; 3]| {
        let (sn, cs) = heading.to_radians().sin_cos();
        [tidy(cs * a - sn * b), tidy(sn * a + cs * b), tidy(c)]
    };
    csv.clear();
    if three {
        csv.field(&files::mode_nodes_header_3d(count));
    } else {
        csv.field(&files::mode_nodes_header(count));
    }
    csv.end_row();
    for (k, &[x, z]) in nodes.iter().enumerate() {
        csv.int(k);
        if three {
            place([x, z]).iter().for_each(|v| csv.display(*v));
        } else {
            csv.display(tidy(x));
            csv.display(tidy(z));
        }
        for shape in &moved {
            let [dx, dy, dz] = shape[k];
            if three {
                world([dx, dy, dz]).iter().for_each(|v| csv.display(*v));
            } else {
                csv.display(tidy(dx));
                csv.display(tidy(dz));
            }
        }
        csv.end_row();
    }
    statics::write(dir, files::MODE_NODES_CSV, csv.as_str())?;
    aside.publish(true)?;
    // The table on stdout, after the directory is in place (see `cable static`).
    let mut text = String::new();
    macro_rules! report {
        ($($arg:tt)*) => {{
            text.push_str(&format!($($arg)*));
            text.push('\n');
        }};
    }
    report!(
        "{}: {count} of {} natural modes about the static equilibrium ({}; residual {:.1e}{})",
        s.name,
        all.len(),
        statics::describe(&params, &eq),
        eq.residual,
        if eq.stable { "" } else { ", UNSTABLE" }
    );
    report!(
        "{:>5} {:>12} {:>12} {:>12}  {:<9} {:>6}",
        "mode",
        "ω (rad/s)",
        "period (s)",
        "f (Hz)",
        "main DOF",
        "share"
    );
    for (i, (mode, out)) in shown_all.iter().enumerate() {
        report!(
            "{:>5} {} {:>12.4} {:>12.6}  {:<9} {:>5.1}%",
            i + 1,
            omega_text(mode),
            mode.period(),
            mode.frequency(),
            name(mode, *out),
            100.0 * mode.share
        );
    }
    report!(
        "wrote {}/{{modes.csv,mode_shapes.csv,mode_nodes.csv}}",
        out.display()
    );
    crate::output::print(&text, &statics::kept_note(&out))?;
    let unstable: Vec<&(Mode, bool)> = all.iter().filter(|(mode, _)| mode.omega2 < 0.0).collect();
    if let Some((lowest, out)) = unstable.first() {
        eprintln!(
            "warning: {}: {} mode{} with ω² < 0 (the lowest {:.4e} rad²/s², {}): the \
             equilibrium is unstable and buckles along {}; modes.csv gives NaN for {} \
             frequency",
            s.name,
            unstable.len(),
            if unstable.len() == 1 { "" } else { "s" },
            lowest.omega2,
            name(lowest, *out),
            if unstable.len() == 1 { "it" } else { "them" },
            if unstable.len() == 1 { "its" } else { "their" },
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_command_line_is_well_formed() {
        command().debug_assert();
    }
}
