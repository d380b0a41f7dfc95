//! The pictures of a 3D run: a helix hung from the origin, a cone of one
//! and a half turns that turns about z over the frames. Each view of
//! `frames.png` and each frame of `animation.gif` shows the cable where its
//! projection of the frames puts it, and nothing where none goes.

use crate::common;

use cable_plot::{OBLIQUE_VIEW, Pane, PlotOptions, Projection, Rendered};
use common::{HELIX_DEPTH, HELIX_RADIUS, Image, TempDir, distance, helix, saturation};

fn render(tag: &str, end: &str, moving: bool, opts: &PlotOptions) -> (TempDir, Rendered) {
    let dir = TempDir::new(tag);
    common::write_helix_run(dir.path(), end, moving);
    let rendered =
        cable_plot::render(dir.path(), opts).unwrap_or_else(|e| panic!("render failed: {e}"));
    (dir, rendered)
}

/// The fractions of the cable sampled, clear of the markers at its ends.
const ALONG: [f64; 6] = [0.2, 0.35, 0.5, 0.6, 0.7, 0.8];

/// The pixel within `r` of where `pane` puts `p` that `score` likes most.
fn best(
    image: &Image,
    pane: &Pane,
    p: [f64; 3],
    r: i64,
    score: impl Fn([u8; 3]) -> i64,
) -> [u8; 3] {
    image
        .around(pane.to_pixel(p), r)
        .into_iter()
        .max_by_key(|&c| score(c))
        .expect("the point is inside the picture")
}

/// Points inside the box around the helix that no configuration comes
/// near in the view `k` (side, plan, oblique). The helix is a cone: `u` of
/// the way down, it is `u · HELIX_RADIUS` from the z axis.
fn clear_of_the_cable(k: usize) -> Vec<[f64; 3]> {
    let (r, d) = (HELIX_RADIUS, HELIX_DEPTH);
    match k {
        // A fifth of the way down, four times the cone's radius out.
        0 => vec![[0.8 * r, 0.0, -0.2 * d], [-0.8 * r, 0.0, -0.2 * d]],
        // The corners of the plan, outside the circle the helix keeps within.
        1 => vec![
            [0.95 * r, 0.95 * r, -0.5 * d],
            [-0.95 * r, -0.95 * r, -0.5 * d],
            [0.95 * r, -0.95 * r, -0.5 * d],
        ],
        // Near the top, further right or left than any part of the cone
        // (1.3 r across, where the cone is at most r wide).
        _ => vec![
            [0.95 * r, -0.95 * r, -0.1 * d],
            [-0.95 * r, 0.95 * r, -0.1 * d],
        ],
    }
}

#[test]
fn frames_png_shows_the_side_plan_and_oblique_views() {
    let opts = PlotOptions {
        interval: Some(1.0),
        ..PlotOptions::default()
    };
    let (_dir, r) = render("frames3d", "free", false, &opts);
    let image = common::read_png(&r.frames_png);
    assert_eq!((image.width, image.height), opts.frames_size);
    assert_eq!(r.overlay_times, vec![0.0, 1.0, 2.0, 3.0]);
    let projections: Vec<Projection> = r.frames_panes.iter().map(|p| p.projection).collect();
    assert_eq!(
        projections,
        [
            Projection::SIDE,
            Projection::PLAN,
            Projection::oblique(OBLIQUE_VIEW.0, OBLIQUE_VIEW.1)
        ]
    );
    assert_eq!(r.frames_view, r.frames_panes[0].view);
    for (k, pane) in r.frames_panes.iter().enumerate() {
        // Equal scale within each view.
        let (mx, mz) = pane.view.metres_per_pixel();
        assert!(
            (mx / mz - 1.0).abs() < 0.005,
            "view {k}: {mx} vs {mz} m per pixel"
        );
        // Each configuration is drawn (the time colours have no greys).
        for &t in &r.overlay_times {
            for u in ALONG {
                let p = helix(t, u);
                let c = best(&image, pane, p, 1, |c| i64::from(saturation(c)));
                assert!(
                    saturation(c) > 60,
                    "view {k}, t = {t}: no cable colour near {:?} ({u} along), found {c:?}",
                    pane.to_pixel(p)
                );
            }
        }
        // Where no configuration goes there is no colour.
        for p in clear_of_the_cable(k) {
            let c = best(&image, pane, p, 2, |c| i64::from(saturation(c)));
            assert!(saturation(c) < 20, "view {k}: colour {c:?} at {p:?}");
        }
    }
    // The views do not overlap.
    let boxes: Vec<(f64, f64, f64, f64)> = r
        .frames_panes
        .iter()
        .map(|p| {
            let v = &p.view;
            (
                v.px.0.min(v.px.1),
                v.px.0.max(v.px.1),
                v.py.0.min(v.py.1),
                v.py.0.max(v.py.1),
            )
        })
        .collect();
    for a in 0..3 {
        for b in a + 1..3 {
            let (p, q) = (boxes[a], boxes[b]);
            let apart = p.1 <= q.0 || q.1 <= p.0 || p.3 <= q.2 || q.3 <= p.2;
            assert!(apart, "views {a} and {b} overlap: {p:?} {q:?}");
        }
    }
}

