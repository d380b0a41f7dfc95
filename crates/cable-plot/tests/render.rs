//! The pictures of a small known run: a straight 50 m cable hung from the
//! origin at -30° until 0.7 s, straight down until 1.4 s, then at -150°.
//! Each image decodes at its size, and its pixels show the cable where the
//! frames put it and background where they do not.

use crate::common;

use cable_plot::{PlotError, PlotOptions, Rendered, View};
use common::{Image, TempDir, along, angle_at, distance, luminance, saturation};

fn render(tag: &str, end: &str, opts: &PlotOptions) -> (TempDir, Rendered) {
    let dir = TempDir::new(tag);
    common::write_known_run(dir.path(), end);
    let rendered =
        cable_plot::render(dir.path(), opts).unwrap_or_else(|e| panic!("render failed: {e}"));
    (dir, rendered)
}

/// The fractions of the cable sampled: clear of the markers at its ends and
/// of the other configurations near the origin.
const ALONG: [f64; 6] = [0.3, 0.4, 0.5, 0.6, 0.7, 0.8];

/// The pixel, within `r` of where `view` puts (x, z), that `score` likes most.
fn best(
    image: &Image,
    view: &View,
    (x, z): (f64, f64),
    r: i64,
    score: impl Fn([u8; 3]) -> i64,
) -> [u8; 3] {
    image
        .around(view.to_pixel(x, z), r)
        .into_iter()
        .max_by_key(|&c| score(c))
        .expect("the point is inside the picture")
}

/// A point `offset` pixels to the side of the cable at `angle`, a fraction
/// `u` along it.
fn beside(view: &View, angle: f64, u: f64, offset: f64) -> (f64, f64) {
    let (x, z) = along(angle, u);
    let (mx, _) = view.metres_per_pixel();
    let a = angle.to_radians();
    (x - offset * mx * a.sin(), z + offset * mx * a.cos())
}

#[test]
fn frames_png_shows_each_configuration_where_the_frames_put_it() {
    let opts = PlotOptions {
        interval: Some(1.0),
        ..PlotOptions::default()
    };
    let (dir, r) = render("frames", "free", &opts);
    let image = common::read_png(&r.frames_png);
    assert_eq!((image.width, image.height), opts.frames_size);
    assert_eq!(r.overlay_times, vec![0.0, 1.0, 2.0]);
    assert_eq!(r.interval, 1.0);

    // Equal aspect: a metre is as many pixels across as up.
    let (mx, mz) = r.frames_view.metres_per_pixel();
    assert!((mx / mz - 1.0).abs() < 0.005, "{mx} vs {mz} m per pixel");

    // On each configuration the pixels are coloured (the time colour map
    // has no greys), and later configurations are lighter.
    let mut lum = Vec::new();
    for &t in &r.overlay_times {
        let angle = angle_at(t);
        let mut sum = 0.0;
        for u in ALONG {
            let c = best(&image, &r.frames_view, along(angle, u), 1, |c| {
                i64::from(saturation(c))
            });
            assert!(
                saturation(c) > 60,
                "t = {t}: no cable colour near {:?} ({u} along), found {c:?}",
                r.frames_view.to_pixel(along(angle, u).0, along(angle, u).1)
            );
            sum += luminance(c);
        }
        lum.push(sum / ALONG.len() as f64);
        // Beside the cable: background (white or a grey grid line).
        for u in ALONG {
            for side in [-12.0, 12.0] {
                let (x, z) = beside(&r.frames_view, angle, u, side);
                let c = best(&image, &r.frames_view, (x, z), 1, |c| {
                    i64::from(saturation(c))
                });
                assert!(
                    saturation(c) < 20,
                    "t = {t}: colour {c:?} {side} px beside the cable, {u} along"
                );
            }
        }
    }
    assert!(lum[0] + 20.0 < lum[1] && lum[1] + 20.0 < lum[2], "{lum:?}");

    // Where no configuration goes (above the hang-off) there is no colour.
    for (x, z) in [(-20.0, 3.0), (20.0, 3.0), (0.0, 4.0)] {
        let c = best(&image, &r.frames_view, (x, z), 2, |c| {
            i64::from(saturation(c))
        });
        assert!(saturation(c) < 20, "colour {c:?} at ({x}, {z})");
    }
    drop(dir);
}

