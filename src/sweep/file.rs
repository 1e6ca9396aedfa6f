//! Sweep files: `sweep.csv` and `sweep.json` of a whole sweep, `shard-K-of-N.json` of a shard;
//! their names, their columns, the streaming writer and the streaming reader.
//!
//! A sweep JSON file is a [`SweepFile`] serialised with one case per line:
//!
//! ```text
//! {"scenario":...,"shard":{"index":0,"count":1},"cases":[
//! {"case":0,...},
//! {"case":1,...}
//! ]}
//! ```

use super::case::CaseResult;
use super::plan::{case_count, Axis, Shard, SweepMethod};
use crate::error::{Error, Result};
use crate::metrics::{Value, DOF_METRICS, SWEEP_DOF_METRICS};
use crate::numtext::Shortest;
use crate::output::{AtomicFile, Finished};
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The CSV table of a whole sweep: one row per case.
pub const CSV_NAME: &str = "sweep.csv";

/// The JSON file of a whole sweep: its header and every case.
pub const JSON_NAME: &str = "sweep.json";

/// Shard file names are `shard-K-of-N.json`: these three parts around K and N.
const SHARD_NAME: [&str; 3] = ["shard-", "-of-", ".json"];

/// The file name of `shard` (`shard-2-of-4.json`).
pub fn shard_file_name(shard: Shard) -> String {
    let [start, of, end] = SHARD_NAME;
    format!("{start}{}{of}{}{end}", shard.index, shard.count)
}

/// The shard a file name is the [`shard_file_name`] of, if it is one.
pub fn shard_of_file_name(name: &str) -> Option<Shard> {
    let [start, of, end] = SHARD_NAME;
    let (k, n) = name
        .strip_prefix(start)?
        .strip_suffix(end)?
        .split_once(of)?;
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    if !(digits(k) && digits(n)) {
        return None;
    }
    Shard::new(k.parse().ok()?, n.parse().ok()?)
}

/// The shard file names as a glob pattern (`shard-*-of-*.json`), for messages.
pub fn shard_file_pattern() -> String {
    SHARD_NAME.join("*")
}

/// The `sweep.csv` column of a case's warning count...
pub const WARNINGS_COLUMN: &str = "warnings";
/// ...and of the distinct kinds of its warnings, `;`-separated ([`super::kinds_column`]).
pub const WARNING_KINDS_COLUMN: &str = "warning_kinds";

/// The header of `sweep.csv` for these axes: `case`, one column per axis, `status`,
/// `message`, then for a time-domain sweep `warnings`, `warning_kinds`, the statistics of each
/// DOF and the `corner_columns`; for a spectral one the `corner_columns` alone (the spectral
/// columns, [`super::spectral_columns`]).
pub fn csv_header(method: SweepMethod, axes: &[Axis], corner_columns: &[String]) -> Vec<String> {
    let mut h = vec!["case".to_string()];
    h.extend(axes.iter().map(|a| a.param.name().to_string()));
    h.push("status".into());
    h.push("message".into());
    if method == SweepMethod::Spectral {
        h.extend(corner_columns.iter().cloned());
        return h;
    }
    h.push(WARNINGS_COLUMN.into());
    h.push(WARNING_KINDS_COLUMN.into());
    for dof in crate::model::DOF_NAMES {
        for k in SWEEP_DOF_METRICS {
            h.push(format!("{dof}_{}", DOF_METRICS[k].name));
        }
    }
    h.extend(corner_columns.iter().cloned());
    h
}

/// The per-wheel and per-seat columns of a sweep of `base` (`sweep.csv`'s last columns, the
/// header's `corner_columns`): road holding and travel of each wheel, then each seat's
/// comfort.
pub fn corner_columns(base: &crate::Scenario) -> Vec<String> {
    let mut c = crate::metrics::flat_names(base.vehicle.tire_contact);
    c.extend(crate::metrics::Comfort::flat_names(&base.comfort_points));
    c
}

/// A `sweep.csv` table built in memory: [`csv_header`], then a row per [`CsvTable::push`].
pub struct CsvTable {
    w: csv::Writer<Vec<u8>>,
    method: SweepMethod,
    corner_columns: Vec<String>,
    fmt: Shortest,
}

