//! Welch's estimate of the power spectral density of sampled signals (`vdyn psd`): the columns of
//! a history (`history.csv`, `history.npy`) or of any CSV file with a uniform time column.
//!
//! Welch (IEEE Trans. Audio Electroacoust. 15(2), 1967): segments of `N` samples with 50 %
//! overlap (a step of `N - floor(N / 2)`; the samples after the last whole segment are left out), each with
//! its mean removed and the periodic Hann window `w_j = (1 - cos(2 pi j / N)) / 2`; one-sided
//! `G(f_k) = 2 |X_k|^2 / (fs sum_j w_j^2)` (not doubled at 0 and, for even `N`, at the Nyquist
//! frequency), averaged over the segments, at `f_k = k fs / N`, `k = 0..=N/2`: the frequency
//! resolution is `df = fs / N`. The scaling makes `sum_k G(f_k) df` the mean square of the
//! signal less its mean (Parseval), in (unit)^2/Hz. These are `scipy.signal.welch(x, fs,
//! window="hann", nperseg=N, noverlap=N//2, detrend="constant")`'s conventions.
//!
//! A road elevation `z(t)` recorded at speed `v` is the profile `z(x = v t)`: its spatial PSD is
//! `G(n) = v G(f)` at `n = f / v` cycles/m (the power in a band is the same, `G(n) dn = G(f)
//! df`), in m^2/(cycles/m), the unit of the ISO 8608 classes.

use crate::error::{Error, Result};
use realfft::RealFftPlanner;
use std::path::{Path, PathBuf};

/// The segment length when none is given, s: a resolution of 0.25 Hz, below the body modes
/// (about 1 Hz) and a few segments from a run of a dozen seconds.
pub const DEFAULT_SEGMENT_S: f64 = 4.0;

/// The fewest samples a segment may hold.
pub const MIN_SEGMENT_SAMPLES: usize = 8;

/// Relative tolerance on the steps of the time column: every step must equal the first within
/// this (as `vdyn comfort` reads a signal).
pub const STEP_TOLERANCE: f64 = crate::comfort::STEP_TOLERANCE;

/// The history columns of the road elevation under each wheel (m), which also get a spatial PSD.
pub const ROAD_COLUMNS: &[&str] = crate::output::columns::ROAD.names;

/// The suffix of a column's PSD in `psd.csv`.
pub const PSD_SUFFIX: &str = "_psd";
/// The suffix of a road column's spatial PSD in `psd.csv`.
pub const SPATIAL_SUFFIX: &str = "_psd_spatial";
/// The frequency column of `psd.csv`, Hz.
pub const FREQUENCY_COLUMN: &str = "f_hz";
/// The spatial frequency column of `psd.csv`, cycles/m.
pub const SPATIAL_COLUMN: &str = "n_cycles_per_m";

/// A Welch estimator for segments of a fixed number of samples: its window and FFT plan are
/// made once and reused for every signal.
pub struct Welch {
    segment: usize,
    window: Vec<f64>,
    /// `sum_j w_j^2`.
    power: f64,
    fft: std::sync::Arc<dyn realfft::RealToComplex<f64>>,
    input: Vec<f64>,
    spectrum: Vec<realfft::num_complex::Complex<f64>>,
}

impl Welch {
    /// An estimator for segments of `segment` samples (at least [`MIN_SEGMENT_SAMPLES`]).
    pub fn new(segment: usize) -> Result<Welch> {
        if segment < MIN_SEGMENT_SAMPLES {
            return Err(Error::Option {
                message: format!(
                    "a Welch segment of {segment} samples: at least {MIN_SEGMENT_SAMPLES} are \
                     needed"
                ),
            });
        }
        let window: Vec<f64> = (0..segment)
            .map(|j| 0.5 * (1.0 - (2.0 * std::f64::consts::PI * j as f64 / segment as f64).cos()))
            .collect();
        let power = window.iter().map(|w| w * w).sum();
        let fft = RealFftPlanner::<f64>::new().plan_fft_forward(segment);
        let input = fft.make_input_vec();
        let spectrum = fft.make_output_vec();
        Ok(Welch {
            segment,
            window,
            power,
            fft,
            input,
            spectrum,
        })
    }

