//! The run core in memory against `cable run`'s files: the same numbers, bit
//! for bit, as the CSV files read back; `save` writes the same files;
//! cancellation stops a run.

use crate::common;

use std::cell::Cell;
use std::fs;
use std::path::Path;

use cable_cli::simulation::{Error, Hooks, Options, Recorded, Status, simulate};
use cable_scenario::{Scenario, preset_toml};
use common::{TempDir, arg, cable, expect_code};

/// `preset` with `links` and `duration` set, as `cable run --links --duration` sets them.
fn scenario(preset: &str, links: usize, duration: f64) -> Scenario {
    let mut s = Scenario::from_toml(preset_toml(preset).unwrap(), preset).unwrap();
    s.cable.links = links;
    s.simulation.duration = duration;
    s.validate().unwrap();
    s
}

/// A CSV file: its header and its rows, parsed.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

/// Bit for bit, `-0` apart from `0` and NaN equal to itself.
fn same_bits(a: &[f64], b: &[f64], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        assert_eq!(x.to_bits(), y.to_bits(), "{what}[{k}]: {x} vs {y}");
    }
}

/// The CLI's files in `dir` against `run`.
fn matches_files(run: &Recorded, dir: &Path) {
    let (_, frames) = read_csv(&dir.join("frames.csv"));
    assert_eq!(frames.len(), run.frames());
    let t: Vec<f64> = frames.iter().map(|r| r[0]).collect();
    same_bits(&run.t, &t, "t");
    let nodes: Vec<f64> = frames.iter().flat_map(|r| r[1..].to_vec()).collect();
    same_bits(&run.nodes, &nodes, "nodes");
    let (header, series) = read_csv(&dir.join("series.csv"));
    let names: Vec<&str> = run.series.iter().map(|(n, _)| *n).collect();
    assert_eq!(names, header, "series.csv's columns");
    for (j, (name, column)) in run.series.iter().enumerate() {
        let file: Vec<f64> = series.iter().map(|r| r[j]).collect();
        same_bits(column, &file, name);
    }
    match &run.tensions {
        Some(tensions) => {
            let (_, rows) = read_csv(&dir.join("tensions.csv"));
            let file: Vec<f64> = rows.iter().flat_map(|r| r[1..].to_vec()).collect();
            same_bits(tensions, &file, "tensions");
        }
        None => assert!(!dir.join("tensions.csv").exists()),
    }
    let json: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
    for key in [
        "status",
        "model",
        "frames",
        "integrator",
        "scenario",
        "dimensions",
    ] {
        assert_eq!(json[key], run.info[key], "run.json's {key}");
    }
}

fn check(preset: &str, links: usize, duration: f64, tensions: bool) {
    let tmp = TempDir::new("simulate");
    let out = tmp.join("cli");
    let (l, d) = (links.to_string(), duration.to_string());
    let mut args = vec![
        "run",
        preset,
        "--links",
        &l,
        "--duration",
        &d,
        "--no-pictures",
        "-q",
        "--out",
        arg(&out),
    ];
    if tensions {
        args.push("--tensions");
    }
    expect_code(&cable(&args), 0, "cable run");
    let s = scenario(preset, links, duration);
    let run = simulate(
        &s,
        Options {
            tensions,
            ..Options::default()
        },
    )
    .unwrap();
    assert_eq!(run.status, Status::Completed);
    assert_eq!(
        run.nodes.len(),
        run.frames() * (links + 1) * run.columns.dims
    );
    matches_files(&run, &out);
    // Saved, the files are the CLI's, byte for byte (run.json's wall times apart).
    let saved = tmp.join("saved");
    run.save(&saved, None).unwrap();
    for name in ["frames.csv", "series.csv", "tensions.csv", ".cable-output"] {
        let (a, b) = (fs::read(out.join(name)), fs::read(saved.join(name)));
        match (a, b) {
            (Ok(a), Ok(b)) => assert!(a == b, "{name} differs"),
            (Err(_), Err(_)) => {}
            _ => panic!("{name} written by only one of them"),
        }
    }
    matches_files(&run, &saved);
}

#[test]
fn memory_holds_the_files_numbers_planar_free() {
    check("paper-free", 10, 2.0, true);
}

#[test]
fn memory_holds_the_files_numbers_planar_fixed() {
    check("paper-fixed", 20, 1.0, false);
}

#[test]
fn memory_holds_the_files_numbers_in_space() {
    check("tether-crossflow", 10, 1.0, true);
}

#[test]
fn a_cancelled_run_stops_at_the_frame_it_is_told() {
    let s = scenario("paper-free", 10, 2.0);
    let frames = Cell::new(0);
    let cancel = || {
        frames.set(frames.get() + 1);
        frames.get() == 5
    };
    let err = simulate(
        &s,
        Options {
            hooks: Hooks {
                cancel: Some(&cancel),
                progress: None,
            },
            ..Options::default()
        },
    )
    .unwrap_err();
    // Frames at 0, dt, …, 4 dt were handed over before the fifth poll.
    let dt = s.simulation.frame_dt;
    match err {
        Error::Cancelled { t } => assert!((t - 4.0 * dt).abs() < 1e-9, "t = {t}"),
        other => panic!("not cancelled: {other}"),
    }
    assert_eq!(frames.get(), 5);
}
