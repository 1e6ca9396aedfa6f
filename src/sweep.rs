//! Parameter sweeps: factor axes, their Cartesian product of cases, and deterministic parallel
//! execution. No UI here: progress is reported through a callback.
//!
//! Each case is the base scenario with its suspension factors multiplied by the case's axis
//! values, prepared and run exactly as `vdyn run` would. Cases are independent, so results are
//! bit-identical whatever the number of threads; they are returned in case order.

use crate::error::{Error, Result};
use crate::output::{DofStats, Summary};

use crate::scenario::{Factors, Scenario};
use crate::sim::Simulation;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// The base scenario of `vdyn sweep` when none is given: the paper's stiffness and damping
/// study case (loaded truck, nonlinear curves, 1 m x 0.15 m hole under the right wheels at
/// 40 km/h).
pub const DEFAULT_SCENARIO: &str = include_str!("../scenarios/hole_loaded.toml");

/// Largest number of cases a sweep may have.
pub const MAX_CASES: usize = 1_000_000;

/// A sweep axis: which factors it multiplies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AxisKind {
    /// Both springs.
    Stiffness,
    /// Both dampers.
    Damping,
    /// Front springs.
    FrontStiffness,
    /// Rear springs.
    RearStiffness,
    /// Front dampers.
    FrontDamping,
    /// Rear dampers.
    RearDamping,
}

impl AxisKind {
    /// All kinds, in the order their columns appear.
    pub const ALL: [AxisKind; 6] = [
        AxisKind::Stiffness,
        AxisKind::Damping,
        AxisKind::FrontStiffness,
        AxisKind::RearStiffness,
        AxisKind::FrontDamping,
        AxisKind::RearDamping,
    ];

    /// Column and flag name (`front_stiffness`; the flag is `--front-stiffness`).
    pub fn name(self) -> &'static str {
        match self {
            AxisKind::Stiffness => "stiffness",
            AxisKind::Damping => "damping",
            AxisKind::FrontStiffness => "front_stiffness",
            AxisKind::RearStiffness => "rear_stiffness",
            AxisKind::FrontDamping => "front_damping",
            AxisKind::RearDamping => "rear_damping",
        }
    }

    fn apply(self, f: &mut Factors, v: f64) {
        match self {
            AxisKind::Stiffness => {
                f.front_stiffness *= v;
                f.rear_stiffness *= v;
            }
            AxisKind::Damping => {
                f.front_damping *= v;
                f.rear_damping *= v;
            }
            AxisKind::FrontStiffness => f.front_stiffness *= v,
            AxisKind::RearStiffness => f.rear_stiffness *= v,
            AxisKind::FrontDamping => f.front_damping *= v,
            AxisKind::RearDamping => f.rear_damping *= v,
        }
    }
}

/// One axis and its values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    /// What the values multiply.
    pub kind: AxisKind,
    /// The factors, > 0.
    pub values: Vec<f64>,
}

/// A malformed range or axis (an input error).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct RangeError(pub String);

/// Round to 12 decimals so that grid values print as written (0.7 + 3 * 0.1 is 1, not
/// 1.0000000000000002); far below any meaningful factor resolution.
fn tidy(x: f64) -> f64 {
    (x * 1e12).round() / 1e12
}

/// Parse a range: `START..END` on a grid of `default_step`, `START..END:STEP`, or a comma list
/// `a,b,c`. Grid values are `START + i * STEP` (no accumulation), `END` included when it falls on
/// the grid (to 1e-9 of a step). Every value must be > 0.
pub fn parse_range(text: &str, default_step: f64) -> std::result::Result<Vec<f64>, RangeError> {
    let err = |m: String| RangeError(format!("range `{text}`: {m}"));
    let num = |s: &str| -> std::result::Result<f64, RangeError> {
        let v: f64 = s
            .trim()
            .parse()
            .map_err(|_| err(format!("`{}` is not a number", s.trim())))?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(err(format!("`{}` is not finite", s.trim())))
        }
    };
    let values = if let Some((start, rest)) = text.split_once("..") {
        let (end, step) = match rest.split_once(':') {
            Some((e, s)) => (num(e)?, num(s)?),
            None => (num(rest)?, default_step),
        };
        let start = num(start)?;
        if !(step > 0.0 && step.is_finite()) {
            return Err(err(format!("the step must be > 0, got {step}")));
        }
        if end < start {
            return Err(err(format!("empty: END {end} is below START {start}")));
        }
        let n = ((end - start) / step + 1e-9).floor();
        if n + 1.0 > MAX_CASES as f64 {
            return Err(err(format!(
                "{} values, more than the {MAX_CASES} allowed",
                n + 1.0
            )));
        }
        (0..=n as usize)
            .map(|i| tidy(start + i as f64 * step))
            .collect::<Vec<_>>()
    } else {
        text.split(',')
            .map(num)
            .collect::<std::result::Result<Vec<_>, _>>()?
    };
    if values.is_empty() {
        return Err(err("no values".into()));
    }
    if let Some(bad) = values.iter().find(|v| **v <= 0.0) {
        return Err(err(format!("factors must be > 0, got {bad}")));
    }
    Ok(values)
}