    /// Samples per segment.
    pub fn segment(&self) -> usize {
        self.segment
    }

    /// Number of frequencies of a PSD: `segment / 2 + 1`.
    pub fn bins(&self) -> usize {
        self.segment / 2 + 1
    }

    /// The frequencies of the PSD of a signal sampled at `rate_hz`: `k rate / segment`.
    pub fn frequencies(&self, rate_hz: f64) -> Vec<f64> {
        (0..self.bins())
            .map(|k| k as f64 * rate_hz / self.segment as f64)
            .collect()
    }

    /// Samples from the start of one segment to the next: `segment - segment / 2` (50 %
    /// overlap; for an odd segment the overlap is the smaller half, as scipy's `noverlap =
    /// nperseg // 2`).
    pub fn step(&self) -> usize {
        self.segment - self.segment / 2
    }

    /// The number of half-overlapping segments in `samples` samples (0 when fewer than one).
    pub fn segments(&self, samples: usize) -> usize {
        if samples < self.segment {
            0
        } else {
            1 + (samples - self.segment) / self.step()
        }
    }

    /// The one-sided PSD of `x` sampled at `rate_hz`, (unit of x)^2/Hz, into `out` (cleared;
    /// [`Welch::bins`] values). `x` holds at least one segment (else [`Error::Option`]).
    pub fn psd_into(&mut self, x: &[f64], rate_hz: f64, out: &mut Vec<f64>) -> Result<()> {
        let count = self.segments(x.len());
        if count == 0 {
            return Err(Error::Option {
                message: format!(
                    "{} samples are fewer than one Welch segment of {}",
                    x.len(),
                    self.segment
                ),
            });
        }
        let (seg, bins) = (self.segment, self.bins());
        let step = self.step();
        out.clear();
        out.resize(bins, 0.0);
        for s in 0..count {
            let part = &x[s * step..s * step + seg];
            let mean = part.iter().sum::<f64>() / seg as f64;
            for ((v, p), w) in self.input.iter_mut().zip(part).zip(&self.window) {
                *v = (p - mean) * w;
            }
            self.fft
                .process(&mut self.input, &mut self.spectrum)
                .map_err(|e| Error::Option {
                    message: format!("FFT of {seg} samples: {e}"),
                })?;
            for (k, (g, c)) in out.iter_mut().zip(&self.spectrum).enumerate() {
                let one_sided = if k == 0 || (seg.is_multiple_of(2) && k == bins - 1) {
                    1.0
                } else {
                    2.0
                };
                *g += one_sided * c.norm_sqr();
            }
        }
        let scale = 1.0 / (rate_hz * self.power * count as f64);
        for g in out.iter_mut() {
            *g *= scale;
        }
        Ok(())
    }

    /// [`Welch::psd_into`] into a new vector.
    pub fn psd(&mut self, x: &[f64], rate_hz: f64) -> Result<Vec<f64>> {
        let mut out = Vec::new();
        self.psd_into(x, rate_hz, &mut out)?;
        Ok(out)
    }
}

/// What `vdyn psd` estimates: columns of a file.
#[derive(Debug, Clone)]
pub struct PsdRequest {
    /// A history (`.npy` by its extension) or a CSV file with a header line and a time column.
    pub path: PathBuf,
    /// The columns to estimate, in output order (at least one).
    pub columns: Vec<String>,
    /// The time column, s (uniform steps).
    pub time_column: String,
    /// The segment length, s ([`DEFAULT_SEGMENT_S`] by default); rounded to whole samples.
    pub segment_s: f64,
    /// The speed the road columns ([`ROAD_COLUMNS`]) were recorded at, km/h (> 0): gives their
    /// spatial PSD. `None`: no spatial PSD.
    pub speed_kmh: Option<f64>,
}

