//! Running a sweep: each case prepared and run exactly as `vdyn run` would, in parallel, with the
//! results delivered in case order.

use super::plan::{case, case_count, Axis, Case, Param, Shard};
use crate::error::{Error, Result};
use crate::metrics::{DofStats, Flat, Summary};
use crate::scenario::{Scenario, ScenarioSource};
use crate::sim::Simulation;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The most worker threads a sweep takes (`--jobs`): far more than cores on any machine that
/// runs it, and few enough to start in a moment.
pub const MAX_JOBS: usize = 1024;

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
    /// Road holding and travel of every wheel, named as the sweep's `corner_columns`
    /// (absent when failed).
    #[serde(default)]
    pub corners: Option<Flat>,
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

impl CaseStatus {
    /// `ok` or `failed`, as in `sweep.csv` and `sweep.json`.
    pub fn name(self) -> &'static str {
        match self {
            CaseStatus::Ok => "ok",
            CaseStatus::Failed => "failed",
        }
    }
}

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
    /// Write each case's history into `histories/<case>/history.csv` under this directory.
    pub histories: Option<PathBuf>,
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

    /// Check every value of every key axis before anything runs: the base with that one key set
    /// must be a valid scenario. A bad key (unknown, not a number) or a value out of its range
    /// is an input error naming the key and the value. Values that are valid alone but not
    /// together (a case's `run.duration` not a multiple of its `run.step`) fail their case.
    pub fn check(&self) -> Result<()> {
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
            for v in &axis.values {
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

    /// Run one case; failures become a failed result, not an error.
    pub fn run_case(&self, c: &Case) -> CaseResult {
        let outcome =
            self.scenario_for(c)
                .and_then(Simulation::prepare)
                .and_then(|sim| match &self.histories {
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
                corners: Some(summary.corner_values()),
            },
            Err(e) => CaseResult {
                case: c.index,
                values: c.values.clone(),
                status: CaseStatus::Failed,
                message: e.to_string(),
                dofs: None,
                corners: None,
            },
        }
    }

    /// Run this shard's cases on a pool of `jobs` threads (at least 1, at most one per case of
    /// the shard and [`MAX_JOBS`]). Results reach `sink` in case order,
    /// a block at a time, so memory does not grow with the number of cases; `progress` is
    /// called after each case. Results do not depend on `jobs`. Returns (cases run, failed).
    /// A pool that cannot start is an [`Error::ThreadPool`].
    pub fn run(
        &self,
        jobs: usize,
        progress: &(dyn Fn() + Sync),
        sink: &mut dyn FnMut(&CaseResult) -> Result<()>,
    ) -> Result<(usize, usize)> {
        let total = case_count(&self.axes).map_err(|e| self.invalid("sweep axes", e.0))?;
        self.check()?;
        let indices: Vec<usize> = self.shard.indices(total).collect();
        let threads = jobs.clamp(1, indices.len().clamp(1, MAX_JOBS));
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|error| Error::ThreadPool { threads, error })?;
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

fn run_with_history(sim: &Simulation, dir: &Path) -> Result<Summary> {
    std::fs::create_dir_all(dir).map_err(|error| Error::Write {
        path: dir.to_path_buf(),
        error,
    })?;
    let (summary, file) = sim.run_to_history(dir)?;
    file.commit()?;
    Ok(summary)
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
}
