//! Unit tests of reading an output directory: rows, nodes and columns,
//! the errors that name a file, a line and a column, and large files.

use super::*;

const RUN: &str = r#"{"name":"demo","status":"completed","scenario":{"end":{"kind":"fixed"}}}"#;
const FRAMES: &str = "t,x0,z0,x1,z1\n0,0,0,1,0\n\n0.5,0,-0.1,0.9,-0.5\r\n1,0,0,0,-1\n";
const SERIES: &str = "t,y,tip_x\n0,0,1\n0.5,0.1,0.9\n1,0,0\n";

fn parse(frames: &str, series: &str) -> Result<RunData, PlotError> {
    RunData::parse(
        ("run.json", RUN),
        ("frames.csv", frames),
        ("series.csv", series),
    )
}

#[test]
fn reads_rows_nodes_and_columns() {
    let run = parse(FRAMES, SERIES).unwrap();
    assert_eq!(run.name, "demo");
    assert_eq!(run.end, End::Fixed);
    assert_eq!(run.rows(), 3);
    assert_eq!(run.nodes, 2);
    assert_eq!(run.node(1, 1), (0.9, -0.5));
    assert_eq!(run.tip(2), (0.0, -1.0));
    assert_eq!(run.series.column("tip_x"), Some(&[1.0, 0.9, 0.0][..]));
    assert_eq!(run.bounds(0..3), (0.0, 1.0, -1.0, 0.0));
    assert_eq!(run.frame_dt(), 0.5);
    let mut uneven = run.clone();
    uneven.t = vec![0.0, 0.1, 0.30000000000000004];
    assert_eq!(uneven.frame_dt(), 0.2);
    uneven.frame_dt_recorded = Some(0.25);
    assert_eq!(uneven.frame_dt(), 0.25);
    assert_eq!(run.nearest_row(0.2), 0);
    assert_eq!(run.nearest_row(0.3), 1);
    assert_eq!(run.nearest_row(7.0), 2);
}

#[test]
fn names_the_file_line_and_column_of_a_bad_value() {
    let err = parse("t,x0,z0,x1,z1\n0,0,0,1,0\n0.5,0,zz,1,0\n", SERIES).unwrap_err();
    assert_eq!(
        err.to_string(),
        "frames.csv: line 3, column `z0`: `zz` is not a number"
    );
    assert_eq!(err.exit_code(), 2);
    let err = parse("t,x0,z0,x1,z1\n0,0,0,1\n", SERIES).unwrap_err();
    assert_eq!(
        err.to_string(),
        "frames.csv: line 2: 4 fields, the header has 5"
    );
    let err = parse("t,x0,z0\n0,0,0\n", SERIES).unwrap_err();
    assert!(err.to_string().contains("header"), "{err}");
    let err = parse("t,x0,z0,x1,z1\n", SERIES).unwrap_err();
    assert_eq!(err.to_string(), "frames.csv: has no data rows");
    let err = parse("t,x0,z0,x1,z1\n1,0,0,1,0\n1,0,0,1,0\n", SERIES).unwrap_err();
    assert!(err.to_string().contains("do not increase"), "{err}");
    let err = parse(FRAMES, "t,y\n0,inf\n").unwrap_err();
    assert!(err.to_string().contains("not finite"), "{err}");
}

#[test]
fn a_large_file_read_in_halves_is_read_whole_and_errors_keep_their_lines() {
    let mut frames = String::from("t,x0,z0,x1,z1\n");
    for i in 0..60_000 {
        frames.push_str(&format!("{i},0,-0.125,1.5,-{i}.25\n"));
    }
    assert!(frames.len() > 1 << 20);
    let run = parse(&frames, SERIES).unwrap();
    assert_eq!(run.rows(), 60_000);
    assert_eq!(run.positions.len(), 60_000 * 4);
    for i in [0, 29_999, 30_000, 59_999] {
        assert_eq!(run.t[i], i as f64);
        assert_eq!(run.tip(i), (1.5, -(i as f64) - 0.25));
    }
    // Line 50 002 is data row 50 001, in the second half.
    let bad = frames.replace("\n50000,0,", "\n50000,oops,");
    let err = parse(&bad, SERIES).unwrap_err();
    assert_eq!(
        err.to_string(),
        "frames.csv: line 50002, column `x0`: `oops` is not a number"
    );
    // An error in each half: the first is named.
    let bad = bad.replace("\n10000,0,", "\n10000,0,0,");
    let err = parse(&bad, SERIES).unwrap_err();
    assert_eq!(
        err.to_string(),
        "frames.csv: line 10002: more than the header's 5 fields"
    );
    // Spaces around a number are allowed, and named if it is bad.
    let spaced = frames.replace("\n40000,0,", "\n40000, 0 ,");
    assert_eq!(parse(&spaced, SERIES).unwrap().rows(), 60_000);
    let err = parse(&frames.replace("\n40000,0,", "\n40000, x ,"), SERIES).unwrap_err();
    assert!(
        err.to_string()
            .contains("line 40002, column `x0`: ` x ` is not"),
        "{err}"
    );
}