/// The spatial PSDs of the road columns.
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialPsd {
    /// The speed, m/s.
    pub speed_m_s: f64,
    /// Spatial frequencies `f / v`, cycles/m.
    pub n: Vec<f64>,
    /// `(index into PsdOutput::columns, G(n) in m^2/(cycles/m))` of each road column.
    pub psd: Vec<(usize, Vec<f64>)>,
}

/// The result of [`psd_file`].
#[derive(Debug, Clone, PartialEq)]
pub struct PsdOutput {
    /// The columns, as asked.
    pub columns: Vec<String>,
    /// Sample rate, Hz (from the time column's first and last values).
    pub rate_hz: f64,
    /// Samples read.
    pub samples: usize,
    /// Samples per segment.
    pub segment: usize,
    /// Segments averaged.
    pub segments: usize,
    /// Frequency resolution `rate / segment`, Hz.
    pub df_hz: f64,
    /// Frequencies, Hz.
    pub f_hz: Vec<f64>,
    /// The PSD of each column, (unit)^2/Hz.
    pub psd: Vec<Vec<f64>>,
    /// The road columns' spatial PSDs, when a speed was given and a road column asked for.
    pub spatial: Option<SpatialPsd>,
}

impl PsdOutput {
    /// `psd.csv`: `f_hz`, one `<column>_psd` per column, then, for road columns at a speed,
    /// `n_cycles_per_m` and one `<column>_psd_spatial` each.
    pub fn to_csv(&self) -> String {
        let mut csv = FREQUENCY_COLUMN.to_string();
        for c in &self.columns {
            csv.push(',');
            csv.push_str(c);
            csv.push_str(PSD_SUFFIX);
        }
        if let Some(s) = &self.spatial {
            csv.push(',');
            csv.push_str(SPATIAL_COLUMN);
            for (j, _) in &s.psd {
                csv.push(',');
                csv.push_str(&self.columns[*j]);
                csv.push_str(SPATIAL_SUFFIX);
            }
        }
        csv.push('\n');
        let mut fmt = crate::numtext::Shortest::new();
        for k in 0..self.f_hz.len() {
            csv += fmt.format(self.f_hz[k]);
            for p in &self.psd {
                csv.push(',');
                csv += fmt.format(p[k]);
            }
            if let Some(s) = &self.spatial {
                csv.push(',');
                csv += fmt.format(s.n[k]);
                for (_, p) in &s.psd {
                    csv.push(',');
                    csv += fmt.format(p[k]);
                }
            }
            csv.push('\n');
        }
        csv
    }

    /// `psd.json`: how the PSDs were estimated (rate, samples, segment, segments, resolution,
    /// window, speed).
    pub fn to_json(&self) -> String {
        let json = serde_json::json!({
            "columns": self.columns,
            "rate_hz": self.rate_hz,
            "samples": self.samples,
            "segment_samples": self.segment,
            "segment_s": self.segment as f64 / self.rate_hz,
            "segments": self.segments,
            "overlap": 0.5,
            "window": "hann",
            "detrend": "mean",
            "df_hz": self.df_hz,
            "speed_m_s": self.spatial.as_ref().map(|s| s.speed_m_s),
            "dn_cycles_per_m": self.spatial.as_ref().map(|s| self.df_hz / s.speed_m_s),
        });
        let mut text = serde_json::to_string_pretty(&json).unwrap_or_default();
        text.push('\n');
        text
    }
}

/// The Welch PSD of columns of a file (see the module's documentation). Errors name the file
/// and the column or line: a column the file lacks ([`Error::SignalColumn`]), a cell that is
/// not a finite number, a time column that does not increase uniformly, fewer samples than one
/// segment ([`Error::Signal`]); a segment or speed out of range ([`Error::Option`]).
pub fn psd_file(request: &PsdRequest) -> Result<PsdOutput> {
    check_request(request)?;
    let signals = read_columns(&request.path, &request.time_column, &request.columns)?;
    estimate(request, &signals)
}

