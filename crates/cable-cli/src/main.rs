//! `cable`: the command-line front end; everything is in the library.

fn main() -> std::process::ExitCode {
    cable_cli::main()
}
