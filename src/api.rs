//! In-memory entry points: a run or a sweep whose results come back as values, for a program
//! (or the Python module) that uses vdyn without going through files.
//!
//! ```no_run
//! let sc = vdyn::Scenario::from_file(std::path::Path::new("scenarios/hole_loaded.toml"))?;
//! let out = vdyn::run(&sc, &vdyn::RunOptions::default())?;
//! let xp = out.history.as_ref().and_then(|h| h.column("xp")).expect("a bounce column");
//! println!("{} samples, bounce amplitude {} m", xp.len(), out.summary.dofs.0[0].amplitude);
//! # Ok::<(), vdyn::Error>(())
//! ```
//!
//! The values are those `vdyn run` and `vdyn sweep` write: the same computation, and the files
//! hold the shortest text that reads back to each `f64`.

use crate::error::Result;
use crate::integrate::{GridObserver, Sample};
use crate::metrics::Summary;
use crate::metrics::Warning;
use crate::output::{finished, AtomicFile, HistoryFormat, HistoryWriter, Layout, OutputSet};
use crate::scenario::Scenario;
use crate::sim::Simulation;
use crate::sweep::{CaseResult, Outcome, Sweep};
use std::path::Path;

/// What [`run`] keeps besides the summary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunOptions {
    /// Keep the time history (the columns of `history.csv`) in memory; without it the run
    /// computes the summary only, as a sweep case does.
    pub history: bool,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions { history: true }
    }
}

/// A history in memory: the columns of `history.csv`, by name, one value per output step.
#[derive(Debug, Clone, PartialEq)]
pub struct HistoryColumns {
    layout: Layout,
    names: Vec<String>,
    /// `columns[j][k]`: column j at output step k.
    columns: Vec<Vec<f64>>,
}

impl HistoryColumns {
    /// The column names, in `history.csv` order (`t` first).
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Every column, in [`HistoryColumns::names`] order.
    pub fn columns(&self) -> &[Vec<f64>] {
        &self.columns
    }

    /// The column `name`, if the history has it.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        let j = self.names.iter().position(|n| n == name)?;
        Some(&self.columns[j])
    }

    /// The number of rows (output steps).
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }
}

/// Collects a run's samples into [`HistoryColumns`].
struct Collector {
    layout: Layout,
    row: Vec<f64>,
    columns: Vec<Vec<f64>>,
}

impl GridObserver for Collector {
    fn sample(&mut self, sample: &Sample) -> Result<()> {
        self.layout.fill(sample, &mut self.row);
        for (c, v) in self.columns.iter_mut().zip(&self.row) {
            c.push(*v);
        }
        Ok(())
    }
}

/// What a run gives: its summary (what `summary.json` holds), its history if kept, and its
/// warnings (also in the summary).
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// The summary, as `summary.json` serialises it.
    pub summary: Summary,
    /// The history, with [`RunOptions::history`].
    pub history: Option<HistoryColumns>,
    /// The run's warnings (the summary's `warnings`).
    pub warnings: Vec<Warning>,
    /// The generated road (ISO 8608) as `road.csv` holds it; `None` for other roads.
    pub road_csv: Option<String>,
}

/// Prepare and run `scenario` as `vdyn run` does, keeping the results in memory. Bad input is
/// an error naming the key, as for the command; so is a run that diverges. A signal, or
/// [`crate::interrupt::request`], stops it with [`crate::Error::Interrupted`].
pub fn run(scenario: &Scenario, options: &RunOptions) -> Result<RunOutput> {
    let sim = Simulation::prepare(scenario.clone())?;
    let (summary, history) = if options.history {
        let layout = history_layout(&sim.scenario);
        let grid = sim.output_grid();
        let rows = usize::try_from(grid.count).unwrap_or(usize::MAX);
        let mut c = Collector {
            row: vec![0.0; layout.len()],
            columns: (0..layout.len())
                .map(|_| Vec::with_capacity(rows))
                .collect(),
            layout,
        };
        let (summary, _) = sim.run_observed(Some((grid, &mut c)))?;
        let names = c.layout.names().to_vec();
        (
            summary,
            Some(HistoryColumns {
                layout: c.layout,
                names,
                columns: c.columns,
            }),
        )
    } else {
        (sim.run_summary()?.0, None)
    };
    Ok(RunOutput {
        warnings: summary.warnings.clone(),
        road_csv: crate::roadgen::road_csv(
            sim.scenario.road_generator.as_ref(),
            &sim.scenario.road,
        ),
        summary,
        history,
    })
}

/// The history columns of a run of `scenario`: the fixed ones, then each seat point's.
fn history_layout(scenario: &Scenario) -> Layout {
    Layout::new(
        scenario
            .comfort_points
            .iter()
            .map(|p| (p.name.as_str(), [p.x, p.y, p.z])),
    )
}

/// The files a run writes into its directory besides its history: a run removes those of an
/// earlier run that it does not write. (`road.csv` is not one: `vdyn road` writes it there
/// too.)
pub const RUN_FILES: [&str; 2] = ["summary.json", "summary.csv"];