impl CsvTable {
    /// The table of a sweep by `method` over `axes` with these corner columns, header written.
    pub fn new(method: SweepMethod, axes: &[Axis], corner_columns: &[String]) -> CsvTable {
        let mut w = csv::Writer::from_writer(Vec::new());
        // Writing into memory cannot fail.
        let _ = w.write_record(csv_header(method, axes, corner_columns));
        CsvTable {
            w,
            method,
            corner_columns: corner_columns.to_vec(),
            fmt: Shortest::new(),
        }
    }

    /// Append one case's row.
    pub fn push(&mut self, r: &CaseResult) {
        let _ = write_csv_row(
            &mut self.w,
            r,
            self.method,
            &self.corner_columns,
            &mut self.fmt,
        );
    }

    /// The table's text.
    pub fn finish(self) -> String {
        let bytes = self.w.into_inner().unwrap_or_default();
        String::from_utf8(bytes).unwrap_or_default()
    }
}

/// Write one `sweep.csv` row, in the columns of [`csv_header`].
fn write_csv_row<W: Write>(
    w: &mut csv::Writer<W>,
    r: &CaseResult,
    method: SweepMethod,
    corner_columns: &[String],
    fmt: &mut Shortest,
) -> csv::Result<()> {
    w.write_field(r.case.to_string())?;
    for v in &r.values {
        w.write_field(fmt.format(*v))?;
    }
    w.write_field(r.status.name())?;
    w.write_field(&r.message)?;
    if method == SweepMethod::Spectral {
        write_named(w, r.spectral.as_ref(), corner_columns, fmt)?;
        return w.write_record(None::<&[u8]>);
    }
    w.write_field(r.warnings.len().to_string())?;
    w.write_field(super::tally::kinds_column(&r.warnings))?;
    for k in 0..crate::model::DOF {
        for m in SWEEP_DOF_METRICS {
            match &r.dofs {
                Some(d) => w.write_field(fmt.format((DOF_METRICS[m].get)(&d[k])))?,
                None => w.write_field("")?,
            }
        }
    }
    write_named(w, r.corners.as_ref(), corner_columns, fmt)?;
    w.write_record(None::<&[u8]>)
}

/// The cells of the `columns` of a case, from its named values (`None`: failed, all empty).
fn write_named<W: Write>(
    w: &mut csv::Writer<W>,
    named: Option<&crate::metrics::Flat>,
    columns: &[String],
    fmt: &mut Shortest,
) -> csv::Result<()> {
    let corners = named.map_or(&[][..], |c| c.0.as_slice());
    for (k, name) in columns.iter().enumerate() {
        // Cases list their values in column order; look a name up only if one does not.
        let value = match corners.get(k) {
            Some((n, v)) if n == name => Some(*v),
            _ => corners.iter().find(|(n, _)| n == name).map(|(_, v)| *v),
        };
        match value {
            // A non-finite number is `null` in the JSON, so empty here too: the CSV of a
            // resumed sweep, rebuilt from the JSON, is then the same.
            Some(Value::Number(x)) if x.is_finite() => w.write_field(fmt.format(x))?,
            Some(Value::Number(_)) => w.write_field("")?,
            Some(Value::Count(n)) => w.write_field(n.to_string())?,
            Some(Value::Missing) | None => w.write_field("")?,
        }
    }
    Ok(())
}

/// The version of vdyn that writes a sweep file (`vdyn_version`): a sweep is resumed and its
/// shards merged only by the version that ran it.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// The header of a sweep file: everything but the cases.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepHeader {
    /// The version of vdyn that ran the sweep ([`VERSION`]).
    pub vdyn_version: String,
    /// How the cases were evaluated.
    pub method: SweepMethod,
    /// The spectral method's grid size ([`super::Sweep::points`]); `None` for the time domain.
    pub points: Option<usize>,
    /// Base scenario name.
    pub scenario: String,
    /// The base scenario's TOML text.
    pub scenario_toml: String,
    /// The axes.
    pub axes: Vec<Axis>,
    /// Cases in the whole sweep.
    pub total_cases: usize,
    /// Which shard.
    pub shard: Shard,
    /// The names of the wheel and travel columns after the per-DOF ones
    /// ([`crate::metrics::flat_names`] of the base scenario's contact model, then the seats');
    /// for a spectral sweep, the spectral columns ([`super::spectral_columns`]).
    pub corner_columns: Vec<String>,
    /// The curve and profile files the scenario read, with their contents.
    pub files: Vec<InputFile>,
}

