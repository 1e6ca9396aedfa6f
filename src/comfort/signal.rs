//! One acceleration column of a CSV file with a time column (`t` in a vdyn history; any name in
//! a measured recording), streamed row by row through an [`AxisEvaluator`], resampled when
//! asked.

use super::metrics::{Axis, AxisEvaluator, AxisMetrics};
use super::weighting::{check_rate, MIN_RATE_HZ};
use crate::error::{Error, Result};
use std::path::PathBuf;

/// The name of the time column, s, unless [`CsvSignal::time_column`] names another.
pub const TIME_COLUMN: &str = "t";

/// The axis a column's name says: a name ending in `_x`, `_y`, `_z`, `_roll` or `_pitch`
/// (as a vdyn history's `a_<point>_<axis>` does); `None` for any other name.
pub fn axis_of_column(column: &str) -> Option<Axis> {
    let (_, suffix) = column.rsplit_once('_')?;
    Axis::ALL.into_iter().find(|a| a.name() == suffix)
}

/// The least duration a signal must cover, s (one MTVV window).
pub const MIN_DURATION_S: f64 = super::metrics::MTVV_TAU_S;

/// Relative tolerance on the steps of `t`: every step must equal the first within this.
pub const STEP_TOLERANCE: f64 = 0.01;

/// The highest rate a file is evaluated at, Hz: the weightings' MTVV window of 1 s holds one
/// sample per `1 / rate`, so this bounds its memory (8 MB). A file sampled faster is
/// resampled with `--rate`.
pub const MAX_RATE_HZ: f64 = 1.0e6;

/// The most filter samples one interval of the file may be resampled into: a file whose rate
/// is more than this many times below the filter's holds nothing of the weightings' band
/// (0.1 to 400 Hz), and the bound keeps the work proportional to the file's length.
pub const MAX_UPSAMPLING: f64 = 1.0e4;

/// Accelerations beyond this magnitude are refused, m/s^2: the fourth powers summed for the
/// VDV (ISO 2631-1 Eq. (5)) would overflow double precision near 1e77, and no measured or
/// simulated ride comes within many orders of it.
pub const MAX_ACCELERATION: f64 = 1.0e50;

/// What is evaluated: a column of a file, on an axis, at a rate.
#[derive(Debug, Clone)]
pub struct CsvSignal {
    /// The CSV file (header line first; `#` starts a comment line).
    pub path: PathBuf,
    /// The column of accelerations (m/s^2, rad/s^2 for rotations).
    pub column: String,
    /// The column of times, s ([`TIME_COLUMN`] in a vdyn history).
    pub time_column: String,
    /// The axis, which picks the weighting.
    pub axis: Axis,
    /// Resample (linear interpolation) to this rate, Hz (at least [`MIN_RATE_HZ`]); `None`
    /// keeps the file's own rate, or raises it to [`MIN_RATE_HZ`] when it is lower.
    pub rate_hz: Option<f64>,
}

/// How the signal reached the filter's rate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Resampling {
    /// The file's samples as they are.
    None,
    /// Resampled to the rate asked for.
    Requested,
    /// The file's rate is below [`MIN_RATE_HZ`]; resampled to it.
    RaisedToMinimum,
}

/// The result of [`CsvSignal::evaluate`].
#[derive(Debug, Clone, Copy)]
pub struct CsvEvaluation {
    pub metrics: AxisMetrics,
    /// The file's sample rate (from its first step), Hz.
    pub file_rate_hz: f64,
    /// The rate the filter ran at, Hz.
    pub rate_hz: f64,
    pub resampling: Resampling,
    /// Data rows read.
    pub rows: usize,
}

/// Linear interpolation of samples `(t, x)` onto `t0 + k / rate`, streaming.
pub(crate) struct Resampler {
    t0: f64,
    dt: f64,
    k: u64,
    prev: Option<(f64, f64)>,
}

impl Resampler {
    pub(crate) fn new(t0: f64, rate_hz: f64) -> Resampler {
        Resampler {
            t0,
            dt: 1.0 / rate_hz,
            k: 0,
            prev: None,
        }
    }

