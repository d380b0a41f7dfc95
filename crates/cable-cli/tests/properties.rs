//! Random, truncated and byte-mutated inputs to the binary: the presets'
//! scenario files to `check` and a short `run`, the reference states CSVs to
//! `accel`. Whatever the bytes, `cable` never panics, exits with one of its
//! documented codes (0, 1, 2 or 3), and after a failure leaves no output and
//! nothing it staged. A fixed seed and a bounded number of cases keep it
//! reproducible and quick.

use std::fs;
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};

use crate::common;
use common::{BIN, TempDir, arg, text};

/// Cases per property.
const CASES: u32 = 64;

/// Longest a single command may take before it counts as a hang.
const TIMEOUT: Duration = Duration::from_secs(30);

/// Values that reach the far corners of validation, and some plain ones
/// that let a run go ahead.
const ODD_VALUES: &[&str] = &[
    "1",
    "2.5",
    "0.5",
    "100",
    "1e-3",
    "0.0",
    "\"rk4\"",
    "\"static\"",
    "\"fixed\"",
    "0",
    "-1",
    "1e308",
    "-1e308",
    "5e-324",
    "1e-300",
    "nan",
    "inf",
    "-inf",
    "1e12",
    "1e-12",
    "5001",
    "18446744073709551615",
    "\"\"",
    "[1.0, 2.0, 3.0]",
    "{}",
    "true",
];

/// One way to spoil a file.
#[derive(Debug, Clone)]
enum Mutation {
    /// Keep the first `at` parts in 1000 of it.
    Truncate(u16),
    /// Overwrite bytes: (position in 1000ths, byte).
    Bytes(Vec<(u16, u8)>),
    /// Insert bytes at a position in 1000ths.
    Insert(u16, Vec<u8>),
    /// Replace the value of the `k`-th `key = value` line by an odd value.
    Value(u16, usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        1 => (0u16..1000).prop_map(Mutation::Truncate),
        1 => prop::collection::vec((0u16..1000, any::<u8>()), 1..8).prop_map(Mutation::Bytes),
        1 => (0u16..1000, prop::collection::vec(any::<u8>(), 1..16))
            .prop_map(|(at, b)| Mutation::Insert(at, b)),
        4 => (0u16..1000, 0..ODD_VALUES.len()).prop_map(|(k, v)| Mutation::Value(k, v)),
    ]
}

fn at(len: usize, per_mille: u16) -> usize {
    len * per_mille as usize / 1000
}

fn apply(base: &[u8], mutations: &[Mutation]) -> Vec<u8> {
    let mut bytes = base.to_vec();
    for m in mutations {
        match m {
            Mutation::Truncate(p) => bytes.truncate(at(bytes.len(), *p)),
            Mutation::Bytes(edits) => {
                for &(p, b) in edits {
                    let i = at(bytes.len(), p);
                    if let Some(slot) = bytes.get_mut(i) {
                        *slot = b;
                    }
                }
            }
            Mutation::Insert(p, new) => {
                let i = at(bytes.len(), *p);
                bytes.splice(i..i, new.iter().copied());
            }
            Mutation::Value(k, v) => {
                let s = String::from_utf8_lossy(&bytes).into_owned();
                let lines: Vec<&str> = s.lines().collect();
                let keyed: Vec<usize> = (0..lines.len())
                    .filter(|&i| lines[i].contains(" = ") || lines[i].contains(','))
                    .collect();
                if keyed.is_empty() {
                    continue;
                }
                let i = keyed[at(keyed.len(), *k).min(keyed.len() - 1)];
                let line = if let Some((key, _)) = lines[i].split_once(" = ") {
                    format!("{key} = {}", ODD_VALUES[*v])
                } else {
                    // A CSV row: spoil its first field.
                    let rest = lines[i].split_once(',').map_or("", |(_, r)| r);
                    format!("{},{rest}", ODD_VALUES[*v])
                };
                let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
                out[i] = line;
                bytes = (out.join("\n") + "\n").into_bytes();
            }
        }
    }
    bytes
}

/// Runs the binary with a time limit.
fn run(args: &[&str], cwd: &Path) -> Result<Output, TestCaseError> {
    let mut child = Command::new(BIN)
        .args(args)
        .current_dir(cwd)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| TestCaseError::fail(format!("cannot run {BIN}: {e}")))?;
    let start = Instant::now();
    while child
        .try_wait()
        .map_err(|e| TestCaseError::fail(e.to_string()))?
        .is_none()
    {
        if start.elapsed() > TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            return Err(TestCaseError::fail(format!(
                "`cable {args:?}` ran past {TIMEOUT:?}"
            )));
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    child
        .wait_with_output()
        .map_err(|e| TestCaseError::fail(e.to_string()))
}