#[test]
fn animation_gif_shows_the_oblique_view_of_each_frame() {
    let opts = PlotOptions::default();
    let (_dir, r) = render("gif3d", "fixed", false, &opts);
    assert_eq!(r.animation_projection, Projection::oblique_view());
    let gif = common::read_gif(&r.animation_gif);
    assert_eq!((gif.width, gif.height), opts.gif_size);
    // 3 s at real time and 12.5 fps: every 0.08 s, the nearest of the
    // 0.05 s rows.
    assert_eq!(r.animation.frames, 38);
    assert_eq!(gif.frames.len(), 38);
    let pane = Pane {
        projection: r.animation_projection,
        view: r.animation_view,
    };
    let (mx, mz) = pane.view.metres_per_pixel();
    assert!((mx / mz - 1.0).abs() < 0.01, "{mx} vs {mz} m per pixel");
    let cable = [0u8, 51, 153];
    for frame in [0usize, 19, 37] {
        let t = (frame as f64 * r.animation.step / 0.05).round() * 0.05;
        for u in ALONG {
            let c = best(&gif.frames[frame], &pane, helix(t, u), 1, |c| {
                -(distance(c, cable) as i64)
            });
            assert_eq!(c, cable, "frame {frame} (t = {t}): no cable {u} along");
        }
        for p in clear_of_the_cable(2) {
            let c = best(&gif.frames[frame], &pane, p, 2, |c| {
                i64::from(saturation(c))
            });
            assert!(saturation(c) < 20, "frame {frame}: colour {c:?} at {p:?}");
        }
    }
}

#[test]
fn series_png_and_the_viewer_of_a_3d_run() {
    let opts = PlotOptions {
        series_size: (900, 800),
        ..PlotOptions::default()
    };
    for moving in [false, true] {
        let (_dir, r) = render("series3d", "free", moving, &opts);
        let image = common::read_png(&r.series_png);
        assert_eq!((image.width, image.height), (900, 800));
        let coloured = image.find(|c| saturation(c) > 80).len();
        assert!(coloured > 2000, "{coloured} coloured pixels");
        // The page holds every node of every frame, x, y and z.
        let html = std::fs::read_to_string(&r.viewer_html).unwrap();
        let json = html
            .split("<script type=\"application/json\" id=\"data\">")
            .nth(1)
            .and_then(|rest| rest.split("</script>").next())
            .expect("the page's data");
        let data: serde_json::Value = serde_json::from_str(json).unwrap();
        assert_eq!(data["dimensions"], 3);
        let view: Vec<f64> = data["view"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        assert_eq!(view, [OBLIQUE_VIEW.0, OBLIQUE_VIEW.1]);
        let rows = data["xyz"].as_array().unwrap();
        assert_eq!(rows.len(), common::HELIX_ROWS);
        assert_eq!(
            rows[0].as_array().unwrap().len(),
            3 * (common::HELIX_LINKS + 1)
        );
        // The last node of the last row, in millimetres.
        let last = rows[rows.len() - 1].as_array().unwrap();
        let tip = helix(3.0, 1.0).map(|v| (v * 1000.0).round());
        let n = last.len();
        let found: Vec<f64> = last[n - 3..].iter().map(|v| v.as_f64().unwrap()).collect();
        assert_eq!(found, tip);
        assert!(!html.contains("http://") && !html.contains("https://"));
    }
}

#[test]
fn a_planar_run_keeps_its_single_side_view() {
    let dir = TempDir::new("planar-panes");
    common::write_known_run(dir.path(), "free");
    let r = cable_plot::render(dir.path(), &PlotOptions::default()).unwrap();
    assert_eq!(r.frames_panes.len(), 1);
    assert_eq!(r.frames_panes[0].projection, Projection::SIDE);
    assert_eq!(r.frames_panes[0].view, r.frames_view);
    assert_eq!(r.animation_projection, Projection::SIDE);
}
