//! `cable sweep` end to end: shards that add up to the whole, invalid and
//! blown-up cases reported without stopping the rest, the summary's
//! extremes against the kept cases' own files, and usage errors before
//! anything runs.

use crate::common;

use std::fs;
use std::path::{Path, PathBuf};

use cable_cli::sweep::{Base, run_case};
use common::{TempDir, arg, cable, expect_code, names, text};

/// A short run of `preset`: 10 links, 2 s in frames of 0.05 s, and `edits`.
fn base(dir: &TempDir, preset: &str, edits: &[(&str, &str)]) -> PathBuf {
    let init = cable(&["init", preset]);
    let mut edits: Vec<(&str, &str)> = edits.to_vec();
    edits.extend([
        ("links", "10"),
        ("duration", "2.0"),
        ("frame_dt", "0.05"),
        ("pictures", "false"),
    ]);
    let toml: String = text(&init.stdout)
        .lines()
        .map(|l| {
            let key = l.split('=').next().unwrap_or("").trim();
            match edits.iter().find(|(k, _)| *k == key) {
                Some((k, v)) if !l.trim_start().starts_with('#') => format!("{k} = {v}\n"),
                _ => format!("{l}\n"),
            }
        })
        .collect();
    let file = dir.join("base.toml");
    fs::write(&file, toml).unwrap();
    file
}

/// A CSV file's rows as fields (no field here holds a quoted comma but `error`, the last).
fn rows(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    let n = header.len();
    let rows = lines
        .map(|l| {
            let mut f: Vec<String> = l.splitn(n, ',').map(str::to_owned).collect();
            f.resize(n, String::new());
            f
        })
        .collect();
    (header, rows)
}

/// The rows without their wall time.
fn without_wall_time(header: &[String], rows: &[Vec<String>]) -> Vec<Vec<String>> {
    let w = header.iter().position(|h| h == "wall_time_s").unwrap();
    rows.iter()
        .map(|r| {
            let mut r = r.clone();
            r.remove(w);
            r
        })
        .collect()
}

fn column<'a>(header: &[String], row: &'a [String], name: &str) -> &'a str {
    &row[header.iter().position(|h| h == name).unwrap()]
}

const SETS: [&str; 4] = ["--set", "end.mass=20,60", "--set", "joints.damping=1..3"];

#[test]
fn the_shards_add_up_to_the_whole_summary() {
    let dir = TempDir::new("shards");
    let file = base(&dir, "paper-free", &[]);
    let whole = dir.join("whole");
    let mut args = vec![
        "sweep",
        arg(&file),
        "--out",
        arg(&whole),
        "-q",
        "--jobs",
        "2",
    ];
    args.extend(SETS);
    expect_code(&cable(&args), 0, "the whole sweep");
    let (header, all) = rows(&whole.join("summary.csv"));
    assert_eq!(
        header[..3],
        ["case", "end.mass", "joints.damping"].map(String::from)
    );
    assert_eq!(all.len(), 6);
    assert!(
        all.iter()
            .all(|r| column(&header, r, "status") == "completed")
    );
    // The cases differ: the product is really run.
    let tops: std::collections::BTreeSet<&str> = all
        .iter()
        .map(|r| column(&header, r, "max_top_tension"))
        .collect();
    assert_eq!(tops.len(), 6, "{all:?}");

    let shards = dir.join("shards");
    let mut union = Vec::new();
    for i in 0..3 {
        let shard = format!("{i}/3");
        let mut args = vec![
            "sweep",
            arg(&file),
            "--out",
            arg(&shards),
            "-q",
            "--jobs",
            "1",
        ];
        args.extend(["--shard", &shard]);
        args.extend(SETS);
        expect_code(&cable(&args), 0, "a shard");
        let (h, r) = rows(&shards.join(format!("summary-{i}-of-3.csv")));
        assert_eq!(h, header, "the same header in every shard");
        assert_eq!(r.len(), 2);
        union.extend(r);
    }
    union.sort_by_key(|r| r[0].parse::<usize>().unwrap());
    assert_eq!(
        without_wall_time(&header, &union),
        without_wall_time(&header, &all)
    );

    // The library's case is the command's row.
    let base = Base::load(arg(&file)).unwrap();
    let settings = [
        ("end.mass".to_string(), "60".to_string()),
        ("joints.damping".to_string(), "2".to_string()),
    ];
    let row = run_case(&base, 4, &settings, None);
    let mut fields = row.fields();
    fields.remove(header.iter().position(|h| h == "wall_time_s").unwrap());
    assert_eq!(fields, without_wall_time(&header, &all)[4]);
}