/// A file a sweep's scenario read (a curve, a stop, a profile), recorded in the sweep file so
/// that the sweep can be reproduced when the file changes or is gone.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct InputFile {
    /// The path, as the scenario named it (resolved against the scenario's directory).
    pub path: String,
    /// SHA-256 of the contents, lowercase hex.
    pub sha256: String,
    /// The contents.
    pub text: String,
}

impl InputFile {
    /// Record `text`, read at `path`.
    pub fn new(path: &Path, text: &str) -> InputFile {
        use sha2::Digest;
        let digest = sha2::Sha256::digest(text.as_bytes());
        InputFile {
            path: path.display().to_string(),
            sha256: digest.iter().map(|b| format!("{b:02x}")).collect(),
            text: text.to_string(),
        }
    }
}

/// How a sweep file ends: whether every case of its sweep or shard is in it and, if not, which
/// are missing (a sweep interrupted by a signal; `vdyn sweep --resume` runs them).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Completion {
    /// Every case is in the file.
    #[serde(default = "yes")]
    pub complete: bool,
    /// The cases not in the file, in case order (empty when complete).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub missing: Vec<usize>,
}

fn yes() -> bool {
    true
}

impl Default for Completion {
    fn default() -> Completion {
        Completion {
            complete: true,
            missing: Vec::new(),
        }
    }
}

/// A whole `sweep.json` or shard file read back (for `vdyn merge`): the base scenario's text,
/// the axes, and the results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepFile {
    /// The version of vdyn that ran the sweep (empty in files written before it was recorded).
    #[serde(default)]
    pub vdyn_version: String,
    /// How the cases were evaluated; absent for the time domain (and in files written before
    /// spectral sweeps existed).
    #[serde(default, skip_serializing_if = "SweepMethod::is_time")]
    pub method: SweepMethod,
    /// The spectral method's grid size, for a spectral sweep.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub points: Option<usize>,
    /// Base scenario name.
    pub scenario: String,
    /// The base scenario's TOML text, so the sweep can be reproduced.
    pub scenario_toml: String,
    /// The axes.
    pub axes: Vec<Axis>,
    /// Cases in the whole sweep.
    pub total_cases: usize,
    /// The shard these results are (`{index: 0, count: 1}` for a whole sweep).
    pub shard: Shard,
    /// The wheel and travel columns of every case, in `sweep.csv` order (a spectral sweep:
    /// the spectral columns).
    #[serde(default)]
    pub corner_columns: Vec<String>,
    /// The curve and profile files the scenario read, with their contents.
    #[serde(default)]
    pub files: Vec<InputFile>,
    /// Results, in case order.
    pub cases: Vec<CaseResult>,
    /// Whether every case is in `cases` (files written before this field existed are).
    #[serde(default = "yes")]
    pub complete: bool,
    /// The cases not in `cases`, in case order (empty when complete).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub missing: Vec<usize>,
}

impl SweepFile {
    /// Check what the header claims before anything is sized by it: `total_cases` is the size
    /// of the product of `axes`, and `shard` is `K/N` with `K < N <= total_cases`.
    /// (`vdyn merge` sizes its work by them; a figure checks a sweep file its own way.)
    pub(crate) fn check_header(&self, path: &Path) -> Result<()> {
        let bad = |message: String| Error::Table {
            source_name: path.display().to_string(),
            row: None,
            message,
        };
        if let Some(i) = self.axes.iter().position(|a| a.values.is_empty()) {
            return Err(bad(format!("`axes[{i}].values`: no values")));
        }
        let total = case_count(&self.axes).map_err(|e| bad(format!("`axes`: {e}")))?;
        if self.total_cases != total {
            return Err(bad(format!(
                "`total_cases` is {}, but the axes give {total} cases",
                self.total_cases
            )));
        }
        let (k, n) = (self.shard.index, self.shard.count);
        if Shard::new(k, n).is_none() {
            return Err(bad(format!(
                "`shard` {k}/{n}: expected K/N with 0 <= K < N"
            )));
        }
        self.shard
            .check_fits(total)
            .map_err(|e| bad(format!("`shard.count`: {e}")))
    }
}

