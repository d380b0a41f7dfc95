//! `viewer.html` in a real browser: headless Chromium (Debian's `chromium`,
//! which `.ci/run` installs when it is missing) loads the page from disk with
//! the network off, and
//! - the screenshot shows the cable drawn along the line the frames put it on
//!   (at equal aspect, so at the frames' angle), for the first and last frame;
//! - the frame count the page reports equals the rows of `frames.csv`.
//!
//! Without Chromium these tests fail, saying how to install it.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use cable_plot::PlotOptions;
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
