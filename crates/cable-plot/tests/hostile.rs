//! Every picture drawn from hostile input: numbers whose range overflows,
//! zero spans, one frame, one node, thousands of nodes, text that is not a
//! finite number, empty and truncated files. Rendering never panics: it
//! draws the pictures, or it fails with an error that names the file (and
//! the line, where one is to blame).

use crate::common;

use std::fmt::Write as _;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

use cable_plot::{End, PlotError, PlotOptions, RunData, Series};
use common::TempDir;

const FREE: &str = r#"{"name":"hostile","scenario":{"end":{"kind":"free"}}}"#;
const FIXED: &str = r#"{"name":"hostile","scenario":{"end":{"kind":"fixed"}}}"#;
const SERIES: &str =
    "t,y,kinetic,potential,dissipated,top_tension\n0,0,1,2,0,10\n1,0.1,2,1,0.5,11\n";

/// What a case must give.
#[derive(Debug, Clone, Copy)]
enum Expect {
    /// The four pictures.
    Pictures,
    /// An error naming this file and containing this text (`line N`, ...).
    Error(&'static str, &'static str),
}

/// Small pictures: these cases are about the numbers, not the pixels.
fn small() -> PlotOptions {
    PlotOptions {
        frames_size: (400, 300),
        series_size: (400, 300),
        gif_size: (320, 240),
        max_gif_frames: 20,
        ..PlotOptions::default()
    }
}

/// Runs `f`, failing the test (rather than unwinding) if it panics.
fn no_panic<T>(what: &str, f: impl FnOnce() -> T) -> T {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(v) => v,
        Err(panic) => {
            let message = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            panic!("{what}: rendering panicked: {message}");
        }
    }
}

/// Checks the outcome of rendering `dir` against `expect`.
fn check(what: &str, dir: &Path, result: Result<cable_plot::Rendered, PlotError>, expect: Expect) {
    match (result, expect) {
        (Ok(r), Expect::Pictures) => {
            for path in [
                &r.frames_png,
                &r.series_png,
                &r.animation_gif,
                &r.viewer_html,
            ] {
                let size = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0);
                assert!(size > 0, "{what}: {} not written", path.display());
            }
            common::read_png(&r.frames_png);
            common::read_png(&r.series_png);
            assert_eq!(
                common::read_gif(&r.animation_gif).frames.len(),
                r.animation.frames
            );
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
            for name in ["frames.png", "series.png", "animation.gif", "viewer.html"] {
                assert!(
                    !dir.join(name).exists(),
                    "{what}: {name} written although rendering failed"
                );
            }
        }
    }
}

/// Writes the three files and renders them with `opts`.
fn case(
    what: &str,
    run_json: &str,
    frames: &str,
    series: &str,
    opts: &PlotOptions,
    expect: Expect,
) {
    let dir = TempDir::new("hostile");
    std::fs::write(dir.path().join("run.json"), run_json).unwrap();
    std::fs::write(dir.path().join("frames.csv"), frames).unwrap();
    std::fs::write(dir.path().join("series.csv"), series).unwrap();
    let result = no_panic(what, || cable_plot::render(dir.path(), opts));
    check(what, dir.path(), result, expect);
}

/// `frames.csv` of a cable of `nodes` nodes: every row's nodes at `node(row, k)`.
fn frames_of(t: &[f64], nodes: usize, node: impl Fn(usize, usize) -> (f64, f64)) -> String {
    let mut s = String::from("t");
    for k in 0..nodes {
        write!(s, ",x{k},z{k}").unwrap();
    }
    s.push('\n');
    for (i, t) in t.iter().enumerate() {
        write!(s, "{t:?}").unwrap();
        for k in 0..nodes {
            let (x, z) = node(i, k);
            write!(s, ",{x:?},{z:?}").unwrap();
        }
        s.push('\n');
    }
    s
}

const HEADER: &str = "t,x0,z0,x1,z1\n";

