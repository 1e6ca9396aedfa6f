//! The figure of a sweep: amplitude of every DOF against the first axis, a factor (paper
//! Figs. 9-10) or any key of the scenario (a speed sweep), drawn from a whole (merged)
//! `sweep.json` checked before it is drawn; for a spectral sweep, the r.m.s. of every DOF
//! (`rms.<dof>`) instead of its amplitude.

use super::panel;
use super::plot::{draw, draw_heat, Figure, HeatFigure, HeatPanel, Series};
use super::tradeoff::{is_comfort_total, unit_of, Measure, SweepTable};
use crate::error::{Error, Result};
use crate::metrics::Value;
use crate::model::DOF_NAMES;
use crate::sweep::{Axis, CaseReader, CaseResult, Param, Shard, SweepFile, SweepMethod};
use std::path::{Path, PathBuf};

/// The results of a whole sweep that its figure can draw: one or two axes, each with finite
/// values, and every case with one finite value per axis. Built only by
/// [`SweepResults::read`] or [`SweepResults::new`], which check all that.
#[derive(Debug, Clone)]
pub struct SweepResults {
    scenario: String,
    method: SweepMethod,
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
        let mut r = Self::check(path, h.scenario.clone(), h.shard, h.axes.clone(), cases)?;
        r.method = h.method;
        Ok(r)
    }

    /// Check the contents of a sweep file; `path` names it in errors.
    pub fn new(file: SweepFile, path: &Path) -> Result<SweepResults> {
        let method = file.method;
        let mut r = Self::check(path, file.scenario, file.shard, file.axes, file.cases)?;
        r.method = method;
        Ok(r)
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
            method: SweepMethod::Time,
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

    /// How the cases were evaluated.
    pub fn method(&self) -> SweepMethod {
        self.method
    }

    /// What the figures draw of DOF `k` of case `c`: its amplitude, or for a spectral sweep its
    /// r.m.s. (`rms.<dof>`); `None` for a failed case.
    fn dof_value(&self, c: &CaseResult, k: usize) -> Option<f64> {
        match self.method {
            SweepMethod::Time => Some(c.dofs?[k].amplitude),
            SweepMethod::Spectral => {
                let name = format!("rms.{}", DOF_NAMES[k]);
                match c.spectral.as_ref()?.0.iter().find(|(n, _)| *n == name)? {
                    (_, Value::Number(x)) => Some(*x),
                    _ => None,
                }
            }
        }
    }

    /// The label of DOF `k`'s panels: `x1 amplitude (m)`, or `x1 r.m.s. (m)`.
    fn dof_label(&self, k: usize) -> String {
        let dof = DOF_NAMES[k];
        let unit = if dof.starts_with("theta") { "rad" } else { "m" };
        format!("{dof} {} ({unit})", self.measure())
    }

    /// What the figures draw of each DOF, in words.
    fn measure(&self) -> &'static str {
        match self.method {
            SweepMethod::Time => "amplitude",
            SweepMethod::Spectral => "r.m.s.",
        }
    }
}

/// What an axis sweeps, for titles: `stiffness factor`, or the key.
fn axis_name(axis: &Axis) -> String {
    match &axis.param {
        Param::Factor(kind) => format!("{} factor", kind.name()),
        Param::Key(key) => key.clone(),
    }
}

/// The stem of the figure of the sweep's metrics ([`metrics_figure`]).
pub const METRICS_STEM: &str = "sweep_metrics";