/// One case of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Index in the full Cartesian product (row-major: the first axis varies slowest).
    pub index: usize,
    /// One value per axis.
    pub values: Vec<f64>,
}

/// Number of cases of the product of `axes`, or an error past [`MAX_CASES`].
pub fn case_count(axes: &[Axis]) -> std::result::Result<usize, RangeError> {
    if axes.is_empty() {
        return Err(RangeError(
            "no sweep axis given: use --stiffness, --damping, --front-stiffness, \
             --rear-stiffness, --front-damping or --rear-damping"
                .into(),
        ));
    }
    let mut n: usize = 1;
    for a in axes {
        n = n.saturating_mul(a.values.len());
    }
    if n > MAX_CASES {
        return Err(RangeError(format!(
            "the axes give {n} cases, more than the {MAX_CASES} allowed"
        )));
    }
    Ok(n)
}

/// Case `index` of the product of `axes`.
pub fn case(axes: &[Axis], index: usize) -> Case {
    let mut rest = index;
    let mut values = vec![0.0; axes.len()];
    for (k, a) in axes.iter().enumerate().rev() {
        values[k] = a.values[rest % a.values.len()];
        rest /= a.values.len();
    }
    Case { index, values }
}

/// Which cases to run: `index mod count == k`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// This shard, `0 <= index < count`.
    pub index: usize,
    /// Number of shards, >= 1.
    pub count: usize,
}

impl Shard {
    /// The whole sweep.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Parse `K/N`.
    pub fn parse(text: &str) -> std::result::Result<Shard, RangeError> {
        let err = || RangeError(format!("shard `{text}`: expected K/N with 0 <= K < N"));
        let (k, n) = text.split_once('/').ok_or_else(err)?;
        let index: usize = k.trim().parse().map_err(|_| err())?;
        let count: usize = n.trim().parse().map_err(|_| err())?;
        if count == 0 || index >= count {
            return Err(err());
        }
        Ok(Shard { index, count })
    }

    /// The case indices of this shard among `total`.
    pub fn indices(self, total: usize) -> impl Iterator<Item = usize> {
        (self.index..total).step_by(self.count)
    }
}

/// The outcome of one case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseResult {
    /// Case index.
    pub case: usize,
    /// Axis values, in axis order.
    pub values: Vec<f64>,
    /// `ok` or `failed`.
    pub status: CaseStatus,
    /// Why it failed; empty when ok.
    pub message: String,
    /// Per-DOF statistics (absent when failed).
    pub dofs: Option<[DofStats; crate::model::DOF]>,
}

/// Status of a case.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CaseStatus {
    /// Ran to the end.
    Ok,
    /// Bad parameters for this case, or diverged.
    Failed,
}

/// Everything a sweep needs.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The base scenario.
    pub base: Scenario,
    /// The axes.
    pub axes: Vec<Axis>,
    /// Which cases to run.
    pub shard: Shard,
    /// Write each case's history into `histories/<case>/history.csv` under this directory.
    pub histories: Option<PathBuf>,
}

impl Sweep {
    /// The base scenario with case `c`'s factors applied.
    pub fn scenario_for(&self, c: &Case) -> Scenario {
        let mut s = self.base.clone();
        for (axis, v) in self.axes.iter().zip(&c.values) {
            axis.kind.apply(&mut s.suspension.factors, *v);
        }
        s.name = format!("{}-case{}", self.base.name, c.index);
        s
    }

