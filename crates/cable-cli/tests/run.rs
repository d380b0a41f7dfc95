//! `cable run`, `check`, `presets` and `init` end to end: bad scenario files
//! and overrides rejected with file, line and field and nothing written,
//! whole-directory reruns, determinism, and the content of the outputs.

use std::collections::BTreeMap;
use std::fs;
use std::path::Path;

use crate::common;
use common::{
    TempDir, arg, cable, cable_to_closed_pipe, cable_to_full, expect_code, expect_stdout_error,
    names, text,
};

impl TempDir {
    /// The names in the directory, sorted.
    fn names(&self) -> Vec<String> {
        names(&self.0)
    }
}

/// Every file of a directory (not recursive), by name.
fn contents(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    names(dir)
        .into_iter()
        .map(|n| {
            let bytes = fs::read(dir.join(&n)).unwrap();
            (n, bytes)
        })
        .collect()
}

/// Asserts that nothing `run` stages or swaps (`.NAME.partial-*`,
/// `.NAME.old-*`) is left beside `out`.
fn assert_no_siblings(out: &Path) {
    let name = out.file_name().unwrap().to_string_lossy().into_owned();
    let prefix = format!(".{name}.");
    let left: Vec<String> = names(out.parent().unwrap())
        .into_iter()
        .filter(|n| n.starts_with(&prefix))
        .collect();
    assert!(left.is_empty(), "left beside {}: {left:?}", out.display());
}

/// `cable init paper-free`.
fn paper_free() -> String {
    let out = cable(&["init", "paper-free"]);
    expect_code(&out, 0, "cable init paper-free");
    text(&out.stdout)
}

/// The 1-based line of `key = …` inside `[table]` (`""` for the top level).
fn line_of(toml: &str, table: &str, key: &str) -> usize {
    let mut current = String::new();
    for (i, line) in toml.lines().enumerate() {
        let trimmed = line.trim();
        if let Some(header) = trimmed.strip_prefix('[') {
            current = header.trim_end_matches(']').trim().to_string();
        } else if current == table
            && trimmed
                .split_once('=')
                .is_some_and(|(k, _)| k.trim() == key)
        {
            return i + 1;
        }
    }
    panic!("no `{key}` in [{table}] of\n{toml}");
}

/// The 1-based line of the header `[table]`.
fn header_line(toml: &str, table: &str) -> usize {
    let header = format!("[{table}]");
    toml.lines()
        .position(|l| l.trim() == header)
        .unwrap_or_else(|| panic!("no {header}"))
        + 1
}

/// `toml` with its 1-based line `line` replaced by `new`.
fn replace_line(toml: &str, line: usize, new: &str) -> String {
    let mut lines: Vec<&str> = toml.lines().collect();
    lines[line - 1] = new;
    lines.join("\n") + "\n"
}

/// `toml` with `new` inserted as its 1-based line `line`.
fn insert_line(toml: &str, line: usize, new: &str) -> String {
    let mut lines: Vec<&str> = toml.lines().collect();
    lines.insert(line - 1, new);
    lines.join("\n") + "\n"
}

/// `cable init paper-free` with `key` of `[table]` set by the line `new`;
/// returns the file and the edited line's number.
fn with_line(table: &str, key: &str, new: &str) -> (String, usize) {
    let base = paper_free();
    let line = line_of(&base, table, key);
    let edited = replace_line(&base, line, new);
    assert_eq!(edited.lines().nth(line - 1), Some(new));
    (edited, line)
}