#[test]
fn an_invalid_case_is_a_row_and_the_rest_run() {
    let dir = TempDir::new("invalid");
    let file = base(&dir, "paper-free", &[]);
    let out = dir.join("out");
    let run = cable(&[
        "sweep",
        arg(&file),
        "--out",
        arg(&out),
        "-q",
        "--set",
        "end.mass=20,-5,60",
    ]);
    expect_code(&run, 4, "a sweep with an invalid case");
    assert!(
        text(&run.stderr).contains("1 invalid of 3 cases"),
        "{}",
        text(&run.stderr)
    );
    let (header, all) = rows(&out.join("summary.csv"));
    let status: Vec<&str> = all.iter().map(|r| column(&header, r, "status")).collect();
    assert_eq!(status, ["completed", "invalid", "completed"]);
    let error = column(&header, &all[1], "error");
    assert!(error.contains("end.mass"), "{error}");
    assert!(error.contains("end.mass=-5"), "the case named: {error}");
    assert_eq!(column(&header, &all[1], "max_top_tension"), "");
    assert_eq!(column(&header, &all[0], "error"), "");
    assert_eq!(column(&header, &all[2], "t_end"), "2");
}

#[test]
fn a_blown_up_case_is_a_row_with_its_cause() {
    let dir = TempDir::new("blow-up");
    let file = base(
        &dir,
        "paper-free",
        &[
            ("integrator", "\"rk4\""),
            ("frame_dt", "0.5"),
            ("duration", "10.0"),
            ("links", "20"),
        ],
    );
    let out = dir.join("out");
    let run = cable(&[
        "sweep",
        arg(&file),
        "--out",
        arg(&out),
        "-q",
        "--keep",
        "--set",
        "simulation.dt=0.005,0.5",
    ]);
    expect_code(&run, 4, "a sweep with a blow-up");
    let (header, all) = rows(&out.join("summary.csv"));
    assert_eq!(column(&header, &all[0], "status"), "completed");
    assert_eq!(column(&header, &all[1], "status"), "failed");
    let error = column(&header, &all[1], "error");
    assert!(error.contains("blew up"), "{error}");
    // Its frames up to the blow-up are kept, marked incomplete.
    let manifest = fs::read_to_string(out.join("cases/1/.cable-output")).unwrap();
    assert!(manifest.contains("\"complete\": false"), "{manifest}");
    let json = fs::read_to_string(out.join("cases/1/run.json")).unwrap();
    assert!(json.contains("\"status\": \"failed\""));
}

