//! `cable_cli`: the command-line front end of the lumped-mass cable models,
//! as a library that the `cable` binary, the Python package and sweeps share.
//!
//! The run core is [`simulation`] ([`simulation::simulate`] in memory,
//! [`simulation::stream`] to any [`simulation::Sink`]); `cable run` streams it
//! into its files. Each subcommand lives in its own module with two entry
//! points: `command()`, its clap definition, and `run(&ArgMatches)`, which does
//! the work. [`main`] wires them together and turns errors into messages and
//! exit codes.

mod accel;
mod bench;
pub mod models;
mod modes;
pub mod output;
mod plot;
mod progress;
mod record;
pub mod run;
pub mod simulation;
pub mod statics;
pub mod statics3;
pub mod sweep;
mod writers;

pub use cable_plot::PlotOptions;

use std::process::ExitCode;

use clap::Command;

/// The whole command line: one `.subcommand(..)` per module.
pub fn cli() -> Command {
    Command::new("cable")
        .version(env!("CARGO_PKG_VERSION"))
        .about("Lumped-mass dynamic models of underwater cables")
        .long_about(
            "Lumped-mass dynamic models of underwater cables: a heaving platform \
             with a chain of n rigid links below it, ending in a free terminal mass \
             or fixed at the ground (docs/model.md, Eq. 9).\n\n\
             Exit codes: 0 ok; 1 the output cannot be written; 2 bad input or \
             usage (nothing written), including an --out that cable did not write \
             (it replaces only its own earlier outputs, marked by .cable-output); 3 the \
             simulation blew up (the frames up to then under OUT.failed); 4 some \
             cases of a sweep failed or are invalid (its summary written); 130, 143, \
             129 interrupted by SIGINT, SIGTERM, SIGHUP (nothing left behind).",
        )
        .after_help("Run `cable <COMMAND> --help` for a command's input, output and errors.")
        .subcommand_required(true)
        .arg_required_else_help(true)
        .subcommand(run::run_command())
        .subcommand(run::check_command())
        .subcommand(run::presets_command())
        .subcommand(run::init_command())
        .subcommand(accel::command())
        .subcommand(bench::command())
        .subcommand(plot::command())
        .subcommand(statics::command())
        .subcommand(modes::command())
        .subcommand(sweep::command())
}

/// `cable`'s `main`: parses the command line, runs the subcommand, prints
/// its error and returns its exit code.
pub fn main() -> ExitCode {
    // Usage errors exit with 2, `--help` and `--version` with 0 (clap's rules).
    let matches = cli().get_matches();
    // Whatever a command writes aside is removed on SIGINT, SIGTERM, SIGHUP.
    output::catch_signals();
    let result = match matches.subcommand() {
        Some((accel::NAME, m)) => accel::run(m).map_err(anyhow::Error::from),
        Some((bench::NAME, m)) => bench::run(m),
        Some((plot::NAME, m)) => plot::run(m).map_err(anyhow::Error::from),
        Some((statics::NAME, m)) => statics::run(m).map_err(anyhow::Error::from),
        Some((modes::NAME, m)) => modes::run(m).map_err(anyhow::Error::from),
        Some((sweep::NAME, m)) => sweep::run(m).map_err(anyhow::Error::from),
        Some(("run", m)) => run::run(m).map_err(anyhow::Error::from),
        Some(("check", m)) => run::check(m).map_err(anyhow::Error::from),
        Some(("presets", _)) => run::presets().map_err(anyhow::Error::from),
        Some(("init", m)) => run::init(m).map_err(anyhow::Error::from),
        Some((other, _)) => Err(anyhow::anyhow!("unknown subcommand `{other}`")),
        None => Err(anyhow::anyhow!("no subcommand given; see `cable --help`")),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            // Not `eprintln!`, which panics when stderr cannot be written:
            // the exit code must come all the same.
            use std::io::Write as _;
            let _ = writeln!(std::io::stderr(), "error: {err:#}");
            ExitCode::from(exit_code(&err))
        }
    }
}

/// The subcommand's own code where it has one (2 for bad input, 1 for output
/// that cannot be written, 3 for a blow-up); 2 for the untyped errors above,
/// which are usage errors.
fn exit_code(err: &anyhow::Error) -> u8 {
    if let Some(e) = err.downcast_ref::<accel::Error>() {
        return e.exit_code();
    }
    if let Some(e) = err.downcast_ref::<plot::Error>() {
        return e.exit_code();
    }
    if let Some(e) = err.downcast_ref::<output::Error>() {
        return e.exit_code();
    }
    if let Some(e) = err.downcast_ref::<sweep::Error>() {
        return e.exit_code();
    }
    if let Some(e) = err.downcast_ref::<statics::Error>() {
        return e.exit_code();
    }
    match err.downcast_ref::<run::Error>() {
        Some(e) => e.exit_code(),
        None => 2,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_command_line_is_well_formed() {
        cli().debug_assert();
    }
}