/// Writes `toml` as a scenario file, then checks that `run` and `check`
/// reject it with exit code 2, an error naming the file, `line` and `field`
/// and saying `says`, and that `run` writes nothing. Returns the message.
fn assert_rejected(tag: &str, toml: &str, line: usize, field: &str, says: &str) -> String {
    let dir = TempDir::new(tag);
    let file = dir.join("bad.toml");
    fs::write(&file, toml).unwrap();
    let out = dir.join("out");
    let run = cable(&["run", arg(&file), "--out", arg(&out), "--quiet"]);
    expect_code(&run, 2, &format!("cable run on {tag}"));
    let stderr = text(&run.stderr);
    let at = format!("{}:{line}: `{field}`: ", file.display());
    assert!(stderr.contains(&at), "{tag}: wanted `{at}` in\n{stderr}");
    assert!(stderr.contains(says), "{tag}: wanted `{says}` in\n{stderr}");
    assert_eq!(
        stderr.matches(&file.display().to_string()).count(),
        1,
        "{tag}: the message is said once:\n{stderr}"
    );
    assert!(
        run.stdout.is_empty(),
        "{tag}: stdout {:?}",
        text(&run.stdout)
    );
    assert!(!out.exists(), "{tag}: {} was written", out.display());
    assert_no_siblings(&out);
    assert_eq!(dir.names(), ["bad.toml"], "{tag}: only the input is left");

    let check = cable(&["check", arg(&file)]);
    expect_code(&check, 2, &format!("cable check on {tag}"));
    assert_eq!(text(&check.stderr), stderr, "{tag}: check and run agree");
    assert!(check.stdout.is_empty());
    stderr.trim_end().to_string()
}

#[test]
fn malformed_toml_is_rejected_at_its_line() {
    let (toml, line) = with_line("cable", "links", "links = = 3");
    assert_rejected("malformed", &toml, line, "cable.links", "extra `=`");
}

