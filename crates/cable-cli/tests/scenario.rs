//! Scenario inputs that used to be taken silently, or to fail only in `run`,
//! or to run without end: `cable check` (and `run`) refuse each with exit
//! code 2, naming the field, and write nothing.

use std::fs;
use std::path::Path;

use crate::common;
use common::{TempDir, arg, cable, expect_code, text};

/// `cable init PRESET`.
fn preset(name: &str) -> String {
    let out = cable(&["init", name]);
    expect_code(&out, 0, &format!("cable init {name}"));
    text(&out.stdout)
}

/// `text` with the first line starting with `start` replaced by `new`.
fn set(text: &str, start: &str, new: &str) -> String {
    let mut found = false;
    let lines: Vec<&str> = text
        .lines()
        .map(|l| {
            if !found && l.starts_with(start) {
                found = true;
                new
            } else {
                l
            }
        })
        .collect();
    assert!(found, "no line starting with `{start}`");
    lines.join("\n") + "\n"
}

/// Writes `toml` into a fresh directory and runs `cable check` on it.
fn check(tag: &str, toml: &str) -> (TempDir, std::process::Output) {
    let dir = TempDir::new(tag);
    let file = dir.join("s.toml");
    fs::write(&file, toml).unwrap();
    let out = cable(&["check", arg(&file)]);
    (dir, out)
}

/// `cable check` exits 2 on `toml`, naming `field`; returns stderr.
fn rejected(tag: &str, toml: &str, field: &str) -> String {
    let (_dir, out) = check(tag, toml);
    expect_code(&out, 2, &format!("cable check on {tag}"));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains(&format!(": `{field}`: ")),
        "{tag}: wanted `{field}` in\n{stderr}"
    );
    assert!(out.stdout.is_empty(), "{tag}");
    stderr
}

