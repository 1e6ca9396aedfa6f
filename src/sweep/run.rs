//! Running a sweep: each case prepared and run exactly as `vdyn run` would, in parallel, with the
//! results delivered in case order.

use super::case::{CaseResult, CaseStatus};
use super::file::CaseReader;
use super::plan::{case, case_count, Axis, Case, Param, Shard, SweepMethod};
use crate::error::{Error, Result};
use crate::metrics::Summary;
use crate::scenario::{Scenario, ScenarioSource};
use crate::sim::Simulation;
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The most worker threads a sweep takes (`--jobs`): far more than cores on any machine that
/// runs it, and few enough to start in a moment.
pub const MAX_JOBS: usize = 1024;

/// Everything a sweep needs.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The base scenario.
    pub base: Scenario,
    /// The base scenario's TOML, which key axes ([`Param::Key`]) set keys in; needed only when
    /// there is one. `base` must be its [`ScenarioSource::scenario`].
    pub source: Option<Arc<ScenarioSource>>,
    /// The axes.
    pub axes: Vec<Axis>,
    /// Which cases to run.
    pub shard: Shard,
    /// Write each case's history into `histories/<case>/history.csv` under this directory
    /// (time-domain sweeps only: a spectral case has no history).
    pub histories: Option<PathBuf>,
    /// How each case is evaluated: a time-domain run, or the spectral method.
    pub method: SweepMethod,
    /// The spectral method's grid of log-spaced spatial frequencies over the road's band (2 ..
    /// [`crate::api::MAX_ANALYSIS_POINTS`]; `vdyn spectral --points`, default
    /// [`crate::analysis::spectral::DEFAULT_POINTS`]); unused by a time-domain sweep.
    pub points: usize,
}

/// Cases per parallel block of [`Sweep::run`].
const BLOCK: usize = 1024;

impl Sweep {
    /// The base scenario with case `c`'s keys set and factors applied. Without key axes this
    /// is the base itself with its factors multiplied; with them, the base TOML with the keys
    /// set, validated as a file (an invalid value is an input error naming the key).
    pub fn scenario_for(&self, c: &Case) -> Result<Scenario> {
        let keys: Vec<(&str, f64)> = self
            .axes
            .iter()
            .zip(&c.values)
            .filter_map(|(a, v)| Some((a.param.key()?, *v)))
            .collect();
        let mut s = if keys.is_empty() {
            self.base.clone()
        } else {
            self.source()?.with_numbers(&keys)?
        };
        for (axis, v) in self.axes.iter().zip(&c.values) {
            if let Param::Factor(kind) = axis.param {
                kind.apply(&mut s.suspension.factors, *v);
            }
        }
        s.name = format!("{}-case{}", self.base.name, c.index);
        Ok(s)
    }

    /// The named columns of this sweep's `sweep.csv` after its fixed ones (the header's
    /// `corner_columns`): the wheel, travel and seat columns of a time-domain sweep
    /// ([`super::corner_columns`]), the spectral columns of a spectral one
    /// ([`super::spectral_columns_of`]).
    pub fn corner_columns(&self) -> Vec<String> {
        match self.method {
            SweepMethod::Time => super::file::corner_columns(&self.base),
            SweepMethod::Spectral => super::spectral::spectral_columns_of(&self.base),
        }
    }

    /// Check every value of every key axis before anything runs: the base with that one key set
    /// must be a valid scenario. A bad key (unknown, not a number) or a value out of its range
    /// is an input error naming the key and the value. Values that are valid alone but not
    /// together (a case's `run.duration` not a multiple of its `run.step`) fail their case.
    ///
    /// A spectral sweep also needs an ISO 8608 road in its base scenario (no key makes one)
    /// ([`Error::SpectralRoad`]), a grid of 2 .. [`crate::api::MAX_ANALYSIS_POINTS`] points
    /// ([`Error::Option`]), and no histories.
    pub fn check(&self) -> Result<()> {
        self.check_method()?;
        self.check_keys(true)
    }