/// No panic, a documented exit code, and after a failure no output at `out`
/// and nothing staged beside it; a simulation that blew up (exit 3) keeps its
/// frames under `out.failed`, and nothing else.
fn assert_clean(what: &str, out: &Output, written: Option<&Path>) -> Result<(), TestCaseError> {
    let stderr = text(&out.stderr);
    prop_assert!(!stderr.contains("panicked"), "{what}: {stderr}");
    let code = out.status.code();
    prop_assert!(
        matches!(code, Some(0..=3)),
        "{what}: exit {:?} (a signal if None)\n{stderr}",
        code
    );
    if let Some(path) = written {
        let parent = path.parent().unwrap();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let debris: Vec<String> = fs::read_dir(parent)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| {
                let failed = code == Some(3) && *n == format!("{name}.failed");
                n != &name
                    && !failed
                    && (n.contains(&name) || n.contains(".partial") || n.contains(".tmp"))
            })
            .collect();
        prop_assert!(debris.is_empty(), "{what}: left {debris:?}\n{stderr}");
        if code != Some(0) {
            prop_assert!(
                !path.exists(),
                "{what}: exit {code:?} but {} exists\n{stderr}",
                path.display()
            );
        }
    }
    Ok(())
}

/// The runner: [`CASES`] cases from a fixed seed; `CABLE_PROP_CASES` and
/// `CABLE_PROP_SEED` (a byte) explore further.
fn runner() -> TestRunner {
    fn env<T: std::str::FromStr>(name: &str) -> Option<T> {
        std::env::var(name).ok().and_then(|v| v.parse().ok())
    }
    let config = Config {
        cases: env("CABLE_PROP_CASES").unwrap_or(CASES),
        failure_persistence: None,
        max_shrink_iters: 64,
        ..Config::default()
    };
    let seed: u8 = env("CABLE_PROP_SEED").unwrap_or(7);
    TestRunner::new_with_rng(
        config,
        TestRng::from_seed(RngAlgorithm::ChaCha, &[seed; 32]),
    )
}

fn preset(name: &str) -> Vec<u8> {
    let out = Command::new(BIN).args(["init", name]).output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    out.stdout
}

#[test]
fn spoilt_scenarios_never_panic_and_leave_nothing() {
    let bases: Vec<Vec<u8>> = ["paper-free", "paper-fixed", "tether-current"]
        .iter()
        .map(|p| preset(p))
        .collect();
    let dir = TempDir::new("prop-scenarios");
    let codes = std::cell::RefCell::new([0usize; 4]);
    let strategy = (
        0..bases.len(),
        prop::collection::vec(mutation(), 0..3),
        1usize..5,
    );
    runner()
        .run(&strategy, |(base, mutations, links)| {
            let file = dir.join("s.toml");
            fs::write(&file, apply(&bases[base], &mutations)).unwrap();
            let check = run(&["check", arg(&file)], &dir.0)?;
            assert_clean("check", &check, None)?;
            let out = dir.join("out");
            let links = links.to_string();
            let args = [
                "run",
                arg(&file),
                "--duration",
                "0.01",
                "--frame-dt",
                "0.005",
                "--no-pictures",
                "--quiet",
                "--links",
                &links,
                "--out",
                arg(&out),
            ];
            let ran = run(&args, &dir.0)?;
            assert_clean("run", &ran, Some(&out))?;
            if let Some(c @ 0..=3) = ran.status.code() {
                codes.borrow_mut()[c as usize] += 1;
            }
            if check.status.code() == Some(2) {
                prop_assert_eq!(ran.status.code(), Some(2), "check refused it, run must too");
            }
            let _ = fs::remove_dir_all(&out);
            let _ = fs::remove_dir_all(out.with_file_name("out.failed"));
            Ok(())
        })
        .unwrap();
    eprintln!("run's exit codes 0, 1, 2, 3: {:?}", codes.borrow());
}

#[test]
fn spoilt_states_never_panic_and_leave_nothing() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/reference");
    let bases: Vec<(usize, &str, Vec<u8>)> = [(2, "free"), (3, "fixed"), (4, "free")]
        .iter()
        .map(|&(n, end)| {
            let bytes = fs::read(root.join(format!("acc_{end}_n{n}.csv"))).unwrap();
            (n, end, bytes)
        })
        .collect();
    let dir = TempDir::new("prop-states");
    let strategy = (
        0..bases.len(),
        prop::collection::vec(mutation(), 1..4),
        0usize..3,
    );
    runner()
        .run(&strategy, |(base, mutations, links_off)| {
            let (n, end, bytes) = &bases[base];
            let file = dir.join("states.csv");
            fs::write(&file, apply(bytes, &mutations)).unwrap();
            let out = dir.join("qdd.csv");
            // Mostly the file's own size, sometimes another.
            let links = (n + links_off.saturating_sub(1)).to_string();
            let args = [
                "accel",
                "--links",
                &links,
                "--end",
                end,
                "--states",
                arg(&file),
                "--out",
                arg(&out),
            ];
            let ran = run(&args, &dir.0)?;
            assert_clean("accel", &ran, Some(&out))?;
            let _ = fs::remove_file(&out);
            Ok(())
        })
        .unwrap();
}