    /// Feed one sample (times strictly increasing); emits every grid point up to `t`.
    pub(crate) fn push(&mut self, t: f64, x: f64, mut emit: impl FnMut(f64)) {
        loop {
            let tk = self.t0 + self.k as f64 * self.dt;
            // A grid point that rounding puts a hair past the sample still belongs to it.
            if tk > t + 1e-9 * self.dt {
                break;
            }
            let v = match self.prev {
                Some((tp, xp)) if tk > tp => xp + (x - xp) * ((tk - tp) / (t - tp)).min(1.0),
                Some((_, xp)) => xp,
                None => x,
            };
            emit(v);
            self.k += 1;
        }
        self.prev = Some((t, x));
    }
}

/// Reject a rate past [`MAX_RATE_HZ`] (`what` says whose rate it is, `advice` what to do).
fn check_file_rate(rate_hz: f64, what: &str, advice: &str) -> Result<()> {
    if rate_hz > MAX_RATE_HZ {
        return Err(Error::SampleRate {
            rate_hz,
            message: format!(
                "{what} the {MAX_RATE_HZ:e} Hz a file is evaluated at (the 1 s MTVV window \
                 would hold more samples than that): {advice}"
            ),
        });
    }
    Ok(())
}

impl CsvSignal {
    /// Read the file and evaluate the column. Errors name the file, and the line or the
    /// column: a missing column ([`Error::SignalColumn`], with the columns there are), a cell
    /// that is not a finite number, a `t` that is not increasing or not uniform, less than
    /// [`MIN_DURATION_S`] of data ([`Error::Signal`]).
    pub fn evaluate(&self) -> Result<CsvEvaluation> {
        let path = &self.path;
        let file = std::fs::File::open(path).map_err(|error| Error::Read {
            path: path.clone(),
            error,
        })?;
        self.evaluate_reader(std::io::BufReader::new(file))
    }