#[test]
fn an_unknown_key_is_rejected_at_its_line() {
    let base = paper_free();
    let line = header_line(&base, "cable") + 1;
    let toml = insert_line(&base, line, r#"colour = "red""#);
    assert_rejected(
        "unknown",
        &toml,
        line,
        "cable.colour",
        "unknown field `colour`, expected one of `length`, `links`, `radius`, `density`",
    );
}

#[test]
fn a_wrong_type_is_rejected_at_its_line() {
    let (toml, line) = with_line("cable", "links", r#"links = "sixty""#);
    assert_rejected(
        "type",
        &toml,
        line,
        "cable.links",
        r#"invalid type: string "sixty", expected usize"#,
    );
}

#[test]
fn a_negative_length_is_rejected_at_its_line() {
    let (toml, line) = with_line("cable", "length", "length = -240.0");
    assert_rejected(
        "length",
        &toml,
        line,
        "cable.length",
        "must be positive and finite, got -240",
    );
}

#[test]
fn zero_links_are_rejected_at_their_line() {
    let (toml, line) = with_line("cable", "links", "links = 0");
    assert_rejected(
        "links",
        &toml,
        line,
        "cable.links",
        "must be at least 1, got 0",
    );
}

#[test]
fn a_zero_frame_interval_is_rejected_at_its_line() {
    let (toml, line) = with_line("simulation", "frame_dt", "frame_dt = 0.0");
    assert_rejected(
        "frame-dt-zero",
        &toml,
        line,
        "simulation.frame_dt",
        "must be positive and finite, got 0",
    );
}

#[test]
fn a_negative_frame_interval_is_rejected_at_its_line() {
    let (toml, line) = with_line("simulation", "frame_dt", "frame_dt = -1");
    assert_rejected(
        "frame-dt-negative",
        &toml,
        line,
        "simulation.frame_dt",
        "must be positive and finite, got -1",
    );
}

#[test]
fn a_nan_is_rejected_at_its_line() {
    let (toml, line) = with_line("cable", "radius", "radius = nan");
    assert_rejected(
        "nan",
        &toml,
        line,
        "cable.radius",
        "must be positive and finite, got NaN",
    );
}

#[test]
fn a_wrong_field_of_the_end_is_rejected_at_its_own_line() {
    // `[end]` is tagged by `kind`; its fields still point at their own lines.
    let (toml, line) = with_line("end", "mass", r#"mass = "heavy""#);
    assert_rejected(
        "end-mass",
        &toml,
        line,
        "end.mass",
        r#"invalid type: string "heavy", expected f64"#,
    );
    let base = paper_free();
    let missing = replace_line(&base, line_of(&base, "end", "mass"), "");
    assert_rejected(
        "end-missing",
        &missing,
        header_line(&base, "end"),
        "end.mass",
        "missing field `mass`",
    );
}

/// The integrator's settings it does not use may be left out: DOPRI5
/// needs no `dt`, and RK4 no tolerances (their defaults, 1e-4 s and 1e-7).
#[test]
fn settings_the_integrator_does_not_use_may_be_left_out() {
    let dir = TempDir::new("unused");
    for (integrator, drop) in [("dopri5", "dt "), ("rk4", "rtol "), ("rk4", "atol ")] {
        let base = paper_free().replace(
            "integrator = \"dopri5\"",
            &format!("integrator = \"{integrator}\""),
        );
        let without: String = base
            .lines()
            .filter(|l| !l.starts_with(drop))
            .map(|l| format!("{l}\n"))
            .collect();
        assert_ne!(without, base, "no `{drop}` line to drop");
        let file = dir.join(&format!("{integrator}-{}.toml", drop.trim()));
        fs::write(&file, without).unwrap();
        let out = cable(&["check", arg(&file)]);
        expect_code(&out, 0, &format!("{integrator} without {drop}"));
    }
}

#[test]
fn the_good_file_checks() {
    let dir = TempDir::new("good");
    let file = dir.join("good.toml");
    fs::write(&file, paper_free()).unwrap();
    let out = cable(&["check", arg(&file)]);
    expect_code(&out, 0, "cable check on the init output");
    let stdout = text(&out.stdout);
    assert!(
        stdout.starts_with(&format!("{}: ok: `paper-free`, 60 links", file.display())),
        "{stdout}"
    );
    assert!(out.stderr.is_empty(), "{}", text(&out.stderr));
}

#[test]
fn bad_overrides_are_rejected_naming_the_field() {
    let dir = TempDir::new("overrides");
    let out = dir.join("out");
    for (flag, value, field, says) in [
        ("--links", "0", "cable.links", "must be at least 1, got 0"),
        (
            "--frame-dt",
            "-1",
            "simulation.frame_dt",
            "must be positive and finite, got -1",
        ),
        (
            "--frame-dt",
            "0",
            "simulation.frame_dt",
            "must be positive and finite, got 0",
        ),
        (
            "--duration",
            "-1",
            "simulation.duration",
            "must be positive and finite, got -1",
        ),
    ] {
        let run = cable(&[
            "run",
            "paper-free",
            flag,
            value,
            "--out",
            arg(&out),
            "--quiet",
        ]);
        expect_code(&run, 2, &format!("{flag} {value}"));
        let stderr = text(&run.stderr);
        // The value is the command line's, not a line of the preset's.
        let wanted =
            format!("error: paper-free: `{field}`: {says} (the value given on the command line)\n");
        assert_eq!(stderr, wanted, "{flag} {value}");
        assert!(!out.exists(), "{flag} {value} wrote {}", out.display());
    }
    assert!(dir.names().is_empty(), "{:?}", dir.names());
}

/// `cable run paper-free ARGS --out OUT --quiet`, which must succeed.
fn run_ok(out: &Path, args: &[&str]) {
    let mut all: Vec<&str> = vec!["run", "paper-free"];
    all.extend(args);
    all.extend(["--out", arg(out), "--quiet", "--no-pictures"]);
    let run = cable(&all);
    expect_code(&run, 0, &format!("cable run paper-free {args:?}"));
    assert!(
        run.stderr.is_empty(),
        "--quiet is quiet: {}",
        text(&run.stderr)
    );
}

/// Data rows of a CSV (not counting the header).
fn rows(csv: &str) -> usize {
    csv.lines().count() - 1
}

#[test]
fn a_rerun_replaces_the_output_whole_or_not_at_all() {
    let dir = TempDir::new("rerun");
    let out = dir.join("out");
    run_ok(&out, &["--links", "6", "--duration", "0.5"]);
    assert_eq!(
        names(&out),
        [".cable-output", "frames.csv", "run.json", "series.csv"]
    );
    assert_eq!(
        rows(&fs::read_to_string(out.join("frames.csv")).unwrap()),
        101
    );

    run_ok(&out, &["--links", "6", "--duration", "0.2"]);
    assert_eq!(
        names(&out),
        [".cable-output", "frames.csv", "run.json", "series.csv"]
    );
    let frames = fs::read_to_string(out.join("frames.csv")).unwrap();
    let series = fs::read_to_string(out.join("series.csv")).unwrap();
    assert_eq!(rows(&frames), 41, "0.2 s at 0.005 s, both ends included");
    assert_eq!(rows(&series), 41);
    assert!(frames.lines().last().unwrap().starts_with("0.2,"));
    let record: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(record["frames"], 41);
    assert_eq!(record["scenario"]["simulation"]["duration"], 0.2);
    assert_no_siblings(&out);
    assert_eq!(dir.names(), ["out"]);

    // A rerun that is refused leaves the complete previous output as it was.
    let before = contents(&out);
    for bad in [["--links", "0"], ["--frame-dt", "-1"]] {
        let mut args: Vec<&str> = vec!["run", "paper-free"];
        args.extend(bad);
        args.extend(["--out", arg(&out), "--quiet"]);
        expect_code(&cable(&args), 2, &format!("rerun with {bad:?}"));
        assert_eq!(contents(&out), before, "after {bad:?}");
        assert_no_siblings(&out);
        assert_eq!(dir.names(), ["out"]);
    }
}

#[test]
fn an_output_path_that_is_a_file_is_not_replaced() {
    let dir = TempDir::new("file-out");
    let out = dir.join("out");
    fs::write(&out, "not a directory").unwrap();
    let run = cable(&[
        "run",
        "paper-free",
        "--links",
        "4",
        "--duration",
        "0.05",
        "--out",
        arg(&out),
        "--quiet",
    ]);
    expect_code(&run, 2, "--out naming a file");
    assert!(
        text(&run.stderr).contains("is not a directory"),
        "{}",
        text(&run.stderr)
    );
    assert_eq!(fs::read_to_string(&out).unwrap(), "not a directory");
    assert_eq!(dir.names(), ["out"]);

    let dot = cable(&["run", "paper-free", "--out", ".", "--quiet"]);
    expect_code(&dot, 2, "--out .");
}

#[test]
fn runs_are_deterministic() {
    let dir = TempDir::new("determinism");
    let (a, b) = (dir.join("a"), dir.join("b"));
    let args = ["--links", "10", "--duration", "2"];
    run_ok(&a, &args);
    run_ok(&b, &args);
    for name in ["frames.csv", "series.csv"] {
        let (x, y) = (
            fs::read(a.join(name)).unwrap(),
            fs::read(b.join(name)).unwrap(),
        );
        assert!(x.len() > 1000, "{name} has data");
        assert!(x == y, "{name} differs between two identical runs");
    }
}

/// A CSV of numbers: the header and the rows.
fn parse_csv(csv: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = csv.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.parse().unwrap_or_else(|e| panic!("{v:?}: {e}")))
                .collect()
        })
        .collect();
    (header, rows)
}

