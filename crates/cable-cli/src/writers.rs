//! The CSV files of `cable run`, streamed as frames arrive: the simulation's
//! thread computes each frame's numbers, a thread of its own formats and
//! writes them, so that the two overlap.

use std::fs;
use std::io;
use std::path::Path;
use std::sync::mpsc;
use std::thread;

use cable_runtime::physics::tension::TensionRecovery;
use cable_runtime::simulate::Frame;
use cable_runtime::space::{self, SpatialCable};
use cable_runtime::{CableModel, CableParams, End};
use cable_scenario::output::{self as files, Csv};

use crate::run::{Error, output_error};

/// What the rows hold besides the nodes: a planar run's series, or a 3D
/// run's (with the hang-off's position when it moves on a path).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// `frames.csv` `t,x0,z0,…`; series.csv [`files::series_columns`].
    Planar,
    /// `frames.csv` `t,x0,y0,z0,…`; series.csv [`files::series_columns_3d`].
    Spatial {
        /// The hang-off follows a prescribed path: its `x, y, z` are written.
        moving: bool,
    },
}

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
    anchored: bool,
    tensions: bool,
    layout: Layout,
    /// Planar runs' joint forces, built once.
    recovery: Option<TensionRecovery>,
    count: usize,
}

/// About the bytes of rows gathered between writes to a file.
const BUFFER: usize = 256 << 10;

/// Frames handed over at once (one wake-up of the writing thread).
const BATCH: usize = 64;

/// Batches handed over but not yet written, at most.
const QUEUE: usize = 4;

/// The writing thread's files and layout. Frames come in batches, each frame
/// [`Rows::width`] numbers: `t`, the nodes' coordinates, the series' values
/// after `t`, then `T1, …, Tn, T_end` with tensions.
struct Rows {
    frames: Sink,
    series: Sink,
    tensions: Option<Sink>,
    /// Coordinates of every node: 2 or 3 per node.
    node_values: usize,
    /// series.csv's columns after `t`.
    series_values: usize,
    links: usize,
    /// Decimals that print every frame time on its grid exactly.
    decimals: Option<usize>,
}

impl Rows {
    /// The numbers of one frame.
    fn width(&self) -> usize {
        let tensions = if self.tensions.is_some() {
            self.links + 1
        } else {
            0
        };
        1 + self.node_values + self.series_values + tensions
    }

    /// Writes every frame that arrives, handing the vectors back, until the
    /// simulation hangs up; then flushes.
    fn write(
        mut self,
        rows: mpsc::Receiver<Vec<f64>>,
        spare: mpsc::SyncSender<Vec<f64>>,
    ) -> io::Result<()> {
        let mut time = Csv::new();
        let width = self.width();
        for batch in rows {
            for row in batch.chunks_exact(width) {
                time.clear();
                time.time(row[0], self.decimals);
                let time = time.as_str();
                let (positions, rest) = row[1..].split_at(self.node_values);
                let (values, tensions) = rest.split_at(self.series_values);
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
struct Sink {
    file: fs::File,
    text: Csv,
}

impl Sink {
    fn create(path: &Path) -> io::Result<Sink> {
        Ok(Sink {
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
    /// Opens the files in `dir` and starts the writing thread.
    pub fn create(
        dir: &Path,
        params: &CableParams,
        layout: Layout,
        end: End,
        tensions: bool,
        decimals: Option<usize>,
    ) -> Result<Self, Error> {
        let n = params.n();
        let open = |name: &str| {
            let path = dir.join(name);
            Sink::create(&path).map_err(output_error(&path))
        };
        let (frames_header, series, dims) = match layout {
            Layout::Planar => (
                files::frames_header(n),
                files::series_columns(end).to_vec(),
                2,
            ),
            Layout::Spatial { moving } => (
                files::frames_header_3d(n),
                files::series_columns_3d(end, moving),
                3,
            ),
        };
        let mut sinks = Rows {
            frames: open(files::FRAMES_CSV)?,
            series: open(files::SERIES_CSV)?,
            tensions: if tensions {
                Some(open(files::TENSIONS_CSV)?)
            } else {
                None
            },
            node_values: dims * (n + 1),
            series_values: series.len() - 1,
            links: n,
            decimals,
        };
        sinks.frames.header(&frames_header);
        sinks.series.header(&series.join(","));
        if let Some(t) = &mut sinks.tensions {
            t.header(&files::tensions_header(n));
        }
        let width = sinks.width();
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
            anchored: end == End::Fixed,
            tensions,
            layout,
            recovery: (layout == Layout::Planar).then(|| TensionRecovery::new(params)),
            count: 0,
        })
    }

    /// A planar run's frame.
    pub fn frame<M: CableModel + ?Sized>(&mut self, model: &M, f: &Frame<'_>) -> io::Result<()> {
        let row = &mut self.batch;
        row.push(f.t);
        row.extend(f.nodes.iter().flatten());
        let [tip_x, tip_z] = f.nodes[f.nodes.len() - 1];
        let recovery = self.recovery.as_mut().expect("a planar run's writers");
        let tensions = recovery.of_state(model, f.t, f.q, f.qd);
        row.extend([
            f.q[0],
            f.qd[0],
            tip_x,
            tip_z,
            f.energy.kinetic,
            f.energy.potential,
            f.dissipated,
            tensions.top_tension(),
        ]);
        if self.anchored {
            row.push(tensions.end_tension());
        }
        if self.tensions {
            row.extend((1..=tensions.len()).map(|k| tensions.tension(k)));
            row.push(tensions.end_tension());
        }
        self.done_frame()
    }

    /// A 3D run's frame: `y` is the heave (positive down, `−z` of the hang-off).
    pub fn frame_3d<M: SpatialCable + ?Sized>(
        &mut self,
        model: &M,
        f: &Frame<'_, 3>,
    ) -> io::Result<()> {
        let row = &mut self.batch;
        row.push(f.t);
        row.extend(f.nodes.iter().flatten());
        let [tip_x, tip_y, tip_z] = f.nodes[f.nodes.len() - 1];
        let tensions = space::tension::of_state(model, f.t, f.q, f.qd);
        row.extend([
            -f.q[2],
            -f.qd[2],
            tip_x,
            tip_y,
            tip_z,
            f.energy.kinetic,
            f.energy.potential,
            f.dissipated,
            tensions.top_tension(),
        ]);
        if self.anchored {
            row.push(tensions.end_tension());
        }
        if self.layout == (Layout::Spatial { moving: true }) {
            row.extend(f.nodes[0]);
        }
        if self.tensions {
            row.extend((1..=model.links()).map(|k| tensions.tension(k)));
            row.push(tensions.end_tension());
        }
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
