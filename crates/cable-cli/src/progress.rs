//! Progress on stderr, the same for every long command: an indicatif bar on a
//! terminal, otherwise a plain line at each tenth of the work (logs and CI
//! keep a short, readable record), nothing with `--quiet`.

use std::io::{self, IsTerminal};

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

    /// Prints `line(percent)` for every tenth that `fraction` has passed, when
    /// not on a terminal.
    pub fn tenths(&mut self, fraction: f64, line: impl Fn(u32) -> String) {
        if !self.plain {
            return;
        }
        while self.next_tenth <= 10 && fraction * 10.0 >= f64::from(self.next_tenth) - 1e-9 {
            eprintln!("{}", line(self.next_tenth * 10));
            self.next_tenth += 1;
        }
    }

    /// Clears the bar.
    pub fn done(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}