/// Columns in memory, for [`psd_samples`]: a table as a file would hold it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Samples {
    /// Every column's name, in order (a missing column's message lists them).
    pub names: Vec<String>,
    /// The values of each column of `names`, in its order: every column asked for and, without
    /// a rate, the time column; `None` for a column given by name only.
    pub values: Vec<Option<Vec<f64>>>,
    /// The sample rate, Hz (finite, > 0); `None`: from the request's time column, checked as a
    /// file's is.
    pub rate_hz: Option<f64>,
}

/// The Welch PSD of columns in memory, as [`psd_file`] estimates those of a file: the same
/// options (`request.path` names the samples in messages, as a file's path is; without a
/// rate, `request.time_column` is their time column) and the same checks, rows counted from 1
/// as in a `.npy` history; besides, every column must hold as many values as the first.
pub fn psd_samples(request: &PsdRequest, samples: &Samples) -> Result<PsdOutput> {
    check_request(request)?;
    let path = &request.path;
    let bad = |message: String| Error::Signal {
        path: path.clone(),
        line: None,
        message,
    };
    if samples.values.len() != samples.names.len() {
        return Err(bad(format!(
            "{} columns named, {} given",
            samples.names.len(),
            samples.values.len()
        )));
    }
    let find = |name: &str| -> Result<&Vec<f64>> {
        let j = samples
            .names
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| Error::SignalColumn {
                path: path.clone(),
                column: name.to_string(),
                available: samples.names.clone(),
            })?;
        samples.values[j]
            .as_ref()
            .ok_or_else(|| bad(format!("column `{name}` is named but has no values")))
    };
    let time = match samples.rate_hz {
        Some(rate) if !(rate.is_finite() && rate > 0.0) => {
            return Err(Error::Option {
                message: format!("rate {rate}: expected a sample rate > 0 Hz"),
            })
        }
        Some(_) => None,
        None => Some((request.time_column.as_str(), find(&request.time_column)?)),
    };
    let given = request
        .columns
        .iter()
        .map(|c| find(c))
        .collect::<Result<Vec<_>>>()?;
    let rows = time.map_or(given[0].len(), |(_, t)| t.len());
    let named = time.into_iter().chain(
        request
            .columns
            .iter()
            .map(String::as_str)
            .zip(given.iter().copied()),
    );
    for (name, v) in named.clone() {
        if v.len() != rows {
            return Err(bad(format!(
                "column `{name}` has {} values, the first {rows}",
                v.len()
            )));
        }
    }
    let mut t = Vec::with_capacity(if time.is_some() { rows } else { 0 });
    for k in 0..rows {
        for (name, v) in named.clone() {
            if !v[k].is_finite() {
                return Err(bad(format!(
                    "row {} (counted from 1), column `{name}`: {} is not a finite number",
                    k + 1,
                    v[k]
                )));
            }
        }
        if let Some((name, values)) = time {
            push_time(path, name, None, values[k], &mut t)?;
        }
    }
    let rate_hz = match samples.rate_hz {
        Some(rate) => rate,
        None => rate_of(path, &t)?,
    };
    let signals = Signals {
        rate_hz,
        values: given.into_iter().cloned().collect(),
    };
    estimate(request, &signals)
}

/// The checks of a request's options before any data is read: at least one column, none twice,
/// a segment and a speed in range.
fn check_request(request: &PsdRequest) -> Result<()> {
    let option = |message: String| Error::Option { message };
    if request.columns.is_empty() {
        return Err(option("--column: at least one column is needed".into()));
    }
    for (j, c) in request.columns.iter().enumerate() {
        if request.columns[..j].contains(c) {
            return Err(option(format!("--column {c}: given twice")));
        }
    }
    if !(request.segment_s.is_finite() && request.segment_s > 0.0) {
        return Err(option(format!(
            "--segment {}: expected a duration > 0 s",
            request.segment_s
        )));
    }
    if let Some(v) = request.speed_kmh {
        if !(v.is_finite() && v > 0.0) {
            return Err(option(format!(
                "--speed-kmh {v}: expected a speed > 0 km/h"
            )));
        }
    }
    Ok(())
}