    /// Run one case; failures become a failed result, not an error.
    pub fn run_case(&self, c: &Case) -> CaseResult {
        let outcome =
            Simulation::prepare(self.scenario_for(c)).and_then(|sim| match &self.histories {
                None => sim.run_summary().map(|(s, _)| s),
                Some(dir) => run_with_history(&sim, &dir.join(c.index.to_string())),
            });
        match outcome {
            Ok(summary) => CaseResult {
                case: c.index,
                values: c.values.clone(),
                status: CaseStatus::Ok,
                message: String::new(),
                dofs: Some(summary.dofs.0),
            },
            Err(e) => CaseResult {
                case: c.index,
                values: c.values.clone(),
                status: CaseStatus::Failed,
                message: e.to_string(),
                dofs: None,
            },
        }
    }

    /// Run this shard's cases on a pool of `jobs` threads. Results reach `sink` in case order,
    /// a block at a time, so memory does not grow with the number of cases; `progress` is
    /// called after each case. Results do not depend on `jobs`. Returns (cases run, failed).
    pub fn run(
        &self,
        jobs: usize,
        progress: &(dyn Fn() + Sync),
        sink: &mut dyn FnMut(&CaseResult) -> Result<()>,
    ) -> Result<(usize, usize)> {
        let total = case_count(&self.axes).map_err(|e| Error::Invalid {
            file: self.base.source.clone(),
            key: "sweep axes".into(),
            message: e.0,
        })?;
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(jobs.max(1))
            .build()
            .map_err(|e| Error::Invalid {
                file: self.base.source.clone(),
                key: "--jobs".into(),
                message: format!("cannot start {jobs} threads: {e}"),
            })?;
        let indices: Vec<usize> = self.shard.indices(total).collect();
        let (mut done, mut failed) = (0, 0);
        // Blocks are large enough to keep every thread busy and small enough that their
        // results take well under a megabyte.
        for block in indices.chunks(BLOCK) {
            let results: Vec<CaseResult> = pool.install(|| {
                block
                    .par_iter()
                    .map(|&i| {
                        let r = self.run_case(&case(&self.axes, i));
                        progress();
                        r
                    })
                    .collect()
            });
            for r in &results {
                done += 1;
                failed += usize::from(r.status == CaseStatus::Failed);
                sink(r)?;
            }
        }
        Ok((done, failed))
    }
}

/// Cases per parallel block of [`Sweep::run`].
const BLOCK: usize = 1024;

fn run_with_history(sim: &Simulation, dir: &std::path::Path) -> Result<Summary> {
    std::fs::create_dir_all(dir).map_err(|error| Error::Write {
        path: dir.to_path_buf(),
        error,
    })?;
    let (summary, file) = sim.run_to_history(dir)?;
    file.commit()?;
    Ok(summary)
}

/// Per-DOF statistics that appear in `sweep.csv`, in column order.
pub const SWEEP_STATS: [&str; 4] = ["amplitude", "peak_to_peak", "min", "max"];

fn stat(st: &DofStats, name: &str) -> f64 {
    match name {
        "amplitude" => st.amplitude,
        "peak_to_peak" => st.peak_to_peak,
        "min" => st.min,
        _ => st.max,
    }
}

/// The header of `sweep.csv` for these axes.
pub fn csv_header(axes: &[Axis]) -> Vec<String> {
    let mut h = vec!["case".to_string()];
    h.extend(axes.iter().map(|a| a.kind.name().to_string()));
    h.push("status".into());
    h.push("message".into());
    for dof in crate::model::DOF_NAMES {
        for s in SWEEP_STATS {
            h.push(format!("{dof}_{s}"));
        }
    }
    h
}

/// One `sweep.csv` row.
fn csv_row(r: &CaseResult, fmt: &mut zmij::Buffer) -> Vec<String> {
    let mut rec: Vec<String> = vec![r.case.to_string()];
    rec.extend(r.values.iter().map(|v| fmt.format(*v).to_string()));
    rec.push(
        match r.status {
            CaseStatus::Ok => "ok",
            CaseStatus::Failed => "failed",
        }
        .into(),
    );
    rec.push(r.message.clone());
    for k in 0..crate::model::DOF {
        for s in SWEEP_STATS {
            rec.push(match &r.dofs {
                Some(d) => fmt.format(stat(&d[k], s)).to_string(),
                None => String::new(),
            });
        }
    }
    rec
}

/// The header of a sweep file: everything but the cases.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepHeader {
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
}

