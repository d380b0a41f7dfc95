//! `cargo xtask test`: the README's one test command. It installs what the
//! suite needs and a fresh Debian machine lacks, then runs the whole suite.
//!
//! Needed beyond Rust: headless Chromium, which tests `viewer.html`
//! (Debian's `chromium` package, installed with apt-get when missing), and
//! a C compiler `cc` for the C API's test program (Debian's `gcc`; Rust's
//! linker usually needs it already), and Python 3 with `venv` for the Python
//! package (`crates/cable-py`): its tests run with pytest in a virtual
//! environment made at `target/py-venv` (kept and reused), into which pip
//! installs maturin, NumPy, pytest and dask.distributed, and maturin builds
//! the package (`maturin develop`, the dev profile, so that it reuses the
//! workspace's artifacts).

use std::path::Path;
use std::process::{Command, ExitCode};

use anyhow::{Context, Result, bail};

/// Installs what is missing, then runs `cargo test --workspace` with `args`,
/// then the Python package's tests.
pub fn test(root: &Path, args: Vec<String>) -> Result<ExitCode> {
    ensure_chromium()?;
    ensure_cc()?;
    let python = ensure_python()?;
    // cable-py is built here too (it has no Rust tests): left out, the
    // features of the crates it shares with the rest (syn's, through PyO3's
    // macros) would differ, and maturin's build would rebuild them and
    // everything above them, cable-runtime included.
    let status = Command::new(env!("CARGO"))
        .current_dir(root)
        .args(["test", "--workspace"])
        .args(&args)
        .status()
        .context("running cargo test")?;
    if !status.success() {
        return Ok(ExitCode::FAILURE);
    }
    crate::python::test(root, &python)
}

/// A Python 3 that can make a virtual environment, from Debian's packages
/// (python3, python3-venv, python3-dev) when missing.
fn ensure_python() -> Result<String> {
    let python = std::env::var("PYTHON").unwrap_or_else(|_| "python3".into());
    let venv_works = |p: &str| {
        Command::new(p)
            .args(["-c", "import venv, ensurepip"])
            .output()
            .is_ok_and(|o| o.status.success())
    };
    if runs(&python) && venv_works(&python) {
        return Ok(python);
    }
    eprintln!("xtask test: Python 3 with venv is missing; installing Debian's packages");
    apt_install(&["python3", "python3-venv", "python3-dev", "python3-pip"])?;
    if !venv_works("python3") {
        bail!("python3 with venv was installed but `import venv, ensurepip` fails");
    }
    Ok("python3".into())
}

/// `true` when `program` runs with `--version`.
pub fn runs(program: &str) -> bool {
    Command::new(program)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
}

/// Chromium for the viewer's browser test, from Debian's packages.
fn ensure_chromium() -> Result<()> {
    if runs("chromium") {
        return Ok(());
    }
    eprintln!("xtask test: chromium is missing; installing Debian's package");
    apt_install(&["chromium"])?;
    if !runs("chromium") {
        bail!("chromium was installed but does not run");
    }
    Ok(())
}

/// A C compiler for crates/cable-capi/tests/c, from Debian's packages.
fn ensure_cc() -> Result<()> {
    if runs("cc") {
        return Ok(());
    }
    eprintln!("xtask test: cc is missing; installing Debian's gcc");
    apt_install(&["gcc", "libc6-dev"])?;
    if !runs("cc") {
        bail!("gcc was installed but `cc` does not run");
    }
    Ok(())
}

/// `apt-get install -y PACKAGES`, as root or through `sudo -n`.
pub fn apt_install(packages: &[&str]) -> Result<()> {
    let root = Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|o| o.stdout.trim_ascii() == b"0");
    let run = |args: &[&str]| -> Result<()> {
        let mut cmd = if root {
            Command::new("apt-get")
        } else {
            let mut c = Command::new("sudo");
            c.args(["-n", "apt-get"]);
            c
        };
        let status = cmd
            .args(args)
            .env("DEBIAN_FRONTEND", "noninteractive")
            .status()
            .context("running apt-get (is this a Debian machine?)")?;
        if !status.success() {
            bail!(
                "`apt-get {}` failed; install {} by hand and rerun",
                args.join(" "),
                packages.join(", ")
            );
        }
        Ok(())
    };
    run(&["update"])?;
    let mut args = vec!["install", "-y"];
    args.extend_from_slice(packages);
    run(&args)
}