/// The Welch PSDs of `signals`, read for `request` (whose options are checked).
fn estimate(request: &PsdRequest, signals: &Signals) -> Result<PsdOutput> {
    let option = |message: String| Error::Option { message };
    let path = &request.path;
    let bad = |message: String| Error::Signal {
        path: path.clone(),
        line: None,
        message,
    };
    let samples = signals.values.first().map_or(0, Vec::len);
    let rate = signals.rate_hz;
    let segment = (request.segment_s * rate).round();
    if segment > samples as f64 {
        return Err(bad(format!(
            "{samples} samples at {rate} Hz ({} s) are fewer than one segment of --segment {} s \
             ({segment} samples): give a shorter --segment",
            samples as f64 / rate,
            request.segment_s
        )));
    }
    let segment = segment as usize;
    if segment < MIN_SEGMENT_SAMPLES {
        return Err(option(format!(
            "--segment {} s holds {segment} samples at the file's {rate} Hz: at least \
             {MIN_SEGMENT_SAMPLES} are needed",
            request.segment_s
        )));
    }
    let mut welch = Welch::new(segment)?;
    let psd = signals
        .values
        .iter()
        .map(|x| welch.psd(x, rate))
        .collect::<Result<Vec<_>>>()?;
    let f_hz = welch.frequencies(rate);
    let spatial = request.speed_kmh.and_then(|kmh| {
        let v = kmh / 3.6;
        let road: Vec<(usize, Vec<f64>)> = request
            .columns
            .iter()
            .enumerate()
            .filter(|(_, c)| ROAD_COLUMNS.contains(&c.as_str()))
            .map(|(j, _)| (j, psd[j].iter().map(|g| g * v).collect()))
            .collect();
        (!road.is_empty()).then(|| SpatialPsd {
            speed_m_s: v,
            n: f_hz.iter().map(|f| f / v).collect(),
            psd: road,
        })
    });
    Ok(PsdOutput {
        columns: request.columns.clone(),
        rate_hz: rate,
        samples,
        segment,
        segments: welch.segments(samples),
        df_hz: rate / segment as f64,
        f_hz,
        psd,
        spatial,
    })
}

/// Columns of a file sampled at a uniform rate.
struct Signals {
    rate_hz: f64,
    /// One vector per column asked for.
    values: Vec<Vec<f64>>,
}

