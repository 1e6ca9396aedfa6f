//! The time history: one row per output sample, streamed to disk as the run goes, as
//! `history.csv` (text) or `history.npy` (binary, the same columns).

use super::columns::Layout;
use super::npy::npy_header;
use crate::error::{Error, Result};
use crate::integrate::{GridObserver, Sample};
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{channel, sync_channel, Receiver, RecvTimeoutError, Sender, SyncSender};
use std::sync::{Arc, Condvar, Mutex, MutexGuard, PoisonError};
use std::thread::JoinHandle;

/// The file format of the history.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum HistoryFormat {
    /// `history.csv`: a header line and one line per sample, floats in shortest round-trip form.
    #[default]
    Csv,
    /// `history.npy`: a NumPy structured array, one little-endian f64 field per column. Several
    /// times cheaper to write and read than CSV for histories sampled every step.
    Npy,
}

impl HistoryFormat {
    /// Every format, in the order the docs list them.
    pub const ALL: [HistoryFormat; 2] = [HistoryFormat::Csv, HistoryFormat::Npy];

    /// The history's file name in a run directory.
    pub fn file_name(self) -> &'static str {
        match self {
            HistoryFormat::Csv => "history.csv",
            HistoryFormat::Npy => "history.npy",
        }
    }

    /// The format's name as written in scenarios and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            HistoryFormat::Csv => "csv",
            HistoryFormat::Npy => "npy",
        }
    }
}

impl std::str::FromStr for HistoryFormat {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<HistoryFormat, String> {
        HistoryFormat::ALL
            .into_iter()
            .find(|f| f.name() == s)
            .ok_or_else(|| format!("unknown history format `{s}`, expected `csv` or `npy`"))
    }
}

/// The history file of a run directory, whichever format it was written in.
pub fn find_history(dir: &Path) -> Option<PathBuf> {
    HistoryFormat::ALL
        .into_iter()
        .map(|f| dir.join(f.file_name()))
        .find(|p| p.is_file())
}

/// A history written in full but not yet in place: [`PendingHistory::commit`] renames it into
/// place and removes the other format's file that an earlier run may have left beside it, so
/// that the directory holds one history; dropping it removes the temporary file.
pub struct PendingHistory {
    file: super::files::AtomicFile,
    format: HistoryFormat,
}

impl PendingHistory {
    /// Wrap the finished file of a history in `format`.
    pub fn new(file: super::files::AtomicFile, format: HistoryFormat) -> PendingHistory {
        PendingHistory { file, format }
    }

    /// Rename into place; remove a stale history of the other format.
    pub fn commit(self) -> Result<()> {
        let mut set = super::OutputSet::new();
        self.stage(&mut set)?;
        set.commit()
    }

    /// Add the finished file to `set`, with the other format's file as stale.
    pub fn stage(self, set: &mut super::OutputSet) -> Result<()> {
        let dir = self.file.target().parent().map(Path::to_path_buf);
        set.add(self.file.finish()?);
        if let Some(dir) = dir {
            for f in HistoryFormat::ALL.into_iter().filter(|f| *f != self.format) {
                set.remove(dir.join(f.file_name()));
            }
        }
        Ok(())
    }
}

/// Rows per block handed from the integrating thread to the encoding threads (0.3 MB).
const BLOCK_ROWS: usize = 1024;
/// Most CSV encoding threads.
const MAX_ENCODERS: usize = 8;

/// Encoding threads for `format`: one to write `.npy` blocks as they are; for CSV, whose
/// formatting costs several times the integration, one per core (the integrating thread mostly
/// waits for them).
fn encoders_for(format: HistoryFormat) -> usize {
    match format {
        HistoryFormat::Npy => 1,
        HistoryFormat::Csv => std::thread::available_parallelism()
            .map_or(1, usize::from)
            .clamp(1, MAX_ENCODERS),
    }
}

/// What the encoding threads share: the writer, the index of the block to be written next
/// (blocks are written in the order they were filled, whichever thread formatted them), and the
/// first write error.
struct Turns<W> {
    out: Option<W>,
    next: u64,
    failed: Option<Error>,
}

type Shared<W> = Arc<(Mutex<Turns<W>>, Condvar)>;

fn lock<W>(shared: &Shared<W>) -> MutexGuard<'_, Turns<W>> {
    shared.0.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Streams history rows (the samples of an output grid) to a writer, in [`HistoryFormat`]. The observer