    /// [`CsvSignal::evaluate`] of text read from `input` instead of the file (`path` still
    /// names it in messages).
    pub fn evaluate_reader(&self, input: impl std::io::Read) -> Result<CsvEvaluation> {
        if let Some(rate) = self.rate_hz {
            check_rate(rate)?;
            check_file_rate(rate, "is past", "give a lower --rate")?;
        }
        let path = &self.path;
        let bad = |line: Option<usize>, message: String| Error::Signal {
            path: path.clone(),
            line,
            message,
        };
        let mut reader = crate::table::reader(input);
        let headers = reader
            .headers()
            .map_err(|e| bad(Some(1), format!("cannot read the header: {e}")))?
            .clone();
        let find = |name: &str| {
            headers
                .iter()
                .position(|h| h == name)
                .ok_or_else(|| Error::SignalColumn {
                    path: path.clone(),
                    column: name.to_string(),
                    available: headers.iter().map(str::to_string).collect(),
                })
        };
        for (j, name) in headers.iter().enumerate() {
            if let Some(first) = headers.iter().take(j).position(|h| h == name) {
                return Err(bad(
                    Some(1),
                    format!(
                        "the header names `{name}` twice, as column {} and column {}: which one \
                         is meant cannot be told",
                        first + 1,
                        j + 1
                    ),
                ));
            }
        }
        let time = self.time_column.as_str();
        let (it, ix) = (find(time)?, find(&self.column)?);

        let mut record = csv::StringRecord::new();
        let mut rows = 0usize;
        let mut first: Option<f64> = None;
        let mut last_t = f64::NAN;
        let mut step = f64::NAN;
        // Built at the second row, once the file's rate is known.
        let mut run: Option<(AxisEvaluator, Option<Resampler>)> = None;
        let mut pending: Option<(f64, f64)> = None;
        let mut file_rate = f64::NAN;
        let mut rate = f64::NAN;
        let mut resampling = Resampling::None;
        loop {
            let more = reader.read_record(&mut record).map_err(|e| {
                let line = e.position().map(|p| p.line() as usize);
                bad(line, format!("cannot read the row: {e}"))
            })?;
            if !more {
                break;
            }
            let line = record.position().map(|p| p.line() as usize);
            if record.len() != headers.len() {
                return Err(bad(
                    line,
                    format!("has {} cells, the header {}", record.len(), headers.len()),
                ));
            }
            let cell = |j: usize| -> Result<f64> {
                let text = record.get(j).unwrap_or_default();
                match text.parse::<f64>() {
                    Ok(v) if v.is_finite() => Ok(v),
                    _ => Err(bad(
                        line,
                        format!(
                            "`{}` = `{text}` is not a finite number",
                            headers.get(j).unwrap_or_default()
                        ),
                    )),
                }
            };
            let (t, x) = (cell(it)?, cell(ix)?);
            if x.abs() > MAX_ACCELERATION {
                return Err(bad(
                    line,
                    format!(
                        "`{}` = {x:e} is beyond the {MAX_ACCELERATION:e} (m/s^2 or rad/s^2) \
                         that can be evaluated: the fourth powers of the VDV would overflow",
                        self.column
                    ),
                ));
            }
            rows += 1;
            if let Some(t0) = first {
                let dt = t - last_t;
                // Both times are finite, so dt is too.
                if dt <= 0.0 {
                    return Err(bad(
                        line,
                        format!("`{time}` must increase, but {t} follows {last_t}"),
                    ));
                }
                if run.is_none() {
                    step = dt;
                    file_rate = 1.0 / dt;
                    (rate, resampling) = match self.rate_hz {
                        Some(r) => (r, Resampling::Requested),
                        None if check_rate(file_rate).is_ok() => (file_rate, Resampling::None),
                        None => (MIN_RATE_HZ, Resampling::RaisedToMinimum),
                    };
                    // Both bounds before the evaluator (whose window is sized by the rate)
                    // and the resampler (which fills every interval) exist.
                    if resampling == Resampling::None {
                        check_file_rate(
                            rate,
                            "(the file's, from its first step) is past",
                            "resample it with --rate",
                        )
                        .map_err(|e| bad(line, format!("{e}")))?;
                    }
                    if rate * step > MAX_UPSAMPLING {
                        return Err(bad(
                            line,
                            format!(
                                "the first step of `{time}` is {step:e} s ({file_rate:e} Hz), more \
                                 than {MAX_UPSAMPLING:e} samples of the filter's {rate} Hz: a \
                                 file this sparse holds nothing of the ISO 2631-1 band"
                            ),
                        ));
                    }
                    let mut eval = AxisEvaluator::for_axis(self.axis, rate)?;
                    let mut resampler =
                        (resampling != Resampling::None).then(|| Resampler::new(t0, rate));
                    if let Some((tp, xp)) = pending.take() {
                        match &mut resampler {
                            Some(r) => r.push(tp, xp, |v| {
                                eval.push(v);
                            }),
                            None => {
                                eval.push(xp);
                            }
                        }
                    }
                    run = Some((eval, resampler));
                } else if (dt - step).abs() > STEP_TOLERANCE * step {
                    return Err(bad(
                        line,
                        format!(
                            "`{time}` is not uniform: {time} = {t} follows {last_t} (a step of {dt:e} s, \
                             the first step is {step:e} s)"
                        ),
                    ));
                }
                if let Some((eval, resampler)) = &mut run {
                    match resampler {
                        Some(r) => r.push(t, x, |v| {
                            eval.push(v);
                        }),
                        None => {
                            eval.push(x);
                        }
                    }
                }
            } else {
                first = Some(t);
                pending = Some((t, x));
            }
            last_t = t;
        }
        let covered = first.map_or(0.0, |t0| last_t - t0);
        let Some((eval, _)) = run.filter(|_| covered >= MIN_DURATION_S) else {
            return Err(bad(
                None,
                format!(
                    "`{time}` covers {covered} s ({rows} rows); at least {MIN_DURATION_S} s of \
                     data are needed"
                ),
            ));
        };
        Ok(CsvEvaluation {
            metrics: eval.finish(),
            file_rate_hz: file_rate,
            rate_hz: rate,
            resampling,
            rows,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resampler_interpolates_linearly_between_samples() {
        // x = 2 t sampled every 0.3 s, read every 0.1 s.
        let mut r = Resampler::new(0.0, 10.0);
        let mut out = Vec::new();
        for i in 0..4 {
            let t = 0.3 * i as f64;
            r.push(t, 2.0 * t, |v| out.push(v));
        }
        assert_eq!(out.len(), 10); // 0.0, 0.1, ..., 0.9
        for (k, v) in out.iter().enumerate() {
            assert!((v - 0.2 * k as f64).abs() < 1e-12, "{k}: {v}");
        }
    }
}
