//! `viewer.html` in a real browser: headless Chromium (Debian's `chromium`,
//! which `.ci/run` installs when it is missing) loads the page from disk with
//! the network off, and
//! - the screenshot shows the cable drawn along the line the frames put it on
//!   (at equal aspect, so at the frames' angle), for the first and last frame;
//! - the frame count the page reports equals the rows of `frames.csv`;
//! - of a 3D run, the page starts at the oblique view, projected as
//!   `Projection::oblique` projects it, and a drag of the mouse turns it: a
//!   script added to a copy of the page hashes the canvas, sends the canvas
//!   the pointer events of a drag (down, moves, up) and hashes it again.
//!
//! Without Chromium these tests fail, saying how to install it.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use cable_plot::{PlotOptions, Projection};
use common::{TempDir, distance};

/// The cable's colour in the viewer (`#003399`).
const CABLE: [u8; 3] = [0, 51, 153];

fn chromium() -> PathBuf {
    if let Some(path) = std::env::var_os("CHROMIUM") {
        return PathBuf::from(path);
    }
    for candidate in ["/usr/bin/chromium", "/usr/bin/chromium-browser"] {
        if Path::new(candidate).exists() {
            return PathBuf::from(candidate);
        }
    }
    panic!(
        "headless Chromium is needed to test viewer.html and was not found at \
         /usr/bin/chromium (or $CHROMIUM): install it with \
         `apt-get update && apt-get install -y chromium`, as .ci/run does"
    );
}

/// Runs headless Chromium on `url` with `extra` flags; its stdout. Fails
/// after 90 s rather than hang.
fn run_chromium(url: &str, extra: &[String]) -> String {
    let profile = TempDir::new("chromium-profile");
    let mut child = Command::new(chromium())
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--disable-component-update",
            "--no-first-run",
            "--hide-scrollbars",
            "--force-device-scale-factor=1",
            &format!("--user-data-dir={}", profile.path().display()),
        ])
        .args(extra)
        .arg(url)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start {}: {e}", chromium().display()));
    let started = Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        if started.elapsed() > Duration::from_secs(90) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("chromium did not finish within 90 s on {url}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "chromium failed on {url}: {}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn screenshot(page: &Path, fragment: &str, file: &Path) -> common::Image {
    let url = format!("file://{}#{fragment}", page.display());
    run_chromium(
        &url,
        &[
            format!("--screenshot={}", file.display()),
            "--window-size=800,600".into(),
        ],
    );
    common::read_png(file)
}

/// The direction (degrees, screen rows down) of the principal axis of
/// `points`, their spread across it (px, largest) and along it (px).
fn principal_axis(points: &[(f64, f64)]) -> (f64, f64, f64) {
    let n = points.len() as f64;
    let (mx, my) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), &(x, y)| (a + x / n, b + y / n));
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for &(x, y) in points {
        sxx += (x - mx) * (x - mx);
        syy += (y - my) * (y - my);
        sxy += (x - mx) * (y - my);
    }
    let theta = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    let (c, s) = (theta.cos(), theta.sin());
    let across = points
        .iter()
        .map(|&(x, y)| (-(x - mx) * s + (y - my) * c).abs())
        .fold(0.0, f64::max);
    let along: Vec<f64> = points
        .iter()
        .map(|&(x, y)| (x - mx) * c + (y - my) * s)
        .collect();
    let length = along.iter().copied().fold(f64::MIN, f64::max)
        - along.iter().copied().fold(f64::MAX, f64::min);
    (theta.to_degrees(), across, length)
}

fn assert_cable_at(image: &common::Image, expected_degrees: f64, what: &str) {
    assert_eq!(
        (image.width, image.height),
        (800, 600),
        "{what}: screenshot size"
    );
    let cable = image.find(|c| distance(c, CABLE) < 60);
    assert!(
        cable.len() > 300,
        "{what}: only {} cable-coloured pixels in the screenshot",
        cable.len()
    );
    let (degrees, across, length) = principal_axis(&cable);
    // Straight, long, and at the frames' angle (rows grow downwards, so the
    // cable at -30° from the horizontal runs at +30° on the screen).
    assert!(
        (degrees - expected_degrees).abs() < 2.0,
        "{what}: cable drawn at {degrees:.2}°, expected {expected_degrees}°"
    );
    assert!(
        across < 4.0,
        "{what}: cable pixels up to {across:.1} px off its line"
    );
    assert!(length > 250.0, "{what}: cable only {length:.0} px long");
}

