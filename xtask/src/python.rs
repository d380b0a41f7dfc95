//! The Python package's part of `cargo xtask test`: a virtual environment
//! at `target/py-venv` (made once, then reused), the packages the tests need
//! (pip-installed when one does not import), the package built into it by
//! `maturin develop` in the dev profile (whose dependencies `cargo test`
//! has just built), then pytest on `crates/cable-py/tests`, told where the
//! CLI's binary is (`CABLE_BIN`) so that it can compare the two.

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::Instant;

use anyhow::{Context, Result, bail};

/// What pytest needs, as `(import name, pip requirement)`.
const PACKAGES: &[(&str, &str)] = &[
    ("maturin", "maturin>=1.9.4,<2"),
    ("numpy", "numpy"),
    ("pytest", "pytest"),
    ("distributed", "dask[distributed]"),
];

fn venv_python(venv: &Path) -> PathBuf {
    venv.join("bin/python")
}

fn ok(cmd: &mut Command, what: &str) -> Result<()> {
    let status = cmd.status().with_context(|| format!("running {what}"))?;
    if !status.success() {
        bail!("{what} failed ({status})");
    }
    Ok(())
}

/// Makes the environment and installs what is missing; its Python.
pub fn environment(root: &Path, python: &str) -> Result<PathBuf> {
    let venv = root.join("target/py-venv");
    let py = venv_python(&venv);
    if !py.exists() {
        eprintln!(
            "xtask test: making the virtual environment {}",
            venv.display()
        );
        ok(
            Command::new(python).args(["-m", "venv"]).arg(&venv),
            "python3 -m venv",
        )?;
    }
    let missing: Vec<&str> = PACKAGES
        .iter()
        .filter(|(module, _)| {
            !Command::new(&py)
                .args(["-c", &format!("import {module}")])
                .output()
                .is_ok_and(|o| o.status.success())
        })
        .map(|(_, requirement)| *requirement)
        .collect();
    if !missing.is_empty() {
        eprintln!("xtask test: pip installing {}", missing.join(", "));
        ok(
            Command::new(&py)
                .args([
                    "-m",
                    "pip",
                    "install",
                    "--quiet",
                    "--disable-pip-version-check",
                ])
                .args(&missing),
            "pip install",
        )?;
    }
    Ok(py)
}

/// Builds the package into the environment and runs its tests.
pub fn test(root: &Path, python: &str) -> Result<ExitCode> {
    let py = environment(root, python)?;
    let venv = root.join("target/py-venv");
    let bin = venv.join("bin");
    let path = std::env::join_paths(std::iter::once(bin.clone()).chain(std::env::split_paths(
        &std::env::var_os("PATH").unwrap_or_default(),
    )))?;
    let start = Instant::now();
    ok(
        Command::new(bin.join("maturin"))
            .args(["develop", "--quiet", "--manifest-path"])
            .arg(root.join("crates/cable-py/Cargo.toml"))
            .env("VIRTUAL_ENV", &venv)
            .env("PATH", &path)
            .env("CARGO", env!("CARGO")),
        "maturin develop",
    )?;
    eprintln!(
        "xtask test: the Python package built in {:.1} s",
        start.elapsed().as_secs_f64()
    );
    let status = Command::new(&py)
        .args(["-m", "pytest", "-q", "crates/cable-py/tests"])
        .current_dir(root)
        .env("CABLE_BIN", root.join("target/debug/cable"))
        .env("PATH", &path)
        .status()
        .context("running pytest")?;
    Ok(if status.success() {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}