fn run_json(out: &Path) -> serde_json::Value {
    let json = fs::read_to_string(out.join("run.json")).unwrap();
    serde_json::from_str(&json).unwrap_or_else(|e| panic!("run.json: {e}\n{json}"))
}

/// `run.json`'s model type and its integrator counts, which must be positive.
fn model_of(record: &serde_json::Value) -> (&str, &str) {
    for stat in ["accepted_steps", "rhs_evaluations"] {
        let n = record["integrator"][stat].as_u64();
        assert!(n.is_some_and(|n| n > 0), "integrator.{stat} = {n:?}");
    }
    assert!(record["integrator"]["rejected_steps"].as_u64().is_some());
    (
        record["model"]["type"].as_str().unwrap(),
        record["model"]["kind"].as_str().unwrap(),
    )
}

#[test]
fn frames_start_from_the_horizontal_layout() {
    let dir = TempDir::new("frames");
    let out = dir.join("out");
    run_ok(&out, &["--links", "60", "--duration", "0.05"]);
    let (header, rows) = parse_csv(&fs::read_to_string(out.join("frames.csv")).unwrap());
    let mut wanted = vec!["t".to_string()];
    for k in 0..=60 {
        wanted.push(format!("x{k}"));
        wanted.push(format!("z{k}"));
    }
    assert_eq!(header, wanted);
    assert_eq!(rows.len(), 11, "0.05 s at 0.005 s");
    assert!(rows.iter().all(|r| r.len() == header.len()));
    let first = &rows[0];
    assert_eq!(first[0], 0.0, "t");
    assert_eq!((first[1], first[2]), (0.0, 0.0), "the hang-off node");
    for k in 0..=60 {
        let (x, z) = (first[1 + 2 * k], first[2 + 2 * k]);
        let wanted = 4.0 * k as f64; // 240 m / 60 links
        assert!((x - wanted).abs() < 1e-9, "x{k} = {x}, wanted {wanted}");
        assert!(z.abs() < 1e-9, "z{k} = {z}");
    }
    let record = run_json(&out);
    assert_eq!(model_of(&record), ("Cable60", "generated"));
    assert_eq!(record["status"], "completed");
    assert_eq!(record["frames"], 11);
    assert_eq!(record["name"], "paper-free");
    assert_eq!(record["scenario"]["cable"]["links"], 60);
}