/// only copies each sampled row, as little-endian f64s, into a block of [`BLOCK_ROWS`] rows;
/// encoding threads write the blocks as they are (`.npy`) or format them (CSV, block k on
/// thread k mod n) and write them in block order, so that formatting and the write system calls
/// overlap with the integration. Blocks are recycled: nothing is allocated per row or per block
/// once the run has started, and memory use does not depend on the run's length. The file's
/// contents do not depend on the number of threads or their timing. Call
/// [`HistoryWriter::finish`] after the run to get the writer back; dropping the writer instead
/// stops the threads and drops the writer.
pub struct HistoryWriter<W: Write + Send + 'static> {
    layout: Layout,
    /// One row's values and their little-endian bytes (the `.npy` row layout).
    values: Vec<f64>,
    row_bytes: usize,
    block: Vec<u8>,
    /// One channel per encoding thread; empty once the threads are told to stop.
    encoders: Vec<SyncSender<(u64, Vec<u8>)>>,
    workers: Vec<JoinHandle<()>>,
    free: Receiver<Vec<u8>>,
    shared: Shared<W>,
    sent: u64,
    rows: u64,
    expected_rows: u64,
    path: PathBuf,
}

impl<W: Write + Send + 'static> HistoryWriter<W> {
    /// Write the header of a history of `rows` rows to `out` and start the encoding threads;
    /// `path` names the file in errors.
    pub fn new(
        out: W,
        format: HistoryFormat,
        layout: Layout,
        rows: u64,
        path: PathBuf,
    ) -> Result<HistoryWriter<W>> {
        Self::with_encoders(out, format, layout, rows, path, encoders_for(format))
    }

    fn with_encoders(
        mut out: W,
        format: HistoryFormat,
        layout: Layout,
        expected_rows: u64,
        path: PathBuf,
        encoders: usize,
    ) -> Result<HistoryWriter<W>> {
        let row_bytes = layout.len() * 8;
        let header = match format {
            HistoryFormat::Csv => (layout.names().join(",") + "\n").into_bytes(),
            HistoryFormat::Npy => npy_header(layout.names(), expected_rows),
        };
        let write_err = |path: &PathBuf, error| Error::Write {
            path: path.clone(),
            error,
        };
        out.write_all(&header).map_err(|e| write_err(&path, e))?;
        let shared: Shared<W> = Arc::new((
            Mutex::new(Turns {
                out: Some(out),
                next: 0,
                failed: None,
            }),
            Condvar::new(),
        ));
        // Two blocks per thread keep every thread busy while the integration fills the next.
        let (free_tx, free_rx) = channel::<Vec<u8>>();
        for _ in 0..2 * encoders + 1 {
            free_tx
                .send(Vec::with_capacity(BLOCK_ROWS * row_bytes))
                .expect("receiver is alive");
        }
        let mut w = HistoryWriter {
            values: vec![0.0; layout.len()],
            layout,
            row_bytes,
            block: Vec::new(),
            encoders: Vec::new(),
            workers: Vec::new(),
            free: free_rx,
            shared,
            sent: 0,
            rows: 0,
            expected_rows,
            path,
        };
        for e in 0..encoders {
            let (tx, rx) = sync_channel::<(u64, Vec<u8>)>(2 * encoders + 1);
            let (free, shared, path) = (free_tx.clone(), w.shared.clone(), w.path.clone());
            let worker = std::thread::Builder::new()
                .name(format!("history-{e}"))
                .spawn(move || encode_blocks(format, row_bytes, rx, free, shared, path))
                .map_err(|e| write_err(&w.path, e))?;
            w.encoders.push(tx);
            w.workers.push(worker);
        }
        drop(free_tx);
        w.block = w.next_block()?;
        Ok(w)
    }

    /// Stop the encoding threads, wait for them, and return the first write error, or
    /// `fallback`.
    fn stopped(&mut self, fallback: &str) -> Error {
        self.join();
        lock(&self.shared)
            .failed
            .take()
            .unwrap_or_else(|| Error::Write {
                path: self.path.clone(),
                error: std::io::Error::other(fallback.to_string()),
            })
    }

    fn join(&mut self) {
        self.encoders.clear();
        for w in self.workers.drain(..) {
            let _ = w.join();
        }
    }

    fn next_block(&mut self) -> Result<Vec<u8>> {
        loop {
            // A thread that failed stops; the others may still wait for blocks and hold the
            // free channel open, so look for a failure now and then instead of waiting forever.
            match self.free.recv_timeout(std::time::Duration::from_millis(50)) {
                Ok(mut b) => {
                    b.clear();
                    return Ok(b);
                }
                Err(RecvTimeoutError::Timeout) if lock(&self.shared).failed.is_none() => {}
                Err(_) => return Err(self.stopped("the history writer stopped")),
            }
        }
    }

    fn send_block(&mut self) -> Result<()> {
        let next = self.next_block()?;
        let block = std::mem::replace(&mut self.block, next);
        let k = self.sent;
        self.sent += 1;
        let n = self.encoders.len() as u64;
        let sent = match self.encoders.get((k % n.max(1)) as usize) {
            Some(tx) => tx.send((k, block)).is_ok(),
            None => false,
        };
        if sent {
            Ok(())
        } else {
            Err(self.stopped("the history writer stopped"))
        }
    }

    /// Write the last rows, wait for the encoding threads and return the writer.
    pub fn finish(mut self) -> Result<W> {
        if self.rows != self.expected_rows {
            return Err(Error::Write {
                path: self.path.clone(),
                error: std::io::Error::other(format!(
                    "{} history rows written, {} expected",
                    self.rows, self.expected_rows
                )),
            });
        }
        if !self.block.is_empty() {
            let block = std::mem::take(&mut self.block);
            let n = self.encoders.len() as u64;
            if let Some(tx) = self.encoders.get((self.sent % n.max(1)) as usize) {
                // A failed send means a thread stopped with an error, returned below.
                let _ = tx.send((self.sent, block));
                self.sent += 1;
            }
        }
        self.join();
        let mut turns = lock(&self.shared);
        if let Some(e) = turns.failed.take() {
            return Err(e);
        }
        let mut out = match (turns.out.take(), turns.next == self.sent) {
            (Some(out), true) => out,
            _ => {
                return Err(Error::Write {
                    path: self.path.clone(),
                    error: std::io::Error::other("the history writer lost blocks"),
                })
            }
        };
        drop(turns);
        out.flush().map_err(|error| Error::Write {
            path: self.path.clone(),
            error,
        })?;
        Ok(out)
    }
}