/// Draw [`amplitude_figure`] into `dir/sweep_amplitudes.png` and `.svg`; with two axes also
/// [`heat_figure`] into `dir/sweep_heatmap.png` and `.svg`; and, when `table` (the sweep's
/// `sweep.csv`) has what [`metrics_figure`] draws, that figure into `dir/sweep_metrics.png`
/// and `.svg`. `metrics` are the `--metric` names (none: the default panels).
pub fn sweep_figure(
    sweep: &SweepResults,
    table: Option<&SweepTable>,
    metrics: &[String],
    dir: &Path,
) -> Result<Vec<PathBuf>> {
    // A bad `--metric` is refused before any figure is written.
    let metrics_fig = match table {
        Some(t) => metrics_figure(sweep, t, metrics)?,
        None => None,
    };
    let mut out = draw(&amplitude_figure(sweep), &dir.join("sweep_amplitudes"))?;
    if let Some(heat) = heat_figure(sweep) {
        out.extend(draw_heat(&heat, &dir.join("sweep_heatmap"))?);
    }
    if let Some(fig) = metrics_fig {
        out.extend(draw(&fig, &dir.join(METRICS_STEM))?);
    }
    Ok(out)
}

/// The units of the numeric scenario keys a sweep's `--set` takes, as docs/scenarios.md gives
/// them. The keys of `[vehicle.front]` are listed once for both axles (`vehicle.<axle>.`).
/// A key whose name spells its unit (`run.speed_kmh`) is not listed: its name says it.
const KEY_UNITS: [(&str, &str); 37] = [
    ("vehicle.sprung_mass", "kg"),
    ("vehicle.cg_to_front", "m"),
    ("vehicle.cg_to_rear", "m"),
    ("vehicle.track", "m"),
    ("vehicle.height", "m"),
    ("vehicle.roll_inertia", "kg m^2"),
    ("vehicle.pitch_inertia", "kg m^2"),
    ("vehicle.gravity", "m/s^2"),
    ("vehicle.<axle>.unsprung_mass", "kg"),
    ("vehicle.<axle>.tire_stiffness", "N/m"),
    ("vehicle.<axle>.tire_damping", "N s/m"),
    ("vehicle.<axle>.spring", "N/m"),
    ("vehicle.<axle>.damper", "N s/m"),
    ("vehicle.<axle>.bump_stop.at", "m"),
    ("vehicle.<axle>.rebound_stop.at", "m"),
    ("vehicle.<axle>.tire_radius", "m"),
    ("model.stiffness_factor", "-"),
    ("model.damping_factor", "-"),
    ("road.start", "m"),
    ("road.right_offset", "m"),
    ("road.length", "m"),
    ("road.height", "m"),
    ("road.depth", "m"),
    ("road.stone_width", "m"),
    ("road.gap", "m"),
    ("road.amplitude", "m"),
    ("road.wavelength", "m"),
    ("road.cycles", "-"),
    ("road.gd_n0", "m^3"),
    ("road.waviness", "-"),
    ("road.n_min", "cycles/m"),
    ("road.n_max", "cycles/m"),
    ("road.spacing", "m"),
    ("run.duration", "s"),
    ("run.settle", "s"),
    ("run.step", "s"),
    ("run.output_step", "s"),
];

/// The unit of a numeric scenario key (see [`KEY_UNITS`]), if it has one listed.
pub fn key_unit(key: &str) -> Option<&'static str> {
    let generic = ["vehicle.front.", "vehicle.rear."]
        .iter()
        .find_map(|p| key.strip_prefix(p))
        .map(|rest| format!("vehicle.<axle>.{rest}"));
    let key = generic.as_deref().unwrap_or(key);
    KEY_UNITS.iter().find(|(k, _)| *k == key).map(|(_, u)| *u)
}

/// The label of an axis of the figures: a factor is dimensionless; a key is labelled by
/// itself with its unit where [`key_unit`] knows it (`vehicle.sprung_mass (kg)`).
pub fn axis_label(axis: &Axis) -> String {
    match &axis.param {
        Param::Factor(kind) => format!("{} factor (-)", kind.name()),
        Param::Key(key) => match key_unit(key) {
            Some(unit) => format!("{key} ({unit})"),
            None => key.clone(),
        },
    }
}