#[test]
fn the_series_keep_the_energy_balance() {
    let dir = TempDir::new("energy");
    let out = dir.join("out");
    run_ok(&out, &["--links", "60", "--duration", "2"]);
    let (header, rows) = parse_csv(&fs::read_to_string(out.join("series.csv")).unwrap());
    assert_eq!(
        header,
        [
            "t",
            "y",
            "yd",
            "tip_x",
            "tip_z",
            "kinetic",
            "potential",
            "dissipated",
            "top_tension"
        ]
    );
    assert_eq!(rows.len(), 401, "2 s at 0.005 s");
    assert_eq!(rows[0][0], 0.0);
    assert_eq!(rows[400][0], 2.0);
    let total = |r: &Vec<f64>| r[5] + r[6] + r[7];
    let e0 = total(&rows[0]);
    let scale = rows
        .iter()
        .flat_map(|r| [r[5].abs(), r[6].abs(), r[7].abs()])
        .fold(0.0_f64, f64::max);
    assert!(scale > 0.0);
    // The cable moves: kinetic energy is gained and work dissipated.
    assert!(rows[400][5] > 0.0 && rows[400][7] > 0.0, "{:?}", rows[400]);
    for r in &rows {
        let drift = (total(r) - e0).abs() / scale;
        assert!(drift < 1e-6, "t = {}: K + P + W drifts by {drift:e}", r[0]);
    }
    // The tip columns are the last node of the frames.
    let (_, frames) = parse_csv(&fs::read_to_string(out.join("frames.csv")).unwrap());
    for (s, f) in rows.iter().zip(&frames) {
        assert_eq!(s[0], f[0]);
        assert_eq!([s[3], s[4]], [f[f.len() - 2], f[f.len() - 1]]);
    }
}

#[test]
fn run_json_names_the_model_that_ran() {
    let dir = TempDir::new("models");
    for (preset, links, model, kind) in [
        ("paper-free", "10", "Free10", "generated"),
        ("paper-free", "60", "Cable60", "generated"),
        ("paper-free", "61", "DynamicCable", "dynamic"),
        ("paper-fixed", "80", "Cable80", "generated"),
        ("paper-fixed", "60", "Fixed60", "generated"),
        ("paper-fixed", "70", "DynamicCable", "dynamic"),
        // Ocean physics: the paper's models refuse it; the ocean ones take it.
        ("tether-current", "50", "OceanFree50", "generated"),
        ("tether-current", "60", "DynamicCable", "dynamic"),
        ("tether-current", "100", "OceanFree100", "generated"),
        // A seabed: the paper's models refuse it; the seabed model takes it.
        ("mooring-seabed", "60", "SeabedFixed60", "generated"),
    ] {
        let out = dir.join(&format!("{preset}-{links}"));
        let run = cable(&[
            "run",
            preset,
            "--links",
            links,
            "--duration",
            "0.05",
            "--out",
            arg(&out),
            "--quiet",
            "--no-pictures",
        ]);
        expect_code(&run, 0, &format!("{preset} --links {links}"));
        let record = run_json(&out);
        assert_eq!(model_of(&record), (model, kind), "{preset} --links {links}");
        assert_eq!(record["name"], preset);
        assert_eq!(record["cable_version"], env!("CARGO_PKG_VERSION"));
        assert!(record["wall_time_s"]["total"].as_f64().is_some());
    }
}