    /// What a spectral sweep needs besides its keys (see [`Sweep::check`]).
    fn check_method(&self) -> Result<()> {
        if self.method != SweepMethod::Spectral {
            return Ok(());
        }
        let max = crate::api::MAX_ANALYSIS_POINTS;
        if !(2..=max).contains(&self.points) {
            return Err(Error::Option {
                message: format!("--points {}: expected 2 .. {max}", self.points),
            });
        }
        if self.histories.is_some() {
            return Err(Error::Option {
                message: "--keep-histories: a spectral sweep runs no history".into(),
            });
        }
        if self.base.road_generator.is_none() {
            return Err(Error::SpectralRoad {
                file: self.base.source.clone(),
                road: self.base.road_label().to_string(),
            });
        }
        Ok(())
    }

    /// The keys of the key axes (each swept once, each a number in the scenario), and with
    /// `values` every value as [`Sweep::check`] says.
    fn check_keys(&self, values: bool) -> Result<()> {
        for axis in &self.axes {
            let Some(key) = axis.param.key() else {
                continue;
            };
            if self
                .axes
                .iter()
                .filter(|a| a.param.key() == Some(key))
                .count()
                > 1
            {
                return Err(self.invalid(key, "is swept by two axes".into()));
            }
            let source = self.source()?;
            source.check_numeric(key)?;
            if !values {
                continue;
            }
            for (i, v) in axis.values.iter().enumerate() {
                if i % 1024 == 0 {
                    // A million values take a while: a signal stops them.
                    crate::interrupt::check()?;
                }
                source.with_numbers(&[(key, *v)])?;
            }
        }
        Ok(())
    }

    fn source(&self) -> Result<&ScenarioSource> {
        self.source.as_deref().ok_or_else(|| {
            self.invalid(
                "sweep axes",
                "a key axis needs the base scenario's TOML (Sweep::source)".into(),
            )
        })
    }

    fn invalid(&self, key: &str, message: String) -> Error {
        Error::Invalid {
            file: self.base.source.clone(),
            key: key.into(),
            message,
        }
    }

    /// Run one case. Its own failures (bad parameters for this case, divergence) become a
    /// failed result; an error is what stops the whole sweep: a signal ([`Error::Interrupted`])
    /// or a failure to write the case's history (a full disk), after which the case's history
    /// directory is removed.
    pub fn run_case(&self, c: &Case) -> Result<CaseResult> {
        if self.method == SweepMethod::Spectral {
            return self.spectral_case(c);
        }
        let sim = self.scenario_for(c).and_then(Simulation::prepare);
        let outcome = sim.and_then(|sim| match &self.histories {
            None => sim.run_summary().map(|(s, _)| s),
            Some(dir) => run_with_history(&sim, &dir.join(c.index.to_string())),
        });
        match outcome {
            Ok(summary) => Ok(CaseResult {
                case: c.index,
                values: c.values.clone(),
                status: CaseStatus::Ok,
                message: String::new(),
                dofs: Some(summary.dofs.0),
                corners: Some(summary.corner_values()),
                warnings: summary.warnings,
                spectral: None,
            }),
            Err(e) => failed(c, e),
        }
    }

    /// Case `c` by the spectral method, as `vdyn spectral` evaluates its scenario: the model
    /// prepared at rest ([`Simulation::prepare_at_rest`], no integrator checks) and
    /// [`Simulation::spectral`] on [`Sweep::points`] frequencies. A case that does not
    /// prepare or linearise fails.
    fn spectral_case(&self, c: &Case) -> Result<CaseResult> {
        let spectral = self
            .scenario_for(c)
            .and_then(Simulation::prepare_at_rest)
            .and_then(|sim| sim.spectral(self.points));
        match spectral {
            Ok(s) => Ok(CaseResult {
                case: c.index,
                values: c.values.clone(),
                status: CaseStatus::Ok,
                message: String::new(),
                warnings: Vec::new(),
                dofs: None,
                corners: None,
                spectral: Some(super::spectral::spectral_values(&s)),
            }),
            Err(e) => failed(c, e),
        }
    }