/// The largest of a CSV column.
fn max_of(path: &Path, name: &str) -> f64 {
    let (header, rows) = rows(path);
    let j = header.iter().position(|h| h == name).unwrap();
    rows.iter()
        .map(|r| r[j].parse::<f64>().unwrap())
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn the_summary_is_the_extremes_of_the_kept_files() {
    let dir = TempDir::new("keep");
    let harmonic = "{ kind = \"harmonic\", amplitude = 1e4, omega = 0.6, phase = 0.0 }";
    let file = base(&dir, "paper-fixed", &[("forcing", harmonic)]);
    let out = dir.join("out");
    let run = cable(&[
        "sweep",
        arg(&file),
        "--out",
        arg(&out),
        "-q",
        "--keep",
        "--set",
        "joints.stiffness=50.0..150:50",
    ]);
    expect_code(&run, 0, "a kept sweep");
    let (header, all) = rows(&out.join("summary.csv"));
    assert_eq!(all.len(), 3);
    for row in &all {
        let case = out.join("cases").join(&row[0]);
        let series = case.join("series.csv");
        let summary = |name| column(&header, row, name).parse::<f64>().unwrap();
        assert_eq!(summary("max_top_tension"), max_of(&series, "top_tension"));
        let neg = |p: &Path, n| {
            let (h, r) = rows(p);
            let j = h.iter().position(|c| c == n).unwrap();
            r.iter()
                .map(|r| r[j].parse::<f64>().unwrap())
                .fold(f64::INFINITY, f64::min)
        };
        assert_eq!(summary("min_top_tension"), neg(&series, "top_tension"));
        assert_eq!(
            summary("max_anchor_tension"),
            max_of(&series, "anchor_tension")
        );
        // The tip's excursion from frames.csv's last node.
        let (h, frames) = rows(&case.join("frames.csv"));
        let n = (h.len() - 1) / 2 - 1;
        let tip = |r: &Vec<String>| {
            let x: f64 = r[1 + 2 * n].parse().unwrap();
            let z: f64 = r[2 + 2 * n].parse().unwrap();
            (x, z)
        };
        let (x0, z0) = tip(&frames[0]);
        let excursion = frames
            .iter()
            .map(|r| {
                let (x, z) = tip(r);
                ((x - x0).powi(2) + (z - z0).powi(2)).sqrt()
            })
            .fold(0.0, f64::max);
        let summary_excursion = summary("max_tip_excursion");
        assert!(
            (summary_excursion - excursion).abs() <= 1e-12 * excursion.max(1.0),
            "{summary_excursion} vs {excursion}"
        );
        assert_eq!(column(&header, row, "frames"), frames.len().to_string());
    }
    assert_eq!(column(&header, &all[2], "joints.stiffness"), "150.0");
}

#[test]
fn an_unknown_key_is_a_usage_error_before_anything_runs() {
    let dir = TempDir::new("usage");
    let file = base(&dir, "paper-free", &[]);
    let out = dir.join("out");
    for (set, says) in [
        ("cable.lenght=100", "unknown field `lenght`"),
        ("cable.links.x=1", "`cable.links` is a value"),
        ("cable.links=", "an empty value"),
        ("joints.damping=3..1", "empty"),
    ] {
        let run = cable(&["sweep", arg(&file), "--out", arg(&out), "--set", set]);
        expect_code(&run, 2, set);
        assert!(
            text(&run.stderr).contains(says),
            "{set}: {}",
            text(&run.stderr)
        );
        assert!(!out.exists(), "{set}: nothing written");
    }
    let run = cable(&["sweep", arg(&file), "--shard", "3/3", "--set", "end.mass=1"]);
    expect_code(&run, 2, "a shard past the count");
    // A directory that is not a sweep's is not written into.
    fs::create_dir_all(&out).unwrap();
    fs::write(out.join("thesis.tex"), "mine").unwrap();
    let run = cable(&[
        "sweep",
        arg(&file),
        "--out",
        arg(&out),
        "--set",
        "end.mass=20",
    ]);
    expect_code(&run, 2, "a foreign directory");
    assert_eq!(fs::read_dir(&out).unwrap().count(), 1);
}

#[test]
fn a_rerun_leaves_only_this_sweep_s_cases() {
    let dir = TempDir::new("rerun");
    let file = base(&dir, "paper-free", &[]);
    let out = dir.join("out");
    let sweep = |sets: &[&str], keep: bool| {
        let mut args = vec!["sweep", arg(&file), "--out", arg(&out), "-q"];
        for set in sets {
            args.extend(["--set", set]);
        }
        if keep {
            args.push("--keep");
        }
        cable(&args)
    };
    let first = sweep(&["end.mass=20,40,60"], true);
    expect_code(&first, 0, "three cases kept");
    assert_eq!(names(&out.join("cases")), ["0", "1", "2"]);
    // Something of the user's in cases/, which is never cable's to remove.
    fs::create_dir_all(out.join("cases").join("7")).unwrap();
    fs::write(out.join("cases").join("7").join("notes.txt"), "mine").unwrap();
    fs::write(out.join("cases").join("README"), "mine too").unwrap();

    let second = sweep(&["end.mass=30"], true);
    expect_code(&second, 0, "one case kept");
    assert_eq!(names(&out.join("cases")), ["0", "7", "README"]);
    let record: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("cases/0/run.json")).unwrap()).unwrap();
    assert_eq!(record["scenario"]["end"]["mass"].as_f64(), Some(30.0));
    let stderr = text(&second.stderr);
    assert!(
        stderr.contains("cases/7"),
        "the foreign case is named: {stderr}"
    );
    assert_eq!(
        fs::read_to_string(out.join("cases/7/notes.txt")).unwrap(),
        "mine"
    );
    let (_, rows_) = rows(&out.join("summary.csv"));
    assert_eq!(rows_.len(), 1);

    // Without --keep no case of this sweep is kept: cable's go, the user's stay.
    let third = sweep(&["end.mass=30"], false);
    expect_code(&third, 0, "no cases kept");
    assert_eq!(names(&out.join("cases")), ["7", "README"]);
    fs::remove_dir_all(out.join("cases/7")).unwrap();
    fs::remove_file(out.join("cases/README")).unwrap();
    let fourth = sweep(&["end.mass=30"], false);
    expect_code(&fourth, 0, "no cases kept");
    assert_eq!(names(&out), [".cable-sweep", "summary.csv"]);
}

