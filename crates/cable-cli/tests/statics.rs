//! `cable static`, `cable modes` and the tension outputs of `cable run`, end
//! to end: what they write, and exit code 2 with nothing written when there
//! is no static equilibrium.

use std::fs;
use std::path::{Path, PathBuf};

use crate::common;
use common::{TempDir, arg, cable, cable_to_full, expect_code, expect_stdout_error, text};

/// Header and rows of numbers (non-numbers as NaN).
fn csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    (header, rows)
}

/// The paper's fixed end starting from its static shape, anchored at `anchor`.
fn static_scenario(dir: &TempDir, anchor: &str) -> PathBuf {
    let text = cable_scenario::preset_toml("paper-fixed")
        .unwrap()
        .replace(
            "shape = \"l\" ",
            &format!("shape = \"static\"\nanchor = {anchor}\n"),
        )
        .replace("links = 80 ", "links = 20 ");
    assert!(text.contains("\"static\""), "the preset's shape line moved");
    let path = dir.join("static.toml");
    fs::write(&path, text).unwrap();
    path
}

#[test]
fn no_equilibrium_is_exit_2_with_the_reason_and_nothing_written() {
    let dir = TempDir::new("far");
    // 250 m from the hang-off horizontally, with 240 m of cable.
    let file = static_scenario(&dir, "[250.0, -100.0]");
    for command in ["static", "modes", "run"] {
        let out = dir.join(command);
        let run = cable(&[command, arg(&file), "--out", arg(&out)]);
        expect_code(&run, 2, command);
        let err = text(&run.stderr);
        assert!(
            err.contains("no static equilibrium") && err.contains("only 240"),
            "{command}: {err}"
        );
        assert!(!out.exists(), "{command} wrote {}", out.display());
        assert!(run.stdout.is_empty(), "{command}: {}", text(&run.stdout));
    }
}

#[test]
fn cable_static_writes_shape_tensions_and_residual() {
    let dir = TempDir::new("static");
    let out = dir.join("out");
    let run = cable(&["static", "paper-fixed", "--out", arg(&out)]);
    expect_code(&run, 0, "cable static paper-fixed");
    let stdout = text(&run.stdout);
    assert!(stdout.contains("top tension 3910.16"), "{stdout}");
    let (header, shape) = csv(&out.join("shape.csv"));
    assert_eq!(header, ["node", "x", "z"]);
    assert_eq!(shape.len(), 81);
    let last = &shape[80];
    assert!((last[1] - 120.0).abs() < 1e-9 && (last[2] + 120.0).abs() < 1e-9);
    let (header, tensions) = csv(&out.join("tensions.csv"));
    assert_eq!(
        header,
        [
            "joint",
            "x",
            "z",
            "fx",
            "fz",
            "tension",
            "axial",
            "direction"
        ]
    );
    assert_eq!(tensions.len(), 80);
    // The horizontal force is the same at every joint of a line at rest.
    for r in &tensions {
        assert!((r[3] - tensions[0][3]).abs() <= 1e-9 * tensions[0][5]);
    }
    let json: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("static.json")).unwrap()).unwrap();
    assert_eq!(json["converged"], true);
    assert_eq!(json["stable"], true);
    assert!(json["residual"]["scaled"].as_f64().unwrap() <= 1e-11);
    let top = json["top_tension"].as_f64().unwrap();
    assert_eq!(top, tensions[0][5]);
    let anchor = json["anchor_tension"].as_f64().unwrap();
    assert!((anchor - 1365.2).abs() < 0.1, "{anchor}");
    assert_eq!(json["q"].as_array().unwrap().len(), 81);
}