/// The end of the first line of a sweep JSON file, which opens the case list...
const CASES_OPEN: &str = "\"cases\":[";
/// ...and what closes that list, on a line of its own: `]` and the rest of the file, the
/// [`Completion`] fields (`],"complete":true}`; files written before they existed end `]}`).
const CASES_CLOSE: &str = "]";

impl SweepHeader {
    /// The first line of the JSON file: this header as a [`SweepFile`] with its case list
    /// open. Written through `SweepFile`'s own serialisation, so the two cannot disagree.
    fn json_head(&self) -> serde_json::Result<String> {
        let empty = SweepFile {
            vdyn_version: self.vdyn_version.clone(),
            method: self.method,
            points: self.points,
            scenario: self.scenario.clone(),
            scenario_toml: self.scenario_toml.clone(),
            axes: self.axes.clone(),
            total_cases: self.total_cases,
            shard: self.shard,
            corner_columns: self.corner_columns.clone(),
            files: self.files.clone(),
            cases: Vec::new(),
            complete: true,
            missing: Vec::new(),
        };
        let mut text = serde_json::to_string(&empty)?;
        let tail = format!("{CASES_OPEN}],\"complete\":true}}");
        assert!(
            text.ends_with(&tail),
            "`cases` and then the completion are the last fields of SweepFile"
        );
        text.truncate(text.len() - tail.len() + CASES_OPEN.len());
        Ok(text)
    }

    /// Whether `other` (a sweep file read back) is the same sweep as this header: same method,
    /// scenario text, input files, axes, shard and columns. The fields that differ, for a message.
    pub fn differences(&self, other: &SweepFile) -> Vec<&'static str> {
        let mut d = Vec::new();
        if self.vdyn_version != other.vdyn_version {
            d.push("the vdyn version");
        }
        if self.method != other.method || self.points != other.points {
            d.push("the method");
        }
        if self.scenario != other.scenario || self.scenario_toml != other.scenario_toml {
            d.push("the scenario");
        }
        // By contents: the same files named from another working directory are the same.
        let digests = |f: &[InputFile]| f.iter().map(|f| f.sha256.clone()).collect::<Vec<_>>();
        if digests(&self.files) != digests(&other.files) {
            d.push("the curve or profile files");
        }
        if self.axes != other.axes || self.total_cases != other.total_cases {
            d.push("the axes");
        }
        if self.shard != other.shard {
            d.push("the shard");
        }
        if self.corner_columns != other.corner_columns {
            d.push("the columns");
        }
        d
    }
}

/// Streams a sweep's results, in case order, to `sweep.csv` and `sweep.json` (a whole sweep) or
/// to `shard-K-of-N.json` (a shard). Files appear under their final names only on
/// [`SweepWriter::finish`].
pub struct SweepWriter {
    method: SweepMethod,
    corner_columns: Vec<String>,
    csv: Option<(csv::Writer<AtomicFile>, PathBuf, Shortest)>,
    json: AtomicFile,
    first: bool,
}

fn write_err(path: &Path, error: std::io::Error) -> Error {
    Error::Write {
        path: path.to_path_buf(),
        error,
    }
}

fn csv_err(path: &Path, error: csv::Error) -> Error {
    Error::Csv {
        path: path.to_path_buf(),
        error,
    }
}

fn json_err(path: &Path, error: serde_json::Error) -> Error {
    Error::Json {
        path: path.to_path_buf(),
        error,
    }
}

impl SweepWriter {
    /// The file names this header writes under `dir`: the shard file when `shard_file` (a run
    /// with `--shard K/N`, `--shard 0/1` included: a one-task array job writes the shard file
    /// that `vdyn merge` reads like any other) or the header is a shard of several, else
    /// `sweep.csv` and `sweep.json`.
    pub fn paths(header: &SweepHeader, shard_file: bool, dir: &Path) -> Vec<PathBuf> {
        if shard_file || header.shard.count > 1 {
            vec![dir.join(shard_file_name(header.shard))]
        } else {
            vec![dir.join(CSV_NAME), dir.join(JSON_NAME)]
        }
    }

