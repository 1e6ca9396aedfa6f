//! `vdyn plot`: figures of finished runs and sweeps, and of a scenario's curves.

use super::UsageError;
use crate::cli::{PlotCommand, PlotTradeoffArgs};
use anyhow::{Context, Result};
use std::path::Path;
use std::process::ExitCode;
use vdyn::figures::{self, Measure, SweepResults, SweepTable};
use vdyn::{sweep, Scenario};

/// The stems of the figures drawn from a sweep's files into its directory (`vdyn plot sweep`
/// and `sweep --plot`, `vdyn plot tradeoff`): they describe that sweep, and a new sweep there
/// removes them (these names only).
pub const SWEEP_FIGURES: [&str; 4] = [
    "sweep_amplitudes",
    "sweep_heatmap",
    figures::sweep::METRICS_STEM,
    figures::tradeoff::TRADEOFF_STEM,
];

/// Whether `stem` is one of [`SWEEP_FIGURES`].
pub fn is_sweep_figure(stem: &str) -> bool {
    SWEEP_FIGURES.contains(&stem)
}

/// Draw the figures of the sweep in `dir` into `out`: its amplitudes (and heat maps), and the
/// `metrics` (`--metric` names; none: the default ones) of its `sweep.csv`. A sweep file
/// without its `sweep.csv` (a hand-made one) draws the amplitudes only, unless metrics were
/// asked for.
pub fn sweep_dir(dir: &Path, out: &Path, metrics: &[String]) -> Result<()> {
    let sweep = SweepResults::read(&dir.join("sweep.json"))?;
    let csv = dir.join(figures::tradeoff::SWEEP_CSV);
    let table = if csv.exists() || !metrics.is_empty() {
        Some(SweepTable::read_any(dir)?)
    } else {
        None
    };
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    figures::sweep_figure(&sweep, table.as_ref(), metrics, out)?;
    Ok(())
}

/// Draw the comfort vs road-holding trade-off of the sweep in `a.dir` into `out`.
fn tradeoff(a: &PlotTradeoffArgs, out: &Path) -> Result<()> {
    let table = SweepTable::read(&a.dir)?;
    let x = match &a.x {
        Some(c) => Measure::Column(c.clone()),
        None => table.default_x().ok_or_else(|| {
            UsageError(format!(
                "{}: {}; choose the x axis with --x COLUMN, one of: {}",
                table.path().display(),
                table.no_default_x_reason(),
                table.numeric_columns().join(", ")
            ))
        })?,
    };
    let y = match &a.y {
        Some(c) => Measure::Column(c.clone()),
        None => Measure::LargestDynamicLoadCoefficient,
    };
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    figures::tradeoff_figure(&table, &x, &y, out)?;
    if table.failed_cases() > 0 {
        eprintln!(
            "{}: {} failed case(s) left out",
            table.path().display(),
            table.failed_cases()
        );
    }
    Ok(())
}

pub fn run(cmd: &PlotCommand) -> Result<ExitCode> {
    let written = match cmd {
        PlotCommand::Compare(a) => {
            for r in &a.runs {
                if vdyn::output::find_history(r).is_none() {
                    return Err(UsageError(format!(
                        "{}: no history.csv or history.npy (expected a run directory written by `vdyn run`)",
                        r.display()
                    ))
                    .into());
                }
            }
            std::fs::create_dir_all(&a.output)
                .with_context(|| format!("creating {}", a.output.display()))?;
            figures::compare_figures(&a.runs, &a.output)?;
            a.output.clone()
        }
        PlotCommand::Sweep(a) => {
            let out = a.output.clone().unwrap_or_else(|| a.dir.clone());
            sweep_dir(&a.dir, &out, &a.metrics)?;
            out
        }
        PlotCommand::Tradeoff(a) => {
            let out = a.output.clone().unwrap_or_else(|| a.dir.clone());
            tradeoff(a, &out)?;
            out
        }
        PlotCommand::Curves(a) => {
            let s = Scenario::from_file(&a.scenario)?;
            let factors = sweep::parse_range(&a.factors, 0.1)
                .map_err(|e| UsageError(format!("--factors: {e}")))?;
            let out = a.output.join(&s.name);
            std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
            figures::curve_figures(&s, &factors, &out)?;
            out
        }
    };
    println!("figures -> {}", written.display());
    Ok(ExitCode::SUCCESS)
}
