//! Helpers shared by the `cable` binary's integration tests.
#![allow(dead_code)] // each test file uses its own subset

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The binary under test.
pub const BIN: &str = env!("CARGO_BIN_EXE_cable");

/// Runs `cable` with `args`.
pub fn cable(args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {BIN}: {e}"))
}

/// A path as an argument (the temp dir's paths are UTF-8).
pub fn arg(path: &Path) -> &str {
    path.to_str()
        .unwrap_or_else(|| panic!("{} is not UTF-8", path.display()))
}

/// Output bytes as text.
pub fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// The exit code, if the process exited.
pub fn code(out: &Output) -> Option<i32> {
    out.status.code()
}

/// Panics with the command's output unless it exited with `expected`.
pub fn expect_code(out: &Output, expected: i32, what: &str) {
    assert_eq!(
        code(out),
        Some(expected),
        "{what}: exit code\n--- stdout\n{}\n--- stderr\n{}",
        text(&out.stdout),
        text(&out.stderr)
    );
}

/// A fresh directory under the system temp dir, removed on drop.
pub struct TempDir(pub PathBuf);

impl TempDir {
    /// Unique per test binary, process, tag and call.
    pub fn new(tag: &str) -> Self {
        static COUNT: AtomicUsize = AtomicUsize::new(0);
        let n = COUNT.fetch_add(1, Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!(
            "cable-cli-{}-{}-{tag}-{n}",
            env!("CARGO_CRATE_NAME"),
            std::process::id()
        ));
        if dir.exists() {
            fs::remove_dir_all(&dir).unwrap();
        }
        fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }

    /// A path inside the directory.
    pub fn join(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

/// Runs `cable` with `args` and stdout on `/dev/full`, where every write
/// fails with ENOSPC; `None` where there is no `/dev/full`.
pub fn cable_to_full(args: &[&str]) -> Option<Output> {
    let full = fs::OpenOptions::new().write(true).open("/dev/full").ok()?;
    Some(
        Command::new(BIN)
            .args(args)
            .stdout(full)
            .output()
            .unwrap_or_else(|e| panic!("cannot run {BIN}: {e}")),
    )
}

/// Runs `cable` with `args` and stdout on a pipe whose reader is already
/// closed (`cable … | head -0`), where every write fails with EPIPE.
pub fn cable_to_closed_pipe(args: &[&str]) -> Output {
    let (reader, writer) = std::io::pipe().expect("a pipe");
    drop(reader);
    Command::new(BIN)
        .args(args)
        .stdout(writer)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {BIN}: {e}"))
}

/// Asserts that a command whose stdout could not be written failed as the
/// house rules say: exit 1, one message naming stdout, and no panic.
pub fn expect_stdout_error(out: &Output, what: &str) -> String {
    expect_code(out, 1, what);
    let stderr = text(&out.stderr);
    assert!(
        stderr.starts_with("error: <stdout>: cannot write the output: "),
        "{what}: {stderr}"
    );
    assert!(!stderr.contains("panicked"), "{what}: {stderr}");
    assert_eq!(stderr.lines().count(), 1, "{what}: one line: {stderr}");
    stderr
}

/// The names in `dir`, sorted.
pub fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}