/// Streams a sweep's results, in case order, to `sweep.csv` and `sweep.json` (a whole sweep) or
/// to `shard-K-of-N.json` (a shard). Files appear under their final names only on
/// [`SweepWriter::finish`].
pub struct SweepWriter {
    csv: Option<(crate::output::AtomicFile, zmij::Buffer)>,
    json: crate::output::AtomicFile,
    first: bool,
}

fn io_err(path: &std::path::Path, e: impl Into<std::io::Error>) -> Error {
    Error::Write {
        path: path.to_path_buf(),
        error: e.into(),
    }
}

impl SweepWriter {
    /// The file names this header writes under `dir`.
    pub fn paths(header: &SweepHeader, dir: &std::path::Path) -> Vec<PathBuf> {
        if header.shard.count > 1 {
            vec![dir.join(format!(
                "shard-{}-of-{}.json",
                header.shard.index, header.shard.count
            ))]
        } else {
            vec![dir.join("sweep.csv"), dir.join("sweep.json")]
        }
    }

    /// Start writing into `dir`.
    pub fn create(header: &SweepHeader, dir: &std::path::Path) -> Result<SweepWriter> {
        use std::io::Write;
        let paths = Self::paths(header, dir);
        let (csv, json_path) = if paths.len() == 2 {
            let mut f = crate::output::AtomicFile::create(&paths[0])?;
            let mut w = csv::Writer::from_writer(f.writer());
            w.write_record(csv_header(&header.axes))
                .and_then(|_| w.flush().map_err(csv::Error::from))
                .map_err(|e| io_err(&paths[0], std::io::Error::other(e)))?;
            drop(w);
            (Some((f, zmij::Buffer::new())), &paths[1])
        } else {
            (None, &paths[0])
        };
        let mut json = crate::output::AtomicFile::create(json_path)?;
        let j = |v: &dyn erased_json::Erased| v.text(json_path);
        let head = format!(
            "{{\"scenario\":{},\"scenario_toml\":{},\"axes\":{},\"total_cases\":{},\"shard\":{},\"cases\":[",
            j(&header.scenario)?,
            j(&header.scenario_toml)?,
            j(&header.axes)?,
            header.total_cases,
            j(&header.shard)?,
        );
        json.writer()
            .write_all(head.as_bytes())
            .map_err(|e| io_err(json_path, e))?;
        Ok(SweepWriter {
            csv,
            json,
            first: true,
        })
    }

    /// Append one result (in case order).
    pub fn push(&mut self, r: &CaseResult) -> Result<()> {
        use std::io::Write;
        if let Some((f, fmt)) = &mut self.csv {
            let path = f.target().to_path_buf();
            let row = csv_row(r, fmt);
            let mut w = csv::WriterBuilder::new()
                .has_headers(false)
                .from_writer(f.writer());
            w.write_record(&row)
                .and_then(|_| w.flush().map_err(csv::Error::from))
                .map_err(|e| io_err(&path, std::io::Error::other(e)))?;
        }
        let path = self.json.target().to_path_buf();
        let sep = if self.first { "\n" } else { ",\n" };
        self.first = false;
        let text = serde_json::to_string(r).map_err(|e| io_err(&path, std::io::Error::other(e)))?;
        let w = self.json.writer();
        w.write_all(sep.as_bytes())
            .and_then(|_| w.write_all(text.as_bytes()))
            .map_err(|e| io_err(&path, e))
    }

    /// Close the JSON and move the files into place.
    pub fn finish(mut self) -> Result<()> {
        use std::io::Write;
        let path = self.json.target().to_path_buf();
        self.json
            .writer()
            .write_all(b"\n]}\n")
            .map_err(|e| io_err(&path, e))?;
        self.json.commit()?;
        if let Some((f, _)) = self.csv {
            f.commit()?;
        }
        Ok(())
    }
}

/// JSON text of header values of different types through one closure.
mod erased_json {
    use crate::error::Result;
    use std::path::Path;

    pub trait Erased {
        fn text(&self, path: &Path) -> Result<String>;
    }

    impl<T: serde::Serialize> Erased for T {
        fn text(&self, path: &Path) -> Result<String> {
            serde_json::to_string(self).map_err(|e| super::io_err(path, std::io::Error::other(e)))
        }
    }
}