#[test]
fn animation_gif_shows_the_cable_of_each_frame_and_clears_the_last() {
    let opts = PlotOptions::default();
    let (_dir, r) = render("gif", "fixed", &opts);
    let gif = common::read_gif(&r.animation_gif);
    assert_eq!((gif.width, gif.height), opts.gif_size);
    // 2 s at real time and 12.5 fps: every fourth row of the 0.02 s frames.
    assert_eq!(r.animation.frames, 26);
    assert_eq!(r.animation.delay_cs, 8);
    assert_eq!(r.animation.fps, 12.5);
    assert!((r.animation.step - 0.08).abs() < 1e-12);
    assert_eq!(gif.frames.len(), 26);
    assert!(gif.delays.iter().all(|&d| d == 8), "{:?}", gif.delays);

    let cable = [0u8, 51, 153];
    let near_cable = |c: [u8; 3]| -(distance(c, cable) as i64);
    let view = r.animation_view;
    let (mx, mz) = view.metres_per_pixel();
    assert!((mx / mz - 1.0).abs() < 0.01, "{mx} vs {mz} m per pixel");
    for (frame, t) in [(0usize, 0.0), (12, 0.96), (25, 2.0)] {
        let image = &gif.frames[frame];
        for &other in &[0.0, 1.0, 2.0] {
            let angle = angle_at(other);
            for u in ALONG {
                let c = best(image, &view, along(angle, u), 1, near_cable);
                if angle == angle_at(t) {
                    assert_eq!(c, cable, "frame {frame}: no cable {u} along at {angle}°");
                } else {
                    // The configurations of other times are gone.
                    assert!(
                        distance(c, cable) > 150,
                        "frame {frame}: cable colour {c:?} {u} along {angle}°, where it was at t = {other}"
                    );
                }
            }
        }
    }
}

#[test]
fn series_png_decodes_at_its_size() {
    let opts = PlotOptions {
        series_size: (900, 700),
        ..PlotOptions::default()
    };
    let (_dir, r) = render("series", "free", &opts);
    let image = common::read_png(&r.series_png);
    assert_eq!((image.width, image.height), (900, 700));
    // Lines were drawn: plenty of coloured pixels, on a mostly white picture.
    let coloured = image.find(|c| saturation(c) > 80).len();
    let white = image.find(|c| c == [255, 255, 255]).len();
    let all = (image.width * image.height) as usize;
    assert!(coloured > 2000, "{coloured} coloured pixels");
    assert!(white > all / 2, "{white} of {all} white");
}

#[test]
fn a_slower_animation_shows_no_frame_twice() {
    let opts = PlotOptions {
        speed: 0.125,
        ..PlotOptions::default()
    };
    let (_dir, r) = render("slow", "free", &opts);
    // 0.125 s per second at 12.5 fps would be 0.01 s per frame, finer than
    // the run's 0.02 s: the frame rate drops to 6.25 fps instead.
    assert_eq!(r.animation.delay_cs, 16);
    assert!((r.animation.step - 0.02).abs() < 1e-12);
    assert_eq!(r.animation.frames, common::ROWS);
    assert_eq!(
        common::read_gif(&r.animation_gif).frames.len(),
        common::ROWS
    );
}

#[test]
fn a_long_run_is_played_faster_to_stay_within_max_gif_frames() {
    let opts = PlotOptions {
        max_gif_frames: 11,
        ..PlotOptions::default()
    };
    let (_dir, r) = render("cap", "free", &opts);
    assert_eq!(r.animation.frames, 11);
    assert!((r.animation.step - 0.2).abs() < 1e-12);
    // 0.2 s of the run every 0.08 s.
    assert!((r.animation.speed - 2.5).abs() < 1e-9);
}

#[test]
fn every_file_is_written_whole_and_nothing_else_is_left() {
    let (dir, r) = render("files", "fixed", &PlotOptions::default());
    let mut names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "animation.gif",
            "frames.csv",
            "frames.png",
            "run.json",
            "series.csv",
            "series.png",
            "viewer.html"
        ]
    );
    assert_eq!(r.rows, common::ROWS);
    let html = std::fs::read_to_string(&r.viewer_html).unwrap();
    assert!(html.ends_with("</html>\n"));
    assert!(
        !html.contains("http://") && !html.contains("https://"),
        "the viewer needs no network"
    );
}

#[test]
fn bad_input_is_named_and_nothing_is_written() {
    let dir = TempDir::new("bad");
    common::write_known_run(dir.path(), "free");
    let frames = dir.path().join("frames.csv");
    let text = std::fs::read_to_string(&frames).unwrap();
    let mut lines: Vec<&str> = text.lines().collect();
    lines[3] = "0.04,0,0,oops,1,2,3,4,5,6,7";
    std::fs::write(&frames, lines.join("\n")).unwrap();
    let err = cable_plot::render(dir.path(), &PlotOptions::default()).unwrap_err();
    assert!(matches!(err, PlotError::Input { .. }), "{err:?}");
    assert_eq!(err.exit_code(), 2);
    let message = err.to_string();
    assert!(
        message.contains("frames.csv") && message.contains("line 4") && message.contains("`x1`"),
        "{message}"
    );
    assert!(!dir.path().join("frames.png").exists());

    let err = cable_plot::render(&dir.path().join("missing"), &PlotOptions::default()).unwrap_err();
    assert!(err.to_string().contains("run.json"), "{err}");

    let err = cable_plot::render(
        dir.path(),
        &PlotOptions {
            speed: 0.0,
            ..PlotOptions::default()
        },
    )
    .unwrap_err();
    assert_eq!(err.exit_code(), 2);
    assert!(err.to_string().contains("speed"), "{err}");
}

