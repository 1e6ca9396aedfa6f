//! Merging shard files back into one whole sweep.

use super::case::CaseStatus;
use super::file::{CaseReader, SweepHeader, SweepWriter};
use super::plan::Shard;
use super::tally::WarningTally;
use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// What [`merge`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct Merged {
    /// Cases in the sweep.
    pub cases: usize,
    /// Of which failed.
    pub failed: usize,
    /// Their warnings, per kind.
    pub warnings: WarningTally,
    /// The sweep's axes.
    pub axes: Vec<super::plan::Axis>,
    /// The files written.
    pub paths: Vec<PathBuf>,
}

/// Merge the shard files `paths` (all N shards of one sweep split with `--shard K/N`, each once;
/// or one whole sweep file) into `sweep.csv` and `sweep.json` under `dir`, identical to the
/// unsharded sweep's. The shards are read side by side, one case at a time, so memory does not
/// grow with the sweep. Shards that do not make up one whole sweep are an [`Error::Merge`],
/// found before anything is written; a malformed case found later leaves no output file.
pub fn merge(paths: &[PathBuf], dir: &Path) -> Result<Merged> {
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
    for r in &readers {
        r.header().check_header(r.path())?;
    }
    let count = first.shard.count;
    let mut by_index: Vec<Option<usize>> = vec![None; count];
    for (k, r) in readers.iter().enumerate() {
        let h = r.header();
        let name = r.path().display();
        if h.vdyn_version != first.vdyn_version
            || h.method != first.method
            || h.points != first.points
            || h.scenario_toml != first.scenario_toml
            || h.files
                .iter()
                .map(|f| &f.sha256)
                .ne(first.files.iter().map(|f| &f.sha256))
            || h.axes != first.axes
            || h.total_cases != first.total_cases
        {
            return Err(problem(format!(
                "{name}: shard {}/{} belongs to another sweep (its vdyn version, method, scenario, files or axes differ)",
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
    // The reader of each shard index, when none is absent.
    let Some(reader_of) = by_index.iter().copied().collect::<Option<Vec<usize>>>() else {
        let absent: Vec<usize> = (0..count).filter(|k| by_index[*k].is_none()).collect();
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
    };
    let header = SweepHeader {
        vdyn_version: first.vdyn_version.clone(),
        method: first.method,
        points: first.points,
        scenario: first.scenario.clone(),
        scenario_toml: first.scenario_toml.clone(),
        axes: first.axes.clone(),
        total_cases: first.total_cases,
        shard: Shard::ALL,
        corner_columns: first.corner_columns.clone(),
        files: first.files.clone(),
    };
    let mut out = SweepWriter::create(&header, false, dir)?;
    let mut failed = 0;
    let mut warnings = WarningTally::default();
    for i in 0..first.total_cases {
        if i % 4096 == 0 {
            crate::interrupt::check()?;
        }
        let r = &mut readers[reader_of[i % count]];
        let next = r.next_case()?;
        if next.as_ref().is_none_or(|(c, _)| c.case != i) {
            incomplete(r)?;
        }
        let Some((c, line)) = next else {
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
        warnings.add_case(&c);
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
    let mut set = crate::output::OutputSet::new();
    for f in out.finish(&[])? {
        set.add(f);
    }
    set.commit()?;
    Ok(Merged {
        cases: first.total_cases,
        failed,
        warnings,
        paths: SweepWriter::paths(&header, false, dir),
        axes: header.axes,
    })
}

/// An error saying that `r`'s shard is incomplete, if it is (an interrupted shard: its cases
/// are not all there); `Ok` otherwise, for the caller's own message.
fn incomplete(r: &mut CaseReader) -> Result<()> {
    let c = r.read_to_end()?;
    if c.complete {
        return Ok(());
    }
    let h = r.header();
    Err(Error::Merge {
        message: format!(
            "{}: shard {}/{} is incomplete ({} case(s) missing, first: {}): finish it with \
             `vdyn sweep ... --shard {}/{} --resume` first",
            r.path().display(),
            h.shard.index,
            h.shard.count,
            c.missing.len(),
            c.missing.first().map_or("?".into(), |m| m.to_string()),
            h.shard.index,
            h.shard.count
        ),
    })
}