/// What one panel of the metrics figure draws: one or more `sweep.csv` columns, each a line
/// (`largest` false), or the largest of them in each case, one line (`largest` true).
#[derive(Debug, Clone)]
struct MetricPanel {
    y_label: String,
    /// (legend entry, columns): a line per entry, the largest of its columns in each case.
    lines: Vec<(String, Vec<String>)>,
}

/// The columns of `names` that `pattern` names: itself, or with `*` standing for one
/// dotted part (the wheel or corner index of `wheels.*.dynamic_load_coefficient`), each
/// with what `*` stood for.
fn matching_columns<'a>(names: &'a [String], pattern: &str) -> Vec<(&'a str, String)> {
    let parts: Vec<&str> = pattern.split('.').collect();
    names
        .iter()
        .filter_map(|n| {
            let cols: Vec<&str> = n.split('.').collect();
            if cols.len() != parts.len() {
                return None;
            }
            let mut star = Vec::new();
            for (p, c) in parts.iter().zip(&cols) {
                if *p == "*" {
                    if c.is_empty() {
                        return None;
                    }
                    star.push(*c);
                } else if p != c {
                    return None;
                }
            }
            Some((n.as_str(), star.join(".")))
        })
        .collect()
}

/// The legend entry of a wheel or corner index (`wheel 3 (front right)`), or the index itself.
fn index_label(index: &str) -> String {
    let wheel = index
        .parse::<usize>()
        .ok()
        .and_then(|i| crate::metrics::WHEEL_NAMES.get(i.checked_sub(1)?));
    match wheel {
        Some(name) => format!("wheel {index} ({})", name.replace('_', " ")),
        None => index.to_string(),
    }
}

/// The columns with a number in some successful case that are like `metric`, for a message
/// about an unknown metric: those sharing its first or its last dotted part (or every numeric
/// column when none does), with `*` written where `metric` has it (`wheels.*.min_load_n`
/// once for the four wheels).
fn similar_columns(table: &SweepTable, metric: &str) -> Vec<String> {
    let parts: Vec<&str> = metric.split('.').collect();
    let starred = |c: &str| -> String {
        let cols: Vec<&str> = c.split('.').collect();
        if cols.len() != parts.len() {
            return c.to_string();
        }
        cols.iter()
            .zip(&parts)
            .map(|(c, p)| if *p == "*" { "*" } else { c })
            .collect::<Vec<_>>()
            .join(".")
    };
    let numeric: Vec<&str> = table
        .names()
        .iter()
        .map(String::as_str)
        .filter(|c| has_number(table, c))
        .collect();
    let first = parts.first().copied().unwrap_or_default();
    let last = parts.last().copied().unwrap_or_default();
    let close: Vec<&str> = numeric
        .iter()
        .copied()
        .filter(|c| {
            (first != "*" && c.split('.').next() == Some(first))
                || (last != "*" && c.rsplit('.').next() == Some(last))
        })
        .collect();
    let mut out: Vec<String> = Vec::new();
    for c in if close.is_empty() { numeric } else { close } {
        let s = starred(c);
        if !out.contains(&s) {
            out.push(s);
        }
    }
    out
}

/// Whether `column` has a number in some successful case.
fn has_number(table: &SweepTable, column: &str) -> bool {
    table
        .cells(column)
        .is_some_and(|c| c.iter().any(Option::is_some))
}