#[test]
fn presets_are_listed_and_init_prints_a_commented_valid_file() {
    let list = cable(&["presets"]);
    expect_code(&list, 0, "cable presets");
    let names: Vec<String> = text(&list.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().next().map(str::to_owned))
        .collect();
    assert!(names.iter().any(|n| n == "paper-free"), "{names:?}");
    assert!(names.iter().any(|n| n == "paper-fixed"), "{names:?}");
    assert!(names.iter().any(|n| n == "tether-current"), "{names:?}");

    let dir = TempDir::new("init");
    for preset in [
        "paper-free",
        "paper-fixed",
        "tether-current",
        "tether-crossflow",
        "paper-free-3d",
        "mooring-seabed",
        "mooring-seabed-3d",
    ] {
        let init = cable(&["init", preset]);
        expect_code(&init, 0, &format!("cable init {preset}"));
        let toml = text(&init.stdout);
        assert!(
            toml.lines().any(|l| l.trim_start().starts_with('#')),
            "comment lines"
        );
        assert!(
            toml.lines()
                .any(|l| !l.trim_start().starts_with('#') && l.contains(" # ")),
            "comments after values"
        );
        let file = dir.join(&format!("{preset}.toml"));
        fs::write(&file, &toml).unwrap();
        let check = cable(&["check", arg(&file)]);
        expect_code(&check, 0, &format!("cable check on init {preset}"));
        assert!(text(&check.stdout).contains(&format!("ok: `{preset}`")));
        // The file is the preset: it checks the same way by name.
        let by_name = cable(&["check", preset]);
        expect_code(&by_name, 0, &format!("cable check {preset}"));
        assert_eq!(
            text(&by_name.stdout)
                .split_once(": ok: ")
                .map(|p| p.1.to_owned()),
            text(&check.stdout)
                .split_once(": ok: ")
                .map(|p| p.1.to_owned()),
        );
    }

    let unknown = cable(&["init", "paper-nope"]);
    expect_code(&unknown, 2, "cable init of no preset");
    assert!(text(&unknown.stderr).contains("paper-free"));
    assert!(unknown.stdout.is_empty());
}

/// `[output]` in the scenario chooses the optional outputs; flags can add to it.
#[test]
fn the_output_section_chooses_tensions_and_pictures() {
    let dir = TempDir::new("output-section");
    let (edited, _) = with_line("output", "tensions", "tensions = true");
    let (edited, _) = {
        let line = line_of(&edited, "output", "pictures");
        (replace_line(&edited, line, "pictures = false"), line)
    };
    let file = dir.0.join("scenario.toml");
    fs::write(
        &file,
        edited
            .replace("links = 60", "links = 6")
            .replace("duration = 30.0", "duration = 0.1"),
    )
    .unwrap();
    let out = dir.0.join("out");
    let run = cable(&["run", arg(&file), "--out", arg(&out), "--quiet"]);
    expect_code(&run, 0, "cable run with [output]");
    assert_eq!(
        names(&out),
        [
            ".cable-output",
            "frames.csv",
            "run.json",
            "series.csv",
            "tensions.csv"
        ]
    );
}

/// `cable run FILE ARGS --out DIR/out -q --no-pictures` of `toml` (written to
/// DIR/FILE), which must succeed; its run.json.
fn run_file_ok(dir: &TempDir, name: &str, toml: &str, args: &[&str]) -> serde_json::Value {
    let file = dir.join(name);
    fs::write(&file, toml).unwrap();
    let out = dir.join("out");
    let _ = fs::remove_dir_all(&out);
    let mut all = vec!["run", arg(&file)];
    all.extend(args);
    all.extend(["--out", arg(&out), "-q", "--no-pictures"]);
    let run = cable(&all);
    expect_code(&run, 0, &format!("{name} {args:?}"));
    run_json(&out)
}