    /// Start writing into `dir` the files of [`SweepWriter::paths`].
    pub fn create(header: &SweepHeader, shard_file: bool, dir: &Path) -> Result<SweepWriter> {
        let paths = Self::paths(header, shard_file, dir);
        let (csv, json_path) = match paths.as_slice() {
            [csv_path, json_path] => {
                let mut w = csv::Writer::from_writer(AtomicFile::create(csv_path)?);
                w.write_record(csv_header(
                    header.method,
                    &header.axes,
                    &header.corner_columns,
                ))
                .map_err(|e| csv_err(csv_path, e))?;
                (Some((w, csv_path.clone(), Shortest::new())), json_path)
            }
            [json_path] => (None, json_path),
            _ => unreachable!("SweepWriter::paths gives one or two files"),
        };
        let mut json = AtomicFile::create(json_path)?;
        let head = header.json_head().map_err(|e| json_err(json_path, e))?;
        json.write_all(head.as_bytes())
            .map_err(|e| write_err(json_path, e))?;
        Ok(SweepWriter {
            method: header.method,
            corner_columns: header.corner_columns.clone(),
            csv,
            json,
            first: true,
        })
    }

    /// Append one result (in case order).
    pub fn push(&mut self, r: &CaseResult) -> Result<()> {
        if let Some((w, path, fmt)) = &mut self.csv {
            write_csv_row(w, r, self.method, &self.corner_columns, fmt)
                .map_err(|e| csv_err(path, e))?;
        }
        let path = self.json.target();
        let text = serde_json::to_string(r).map_err(|e| json_err(path, e))?;
        let sep = if self.first { "\n" } else { ",\n" };
        self.first = false;
        let w = &mut self.json;
        w.write_all(sep.as_bytes())
            .and_then(|_| w.write_all(text.as_bytes()))
            .map_err(|e| write_err(w.target(), e))
    }

    /// Close the JSON, saying which cases of the sweep are `missing` (none: complete), and sync
    /// the files; they are in place once committed ([`crate::output::OutputSet`]).
    pub fn finish(mut self, missing: &[usize]) -> Result<Vec<Finished>> {
        let completion = Completion {
            complete: missing.is_empty(),
            missing: missing.to_vec(),
        };
        let path = self.json.target().to_path_buf();
        let tail = serde_json::to_string(&completion).map_err(|e| json_err(&path, e))?;
        // `{"complete":...}` continues the file's object after the case list: `],"complete"...`.
        let close = format!("\n{CASES_CLOSE},{}\n", &tail[1..]);
        self.json
            .write_all(close.as_bytes())
            .map_err(|e| write_err(&path, e))?;
        let mut files = vec![self.json.finish()?];
        if let Some((w, path, _)) = self.csv {
            let file = w
                .into_inner()
                .map_err(|e| write_err(&path, e.into_error()))?;
            files.insert(0, file.finish()?);
        }
        Ok(files)
    }
}

/// The cases of a sweep or shard file, read one at a time: memory does not grow with the
/// number of cases. Files as [`SweepWriter`] writes them (one case per line) are streamed; other
/// valid JSON layouts (a file reformatted by hand) are read whole.
pub struct CaseReader {
    path: PathBuf,
    header: SweepFile,
    source: CaseSource,
}

enum CaseSource {
    Lines {
        lines: std::io::Lines<Box<dyn std::io::BufRead>>,
        line: usize,
        /// Set once the case list has closed, from the rest of its closing line.
        end: Option<Completion>,
    },
    Memory(std::vec::IntoIter<CaseResult>, Completion),
}

impl CaseReader {
    /// Open `path` and read its header.
    pub fn open(path: &Path) -> Result<CaseReader> {
        let file = std::fs::File::open(path).map_err(|error| Error::Read {
            path: path.to_path_buf(),
            error,
        })?;
        Self::from_reader(path, Box::new(std::io::BufReader::new(file)), || {
            crate::error::read_text(path)
        })
    }