#[test]
fn an_anchor_of_three_numbers_is_rejected() {
    let base = set(&preset("paper-fixed"), "shape = ", r#"shape = "static""#);
    let toml = set(
        &base,
        "angle_rate = ",
        "angle_rate = 0.0\nanchor = [120.0, -120.0, 3.0]",
    );
    let stderr = rejected("anchor-3", &toml, "initial.anchor");
    assert!(stderr.contains("exactly two numbers"), "{stderr}");
    let good = set(
        &base,
        "angle_rate = ",
        "angle_rate = 0.0\nanchor = [120.0, -120.0]",
    );
    expect_code(&check("anchor-2", &good).1, 0, "a two-number anchor");
}

#[test]
fn angles_are_rejected_with_a_shape_that_does_not_use_them() {
    let toml = set(
        &preset("paper-free"),
        "angle_rate = ",
        "angle_rate = 0.0\nangles = [0.1]",
    );
    let stderr = rejected("angles", &toml, "initial.angles");
    assert!(stderr.contains("shape = \"angles\" only"), "{stderr}");
}

#[test]
fn drag_keys_of_the_other_law_are_rejected() {
    let paper = set(
        &preset("paper-free"),
        "gamma = ",
        "gamma = 200.0\nnormal = 1.0",
    );
    let stderr = rejected("paper-normal", &paper, "drag.normal");
    assert!(stderr.contains("unknown field `normal`"), "{stderr}");
    let line = paper.lines().position(|l| l.starts_with("normal")).unwrap() + 1;
    assert!(stderr.contains(&format!("s.toml:{line}: ")), "{stderr}");
    let morison = set(
        &preset("tether-current"),
        "normal = ",
        "normal = 1.2\ngamma = 100.0",
    );
    rejected("morison-gamma", &morison, "drag.gamma");
}

#[test]
fn a_vanishing_radius_is_rejected_by_check_naming_the_radius() {
    let toml = set(&preset("paper-free"), "radius = ", "radius = 5e-324");
    let stderr = rejected("radius", &toml, "cable.radius");
    assert!(stderr.contains("link mass"), "{stderr}");
}

#[test]
fn a_bad_value_in_an_inline_table_is_named_by_its_own_key() {
    let toml = set(
        &preset("paper-free"),
        "forcing = ",
        r#"forcing = { kind = "jonswap", hs = 2.0, tp = 8.0, seed = -1 }"#,
    );
    let stderr = rejected("seed", &toml, "platform.forcing.seed");
    assert!(stderr.contains("s.toml:19: "), "{stderr}");
}

#[test]
fn names_are_short_and_plain_and_echoed_clipped() {
    for (tag, name) in [
        ("long-name", "a".repeat(300)),
        ("slash", "a/b".to_string()),
        ("space", "a b".to_string()),
        ("empty", String::new()),
    ] {
        let toml = set(
            &preset("paper-free"),
            "name = ",
            &format!("name = \"{name}\""),
        );
        rejected(tag, &toml, "name");
    }
    // `run` with the default output directory creates nothing.
    let dir = TempDir::new("long-run");
    let file = dir.join("s.toml");
    let toml = set(
        &preset("paper-free"),
        "name = ",
        &format!("name = \"{}\"", "n".repeat(300)),
    );
    fs::write(&file, toml).unwrap();
    let run = std::process::Command::new(common::BIN)
        .args(["run", arg(&file), "--quiet", "--no-pictures"])
        .current_dir(&dir.0)
        .output()
        .unwrap();
    expect_code(&run, 2, "run with a long name");
    assert!(!dir.join("out").exists(), "out/ was created");
    // A huge name is not echoed whole.
    let huge = set(
        &preset("paper-free"),
        "name = ",
        &format!("name = \"{}\"", "x".repeat(5 << 20)),
    );
    let stderr = rejected("huge-name", &huge, "name");
    assert!(stderr.len() < 500, "{} bytes of stderr", stderr.len());
}

#[test]
fn echoed_input_is_clipped_in_every_message() {
    let key = "k".repeat(100_000);
    let toml = set(
        &preset("paper-free"),
        "length = ",
        &format!("length = 240.0\n{key} = 1"),
    );
    let (_dir, out) = check("long-key", &toml);
    expect_code(&out, 2, "a long unknown key");
    assert!(out.stderr.len() < 1000, "{} bytes", out.stderr.len());
    let value = "v".repeat(100_000);
    let toml = set(
        &preset("paper-free"),
        "length = ",
        &format!("length = \"{value}\""),
    );
    let stderr = rejected("long-value", &toml, "cable.length");
    assert!(stderr.len() < 1000, "{} bytes", stderr.len());
}

#[test]
fn runs_without_end_are_refused_up_front() {
    let base = preset("paper-free");
    let rk4 = set(&base, "integrator = ", r#"integrator = "rk4""#);
    let stderr = rejected(
        "rk4-dt",
        &set(&rk4, "dt = ", "dt = 1e-300"),
        "simulation.dt",
    );
    assert!(stderr.contains("1e9"), "{stderr}");
    rejected(
        "duration",
        &set(&base, "duration = ", "duration = 1e12"),
        "simulation.frame_dt",
    );
    let stderr = rejected(
        "frame-dt",
        &set(&base, "frame_dt = ", "frame_dt = 1e-12"),
        "simulation.frame_dt",
    );
    assert!(stderr.contains("1e7"), "{stderr}");
    // The same through the command line's overrides.
    let dir = TempDir::new("overrides-size");
    let out = dir.join("out");
    for (flag, value, field) in [
        ("--duration", "1e12", "simulation.frame_dt"),
        ("--frame-dt", "1e-12", "simulation.frame_dt"),
        ("--links", "5001", "cable.links"),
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
        if field == "simulation.frame_dt" && flag == "--duration" {
            // The preset's frame_dt (its line) against the duration given.
            let text = preset("paper-free");
            let line = 1 + text
                .lines()
                .position(|l| l.starts_with("frame_dt = "))
                .unwrap();
            assert!(
                stderr.starts_with(&format!(
                    "error: paper-free:{line}: `{field}`: 1000000000000 s "
                )),
                "{stderr}"
            );
        } else {
            // The flag's own field: no line of the preset, the command line named.
            assert!(
                stderr.starts_with(&format!("error: paper-free: `{field}`: ")),
                "{stderr}"
            );
            assert!(
                stderr.contains("(the value given on the command line)"),
                "{stderr}"
            );
        }
        assert!(!out.exists());
    }
}

#[test]
fn more_links_than_the_runtime_supports_are_rejected() {
    let toml = set(&preset("paper-free"), "links = ", "links = 5001");
    let stderr = rejected("links", &toml, "cable.links");
    assert!(stderr.contains("5000"), "{stderr}");
}

/// `paper-free` with `[output] max_bytes` and a short run.
fn small_limit(max_bytes: u64) -> String {
    let base = set(&preset("paper-free"), "duration = ", "duration = 0.05");
    let base = set(&base, "links = ", "links = 4");
    set(
        &base,
        "pictures = ",
        &format!("pictures = false\nmax_bytes = {max_bytes}"),
    )
}

#[test]
fn the_output_size_limit_is_stated_and_can_be_lifted() {
    // 11 frames of 1 + 2·5 + 9 values, ~22 bytes each: ~4.8 kB.
    let stderr = rejected("max-bytes", &small_limit(1000), "simulation.frame_dt");
    assert!(stderr.contains("--allow-large-output"), "{stderr}");
    expect_code(
        &check("max-bytes-ok", &small_limit(100_000)).1,
        0,
        "under the limit",
    );
    let dir = TempDir::new("allow-large");
    let file = dir.join("s.toml");
    fs::write(&file, small_limit(1000)).unwrap();
    let out = dir.join("out");
    let run = cable(&["run", arg(&file), "--out", arg(&out), "--quiet"]);
    expect_code(&run, 2, "over the limit");
    assert!(!out.exists());
    // `--tensions` counts too.
    fs::write(&file, small_limit(6000)).unwrap();
    expect_code(
        &cable(&["run", arg(&file), "--out", arg(&out), "--quiet"]),
        0,
        "under the limit without tensions",
    );
    let run = cable(&[
        "run",
        arg(&file),
        "--out",
        arg(&out),
        "--quiet",
        "--tensions",
    ]);
    expect_code(&run, 2, "over the limit with tensions");
    let run = cable(&[
        "run",
        arg(&file),
        "--out",
        arg(&out),
        "--quiet",
        "--tensions",
        "--allow-large-output",
    ]);
    expect_code(&run, 0, "--allow-large-output");
    assert!(Path::new(&out).join("tensions.csv").exists());
    // The help states the limits.
    for command in ["run", "check"] {
        let help = text(&cable(&[command, "--help"]).stdout);
        let help = help.split_whitespace().collect::<Vec<_>>().join(" ");
        for limit in ["5000 links", "1e9 RK4 steps", "1e7 frames", "2000000000"] {
            assert!(
                help.contains(limit),
                "`{command} --help` lacks {limit}:\n{help}"
            );
        }
    }
}

#[test]
fn every_problem_is_listed_with_its_line() {
    let base = set(&preset("paper-free"), "length = ", "length = -1");
    let toml = set(&base, "frame_dt = ", "frame_dt = 0");
    let (dir, out) = check("many", &toml);
    expect_code(&out, 2, "two problems");
    let stderr = text(&out.stderr);
    let file = dir.join("s.toml");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 2, "{stderr}");
    assert!(
        lines[0].starts_with(&format!("error: {}:6: `cable.length`: ", file.display())),
        "{stderr}"
    );
    assert!(
        lines[1].starts_with(&format!("{}:44: `simulation.frame_dt`: ", file.display())),
        "{stderr}"
    );
}

#[test]
fn a_sea_of_too_many_sinusoids_is_rejected() {
    // It used to be synthesised: an allocation of 2^63 waves.
    let toml = set(
        &preset("paper-free"),
        "forcing = ",
        r#"forcing = { kind = "jonswap", hs = 2.0, tp = 8.0, components = 9223372036854775807 }"#,
    );
    let stderr = rejected("components", &toml, "platform.forcing.components");
    assert!(stderr.contains("at most 100000"), "{stderr}");
}

#[test]
fn keys_of_another_kind_of_forcing_are_rejected() {
    let toml = set(
        &preset("paper-free"),
        "forcing = ",
        r#"forcing = { kind = "none", hs = 2.0 }"#,
    );
    rejected("none-hs", &toml, "platform.forcing.hs");
    let toml = set(
        &preset("paper-free"),
        "forcing = ",
        r#"forcing = { kind = "harmonic", amplitude = 1.0, omega = 0.5, tp = 8.0 }"#,
    );
    rejected("harmonic-tp", &toml, "platform.forcing.tp");
}

#[test]
fn the_3d_presets_check() {
    for name in ["tether-crossflow", "paper-free-3d"] {
        let out = cable(&["check", name]);
        expect_code(&out, 0, &format!("cable check {name}"));
        assert!(text(&out.stdout).contains(&format!("ok: `{name}`")));
        expect_code(&check(name, &preset(name)).1, 0, "its init file");
    }
}

#[test]
fn keys_of_the_3d_model_with_dimensions_2_are_rejected_naming_each() {
    let base = preset("paper-free");
    for (tag, start, new, field) in [
        (
            "current-heading",
            "gravity = ",
            "gravity = 9.81\ncurrent_heading = 90",
            "water.current_heading",
        ),
        (
            "heading",
            "angle_rate = ",
            "angle_rate = 0.0\nheading = 30",
            "initial.heading",
        ),
        (
            "swing",
            "angle_rate = ",
            "angle_rate = 0.0\nswing_rate = 0.01",
            "initial.swing_rate",
        ),
        (
            "directions-2d",
            "shape = ",
            "shape = \"directions\"\ndirections = [[1, 0, 0]]",
            "initial.shape",
        ),
        (
            "surge-2d",
            "forcing = ",
            "motion = \"prescribed\"\nsurge = { kind = \"harmonic\", amplitude = 1.0, omega = 0.5 }",
            "platform.surge",
        ),
        (
            "sway-2d",
            "forcing = ",
            "motion = \"prescribed\"\nsway = { kind = \"harmonic\", amplitude = 1.0, omega = 0.5 }",
            "platform.sway",
        ),
        (
            "track-2d",
            "forcing = ",
            "motion = \"prescribed\"\ntrack = \"track.csv\"",
            "platform.track",
        ),
    ] {
        let stderr = rejected(tag, &set(&base, start, new), field);
        assert!(stderr.contains("dimensions = 3"), "{tag}: {stderr}");
    }
    let stderr = rejected(
        "dimensions-4",
        &set(&base, "name = ", "name = \"x\"\ndimensions = 4"),
        "dimensions",
    );
    assert!(stderr.contains("must be 2"), "{stderr}");
    // The same file in 3D checks.
    let toml = set(&base, "name = ", "name = \"x\"\ndimensions = 3");
    let toml = set(&toml, "gravity = ", "gravity = 9.81\ncurrent_heading = 90");
    let toml = set(
        &toml,
        "angle_rate = ",
        "angle_rate = 0.0\nheading = 30\nswing_rate = 0.01",
    );
    expect_code(
        &check("in-3d", &toml).1,
        0,
        "the 3D keys with dimensions = 3",
    );
}

/// `paper-free-3d` with 3 links started from `directions`.
fn with_directions(directions: &str) -> String {
    let base = set(&preset("paper-free-3d"), "links = ", "links = 3");
    let base = set(&base, "heading = ", "");
    set(
        &base,
        "shape = ",
        &format!("shape = \"directions\"\ndirections = {directions}"),
    )
}

#[test]
fn directions_of_the_wrong_count_or_zero_or_folded_are_rejected() {
    let good = with_directions("[[1, 0, 0], [0, 1, -1], [0, 0, -2]]");
    expect_code(&check("directions", &good).1, 0, "three good directions");
    let stderr = rejected(
        "directions-count",
        &with_directions("[[1, 0, 0], [0, 1, 0]]"),
        "initial.directions",
    );
    assert!(
        stderr.contains("has 2 directions, but the cable has 3 links"),
        "{stderr}"
    );
    let toml = with_directions("[\n  [1, 0, 0],\n  [0, 0, 0],\n  [0, 1],\n]");
    let stderr = rejected("directions-zero", &toml, "initial.directions");
    let line = toml
        .lines()
        .position(|l| l.starts_with("directions"))
        .unwrap()
        + 1;
    assert!(stderr.contains(&format!("s.toml:{line}: ")), "{stderr}");
    assert!(stderr.contains("link 2: is the zero vector"), "{stderr}");
    assert!(stderr.contains("link 3: has 2 numbers"), "{stderr}");
    assert_eq!(stderr.lines().count(), 2, "{stderr}");
    let stderr = rejected(
        "directions-fold",
        &with_directions("[[1, 0, 0], [-1, 0, 0], [0, 0, -1]]"),
        "initial.directions",
    );
    assert!(stderr.contains("link 2: folded back on link 1"), "{stderr}");
    let stderr = rejected(
        "directions-nan",
        &with_directions("[[1, 0, 0], [nan, 0, 0], [0, 0, -1]]"),
        "initial.directions",
    );
    assert!(stderr.contains("link 2: must be finite"), "{stderr}");
    let toml = set(
        &with_directions("[[1, 0, 0], [1, 0, 0], [0, 0, -1]]"),
        "angle_rate = ",
        "angle_rate = 0.1",
    );
    rejected("directions-angle-rate", &toml, "initial.angle_rate");
}

#[test]
fn nan_headings_are_rejected() {
    let base = preset("paper-free-3d");
    let stderr = rejected(
        "heading-nan",
        &set(&base, "heading = ", "heading = nan"),
        "initial.heading",
    );
    assert!(stderr.contains("finite"), "{stderr}");
    let toml = set(&base, "gravity = ", "gravity = 9.81\ncurrent_heading = nan");
    rejected("current-heading-nan", &toml, "water.current_heading");
}

/// `tether-crossflow` following `track.csv` beside it, holding `csv`
/// (nothing written for `None`); `cable check`'s output.
fn check_track(tag: &str, csv: Option<&str>) -> (std::process::Output, String) {
    let toml = set(
        &preset("tether-crossflow"),
        "surge = ",
        "track = \"track.csv\"",
    );
    let toml = set(&toml, "heave = ", "");
    let toml = set(&toml, "duration = ", "duration = 2.0");
    let dir = TempDir::new(tag);
    fs::write(dir.join("s.toml"), &toml).unwrap();
    if let Some(csv) = csv {
        fs::write(dir.join("track.csv"), csv).unwrap();
    }
    // From another directory: the track is read beside the scenario file.
    let out = std::process::Command::new(common::BIN)
        .args(["check", arg(&dir.join("s.toml"))])
        .current_dir(std::env::temp_dir())
        .output()
        .unwrap();
    (out, dir.join("track.csv").display().to_string())
}

#[test]
fn track_files_missing_unsorted_or_non_finite_are_rejected() {
    let (out, _) = check_track(
        "track-good",
        Some("t,x,y,z\n0,0,0,0\n1,1,0,0\n2,2,1,-0.5\n"),
    );
    expect_code(&out, 0, "a good track");
    for (tag, csv, wanted) in [
        ("track-missing", None, "cannot read the file"),
        (
            "track-unsorted",
            Some("t,x,y,z\n0,0,0,0\n2,1,0,0\n1,2,0,0\n"),
            "row 3 (line 4): t = 1 does not come after",
        ),
        (
            "track-nan",
            Some("t,x,y,z\n0,0,0,0\n2,1,nan,0\n"),
            "row 2 (line 3): y = NaN is not a finite number",
        ),
        (
            "track-header",
            Some("time,x,y,z\n0,0,0,0\n2,1,0,0\n"),
            "the header must be `t,x,y,z`",
        ),
        (
            "track-short",
            Some("t,x,y,z\n0,0,0,0\n1,1,0,0\n"),
            "covers t = 0 to 1 s, but the run needs t = 0 to 2 s",
        ),
    ] {
        let (out, file) = check_track(tag, csv);
        expect_code(&out, 2, tag);
        let stderr = text(&out.stderr);
        assert!(
            stderr.contains(&format!(": `platform.track`: {file}")),
            "{tag}: {stderr}"
        );
        assert!(stderr.contains(wanted), "{tag}: {stderr}");
    }
}

#[test]
fn every_problem_of_the_3d_keys_is_listed_with_its_line() {
    let toml = with_directions("[[0, 0, 0], [1, 0, 0], [0, 0, -1]]");
    let toml = set(&toml, "gravity = ", "gravity = 9.81\ncurrent_heading = nan");
    let toml = set(&toml, "swing_rate = ", "swing_rate = inf");
    let (dir, out) = check("many-3d", &toml);
    expect_code(&out, 2, "three problems");
    let stderr = text(&out.stderr);
    let file = dir.join("s.toml").display().to_string();
    let at = |key: &str| toml.lines().position(|l| l.starts_with(key)).unwrap() + 1;
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 3, "{stderr}");
    for (line, (key, field)) in lines.iter().zip([
        ("current_heading", "water.current_heading"),
        ("directions", "initial.directions"),
        ("swing_rate", "initial.swing_rate"),
    ]) {
        assert!(
            line.contains(&format!("{file}:{}: `{field}`: ", at(key))),
            "{field}: {stderr}"
        );
    }
}