#[test]
fn the_viewer_draws_the_cable_and_reports_every_frame() {
    let dir = TempDir::new("viewer");
    common::write_known_run(dir.path(), "free");
    let r = cable_plot::render(dir.path(), &PlotOptions::default()).unwrap();
    let page = r.viewer_html.canonicalize().unwrap();

    // The frame count, once the page's script has run.
    let dom = run_chromium(
        &format!("file://{}#frame=0", page.display()),
        &["--dump-dom".into()],
    );
    let count = dom
        .split("id=\"frame-count\">")
        .nth(1)
        .and_then(|rest| rest.split('<').next())
        .unwrap_or_else(|| {
            panic!(
                "no #frame-count in the page:\n{}",
                &dom[..dom.len().min(2000)]
            )
        });
    let rows = std::fs::read_to_string(dir.path().join("frames.csv"))
        .unwrap()
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .count();
    assert_eq!(rows, common::ROWS);
    assert_eq!(count, rows.to_string(), "frame count reported by the page");
    assert!(
        dom.contains("data-ready=\"1\""),
        "the page's script did not finish"
    );

    // The first frame (-30°) and the last (-150°, i.e. 150° ≡ -30° on screen).
    let first = screenshot(&page, "frame=0", &dir.path().join("first.png"));
    assert_cable_at(&first, 30.0, "frame 0");
    let last = screenshot(
        &page,
        &format!("frame={}", common::ROWS - 1),
        &dir.path().join("last.png"),
    );
    assert_cable_at(&last, -30.0, "last frame");
}

/// Appended to a copy of the page, after its own script has drawn the first
/// frame: hashes the canvas (FNV-1a over its pixels), has the page draw it
/// again (a resize) and hashes it, drags the mouse 120 px right and 40 px
/// down from the canvas's centre in ten moves, hashes it again, and leaves
/// the three hashes on `<body>`.
const DRAG: &str = r#"<script>
(function () {
  "use strict";
  const canvas = document.getElementById("view");
  const hash = () => {
    const d = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height).data;
    let h = 0x811c9dc5;
    for (let i = 0; i < d.length; i++) { h ^= d[i]; h = Math.imul(h, 0x01000193); }
    return (h >>> 0).toString(16);
  };
  const r = canvas.getBoundingClientRect();
  const at = (dx, dy, buttons) => ({
    clientX: r.left + r.width / 2 + dx, clientY: r.top + r.height / 2 + dy,
    pointerId: 1, pointerType: "mouse", isPrimary: true, button: 0, buttons,
    bubbles: true, cancelable: true,
  });
  document.body.dataset.hashBefore = hash();
  window.dispatchEvent(new Event("resize"));
  document.body.dataset.hashRedrawn = hash();
  canvas.dispatchEvent(new PointerEvent("pointerdown", at(0, 0, 1)));
  for (let k = 1; k <= 10; k++) canvas.dispatchEvent(new PointerEvent("pointermove", at(12 * k, 4 * k, 1)));
  canvas.dispatchEvent(new PointerEvent("pointerup", at(120, 40, 0)));
  document.body.dataset.hashAfter = hash();
})();
</script>
"#;

/// The value of the attribute `name` of `<body>` in a dumped DOM.
fn body_attribute(dom: &str, name: &str) -> String {
    let body = dom
        .split("<body")
        .nth(1)
        .and_then(|rest| rest.split('>').next())
        .unwrap_or_else(|| panic!("no <body> in the page:\n{}", &dom[..dom.len().min(2000)]));
    body.split(&format!(" {name}=\""))
        .nth(1)
        .and_then(|rest| rest.split('"').next())
        .unwrap_or_else(|| panic!("no {name} on <body {body}>"))
        .to_string()
}

/// Checks the azimuth and elevation the page reports and the projection it
/// drew with (`data-basis`: right, then up) against `Projection::oblique`.
fn assert_view(dom: &str, (azimuth, elevation): (f64, f64), what: &str) {
    let view: Vec<f64> = body_attribute(dom, "data-view")
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert!(
        (view[0] - azimuth).abs() < 1e-9 && (view[1] - elevation).abs() < 1e-9,
        "{what}: the page is at {view:?}, expected ({azimuth}, {elevation})"
    );
    let basis: Vec<f64> = body_attribute(dom, "data-basis")
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    let p = Projection::oblique(azimuth, elevation);
    let expected: Vec<f64> = p.right.iter().chain(&p.up).copied().collect();
    assert_eq!(basis.len(), 6, "{what}");
    for (b, e) in basis.iter().zip(&expected) {
        assert!(
            (b - e).abs() < 1e-12,
            "{what}: the page projects with {basis:?}, Rust with {expected:?}"
        );
    }
}