#[test]
fn overrides_are_applied_before_the_file_is_validated() {
    let dir = TempDir::new("override-first");
    // A duration too long for the file alone, mended by --duration.
    let (long, _) = with_line("simulation", "duration", "duration = 1e9");
    let alone = dir.join("long-alone.toml");
    fs::write(&alone, &long).unwrap();
    let check = cable(&["check", arg(&alone)]);
    expect_code(&check, 2, "the file alone is too long a run");
    let record = run_file_ok(&dir, "long.toml", &long, &["--duration", "1"]);
    let sim = &record["scenario"]["simulation"];
    assert_eq!(sim["duration"].as_f64(), Some(1.0), "run.json: {sim}");
    let frames = fs::read_to_string(dir.join("out").join("frames.csv")).unwrap();
    let dt = sim["frame_dt"].as_f64().unwrap();
    assert_eq!(rows(&frames), (1.0 / dt).round() as usize + 1);

    // A frame interval longer than the file's duration, mended by both.
    let (coarse, _) = with_line("simulation", "frame_dt", "frame_dt = 40");
    let record = run_file_ok(
        &dir,
        "coarse.toml",
        &coarse,
        &["--frame-dt", "0.01", "--duration", "1"],
    );
    let sim = &record["scenario"]["simulation"];
    assert_eq!(sim["frame_dt"].as_f64(), Some(0.01), "run.json: {sim}");
    assert_eq!(sim["duration"].as_f64(), Some(1.0), "run.json: {sim}");

    // Only --duration: the problem is the file's frame_dt (its line), set
    // against the duration of the command line.
    let file = dir.join("coarse.toml");
    let out = dir.join("refused");
    let run = cable(&[
        "run",
        arg(&file),
        "--duration",
        "1",
        "--out",
        arg(&out),
        "-q",
    ]);
    expect_code(&run, 2, "frame_dt 40 against --duration 1");
    let stderr = text(&run.stderr);
    let line = line_of(&coarse, "simulation", "frame_dt");
    assert!(
        stderr.contains(&format!(
            "{}:{line}: `simulation.frame_dt`: 40 is longer than the duration 1",
            file.display()
        )),
        "{stderr}"
    );
    assert!(!out.exists());
}