#[test]
fn a_stepped_range_over_an_integer_key_gives_integers() {
    let dir = TempDir::new("integer-range");
    let file = base(&dir, "paper-free", &[]);
    let out = dir.join("out");
    let sweep = |out: &Path, set: &str, quiet: bool| {
        let mut args = vec!["sweep", arg(&file), "--out", arg(out), "--set", set];
        if quiet {
            args.push("-q");
        }
        cable(&args)
    };
    expect_code(
        &sweep(&out, "cable.links=4..8:2", true),
        0,
        "cable.links=4..8:2",
    );
    let (header, all) = rows(&out.join("summary.csv"));
    let links: Vec<&str> = all
        .iter()
        .map(|r| column(&header, r, "cable.links"))
        .collect();
    assert_eq!(links, ["4", "6", "8"]);
    assert!(
        all.iter()
            .all(|r| column(&header, r, "status") == "completed")
    );
    // A float key keeps its floats.
    expect_code(
        &sweep(&out, "end.mass=20..40:10", true),
        0,
        "end.mass=20..40:10",
    );
    let (header, all) = rows(&out.join("summary.csv"));
    let mass: Vec<&str> = all.iter().map(|r| column(&header, r, "end.mass")).collect();
    assert_eq!(mass, ["20.0", "30.0", "40.0"]);
    // A step that is not whole is refused before anything runs.
    let other = dir.join("other");
    let run = sweep(&other, "cable.links=4..8:1.5", false);
    expect_code(&run, 2, "cable.links=4..8:1.5");
    let stderr = text(&run.stderr);
    assert!(stderr.contains("--set cable.links"), "{stderr}");
    assert!(
        stderr.contains("whole numbers") && stderr.contains("5.5"),
        "{stderr}"
    );
    assert!(!other.exists(), "nothing written");
}

#[test]
fn progress_lines_agree_with_their_counts() {
    let dir = TempDir::new("progress");
    let file = base(&dir, "paper-free", &[]);
    let out = dir.join("out");
    // Not quiet, and stderr is not a terminal: plain lines.
    let run = cable(&[
        "sweep",
        arg(&file),
        "--out",
        arg(&out),
        "-j",
        "1",
        "--set",
        "end.mass=20,40,60",
    ]);
    expect_code(&run, 0, "a sweep of 3");
    let stderr = text(&run.stderr);
    let lines: Vec<&str> = stderr
        .lines()
        .filter(|l| l.contains(" cases done ("))
        .collect();
    // One line per case here: each is past a tenth.
    assert_eq!(
        lines,
        [
            "1 of 3 cases done (33%)",
            "2 of 3 cases done (66%)",
            "3 of 3 cases done (100%)"
        ]
    );
}

/// An array is one value: `--set seabed.slope=[0.0,0.0],[0.0002,0.0]` is
/// two cases, not four strings that made every case invalid. The summary
/// quotes each array (it holds commas). The tilted bed (4 cm higher at the
/// anchor, 200 m out, so that the grounded links start up to 4 cm in it)
/// loads the anchor differently.
#[test]
fn an_array_value_is_one_case() {
    let dir = TempDir::new("array-values");
    let init = cable(&["init", "mooring-seabed"]);
    let toml = text(&init.stdout)
        .replace("duration = 60.0", "duration = 0.2")
        .replace("pictures = true", "pictures = false");
    let file = dir.join("base.toml");
    fs::write(&file, toml).unwrap();
    let out = dir.join("out");
    let run = cable(&[
        "sweep",
        arg(&file),
        "--out",
        arg(&out),
        "--set",
        "seabed.slope=[0.0,0.0],[0.0002,0.0]",
        "-q",
    ]);
    expect_code(&run, 0, "sweep over slopes");
    let summary = fs::read_to_string(out.join("summary.csv")).unwrap();
    let lines: Vec<&str> = summary.lines().collect();
    assert_eq!(lines.len(), 3, "{summary}");
    assert!(
        lines[1].starts_with("0,\"[0.0,0.0]\",completed,")
            && lines[2].starts_with("1,\"[0.0002,0.0]\",completed,"),
        "{summary}"
    );
    let anchor = |line: &str| -> f64 {
        let header: Vec<&str> = lines[0].split(',').collect();
        let k = header
            .iter()
            .position(|h| *h == "max_anchor_tension")
            .unwrap();
        // The slope's own comma sits inside the quotes: one field more.
        line.split(',').nth(k + 1).unwrap().parse().unwrap()
    };
    let (flat, tilted) = (anchor(lines[1]), anchor(lines[2]));
    assert!((tilted - flat).abs() > 1.0, "{flat} N against {tilted} N");
}