#[test]
fn the_3d_viewer_turns_when_the_mouse_drags_and_reports_every_frame() {
    let dir = TempDir::new("viewer3d");
    common::write_helix_run(dir.path(), "free", false);
    let r = cable_plot::render(dir.path(), &PlotOptions::default()).unwrap();
    let page = r.viewer_html.canonicalize().unwrap();
    let rows = std::fs::read_to_string(dir.path().join("frames.csv"))
        .unwrap()
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .count();
    assert_eq!(rows, common::HELIX_ROWS);

    // The page as written: every frame counted, at the oblique view.
    let dom = run_chromium(
        &format!("file://{}#frame=0", page.display()),
        &["--dump-dom".into()],
    );
    assert_eq!(
        body_attribute(&dom, "data-ready"),
        "1",
        "the page's script did not finish"
    );
    let count = dom
        .split("id=\"frame-count\">")
        .nth(1)
        .and_then(|rest| rest.split('<').next())
        .expect("a #frame-count in the page");
    assert_eq!(count, rows.to_string(), "frame count reported by the page");
    assert_view(&dom, cable_plot::OBLIQUE_VIEW, "before the drag");

    // A copy with the drag added.
    let html = std::fs::read_to_string(&page).unwrap();
    let (head, tail) = html.rsplit_once("</body>").expect("the page has a </body>");
    let dragged = page.with_file_name("viewer-dragged.html");
    std::fs::write(&dragged, format!("{head}{DRAG}</body>{tail}")).unwrap();
    let dom = run_chromium(
        &format!("file://{}#frame=0", dragged.display()),
        &["--dump-dom".into()],
    );
    let hash = |name| body_attribute(&dom, name);
    let before = hash("data-hash-before");
    assert_eq!(
        before,
        hash("data-hash-redrawn"),
        "the same frame drawn twice differs"
    );
    assert_ne!(
        before,
        hash("data-hash-after"),
        "the canvas did not change when dragged"
    );
    // 0.4° a pixel: 120 px right turns the azimuth 48° back, 40 px down
    // lifts the eye 16°.
    let (azimuth, elevation) = cable_plot::OBLIQUE_VIEW;
    assert_view(&dom, (azimuth - 48.0, elevation + 16.0), "after the drag");
    assert_eq!(
        body_attribute(&dom, "data-frame"),
        "0",
        "the drag moved the frame"
    );

    // On screen: the cable drawn before the drag and after it, elsewhere.
    let cable_pixels = |file: &Path| {
        let image = screenshot(file, "frame=0", &dir.path().join("shot.png"));
        let cable: std::collections::BTreeSet<(i64, i64)> = image
            .find(|c| distance(c, CABLE) < 60)
            .into_iter()
            .map(|(x, y)| (x as i64, y as i64))
            .collect();
        assert!(
            cable.len() > 300,
            "{}: only {} cable pixels",
            file.display(),
            cable.len()
        );
        cable
    };
    let (first, turned) = (cable_pixels(&page), cable_pixels(&dragged));
    let moved = first.symmetric_difference(&turned).count();
    assert!(
        moved > first.len(),
        "the cable stayed where it was: {moved} of {} pixels differ",
        first.len()
    );
}

#[test]
fn the_viewer_draws_the_seabed_and_the_touchdown_of_the_frame_shown() {
    use common::bed::{ROWS, touchdown, write_run};
    for three in [false, true] {
        let what = if three { "3D" } else { "planar" };
        let dir = TempDir::new(if three { "viewer-bed3" } else { "viewer-bed" });
        write_run(dir.path(), three, true);
        let r = cable_plot::render(dir.path(), &PlotOptions::default()).unwrap();
        let page = r.viewer_html.canonicalize().unwrap();
        let mut marks = Vec::new();
        for i in [0, ROWS - 1] {
            let fragment = format!("frame={i}");
            let dom = run_chromium(
                &format!("file://{}#{fragment}", page.display()),
                &["--dump-dom".into(), "--window-size=800,600".into()],
            );
            // The touchdown the page drew is the one cable-plot finds.
            assert_eq!(
                body_attribute(&dom, "data-touchdown"),
                touchdown(i).to_string(),
                "{what}, frame {i}"
            );
            let shot = screenshot(&page, &fragment, &dir.path().join("bed.png"));
            // The marker (`#cc0099`): one diamond, 6 px from its centre.
            let marker = shot.find(|c| distance(c, [204, 0, 153]) < 30);
            let n = marker.len() as f64;
            assert!(
                (40.0..200.0).contains(&n),
                "{what}, frame {i}: {n} marker pixels"
            );
            let at = marker
                .iter()
                .fold((0.0, 0.0), |a, p| (a.0 + p.0 / n, a.1 + p.1 / n));
            let spread = marker
                .iter()
                .map(|p| (p.0 - at.0).abs().max((p.1 - at.1).abs()));
            assert!(
                spread.fold(0.0, f64::max) < 7.5,
                "{what}, frame {i}: more than a marker"
            );
            // The ground (planar: `#ffcc99` below the line) or the patch's
            // tint (3D: the sand at 45 % over white).
            let ground = if three {
                [255, 232, 209]
            } else {
                [255, 204, 153]
            };
            let sand = shot.find(|c| distance(c, ground) < 12);
            assert!(
                sand.len() > 3000,
                "{what}, frame {i}: {} pixels of seabed",
                sand.len()
            );
            if !three {
                // On the bed's line: the top of the ground in its column.
                let top = sand
                    .iter()
                    .filter(|p| (p.0 - at.0).abs() < 0.5 + 8.0)
                    .map(|p| p.1)
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    (top - at.1).abs() < 4.0,
                    "{what}, frame {i}: marker at {at:?}, bed at row {top}"
                );
            }
            marks.push(at.0);
        }
        // The marker moved out with the touchdown (x grows to the right
        // in both views): 16 m here.
        assert!(marks[1] > marks[0] + 20.0, "{what}: markers at {marks:?}");
    }
}