/// A whole `sweep.json` or shard file read back (for `vdyn merge`): the base scenario's text,
/// the axes, and the results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepFile {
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
    /// Results, in case order.
    pub cases: Vec<CaseResult>,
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
        lines: std::io::Lines<std::io::BufReader<std::fs::File>>,
        line: usize,
        done: bool,
    },
    Memory(std::vec::IntoIter<CaseResult>),
}

/// The end of the first line of a file written by [`SweepWriter`].
const CASES_OPEN: &str = "\"cases\":[";

impl CaseReader {
    /// Open `path` and read its header.
    pub fn open(path: &std::path::Path) -> Result<CaseReader> {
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
        let file = std::fs::File::open(path).map_err(read_err)?;
        let mut lines = std::io::BufReader::new(file).lines();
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
                    done: false,
                },
            });
        }
        let mut whole: SweepFile =
            serde_json::from_str(&crate::error::read_text(path)?).map_err(|e| bad(None, e))?;
        let cases = std::mem::take(&mut whole.cases);
        Ok(CaseReader {
            path: path.to_path_buf(),
            header: whole,
            source: CaseSource::Memory(cases.into_iter()),
        })
    }

    /// Everything but the cases (its `cases` is empty).
    pub fn header(&self) -> &SweepFile {
        &self.header
    }

    /// The file.
    pub fn path(&self) -> &std::path::Path {
        &self.path
    }

    /// The next case, or `None` after the last. The second value is the line it was read from
    /// (0 for a file read whole).
    pub fn next_case(&mut self) -> Result<Option<(CaseResult, usize)>> {
        match &mut self.source {
            CaseSource::Memory(cases) => Ok(cases.next().map(|c| (c, 0))),
            CaseSource::Lines { lines, line, done } => {
                if *done {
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
                if text.trim() == "]}" {
                    *done = true;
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

/// What [`merge`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct Merged {
    /// Cases in the sweep.
    pub cases: usize,
    /// Of which failed.
    pub failed: usize,
    /// The files written.
    pub paths: Vec<PathBuf>,
}

/// Merge the shard files `paths` (all N shards of one sweep split with `--shard K/N`, each once;
/// or one whole sweep file) into `sweep.csv` and `sweep.json` under `dir`, identical to the
/// unsharded sweep's. The shards are read side by side, one case at a time, so memory does not
/// grow with the sweep. Shards that do not make up one whole sweep are an [`Error::Merge`],
/// found before anything is written; a malformed case found later leaves no output file.
pub fn merge(paths: &[PathBuf], dir: &std::path::Path) -> Result<Merged> {
    let problem = |message: String| Error::Merge { message };
    let mut readers = paths
        .iter()
        .map(|p| CaseReader::open(p))
        .collect::<Result<Vec<_>>>()?;
    let first = readers
        .first()
        .ok_or_else(|| problem("no shards to merge".into()))?
        .header()
        .clone();
    let count = first.shard.count;
    let mut by_index: Vec<Option<usize>> = vec![None; count];
    for (k, r) in readers.iter().enumerate() {
        let h = r.header();
        let name = r.path().display();
        if h.scenario_toml != first.scenario_toml
            || h.axes != first.axes
            || h.total_cases != first.total_cases
        {
            return Err(problem(format!(
                "{name}: shard {}/{} belongs to another sweep (its scenario or axes differ)",
                h.shard.index, h.shard.count
            )));
        }
        if h.shard.count != count || h.shard.index >= count {
            return Err(problem(format!(
                "{name}: shard {}/{} does not belong to a sweep split {count} ways like {}",
                h.shard.index,
                h.shard.count,
                readers[0].path().display()
            )));
        }
        if let Some(other) = by_index[h.shard.index].replace(k) {
            return Err(problem(format!(
                "{name}: shard {}/{count} is also {}; each case must appear once",
                h.shard.index,
                readers[other].path().display()
            )));
        }
    }
    let absent: Vec<usize> = (0..count).filter(|k| by_index[*k].is_none()).collect();
    if !absent.is_empty() {
        let missing: usize = absent
            .iter()
            .map(|k| {
                Shard { index: *k, count }
                    .indices(first.total_cases)
                    .count()
            })
            .sum();
        return Err(problem(format!(
            "{missing} case(s) missing (first: {}): shard(s) {} of {count} absent",
            absent[0],
            absent
                .iter()
                .map(|k| k.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    let header = SweepHeader {
        scenario: first.scenario.clone(),
        scenario_toml: first.scenario_toml.clone(),
        axes: first.axes.clone(),
        total_cases: first.total_cases,
        shard: Shard::ALL,
    };
    let mut out = SweepWriter::create(&header, dir)?;
    let mut failed = 0;
    for i in 0..first.total_cases {
        let r = &mut readers[by_index[i % count].expect("every shard present")];
        let Some((c, line)) = r.next_case()? else {
            return Err(problem(format!(
                "{}: ends before case {i} of the sweep's {}",
                r.path().display(),
                first.total_cases
            )));
        };
        if c.case != i {
            let place = match line {
                0 => r.path().display().to_string(),
                n => format!("{}, line {n}", r.path().display()),
            };
            return Err(problem(format!(
                "{place}: case {} where case {i} was expected",
                c.case
            )));
        }
        failed += usize::from(c.status == CaseStatus::Failed);
        out.push(&c)?;
    }
    for r in &mut readers {
        if let Some((c, line)) = r.next_case()? {
            return Err(problem(format!(
                "{}, line {line}: case {} is beyond the sweep's {} cases",
                r.path().display(),
                c.case,
                first.total_cases
            )));
        }
    }
    out.finish()?;
    Ok(Merged {
        cases: first.total_cases,
        failed,
        paths: SweepWriter::paths(&header, dir),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_parse_as_documented() {
        assert_eq!(
            parse_range("0.7..1.3", 0.1).unwrap(),
            vec![0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3]
        );
        assert_eq!(
            parse_range("0.5..1.5:0.25", 0.1).unwrap(),
            vec![0.5, 0.75, 1.0, 1.25, 1.5]
        );
        assert_eq!(
            parse_range("0.5..1.4:0.25", 0.1).unwrap(),
            vec![0.5, 0.75, 1.0, 1.25]
        );
        assert_eq!(
            parse_range("0.7,1.0,1.3", 0.1).unwrap(),
            vec![0.7, 1.0, 1.3]
        );
        assert_eq!(parse_range("1..1", 0.1).unwrap(), vec![1.0]);
        for bad in [
            "1.3..0.7",
            "0.7..1.3:0",
            "0.7..1.3:-0.1",
            "0..1",
            "a..b",
            "1,,2",
            "-1,2",
            "0.7..1.3:nan",
        ] {
            assert!(parse_range(bad, 0.1).is_err(), "{bad}");
        }
        assert!(parse_range("1..2e7:1e-3", 0.1).is_err());
    }

    #[test]
    fn product_is_row_major_and_bounded() {
        let axes = vec![
            Axis {
                kind: AxisKind::Stiffness,
                values: vec![1.0, 2.0],
            },
            Axis {
                kind: AxisKind::Damping,
                values: vec![3.0, 4.0, 5.0],
            },
        ];
        assert_eq!(case_count(&axes).unwrap(), 6);
        assert_eq!(case(&axes, 0).values, vec![1.0, 3.0]);
        assert_eq!(case(&axes, 2).values, vec![1.0, 5.0]);
        assert_eq!(case(&axes, 4).values, vec![2.0, 4.0]);
        let big = vec![
            Axis {
                kind: AxisKind::Stiffness,
                values: vec![1.0; 1001]
            };
            2
        ];
        assert!(case_count(&big).is_err());
        assert!(case_count(&[]).is_err());
    }

    #[test]
    fn shards_partition_the_cases() {
        let s = Shard::parse("1/4").unwrap();
        assert_eq!(s.indices(10).collect::<Vec<_>>(), vec![1, 5, 9]);
        let all: usize = (0..4)
            .map(|k| Shard { index: k, count: 4 }.indices(10).count())
            .sum();
        assert_eq!(all, 10);
        for bad in ["4/4", "1", "a/2", "0/0", "-1/2"] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn axes_multiply_factors() {
        let mut f = Factors::ONE;
        AxisKind::Stiffness.apply(&mut f, 2.0);
        AxisKind::FrontStiffness.apply(&mut f, 1.5);
        AxisKind::RearDamping.apply(&mut f, 0.5);
        assert_eq!(
            (
                f.front_stiffness,
                f.rear_stiffness,
                f.front_damping,
                f.rear_damping
            ),
            (3.0, 2.0, 1.0, 0.5)
        );
    }
}