#[path = "scenario/seabed.rs"]
mod seabed;

/// Values each in range but together beyond double precision (gravity of
/// 1e308 m/s²): `cable check` refuses them as `run` does, as bad input
/// (exit 2, nothing written), where the run blew up at t = 0 with exit 3.
#[test]
fn accelerations_beyond_double_precision_at_the_start_are_bad_input() {
    let toml = set(&preset("paper-free"), "gravity = ", "gravity = 1e308");
    let said = rejected_anywhere("huge-gravity", &toml);
    assert!(said.contains("are not finite"), "{said}");
    let dir = TempDir::new("huge-gravity-run");
    let file = dir.join("s.toml");
    fs::write(&file, &toml).unwrap();
    let out = dir.join("out");
    let run = cable(&["run", arg(&file), "--out", arg(&out)]);
    expect_code(&run, 2, "cable run");
    assert!(
        text(&run.stderr).contains("are not finite"),
        "{}",
        text(&run.stderr)
    );
    assert!(!out.exists() && !dir.join("out.failed").exists());
}

/// `cable check` exits 2 on `toml`; returns stderr.
fn rejected_anywhere(tag: &str, toml: &str) -> String {
    let (_dir, out) = check(tag, toml);
    expect_code(&out, 2, &format!("cable check on {tag}"));
    assert!(out.stdout.is_empty(), "{tag}");
    text(&out.stderr)
}

/// A file that shares a preset's name does not run in its place silently:
/// the preset runs with a note, and `./NAME` reads the file.
#[test]
fn a_file_named_like_a_preset_is_named_in_a_note() {
    let dir = TempDir::new("preset-named-file");
    let toml = set(&preset("paper-free"), "duration = ", "duration = -1.0");
    fs::write(dir.join("paper-free"), &toml).unwrap();
    let in_dir = |what: &str| {
        std::process::Command::new(common::BIN)
            .args(["check", what])
            .current_dir(&dir.0)
            .output()
            .unwrap()
    };
    let preset_run = in_dir("paper-free");
    expect_code(&preset_run, 0, "check of the preset");
    let note = text(&preset_run.stderr);
    assert!(
        note.contains("`paper-free` is a preset") && note.contains("./paper-free"),
        "{note}"
    );
    let file_run = in_dir("./paper-free");
    expect_code(&file_run, 2, "check of the file");
    let said = text(&file_run.stderr);
    assert!(said.contains("duration"), "{said}");
    assert!(!said.contains("is a preset"), "{said}");
}