/// Read `columns` and the time column of `path` (`.npy` by its extension, CSV otherwise, as
/// the table reader of vdyn reads CSV: `#` comment lines, cells trimmed), checking that every
/// value is finite and that the time increases in steps equal to the first within
/// [`STEP_TOLERANCE`].
fn read_columns(path: &Path, time: &str, columns: &[String]) -> Result<Signals> {
    let bad = |line: Option<usize>, message: String| Error::Signal {
        path: path.to_path_buf(),
        line,
        message,
    };
    let missing = |name: &str, names: &[String]| Error::SignalColumn {
        path: path.to_path_buf(),
        column: name.to_string(),
        available: names.to_vec(),
    };
    let find = |names: &[String], name: &str| -> Result<usize> {
        names
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| missing(name, names))
    };
    let mut t: Vec<f64> = Vec::new();
    let mut values: Vec<Vec<f64>> = vec![Vec::new(); columns.len()];
    if path.extension().is_some_and(|e| e == "npy") {
        let bytes = std::fs::read(path).map_err(|error| Error::Read {
            path: path.to_path_buf(),
            error,
        })?;
        let h = crate::output::parse_npy(&bytes).map_err(|m| bad(None, m))?;
        let it = find(&h.names, time)?;
        let ix = columns
            .iter()
            .map(|c| find(&h.names, c))
            .collect::<Result<Vec<_>>>()?;
        for (k, row) in h.values.chunks_exact(h.names.len()).enumerate() {
            for &j in std::iter::once(&it).chain(&ix) {
                if !row[j].is_finite() {
                    return Err(bad(
                        None,
                        format!(
                            "row {} (counted from 1), column `{}`: {} is not a finite number",
                            k + 1,
                            h.names[j],
                            row[j]
                        ),
                    ));
                }
            }
            push_time(path, time, None, row[it], &mut t)?;
            for (out, &j) in values.iter_mut().zip(&ix) {
                out.push(row[j]);
            }
        }
    } else {
        let file = std::fs::File::open(path).map_err(|error| Error::Read {
            path: path.to_path_buf(),
            error,
        })?;
        let mut reader = crate::table::reader(std::io::BufReader::new(file));
        let names: Vec<String> = reader
            .headers()
            .map_err(|e| bad(Some(1), format!("cannot read the header: {e}")))?
            .iter()
            .map(str::to_string)
            .collect();
        for (j, name) in names.iter().enumerate() {
            if let Some(first) = names.iter().take(j).position(|h| h == name) {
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
        let it = find(&names, time)?;
        let ix = columns
            .iter()
            .map(|c| find(&names, c))
            .collect::<Result<Vec<_>>>()?;
        let mut record = csv::StringRecord::new();
        loop {
            let more = reader.read_record(&mut record).map_err(|e| {
                let line = e.position().map(|p| p.line() as usize);
                bad(line, format!("cannot read the row: {e}"))
            })?;
            if !more {
                break;
            }
            let line = record.position().map(|p| p.line() as usize);
            if record.len() != names.len() {
                return Err(bad(
                    line,
                    format!("has {} cells, the header {}", record.len(), names.len()),
                ));
            }
            let cell = |j: usize| -> Result<f64> {
                let text = record.get(j).unwrap_or_default();
                match text.parse::<f64>() {
                    Ok(v) if v.is_finite() => Ok(v),
                    _ => Err(bad(
                        line,
                        format!("`{}` = `{text}` is not a finite number", names[j]),
                    )),
                }
            };
            push_time(path, time, line, cell(it)?, &mut t)?;
            for (out, &j) in values.iter_mut().zip(&ix) {
                out.push(cell(j)?);
            }
        }
    }
    let rate_hz = rate_of(path, &t)?;
    Ok(Signals { rate_hz, values })
}

/// Append the time `v` (of column `time`, at `line` of `path` when known) to `t`, checking that
/// it increases by the first step within [`STEP_TOLERANCE`].
fn push_time(path: &Path, time: &str, line: Option<usize>, v: f64, t: &mut Vec<f64>) -> Result<()> {
    let bad = |message: String| Error::Signal {
        path: path.to_path_buf(),
        line,
        message,
    };
    if let Some(&last) = t.last() {
        let dt = v - last;
        if dt <= 0.0 {
            return Err(bad(format!(
                "`{time}` must increase, but {v} follows {last}"
            )));
        }
        if t.len() >= 2 {
            let step = t[1] - t[0];
            if (dt - step).abs() > STEP_TOLERANCE * step {
                return Err(bad(format!(
                    "`{time}` is not uniform: {time} = {v} follows {last} (a step of {dt:e} s, \
                     the first step is {step:e} s)"
                )));
            }
        }
    }
    t.push(v);
    Ok(())
}

/// The sample rate of the times `t` of `path`, Hz: the mean step over them (uniform within
/// [`STEP_TOLERANCE`]); at least two are needed.
fn rate_of(path: &Path, t: &[f64]) -> Result<f64> {
    if t.len() < 2 {
        return Err(Error::Signal {
            path: path.to_path_buf(),
            line: None,
            message: format!(
                "{} rows: at least two are needed for a sample rate",
                t.len()
            ),
        });
    }
    Ok((t.len() - 1) as f64 / (t[t.len() - 1] - t[0]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_constant_has_no_power_and_short_signals_are_refused() {
        let mut w = Welch::new(16).unwrap();
        let g = w.psd(&[3.0; 64], 10.0).unwrap();
        assert_eq!(g.len(), 9);
        assert!(g.iter().all(|v| v.abs() < 1e-28), "{g:?}");
        assert_eq!(w.segments(64), 7);
        assert!(w.psd(&[0.0; 15], 10.0).is_err());
        assert!(Welch::new(4).is_err());
    }
}