    /// Read the header of a sweep or shard file held in memory, as [`CaseReader::open`] reads
    /// it from disk; `path` names it in messages.
    pub fn from_bytes(path: &Path, bytes: Vec<u8>) -> Result<CaseReader> {
        let whole = bytes.clone();
        Self::from_reader(path, Box::new(std::io::Cursor::new(bytes)), move || {
            String::from_utf8(whole).map_err(|e| Error::Read {
                path: path.to_path_buf(),
                error: std::io::Error::new(std::io::ErrorKind::InvalidData, e),
            })
        })
    }

    /// Read the header from `reader`; `whole` gives the entire text when the file is not laid
    /// out one case per line.
    fn from_reader(
        path: &Path,
        reader: Box<dyn std::io::BufRead>,
        whole: impl FnOnce() -> Result<String>,
    ) -> Result<CaseReader> {
        use std::io::BufRead;
        let read_err = |error| Error::Read {
            path: path.to_path_buf(),
            error,
        };
        let bad = |row: Option<usize>, e: serde_json::Error| Error::Table {
            source_name: path.display().to_string(),
            row,
            message: format!("not a vdyn sweep or shard file: {e}"),
        };
        let mut lines = reader.lines();
        let first = lines
            .next()
            .transpose()
            .map_err(read_err)?
            .unwrap_or_default();
        if first.ends_with(CASES_OPEN) {
            let header: SweepFile =
                serde_json::from_str(&format!("{first}]}}")).map_err(|e| bad(Some(1), e))?;
            return Ok(CaseReader {
                path: path.to_path_buf(),
                header,
                source: CaseSource::Lines {
                    lines,
                    line: 1,
                    end: None,
                },
            });
        }
        let mut whole: SweepFile = serde_json::from_str(&whole()?).map_err(|e| bad(None, e))?;
        let cases = std::mem::take(&mut whole.cases);
        let completion = Completion {
            complete: whole.complete,
            missing: std::mem::take(&mut whole.missing),
        };
        Ok(CaseReader {
            path: path.to_path_buf(),
            header: whole,
            source: CaseSource::Memory(cases.into_iter(), completion),
        })
    }