/// A fresh directory holding the three files.
fn write_dir(tag: &str, frames: &[u8], series: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("cable-plot-data-{}-{tag}", std::process::id()));
    fs::create_dir_all(&dir).unwrap();
    fs::write(dir.join("run.json"), RUN).unwrap();
    fs::write(dir.join("frames.csv"), frames).unwrap();
    fs::write(dir.join("series.csv"), series).unwrap();
    dir
}

#[test]
fn loading_a_directory_is_parsing_its_texts() {
    let mut large = String::from("t,x0,z0,x1,z1\r\n");
    for i in 0..60_000 {
        large.push_str(&format!("{i},0,-0.125,1.5,-{i}.25\r\n"));
        if i % 7_000 == 0 {
            large.push_str("\n  \n");
        }
    }
    let no_last_break = "t,x0,z0,x1,z1\n0,0,0,1,0\n1,0,0,0,-1";
    for (k, frames) in [FRAMES, &large, no_last_break].into_iter().enumerate() {
        let dir = write_dir(&format!("same-{k}"), frames.as_bytes(), SERIES);
        let loaded = RunData::load(&dir).unwrap();
        let parsed = parse(frames, SERIES).unwrap();
        assert_eq!(
            loaded,
            RunData {
                name: parsed.name.clone(),
                ..parsed
            },
            "case {k}"
        );
        fs::remove_dir_all(&dir).unwrap();
    }
    // Errors, with the line numbers of the whole file.
    let shown = |dir: &Path| dir.join("frames.csv").display().to_string();
    let bad = large.replace("\n50000,0,", "\n50000,oops,");
    let dir = write_dir("bad", bad.as_bytes(), SERIES);
    let err = RunData::load(&dir).unwrap_err().to_string();
    let line = 2 + bad[..bad.find("50000,oops").unwrap()].matches('\n').count() - 1;
    assert_eq!(
        err,
        format!(
            "{}: line {line}, column `x0`: `oops` is not a number",
            shown(&dir)
        )
    );
    fs::remove_dir_all(&dir).unwrap();
    // A file that is not UTF-8 cannot be read, wherever that is and
    // whatever else is wrong with it.
    for header in ["t,x0,z0,x1,z1", "wrong"] {
        let mut bytes = format!("{header}\n").into_bytes();
        bytes.extend_from_slice(&large.as_bytes()[16..]);
        let at = bytes.len() - 100;
        bytes[10_000] = b'x';
        bytes[at] = 0xff;
        let dir = write_dir("utf8", &bytes, SERIES);
        let err = RunData::load(&dir).unwrap_err().to_string();
        assert_eq!(
            err,
            format!(
                "{}: cannot read it: stream did not contain valid UTF-8",
                shown(&dir)
            )
        );
        fs::remove_dir_all(&dir).unwrap();
    }
    // A missing file is named.
    let dir = write_dir("missing", b"", SERIES);
    fs::remove_file(dir.join("frames.csv")).unwrap();
    let err = RunData::load(&dir).unwrap_err().to_string();
    assert!(
        err.starts_with(&format!("{}: cannot read it: ", shown(&dir))),
        "{err}"
    );
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn needs_the_end_kind() {
    let err = RunData::parse(
        ("run.json", r#"{"name":"x"}"#),
        ("frames.csv", FRAMES),
        ("series.csv", SERIES),
    )
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        "run.json: has no string `scenario.end.kind`"
    );
}

const RUN3: &str = r#"{"name":"demo3","dimensions":3,"scenario":{"end":{"kind":"free"}}}"#;
const FRAMES3: &str = "t,x0,y0,z0,x1,y1,z1\n0,0,0,0,1,2,-3\n\n0.5,0,0,0,-1,0.5,-2\r\n";

fn parse3(run_json: &str, frames: &str) -> Result<RunData, PlotError> {
    RunData::parse(
        ("run.json", run_json),
        ("frames.csv", frames),
        ("series.csv", SERIES),
    )
}

#[test]
fn a_3d_run_is_told_by_its_header() {
    let run = parse3(RUN3, FRAMES3).unwrap();
    assert_eq!(run.dimensions(), 3);
    assert_eq!((run.rows(), run.nodes), (2, 2));
    assert_eq!(run.frame(1), &[0.0, 0.0, 0.0, -1.0, 0.5, -2.0]);
    assert_eq!(run.point(0, 1), [1.0, 2.0, -3.0]);
    // (x, z), as the side view shows them.
    assert_eq!(run.node(0, 1), (1.0, -3.0));
    assert_eq!(run.tip(1), (-1.0, -2.0));
    assert_eq!(run.bounds(0..2), (-1.0, 1.0, -3.0, 0.0));
    assert_eq!(run.bounds_3d(0..2), [(-1.0, 1.0), (0.0, 2.0), (-3.0, 0.0)]);
    // A planar run is the same cable at y = 0.
    let planar = parse(FRAMES, SERIES).unwrap();
    assert_eq!(planar.dimensions(), 2);
    assert_eq!(planar.point(1, 1), [0.9, 0.0, -0.5]);
    assert_eq!(planar.bounds_3d(0..3)[1], (0.0, 0.0));
    // Projected: a planar run of the rows asked for.
    let side = run.projected(&[0, 1], &Projection::SIDE);
    assert_eq!(side.dimensions(), 2);
    assert_eq!(side.positions, [0.0, 0.0, 1.0, -3.0, 0.0, 0.0, -1.0, -2.0]);
    let plan = run.projected(&[1], &Projection::PLAN);
    assert_eq!(plan.t, [0.5]);
    assert_eq!(plan.positions, [0.0, 0.0, -1.0, 0.5]);
    assert_eq!(plan.frame_dt_recorded, Some(0.5));
    plan.check(Path::new(".")).unwrap();
}

#[test]
fn a_3d_directory_loads_as_its_texts_parse() {
    let dir = std::env::temp_dir().join(format!("cable-plot-data3-{}", std::process::id()));
    fs::create_dir_all(&dir).unwrap();
    let mut large = cable_scenario::output::frames_header_3d(3);
    large.push('\n');
    for i in 0..30_000 {
        large.push_str(&format!("{i},0,0,0,1,{i}.5,-1,2,-3,-2,3,0.25,-{i}\n"));
    }
    assert!(large.len() > 1 << 20);
    for frames in [FRAMES3, &large] {
        fs::write(dir.join("run.json"), RUN3).unwrap();
        fs::write(dir.join("frames.csv"), frames).unwrap();
        fs::write(dir.join("series.csv"), SERIES).unwrap();
        let loaded = RunData::load(&dir).unwrap();
        assert_eq!(loaded, parse3(RUN3, frames).unwrap());
        assert_eq!(loaded.dimensions(), 3);
    }
    let run = RunData::load(&dir).unwrap();
    assert_eq!(run.point(29_999, 1), [1.0, 29_999.5, -1.0]);
    assert_eq!(run.point(29_999, 3), [3.0, 0.25, -29_999.0]);
    // The y column is checked as the others, in either half.
    let bad = large.replace("\n25000,0,0,0,1,25000.5,", "\n25000,0,0,0,1,1e13,");
    fs::write(dir.join("frames.csv"), &bad).unwrap();
    let err = RunData::load(&dir).unwrap_err().to_string();
    assert!(
        err.ends_with(
            "frames.csv: line 25002, column `y1`: `1e13` is beyond ±1e12, too large to draw"
        ),
        "{err}"
    );
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn run_json_and_the_header_agree_on_the_dimensions() {
    let err = parse3(RUN, FRAMES3).unwrap_err();
    assert_eq!(
        err.to_string(),
        "frames.csv: line 1: the header is a 3D run's, but run.json has no `dimensions` \
         (a planar run)"
    );
    let run2 = r#"{"dimensions":2,"scenario":{"end":{"kind":"free"}}}"#;
    let err = parse3(run2, FRAMES3).unwrap_err();
    assert!(
        err.to_string().ends_with("has `\"dimensions\": 2`"),
        "{err}"
    );
    let err = parse3(RUN3, FRAMES).unwrap_err();
    assert_eq!(
        err.to_string(),
        "frames.csv: line 1: the header is a planar run's, but run.json has `\"dimensions\": 3`"
    );
    assert_eq!(parse3(run2, FRAMES).unwrap().dimensions(), 2);
    for bad in ["4", "1", "\"3\"", "2.5", "-3", "null", "[3]"] {
        let json = format!(r#"{{"dimensions":{bad},"scenario":{{"end":{{"kind":"free"}}}}}}"#);
        let err = parse3(&json, FRAMES3).unwrap_err();
        assert_eq!(
            err.to_string(),
            format!("run.json: `dimensions` is `{bad}`, expected 2 or 3"),
        );
        assert_eq!(err.exit_code(), 2);
    }
}

#[test]
fn a_3d_header_names_x_y_and_z_of_every_node() {
    for header in [
        "t,x0,y0,z0",
        "t,x0,y0,z0,x1,y1",
        "t,x0,y0,z0,x1,z1,y1",
        "t,x0,z0,y0,x1,z1,y1",
        "t,x0,y0,z0,x2,y2,z2",
        "t,x0,y0,z0,x1,z1",
    ] {
        let err = parse3(RUN3, &format!("{header}\n0,0,0,0,1,1,1\n")).unwrap_err();
        assert!(
            err.to_string()
                .starts_with("frames.csv: line 1: the header must be"),
            "{header}: {err}"
        );
    }
    for (row, column, what) in [
        ("0,0,0,0,1,zz,0", "y1", "`zz` is not a number"),
        ("0,0,NaN,0,1,1,0", "y0", "`NaN` is not finite"),
        ("0,0,0,0,1,-1e308,0", "y1", "`-1e308` is beyond ±1e12"),
    ] {
        let err = parse3(RUN3, &format!("t,x0,y0,z0,x1,y1,z1\n{row}\n")).unwrap_err();
        let message = err.to_string();
        assert!(
            message.starts_with(&format!("frames.csv: line 2, column `{column}`: {what}")),
            "{message}"
        );
    }
}

#[test]
fn a_3d_run_in_memory_is_checked_as_one() {
    let mut run = parse3(RUN3, FRAMES3).unwrap();
    run.check(Path::new("out")).unwrap();
    run.positions[4] = f64::NAN;
    let err = run.check(Path::new("out")).unwrap_err();
    let shown = Path::new("out").join("frames.csv").display().to_string();
    assert_eq!(
        err.to_string(),
        format!("{shown}: data row 1, column `y1`: NaN is not finite")
    );
    run.positions[4] = 1e13;
    let err = run.check(Path::new("out")).unwrap_err().to_string();
    assert!(
        err.contains("data row 1, column `y1`: 10000000000000 is beyond"),
        "{err}"
    );
    run.positions.pop();
    let err = run.check(Path::new("out")).unwrap_err().to_string();
    assert!(
        err.ends_with("11 positions for 2 rows of 2 nodes, not 8 (x, z) or 12 (x, y, z)"),
        "{err}"
    );
}

/// A run's output records its links and frames in run.json, and its two
/// CSVs share their times: files cut or edited apart are refused, naming
/// what disagrees, instead of drawn wrong.
#[test]
fn the_files_of_a_run_must_agree() {
    let run = |links: usize, frames: usize| {
        format!(
            r#"{{"name":"demo","frames":{frames},"scenario":{{"cable":{{"links":{links}}},"end":{{"kind":"fixed"}}}}}}"#
        )
    };
    let parse_with = |json: &str, series: &str| {
        RunData::parse(
            ("run.json", json),
            ("frames.csv", FRAMES),
            ("series.csv", series),
        )
    };
    assert!(parse_with(&run(1, 3), SERIES).is_ok());
    let err = parse_with(&run(5, 3), SERIES).unwrap_err().to_string();
    assert!(
        err.contains("frames.csv: line 1: 2 nodes a row, but run.json's scenario has 5 links"),
        "{err}"
    );
    let err = parse_with(&run(1, 4), SERIES).unwrap_err().to_string();
    assert!(
        err.contains("frames.csv: 3 data rows, but run.json says 4 frames"),
        "{err}"
    );
    let shifted = "t,y,tip_x\n0,0,1\n0.25,0.1,0.9\n1,0,0\n";
    let err = parse_with(&run(1, 3), shifted).unwrap_err().to_string();
    assert!(
        err.contains("series.csv: data row 2: t = 0.25, but frames.csv has t = 0.5 there"),
        "{err}"
    );
    let short = "t,y,tip_x\n0,0,1\n0.5,0.1,0.9\n";
    let err = parse_with(&run(1, 3), short).unwrap_err().to_string();
    assert!(
        err.contains("series.csv: 2 data rows, but frames.csv has 3"),
        "{err}"
    );
}
