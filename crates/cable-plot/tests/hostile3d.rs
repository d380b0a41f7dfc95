//! The pictures of 3D runs drawn from hostile input, as `hostile.rs` draws
//! planar ones: the y column is checked as x and z are (a number, finite,
//! within ±1e12), `run.json` and the header must agree on the dimensions,
//! and degenerate but finite runs get their pictures. Rendering never
//! panics.

use crate::common;

use std::fmt::Write as _;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

use cable_plot::{End, PlotError, PlotOptions, RunData, Series};
use cable_scenario::output::{frames_header_3d, series_columns_3d};
use common::TempDir;

const FREE3: &str = r#"{"name":"hostile3","dimensions":3,"scenario":{"end":{"kind":"free"}}}"#;
const FIXED3: &str = r#"{"name":"hostile3","dimensions":3,"scenario":{"end":{"kind":"fixed"}}}"#;
const FREE: &str = r#"{"name":"hostile","scenario":{"end":{"kind":"free"}}}"#;

/// What a case must give.
#[derive(Debug, Clone, Copy)]
enum Expect {
    /// The four pictures.
    Pictures,
    /// An error naming this file and containing this text.
    Error(&'static str, &'static str),
}

fn small() -> PlotOptions {
    PlotOptions {
        frames_size: (400, 300),
        series_size: (400, 300),
        gif_size: (320, 240),
        max_gif_frames: 20,
        ..PlotOptions::default()
    }
}

/// `series.csv` of a free end whose hang-off moves, two rows, with `value`
/// in column `column` of the second.
fn series_with(column: &str, value: &str) -> String {
    let columns = series_columns_3d(End::Free, true);
    let mut s = columns.join(",") + "\n";
    s += &vec!["0"; columns.len()].join(",");
    s.push('\n');
    let row: Vec<String> = columns
        .iter()
        .map(|&c| {
            if c == column {
                value.to_string()
            } else if c == "t" {
                "1".into()
            } else {
                "0.5".into()
            }
        })
        .collect();
    s + &row.join(",") + "\n"
}

/// `frames.csv` of a 3D cable of `nodes` nodes at `node(row, k)`.
fn frames_of(t: &[f64], nodes: usize, node: impl Fn(usize, usize) -> [f64; 3]) -> String {
    let mut s = frames_header_3d(nodes - 1) + "\n";
    for (i, t) in t.iter().enumerate() {
        write!(s, "{t:?}").unwrap();
        for k in 0..nodes {
            let [x, y, z] = node(i, k);
            write!(s, ",{x:?},{y:?},{z:?}").unwrap();
        }
        s.push('\n');
    }
    s
}

/// Renders `dir`, failing the test (not unwinding) if it panics.
fn render(
    what: &str,
    f: impl FnOnce() -> Result<cable_plot::Rendered, PlotError>,
) -> Result<cable_plot::Rendered, PlotError> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|panic| {
        let message = panic
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_default();
        panic!("{what}: rendering panicked: {message}")
    })
}

fn check(what: &str, dir: &Path, result: Result<cable_plot::Rendered, PlotError>, expect: Expect) {
    match (result, expect) {
        (Ok(r), Expect::Pictures) => {
            assert_eq!(r.frames_panes.len(), 3, "{what}: not drawn as a 3D run");
            common::read_png(&r.frames_png);
            common::read_png(&r.series_png);
            assert_eq!(
                common::read_gif(&r.animation_gif).frames.len(),
                r.animation.frames
            );
            assert!(std::fs::metadata(&r.viewer_html).unwrap().len() > 0);
        }
        (Ok(_), Expect::Error(file, text)) => {
            panic!("{what}: drew pictures; expected an error naming {file} and `{text}`")
        }
        (Err(e), Expect::Pictures) => panic!("{what}: expected pictures, got: {e}"),
        (Err(e), Expect::Error(file, text)) => {
            let message = e.to_string();
            assert!(
                message.contains(file) && message.contains(text),
                "{what}: the error should name {file} and say `{text}`: {message}"
            );
            assert_eq!(e.exit_code(), 2, "{what}");
            for name in ["frames.png", "series.png", "animation.gif", "viewer.html"] {
                assert!(!dir.join(name).exists(), "{what}: {name} written");
            }
        }
    }
}

fn case(what: &str, run_json: &str, frames: &str, series: &str, expect: Expect) {
    let dir = TempDir::new("hostile3");
    std::fs::write(dir.path().join("run.json"), run_json).unwrap();
    std::fs::write(dir.path().join("frames.csv"), frames).unwrap();
    std::fs::write(dir.path().join("series.csv"), series).unwrap();
    let result = render(what, || cable_plot::render(dir.path(), &small()));
    check(what, dir.path(), result, expect);
}