    /// Everything but the cases (its `cases` is empty).
    pub fn header(&self) -> &SweepFile {
        &self.header
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// How the file ends (whether it is complete), once [`CaseReader::next_case`] has returned
    /// `None`; before that, `None`.
    pub fn completion(&self) -> Option<&Completion> {
        match &self.source {
            CaseSource::Memory(cases, c) => (cases.len() == 0).then_some(c),
            CaseSource::Lines { end, .. } => end.as_ref(),
        }
    }

    /// Read the rest of the cases and return how the file ends.
    pub fn read_to_end(&mut self) -> Result<Completion> {
        while self.next_case()?.is_some() {}
        Ok(self.completion().cloned().unwrap_or_default())
    }

    /// The next case, or `None` after the last. The second value is the line it was read from
    /// (0 for a file read whole).
    pub fn next_case(&mut self) -> Result<Option<(CaseResult, usize)>> {
        match &mut self.source {
            CaseSource::Memory(cases, _) => Ok(cases.next().map(|c| (c, 0))),
            CaseSource::Lines { lines, line, end } => {
                if end.is_some() {
                    return Ok(None);
                }
                let path = &self.path;
                let bad = |row: usize, message: String| Error::Table {
                    source_name: path.display().to_string(),
                    row: Some(row),
                    message,
                };
                *line += 1;
                let text = match lines.next() {
                    Some(t) => t.map_err(|error| Error::Read {
                        path: path.clone(),
                        error,
                    })?,
                    None => return Err(bad(*line, "the file ends inside the case list".into())),
                };
                if let Some(rest) = text.trim().strip_prefix(CASES_CLOSE) {
                    // `]}` (complete, before the completion fields existed) or
                    // `],"complete":...}`: the rest of the object.
                    let fields = match rest.strip_prefix(',') {
                        Some(f) => format!("{{{f}"),
                        None if rest == "}" => "{}".to_string(),
                        None => rest.to_string(),
                    };
                    let completion: Completion = serde_json::from_str(&fields).map_err(|e| {
                        bad(
                            *line,
                            format!("not the end of a sweep file's case list: {e}"),
                        )
                    })?;
                    *end = Some(completion);
                    return Ok(None);
                }
                let case = text.strip_suffix(',').unwrap_or(&text);
                let c: CaseResult = serde_json::from_str(case).map_err(|e| {
                    // serde counts lines within this one line: keep only its column.
                    let what = e.to_string();
                    let what = what.rsplit_once(" at line ").map_or(what.as_str(), |w| w.0);
                    bad(
                        *line,
                        format!("not a sweep case: {what} (column {})", e.column()),
                    )
                })?;
                Ok(Some((c, *line)))
            }
        }
    }
}

/// Test data: a 3-case damping sweep (factors 0.5, 1, 2) interrupted with case 1 missing,
/// committed to `dir/sweep.json`; returns the case results in it (0 and 2, failed with message
/// `case <i>`).
#[cfg(test)]
pub(crate) fn write_interrupted_file(dir: &Path) -> Vec<CaseResult> {
    use super::plan::AxisKind;
    let values = [0.5, 1.0, 2.0];
    let header = SweepHeader {
        vdyn_version: VERSION.into(),
        method: SweepMethod::Time,
        points: None,
        scenario: "s".into(),
        scenario_toml: String::new(),
        axes: vec![Axis::factor(AxisKind::Damping, values.to_vec())],
        total_cases: 3,
        shard: Shard::ALL,
        corner_columns: Vec::new(),
        files: Vec::new(),
    };
    let cases: Vec<CaseResult> = [0, 2]
        .into_iter()
        .map(|i| CaseResult {
            case: i,
            values: vec![values[i]],
            status: super::case::CaseStatus::Failed,
            message: format!("case {i}"),
            warnings: Vec::new(),
            dofs: None,
            corners: None,
            spectral: None,
        })
        .collect();
    let mut w = SweepWriter::create(&header, false, dir).unwrap();
    for c in &cases {
        w.push(c).unwrap();
    }
    for f in w.finish(&[1]).unwrap() {
        f.place().unwrap();
    }
    cases
}

#[cfg(test)]
mod tests {
    use super::super::plan::AxisKind;
    use super::*;

    #[test]
    fn shard_names_are_recognised_and_nothing_else() {
        let s = Shard { index: 2, count: 4 };
        assert_eq!(shard_file_name(s), "shard-2-of-4.json");
        assert_eq!(shard_of_file_name("shard-2-of-4.json"), Some(s));
        assert_eq!(
            shard_of_file_name("shard-10-of-12.json"),
            Some(Shard::new(10, 12).unwrap())
        );
        for other in [
            "shard-4-of-4.json",
            "shard--of-4.json",
            "shard-+1-of-4.json",
            "shard-1-of-4.json.partial",
            "shard-a-of-4.json",
            "sweep.json",
            "shard-1-4.json",
        ] {
            assert_eq!(shard_of_file_name(other), None, "{other}");
        }
        assert_eq!(shard_file_pattern(), "shard-*-of-*.json");
    }

    #[test]
    fn csv_header_names_axes_and_every_dof_statistic() {
        let axes = [
            Axis::factor(AxisKind::RearDamping, vec![1.0]),
            Axis::key("run.speed_kmh", vec![10.0]),
        ];
        let h = csv_header(
            SweepMethod::Time,
            &axes,
            &["wheels.1.min_load_n".to_string()],
        );
        assert_eq!(
            h[..7],
            [
                "case",
                "rear_damping",
                "run.speed_kmh",
                "status",
                "message",
                "warnings",
                "warning_kinds",
            ]
        );
        assert_eq!(h[7], "x1_amplitude");
        assert_eq!(h.len(), 7 + 4 * crate::model::DOF + 1);
        assert_eq!(h[h.len() - 2], "theta2_max");
        assert_eq!(h[h.len() - 1], "wheels.1.min_load_n");
    }

