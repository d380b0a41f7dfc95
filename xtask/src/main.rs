//! `cargo xtask`: the workspace's chores.
//!
//! - `gen`: writes generated models, formatted, into the repository: one
//!   (`--links N …`) or every file made from cable-codegen's registry
//!   (`--all`); `--check` fails naming each stale file instead.
//! - `compile-time`: times a release build of one generated model.
//! - `test`: the whole test suite, with the set-up a fresh machine lacks
//!   (the Python package's tests after the Rust ones: see `python`).

mod python;
mod setup;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use cable_codegen::registry::{self, GeneratedFile};
use cable_codegen::{EndKind, ModelSpec, Unroll};
use clap::{Arg, ArgAction, ArgMatches, Command};

fn cli() -> Command {
    let model_args = [
        Arg::new("links")
            .long("links")
            .value_name("N")
            .value_parser(clap::value_parser!(usize))
            .help("Number of links n"),
        Arg::new("end")
            .long("end")
            .value_name("END")
            .value_parser(["free", "fixed"])
            .default_value("free")
            .help("How the far end is held"),
        Arg::new("dense")
            .long("dense")
            .value_name("BOOL")
            .value_parser(clap::value_parser!(bool))
            .default_value("true")
            .help("Unroll the dense terms I(q) and F too"),
        Arg::new("ocean")
            .long("ocean")
            .action(ArgAction::SetTrue)
            .help("Ocean physics: added mass, Morison drag in a current"),
        Arg::new("seabed")
            .long("seabed")
            .action(ArgAction::SetTrue)
            .help("The seabed's contact and friction in the recursion"),
        Arg::new("unroll")
            .long("unroll")
            .value_name("full|N")
            .value_parser(parse_unroll)
            .help("The recursion's layout: every link written out, or blocks of N"),
        Arg::new("dimensions")
            .long("dimensions")
            .value_name("D")
            .value_parser(["2", "3"])
            .default_value("2")
            .help("3 for the cable in space (docs/model3d.md): either end, every term at run time"),
        Arg::new("name")
            .long("name")
            .value_name("TYPE")
            .value_parser(parse_name)
            .help("The struct's name [default: Cable<N>]"),
    ];
    Command::new("xtask")
        .about("The workspace's chores")
        .subcommand_required(true)
        .subcommand(
            Command::new("gen")
                .about("Write generated models into the repository")
                .args(model_args.clone())
                .arg(
                    Arg::new("all")
                        .long("all")
                        .action(ArgAction::SetTrue)
                        .conflicts_with_all(["links", "name", "out"])
                        .help("Every file made from the registry of models"),
                )
                .arg(
                    Arg::new("out")
                        .long("out")
                        .value_name("PATH")
                        .help("Where to write [default: the checked-in models' folder]"),
                )
                .arg(
                    Arg::new("check")
                        .long("check")
                        .action(ArgAction::SetTrue)
                        .help("Write nothing; fail naming each file that is stale"),
                ),
        )
        .subcommand(
            Command::new("compile-time")
                .about("Time a release build of one generated model")
                .args(model_args),
        )
        .subcommand(
            Command::new("test")
                .about("Run the whole test suite, installing what a fresh machine lacks")
                .arg(
                    Arg::new("cargo-args")
                        .num_args(0..)
                        .trailing_var_arg(true)
                        .allow_hyphen_values(true)
                        .help("Passed on to `cargo test --workspace`"),
                ),
        )
}

fn parse_unroll(v: &str) -> Result<Unroll, String> {
    match v {
        "full" => Ok(Unroll::Full),
        v => match v.parse::<usize>() {
            Ok(b) if b >= 1 => Ok(Unroll::Blocks(b)),
            _ => Err(format!(
                "`{v}` is neither `full` nor a positive number of links per block"
            )),
        },
    }
}

fn parse_name(name: &str) -> Result<String, String> {
    let mut chars = name.chars();
    let ok = chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
    if ok {
        Ok(name.to_string())
    } else {
        Err(format!("`{name}` is not a Rust type name"))
    }
}

/// The spec the arguments describe (the generator validates the size).
fn spec(m: &ArgMatches) -> Result<ModelSpec> {
    let links = *m.get_one::<usize>("links").context("--links is required")?;
    let end = match m.get_one::<String>("end").map(String::as_str) {
        Some("fixed") => EndKind::Fixed,
        _ => EndKind::Free,
    };
    let dense = *m.get_one::<bool>("dense").unwrap_or(&true);
    let three = m.get_one::<String>("dimensions").map(String::as_str) == Some("3");
    let planar_only = |id: &str| {
        m.value_source(id) == Some(clap::parser::ValueSource::CommandLine)
            || m.get_flag("ocean")
            || m.get_flag("seabed")
    };
    let base = if three {
        if planar_only("end") || planar_only("dense") {
            bail!(
                "--end, --dense, --ocean and --seabed apply to planar models only: a 3D model takes \
                 either end and every term at run time"
            );
        }
        ModelSpec::spatial(links)
    } else {
        ModelSpec::with_dense(links, end, dense).map(|s| {
            s.with_ocean(m.get_flag("ocean"))
                .with_seabed(m.get_flag("seabed"))
        })
    };
    let mut spec = base.map_err(anyhow::Error::msg)?.with_unroll(
        m.get_one::<Unroll>("unroll")
            .copied()
            .unwrap_or(Unroll::Auto),
    );
    if let Some(name) = m.get_one::<String>("name") {
        spec.name = name.clone();
    }
    Ok(spec)
}