impl<W: Write + Send + 'static> Drop for HistoryWriter<W> {
    /// Stop the encoding threads and wait for them, so that the writer (for a run's file, the
    /// temporary file it removes) is dropped when this returns.
    fn drop(&mut self) {
        self.join();
    }
}

impl<W: Write + Send + 'static> GridObserver for HistoryWriter<W> {
    #[inline]
    fn sample(&mut self, sample: &Sample) -> Result<()> {
        self.layout.fill(sample, &mut self.values);
        self.append_values()
    }
}

impl<W: Write + Send + 'static> HistoryWriter<W> {
    /// Append one row of values already laid out in the writer's columns (a history kept in
    /// memory, [`crate::HistoryColumns`], written out later); `values` has one per column.
    pub fn push_row(&mut self, values: &[f64]) -> Result<()> {
        debug_assert_eq!(values.len(), self.values.len());
        self.values.copy_from_slice(values);
        self.append_values()
    }

    #[inline]
    fn append_values(&mut self) -> Result<()> {
        for v in &self.values {
            self.block.extend_from_slice(&v.to_le_bytes());
        }
        self.rows += 1;
        if self.block.len() >= BLOCK_ROWS * self.row_bytes {
            self.send_block()?;
        }
        Ok(())
    }
}

/// An encoding thread: format each block it is given, wait for its turn, write it.
fn encode_blocks<W: Write>(
    format: HistoryFormat,
    row_bytes: usize,
    blocks: Receiver<(u64, Vec<u8>)>,
    free: Sender<Vec<u8>>,
    shared: Shared<W>,
    path: PathBuf,
) {
    let mut text: Vec<u8> = Vec::new();
    let mut fmt = crate::numtext::Shortest::new();
    for (k, block) in blocks {
        let bytes = match format {
            HistoryFormat::Npy => &block,
            HistoryFormat::Csv => {
                text.clear();
                for row in block.chunks_exact(row_bytes) {
                    for (j, b) in row.chunks_exact(8).enumerate() {
                        if j > 0 {
                            text.push(b',');
                        }
                        let v = f64::from_le_bytes(b.try_into().expect("8-byte chunk"));
                        if v.is_finite() {
                            text.extend_from_slice(fmt.format_finite(v).as_bytes());
                        } else {
                            text.extend_from_slice(b"NaN");
                        }
                    }
                    text.push(b'\n');
                }
                &text
            }
        };
        let mut turns = lock(&shared);
        while turns.next != k && turns.failed.is_none() {
            turns = shared.1.wait(turns).unwrap_or_else(PoisonError::into_inner);
        }
        if turns.failed.is_some() {
            return;
        }
        let written = match turns.out.as_mut() {
            Some(out) => out.write_all(bytes),
            None => Err(std::io::Error::other("the history writer was closed")),
        };
        match written {
            Ok(()) => turns.next += 1,
            Err(error) => {
                turns.failed = Some(Error::Write {
                    path: path.clone(),
                    error,
                })
            }
        }
        let stop = turns.failed.is_some();
        drop(turns);
        shared.1.notify_all();
        if stop {
            return;
        }
        // The integrating thread may already have stopped; then the block is not needed.
        let _ = free.send(block);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::CornerRecord;
    use crate::output::columns::{HISTORY_COLUMNS, NCOLS};
    use crate::output::npy::parse_npy;

    fn sample<'a>(t: f64, y: &'a [f64; 14], rec: &'a CornerRecord) -> Sample<'a> {
        Sample { t, y, dy: y, rec }
    }

    #[test]
    fn npy_history_reads_back_bit_for_bit() {
        let mut w = HistoryWriter::new(
            Vec::new(),
            HistoryFormat::Npy,
            Layout::fixed(),
            3,
            PathBuf::from("h.npy"),
        )
        .unwrap();
        let mut y = [0.0; crate::model::NSTATE];
        let rec = CornerRecord::default();
        for n in [0u64, 2, 4] {
            y[0] = n as f64 * 0.1 + 1e-17;
            let mut s = sample(n as f64, &y, &rec);
            let dy = [0.0; crate::model::NSTATE];
            s.dy = &dy;
            w.sample(&s).unwrap();
        }
        let bytes = w.finish().unwrap();
        let h = parse_npy(&bytes).unwrap();
        assert_eq!(h.names, HISTORY_COLUMNS);
        assert_eq!(h.values.len(), 3 * NCOLS);
        for (k, n) in [0u64, 2, 4].into_iter().enumerate() {
            assert_eq!(h.values[k * NCOLS], n as f64);
            assert_eq!(h.values[k * NCOLS + 5], n as f64 * 0.1 + 1e-17);
        }
    }

    /// A writer that fails once it has taken `room` bytes, like a full disk.
    struct Full {
        room: usize,
    }

    impl Write for Full {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            if buf.len() > self.room {
                return Err(std::io::Error::other("no space left"));
            }
            self.room -= buf.len();
            Ok(buf.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn a_write_error_on_an_encoding_thread_reaches_the_run() {
        for (format, encoders) in [
            (HistoryFormat::Npy, 1),
            (HistoryFormat::Csv, 1),
            (HistoryFormat::Csv, 3),
        ] {
            let steps = 100_000;
            let full = Full { room: 1 << 20 };
            let mut w = HistoryWriter::with_encoders(
                full,
                format,
                Layout::fixed(),
                steps + 1,
                "h".into(),
                encoders,
            )
            .unwrap();
            let y = [0.5; crate::model::NSTATE];
            let rec = CornerRecord::default();
            let mut first_error = None;
            for n in 0..=steps {
                if let Err(e) = w.sample(&sample(n as f64, &y, &rec)) {
                    first_error = Some(e);
                    break;
                }
            }
            // The error surfaces at a later block, or at the latest from finish().
            let e = match first_error {
                Some(e) => e,
                None => w.finish().err().expect("finish reports the error"),
            };
            let text = e.to_string();
            assert!(
                text.contains("no space left") && text.starts_with("h:"),
                "{text}"
            );
        }
    }

    /// The CSV text of a run of `steps` steps written by `encoders` threads.
    fn csv_text(steps: u64, encoders: usize) -> String {
        let mut w = HistoryWriter::with_encoders(
            Vec::new(),
            HistoryFormat::Csv,
            Layout::fixed(),
            steps + 1,
            "h".into(),
            encoders,
        )
        .unwrap();
        let mut y = [0.0; crate::model::NSTATE];
        let rec = CornerRecord::default();
        for n in 0..=steps {
            y[4] = n as f64;
            y[6] = (n as f64).sqrt();
            w.sample(&sample(n as f64 * 0.5, &y, &rec)).unwrap();
        }
        String::from_utf8(w.finish().unwrap()).unwrap()
    }

    #[test]
    fn csv_is_the_same_whatever_the_number_of_encoding_threads() {
        let steps = 7 * BLOCK_ROWS as u64 + 300;
        let one = csv_text(steps, 1);
        for n in [2, 3, 5] {
            assert!(one == csv_text(steps, n), "{n} threads");
        }
    }

    #[test]
    fn csv_rows_across_blocks_are_whole_and_in_order() {
        let steps = 3 * BLOCK_ROWS as u64 + 17;
        let text = csv_text(steps, 2);
        let mut lines = text.lines();
        assert_eq!(lines.next().unwrap(), HISTORY_COLUMNS.join(","));
        let mut count = 0;
        for (n, line) in lines.enumerate() {
            let cells: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
            assert_eq!(cells.len(), NCOLS);
            assert_eq!(cells[0], n as f64 * 0.5);
            assert_eq!(cells[9], n as f64);
            count += 1;
        }
        assert_eq!(count, steps + 1);
    }
}
