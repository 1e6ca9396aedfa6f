//! `history.csv`: one row per output sample, streamed to disk as the run goes.

use crate::error::{Error, Result};
use crate::integrate::Observer;
use crate::model::{CornerRecord, State, DOF};
use std::io::Write;
use std::path::PathBuf;

/// Number of history columns.
pub const NCOLS: usize = 1 + 4 + 3 * DOF + 4 * 3;

/// The history columns, in file order. [`row`] fills values in the same order.
pub const HISTORY_COLUMNS: [&str; NCOLS] = [
    "t",
    "z1",
    "z2",
    "z3",
    "z4", //
    "x1",
    "x2",
    "x3",
    "x4",
    "xp",
    "theta1",
    "theta2", //
    "v_x1",
    "v_x2",
    "v_x3",
    "v_x4",
    "v_xp",
    "v_theta1",
    "v_theta2", //
    "a_x1",
    "a_x2",
    "a_x3",
    "a_x4",
    "a_xp",
    "a_theta1",
    "a_theta2", //
    "susp_defl1",
    "susp_defl2",
    "susp_defl3",
    "susp_defl4", //
    "susp_force1",
    "susp_force2",
    "susp_force3",
    "susp_force4", //
    "tire_force1",
    "tire_force2",
    "tire_force3",
    "tire_force4",
];

/// The values of one history row, in [`HISTORY_COLUMNS`] order.
#[inline]
pub fn row(t: f64, y: &State, dy: &State, rec: &CornerRecord) -> [f64; NCOLS] {
    let mut r = [0.0; NCOLS];
    r[0] = t;
    r[1..5].copy_from_slice(&rec.z);
    r[5..19].copy_from_slice(y);
    r[19..26].copy_from_slice(&dy[DOF..]);
    r[26..30].copy_from_slice(&rec.susp_defl);
    r[30..34].copy_from_slice(&rec.susp_force);
    r[34..38].copy_from_slice(&rec.tire_force);
    r
}

/// Streams history rows to a writer every `stride` steps, with shortest round-trip float
/// formatting. Memory use does not depend on the run's length.
pub struct HistoryWriter<W: Write> {
    out: W,
    stride: u64,
    /// Steps until the next row is due (a countdown instead of `n % stride` every step).
    countdown: u64,
    path: PathBuf,
    line: Vec<u8>,
    fmt: zmij::Buffer,
}

impl<W: Write> HistoryWriter<W> {
    /// Write the header and return the writer. `path` names the file in errors.
    pub fn new(mut out: W, stride: u64, path: PathBuf) -> Result<HistoryWriter<W>> {
        let header = HISTORY_COLUMNS.join(",") + "\n";
        out.write_all(header.as_bytes())
            .map_err(|source| Error::Write {
                path: path.clone(),
                error: source,
            })?;
        Ok(HistoryWriter {
            out,
            stride: stride.max(1),
            countdown: 0,
            path,
            line: Vec::with_capacity(NCOLS * 24),
            fmt: zmij::Buffer::new(),
        })
    }

    /// The inner writer.
    pub fn into_inner(self) -> W {
        self.out
    }
}

impl<W: Write> Observer for HistoryWriter<W> {
    #[inline]
    fn observe(&mut self, n: u64, t: f64, y: &State, dy: &State, rec: &CornerRecord) -> Result<()> {
        if n == 0 {
            self.countdown = 0;
        }
        if self.countdown > 0 {
            self.countdown -= 1;
            return Ok(());
        }
        self.countdown = self.stride - 1;
        self.line.clear();
        for (k, v) in row(t, y, dy, rec).iter().enumerate() {
            if k > 0 {
                self.line.push(b',');
            }
            if v.is_finite() {
                self.line
                    .extend_from_slice(self.fmt.format_finite(*v).as_bytes());
            } else {
                self.line.extend_from_slice(b"NaN");
            }
        }
        self.line.push(b'\n');
        self.out
            .write_all(&self.line)
            .map_err(|source| Error::Write {
                path: self.path.clone(),
                error: source,
            })
    }
}
