//! `cargo xtask gen --links N [--end free|fixed] [--dense true|false] [--ocean] [--unroll full|N] [--name TYPE] [--out PATH] [--check]`:
//! writes a generated cable model, formatted, into the repository.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use cable_codegen::{EndKind, ModelSpec, Unroll};

const USAGE: &str = "usage: cargo xtask gen --links N [--end free|fixed] [--dense true|false] [--ocean] [--unroll full|N] [--name TYPE] [--out PATH] [--check]";

fn main() -> ExitCode {
    match run(std::env::args().skip(1).collect()) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}

struct Gen {
    spec: ModelSpec,
    out: PathBuf,
    check: bool,
}

fn parse(args: &[String]) -> Result<Gen> {
    let mut links = None;
    let mut end = EndKind::Free;
    let mut name = None;
    let mut out = None;
    let mut check = false;
    let mut dense = true;
    let mut ocean = false;
    let mut unroll = Unroll::Auto;
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        let mut value = || {
            it.next()
                .with_context(|| format!("`{arg}` needs a value\n{USAGE}"))
        };
        match arg.as_str() {
            "--links" => {
                let v = value()?;
                links = Some(
                    v.parse::<usize>()
                        .with_context(|| format!("--links: `{v}` is not a whole number"))?,
                );
            }
            "--end" => {
                end = match value()?.as_str() {
                    "free" => EndKind::Free,
                    "fixed" => EndKind::Fixed,
                    other => bail!("--end: `{other}` is neither `free` nor `fixed`"),
                }
            }
            "--name" => name = Some(value()?.clone()),
            "--dense" => {
                dense = match value()?.as_str() {
                    "true" => true,
                    "false" => false,
                    other => bail!("--dense: `{other}` is neither `true` nor `false`"),
                }
            }
            "--ocean" => ocean = true,
            "--unroll" => {
                unroll = match value()?.as_str() {
                    "full" => Unroll::Full,
                    v => match v.parse::<usize>() {
                        Ok(b) if b >= 1 => Unroll::Blocks(b),
                        _ => bail!(
                            "--unroll: `{v}` is neither `full` nor a positive number of links per block"
                        ),
                    },
                }
            }
            "--out" => out = Some(PathBuf::from(value()?)),
            "--check" => check = true,
            other => bail!("unknown option `{other}`\n{USAGE}"),
        }
    }
    let links = links.with_context(|| format!("--links is required\n{USAGE}"))?;
    let mut spec = ModelSpec::with_dense(links, end, dense)
        .map_err(anyhow::Error::msg)?
        .with_ocean(ocean)
        .with_unroll(unroll);
    if let Some(name) = name {
        if syn_ident_ok(&name) {
            spec.name = name;
        } else {
            bail!("--name: `{name}` is not a Rust type name");
        }
    }
    let out = out.unwrap_or_else(|| default_path(&spec));
    Ok(Gen { spec, out, check })
}

fn syn_ident_ok(name: &str) -> bool {
    let mut chars = name.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Where the checked-in models live: `crates/cable-runtime/src/generated/`.
fn default_path(spec: &ModelSpec) -> PathBuf {
    workspace_root()
        .join("crates/cable-runtime/src/generated")
        .join(format!(
            "cable{}_{}{}.rs",
            spec.links,
            spec.end.name(),
            if spec.ocean { "_ocean" } else { "" }
        ))
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask sits in the workspace")
        .to_path_buf()
}

fn run(args: Vec<String>) -> Result<ExitCode> {
    match args.first().map(String::as_str) {
        Some("gen") => generate(parse(&args[1..])?),
        Some("compile-time") => compile_time(parse(&args[1..])?),
        _ => bail!("{USAGE}"),
    }
}

fn generate(g: Gen) -> Result<ExitCode> {
    let start = Instant::now();
    let text = cable_codegen::generate_file(&g.spec).context("formatting the generated model")?;
    let elapsed = start.elapsed();
    let old = std::fs::read_to_string(&g.out).ok();
    let lines = text.lines().count();
    if g.check {
        if old.as_deref() == Some(text.as_str()) {
            eprintln!("{} is up to date", g.out.display());
            return Ok(ExitCode::SUCCESS);
        }
        eprintln!(
            "{} is out of date: run `{}`",
            g.out.display(),
            cable_codegen::gen_command(&g.spec)
        );
        return Ok(ExitCode::FAILURE);
    }
    if old.as_deref() != Some(text.as_str()) {
        write_atomic(&g.out, &text)?;
    }
    eprintln!(
        "{}: {} links, {} end, {lines} lines, generated in {:.1} ms",
        g.out.display(),
        g.spec.links,
        g.spec.end.name(),
        elapsed.as_secs_f64() * 1e3
    );
    Ok(ExitCode::SUCCESS)
}

/// Writes beside the target, then renames: never a half-written file.
fn write_atomic(path: &Path, text: &str) -> Result<()> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let tmp = path.with_extension("rs.tmp");
    std::fs::write(&tmp, text).with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("renaming onto {}", path.display()))?;
    Ok(())
}

/// Times a release build of one generated model in a scratch crate under
/// `target/compile-time/`: dependencies are built first, then the model's own
/// crate is rebuilt and timed alone.
fn compile_time(g: Gen) -> Result<ExitCode> {
    let root = workspace_root();
    let dir = root.join("target/compile-time").join(format!(
        "cable{}_{}_{}",
        g.spec.links,
        g.spec.end.name(),
        g.spec.dense
    ));
    std::fs::create_dir_all(dir.join("src"))?;
    let manifest = format!(
        "[package]\nname = \"compile-time-model\"\nversion = \"0.0.0\"\nedition = \"2024\"\n\
         [dependencies]\ncable-runtime = {{ path = {:?} }}\n[workspace]\n",
        root.join("crates/cable-runtime")
    );
    write_atomic(&dir.join("Cargo.toml"), &manifest)?;
    let text = cable_codegen::generate_file(&g.spec)?;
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
    let recursion = match g.spec.recursion_block() {
        Some(b) => format!("loop over blocks of {b}"),
        None => "fully unrolled".into(),
    };
    println!(
        "n = {}, {} end, dense = {}, ocean = {}, recursion {}: {} lines, release build {:.2} s",
        g.spec.links,
        g.spec.end.name(),
        g.spec.dense,
        g.spec.ocean,
        recursion,
        text.lines().count(),
        start.elapsed().as_secs_f64()
    );
    Ok(ExitCode::SUCCESS)
}