    /// Run this shard's cases on a pool of `jobs` threads (at least 1, at most one per case of
    /// the shard and [`MAX_JOBS`]). Results reach `sink` in case order, a block at a time, so
    /// memory does not grow with the number of cases; `progress` is called after each case.
    /// Results do not depend on `jobs`. A case whose result is in `previous` (the file of an
    /// interrupted run of this sweep, [`Previous`]) is taken from it instead of being run.
    ///
    /// Call [`Sweep::check`] first (the CLI validates the same values before it writes
    /// anything): `run` checks the keys but not every value again (a million of them take a
    /// while, after the outputs are opened), and a value [`Sweep::check`] would refuse fails
    /// its case instead.
    ///
    /// On SIGINT or SIGTERM ([`crate::interrupt`]) the cases not finished are skipped: the
    /// outcome lists them as missing, with the signal. A pool that cannot start is an
    /// [`Error::ThreadPool`]; an error of a case that stops the sweep ([`Sweep::run_case`]) is
    /// returned once the cases under way have ended.
    pub fn run(
        &self,
        jobs: usize,
        progress: &(dyn Fn() + Sync),
        mut previous: Option<&mut Previous>,
        sink: &mut dyn FnMut(&CaseResult) -> Result<()>,
    ) -> Result<Outcome> {
        let total = case_count(&self.axes).map_err(|e| self.invalid("sweep axes", e.0))?;
        self.check_method()?;
        self.check_keys(false)?;
        let indices: Vec<usize> = self.shard.indices(total).collect();
        let threads = jobs.clamp(1, indices.len().clamp(1, MAX_JOBS));
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|error| Error::ThreadPool { threads, error })?;
        let mut out = Outcome::default();
        // The caller's cancel tokens, for the worker threads.
        let tokens = crate::interrupt::current();
        // Set when a case fails to write: the cases not yet started are not started.
        let stop = std::sync::atomic::AtomicBool::new(false);
        // Blocks are large enough to keep every thread busy and small enough that their
        // results take well under a megabyte.
        // A reused case of a sweep that keeps histories needs its history (a file of a run
        // without --keep-histories has none): without it the case runs again.
        let history = self
            .histories
            .as_ref()
            .map(|dir| (dir, self.base.run.history_format.file_name()));
        for block in indices.chunks(BLOCK) {
            let mut earlier = Vec::with_capacity(block.len());
            for &i in block {
                let reused = match previous.as_deref_mut() {
                    Some(p) => p.take(i, &case(&self.axes, i).values)?,
                    None => None,
                };
                earlier.push(reused.filter(|r| {
                    history.is_none_or(|(dir, name)| {
                        r.status == CaseStatus::Failed
                            || dir.join(i.to_string()).join(name).is_file()
                    })
                }));
            }
            if out.signal.is_some() {
                // Interrupted: only what the previous file has.
                for (&i, r) in block.iter().zip(earlier) {
                    match r {
                        Some(r) => {
                            out.done += 1;
                            out.failed += usize::from(r.status == CaseStatus::Failed);
                            sink(&r)?;
                        }
                        None => out.missing.push(i),
                    }
                }
                continue;
            }
            // `Ok(None)`: not started, because another case stopped the sweep.
            // The calling thread waits under no token: if it is a worker of another pool it
            // runs that pool's jobs meanwhile, which are not this sweep's.
            let waiting = crate::interrupt::Within::clear();
            let results: Vec<Result<Option<CaseResult>>> = pool.install(|| {
                block
                    .par_iter()
                    .zip(earlier.into_par_iter())
                    .map(|(&i, earlier)| {
                        let _tokens = crate::interrupt::Within::set(&tokens);
                        let r = match earlier {
                            Some(r) => r,
                            None => {
                                if stop.load(std::sync::atomic::Ordering::Relaxed) {
                                    return Ok(None);
                                }
                                crate::interrupt::check()?;
                                let r = self.run_case(&case(&self.axes, i));
                                if r.is_err() {
                                    stop.store(true, std::sync::atomic::Ordering::Relaxed);
                                }
                                r?
                            }
                        };
                        progress();
                        Ok(Some(r))
                    })
                    .collect()
            });
            drop(waiting);
            let mut first_error = None;
            for (&i, r) in block.iter().zip(results) {
                match r {
                    Ok(Some(r)) => {
                        out.done += 1;
                        out.failed += usize::from(r.status == CaseStatus::Failed);
                        sink(&r)?;
                    }
                    Ok(None) => out.missing.push(i),
                    Err(Error::Interrupted { signal }) => {
                        out.signal = Some(signal);
                        out.missing.push(i);
                    }
                    Err(e) => {
                        first_error.get_or_insert(e);
                    }
                }
            }
            if let Some(e) = first_error {
                return Err(e);
            }
        }
        if let Some(p) = previous {
            p.finish()?;
        }
        Ok(out)
    }
}