/// The panels of the metrics figure: one per `--metric` (a pattern with `*` gives one line
/// per matching column), or by default, those present of: each seat point's total vibration
/// value `comfort.<point>.av`, the largest `dynamic_load_coefficient` of the wheels, and the
/// largest suspension travel from static (compression or extension) of the corners. An
/// unknown metric, or one with no number in any successful case, is [`Error::Invalid`] naming
/// `sweep.csv` and the metric, with the columns like it.
fn metric_panels(table: &SweepTable, metrics: &[String]) -> Result<Vec<MetricPanel>> {
    let names = table.names();
    if metrics.is_empty() {
        let mut panels: Vec<MetricPanel> = names
            .iter()
            .filter(|c| is_comfort_total(c) && has_number(table, c))
            .map(|c| MetricPanel {
                y_label: Measure::Column(c.clone()).label(),
                lines: vec![(c.clone(), vec![c.clone()])],
            })
            .collect();
        let largest = |patterns: &[&str], label: &str| {
            let cols: Vec<String> = patterns
                .iter()
                .flat_map(|p| matching_columns(names, p))
                .map(|(c, _)| c.to_string())
                .filter(|c| has_number(table, c))
                .collect();
            (!cols.is_empty()).then(|| MetricPanel {
                y_label: label.to_string(),
                lines: vec![(label.to_string(), cols)],
            })
        };
        panels.extend(largest(
            &[
                "wheels.*.dynamic_load_coefficient",
                "dynamic_load_coefficient.*",
            ],
            "largest dynamic load coefficient (-)",
        ));
        panels.extend(largest(
            &["travel.*.max_compression_m", "travel.*.max_extension_m"],
            "largest suspension travel from static (m)",
        ));
        // A spectral sweep's travel: the r.m.s. of each corner's deflection.
        let travel_rms: Vec<String> = (1..=4).map(|i| format!("rms.susp_defl{i}")).collect();
        let travel_rms: Vec<&str> = travel_rms.iter().map(String::as_str).collect();
        panels.extend(largest(&travel_rms, "largest suspension travel r.m.s. (m)"));
        return Ok(panels);
    }
    metrics
        .iter()
        .map(|m| {
            let found: Vec<(&str, String)> = matching_columns(names, m)
                .into_iter()
                .filter(|(c, _)| has_number(table, c))
                .collect();
            if found.is_empty() {
                let what = if matching_columns(names, m).is_empty() {
                    "no sweep.csv column matches it"
                } else {
                    "its columns have no number in any successful case"
                };
                return Err(Error::Invalid {
                    file: table.path().to_path_buf(),
                    key: m.clone(),
                    message: format!(
                        "--metric: {what}; columns with numbers like it: {}",
                        similar_columns(table, m).join(", ")
                    ),
                });
            }
            let unit =
                unit_of(found[0].0).filter(|u| found.iter().all(|(c, _)| unit_of(c) == Some(*u)));
            Ok(MetricPanel {
                y_label: match unit {
                    Some(u) => format!("{m} ({u})"),
                    None => m.clone(),
                },
                lines: found
                    .into_iter()
                    .map(|(c, star)| {
                        let name = if m.contains('*') {
                            index_label(&star)
                        } else {
                            c.to_string()
                        };
                        (name, vec![c.to_string()])
                    })
                    .collect(),
            })
        })
        .collect()
}