/// A base that no case can mend is a usage error before anything runs
/// (exit 2, its file, line and field named, nothing written), as `sweep
/// --help` promises; it was a summary of invalid rows and exit 4. A problem
/// that the swept key mends leaves the sweep to run.
#[test]
fn a_base_no_case_mends_is_a_usage_error() {
    let dir = TempDir::new("bad-base");
    let file = base(&dir, "paper-free", &[("gamma", "-1.0")]);
    let out = dir.join("out");
    let run = cable(&[
        "sweep",
        arg(&file),
        "--out",
        arg(&out),
        "--set",
        "end.mass=20,60",
    ]);
    expect_code(&run, 2, "a negative drag gamma, the end's mass swept");
    let stderr = text(&run.stderr);
    assert!(
        stderr.contains("base.toml:") && stderr.contains("`drag.gamma`"),
        "{stderr}"
    );
    assert!(!out.exists(), "nothing written");
    let mended = cable(&[
        "sweep",
        arg(&file),
        "--out",
        arg(&out),
        "--set",
        "drag.gamma=100.0,200.0",
        "-q",
    ]);
    expect_code(&mended, 0, "gamma swept");
}

/// A key beside the table it is in (`end.mass` with `end = {…}`) is refused
/// before anything runs: one overwrote the other, and each row was labelled
/// with a mass that did not run.
#[test]
fn a_key_beside_its_own_table_is_a_usage_error() {
    let dir = TempDir::new("overlapping-keys");
    let out = dir.join("out");
    let run = cable(&[
        "sweep",
        "paper-free",
        "--out",
        arg(&out),
        "--set",
        "end.mass=1",
        "--set",
        "end={kind=\"free\",mass=5.0}",
    ]);
    expect_code(&run, 2, "end.mass beside end");
    let stderr = text(&run.stderr);
    assert!(
        stderr.contains("--set end: it overlaps --set end.mass"),
        "{stderr}"
    );
    assert!(!out.exists(), "nothing written");
}

/// `cable sweep` of paper-free (4 links, 0.1 s) over three end masses into
/// `out`, as the shard given if one is.
fn three_masses(out: &Path, shard: Option<&str>) -> std::process::Output {
    let mut args = vec![
        "sweep",
        "paper-free",
        "--set",
        "cable.links=4",
        "--set",
        "simulation.duration=0.1",
        "--set",
        "end.mass=1..3",
        "--out",
        arg(out),
        "-q",
    ];
    if let Some(s) = shard {
        args.extend(["--shard", s]);
    }
    cable(&args)
}

/// `--shard 0/1`, a job array of one task, writes `summary-0-of-1.csv` as
/// `--help` says, so the README's merge of `summary-*-of-N.csv` finds it.
#[test]
fn a_single_shard_names_its_summary_as_a_shard() {
    let dir = TempDir::new("one-shard");
    let out = dir.join("out");
    expect_code(&three_masses(&out, Some("0/1")), 0, "one shard of one");
    let summary = fs::read_to_string(out.join("summary-0-of-1.csv")).unwrap();
    assert_eq!(summary.lines().count(), 4, "{summary}");
    assert!(!out.join("summary.csv").exists());
}

/// The whole sweep into the directory of an earlier sharded one leaves no
/// shard's summary beside its `summary.csv` (a merge of the directory read
/// them as this sweep's). Shards that follow leave `summary.csv`, which the
/// README's merge writes there, not cable.
#[test]
fn an_earlier_layout_s_summaries_are_removed() {
    let dir = TempDir::new("stale-summaries");
    let out = dir.join("out");
    let sweep = |shard: Option<&str>| {
        expect_code(&three_masses(&out, shard), 0, &format!("shard {shard:?}"));
        let mut listed = names(&out);
        listed.retain(|n| n.starts_with("summary"));
        listed
    };
    assert_eq!(sweep(Some("0/2")), ["summary-0-of-2.csv"]);
    assert_eq!(
        sweep(Some("1/2")),
        ["summary-0-of-2.csv", "summary-1-of-2.csv"]
    );
    assert_eq!(sweep(None), ["summary.csv"]);
    assert_eq!(sweep(Some("2/3")), ["summary-2-of-3.csv", "summary.csv"]);
}
