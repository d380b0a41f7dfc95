//! The wall time of each part of `cable_plot::render` on an output directory
//! (of `cable run`), the median of several renders:
//!
//!     cargo run --release -p cable-plot --example render_timing -- DIR [RENDERS]
//!
//! The pictures are written into DIR, as `cable plot DIR` writes them. The
//! parts overlap (the GIF, the page and the PNG files are made on three
//! threads), so they do not add up to the total.

use std::time::Duration;

fn main() {
    let mut args = std::env::args().skip(1);
    let dir = std::path::PathBuf::from(args.next().expect("usage: render_timing DIR [RENDERS]"));
    let renders: usize = args
        .next()
        .map_or(7, |s| s.parse().expect("RENDERS is a number"));
    let opts = cable_plot::PlotOptions::default();
    let all: Vec<cable_plot::Timings> = (0..renders)
        .map(|_| {
            cable_plot::render(&dir, &opts)
                .unwrap_or_else(|e| panic!("{e}"))
                .timings
        })
        .collect();
    let median = |part: fn(&cable_plot::Timings) -> Duration| {
        let mut v: Vec<Duration> = all.iter().map(part).collect();
        v.sort();
        v[v.len() / 2].as_secs_f64() * 1e3
    };
    println!(
        "{}: median of {renders} renders, ms: reading {:.1}, frames.png {:.1}, series.png {:.1}, \
         animation.gif {:.1}, viewer.html {:.1}, total {:.1}",
        dir.display(),
        median(|t| t.read),
        median(|t| t.frames_png),
        median(|t| t.series_png),
        median(|t| t.animation_gif),
        median(|t| t.viewer_html),
        median(|t| t.total),
    );
}
