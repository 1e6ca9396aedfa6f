//! The figure of a sweep: amplitude of every DOF against the first axis, a factor (paper
//! Figs. 9-10) or any key of the scenario (a speed sweep), drawn from a whole (merged)
//! `sweep.json` checked before it is drawn.

use super::panel;
use super::plot::{draw, draw_heat, Figure, HeatFigure, HeatPanel, Series};
use crate::error::{Error, Result};
use crate::model::DOF_NAMES;
use crate::sweep::{Axis, CaseReader, CaseResult, Param, Shard, SweepFile};
use std::path::{Path, PathBuf};

/// The results of a whole sweep that its figure can draw: one or two axes, each with finite
/// values, and every case with one finite value per axis. Built only by
/// [`SweepResults::read`] or [`SweepResults::new`], which check all that.
#[derive(Debug, Clone)]
pub struct SweepResults {
    scenario: String,
    /// The axis along the x axis of the figure.
    first: Axis,
    /// The axis whose values make one line each, if any.
    second: Option<Axis>,
    cases: Vec<CaseResult>,
}

impl SweepResults {
    /// Read and check the sweep file at `path` (a `sweep.json` as `vdyn sweep` or `vdyn merge`
    /// writes it). Malformed JSON and every failed check are input errors naming the file.
    pub fn read(path: &Path) -> Result<SweepResults> {
        let mut reader = CaseReader::open(path)?;
        let mut cases = Vec::new();
        while let Some((case, _line)) = reader.next_case()? {
            cases.push(case);
        }
        if let Some(c) = reader.completion().filter(|c| !c.complete) {
            return Err(Error::Invalid {
                file: path.to_path_buf(),
                key: "complete".into(),
                message: format!(
                    "an interrupted sweep ({} case(s) missing): finish it with `vdyn sweep ... \
                     --resume` first",
                    c.missing.len()
                ),
            });
        }
        let h = reader.header();
        Self::check(path, h.scenario.clone(), h.shard, h.axes.clone(), cases)
    }

    /// Check the contents of a sweep file; `path` names it in errors.
    pub fn new(file: SweepFile, path: &Path) -> Result<SweepResults> {
        Self::check(path, file.scenario, file.shard, file.axes, file.cases)
    }

    fn check(
        path: &Path,
        scenario: String,
        shard: Shard,
        axes: Vec<Axis>,
        cases: Vec<CaseResult>,
    ) -> Result<SweepResults> {
        let bad = |key: String, message: String| Error::Invalid {
            file: path.to_path_buf(),
            key,
            message,
        };
        if shard.count > 1 {
            return Err(bad(
                "shard".into(),
                format!(
                    "shard {}/{} of a sweep; merge the shards first",
                    shard.index, shard.count
                ),
            ));
        }
        let n = axes.len();
        for (i, a) in axes.iter().enumerate() {
            if a.values.is_empty() {
                return Err(bad(format!("axes[{i}].values"), "no values".into()));
            }
            if let Some(v) = a.values.iter().find(|v| !v.is_finite()) {
                return Err(bad(
                    format!("axes[{i}].values"),
                    format!("{v} is not a finite number"),
                ));
            }
        }
        for (k, c) in cases.iter().enumerate() {
            let key = || format!("cases[{k}].values");
            if c.values.len() != n {
                return Err(bad(
                    key(),
                    format!("case {} has {} values for {n} axes", c.case, c.values.len()),
                ));
            }
            if let Some(v) = c.values.iter().find(|v| !v.is_finite()) {
                return Err(bad(
                    key(),
                    format!("case {}: {v} is not a finite number", c.case),
                ));
            }
        }
        let mut axes = axes.into_iter();
        let (Some(first), second, None) = (axes.next(), axes.next(), axes.next()) else {
            return Err(bad(
                "axes".into(),
                format!("a sweep figure needs 1 or 2 axes, this sweep has {n}"),
            ));
        };
        Ok(SweepResults {
            scenario,
            first,
            second,
            cases,
        })
    }

    /// Name of the swept scenario.
    pub fn scenario(&self) -> &str {
        &self.scenario
    }

    /// The axis along the figure's x axis.
    pub fn first_axis(&self) -> &Axis {
        &self.first
    }

