//! `cable plot` end to end: the four pictures of a real (short) run, the
//! options, and bad input named with exit code 2.

use std::fs;
use std::path::PathBuf;

use crate::common;
use common::{TempDir, arg, cable, expect_code, text};

/// A short `paper-fixed` run in `dir/out`.
fn short_run(dir: &TempDir) -> PathBuf {
    let out = dir.0.join("out");
    let run = cable(&[
        "run",
        "paper-fixed",
        "--duration",
        "1",
        "--out",
        arg(&out),
        "--quiet",
        "--no-pictures",
    ]);
    expect_code(&run, 0, "cable run");
    for picture in ["frames.png", "series.png", "animation.gif", "viewer.html"] {
        assert!(!out.join(picture).exists(), "--no-pictures drew {picture}");
    }
    out
}

#[test]
fn plot_draws_the_four_pictures_of_a_run() {
    let dir = TempDir::new("four");
    let out = short_run(&dir);
    let plot = cable(&["plot", arg(&out), "--speed", "0.5", "--interval", "0.25"]);
    expect_code(&plot, 0, "cable plot");
    let stderr = text(&plot.stderr);
    assert!(
        stderr.contains("5 configurations every 0.25 s") && stderr.contains("0.5× real time"),
        "{stderr}"
    );
    let magic = |name: &str, bytes: &[u8]| {
        let data = fs::read(out.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(
            data.starts_with(bytes),
            "{name} does not start with {bytes:?}"
        );
        data
    };
    magic("frames.png", b"\x89PNG\r\n\x1a\n");
    magic("series.png", b"\x89PNG\r\n\x1a\n");
    magic("animation.gif", b"GIF89a");
    let html = text(&magic("viewer.html", b"<!doctype html>"));
    assert!(html.contains("id=\"frame-count\""));
    // Nothing but the pictures was added, and no file was left aside.
    let mut names: Vec<String> = fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            ".cable-output",
            "animation.gif",
            "frames.csv",
            "frames.png",
            "run.json",
            "series.csv",
            "series.png",
            "viewer.html"
        ]
    );

    let quiet = cable(&["plot", arg(&out), "--quiet"]);
    expect_code(&quiet, 0, "cable plot --quiet");
    assert_eq!(text(&quiet.stderr), "");
}

#[test]
fn plot_rejects_bad_input_with_exit_code_2() {
    let dir = TempDir::new("bad");
    let missing = dir.0.join("missing");
    let out = cable(&["plot", arg(&missing)]);
    expect_code(&out, 2, "a missing directory");
    assert!(text(&out.stderr).contains("missing: does not exist"));
    let file = dir.0.join("a-file");
    fs::write(&file, "x").unwrap();
    let out = cable(&["plot", arg(&file)]);
    expect_code(&out, 2, "a file");
    assert!(text(&out.stderr).contains("a-file: is not a directory"));
    let modes = dir.0.join("modes");
    expect_code(
        &cable(&["modes", "paper-fixed", "--links", "4", "--out", arg(&modes)]),
        0,
        "modes",
    );
    let before: Vec<_> = fs::read_dir(&modes)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    let out = cable(&["plot", arg(&modes)]);
    expect_code(&out, 2, "plot of a modes output");
    assert!(text(&out.stderr).contains("is an output of `cable modes`"));
    let after: Vec<_> = fs::read_dir(&modes)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(after, before, "nothing written into it");

    let out = cable(&["plot", arg(&dir.0), "--speed", "0"]);
    expect_code(&out, 2, "--speed 0");

    let run = short_run(&dir);
    let frames = run.join("frames.csv");
    let mut text_of = fs::read_to_string(&frames).unwrap();
    text_of.push_str("9,1,2\n");
    fs::write(&frames, text_of).unwrap();
    let out = cable(&["plot", arg(&run)]);
    expect_code(&out, 2, "a short row in frames.csv");
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("frames.csv: line 203: 3 fields"),
        "{stderr}"
    );
    assert!(!run.join("frames.png").exists());
}

/// `cable run` draws the four pictures by default, inside the published directory.
#[test]
fn run_draws_the_pictures_by_default() {
    let dir = TempDir::new("run-pictures");
    let out = dir.0.join("out");
    let run = cable(&[
        "run",
        "paper-free",
        "--links",
        "8",
        "--duration",
        "0.5",
        "--out",
        arg(&out),
        "--quiet",
    ]);
    expect_code(&run, 0, "cable run");
    for picture in ["frames.png", "series.png", "animation.gif", "viewer.html"] {
        let bytes = fs::read(out.join(picture)).unwrap_or_default();
        assert!(bytes.len() > 100, "{picture} missing or empty");
    }
    assert_eq!(&fs::read(out.join("frames.png")).unwrap()[..4], b"\x89PNG");
}