#[test]
fn cable_modes_prints_the_table_and_writes_the_shapes() {
    let dir = TempDir::new("modes");
    let out = dir.join("out");
    let run = cable(&[
        "modes",
        "paper-free",
        "--links",
        "10",
        "--count",
        "3",
        "--out",
        arg(&out),
    ]);
    expect_code(&run, 0, "cable modes");
    let stdout = text(&run.stdout);
    assert!(stdout.contains("3 of 11 natural modes"), "{stdout}");
    assert!(stdout.contains("period (s)") && stdout.contains("main DOF"));
    let (header, modes) = csv(&out.join("modes.csv"));
    assert_eq!(
        header,
        ["mode", "omega", "period", "frequency", "main_dof", "share"]
    );
    assert_eq!(modes.len(), 3);
    for (i, m) in modes.iter().enumerate() {
        assert_eq!(m[0], (i + 1) as f64);
        assert!((m[2] * m[1] - std::f64::consts::TAU).abs() < 1e-9);
        if i > 0 {
            assert!(m[1] >= modes[i - 1][1]);
        }
    }
    let (header, shapes) = csv(&out.join("mode_shapes.csv"));
    assert_eq!(header, ["dof", "q", "mode1", "mode2", "mode3"]);
    assert_eq!(shapes.len(), 11);
    let (header, nodes) = csv(&out.join("mode_nodes.csv"));
    assert_eq!(header.len(), 3 + 2 * 3);
    assert_eq!(nodes.len(), 11);
    // `--count 0` is a usage error.
    let bad = cable(&["modes", "paper-free", "--count", "0"]);
    expect_code(&bad, 2, "--count 0");
}

#[test]
fn cable_run_writes_top_and_anchor_tensions_and_per_joint_tensions() {
    let dir = TempDir::new("run");
    // From the static shape: the tensions start at the static ones.
    let file = static_scenario(&dir, "[120.0, -120.0]");
    let out = dir.join("fixed");
    let run = cable(&[
        "run",
        arg(&file),
        "--duration",
        "0.05",
        "--tensions",
        "-q",
        "--out",
        arg(&out),
    ]);
    expect_code(&run, 0, "cable run --tensions");
    let (header, series) = csv(&out.join("series.csv"));
    assert_eq!(
        &header[header.len() - 2..],
        ["top_tension", "anchor_tension"]
    );
    let (header, tensions) = csv(&out.join("tensions.csv"));
    assert_eq!(header.len(), 1 + 20 + 1);
    assert_eq!((header[1].as_str(), header[21].as_str()), ("T1", "T_end"));
    assert_eq!(tensions.len(), series.len());
    let static_out = dir.join("static");
    expect_code(
        &cable(&["static", arg(&file), "--out", arg(&static_out)]),
        0,
        "cable static",
    );
    let json: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(static_out.join("static.json")).unwrap()).unwrap();
    let (top, anchor) = (
        json["top_tension"].as_f64().unwrap(),
        json["anchor_tension"].as_f64().unwrap(),
    );
    for (s, t) in series.iter().zip(&tensions) {
        let n = s.len();
        assert_eq!(s[n - 2], t[1], "top_tension is T1");
        assert_eq!(s[n - 1], t[21], "anchor_tension is T_end");
        assert!((s[n - 2] / top - 1.0).abs() < 1e-6, "{} vs {top}", s[n - 2]);
        assert!(
            (s[n - 1] / anchor - 1.0).abs() < 1e-6,
            "{} vs {anchor}",
            s[n - 1]
        );
    }
    // A free end has no anchor column.
    let out = dir.join("free");
    let run = cable(&[
        "run",
        "paper-free",
        "--links",
        "10",
        "--duration",
        "0.02",
        "-q",
        "--out",
        arg(&out),
    ]);
    expect_code(&run, 0, "cable run paper-free");
    let (header, _) = csv(&out.join("series.csv"));
    assert_eq!(header.last().unwrap(), "top_tension");
    assert!(!out.join("tensions.csv").exists());
}

