//! The seabed and the touchdown in the pictures of a run whose `run.json`
//! has a `[seabed]`: a line down to a bed 60 m down and along it, its
//! touchdown moving out by two nodes a second, planar and 3D (the same line
//! turned to a heading of 30°).
//! - `frames.png`: the sandy ground under the bed's line across the side
//!   view, and each configuration's touchdown marked where its node is; in
//!   the 3D picture the touchdown in all three views and the patch of bed
//!   tinted in the oblique view; neither without a seabed.
//! - `animation.gif`: the ground in every frame, the touchdown of the first
//!   and the last frame where their nodes are (and the first one's marker
//!   gone from the last frame).
//! - `viewer.html`: the seabed and every frame's touchdown in its data.

use crate::common;

use std::fs;

use cable_plot::{PlotOptions, Rendered};
use common::bed::{DEPTH, HEADING, NODES, ROWS, node, point3, touchdown, write_run};
use common::{Image, TempDir, distance, read_gif, read_png};

/// `colour::SEABED`, `colour::SEABED_LINE` and `colour::TOUCHDOWN`.
const GROUND: [u8; 3] = [255, 204, 153];
const BED_LINE: [u8; 3] = [153, 102, 51];
const TOUCHDOWN: [u8; 3] = [204, 0, 153];

fn render(tag: &str, three: bool, bed: bool) -> (TempDir, Rendered) {
    let dir = TempDir::new(tag);
    write_run(dir.path(), three, bed);
    let opts = PlotOptions {
        gif_size: (480, 360),
        ..PlotOptions::default()
    };
    let r = cable_plot::render(dir.path(), &opts).unwrap();
    (dir, r)
}

fn count(image: &Image, c: [u8; 3]) -> usize {
    image.find(|p| p == c).len()
}

#[test]
fn frames_png_draws_the_ground_under_the_bed_and_marks_each_touchdown() {
    let (_dir, r) = render("planar", false, true);
    let image = read_png(&r.frames_png);
    let view = r.frames_view;
    assert_eq!(r.overlay_times, [0.0, 1.0, 2.0, 3.0, 4.0]);
    // The axes reach below the bed, and the ground fills that strip
    // across the picture, below the bed's line.
    let bottom = view.z_range.0;
    assert!(bottom < -DEPTH - 2.0, "the axes stop at z = {bottom}");
    let below = 0.5 * (-DEPTH + bottom);
    for x in [view.x_range.0 + 0.5, 20.0, 60.0, 119.0] {
        let (px, py) = view.to_pixel(x, below);
        assert_eq!(
            image.around((px, py), 2),
            vec![GROUND; 25],
            "ground at x = {x}"
        );
        // The line: where no cable lies on it (left of the first
        // touchdown), and the sand just below it.
        if x < 35.0 {
            let (px, py) = view.to_pixel(x, -DEPTH);
            let c = image.at(px.round() as i64, py.round() as i64).unwrap();
            assert!(distance(c, BED_LINE) < 60, "bed line at x = {x}: {c:?}");
        }
    }
    // Above the bed, white between the grid lines and the cable.
    let (px, py) = view.to_pixel(107.5, -DEPTH + 12.5);
    assert_eq!(image.around((px, py), 1), vec![[255; 3]; 9]);
    // Each configuration's touchdown: a diamond filled in its colour.
    for i in 0..ROWS {
        let (x, z) = node(i, touchdown(i));
        let at = view.to_pixel(x, z);
        assert_eq!(
            image.around(at, 1),
            vec![TOUCHDOWN; 9],
            "touchdown of row {i}"
        );
    }
    // Without a seabed: no ground and no touchdown.
    let (_dir, r) = render("planar-none", false, false);
    let image = read_png(&r.frames_png);
    assert_eq!(count(&image, GROUND), 0);
    assert_eq!(count(&image, TOUCHDOWN), 0);
}