/// What a [`Sweep::run`] did.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Outcome {
    /// Cases with a result (run, or taken from the previous file).
    pub done: usize,
    /// Of those, failed.
    pub failed: usize,
    /// Cases without a result, in case order: the sweep was interrupted.
    pub missing: Vec<usize>,
    /// The signal that interrupted it.
    pub signal: Option<i32>,
}

/// The failed result of case `c` for its own error `e`, or `e` when it stops the sweep.
fn failed(c: &Case, e: Error) -> Result<CaseResult> {
    if stops_the_sweep(&e) {
        return Err(e);
    }
    Ok(CaseResult {
        case: c.index,
        values: c.values.clone(),
        status: CaseStatus::Failed,
        message: e.to_string(),
        warnings: Vec::new(),
        dofs: None,
        corners: None,
        spectral: None,
    })
}

/// Errors of a case that stop its sweep rather than fail the case: a signal, and failures to
/// write its files (the next case would hit the same full disk).
fn stops_the_sweep(e: &Error) -> bool {
    matches!(
        e,
        Error::Interrupted { .. } | Error::Write { .. } | Error::Csv { .. } | Error::Json { .. }
    )
}

/// The results of an interrupted run of a sweep, read back from its file for
/// `vdyn sweep --resume`: [`Sweep::run`] takes each case from it that it holds.
pub struct Previous {
    reader: CaseReader,
    next: Option<CaseResult>,
}

impl Previous {
    /// Read the cases of `reader` (a sweep or shard file whose header is this sweep's).
    pub fn new(mut reader: CaseReader) -> Result<Previous> {
        let next = reader.next_case()?.map(|(c, _)| c);
        Ok(Previous { reader, next })
    }

    /// Read the cases of the sweep or shard file at `path` (whose header is `sweep`'s), after
    /// reading the whole file once to check that every case in it is one of `sweep`'s shard,
    /// with its axis values, in increasing order: a file with a case past the plan (case 99
    /// of 10) is refused before any case runs, not after all have. The error names the file,
    /// the line and the case. Memory does not grow with the file: it is read twice, one case
    /// at a time.
    pub fn checked(path: &Path, sweep: &Sweep) -> Result<Previous> {
        let total = case_count(&sweep.axes).map_err(|e| sweep.invalid("sweep axes", e.0))?;
        let mut reader = CaseReader::open(path)?;
        let mut last: Option<usize> = None;
        while let Some((c, line)) = reader.next_case()? {
            let problem = if c.case >= total {
                Some(format!("the sweep has {total} cases (0 to {})", total - 1))
            } else if !sweep.shard.contains(c.case) {
                Some(format!(
                    "it is not a case of shard {}/{}",
                    sweep.shard.index, sweep.shard.count
                ))
            } else if last.is_some_and(|l| c.case <= l) {
                Some("the cases are out of order".into())
            } else if c.values != case(&sweep.axes, c.case).values {
                Some("its axis values are not this sweep's".into())
            } else {
                None
            };
            if let Some(problem) = problem {
                return Err(Error::Table {
                    source_name: path.display().to_string(),
                    row: (line > 0).then_some(line),
                    message: format!(
                        "case {}: {problem}; not a file to resume: remove it, or write to \
                         another directory",
                        c.case
                    ),
                });
            }
            last = Some(c.case);
        }
        Previous::new(CaseReader::open(path)?)
    }