#[test]
fn an_override_shortens_the_run_a_track_must_cover() {
    let dir = TempDir::new("override-track");
    // A 10 s path for a 60 s file: refused as it stands, fine for 3 s.
    let track: String = std::iter::once("t,x,y,z\n".to_owned())
        .chain((0..=100).map(|i| {
            let t = f64::from(i) * 0.1;
            format!("{t},{},0,{}\n", 0.1 * t.sin(), -0.1 * t.cos() + 0.1)
        }))
        .collect();
    fs::write(dir.join("ship.csv"), track).unwrap();
    let init = cable(&["init", "tether-crossflow"]);
    let toml: String = text(&init.stdout)
        .lines()
        .filter(|l| !l.starts_with("surge =") && !l.starts_with("heave ="))
        .map(|l| {
            if l.starts_with("motion = ") {
                "motion = \"prescribed\"\ntrack = \"ship.csv\"\n".to_owned()
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    let file = dir.join("ship.toml");
    fs::write(&file, &toml).unwrap();
    let check = cable(&["check", arg(&file)]);
    expect_code(&check, 2, "a 10 s track for a 60 s run");
    assert!(
        text(&check.stderr).contains("t = 0 to 60 s"),
        "{}",
        text(&check.stderr)
    );
    let record = run_file_ok(
        &dir,
        "ship.toml",
        &toml,
        &["--duration", "3", "--frame-dt", "0.5"],
    );
    assert_eq!(
        record["scenario"]["simulation"]["duration"].as_f64(),
        Some(3.0)
    );
}

#[test]
fn an_output_limit_is_checked_against_the_frames_asked_for() {
    let dir = TempDir::new("override-bytes");
    let base = paper_free();
    let line = header_line(&base, "output");
    // paper-free writes 6001 frames of 132 values; 1 MB holds a few hundred.
    let toml = insert_line(&base, line + 1, "max_bytes = 1000000");
    let file = dir.join("small.toml");
    fs::write(&file, &toml).unwrap();
    let out = dir.join("out");
    let run = cable(&[
        "run",
        arg(&file),
        "--duration",
        "5",
        "--out",
        arg(&out),
        "-q",
    ]);
    expect_code(&run, 2, "--duration 5 is still too much for 1 MB");
    let stderr = text(&run.stderr);
    // 5 s in frames of 0.005 s: 1001 frames, not the file's 6001.
    assert!(stderr.contains("1001 frames of "), "{stderr}");
    assert!(!stderr.contains("6001"), "{stderr}");
    assert!(!out.exists());
    let record = run_file_ok(&dir, "small.toml", &toml, &["--duration", "0.5"]);
    assert_eq!(
        record["scenario"]["simulation"]["duration"].as_f64(),
        Some(0.5)
    );
}

#[test]
fn a_picture_interval_too_fine_is_refused_before_anything_runs() {
    let dir = TempDir::new("interval");
    let out = dir.join("out");
    for (typed, says) in [
        ("1e-9", "--interval 1e-9"),
        ("0.000001", "--interval 0.000001"),
    ] {
        let run = cable(&[
            "run",
            "mooring-seabed",
            "--duration",
            "3",
            "--interval",
            typed,
            "--out",
            arg(&out),
            "-q",
        ]);
        expect_code(&run, 2, &format!("--interval {typed}"));
        let stderr = text(&run.stderr);
        assert!(stderr.contains(says), "the value as typed: {stderr}");
        assert!(stderr.contains("frames.png"), "{stderr}");
        assert!(!stderr.contains(".partial"), "no temporary path: {stderr}");
        assert!(!stderr.contains("interval of 0 s"), "{stderr}");
        assert!(!out.exists(), "--interval {typed}: nothing written");
        assert_no_siblings(&out);
    }
    assert!(dir.names().is_empty(), "{:?}", dir.names());
}

#[test]
fn stdout_that_cannot_be_written_is_exit_1_not_a_panic() {
    for args in [
        &["init", "paper-free"][..],
        &["presets"],
        &["check", "paper-free"],
    ] {
        if let Some(full) = cable_to_full(args) {
            expect_stdout_error(&full, &format!("{args:?} > /dev/full"));
        }
        // A reader that has gone (`| head`): quietly done, as for `accel`.
        let closed = cable_to_closed_pipe(args);
        expect_code(&closed, 0, &format!("{args:?} | (closed)"));
        assert!(
            closed.stderr.is_empty(),
            "{args:?}: {}",
            text(&closed.stderr)
        );
    }
}

#[test]
fn presets_are_in_columns_and_all_in_the_readme() {
    let list = cable(&["presets"]);
    expect_code(&list, 0, "cable presets");
    let listing = text(&list.stdout);
    let mut starts = Vec::new();
    let mut names = Vec::new();
    for line in listing.lines() {
        let name = line.split_whitespace().next().unwrap();
        let rest = line[name.len()..].trim_start();
        starts.push(line.len() - rest.len());
        names.push(name.to_owned());
    }
    assert_eq!(names.len(), 7, "{listing}");
    assert!(starts.iter().all(|&s| s == starts[0]), "aligned: {listing}");
    let readme =
        fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../README.md")).unwrap();
    let at = readme
        .find("    cable presets ")
        .expect("README shows `cable presets`");
    let comment: String = readme[at..]
        .lines()
        .take_while(|l| l.starts_with("    cable presets") || l.trim_start().starts_with('#'))
        .collect();
    for name in &names {
        let listed = comment
            .split(|c: char| c == ',' || c.is_whitespace())
            .any(|w| w == name);
        assert!(
            listed,
            "README's `cable presets` comment lists {name}: {comment}"
        );
    }
}