fn main() -> ExitCode {
    let matches = cli().get_matches();
    let result = match matches.subcommand() {
        Some(("gen", m)) => generate(m),
        Some(("compile-time", m)) => spec(m).and_then(|s| compile_time(&s)),
        Some(("test", m)) => setup::test(
            &workspace_root(),
            m.get_many::<String>("cargo-args")
                .into_iter()
                .flatten()
                .cloned()
                .collect(),
        ),
        _ => Ok(ExitCode::from(2)),
    };
    result.unwrap_or_else(|e| {
        eprintln!("error: {e:#}");
        ExitCode::from(2)
    })
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask sits in the workspace")
        .to_path_buf()
}

fn generate(m: &ArgMatches) -> Result<ExitCode> {
    let root = workspace_root();
    let check = m.get_flag("check");
    let files = if m.get_flag("all") {
        registry::files().context("formatting the registry's files")?
    } else {
        let spec = spec(m)?;
        let start = Instant::now();
        let text = cable_codegen::generate_file(&spec).context("formatting the generated model")?;
        eprintln!(
            "{} links, {} end: {} lines, generated in {:.1} ms",
            spec.links,
            spec.end.name(),
            text.lines().count(),
            start.elapsed().as_secs_f64() * 1e3
        );
        let path = match m.get_one::<String>("out") {
            Some(out) => out.clone(),
            None => format!("{}/{}", registry::GENERATED_DIR, registry::file_name(&spec)),
        };
        vec![GeneratedFile {
            path,
            text,
            command: cable_codegen::gen_command(&spec),
        }]
    };
    let mut stale = 0;
    for file in &files {
        let path = root.join(&file.path);
        let old = std::fs::read_to_string(&path).ok();
        if old.as_deref() == Some(file.text.as_str()) {
            eprintln!("{}: up to date", file.path);
        } else if check {
            eprintln!("{}: out of date: run `{}`", file.path, file.command);
            stale += 1;
        } else {
            write_atomic(&path, &file.text)?;
            eprintln!("{}: written", file.path);
        }
    }
    Ok(if stale == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

/// Writes beside the target, then renames: never a half-written file.
fn write_atomic(path: &Path, text: &str) -> Result<()> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
    let written = std::fs::write(&tmp, text)
        .with_context(|| format!("writing {}", tmp.display()))
        .and_then(|()| {
            std::fs::rename(&tmp, path).with_context(|| format!("renaming onto {}", path.display()))
        });
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written
}

/// Times a release build of one generated model in a scratch crate under
/// `target/compile-time/`: dependencies are built first, then the model's own
/// crate is rebuilt and timed alone.
fn compile_time(spec: &ModelSpec) -> Result<ExitCode> {
    let root = workspace_root();
    let dir = root.join("target/compile-time").join(format!(
        "cable{}_{}_{}_{}d",
        spec.links,
        spec.end.name(),
        spec.dense,
        spec.dimensions
    ));
    std::fs::create_dir_all(dir.join("src"))?;
    let manifest = format!(
        "[package]\nname = \"compile-time-model\"\nversion = \"0.0.0\"\nedition = \"2024\"\n\
         [dependencies]\ncable-runtime = {{ path = {:?} }}\n[workspace]\n",
        root.join("crates/cable-runtime")
    );
    write_atomic(&dir.join("Cargo.toml"), &manifest)?;
    let text = cable_codegen::generate_file(spec)?;
    write_atomic(&dir.join("src/lib.rs"), &text)?;
    let target = root.join("target/compile-time/target");
    let build = || {
        std::process::Command::new(env!("CARGO"))
            .args(["build", "--release", "--quiet", "--manifest-path"])
            .arg(dir.join("Cargo.toml"))
            .env("CARGO_TARGET_DIR", &target)
            .status()
    };
    if !build()?.success() {
        bail!("the generated model did not compile");
    }
    // Touch the model so that only it is rebuilt and timed.
    write_atomic(&dir.join("src/lib.rs"), &format!("{text}\n"))?;
    let start = Instant::now();
    if !build()?.success() {
        bail!("the generated model did not compile");
    }
    let recursion = match spec.recursion_block() {
        Some(b) => format!("loop over blocks of {b}"),
        None => "fully unrolled".into(),
    };
    println!(
        "n = {}, {}D, {} end, dense = {}, ocean = {}, seabed = {}, recursion {}: {} lines, release build {:.2} s",
        spec.links,
        spec.dimensions,
        spec.end.name(),
        spec.dense,
        spec.ocean,
        spec.seabed,
        recursion,
        text.lines().count(),
        start.elapsed().as_secs_f64()
    );
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_command_line_is_well_formed() {
        super::cli().debug_assert();
    }
}