/// The study's measures against the first axis of the sweep, from its `sweep.csv` (`table`):
/// one panel per `--metric` in `metrics`, or by default (see [`metric_panels`]) each seat
/// point's comfort, the largest dynamic load coefficient and the largest suspension travel,
/// those the table has. With two axes, one line per value of the second. Every panel's y axis
/// reaches zero, so that a change of a few per cent shows as such. `None` when there is
/// nothing to draw (no default column present and no `--metric`); a bad `--metric` is an
/// error (see [`metric_panels`]).
pub fn metrics_figure(
    sweep: &SweepResults,
    table: &SweepTable,
    metrics: &[String],
) -> Result<Option<Figure>> {
    let panels = metric_panels(table, metrics)?;
    if panels.is_empty() {
        return Ok(None);
    }
    let first = &sweep.first;
    let xs = table.cells(first.param.name()).unwrap_or_default();
    let groups: Vec<(Option<String>, Option<f64>)> = match &sweep.second {
        Some(b) => b
            .values
            .iter()
            .map(|v| (Some(format!("{} = {v}", b.param.name())), Some(*v)))
            .collect(),
        None => vec![(None, None)],
    };
    let seconds = sweep
        .second
        .as_ref()
        .and_then(|b| table.cells(b.param.name()))
        .unwrap_or_default();
    let columns: std::collections::HashMap<&str, Vec<Option<f64>>> = panels
        .iter()
        .flat_map(|p| p.lines.iter().flat_map(|(_, cs)| cs.iter()))
        .filter_map(|c| Some((c.as_str(), table.cells(c)?)))
        .collect();
    let panels = panels
        .iter()
        .map(|p| {
            let series = p
                .lines
                .iter()
                .flat_map(|(name, cols)| {
                    groups
                        .iter()
                        .map(|(glabel, gv)| {
                            let label = match (glabel, p.lines.len()) {
                                (Some(g), 1) => g.clone(),
                                (Some(g), _) => format!("{name}, {g}"),
                                (None, _) => name.clone(),
                            };
                            let points = (0..xs.len())
                                .filter(|&r| {
                                    gv.is_none_or(|v| seconds.get(r).copied().flatten() == Some(v))
                                })
                                .filter_map(|r| {
                                    let x = xs[r]?;
                                    let y = cols
                                        .iter()
                                        .filter_map(|c| {
                                            columns.get(c.as_str())?.get(r).copied().flatten()
                                        })
                                        .reduce(f64::max)?;
                                    Some((x, y))
                                })
                                .collect();
                            Series::line(label, points)
                        })
                        .collect::<Vec<_>>()
                })
                .collect();
            let mut panel = panel(&p.y_label, series);
            panel.include_zero = true;
            panel
        })
        .collect();
    let what = axis_name(first);
    Ok(Some(Figure {
        title: format!("{}: sweep metrics vs {what}", sweep.scenario),
        x_label: axis_label(first),
        log_x: false,
        panels,
    }))
}

/// With two axes, one heat map per DOF: its amplitude over the grid of the first axis (x) and
/// the second (y); a failed case is a grey cell. `None` for a one-axis sweep.
pub fn heat_figure(sweep: &SweepResults) -> Option<HeatFigure> {
    let second = sweep.second.as_ref()?;
    let first = &sweep.first;
    let panels = (0..DOF_NAMES.len())
        .map(|k| {
            let z = second
                .values
                .iter()
                .flat_map(|b| {
                    first.values.iter().map(move |a| {
                        sweep
                            .cases
                            .iter()
                            .find(|c| c.values.first() == Some(a) && c.values.get(1) == Some(b))
                            .and_then(|c| sweep.dof_value(c, k))
                    })
                })
                .collect();
            HeatPanel {
                label: sweep.dof_label(k),
                x: first.values.clone(),
                y: second.values.clone(),
                z,
            }
        })
        .collect();
    Some(HeatFigure {
        title: format!(
            "{}: {} over {} and {}",
            sweep.scenario,
            sweep.measure(),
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
        None => vec![(sweep.measure().to_string(), None)],
    };
    let panels = (0..DOF_NAMES.len())
        .map(|k| {
            let series = groups
                .iter()
                .map(|(label, group)| {
                    Series::line(
                        label.clone(),
                        sweep
                            .cases
                            .iter()
                            .filter(|c| group.is_none_or(|v| c.values.get(1) == Some(&v)))
                            .filter_map(|c| Some((*c.values.first()?, sweep.dof_value(c, k)?)))
                            .collect(),
                    )
                })
                .collect();
            let mut panel = panel(&sweep.dof_label(k), series);
            // A change of a few per cent is not drawn as a full-height swing.
            panel.include_zero = true;
            panel
        })
        .collect();
    let what = axis_name(first);
    let x_label = axis_label(first);
    Figure {
        title: format!("{}: {} vs {what}", sweep.scenario, sweep.measure()),
        x_label,
        log_x: false,
        panels,
    }
}
