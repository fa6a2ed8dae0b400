//! `trace.csv` written while the simulation runs.
//!
//! Formatting the numbers of a trace costs more than simulating them (a 30 s run at 1 kHz has
//! some 630 000). [`stream_csv`] overlaps the two: the observer hands every [`BLOCK_ROWS`]
//! rows to formatter threads (one per core but the simulator's), which format blocks as they
//! come and write them in order; when the run ends, the simulating thread formats too. The
//! bytes are exactly those of [`Trace::write_csv`]. Written blocks' buffers (their rows and
//! their text) are used again for later blocks, so a run touches fresh memory only for the
//! first few.

use super::csv;
use super::record::Trace;
use crate::sim::{Observer, RunInfo, Sample};
use std::collections::BTreeMap;
use std::io::{self, Write};
use std::sync::mpsc::{channel, Receiver, Sender};
use std::sync::{Mutex, MutexGuard, PoisonError};

/// Rows of one block handed to a formatter.
pub const BLOCK_ROWS: usize = 1024;

/// A block to format: its position in the file (the header is 0), its row length, its rows.
type Job = (usize, usize, Vec<f64>);

/// The observer of [`stream_csv`]: collects rows and hands full blocks to the formatters.
pub struct TraceStream<'a, W> {
    rows: Trace,
    blocks: usize,
    jobs: Option<Sender<Job>>,
    sink: &'a Mutex<Sink<W>>,
}

/// Runs `run` with a [`TraceStream`] that writes the trace to `out` as CSV while the run goes
/// on; returns `run`'s result and `out` (or the first write error). Nothing is written when
/// the run never starts (a refused configuration).
///
/// ```
/// # use wmr_core::trace::stream_csv;
/// // With no run at all, nothing is written.
/// let (answer, out) = stream_csv(Vec::new(), |_stream| 42);
/// assert_eq!((answer, out.unwrap()), (42, Vec::new()));
/// ```
pub fn stream_csv<W, R>(
    out: W,
    run: impl FnOnce(&mut TraceStream<'_, W>) -> R,
) -> (R, io::Result<W>)
where
    W: Write + Send,
{
    let (tx, rx) = channel();
    let jobs = Mutex::new(rx);
    let sink = Mutex::new(Sink {
        out,
        next: 0,
        pending: BTreeMap::new(),
        error: None,
        spare_text: Vec::new(),
        spare_rows: Vec::new(),
    });
    let helpers = std::thread::available_parallelism()
        .map_or(1, |t| t.get())
        .clamp(2, 8)
        - 1;
    let result = std::thread::scope(|scope| {
        for _ in 0..helpers {
            scope.spawn(|| format_jobs(&jobs, &sink));
        }
        let mut stream = TraceStream {
            rows: Trace::new(),
            blocks: 0,
            jobs: Some(tx),
            sink: &sink,
        };
        let result = run(&mut stream);
        stream.finish();
        // The run is over: this thread formats what is left, beside the helpers.
        format_jobs(&jobs, &sink);
        result
    });
    let sink = sink.into_inner().unwrap_or_else(PoisonError::into_inner);
    (result, sink.finish())
}

impl<W> TraceStream<'_, W> {
    /// Hands the rows collected so far to the formatters.
    fn send(&mut self) {
        let n = self.rows.columns().len();
        let spare = lock(self.sink).spare_rows.pop().unwrap_or_default();
        let data = self.rows.swap_rows(spare, BLOCK_ROWS);
        self.blocks += 1;
        if let Some(jobs) = &self.jobs {
            // The receiver lives until `stream_csv` returns, so the send cannot fail.
            let _ = jobs.send((self.blocks, n, data));
        }
    }

    /// Sends the last, partial block and closes the queue.
    fn finish(&mut self) {
        if !self.rows.is_empty() {
            self.send();
        }
        self.jobs = None;
    }
}

impl<W: Write> Observer for TraceStream<'_, W> {
    fn start(&mut self, info: &RunInfo) {
        self.rows.begin(info, BLOCK_ROWS);
        let header = self.rows.header();
        lock(self.sink).deliver(0, header);
    }

    fn observe(&mut self, sample: &Sample) {
        self.rows.observe(sample);
        if self.rows.len() == BLOCK_ROWS {
            self.send();
        }
    }
}

/// Where formatted blocks go: written in file order, each as soon as those before it are.
struct Sink<W> {
    out: W,
    /// The next block to write.
    next: usize,
    /// Blocks formatted ahead of their turn.
    pending: BTreeMap<usize, Vec<u8>>,
    /// The first write error; later blocks are dropped.
    error: Option<io::Error>,
    /// Buffers of written blocks, to be filled again: text, and rows.
    spare_text: Vec<Vec<u8>>,
    spare_rows: Vec<Vec<f64>>,
}

impl<W: Write> Sink<W> {
    fn deliver(&mut self, index: usize, bytes: Vec<u8>) {
        if self.error.is_some() {
            return;
        }
        self.pending.insert(index, bytes);
        while let Some(mut block) = self.pending.remove(&self.next) {
            if let Err(e) = self.out.write_all(&block) {
                self.error = Some(e);
                self.pending.clear();
                return;
            }
            self.next += 1;
            block.clear();
            self.spare_text.push(block);
        }
    }

    fn finish(mut self) -> io::Result<W> {
        match self.error {
            Some(e) => Err(e),
            None => self.out.flush().map(|()| self.out),
        }
    }
}

/// Formats blocks until the queue is closed and empty.
fn format_jobs<W: Write>(jobs: &Mutex<Receiver<Job>>, sink: &Mutex<Sink<W>>) {
    loop {
        let job = lock(jobs).recv();
        let Ok((index, n, rows)) = job else { return };
        let mut text = lock(sink).spare_text.pop().unwrap_or_default();
        csv::format_rows_into(&rows, n, &mut text);
        let mut sink = lock(sink);
        sink.spare_rows.push(rows);
        sink.deliver(index, text);
    }
}

/// A lock that a panicked holder does not poison (the data stay consistent: every update is
/// a whole block).
fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(PoisonError::into_inner)
}