#[test]
fn a_run_of_one_frame_still_gets_its_pictures() {
    let dir = TempDir::new("one");
    common::write_known_run(dir.path(), "fixed");
    for name in ["frames.csv", "series.csv"] {
        let path = dir.path().join(name);
        let text = std::fs::read_to_string(&path).unwrap();
        let first_two: Vec<&str> = text.lines().take(2).collect();
        std::fs::write(&path, first_two.join("\n") + "\n").unwrap();
    }
    // run.json records the frames written: one.
    let json = dir.path().join("run.json");
    let text = std::fs::read_to_string(&json).unwrap();
    let one = with_frames(&text, 1);
    std::fs::write(&json, one).unwrap();
    let r = cable_plot::render(dir.path(), &PlotOptions::default()).unwrap();
    assert_eq!(r.rows, 1);
    assert_eq!(r.overlay_times, vec![0.0]);
    assert_eq!(r.animation.frames, 1);
    assert_eq!(common::read_gif(&r.animation_gif).frames.len(), 1);
    let image = common::read_png(&r.frames_png);
    let c = best(&image, &r.frames_view, along(-30.0, 0.5), 1, |c| {
        i64::from(saturation(c))
    });
    assert!(saturation(c) > 60, "{c:?}");
    common::read_png(&r.series_png);
}

/// The names in `dir`, sorted.
fn listing(dir: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn a_render_that_fails_part_way_leaves_the_previous_pictures_and_nothing_aside() {
    const PICTURES: [&str; 4] = ["animation.gif", "frames.png", "series.png", "viewer.html"];
    let dir = TempDir::new("aside");
    let opts = PlotOptions::default();
    common::write_known_run(dir.path(), "free");
    cable_plot::render(dir.path(), &opts).unwrap();
    let read = |name: &str| std::fs::read(dir.path().join(name)).unwrap();
    let previous: Vec<Vec<u8>> = PICTURES.iter().map(|n| read(n)).collect();
    let inputs_and_pictures = listing(dir.path());
    // Another run, whose pictures differ.
    common::write_known_run(dir.path(), "fixed");

    // The GIF cannot be written (its name aside is taken by a directory)
    // while the PNG files and the page are drawn and written.
    let blocker = format!(".animation.gif.tmp-{}", std::process::id());
    std::fs::create_dir(dir.path().join(&blocker)).unwrap();
    let err = cable_plot::render(dir.path(), &opts).unwrap_err();
    assert!(matches!(err, PlotError::Output { .. }), "{err:?}");
    assert!(err.to_string().contains("animation.gif"), "{err}");
    for (name, bytes) in PICTURES.iter().zip(&previous) {
        assert!(read(name) == *bytes, "{name} was replaced");
    }
    let mut expected = inputs_and_pictures.clone();
    expected.push(blocker.clone());
    expected.sort();
    assert_eq!(listing(dir.path()), expected, "a file left aside");
    std::fs::remove_dir(dir.path().join(&blocker)).unwrap();

    // viewer.html cannot be put into place: it is a directory now.
    std::fs::remove_file(dir.path().join("viewer.html")).unwrap();
    std::fs::create_dir(dir.path().join("viewer.html")).unwrap();
    let err = cable_plot::render(dir.path(), &opts).unwrap_err();
    assert!(err.to_string().contains("viewer.html"), "{err}");
    for (name, bytes) in PICTURES.iter().zip(&previous).take(3) {
        assert!(read(name) == *bytes, "{name} was replaced");
    }
    assert!(dir.path().join("viewer.html").is_dir());
    assert_eq!(
        listing(dir.path()),
        inputs_and_pictures,
        "a file left aside"
    );

    // Nothing in the way: all four replaced.
    std::fs::remove_dir(dir.path().join("viewer.html")).unwrap();
    cable_plot::render(dir.path(), &opts).unwrap();
    for (name, bytes) in PICTURES.iter().zip(&previous) {
        assert!(read(name) != *bytes, "{name} was not replaced");
    }
    assert_eq!(listing(dir.path()), inputs_and_pictures);
}

/// `text` (a run.json) with its `"frames":N` set to `count`.
fn with_frames(text: &str, count: usize) -> String {
    let start = text
        .find("\"frames\":")
        .expect("run.json records its frames")
        + 9;
    let end = start + text[start..].find(|c: char| !c.is_ascii_digit()).unwrap();
    format!("{}{count}{}", &text[..start], &text[end..])
}