    /// The second axis, one line per value, if the sweep has two.
    pub fn second_axis(&self) -> Option<&Axis> {
        self.second.as_ref()
    }

    /// The cases, in file order.
    pub fn cases(&self) -> &[CaseResult] {
        &self.cases
    }
}

/// Draw [`amplitude_figure`] into `dir/sweep_amplitudes.png` and `.svg`; with two axes also
/// [`heat_figure`] into `dir/sweep_heatmap.png` and `.svg`.
pub fn sweep_figure(sweep: &SweepResults, dir: &Path) -> Result<Vec<PathBuf>> {
    let mut out = draw(&amplitude_figure(sweep), &dir.join("sweep_amplitudes"))?;
    if let Some(heat) = heat_figure(sweep) {
        out.extend(draw_heat(&heat, &dir.join("sweep_heatmap"))?);
    }
    Ok(out)
}

/// The label of an axis of the figures: a factor is dimensionless; a key is labelled by
/// itself (its unit is in its name or in docs/scenarios.md).
fn axis_label(axis: &Axis) -> String {
    match &axis.param {
        Param::Factor(kind) => format!("{} factor (-)", kind.name()),
        Param::Key(key) => key.clone(),
    }
}

/// With two axes, one heat map per DOF: its amplitude over the grid of the first axis (x) and
/// the second (y); a failed case is a grey cell. `None` for a one-axis sweep.
pub fn heat_figure(sweep: &SweepResults) -> Option<HeatFigure> {
    let second = sweep.second.as_ref()?;
    let first = &sweep.first;
    let panels = DOF_NAMES
        .iter()
        .enumerate()
        .map(|(k, dof)| {
            let unit = if dof.starts_with("theta") { "rad" } else { "m" };
            let z = second
                .values
                .iter()
                .flat_map(|b| {
                    first.values.iter().map(move |a| {
                        sweep
                            .cases
                            .iter()
                            .find(|c| c.values.first() == Some(a) && c.values.get(1) == Some(b))
                            .and_then(|c| Some(c.dofs?[k].amplitude))
                    })
                })
                .collect();
            HeatPanel {
                label: format!("{dof} amplitude ({unit})"),
                x: first.values.clone(),
                y: second.values.clone(),
                z,
            }
        })
        .collect();
    Some(HeatFigure {
        title: format!(
            "{}: amplitude over {} and {} (representative curves)",
            sweep.scenario,
            first.param.name(),
            second.param.name()
        ),
        x_label: axis_label(first),
        y_label: axis_label(second),
        panels,
    })
}

/// Amplitude of every DOF against the first axis (a factor, or a key labelled by the key);
/// with two axes, one line per value of the second (paper Figs. 9-10). Failed cases are left
/// out.
pub fn amplitude_figure(sweep: &SweepResults) -> Figure {
    let first = &sweep.first;
    let groups: Vec<(String, Option<f64>)> = match &sweep.second {
        Some(b) => b
            .values
            .iter()
            .map(|v| (format!("{} = {v}", b.param.name()), Some(*v)))
            .collect(),
        None => vec![("amplitude".to_string(), None)],
    };
    let panels = DOF_NAMES
        .iter()
        .enumerate()
        .map(|(k, dof)| {
            let unit = if dof.starts_with("theta") { "rad" } else { "m" };
            let series = groups
                .iter()
                .map(|(label, group)| {
                    Series::line(
                        label.clone(),
                        sweep
                            .cases
                            .iter()
                            .filter(|c| group.is_none_or(|v| c.values.get(1) == Some(&v)))
                            .filter_map(|c| Some((*c.values.first()?, c.dofs?[k].amplitude)))
                            .collect(),
                    )
                })
                .collect();
            panel(&format!("{dof} amplitude ({unit})"), series)
        })
        .collect();
    // A factor is dimensionless; a key is labelled by itself (its unit is in its name or in
    // docs/scenarios.md).
    let (what, x_label) = match &first.param {
        Param::Factor(kind) => (
            format!("{} factor", kind.name()),
            format!("{} factor (-)", kind.name()),
        ),
        Param::Key(key) => (key.clone(), key.clone()),
    };
    Figure {
        title: format!(
            "{}: amplitude vs {what} (representative curves)",
            sweep.scenario
        ),
        x_label,
        log_x: false,
        panels,
    }
}