/// `cable run` of the `mooring-seabed` preset draws its seabed: the ground
/// (`#ffcc99`) under the bed's line across frames.png and the bed in the
/// viewer's data; `cable plot` draws it again the same from `run.json`.
#[test]
fn run_draws_the_seabed_of_a_scenario_that_has_one() {
    const GROUND: [u8; 3] = [255, 204, 153];
    let dir = TempDir::new("run-seabed");
    let out = dir.0.join("out");
    let run = cable(&[
        "run",
        "mooring-seabed",
        "--duration",
        "1",
        "--out",
        arg(&out),
        "--quiet",
    ]);
    expect_code(&run, 0, "cable run mooring-seabed");
    let ground_rows = |path: &std::path::Path| {
        let file = fs::File::open(path).unwrap();
        let mut reader = png::Decoder::new(std::io::BufReader::new(file))
            .read_info()
            .unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        let w = info.width as usize;
        // Rows in which most of the plot (the middle half of the picture)
        // is ground.
        buf[..info.buffer_size()]
            .chunks_exact(3 * w)
            .filter(|row| {
                let middle = &row[3 * (w / 4)..3 * (3 * w / 4)];
                middle.chunks_exact(3).filter(|p| *p == GROUND).count() > w / 2 - 8
            })
            .count()
    };
    let rows = ground_rows(&out.join("frames.png"));
    assert!(rows > 40, "{rows} rows of ground in frames.png");
    let page = fs::read_to_string(out.join("viewer.html")).unwrap();
    assert!(
        page.contains("\"seabed\":{\"depth\":100,"),
        "no seabed in the page"
    );
    // Drawn again by `cable plot`: the same picture.
    let before = fs::read(out.join("frames.png")).unwrap();
    expect_code(&cable(&["plot", arg(&out), "--quiet"]), 0, "cable plot");
    assert_eq!(fs::read(out.join("frames.png")).unwrap(), before);
}

/// The names in `dir` and beside it (`.out.partial-*` would show there).
fn listing(dir: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> = [dir, dir.parent().unwrap()]
        .iter()
        .flat_map(|d| fs::read_dir(d).unwrap())
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn plot_refuses_a_too_fine_interval_naming_it_and_the_frames_read() {
    let dir = TempDir::new("fine");
    let out = short_run(&dir);
    let before = listing(&out);
    let plot = cable(&["plot", arg(&out), "--interval", "1e-9"]);
    expect_code(&plot, 2, "cable plot --interval 1e-9");
    let stderr = text(&plot.stderr);
    assert!(stderr.contains("--interval 1e-9:"), "as typed: {stderr}");
    let frames = out.join("frames.csv");
    assert!(
        stderr.contains(&frames.display().to_string()),
        "names {}: {stderr}",
        frames.display()
    );
    assert!(!stderr.contains(".partial"), "no temporary path: {stderr}");
    assert!(!stderr.contains("interval of 0 s"), "{stderr}");
    assert_eq!(listing(&out), before, "nothing drawn or left aside");
}

#[test]
fn gif_progress_lines_agree_with_their_counts() {
    let dir = TempDir::new("gif-progress");
    let out = short_run(&dir);
    // Not quiet, and stderr is not a terminal: a plain line at the tenths.
    let plot = cable(&["plot", arg(&out), "--speed", "0.1"]);
    expect_code(&plot, 0, "cable plot");
    let stderr = text(&plot.stderr);
    let mut seen = 0;
    for line in stderr.lines().filter(|l| l.starts_with("animation.gif: ")) {
        // animation.gif: D of T frames (P%)
        let words: Vec<&str> = line.split_whitespace().collect();
        let done: u64 = words[1].parse().unwrap();
        let total: u64 = words[3].parse().unwrap();
        let percent: u64 = words[5]
            .trim_matches(|c| c == '(' || c == ')' || c == '%')
            .parse()
            .unwrap();
        assert_eq!(percent, 100 * done / total, "{line}");
        seen += 1;
    }
    assert!(seen >= 1, "progress lines: {stderr}");
}