#[test]
fn numbers_whose_range_overflows_are_named_with_their_line() {
    use Expect::Error;
    let opts = small();
    for (end, run) in [("free", FREE), ("fixed", FIXED)] {
        let cases: [(&str, String, &str, Expect); 10] = [
            (
                "±1e308 in frames.csv",
                format!("{HEADER}0,0,0,1e308,-1e308\n1,0,0,-1e308,1e308\n"),
                SERIES,
                Error("frames.csv", "line 2, column `x1`"),
            ),
            (
                "±f64::MAX in frames.csv",
                format!("{HEADER}0,0,0,1,-1\n1,0,0,{:e},{:e}\n", f64::MAX, -f64::MAX),
                SERIES,
                Error("frames.csv", "line 3, column `x1`"),
            ),
            (
                "f64::MAX everywhere (zero span)",
                frames_of(&[0.0, 1.0], 2, |_, _| (f64::MAX, f64::MAX)),
                SERIES,
                Error("frames.csv", "line 2, column `x0`"),
            ),
            (
                "1e200 with a span of 1",
                format!("{HEADER}0,1e200,0,1e200,-1\n"),
                SERIES,
                Error("frames.csv", "line 2, column `x0`"),
            ),
            (
                "a time of 1e308",
                format!("{HEADER}0,0,0,1,-1\n1e308,0,0,1,-1\n"),
                SERIES,
                Error("frames.csv", "line 3, column `t`"),
            ),
            (
                "energies whose sum overflows",
                HEADER.to_string() + "0,0,0,1,-1\n1,0,0,1,-2\n",
                "t,y,kinetic,potential,dissipated\n0,0,1e308,1.7e308,1e308\n1,0,1,1,1\n",
                Error("series.csv", "line 2, column `kinetic`"),
            ),
            (
                "tensions of ±1e308",
                HEADER.to_string() + "0,0,0,1,-1\n1,0,0,1,-2\n",
                "t,top_tension\n0,1e308\n1,-1e308\n",
                Error("series.csv", "line 2, column `top_tension`"),
            ),
            (
                "a heave of -1e308",
                HEADER.to_string() + "0,0,0,1,-1\n1,0,0,1,-2\n",
                "t,y\n0,0\n1,-1e308\n",
                Error("series.csv", "line 3, column `y`"),
            ),
            (
                "series times of ±1e308",
                HEADER.to_string() + "0,0,0,1,-1\n1,0,0,1,-2\n",
                "t,y\n-1e308,0\n1e308,1\n",
                Error("series.csv", "line 2, column `t`"),
            ),
            (
                "NaN and inf as text",
                format!("{HEADER}0,0,0,1,-1\n1,0,NaN,1,-inf\n"),
                SERIES,
                Error("frames.csv", "line 3, column `z0`: `NaN` is not finite"),
            ),
        ];
        for (what, frames, series, expect) in cases {
            case(
                &format!("{what} ({end})"),
                run,
                &frames,
                series,
                &opts,
                expect,
            );
        }
    }
}

#[test]
fn degenerate_but_finite_runs_get_their_pictures() {
    use Expect::Pictures;
    let opts = small();
    let big = 9.9e11;
    let cases: Vec<(&str, String, &str)> = vec![
        ("a single frame", format!("{HEADER}0,0,0,1,-1\n"), SERIES),
        (
            "every node at the origin (zero spans)",
            frames_of(&[0.0, 0.5, 1.0], 2, |_, _| (0.0, 0.0)),
            SERIES,
        ),
        (
            "every node at the largest value allowed",
            frames_of(&[0.0, 0.5, 1.0], 3, |_, _| (big, -big)),
            "t,y,kinetic,potential,dissipated\n0,1e12,1e12,1e12,1e12\n1,1e12,1e12,1e12,1e12\n",
        ),
        (
            "the widest span allowed",
            frames_of(&[0.0, 1.0], 2, |i, k| {
                let s = if (i + k) % 2 == 0 { 1.0 } else { -1.0 };
                (s * 1e12, -s * 1e12)
            }),
            "t,y,top_tension\n0,-1e12,-1e12\n1,1e12,1e12\n",
        ),
        (
            "large times a microsecond apart",
            frames_of(&[1e11, 1e11 + 1e-4, 1e11 + 2e-4], 2, |i, k| {
                (k as f64, -(i as f64))
            }),
            "t,y\n1e11,0\n100000000000.0001,1\n",
        ),
        (
            "times of 1e-300",
            frames_of(&[0.0, 1e-300, 2e-300], 2, |i, k| (k as f64, i as f64)),
            "t,y\n0,0\n1e-300,1e-300\n",
        ),
        (
            "2000 nodes and two rows",
            frames_of(&[0.0, 1.0], 2000, |i, k| {
                (k as f64 * 0.1, -(i as f64) * 0.01 * k as f64)
            }),
            SERIES,
        ),
        (
            "series.csv with a header only",
            format!("{HEADER}0,0,0,1,-1\n1,0,0,1,-2\n"),
            "t,y\n",
        ),
        (
            "a line break missing at the end",
            format!("{HEADER}0,0,0,1,-1\n1,0,0,1,-2"),
            "t,y\n0,0\n1,1",
        ),
    ];
    for (end, run) in [("free", FREE), ("fixed", FIXED)] {
        for (what, frames, series) in &cases {
            case(
                &format!("{what} ({end})"),
                run,
                frames,
                series,
                &opts,
                Pictures,
            );
        }
    }
    // A recorded frame interval far beyond the run's length.
    let run = r#"{"name":"x","scenario":{"end":{"kind":"free"},"simulation":{"frame_dt":1e300}}}"#;
    case(
        "frame_dt of 1e300",
        run,
        &format!("{HEADER}0,0,0,1,-1\n1,0,0,1,-2\n"),
        SERIES,
        &opts,
        Pictures,
    );
}

