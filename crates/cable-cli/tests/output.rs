//! What `--out` may replace, and what every command leaves behind: only
//! earlier outputs of `cable` (a `.cable-output` manifest listing every file)
//! are replaced; nothing is left aside after a signal or a crash; a blow-up
//! exits 3 with its frames under `OUT.failed`.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::common;
use common::{BIN, TempDir, arg, cable, code, expect_code, names, text};

/// Every file under `dir`, recursively, by relative path (directories as `/`-ended names).
fn tree(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<String, Vec<u8>>) {
        for entry in fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            let rel = path
                .strip_prefix(root)
                .unwrap()
                .to_string_lossy()
                .into_owned();
            if path.is_dir() {
                out.insert(format!("{rel}/"), Vec::new());
                walk(root, &path, out);
            } else {
                out.insert(rel, fs::read(&path).unwrap());
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

/// The names beside `target` that a command writes aside (`.NAME.…`).
fn debris(target: &Path) -> Vec<String> {
    let prefix = format!(".{}.", target.file_name().unwrap().to_string_lossy());
    names(target.parent().unwrap())
        .into_iter()
        .filter(|n| n.starts_with(&prefix) || n.ends_with(".tmp"))
        .collect()
}

/// A short quiet run of `paper-free` into `out`, without pictures.
fn short_run(out: &Path) -> std::process::Output {
    cable(&[
        "run",
        "paper-free",
        "--links",
        "4",
        "--duration",
        "0.05",
        "--out",
        arg(out),
        "--quiet",
        "--no-pictures",
    ])
}

fn manifest(dir: &Path) -> serde_json::Value {
    let text = fs::read_to_string(dir.join(".cable-output"))
        .unwrap_or_else(|e| panic!("{}/.cable-output: {e}", dir.display()));
    serde_json::from_str(&text).unwrap()
}

/// A directory that is not an output of cable: a file and a subdirectory.
fn precious(dir: &TempDir) -> PathBuf {
    let precious = dir.join("precious");
    fs::create_dir_all(precious.join("sub")).unwrap();
    fs::write(precious.join("thesis.tex"), "\\chapter{Years of work}").unwrap();
    fs::write(precious.join("sub").join("data.csv"), "1,2\n").unwrap();
    precious
}

#[test]
fn out_never_replaces_a_directory_that_cable_did_not_write() {
    let dir = TempDir::new("precious");
    let precious = precious(&dir);
    let before = tree(&precious);
    let run = short_run(&precious);
    expect_code(&run, 2, "cable run --out precious");
    let stderr = text(&run.stderr);
    assert!(
        stderr.contains("precious") && stderr.contains("no .cable-output"),
        "{stderr}"
    );
    assert_eq!(tree(&precious), before, "precious is untouched");
    assert!(debris(&precious).is_empty(), "{:?}", debris(&precious));

    // The same for `static` and `modes`.
    for command in ["static", "modes"] {
        let out = cable(&[
            command,
            "paper-fixed",
            "--links",
            "4",
            "--out",
            arg(&precious),
        ]);
        expect_code(&out, 2, &format!("cable {command} --out precious"));
        assert!(text(&out.stderr).contains("no .cable-output"));
        assert_eq!(tree(&precious), before, "after cable {command}");
    }
    assert_eq!(names(&dir.0), ["precious"]);
}

#[test]
fn out_never_deletes_the_scenario_it_runs_from() {
    let dir = TempDir::new("inside");
    let work = dir.join("work");
    fs::create_dir(&work).unwrap();
    let scenario = cable(&["init", "paper-free"]);
    fs::write(work.join("s.toml"), &scenario.stdout).unwrap();
    let before = tree(&work);
    let absolute = work.canonicalize().unwrap();
    for out in ["../work", arg(&absolute)] {
        let run = Command::new(BIN)
            .current_dir(&work)
            .args([
                "run",
                "s.toml",
                "--links",
                "4",
                "--duration",
                "0.05",
                "--out",
                out,
                "-q",
            ])
            .output()
            .unwrap();
        expect_code(&run, 2, &format!("cable run s.toml --out {out}"));
        assert!(
            text(&run.stderr).contains("`s.toml`"),
            "{}",
            text(&run.stderr)
        );
        assert_eq!(tree(&work), before, "--out {out}");
    }
    assert_eq!(names(&dir.0), ["work"]);
}

#[test]
fn a_file_put_into_an_old_output_is_never_deleted() {
    let dir = TempDir::new("user-file");
    let out = dir.join("out");
    expect_code(&short_run(&out), 0, "first run");
    assert_eq!(
        manifest(&out)["files"],
        serde_json::json!(["frames.csv", "run.json", "series.csv"])
    );
    assert_eq!(manifest(&out)["kind"], "run");
    assert_eq!(manifest(&out)["complete"], true);
    // An old output is replaced whole.
    expect_code(&short_run(&out), 0, "rerun");
    fs::write(out.join("notes.txt"), "my notes").unwrap();
    let before = tree(&out);
    let run = short_run(&out);
    expect_code(&run, 2, "rerun over a user's file");
    assert!(
        text(&run.stderr).contains("`notes.txt`, which cable did not write"),
        "{}",
        text(&run.stderr)
    );
    assert_eq!(tree(&out), before);
    // A directory in place of a listed file is not cable's either.
    fs::remove_file(out.join("notes.txt")).unwrap();
    fs::remove_file(out.join("run.json")).unwrap();
    fs::create_dir(out.join("run.json")).unwrap();
    expect_code(&short_run(&out), 2, "rerun over a directory named run.json");
    assert!(out.join("run.json").is_dir());
    assert!(debris(&out).is_empty(), "{:?}", debris(&out));
}

#[test]
fn an_empty_directory_is_replaced() {
    let dir = TempDir::new("empty");
    let out = dir.join("out");
    fs::create_dir(&out).unwrap();
    expect_code(&short_run(&out), 0, "run into an empty directory");
    assert_eq!(
        names(&out),
        [".cable-output", "frames.csv", "run.json", "series.csv"]
    );
}

#[cfg(unix)]
#[test]
fn out_never_replaces_a_symbolic_link() {
    let dir = TempDir::new("symlink");
    let real = dir.join("real");
    expect_code(&short_run(&real), 0, "run");
    let link = dir.join("link");
    std::os::unix::fs::symlink(&real, &link).unwrap();
    let run = short_run(&link);
    expect_code(&run, 2, "run --out a symbolic link");
    assert!(text(&run.stderr).contains("symbolic link"));
    assert!(
        fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
}

/// A scenario whose static equilibrium is quick, for `static` and `modes`.
#[test]
fn static_and_modes_replace_an_older_output_whole() {
    let dir = TempDir::new("static-whole");
    let out = dir.join("out");
    let st = cable(&["static", "paper-fixed", "--links", "4", "--out", arg(&out)]);
    expect_code(&st, 0, "cable static");
    assert_eq!(
        names(&out),
        [
            ".cable-output",
            "shape.csv",
            "shape.png",
            "static.json",
            "tensions.csv"
        ]
    );
    assert_eq!(manifest(&out)["kind"], "static");
    // Over the older output, the new one alone: no mix of old and new files.
    let modes = cable(&["modes", "paper-fixed", "--links", "4", "--out", arg(&out)]);
    expect_code(&modes, 0, "cable modes");
    assert_eq!(
        names(&out),
        [
            ".cable-output",
            "mode_nodes.csv",
            "mode_shapes.csv",
            "modes.csv"
        ]
    );
    assert_eq!(manifest(&out)["kind"], "modes");
    assert!(debris(&out).is_empty(), "{:?}", debris(&out));
    // And a user's file in it is kept.
    fs::write(out.join("mine.txt"), "mine").unwrap();
    let st = cable(&["static", "paper-fixed", "--links", "4", "--out", arg(&out)]);
    expect_code(&st, 2, "cable static over a user's file");
    assert!(text(&st.stderr).contains("`mine.txt`"));
    assert!(out.join("modes.csv").exists() && out.join("mine.txt").exists());
}

#[test]
fn plot_replaces_only_pictures_that_cable_drew() {
    let dir = TempDir::new("plot");
    let out = dir.join("out");
    expect_code(&short_run(&out), 0, "run");
    fs::write(out.join("frames.png"), "my own picture").unwrap();
    let plot = cable(&["plot", arg(&out), "--quiet"]);
    expect_code(&plot, 2, "plot over a user's frames.png");
    assert!(
        text(&plot.stderr).contains("`frames.png`"),
        "{}",
        text(&plot.stderr)
    );
    assert_eq!(fs::read(out.join("frames.png")).unwrap(), b"my own picture");
    assert!(!out.join("series.png").exists(), "nothing drawn");

    fs::remove_file(out.join("frames.png")).unwrap();
    expect_code(&cable(&["plot", arg(&out), "--quiet"]), 0, "plot");
    let listed = manifest(&out)["files"].clone();
    assert_eq!(
        listed,
        serde_json::json!([
            "animation.gif",
            "frames.csv",
            "frames.png",
            "run.json",
            "series.csv",
            "series.png",
            "viewer.html"
        ])
    );
    // Drawn again over its own pictures, and the output replaced whole by a rerun.
    expect_code(&cable(&["plot", arg(&out), "--quiet"]), 0, "plot again");
    expect_code(&short_run(&out), 0, "rerun over the pictures");
    assert_eq!(
        names(&out),
        [".cable-output", "frames.csv", "run.json", "series.csv"]
    );
    assert!(debris(&out).is_empty(), "{:?}", debris(&out));
}

/// The states file of the accel tests.
fn states(dir: &TempDir) -> PathBuf {
    let file = dir.join("states.csv");
    fs::write(&file, "y,th1,yd,thd1\n0,0.1,0,0\n").unwrap();
    file
}

fn accel_to(states: &Path, out: &Path) -> std::process::Output {
    cable(&[
        "accel",
        "--links",
        "1",
        "--end",
        "free",
        "--states",
        arg(states),
        "--out",
        arg(out),
    ])
}

#[cfg(unix)]
#[test]
fn accel_out_replaces_only_a_regular_file() {
    use std::os::unix::fs::FileTypeExt;
    let dir = TempDir::new("accel");
    let states = states(&dir);

    // A regular file is replaced.
    let out = dir.join("qdd.csv");
    fs::write(&out, "old").unwrap();
    expect_code(&accel_to(&states, &out), 0, "accel --out a file");
    assert!(fs::read_to_string(&out).unwrap().starts_with("ydd,thdd1\n"));

    // A directory, a symbolic link.
    let sub = dir.join("sub");
    fs::create_dir(&sub).unwrap();
    let run = accel_to(&states, &sub);
    expect_code(&run, 2, "accel --out a directory");
    assert!(
        text(&run.stderr).contains("is a directory"),
        "{}",
        text(&run.stderr)
    );
    assert!(sub.is_dir());
    let link = dir.join("link.csv");
    std::os::unix::fs::symlink(&out, &link).unwrap();
    let before = fs::read(&out).unwrap();
    let run = accel_to(&states, &link);
    expect_code(&run, 2, "accel --out a symbolic link");
    assert!(text(&run.stderr).contains("symbolic link"));
    assert!(
        fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert_eq!(fs::read(&out).unwrap(), before);

    // A character device (made here, like /dev/null, where mknod is allowed).
    let device = dir.join("null");
    let made = Command::new("mknod")
        .args([arg(&device), "c", "1", "3"])
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if made {
        let run = accel_to(&states, &device);
        expect_code(&run, 2, "accel --out a character device");
        assert!(text(&run.stderr).contains("character device"));
        let kind = fs::symlink_metadata(&device).unwrap().file_type();
        assert!(kind.is_char_device(), "the device is still a device");
    } else {
        eprintln!("note: mknod not allowed here; the device case is not tested");
    }
    let mut left = names(&dir.0);
    left.retain(|n| n.starts_with('.'));
    assert!(left.is_empty(), "{left:?}");
}

/// `cable run` of a scenario long enough to be interrupted, into `out`.
fn long_run(out: &Path) -> std::process::Child {
    Command::new(BIN)
        .args([
            "run",
            "paper-free",
            "--links",
            "30",
            "--duration",
            "100000",
            "--frame-dt",
            "1",
            "--out",
            arg(out),
            "--quiet",
            "--no-pictures",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Waits until `path` exists, at most 30 s.
fn wait_for(path: &Path) {
    let start = Instant::now();
    while !path.exists() {
        assert!(
            start.elapsed() < Duration::from_secs(30),
            "{} never appeared",
            path.display()
        );
        std::thread::sleep(Duration::from_millis(5));
    }
}

#[test]
fn a_signal_removes_what_was_being_written_and_exits_128_plus_its_number() {
    let dir = TempDir::new("signal");
    let out = dir.join("out");
    expect_code(&short_run(&out), 0, "the earlier output");
    let before = tree(&out);
    for (signal, exit) in [("INT", 130), ("TERM", 143), ("HUP", 129)] {
        let child = long_run(&out);
        let partial = dir.join(&format!(".out.partial-{}", child.id()));
        wait_for(&partial.join("frames.csv"));
        std::thread::sleep(Duration::from_millis(50));
        let kill = Command::new("kill")
            .args([&format!("-{signal}"), &child.id().to_string()])
            .status()
            .unwrap();
        assert!(kill.success());
        let done = child.wait_with_output().unwrap();
        expect_code(&done, exit, &format!("SIG{signal}"));
        let stderr = text(&done.stderr);
        let lines: Vec<&str> = stderr.lines().collect();
        assert_eq!(lines.len(), 1, "one line: {stderr}");
        assert!(
            lines[0].starts_with(&format!(
                "cable: interrupted by SIG{signal}; removed the unfinished"
            )) && lines[0].contains(".out.partial-"),
            "{stderr}"
        );
        assert!(!partial.exists());
        assert!(debris(&out).is_empty(), "SIG{signal}: {:?}", debris(&out));
        assert_eq!(names(&dir.0), ["out"]);
        assert_eq!(tree(&out), before, "the earlier output is untouched");
    }
}

/// Debris of a dead cable beside an output, a directory carrying cable's
/// manifest, is removed; a live process's is kept; and anything of such a
/// name that cable did not mark (a plain file, a folder of the user's, an
/// "old" folder that is no whole output) is left alone, with a note.
#[test]
fn stale_debris_of_a_dead_process_is_removed_and_a_live_ones_kept() {
    let dir = TempDir::new("stale");
    // A process that has exited: its id names no running process.
    let mut child = Command::new("true").spawn().unwrap();
    let dead = child.id();
    child.wait().unwrap();
    let live = std::process::id();
    // A manifest as cable writes it, from an output of its own.
    let first = dir.join("first");
    expect_code(&short_run(&first), 0, "a first run");
    let manifest = fs::read(first.join(".cable-output")).unwrap();

    let out = dir.join("out");
    let dead_partial = dir.join(&format!(".out.partial-{dead}"));
    let live_partial = dir.join(&format!(".out.partial-{live}"));
    for p in [&dead_partial, &live_partial] {
        fs::create_dir(p).unwrap();
        fs::write(p.join("frames.csv"), "t\n").unwrap();
        fs::write(p.join(".cable-output"), &manifest).unwrap();
    }
    // The user's, named alike.
    let users_dir = dir.join(&format!(".out.partial-{}", dead + 1_000_000));
    fs::create_dir(&users_dir).unwrap();
    fs::write(users_dir.join("thesis.tex"), "mine").unwrap();
    let users_file = dir.join(&format!(".out.partial-{}", dead + 1_000_001));
    fs::write(&users_file, "mine").unwrap();
    let users_old = dir.join(&format!(".out.old-{}", dead + 1_000_002));
    fs::create_dir(&users_old).unwrap();
    fs::write(users_old.join("thesis.tex"), "mine").unwrap();

    let run = short_run(&out);
    expect_code(&run, 0, "run beside stale debris");
    let said = text(&run.stderr);
    assert!(!dead_partial.exists(), "a dead process's debris is removed");
    assert!(
        live_partial.join("frames.csv").exists(),
        "a live one's is kept"
    );
    assert!(said.contains("left by an interrupted cable"), "{said}");
    assert_eq!(fs::read(users_dir.join("thesis.tex")).unwrap(), b"mine");
    assert_eq!(fs::read(&users_file).unwrap(), b"mine");
    assert_eq!(fs::read(users_old.join("thesis.tex")).unwrap(), b"mine");
    assert!(
        !out.join("thesis.tex").exists(),
        "the user's folder was put in place"
    );
    assert!(said.contains("did not mark it as its own"), "{said}");

    // A single file's debris is a marked directory too.
    let qdd = dir.join("qdd.csv");
    let dead_file = dir.join(&format!(".qdd.csv.partial-{dead}"));
    let live_file = dir.join(&format!(".qdd.csv.partial-{live}"));
    for p in [&dead_file, &live_file] {
        fs::create_dir(p).unwrap();
        fs::write(p.join("qdd.csv"), "ydd").unwrap();
        fs::write(p.join(".cable-output"), &manifest).unwrap();
    }
    let states = states(&dir);
    expect_code(&accel_to(&states, &qdd), 0, "accel beside stale debris");
    assert!(!dead_file.exists());
    assert!(live_file.exists());
    assert!(qdd.is_file());
    let debris: Vec<String> = fs::read_dir(&dir.0)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(".qdd.csv."))
        .collect();
    assert_eq!(
        debris,
        [format!(".qdd.csv.partial-{live}")],
        "accel left its own"
    );
}

/// `cable accel --out` naming its own `--states` file is refused: the
/// states would be lost.
#[test]
fn accel_refuses_to_write_over_its_states() {
    let dir = TempDir::new("accel-self");
    let states = states(&dir);
    let before = fs::read(&states).unwrap();
    let run = accel_to(&states, &states);
    expect_code(&run, 2, "accel over its states");
    assert!(text(&run.stderr).contains("--out names the --states file"));
    assert_eq!(fs::read(&states).unwrap(), before);
}

/// A scenario that blows up at t = 3 s: RK4 with a step far too large.
fn blow_up(dir: &TempDir) -> PathBuf {
    let init = cable(&["init", "paper-free"]);
    let toml: String = text(&init.stdout)
        .lines()
        .map(|l| {
            let key = l.split('=').next().unwrap_or("").trim();
            match key {
                "integrator" => "integrator = \"rk4\"".to_owned(),
                "dt" => "dt = 0.5".to_owned(),
                "frame_dt" => "frame_dt = 0.5".to_owned(),
                "links" => "links = 20".to_owned(),
                "duration" => "duration = 10.0".to_owned(),
                "pictures" => "pictures = false".to_owned(),
                _ => l.to_owned(),
            }
        })
        .map(|l| l + "\n")
        .collect();
    let file = dir.join("blow-up.toml");
    fs::write(&file, toml).unwrap();
    file
}

fn run_file(file: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec!["run", arg(file), "--out", arg(out), "--quiet"];
    args.extend(extra);
    cable(&args)
}

#[test]
fn a_blow_up_exits_3_and_keeps_its_frames_under_out_failed() {
    let dir = TempDir::new("blow-up");
    let file = blow_up(&dir);
    let out = dir.join("out");
    expect_code(&short_run(&out), 0, "a good earlier run");
    let good = tree(&out);

    let run = run_file(&file, &out, &[]);
    expect_code(&run, 3, "a run that blows up");
    let stderr = text(&run.stderr);
    assert!(
        stderr.contains("non-finite at t = 3") && stderr.contains("out.failed"),
        "{stderr}"
    );
    assert_eq!(tree(&out), good, "the good output is kept");
    let failed = dir.join("out.failed");
    assert_eq!(manifest(&failed)["complete"], false);
    let record: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(failed.join("run.json")).unwrap()).unwrap();
    assert_eq!(record["status"], "failed");
    assert_eq!(record["failure"]["t"], 3.0);
    assert!(
        record["failure"]["cause"]
            .as_str()
            .unwrap()
            .contains("non-finite")
    );
    assert_eq!(record["frames"], 6, "t = 0 to 2.5 s");
    assert_eq!(record["integrator"]["accepted_steps"], 6);
    assert_eq!(record["integrator"]["rhs_evaluations"], 24);
    let frames = fs::read_to_string(failed.join("frames.csv")).unwrap();
    assert_eq!(frames.lines().count(), 7);

    // A later failure replaces the earlier one.
    expect_code(&run_file(&file, &out, &[]), 3, "again");
    assert_eq!(names(&dir.0), ["blow-up.toml", "out", "out.failed"]);
    assert!(debris(&out).is_empty() && debris(&failed).is_empty());

    // It is drawn up to the frames that no picture can take: series.csv's
    // last row (t = 2.5 s) already holds the blow-up's energies (1e49 J).
    let series = fs::read_to_string(failed.join("series.csv")).unwrap();
    let last = series.lines().last().unwrap();
    assert!(last.starts_with("2.5,"), "{last}");
    assert!(
        last.split(',')
            .any(|v| v.parse::<f64>().unwrap().abs() > 1e12),
        "{last}"
    );
    let plot = cable(&["plot", arg(&failed)]);
    expect_code(&plot, 0, "plot of the failed run");
    let said = text(&plot.stderr);
    assert!(
        said.contains("the run failed: drawn up to t = 2 s"),
        "{said}"
    );
    assert!(said.contains("viewer.html (5 frames)"), "{said}");
    assert!(failed.join("frames.png").is_file());
}

#[test]
fn keep_partial_keeps_the_frames_in_place_but_never_over_a_complete_run() {
    let dir = TempDir::new("keep-partial");
    let file = blow_up(&dir);
    let out = dir.join("out");
    let run = run_file(&file, &out, &["--keep-partial"]);
    expect_code(&run, 3, "--keep-partial, nothing there");
    assert!(text(&run.stderr).contains("the frames up to then are in"));
    assert_eq!(manifest(&out)["complete"], false);
    assert!(!dir.join("out.failed").exists());
    // A partial output is replaced in place.
    expect_code(&run_file(&file, &out, &["--keep-partial"]), 3, "again");
    assert_eq!(names(&dir.0), ["blow-up.toml", "out"]);

    // A complete one is not.
    expect_code(&short_run(&out), 0, "a complete run");
    let good = tree(&out);
    let run = run_file(&file, &out, &["--keep-partial"]);
    expect_code(&run, 3, "--keep-partial over a complete run");
    let stderr = text(&run.stderr);
    assert!(
        stderr.contains("out.failed") && stderr.contains("holds a complete earlier run"),
        "{stderr}"
    );
    assert_eq!(tree(&out), good);
    assert_eq!(manifest(&dir.join("out.failed"))["complete"], false);
}

#[test]
fn the_help_documents_the_exit_codes() {
    // Whitespace collapsed: clap wraps the help to the terminal's width.
    let help = |args: &[&str]| {
        let out = cable(args);
        assert_eq!(code(&out), Some(0), "{args:?}");
        text(&out.stdout)
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ")
    };
    let main = help(&["--help"]);
    let run = help(&["run", "--help"]);
    for help in [&main, &run] {
        for needle in ["3 the", "130, 143, 129", "1 the output cannot be written"] {
            assert!(help.contains(needle), "{needle}: {help}");
        }
    }
    assert!(run.contains("--keep-partial") && run.contains("DIR.failed"));
    for command in ["static", "modes", "plot", "accel"] {
        let help = help(&[command, "--help"]);
        assert!(help.contains("130, 143, 129"), "{command}: {help}");
    }
}

#[cfg(target_os = "linux")]
/// Waits until process `pid` catches signal `number` (Linux: `SigCgt` in
/// /proc/PID/status), at most 30 s.
fn wait_until_caught(pid: u32, number: u32) {
    let start = Instant::now();
    loop {
        let status = fs::read_to_string(format!("/proc/{pid}/status")).unwrap_or_default();
        let caught = status
            .lines()
            .find_map(|l| l.strip_prefix("SigCgt:"))
            .and_then(|mask| u64::from_str_radix(mask.trim(), 16).ok())
            .is_some_and(|mask| mask & (1 << (number - 1)) != 0);
        if caught {
            return;
        }
        assert!(
            start.elapsed() < Duration::from_secs(30),
            "signal {number} never caught"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
}

#[cfg(target_os = "linux")]
#[test]
fn a_signal_before_anything_is_written_says_so_and_exits_130() {
    // `accel` waiting for its states on stdin: nothing written aside yet.
    let mut child = Command::new(BIN)
        .args(["accel", "--links", "1", "--end", "free", "--states", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_until_caught(child.id(), 2);
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let stdin = child.stdin.take();
    let done = child.wait_with_output().unwrap();
    drop(stdin);
    expect_code(&done, 130, "accel interrupted");
    assert_eq!(
        text(&done.stderr),
        "cable: interrupted by SIGINT; nothing was left behind\n"
    );
    assert!(done.stdout.is_empty());
}

/// A target whose name nearly fills the 255 bytes a file name may have is
/// written aside all the same (its sibling's name is cut to fit).
#[test]
fn an_output_with_a_name_of_250_bytes_is_written() {
    let dir = TempDir::new("long-name");
    let out = dir.join(&"n".repeat(250));
    let run = short_run(&out);
    expect_code(&run, 0, "a run into a 250-byte name");
    assert!(out.join("frames.csv").is_file());
    assert_eq!(names(&dir.0), ["n".repeat(250)], "nothing left beside it");
    expect_code(&short_run(&out), 0, "and again, over it");
}

/// An output path through a file is a mistake in the path: exit 2, the
/// file named, nothing written, for a directory output and a file output.
#[test]
fn an_output_path_through_a_file_is_bad_usage() {
    let dir = TempDir::new("through-a-file");
    let file = dir.join("afile");
    fs::write(&file, "mine").unwrap();
    let run = short_run(&file.join("sub"));
    expect_code(&run, 2, "run --out afile/sub");
    assert!(text(&run.stderr).contains("which is a file, not a directory"));
    let states = states(&dir);
    let accel = accel_to(&states, &file.join("q.csv"));
    expect_code(&accel, 2, "accel --out afile/q.csv");
    assert_eq!(fs::read(&file).unwrap(), b"mine");
    assert_eq!(names(&dir.0), ["afile", "states.csv"]);
}

/// A blow-up never replaces a complete run that sits at `OUT.failed` (an
/// output the user named so): its frames are not kept, and it says so.
#[test]
fn a_blow_up_keeps_a_complete_run_named_out_failed() {
    let dir = TempDir::new("failed-complete");
    let file = blow_up(&dir);
    let out = dir.join("out");
    let failed = dir.join("out.failed");
    expect_code(&short_run(&failed), 0, "a complete run named out.failed");
    let before = tree(&failed);
    let run = run_file(&file, &out, &[]);
    expect_code(&run, 3, "a run that blows up");
    let said = text(&run.stderr);
    assert!(
        said.contains("not kept") && said.contains("holds a complete run"),
        "{said}"
    );
    assert_eq!(tree(&failed), before, "the complete run is untouched");
    assert_eq!(names(&dir.0), ["blow-up.toml", "out.failed"]);
}
