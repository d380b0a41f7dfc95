//! Progress on stderr, the same for every long command: an indicatif bar on a
//! terminal, otherwise a plain line at each tenth of the work (logs and CI
//! keep a short, readable record), nothing with `--quiet`.

use std::io::{self, IsTerminal, Write};

/// A bar or plain lines, or nothing.
#[derive(Debug)]
pub struct Progress {
    /// The bar, on a terminal.
    pub bar: Option<indicatif::ProgressBar>,
    plain: bool,
    next_tenth: u32,
}

impl Progress {
    /// `template` is indicatif's, for the bar; `len` its length.
    pub fn new(template: &str, len: u64, quiet: bool) -> Self {
        let terminal = !quiet && io::stderr().is_terminal();
        let bar = terminal.then(|| {
            let bar = indicatif::ProgressBar::new(len);
            bar.set_style(
                indicatif::ProgressStyle::with_template(template)
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            bar
        });
        Progress {
            bar,
            plain: !quiet && !terminal,
            next_tenth: 1,
        }
    }

    /// Prints `line(percent)` once when `fraction` has passed one or more
    /// tenths since the last line, when not on a terminal. `percent` is
    /// `fraction`'s own (rounded down), so that it agrees with whatever
    /// count the line shows beside it: 1 of 3 is 33 %, not the 10, 20 and
    /// 30 % it passed at once.
    pub fn tenths(&mut self, fraction: f64, line: impl Fn(u32) -> String) {
        if !self.plain || self.next_tenth > 10 {
            return;
        }
        let tenths = (fraction * 10.0 + 1e-9).floor();
        if tenths.is_nan() || tenths < f64::from(self.next_tenth) {
            return;
        }
        let percent = (fraction * 100.0 + 1e-9).floor().clamp(0.0, 100.0) as u32;
        let _ = writeln!(io::stderr(), "{}", line(percent));
        self.next_tenth = tenths.min(10.0) as u32 + 1;
    }

    /// Clears the bar.
    pub fn done(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}