#[test]
fn malformed_files_are_named_with_their_line() {
    use Expect::Error;
    let opts = small();
    let good = format!("{HEADER}0,0,0,1,-1\n1,0,0,1,-2\n");
    let cases: Vec<(&str, &str, String, &str, Expect)> = vec![
        (
            "empty frames.csv",
            FREE,
            String::new(),
            SERIES,
            Error("frames.csv", "line 1"),
        ),
        (
            "empty series.csv",
            FREE,
            good.clone(),
            "",
            Error("series.csv", "line 1"),
        ),
        (
            "empty run.json",
            "",
            good.clone(),
            SERIES,
            Error("run.json", "not JSON"),
        ),
        (
            "frames.csv a header only",
            FREE,
            HEADER.into(),
            SERIES,
            Error("frames.csv", "no data rows"),
        ),
        (
            "one node",
            FREE,
            "t,x0,z0\n0,0,0\n".into(),
            SERIES,
            Error("frames.csv", "line 1"),
        ),
        (
            "a short row",
            FREE,
            format!("{HEADER}0,0,0,1,-1\n1,0,0,1\n"),
            SERIES,
            Error("frames.csv", "line 3: 4 fields"),
        ),
        (
            "a long row",
            FREE,
            format!("{HEADER}0,0,0,1,-1,7\n"),
            SERIES,
            Error("frames.csv", "line 2: more than"),
        ),
        (
            "a ragged series.csv",
            FREE,
            good.clone(),
            "t,y\n0,0\n1\n",
            Error("series.csv", "line 3: 1 fields"),
        ),
        (
            "a last line cut short",
            FREE,
            format!("{HEADER}0,0,0,1,-1\n1,0,0,1,-"),
            SERIES,
            Error("frames.csv", "line 3, column `z1`: `-` is not a number"),
        ),
        (
            "a last line cut at a comma",
            FIXED,
            format!("{HEADER}0,0,0,1,-1\n1,0,"),
            SERIES,
            Error("frames.csv", "line 3"),
        ),
        (
            "inf in series.csv",
            FIXED,
            good.clone(),
            "t,y\n0,0\n1,-inf\n",
            Error("series.csv", "line 3, column `y`: `-inf` is not finite"),
        ),
    ];
    for (what, run, frames, series, expect) in cases {
        case(what, run, &frames, series, &opts, expect);
    }
}

