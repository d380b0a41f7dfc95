//! The CSV files of `cable run`, streamed as frames arrive: the simulation's
//! thread computes each frame's numbers, a thread of its own formats and
//! writes them, so that the two overlap.

use std::fs;
use std::io;
use std::path::Path;
use std::sync::mpsc;
use std::thread;

use cable_scenario::output::{self as files, Csv};

use crate::simulation::{Columns, Error, Sink, output_error};

/// The CSV files being written.
pub struct Writers {
    /// To the writing thread, [`BATCH`] frames' numbers at a time (see
    /// [`Rows`]); `None` once it has stopped.
    rows: Option<mpsc::SyncSender<Vec<f64>>>,
    /// The vectors it is done with, back for reuse.
    spare: mpsc::Receiver<Vec<f64>>,
    thread: Option<thread::JoinHandle<io::Result<()>>>,
    /// The frames not yet handed over.
    batch: Vec<f64>,
    count: usize,
}

impl std::fmt::Debug for Writers {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Writers")
            .field("count", &self.count)
            .finish_non_exhaustive()
    }
}

/// About the bytes of rows gathered between writes to a file.
const BUFFER: usize = 256 << 10;

/// Frames handed over at once (one wake-up of the writing thread).
const BATCH: usize = 64;

/// Batches handed over but not yet written, at most.
const QUEUE: usize = 4;

/// The writing thread's files and layout. Frames come in batches, each frame
/// [`Columns::width`] numbers.
struct Rows {
    frames: File,
    series: File,
    tensions: Option<File>,
    columns: Columns,
}

impl Rows {
    /// Writes every frame that arrives, handing the vectors back, until the
    /// simulation hangs up; then flushes.
    fn write(
        mut self,
        rows: mpsc::Receiver<Vec<f64>>,
        spare: mpsc::SyncSender<Vec<f64>>,
    ) -> io::Result<()> {
        let mut time = Csv::new();
        let width = self.columns.width();
        for batch in rows {
            for row in batch.chunks_exact(width) {
                let (t, positions, values, tensions) = self.columns.split(row);
                time.clear();
                time.time(t, self.columns.decimals);
                let time = time.as_str();
                self.frames.row(time, positions)?;
                self.series.row(time, values)?;
                if let Some(out) = &mut self.tensions {
                    out.row(time, tensions)?;
                }
            }
            // The simulation may be done with them: no matter.
            let _ = spare.try_send(batch);
        }
        self.frames.flush()?;
        self.series.flush()?;
        if let Some(t) = &mut self.tensions {
            t.flush()?;
        }
        Ok(())
    }
}

/// One CSV file, its rows gathered in a [`Csv`] and written in pieces of
/// about [`BUFFER`] bytes.
struct File {
    file: fs::File,
    text: Csv,
}

impl File {
    fn create(path: &Path) -> io::Result<File> {
        Ok(File {
            file: fs::File::create(path)?,
            text: Csv::new(),
        })
    }

    /// A row: `time`, then `values`.
    fn row(&mut self, time: &str, values: &[f64]) -> io::Result<()> {
        self.text.field(time);
        for &v in values {
            self.text.num(v);
        }
        self.text.end_row();
        if self.text.as_bytes().len() >= BUFFER {
            self.text.write_to(&mut self.file)?;
        }
        Ok(())
    }

    /// The header row.
    fn header(&mut self, header: &str) {
        self.text.field(header);
        self.text.end_row();
    }

    fn flush(&mut self) -> io::Result<()> {
        self.text.write_to(&mut self.file)
    }
}

impl Writers {
    /// Opens the files in `dir` for frames laid out as `columns` and starts
    /// the writing thread.
    pub fn create(dir: &Path, columns: &Columns) -> Result<Self, Error> {
        let open = |name: &str| {
            let path = dir.join(name);
            File::create(&path).map_err(output_error(&path))
        };
        let mut sinks = Rows {
            frames: open(files::FRAMES_CSV)?,
            series: open(files::SERIES_CSV)?,
            tensions: if columns.tensions {
                Some(open(files::TENSIONS_CSV)?)
            } else {
                None
            },
            columns: columns.clone(),
        };
        sinks.frames.header(&columns.frames_header());
        sinks.series.header(&columns.series.join(","));
        if let Some(t) = &mut sinks.tensions {
            t.header(&files::tensions_header(columns.links));
        }
        let width = columns.width();
        let (rows, received) = mpsc::sync_channel(QUEUE);
        let (give_back, spare) = mpsc::sync_channel(QUEUE + 2);
        let thread = thread::Builder::new()
            .name("csv".into())
            .spawn(move || sinks.write(received, give_back))
            .map_err(output_error(dir))?;
        Ok(Writers {
            rows: Some(rows),
            spare,
            thread: Some(thread),
            batch: Vec::with_capacity(BATCH * width),
            count: 0,
        })
    }

    /// One frame's row (see [`Columns`]).
    pub fn frame(&mut self, row: &[f64]) -> io::Result<()> {
        self.batch.extend_from_slice(row);
        self.done_frame()
    }

    fn done_frame(&mut self) -> io::Result<()> {
        self.count += 1;
        if self.count.is_multiple_of(BATCH) {
            self.hand_over()?;
        }
        Ok(())
    }

    /// Hands the frames gathered over to the writing thread.
    fn hand_over(&mut self) -> io::Result<()> {
        let mut next = self.spare.try_recv().unwrap_or_default();
        next.clear();
        let batch = std::mem::replace(&mut self.batch, next);
        let sent = match &self.rows {
            Some(rows) => rows.send(batch).is_ok(),
            None => false,
        };
        if !sent {
            // The writing thread stopped: its error.
            return Err(self.stop().err().unwrap_or_else(|| {
                io::Error::other("the CSV files were closed before the run ended")
            }));
        }
        Ok(())
    }

    /// Hangs up and waits for the writing thread: its error, if any.
    fn stop(&mut self) -> io::Result<()> {
        self.rows = None;
        match self.thread.take() {
            Some(thread) => thread
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic)),
            None => Ok(()),
        }
    }

    /// Writes what is left and waits for the thread: the number of frames.
    pub fn finish(mut self) -> io::Result<usize> {
        if !self.batch.is_empty() {
            self.hand_over()?;
        }
        self.stop()?;
        Ok(self.count)
    }
}

impl Sink for Writers {
    fn frame(&mut self, row: &[f64]) -> io::Result<()> {
        Writers::frame(self, row)
    }
}