/// In a current with Morison drag, `cable static` solves the steady deflected
/// shape (and a run from `shape = "static"` starts there); `cable modes` says
/// its modes are about the still-water equilibrium.
#[test]
fn cable_static_solves_the_steady_shape_in_a_current() {
    let dir = TempDir::new("current");
    let out = dir.join("static");
    let run = cable(&["static", "tether-current", "--out", arg(&out)]);
    expect_code(&run, 0, "cable static tether-current");
    let stdout = text(&run.stdout);
    assert!(
        stdout.contains("in the current U = 1 m/s: end node at ("),
        "{stdout}"
    );
    assert!(text(&run.stderr).is_empty(), "{}", text(&run.stderr));
    let (_, shape) = csv(&out.join("shape.csv"));
    let tip = &shape[50];
    // 100 m of tether blown 71 m downstream (the solver's own tests check
    // the balance; this checks the command runs it).
    assert!(
        tip[1] > 60.0 && tip[2] > -80.0,
        "tip at ({}, {})",
        tip[1],
        tip[2]
    );
    let json: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("static.json")).unwrap()).unwrap();
    assert_eq!(json["current"]["surface_m_s"], 1.0);
    assert_eq!(json["stable"], true);

    let scenario = dir.join("steady.toml");
    let toml = cable_scenario::preset_toml("tether-current")
        .unwrap()
        .replace("shape = \"vertical\"", "shape = \"static\"");
    assert!(toml.contains("\"static\""), "the preset's shape line moved");
    fs::write(&scenario, toml).unwrap();
    let frames = dir.join("run");
    let run = cable(&[
        "run",
        arg(&scenario),
        "--out",
        arg(&frames),
        "--duration",
        "0.1",
        "--no-pictures",
        "--quiet",
    ]);
    expect_code(&run, 0, "cable run steady.toml");
    let (_, rows) = csv(&frames.join("frames.csv"));
    let (x, z) = (rows[0][1 + 2 * 50], rows[0][2 + 2 * 50]);
    assert!(
        (x - tip[1]).abs() < 1e-9 && (z - tip[2]).abs() < 1e-9,
        "run starts at ({x}, {z})"
    );

    let run = cable(&["modes", "tether-current", "--out", arg(&dir.join("modes"))]);
    expect_code(&run, 0, "cable modes tether-current");
    assert!(
        text(&run.stderr).contains("the modes are about the still-water equilibrium"),
        "{}",
        text(&run.stderr)
    );
}

/// The colours of `shape.png`'s pixels, with its width.
fn decode_png(path: &Path) -> (usize, Vec<[u8; 3]>) {
    let file = fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    let pixels = buf[..info.buffer_size()]
        .chunks_exact(3)
        .map(|p| [p[0], p[1], p[2]])
        .collect();
    (info.width as usize, pixels)
}

#[test]
fn static_draws_shape_png_with_the_seabed_and_its_touchdown() {
    const GROUND: [u8; 3] = [255, 204, 153];
    const TOUCHDOWN: [u8; 3] = [204, 0, 153];
    let dir = TempDir::new("shape-png");
    let out = dir.join("moor");
    let run = cable(&["static", "mooring-seabed", "--out", arg(&out)]);
    expect_code(&run, 0, "static mooring-seabed");
    assert!(
        text(&run.stdout).contains("shape.png"),
        "{}",
        text(&run.stdout)
    );
    let manifest = fs::read_to_string(out.join(".cable-output")).unwrap();
    assert!(manifest.contains("\"shape.png\""), "{manifest}");
    let json: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("static.json")).unwrap()).unwrap();
    let td = &json["touchdown"];
    let (node, x, z) = (
        td["node"].as_u64().unwrap() as usize,
        td["x"].as_f64().unwrap(),
        td["z"].as_f64().unwrap(),
    );
    // The picture's map from metres to pixels: the same shape drawn again
    // (the map depends on the nodes, the bed and the size alone).
    let (_, rows) = csv(&out.join("shape.csv"));
    let shape = cable_plot::shape::StaticShape {
        name: String::new(),
        caption: String::new(),
        end: cable_runtime::End::Fixed,
        nodes: rows.iter().map(|r| [r[1], r[2]]).collect(),
        bed: Some(cable_plot::Bed {
            depth: 100.0,
            slope: [0.0, 0.0],
        }),
    };
    // The marker's node is static.json's touchdown: the first node pressing
    // on the bed is also the first within a millimetre of it.
    assert_eq!(shape.touchdown(), Some(node));
    let (_, view) = cable_plot::shape::render(&shape, cable_plot::shape::SIZE).unwrap();
    let (w, pixels) = decode_png(&out.join("shape.png"));
    assert_eq!(pixels.len(), w * cable_plot::shape::SIZE.1 as usize);
    let at = |(px, py): (f64, f64)| pixels[py.round() as usize * w + px.round() as usize];
    assert_eq!(
        at(view.to_pixel(x, z)),
        TOUCHDOWN,
        "touchdown at ({x}, {z})"
    );
    // Along the bed before the touchdown, the line; under it, the ground.
    assert_eq!(at(view.to_pixel(0.5 * x, -103.0)), GROUND);
    assert_ne!(at(view.to_pixel(x - 20.0, -90.0)), GROUND);

    // `cable plot` draws it again from shape.csv and static.json (the seabed
    // in the shape's plane): the same picture, also once it is gone.
    let drawn = fs::read(out.join("shape.png")).unwrap();
    for remove in [false, true] {
        if remove {
            fs::remove_file(out.join("shape.png")).unwrap();
        }
        expect_code(&cable(&["plot", arg(&out), "--quiet"]), 0, "cable plot");
        assert_eq!(
            fs::read(out.join("shape.png")).unwrap(),
            drawn,
            "removed {remove}"
        );
    }
    let manifest = fs::read_to_string(out.join(".cable-output")).unwrap();
    assert!(manifest.contains("\"shape.png\""), "{manifest}");

    // Without a seabed: the picture, but no ground and no touchdown.
    let file = static_scenario(&dir, "[200.0, -100.0]");
    let out = dir.join("plain");
    expect_code(
        &cable(&["static", arg(&file), "--out", arg(&out)]),
        0,
        "static paper-fixed",
    );
    let (_, pixels) = decode_png(&out.join("shape.png"));
    assert!(!pixels.contains(&GROUND) && !pixels.contains(&TOUCHDOWN));
}