#[test]
fn the_y_column_and_the_dimensions_are_checked() {
    use Expect::Error;
    let good = frames_of(&[0.0, 1.0], 2, |i, k| [k as f64, i as f64, -(k as f64)]);
    let series = series_with("tip_y", "0.5");
    let header = frames_header_3d(1);
    let cases: Vec<(&str, &str, String, String, Expect)> = vec![
        (
            "y of 1e308",
            FREE3,
            format!("{header}\n0,0,0,0,1,1e308,-1\n"),
            series.clone(),
            Error("frames.csv", "line 2, column `y1`: `1e308` is beyond ±1e12"),
        ),
        (
            "y of 1e12 and a bit",
            FIXED3,
            format!("{header}\n0,0,0,0,1,-1000000000001,-1\n"),
            series.clone(),
            Error("frames.csv", "line 2, column `y1`"),
        ),
        (
            "NaN and inf as y",
            FREE3,
            format!("{header}\n0,0,0,0,1,0,-1\n1,0,NaN,0,1,-inf,-1\n"),
            series.clone(),
            Error("frames.csv", "line 3, column `y0`: `NaN` is not finite"),
        ),
        (
            "a tip y of 1e308",
            FREE3,
            good.clone(),
            series_with("tip_y", "1e308"),
            Error("series.csv", "line 3, column `tip_y`"),
        ),
        (
            "a hang-off y of inf",
            FREE3,
            good.clone(),
            series_with("hang_off_y", "inf"),
            Error(
                "series.csv",
                "line 3, column `hang_off_y`: `inf` is not finite",
            ),
        ),
        (
            "a 3D header without dimensions in run.json",
            FREE,
            good.clone(),
            series.clone(),
            Error("frames.csv", "line 1: the header is a 3D run's"),
        ),
        (
            "a planar header with dimensions 3",
            FREE3,
            "t,x0,z0,x1,z1\n0,0,0,1,-1\n".into(),
            "t,y\n0,0\n".into(),
            Error("frames.csv", "line 1: the header is a planar run's"),
        ),
        (
            "dimensions of 1e308",
            r#"{"dimensions":1e308,"scenario":{"end":{"kind":"free"}}}"#,
            good.clone(),
            series.clone(),
            Error("run.json", "`dimensions` is `1e+308`, expected 2 or 3"),
        ),
        (
            "a row without its last z",
            FREE3,
            format!("{header}\n0,0,0,0,1,1,-1\n1,0,0,0,1,1\n"),
            series.clone(),
            Error("frames.csv", "line 3: 6 fields, the header has 7"),
        ),
        (
            "one node",
            FREE3,
            "t,x0,y0,z0\n0,0,0,0\n".into(),
            series.clone(),
            Error("frames.csv", "line 1"),
        ),
    ];
    for (what, run, frames, series, expect) in cases {
        case(what, run, &frames, &series, expect);
    }
}

#[test]
fn degenerate_but_finite_3d_runs_get_their_pictures() {
    let big = 9.9e11;
    let series = series_with("tip_y", "0.5");
    let cases: Vec<(&str, String)> = vec![
        (
            "a single frame",
            frames_of(&[0.0], 3, |_, k| [k as f64, 0.5, -(k as f64)]),
        ),
        (
            "every node at the origin",
            frames_of(&[0.0, 0.5, 1.0], 3, |_, _| [0.0; 3]),
        ),
        (
            "every node at the largest value allowed",
            frames_of(&[0.0, 1.0], 3, |_, _| [big, -big, big]),
        ),
        (
            "the widest span allowed on every axis",
            frames_of(&[0.0, 1.0], 2, |i, k| {
                let s = if (i + k) % 2 == 0 { 1e12 } else { -1e12 };
                [s, -s, s]
            }),
        ),
        (
            "a planar cable, y = 0 throughout",
            frames_of(&[0.0, 1.0], 5, |i, k| {
                [k as f64 * (1.0 + i as f64), 0.0, -(k as f64)]
            }),
        ),
        (
            "a plumb cable, x = y = 0",
            frames_of(&[0.0, 1.0], 5, |i, k| {
                [0.0, 0.0, -(k as f64) * (1.0 + i as f64)]
            }),
        ),
        (
            "2000 nodes and two rows",
            frames_of(&[0.0, 1.0], 2000, |i, k| {
                let k = k as f64;
                [k * 0.1, (k * 0.01).sin() * i as f64, -k * 0.05]
            }),
        ),
    ];
    for (end, run) in [("free", FREE3), ("fixed", FIXED3)] {
        for (what, frames) in &cases {
            case(
                &format!("{what} ({end})"),
                run,
                frames,
                &series,
                Expect::Pictures,
            );
        }
    }
}

#[test]
fn a_3d_run_built_in_memory_is_checked_before_drawing() {
    let run = |positions: Vec<f64>, nodes: usize| RunData {
        name: "memory3".into(),
        end: End::Free,
        status: None,
        frame_dt_recorded: None,
        t: vec![0.0, 1.0],
        nodes,
        positions,
        series: Series::default(),
        seabed: None,
    };
    let mut nan = vec![0.0, 0.0, 0.0, 1.0, 1.0, -1.0, 0.0, 0.0, 0.0, 1.0, 2.0, -1.0];
    nan[10] = f64::NAN;
    let cases = [
        (
            "NaN as a y",
            run(nan, 2),
            Expect::Error("frames.csv", "data row 2, column `y1`"),
        ),
        (
            "one node",
            run(vec![0.0, 0.0, 0.0, 1.0, 2.0, 3.0], 1),
            Expect::Pictures,
        ),
    ];
    for (what, run, expect) in cases {
        assert_eq!(run.dimensions(), 3, "{what}");
        let dir = TempDir::new("memory3");
        let result = render(what, || {
            cable_plot::render_data(&run, dir.path(), &small(), &|_| {})
        });
        check(what, dir.path(), result, expect);
    }
}