#[test]
fn frames_png_of_a_3d_run_draws_the_bed_in_each_view() {
    let (_dir, r) = render("three", true, true);
    let image = read_png(&r.frames_png);
    let [side, plan, oblique] = [r.frames_panes[0], r.frames_panes[1], r.frames_panes[2]];
    for (name, pane) in [("side", side), ("plan", plan), ("oblique", oblique)] {
        for i in 0..ROWS {
            let at = pane.to_pixel(point3(i, touchdown(i)));
            assert_eq!(image.around(at, 1), vec![TOUCHDOWN; 9], "{name}: row {i}");
        }
    }
    // From the side: the ground below the bed's trace, across the view.
    let bottom = side.view.z_range.0;
    assert!(bottom < -DEPTH - 2.0);
    for x in [10.0, 50.0, 100.0] {
        let at = side.to_pixel([x, 0.0, 0.5 * (-DEPTH + bottom)]);
        assert_eq!(image.around(at, 2), vec![GROUND; 25], "side, x = {x}");
    }
    // In the oblique view the patch under the box is tinted (the sand at
    // 45 % over white), here in the middle of a cell between its rules (an
    // eighth of the box apart; the box is the line's extent padded by 4 %)
    // and off the cable; from above the bed is not drawn.
    let tinted = |c: [u8; 3]| distance(c, [255, 232, 209]) < 12;
    let padded = |hi: f64, f: f64| -0.04 * hi + f * 1.08 * hi;
    let r_end = 5.0 * (NODES - 1) as f64;
    let (s, c) = HEADING.to_radians().sin_cos();
    let cell = [
        padded(r_end * c, 4.5 / 8.0),
        padded(r_end * s, 2.5 / 8.0),
        -DEPTH,
    ];
    let patch = oblique.to_pixel(cell);
    assert!(
        image.around(patch, 2).into_iter().all(tinted),
        "oblique patch"
    );
    let above = plan.to_pixel(cell);
    assert!(
        !image.around(above, 3).into_iter().any(tinted),
        "plan view tinted"
    );
    let (_none_dir, none) = render("three-none", true, false);
    let image = read_png(&none.frames_png);
    assert_eq!(count(&image, GROUND), 0);
    assert_eq!(count(&image, TOUCHDOWN), 0);
    assert!(image.find(tinted).is_empty());
}

#[test]
fn the_animation_draws_the_ground_and_each_frame_s_touchdown() {
    for three in [false, true] {
        let (_dir, r) = render(if three { "gif3" } else { "gif" }, three, true);
        let gif = read_gif(&r.animation_gif);
        let pixel = |i: usize| {
            let (u, v) = r.animation_projection.project(point3(i, touchdown(i)));
            let (u, v) = if three { (u, v) } else { node(i, touchdown(i)) };
            r.animation_view.to_pixel(u, v)
        };
        let (first, last) = (&gif.frames[0], &gif.frames[gif.frames.len() - 1]);
        // From the side the ground; in the oblique view the patch's rules.
        for frame in [first, last] {
            let ground = count(frame, GROUND);
            assert!(
                ground > if three { 300 } else { 5000 },
                "3D {three}: {ground}"
            );
        }
        assert_eq!(
            first.around(pixel(0), 1),
            vec![TOUCHDOWN; 9],
            "3D {three}: first"
        );
        assert_eq!(
            last.around(pixel(ROWS - 1), 1),
            vec![TOUCHDOWN; 9],
            "3D {three}: last"
        );
        // The first frame's marker is gone from the last frame.
        assert!(
            !last.around(pixel(0), 1).contains(&TOUCHDOWN),
            "3D {three}: the first touchdown is still drawn"
        );
    }
}

#[test]
fn the_viewer_s_data_has_the_seabed_and_every_touchdown() {
    for three in [false, true] {
        let (_dir, r) = render(if three { "page3" } else { "page" }, three, true);
        let page = fs::read_to_string(&r.viewer_html).unwrap();
        let json = page
            .split("<script type=\"application/json\" id=\"data\">")
            .nth(1)
            .and_then(|rest| rest.split("</script>").next())
            .unwrap();
        let data: serde_json::Value = serde_json::from_str(json).unwrap();
        let bed = &data["seabed"];
        assert_eq!(bed["depth"].as_f64(), Some(DEPTH));
        assert_eq!(bed["slope"][0].as_f64(), Some(0.0));
        assert_eq!(bed["slope"][1].as_f64(), Some(0.0));
        assert_eq!(bed["near"], true);
        let expected: Vec<usize> = (0..ROWS).map(touchdown).collect();
        assert_eq!(data["touchdown"], serde_json::json!(expected), "3D {three}");
        // The bounds reach down to the bed.
        let z_low = &data["bounds"][if three { 4 } else { 2 }];
        assert_eq!(z_low.as_f64(), Some(-DEPTH));
        let (_dir, r) = render(if three { "page3-none" } else { "page-none" }, three, false);
        let page = fs::read_to_string(&r.viewer_html).unwrap();
        assert!(!page.contains("\"seabed\":") && !page.contains("\"touchdown\":"));
    }
}