#[test]
fn a_full_stdout_after_the_output_is_written_is_exit_1_and_keeps_it_whole() {
    let dir = TempDir::new("full");
    for (command, files) in [
        (
            "static",
            &["shape.csv", "tensions.csv", "static.json", "shape.png"][..],
        ),
        ("modes", &["modes.csv", "mode_shapes.csv", "mode_nodes.csv"]),
    ] {
        let out = dir.join(command);
        let Some(run) =
            cable_to_full(&[command, "paper-fixed", "--links", "10", "--out", arg(&out)])
        else {
            return; // no /dev/full here
        };
        let stderr = expect_stdout_error(&run, &format!("cable {command} > /dev/full"));
        assert!(
            stderr.contains(&format!(
                "the output in {} is written whole and kept",
                out.display()
            )),
            "{stderr}"
        );
        // The directory is the one a good run writes: its files and manifest.
        let mut names: Vec<String> = fs::read_dir(&out)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        let mut wanted: Vec<String> = files.iter().map(|f| f.to_string()).collect();
        wanted.push(".cable-output".into());
        wanted.sort();
        assert_eq!(names, wanted, "cable {command}");
        let manifest = fs::read_to_string(out.join(".cable-output")).unwrap();
        assert!(manifest.contains("\"complete\": true"), "{manifest}");
    }
    // Nothing staged or swapped beside them.
    let mut left: Vec<String> = fs::read_dir(&dir.0)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left, ["modes", "static"]);
}

