//! `[seabed]` and `[end] contact_area`: `cable check` refuses each bad value
//! and each start that does not fit the bed with exit code 2, naming the
//! field; the seabed presets check.

use std::path::PathBuf;
use std::process::Output;

use super::{check, preset, rejected, set};
use crate::common::{cable, expect_code, text};

/// `text` with `[seabed]`'s `key = …` line replaced by `new`.
fn set_bed(text: &str, key: &str, new: &str) -> String {
    let bed = text.find("\n[seabed]\n").expect("a [seabed] table") + 1;
    let (head, tail) = text.split_at(bed);
    head.to_string() + &set(tail, &format!("{key} = "), new)
}

#[test]
fn the_seabed_presets_check() {
    for name in ["mooring-seabed", "mooring-seabed-3d"] {
        let out = cable(&["check", name]);
        expect_code(&out, 0, &format!("cable check {name}"));
        assert!(text(&out.stdout).contains(&format!("ok: `{name}`")));
        expect_code(&check(name, &preset(name)).1, 0, "its init file");
    }
}

#[test]
fn bad_values_of_the_bed_are_rejected_naming_each() {
    let base = preset("mooring-seabed");
    for (tag, key, new, field, says) in [
        (
            "bed-stiffness",
            "stiffness",
            "stiffness = -3e6",
            "seabed.stiffness",
            "must be positive and finite, got -3000000",
        ),
        (
            "bed-stiffness-zero",
            "stiffness",
            "stiffness = 0.0",
            "seabed.stiffness",
            "a bed without stiffness holds nothing up",
        ),
        (
            "bed-slope",
            "slope",
            "slope = [nan, 0.0]",
            "seabed.slope",
            "must be finite, got [NaN, 0]",
        ),
        (
            "bed-friction",
            "friction",
            "friction = -0.5",
            "seabed.friction",
            "must be finite and not negative, got -0.5",
        ),
        (
            "bed-friction-velocity",
            "friction_velocity",
            "friction_velocity = 0.0",
            "seabed.friction_velocity",
            "must be positive and finite, got 0",
        ),
        (
            "bed-slope-y",
            "slope",
            "slope = [0.0, 0.1]",
            "seabed.slope",
            "dimensions = 3",
        ),
        (
            "bed-unknown",
            "damping",
            "dampening = 3e5",
            "seabed.dampening",
            "unknown field",
        ),
    ] {
        let stderr = rejected(tag, &set_bed(&base, key, new), field);
        assert!(stderr.contains(says), "{tag}: {stderr}");
    }
}

#[test]
fn an_anchor_above_the_bed_is_rejected_with_its_height() {
    // paper-fixed's L ends at (120, −120): 30 m above a bed 150 m down.
    let toml = preset("paper-fixed") + "\n[seabed]\ndepth = 150.0\n";
    let stderr = rejected("bed-anchor", &toml, "initial");
    assert!(
        stderr.contains("at (x, z) = (120, -120) m, is 30 m above the seabed"),
        "{stderr}"
    );
    let on_bed = preset("paper-fixed") + "\n[seabed]\ndepth = 120.0\n";
    expect_code(
        &check("bed-anchor-on", &on_bed).1,
        0,
        "an anchor on the bed",
    );
}

#[test]
fn a_start_below_the_bed_is_rejected_naming_the_first_node() {
    // 1 m higher, the bed buries the touchdown (node 37) and every node after it.
    let toml = set_bed(&preset("mooring-seabed"), "depth", "depth = 99.0");
    let stderr = rejected("bed-buried", &toml, "initial.shape");
    assert!(
        stderr.contains("node 37 (nodes 0 to 60 from the hang-off) is at (x, z) = (108, -100) m, 1 m below the bed"),
        "{stderr}"
    );
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
}