    /// The result of case `index` (whose axis values are `values`), if the file has it. Cases
    /// must come in the order the sweep runs them, which is the order the file lists them in.
    fn take(&mut self, index: usize, values: &[f64]) -> Result<Option<CaseResult>> {
        match &self.next {
            Some(c) if c.case == index && c.values != values => Err(self.stray(c.case)),
            Some(c) if c.case == index => {
                let c = self.next.take();
                self.next = self.reader.next_case()?.map(|(c, _)| c);
                Ok(c)
            }
            Some(c) if c.case < index => Err(self.stray(c.case)),
            _ => Ok(None),
        }
    }

    /// Every case of the file must have been taken.
    fn finish(&mut self) -> Result<()> {
        match &self.next {
            Some(c) => Err(self.stray(c.case)),
            None => Ok(()),
        }
    }

    fn stray(&self, case: usize) -> Error {
        Error::Table {
            source_name: self.reader.path().display().to_string(),
            row: None,
            message: format!(
                "case {case} is not a case of this sweep or is out of order: not a file to \
                 resume"
            ),
        }
    }
}

fn run_with_history(sim: &Simulation, dir: &Path) -> Result<Summary> {
    let created = !dir.exists();
    std::fs::create_dir_all(dir).map_err(|error| Error::Write {
        path: dir.to_path_buf(),
        error,
    })?;
    let result = sim
        .run_to_history(dir)
        .and_then(|(summary, file)| file.commit().map(|()| summary));
    if result.is_err() && created {
        // Only removes the directory if nothing else is in it.
        let _ = std::fs::remove_dir(dir);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn status_names_are_their_serde_names() {
        for s in [CaseStatus::Ok, CaseStatus::Failed] {
            assert_eq!(
                serde_json::to_string(&s).unwrap(),
                format!("\"{}\"", s.name())
            );
        }
        assert_eq!(CaseStatus::Failed.name(), "failed");
    }

    /// A file of cases 0 and 2 (1 missing): each is taken once, in order, with its values;
    /// case 1 is not there; a case with other values, or one left over, is not a file to resume.
    #[test]
    fn previous_results_are_taken_in_order_and_checked() {
        use super::super::file::{write_interrupted_file, JSON_NAME};
        let dir = tempfile::TempDir::new().unwrap();
        let written = write_interrupted_file(dir.path());
        let case = |i: usize| Some(written[i / 2].clone());
        let open = || Previous::new(CaseReader::open(&dir.path().join(JSON_NAME)).unwrap());
        let mut p = open().unwrap();
        assert_eq!(p.take(0, &[0.5]).unwrap(), case(0));
        assert_eq!(p.take(1, &[1.0]).unwrap(), None);
        assert_eq!(p.take(2, &[2.0]).unwrap(), case(2));
        assert!(p.finish().is_ok());
        // Other values for the same case: another sweep's result.
        let mut p = open().unwrap();
        assert!(p.take(0, &[0.7]).is_err());
        // Case 0 skipped by the sweep: out of order.
        let mut p = open().unwrap();
        assert!(p.take(1, &[1.0]).is_err());
        // Case 2 never asked for: left over.
        let mut p = open().unwrap();
        assert_eq!(p.take(0, &[0.5]).unwrap(), case(0));
        assert!(p.finish().is_err());
    }
}