#[test]
fn links_on_the_command_line_mend_a_file_before_it_is_checked() {
    let dir = TempDir::new("links-override");
    let init = cable(&["init", "paper-fixed"]);
    let toml: String = text(&init.stdout)
        .lines()
        .map(|l| {
            if l.starts_with("links = ") {
                "links = 0\n".to_owned()
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    let file = dir.join("zero.toml");
    fs::write(&file, toml).unwrap();
    let out = dir.join("out");
    let alone = cable(&["static", arg(&file), "--out", arg(&out)]);
    expect_code(&alone, 2, "links = 0");
    assert!(!out.exists());
    let mended = cable(&["static", arg(&file), "--links", "10", "--out", arg(&out)]);
    expect_code(&mended, 0, "links = 0 with --links 10");
    assert!(
        text(&mended.stdout).contains("10 links"),
        "{}",
        text(&mended.stdout)
    );
    // A bad --links is the command line's, not a line of the file.
    let bad = cable(&[
        "static",
        "paper-fixed",
        "--links",
        "0",
        "--out",
        arg(&dir.join("bad")),
    ]);
    expect_code(&bad, 2, "--links 0");
    assert_eq!(
        text(&bad.stderr),
        "error: paper-fixed: `cable.links`: must be at least 1, got 0 (the value given on the command line)\n"
    );
    assert!(!dir.join("bad").exists());
}

/// A mooring whose anchor is far enough out that the whole line lifts clear
/// of the bed (215 m out, 100 m down, 240 m of line: the catenary leaves the
/// bed at the anchor itself) has no touchdown, at any link count: the
/// anchor's node is held on the bed's surface, to rounding either side of
/// it, and is not a touchdown. With the anchor at 200 m the touchdown is a
/// node of the line, 60 m or so from the anchor, and the summary says that
/// the bed's friction is not in the static solve.
#[test]
fn a_line_lifted_clear_of_the_bed_has_no_touchdown_at_its_anchor() {
    let dir = TempDir::new("lifted");
    for (links, x, grounded) in [
        (50, 215, false),
        (100, 215, false),
        (200, 215, false),
        (50, 200, true),
    ] {
        let preset = cable_scenario::preset_toml("mooring-seabed")
            .unwrap()
            .replace("links = 60 ", &format!("links = {links} "))
            .replace(
                "shape = \"angles\"",
                &format!("shape = \"static\"\nanchor = [{x}.0, -100.0]\n"),
            );
        // The geometric start's angles are not the static start's.
        let file_text: String = {
            let start = preset.find("angles = [").unwrap();
            let end = start + preset[start..].find("]\n").unwrap() + 2;
            format!("{}{}", &preset[..start], &preset[end..])
        };
        let file = dir.join(&format!("lifted-{links}-{x}.toml"));
        fs::write(&file, file_text).unwrap();
        let out = dir.join(&format!("out-{links}-{x}"));
        let run = cable(&["static", arg(&file), "--out", arg(&out)]);
        expect_code(&run, 0, "static");
        let json: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(out.join("static.json")).unwrap()).unwrap();
        let td = &json["touchdown"];
        if grounded {
            let node = td["node"].as_u64().expect("a touchdown") as usize;
            assert!(node < links, "touchdown at node {node} of {links}");
            // The preset's μ = 0.5 is not in the static solve, and it says so.
            assert!(
                text(&run.stdout).contains("friction (μ = 0.5, along the line 0.5) is not in"),
                "{}",
                text(&run.stdout)
            );
        } else {
            assert!(td.is_null(), "{links} links, {x} m: touchdown {td}");
            assert!(
                !text(&run.stdout).contains("on the seabed from node"),
                "{}",
                text(&run.stdout)
            );
        }
    }
}

/// A line laid down a bed sloping toward its anchor pushes the anchor: the
/// grounded stretch is in compression. In the vertical plane the bed holds
/// it, but on a frictionless bed it buckles sideways, so in 3D `cable
/// static` reports the planar equilibrium as unstable out of its plane (its
/// stability check and solve are planar) and says the anchor pushes; the
/// planar run of the same file is stable. `cable modes` warns of the
/// negative `ω²` it finds.
#[test]
fn a_line_pushed_down_a_slope_buckles_out_of_its_plane() {
    let dir = TempDir::new("pushed");
    let preset = cable_scenario::preset_toml("mooring-seabed-3d")
        .unwrap()
        .replace("links = 60 ", "links = 40 ")
        .replace("slope = [0.0, 0.0]", "slope = [-0.2, 0.0]")
        .replace("friction = 0.5 ", "friction = 0.0 ")
        .replace("motion = \"prescribed\"", "motion = \"fixed\"")
        .replace(
            "shape = \"angles\"",
            "shape = \"static\"\nanchor = [150.0, -130.0]\n",
        );
    let file_text: String = {
        let start = preset.find("angles = [").unwrap();
        let end = start + preset[start..].find("]\n").unwrap() + 2;
        preset[..start]
            .lines()
            .chain(preset[end..].lines())
            .filter(|l| !l.starts_with("sway = ") && !l.starts_with("heave = "))
            .map(|l| format!("{l}\n"))
            .collect()
    };
    for dims in [3, 2] {
        let file = dir.join(&format!("pushed-{dims}.toml"));
        fs::write(
            &file,
            file_text.replace("dimensions = 3 ", &format!("dimensions = {dims} ")),
        )
        .unwrap();
        let out = dir.join(&format!("out-{dims}"));
        let run = cable(&["static", arg(&file), "--out", arg(&out)]);
        expect_code(&run, 0, "static");
        let said = text(&run.stdout);
        let json: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(out.join("static.json")).unwrap()).unwrap();
        let axial = json["anchor_axial"].as_f64().expect("an anchored end");
        assert!(axial < -100.0, "the last link's axial force {axial} N");
        assert!(
            said.contains("pushing: the last link is in compression"),
            "{said}"
        );
        if dims == 3 {
            assert_eq!(json["stable"], false, "{said}");
            assert!(said.contains("UNSTABLE out of its plane"), "{said}");
            assert!(
                text(&run.stderr).contains("unstable out of it"),
                "{}",
                text(&run.stderr)
            );
            let modes = cable(&["modes", arg(&file), "--out", arg(&dir.join("modes"))]);
            expect_code(&modes, 0, "modes");
            assert!(
                text(&modes.stderr).contains("with ω² < 0"),
                "{}",
                text(&modes.stderr)
            );
        } else {
            assert_eq!(json["stable"], true, "{said}");
        }
    }
}

/// Under a prescribed path in 3D the shape is solved with the hang-off's
/// start at the origin, and the anchor printed is measured from it: the
/// console names that start, `P_0(0)` (the preset's JONSWAP heave starts
/// the hang-off 0.42 m down), instead of a platform `y = 0` that was never
/// the platform's, and the two add up to the preset's anchor at
/// `(200, −100)`, where shape.csv, in the world frame, ends.
#[test]
fn a_prescribed_start_in_3d_is_named_with_the_anchor_measured_from_it() {
    let dir = TempDir::new("prescribed-start");
    let run = cable(&[
        "static",
        "mooring-seabed-3d",
        "--out",
        arg(&dir.join("out")),
    ]);
    expect_code(&run, 0, "static");
    let said = text(&run.stdout);
    assert!(!said.contains("platform y ="), "{said}");
    let numbers = |after: &str| -> Vec<f64> {
        let start = said.find(after).unwrap_or_else(|| panic!("{said}")) + after.len();
        let end = start + said[start..].find(')').unwrap();
        said[start..end]
            .split(',')
            .map(|v| v.trim().parse().unwrap())
            .collect()
    };
    let p0 = numbers("prescribed start P_0(0) = (");
    let anchor = numbers("fixed end held at (");
    assert!(p0[2] < -0.4 && p0[2] > -0.43, "{said}");
    assert!((anchor[0] + p0[0] - 200.0).abs() < 1e-9, "{said}");
    assert!((anchor[1] + p0[2] + 100.0).abs() < 1e-6, "{said}");
    // shape.csv is in the world frame: from P_0(0) to the anchor on the bed.
    let (_, rows) = csv(&dir.join("out/shape.csv"));
    let (first, last) = (&rows[0], &rows[rows.len() - 1]);
    assert!((first[3] - p0[2]).abs() < 1e-6, "{first:?}");
    assert!(
        (last[1] - 200.0).abs() < 1e-9 && (last[3] + 100.0).abs() < 1e-9,
        "{last:?}"
    );
    // static.json names that origin, and `cable plot` draws shape.png again
    // from the two frames: the same picture.
    let out = dir.join("out");
    let json: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("static.json")).unwrap()).unwrap();
    let origin = json["plane_origin"][2].as_f64().expect("plane_origin");
    assert!((origin - p0[2]).abs() < 1e-6, "{json}");
    assert_eq!(
        origin, first[3],
        "shape.csv's hang-off is the plane's origin"
    );
    let drawn = fs::read(out.join("shape.png")).unwrap();
    fs::remove_file(out.join("shape.png")).unwrap();
    expect_code(&cable(&["plot", arg(&out), "--quiet"]), 0, "cable plot");
    assert!(
        fs::read(out.join("shape.png")).unwrap() == drawn,
        "redrawn differently"
    );
}