    /// The first line of the JSON is read back as a `SweepFile` header.
    #[test]
    fn json_head_opens_the_case_list_of_a_sweep_file() {
        let header = SweepHeader {
            vdyn_version: "1.2.3".into(),
            method: SweepMethod::Time,
            points: None,
            scenario: "s".into(),
            scenario_toml: "[run]\n".into(),
            axes: vec![Axis::factor(AxisKind::Damping, vec![0.5, 2.0])],
            total_cases: 2,
            shard: Shard { index: 1, count: 2 },
            corner_columns: Vec::new(),
            files: Vec::new(),
        };
        let head = header.json_head().unwrap();
        assert_eq!(
            head,
            "{\"vdyn_version\":\"1.2.3\",\"scenario\":\"s\",\"scenario_toml\":\"[run]\\n\",\"axes\":[{\"kind\":\"damping\",\
             \"values\":[0.5,2.0]}],\"total_cases\":2,\"shard\":{\"index\":1,\"count\":2},\
             \"corner_columns\":[],\"files\":[],\"cases\":["
        );
        let back: SweepFile = serde_json::from_str(&format!("{head}]}}")).unwrap();
        assert_eq!(back.axes, header.axes);
        assert_eq!(back.shard, header.shard);
        assert!(back.cases.is_empty());
    }

    /// A streamed file ends `],"complete":...}`; one written before the completion fields
    /// existed ends `]}` and is complete; both read back through the line reader.
    #[test]
    fn the_case_list_ends_with_the_completion_or_the_old_close() {
        let dir = tempfile::TempDir::new().unwrap();
        write_interrupted_file(dir.path());
        let json = dir.path().join(JSON_NAME);
        let text = std::fs::read_to_string(&json).unwrap();
        assert!(
            text.ends_with("\n],\"complete\":false,\"missing\":[1]}\n"),
            "{text}"
        );
        let mut r = CaseReader::open(&json).unwrap();
        assert!(r.completion().is_none());
        let cases: Vec<usize> = std::iter::from_fn(|| r.next_case().unwrap())
            .map(|(c, _)| c.case)
            .collect();
        assert_eq!(cases, [0, 2]);
        assert_eq!(
            r.completion(),
            Some(&Completion {
                complete: false,
                missing: vec![1]
            })
        );
        // The same file read whole (reformatted by hand) says the same.
        let whole: SweepFile = serde_json::from_str(&text).unwrap();
        assert!(!whole.complete);
        assert_eq!(whole.missing, [1]);
        // The old close.
        let old = text.replace("],\"complete\":false,\"missing\":[1]}", "]}");
        std::fs::write(&json, old).unwrap();
        let mut r = CaseReader::open(&json).unwrap();
        assert_eq!(r.read_to_end().unwrap(), Completion::default());
        assert!(r.completion().is_some_and(|c| c.complete));
    }

    /// A file in memory reads as the same file on disk, in both layouts (one case per line,
    /// and any other JSON read whole); bytes that are not UTF-8 are an error, not a panic.
    #[test]
    fn from_bytes_reads_as_open_does() {
        let dir = tempfile::TempDir::new().unwrap();
        let header = SweepHeader {
            vdyn_version: VERSION.into(),
            method: SweepMethod::Time,
            points: None,
            scenario: "s".into(),
            scenario_toml: "[run]\n".into(),
            axes: vec![Axis::factor(AxisKind::Damping, vec![0.5])],
            total_cases: 1,
            shard: Shard::ALL,
            corner_columns: Vec::new(),
            files: Vec::new(),
        };
        let streamed = format!(
            "{}\n{{\"case\":0,\"values\":[0.5],\"status\":\"failed\",\"message\":\"m\",\
             \"dofs\":null}}\n]}}\n",
            header.json_head().unwrap()
        );
        let whole = streamed.replace('\n', " ");
        for text in [streamed, whole] {
            let path = dir.path().join("sweep.json");
            std::fs::write(&path, &text).unwrap();
            let mut disk = CaseReader::open(&path).unwrap();
            let mut memory = CaseReader::from_bytes(&path, text.into_bytes()).unwrap();
            assert_eq!(disk.header(), memory.header());
            let (a, b) = (disk.next_case().unwrap(), memory.next_case().unwrap());
            assert_eq!(a.unwrap(), b.unwrap());
            assert!(disk.next_case().unwrap().is_none() && memory.next_case().unwrap().is_none());
        }
        assert!(CaseReader::from_bytes(Path::new("x.json"), vec![b'{', 0xff]).is_err());
    }
}