#[test]
fn options_that_would_overflow_are_refused_or_capped() {
    let frames = format!("{HEADER}0,0,0,1,-1\n1,0,0,1,-2\n2,0,0,1,-3\n");
    // An interval so short that the overlay would hold more configurations
    // than fit in memory.
    for interval in [1e-300, 1e-9] {
        let opts = PlotOptions {
            interval: Some(interval),
            ..small()
        };
        case(
            &format!("interval {interval}"),
            FREE,
            &frames,
            SERIES,
            &opts,
            Expect::Error("frames.csv", "interval"),
        );
    }
    // The times of a run within range, but so far apart that the default
    // interval would overlay 1e11 configurations.
    case(
        "t from 0 to 1e12 s",
        FREE,
        &format!("{HEADER}0,0,0,1,-1\n1e12,0,0,1,-2\n"),
        SERIES,
        &small(),
        Expect::Error("frames.csv", "interval"),
    );
    // A speed so slow that the animation's frame count overflows: capped.
    let opts = PlotOptions {
        speed: 1e-300,
        max_gif_frames: 3,
        ..small()
    };
    case(
        "speed 1e-300",
        FIXED,
        &frames,
        SERIES,
        &opts,
        Expect::Pictures,
    );
}

/// A run in memory, not read from files: whatever its fields hold.
fn in_memory(t: Vec<f64>, nodes: usize, positions: Vec<f64>, series: Series) -> RunData {
    RunData {
        name: "memory".into(),
        end: End::Free,
        status: None,
        frame_dt_recorded: None,
        t,
        nodes,
        positions,
        series,
        seabed: None,
    }
}

#[test]
fn runs_built_in_memory_are_checked_before_drawing() {
    use Expect::{Error, Pictures};
    let series = |t: Vec<f64>, y: Vec<f64>| Series {
        t,
        columns: vec![("y".into(), y)],
    };
    let two = || series(vec![0.0, 1.0], vec![0.0, 1.0]);
    let cases: Vec<(&str, RunData, Expect)> = vec![
        (
            "NaN in the positions",
            in_memory(
                vec![0.0, 1.0],
                2,
                vec![0.0, 0.0, 1.0, -1.0, 0.0, 0.0, f64::NAN, -1.0],
                two(),
            ),
            Error("frames.csv", "data row 2, column `x1`"),
        ),
        (
            "±1e308 in the positions",
            in_memory(vec![0.0], 2, vec![0.0, 0.0, 1e308, -1e308], two()),
            Error("frames.csv", "data row 1, column `x1`"),
        ),
        (
            "an infinite time",
            in_memory(vec![0.0, f64::INFINITY], 2, vec![0.0; 8], two()),
            Error("frames.csv", "data row 2, column `t`"),
        ),
        (
            "times that do not increase",
            in_memory(vec![1.0, 0.0], 2, vec![0.0; 8], two()),
            Error("frames.csv", "do not increase"),
        ),
        (
            "no rows",
            in_memory(vec![], 2, vec![], two()),
            Error("frames.csv", "no data rows"),
        ),
        (
            "no nodes",
            in_memory(vec![0.0], 0, vec![], two()),
            Error("frames.csv", "node"),
        ),
        (
            "positions missing",
            in_memory(vec![0.0, 1.0], 2, vec![0.0; 6], two()),
            Error("frames.csv", "positions"),
        ),
        (
            "a series column shorter than its times",
            in_memory(
                vec![0.0, 1.0],
                2,
                vec![0.0; 8],
                series(vec![0.0, 1.0], vec![0.0]),
            ),
            Error("series.csv", "column `y`"),
        ),
        (
            "an energy of 1e308",
            in_memory(
                vec![0.0],
                2,
                vec![0.0, 0.0, 1.0, -1.0],
                Series {
                    t: vec![0.0],
                    columns: vec![("kinetic".into(), vec![1e308])],
                },
            ),
            Error("series.csv", "data row 1, column `kinetic`"),
        ),
        (
            "one node",
            in_memory(vec![0.0, 1.0], 1, vec![0.0, 0.0, 0.0, -1.0], two()),
            Pictures,
        ),
        (
            "no series at all",
            in_memory(
                vec![0.0, 1.0],
                2,
                vec![0.0, 0.0, 1.0, -1.0, 0.0, 0.0, 1.0, -2.0],
                Series::default(),
            ),
            Pictures,
        ),
    ];
    for (what, run, expect) in cases {
        let dir = TempDir::new("memory");
        let result = no_panic(what, || {
            cable_plot::render_data(&run, dir.path(), &small(), &|_| {})
        });
        check(what, dir.path(), result, expect);
    }
}