impl RunOutput {
    /// The run's files as `vdyn run` writes them into `dir` (`summary.json`, `summary.csv`,
    /// the history in `format` when it was kept, `road.csv` for a generated road), staged into
    /// `set`: they replace the previous run's together when `set` is committed. Without a kept
    /// history, an earlier run's history is removed, as are both history formats' files other
    /// than the one written.
    pub fn stage(&self, dir: &Path, format: HistoryFormat, set: &mut OutputSet) -> Result<()> {
        let json_path = dir.join("summary.json");
        let json =
            serde_json::to_string_pretty(&self.summary).map_err(|error| crate::Error::Json {
                path: json_path.clone(),
                error,
            })? + "\n";
        set.add(finished(&json_path, json.as_bytes())?);
        set.add(finished(
            &dir.join("summary.csv"),
            self.summary.to_csv().as_bytes(),
        )?);
        if let Some(csv) = &self.road_csv {
            set.add(finished(&dir.join("road.csv"), csv.as_bytes())?);
        }
        for f in [HistoryFormat::Csv, HistoryFormat::Npy] {
            if f != format || self.history.is_none() {
                set.remove(dir.join(f.file_name()));
            }
        }
        if let Some(h) = &self.history {
            let path = dir.join(format.file_name());
            let file = AtomicFile::create(&path)?;
            let layout = h.layout.clone();
            let rows = h.rows() as u64;
            let mut w = HistoryWriter::new(file, format, layout, rows, path)?;
            let mut row = vec![0.0; h.columns.len()];
            for k in 0..h.rows() {
                if k.is_multiple_of(1 << 14) {
                    crate::interrupt::check()?;
                }
                for (r, c) in row.iter_mut().zip(&h.columns) {
                    *r = c[k];
                }
                w.push_row(&row)?;
            }
            set.add(w.finish()?.finish()?);
        }
        Ok(())
    }

    /// Write the run's files into `dir` (created if need be), replacing an earlier run's there
    /// together ([`RunOutput::stage`]).
    pub fn write_dir(&self, dir: &Path, format: HistoryFormat) -> Result<()> {
        std::fs::create_dir_all(dir).map_err(|error| crate::Error::Write {
            path: dir.to_path_buf(),
            error,
        })?;
        let _lock = crate::output::OutputLock::exclusive(dir)?;
        let mut set = OutputSet::new();
        self.stage(dir, format, &mut set)?;
        set.commit()
    }
}

/// How [`sweep`] runs its cases.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SweepOptions {
    /// Worker threads (at least 1; more than the cases are not started).
    pub jobs: usize,
    /// Keep every case's [`CaseResult`] in [`SweepOutput::cases`]; without it only the table
    /// is kept (a few hundred bytes a case instead of a few kilobytes).
    pub keep_cases: bool,
}

impl Default for SweepOptions {
    fn default() -> Self {
        SweepOptions {
            jobs: std::thread::available_parallelism().map_or(1, |n| n.get()),
            keep_cases: true,
        }
    }
}

/// What a sweep gives: every case's result in case order, the `sweep.csv` table of them, and
/// what ran.
#[derive(Debug, Clone)]
pub struct SweepOutput {
    /// The cases' results, in case order (with [`SweepOptions::keep_cases`]; else empty).
    pub cases: Vec<CaseResult>,
    /// The `sweep.csv` text of those cases (header first), as `vdyn sweep` writes it.
    pub csv: String,
    /// Cases run, failed and missing (a signal or [`crate::interrupt::request`] stopped it).
    pub outcome: Outcome,
}

/// Run `plan`'s cases in parallel (results independent of `jobs`), keeping the results in
/// memory. The key axes' values are checked first, as `vdyn sweep` checks them before it
/// starts; a case's own failure is a failed row, not an error. A signal or
/// [`crate::interrupt::request`] stops it with [`crate::Error::Interrupted`].
pub fn sweep(plan: &Sweep, options: &SweepOptions) -> Result<SweepOutput> {
    sweep_with_progress(plan, options, &|| {})
}

/// [`sweep`], calling `progress` (from the worker threads) as each case ends.
pub fn sweep_with_progress(
    plan: &Sweep,
    options: &SweepOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<SweepOutput> {
    plan.check()?;
    let columns = crate::sweep::corner_columns(&plan.base);
    let mut table = crate::sweep::CsvTable::new(&plan.axes, &columns);
    let mut cases = Vec::new();
    let outcome = plan.run(options.jobs.max(1), progress, None, &mut |r| {
        table.push(r);
        if options.keep_cases {
            cases.push(r.clone());
        }
        Ok(())
    })?;
    // Stopped by a signal or a request: not a table of the whole sweep.
    if let Some(signal) = outcome.signal {
        return Err(crate::Error::Interrupted { signal });
    }
    Ok(SweepOutput {
        cases,
        csv: table.finish(),
        outcome,
    })
}