/// The preset's line with a static start anchored at `x` on the bed, its
/// platform held (`fixed`) or heaving.
fn near_slack(dir: &TempDir, x: f64, fixed: bool) -> PathBuf {
    let mut text = cable_scenario::preset_toml("mooring-seabed")
        .unwrap()
        .replace(
            "shape = \"angles\"",
            &format!("shape = \"static\"\nanchor = [{x:?}, -100.0]\n"),
        );
    let start = text.find("angles = [").unwrap();
    let end = start + text[start..].find("]\n").unwrap() + 2;
    text.replace_range(start..end, "");
    if fixed {
        text = text
            .replace("motion = \"heave\"", "motion = \"fixed\"")
            .replace(
                "kind = \"jonswap\", hs = 3.0, tp = 9.0, seed = 1",
                "kind = \"none\"",
            );
    }
    let file = dir.join(&format!("slack-{x}-{fixed}.toml"));
    fs::write(&file, text).unwrap();
    file
}

/// Near slack the line hangs almost straight down to the bed: the static
/// solve finds it with the platform risen to that load (it used to fail),
/// and the top tension is then the weight of what hangs, `w (h − y)` (H
/// near zero; the joint springs bending the line onto the bed and the
/// lumped nodes shift it by about 1 %). A line longer than the way straight
/// down and along the bed to the anchor is slack, and its error says so.
#[test]
fn a_line_near_slack_is_solved_and_a_slack_one_is_named() {
    let dir = TempDir::new("slack");
    let w = 9.81 * (7850.0 - 1025.0) * std::f64::consts::PI * 0.01f64.powi(2);
    let out = dir.join("out");
    let run = cable(&[
        "static",
        arg(&near_slack(&dir, 138.0, false)),
        "--out",
        arg(&out),
    ]);
    expect_code(&run, 0, "static near slack");
    let json: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("static.json")).unwrap()).unwrap();
    let y = json["platform"]["y"].as_f64().unwrap();
    let top = json["top_tension"].as_f64().unwrap();
    assert!(json["stable"].as_bool().unwrap(), "{json}");
    assert!(json["touchdown"]["node"].is_u64(), "{json}");
    let hanging = w * (100.0 - y);
    assert!(
        (top / hanging - 1.0).abs() < 0.02,
        "top {top} N, w (h − y) {hanging} N"
    );
    for (x, fixed, excess) in [(139.9, true, "0.100"), (137.4, false, "0.188")] {
        let out = dir.join(&format!("out-{x}"));
        let run = cable(&[
            "static",
            arg(&near_slack(&dir, x, fixed)),
            "--out",
            arg(&out),
        ]);
        expect_code(&run, 2, "static of a slack line");
        let said = text(&run.stderr);
        assert!(
            said.contains(&format!(
                "the line is slack: its 240.000 m are {excess} m more"
            )),
            "{said}"
        );
        assert!(!out.exists(), "{} was written", out.display());
    }
    // An anchor out of reach is the anchor's fault: `check` names its line.
    let far = near_slack(&dir, 300.0, true);
    let run = cable(&["check", arg(&far)]);
    expect_code(&run, 2, "check of an anchor out of reach");
    let said = text(&run.stderr);
    let solved = cable(&["static", arg(&far), "--out", arg(&dir.join("far"))]);
    expect_code(&solved, 2, "static of an anchor out of reach");
    let solved = text(&solved.stderr);
    assert!(
        solved.contains("`initial.anchor`: no static equilibrium"),
        "{solved}"
    );
    let line = fs::read_to_string(&far)
        .unwrap()
        .lines()
        .position(|l| l.starts_with("anchor = "))
        .unwrap()
        + 1;
    assert!(
        said.contains(&format!(
            ":{line}: `initial.anchor`: no static initial shape"
        )),
        "{said}"
    );
    assert!(
        solved.contains(&format!(":{line}: `initial.anchor`")),
        "{solved}"
    );
}