#[test]
fn a_static_shape_anchored_above_the_bed_is_rejected() {
    let toml = set(&preset("paper-fixed"), "shape = ", r#"shape = "static""#);
    let toml = set(
        &toml,
        "angle_rate = ",
        "angle_rate = 0.0\nanchor = [120.0, -100.0]",
    );
    let toml = toml + "\n[seabed]\ndepth = 120.0\n";
    let stderr = rejected("bed-static", &toml, "initial.anchor");
    assert!(stderr.contains("20 m above the seabed"), "{stderr}");
}

#[test]
fn a_contact_area_without_a_bed_is_rejected() {
    let toml = set(
        &preset("paper-fixed"),
        "kind = \"fixed\"",
        "kind = \"fixed\"\ncontact_area = 0.5",
    );
    let stderr = rejected("bed-area", &toml, "end.contact_area");
    assert!(stderr.contains("[seabed]"), "{stderr}");
}

/// An end on the bed needs contact area: without it the end's node, under
/// the end's weight, sinks through the bed. Zero and negative areas are
/// refused, naming the field.
#[test]
fn an_end_without_contact_area_is_rejected() {
    for (tag, area, says) in [
        (
            "bed-area-zero",
            "0.0",
            "an end without contact area takes no load",
        ),
        (
            "bed-area-negative",
            "-0.04",
            "must be positive and finite, got -0.04",
        ),
    ] {
        let toml = set(
            &preset("mooring-seabed"),
            "# contact_area = ",
            &format!("contact_area = {area}"),
        );
        let stderr = rejected(tag, &toml, "end.contact_area");
        assert!(stderr.contains(says), "{tag}: {stderr}");
    }
}

/// `cable static` of `toml`, written to a file in a temporary directory
/// (kept while the first value lives): the file, the output directory and
/// the run, which succeeded.
/// `toml` (a preset's, started from its `angles`) started from the static
/// shape instead, with its fixed end held at `anchor`.
fn static_start(toml: &str, anchor: &str) -> String {
    let toml = set(
        toml,
        "shape = ",
        &format!("shape = \"static\"\nanchor = {anchor}"),
    );
    let start = toml.find("angles = [").unwrap();
    let end = start + toml[start..].find("]\n").unwrap() + 2;
    format!("{}{}", &toml[..start], &toml[end..])
}

fn solved(tag: &str, toml: &str) -> (crate::common::TempDir, PathBuf, PathBuf, Output) {
    let dir = crate::common::TempDir::new(tag);
    let file = dir.join("scenario.toml");
    std::fs::write(&file, toml).unwrap();
    let shape = dir.join("out");
    let run = cable(&[
        "static",
        file.to_str().unwrap(),
        "--out",
        shape.to_str().unwrap(),
    ]);
    expect_code(&run, 0, "cable static");
    (dir, file, shape, run)
}

/// A 3D anchored line over a bed that rises across its vertical plane:
/// `cable check` takes it, and `cable static` solves it in space, the
/// grounded part slid downhill (toward −y) off the plane and resting on the
/// sloped bed; `cable modes` refuses it, naming the field.
#[test]
fn an_anchored_line_on_a_bed_sloping_across_its_plane_is_solved_in_space() {
    let toml = set_bed(&preset("mooring-seabed-3d"), "slope", "slope = [0.0, 0.05]");
    // The anchor measured from the hang-off's prescribed start (0.4175 m
    // down): on the bed, 100 m below the hang-off's equilibrium.
    let toml = static_start(&toml, "[200.0, -99.58249521602106]");
    let (_, out) = check("bed-across", &toml);
    expect_code(&out, 0, "cable check");
    let (_dir, file, shape, run) = solved("bed-across", &toml);
    assert!(
        text(&run.stdout).contains("in space"),
        "{}",
        text(&run.stdout)
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(shape.join("static.json")).unwrap()).unwrap();
    assert_eq!(json["solved_in_space"], true);
    assert_eq!(json["stable"], true);
    let csv = std::fs::read_to_string(shape.join("shape.csv")).unwrap();
    let nodes: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    let td = json["touchdown"]["node"].as_u64().unwrap() as usize;
    // node, x, y, z: the grounded nodes lie on the bed, z = −100 + 0.05 y
    // (to its penetration under their weight, < 1 mm), downhill of the plane.
    for node in &nodes[td + 1..nodes.len() - 1] {
        let bed = -100.0 + 0.05 * node[2];
        assert!(node[3] < bed && node[3] > bed - 1e-3, "{node:?}");
        assert!(node[2] < -0.05, "{node:?}");
    }
    let end = nodes.last().unwrap();
    assert!(
        (end[1] - 200.0).abs() < 1e-8 && end[2].abs() < 1e-8,
        "{end:?}"
    );
    // `cable plot` draws shape.png again from the files, the same bytes.
    let drawn = std::fs::read(shape.join("shape.png")).unwrap();
    std::fs::remove_file(shape.join("shape.png")).unwrap();
    let plot = cable(&["plot", shape.to_str().unwrap()]);
    expect_code(&plot, 0, "cable plot");
    assert!(std::fs::read(shape.join("shape.png")).unwrap() == drawn);
    let modes = cable(&["modes", file.to_str().unwrap()]);
    expect_code(&modes, 2, "cable modes");
    assert!(
        text(&modes.stderr).contains("`seabed.slope`"),
        "{}",
        text(&modes.stderr)
    );
}

/// A free end on a bed sloping across its shape's plane: the refusal names
/// the heading that turns the plane downhill, and with it the static shape
/// solves, laid down the slope (here toward `+y`).
#[test]
fn a_free_end_on_a_bed_sloping_across_its_plane_is_told_the_downhill_heading() {
    let toml = preset("paper-free-3d") + "\n[seabed]\ndepth = 100.0\nslope = [0.0, -0.1]\n";
    let toml = set(&toml, "shape = ", "shape = \"static\"");
    let stderr = rejected("free-across", &toml, "initial.shape");
    assert!(stderr.contains("`[initial] heading = 90`"), "{stderr}");
    let toml = set(&toml, "heading = ", "heading = 90.0");
    let (_, out) = check("free-downhill", &toml);
    expect_code(&out, 0, "cable check with the heading it named");
    let (_dir, _, shape, _) = solved("free-downhill", &toml);
    let csv = std::fs::read_to_string(shape.join("shape.csv")).unwrap();
    let last: Vec<f64> = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    // node, x, y, z: the end lies far down the slope toward +y, on the bed.
    assert!(last[1].abs() < 1e-9 && last[2] > 100.0, "{csv}");
    assert!((last[3] - (-100.0 - 0.1 * last[2])).abs() < 0.01, "{csv}");
}

/// The planar model under a prescribed heave solves its static shape from
/// the hang-off's start (the preset's JONSWAP heave starts it 0.4175 m
/// down), and `initial.anchor` is measured from there, as in 3D. An anchor
/// given on the bed itself lies that far inside it where the run holds it:
/// `cable check` refuses it, naming the anchor that puts the end on the
/// bed, and with that one `cable static` says from where the shape is
/// measured instead of printing that frame's `y = 0` as the platform's.
/// Before, the planar check passed the buried anchor, and the static solve
/// returned the bed's 50 kN push on it as the anchor tension.
#[test]
fn a_planar_prescribed_heave_measures_the_static_anchor_from_its_start() {
    let toml = set(
        &preset("mooring-seabed-3d"),
        "dimensions = ",
        "dimensions = 2",
    );
    let toml = set(&toml, "sway = ", "");
    let toml = static_start(&toml, "[200.0, -100.0]");
    let stderr = rejected("prescribed-2d", &toml, "initial.anchor");
    assert!(
        stderr.contains("0.417505 m below the seabed")
            && stderr.contains("`anchor = [200, -99.58249521602106]`"),
        "{stderr}"
    );
    let toml = set(&toml, "anchor = ", "anchor = [200.0, -99.58249521602106]");
    let (_dir, _file, _shape, run) = solved("prescribed-2d", &toml);
    let said = text(&run.stdout);
    assert!(
        said.contains("prescribed y(0) = 0.417505 m (down), from which the anchor above")
            && !said.contains("platform y ="),
        "{said}"
    );
    let anchor: f64 = said
        .split("anchor tension ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("{said}"));
    assert!(anchor < 5e3, "the bed pushes on a buried anchor: {said}");
}

/// 330 m of line for an anchor 256 m off, down a frictionless static bed
/// sloping 0.3 toward the anchor: the slack has nowhere to lie and the
/// static shape has no equilibrium. `cable check` says so as `cable run`
/// does (it said `ok`, and the run then refused it), and both name the
/// line of `shape = "static"`.
#[test]
fn a_static_start_without_equilibrium_is_refused_by_check_as_by_run_with_its_line() {
    let toml = preset("mooring-seabed-3d");
    let toml = set(&toml, "length = ", "length = 330.0");
    let toml = set(&toml, "motion = ", "motion = \"fixed\"");
    let toml = set(&toml, "sway = ", "");
    let toml = set(&toml, "heave = ", "");
    let toml = set_bed(&toml, "slope", "slope = [-0.3, 0.0]");
    let toml = static_start(&toml, "[200.0, -160.0]");
    let line = toml[..toml.find("shape = \"static\"").unwrap()]
        .matches('\n')
        .count()
        + 1;
    let said = rejected("no-equilibrium", &toml, "initial.shape");
    assert!(
        said.contains(&format!(
            "s.toml:{line}: `initial.shape`: no static initial shape"
        )),
        "{said}"
    );
    let dir = crate::common::TempDir::new("no-equilibrium-run");
    let file = dir.join("s.toml");
    std::fs::write(&file, &toml).unwrap();
    let out = dir.join("out");
    let run = cable(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    expect_code(&run, 2, "cable run");
    assert!(
        text(&run.stderr).contains(&format!("s.toml:{line}: `initial.shape`")),
        "{}",
        text(&run.stderr)
    );
    assert!(!out.exists());
}

/// A free end's static summary under a prescribed motion says from where
/// the geometry is measured without an anchor it has not.
#[test]
fn a_free_end_s_static_summary_names_no_anchor() {
    let toml = set(
        &preset("tether-crossflow"),
        "shape = ",
        "shape = \"static\"",
    );
    let toml = set(&toml, "duration = ", "duration = 1.0");
    let (_dir, _file, _shape, run) = solved("free-static", &toml);
    let said = text(&run.stdout);
    assert!(
        said.contains("from which static.json's geometry is measured") && !said.contains("anchor"),
        "{said}"
    );
}
