//! Figures of run histories: one run's road inputs, wheels, bounce, pitch and roll (paper
//! Figs. 4-7), its tyre loads, suspension travel and seat accelerations, and several runs
//! overlaid (Figs. 5-6).

use super::columns::{wheel_columns, BOUNCE, PITCH, ROLL};
use super::history::History;
use super::plot::{draw, Figure, Panel, Series, MIN_SPAN};
use super::seat::seat_figures;
use super::wheels::{self, RunSummary};
use super::{panel, time_figure};
use crate::error::Result;
use crate::model::{DOF, DOF_NAMES};
use std::path::{Path, PathBuf};

/// The stems of the figures [`run_figures`] draws, besides one `seat_<point>` per seat point.
pub const RUN_FIGURES: [&str; 6] = [
    "road",
    "wheels",
    "bounce",
    "pitch_roll",
    "tyre_loads",
    "suspension_travel",
];

/// The figure files of an earlier `run --plot` in `dir`: what a new run there replaces or
/// removes (only these names, never other files).
pub fn run_figure_files(dir: &Path) -> Vec<PathBuf> {
    owned_figures(dir, &|stem| {
        RUN_FIGURES.contains(&stem) || stem.starts_with("seat_")
    })
}

/// The `.png` and `.svg` files in `dir` whose stem `owned` accepts.
pub fn owned_figures(dir: &Path, owned: &dyn Fn(&str) -> bool) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut out: Vec<PathBuf> = entries
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| {
            let ext = p.extension().and_then(|e| e.to_str());
            let stem = p.file_stem().and_then(|s| s.to_str());
            matches!(ext, Some("png" | "svg")) && stem.is_some_and(owned) && p.is_file()
        })
        .collect();
    out.sort();
    out
}

/// The figures of one run, next to its history: road inputs, wheel displacements, bounce,
/// pitch and roll (a history that lacks one of their columns is an error naming the column);
/// then, when the history has their columns, the tyre loads and the suspension travel (with
/// levels from the `summary.json` beside the history) and one figure per seat point
/// ([`super::seat::seat_figures`]).
///
/// `equilibrium` is the run's static equilibrium (DOF order): the wheel figure shows the
/// wheels' motion about it.
pub fn run_figures(
    name: &str,
    history: &Path,
    dir: &Path,
    equilibrium: &[f64; DOF],
) -> Result<Vec<PathBuf>> {
    let h = History::read(history)?;
    let each = |prefix: &str| -> Result<Vec<Series>> {
        wheel_columns(prefix)
            .iter()
            .map(|w| h.series(w.column, &format!("{} ({})", w.column, w.wheel_label())))
            .collect()
    };
    let figs = [
        (
            "road",
            time_figure(
                format!("{name}: road inputs"),
                vec![panel("elevation z (m)", each("z")?)],
            ),
        ),
        ("wheels", wheel_figure(name, &h, equilibrium)?),
        (
            "bounce",
            time_figure(
                format!("{name}: bounce about static equilibrium"),
                vec![about_static(&h, BOUNCE, "bounce", "m", equilibrium)?],
            ),
        ),
        (
            "pitch_roll",
            time_figure(
                format!("{name}: pitch and roll about static equilibrium"),
                vec![
                    about_static(&h, PITCH, "pitch", "rad", equilibrium)?,
                    about_static(&h, ROLL, "roll", "rad", equilibrium)?,
                ],
            ),
        ),
    ];
    let mut out = Vec::new();
    for (stem, fig) in figs {
        out.extend(draw(&fig, &dir.join(stem))?);
    }
    // The corners' figures mark levels of the run's summary, next to its history; it is read
    // only when the history has the columns they draw.
    if wheels::has_corner_columns(&h) {
        let summary = RunSummary::read(&history.with_file_name("summary.json"))?;
        let corners = [
            ("tyre_loads", wheels::tyre_loads(name, &h, &summary)?),
            (
                "suspension_travel",
                wheels::suspension_travel(name, &h, &summary)?,
            ),
        ];
        for (stem, fig) in corners {
            if let Some(fig) = fig {
                out.extend(draw(&fig, &dir.join(stem))?);
            }
        }
    }
    out.extend(seat_figures(name, history, dir)?);
    Ok(out)
}

/// A DOF's value as text for an axis title or legend: 4 significant digits (`-0.1639`,
/// `0.01142`, `2.500e-5`); below [`MIN_SPAN`] (rounding noise: the roll of a symmetric
/// vehicle at rest, 1e-18 rad) `0`.
fn static_value(v: f64) -> String {
    if v.abs() < MIN_SPAN {
        return "0".into();
    }
    let digits = 4 - 1 - v.abs().log10().floor() as i32;
    if (-3..=12).contains(&(digits - 3)) && v.abs() >= 1e-4 {
        format!("{v:.*}", digits.max(0) as usize)
    } else {
        format!("{v:.3e}")
    }
}

/// The panel of DOF `dof` of history `h` about its value in static equilibrium
/// (`equilibrium`, DOF order): 0 is the body at rest, and the axis title gives the static
/// value (`bounce xp about static (m; static xp = -0.1639 m)`).
fn about_static(
    h: &History,
    dof: &str,
    what: &str,
    unit: &str,
    equilibrium: &[f64; DOF],
) -> Result<Panel> {
    let k = DOF_NAMES.iter().position(|d| *d == dof).unwrap_or_default();
    let mut s = h.series(dof, dof)?;
    for p in &mut s.points {
        p.1 -= equilibrium[k];
    }
    Ok(panel(
        &format!(
            "{what} {dof} about static ({unit}; static {dof} = {} {unit})",
            static_value(equilibrium[k])
        ),
        vec![s],
    ))
}

/// The wheels' displacements x1 .. x4 of a run about their values in static equilibrium
/// (`equilibrium`, DOF order): 0 is the wheel at rest, whatever its static tyre deflection.
pub fn wheel_figure(name: &str, h: &History, equilibrium: &[f64; DOF]) -> Result<Figure> {
    let series = wheel_columns("x")
        .iter()
        .map(|w| {
            let k = DOF_NAMES
                .iter()
                .position(|d| *d == w.column)
                .unwrap_or_default();
            let mut s = h.series(w.column, &format!("{} ({})", w.column, w.wheel_label()))?;
            for p in &mut s.points {
                p.1 -= equilibrium[k];
            }
            Ok(s)
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(time_figure(
        format!("{name}: wheel displacements about static equilibrium"),
        vec![panel("x about static equilibrium (m)", series)],
    ))
}

/// Overlay runs (each a directory with a history file): wheels, and bounce/pitch/roll.
pub fn compare_figures(runs: &[PathBuf], dir: &Path) -> Result<Vec<PathBuf>> {
    let mut hs = Vec::new();
    for r in runs {
        let label = r
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| r.display().to_string());
        let path = crate::output::find_history(r).unwrap_or_else(|| r.join("history.csv"));
        hs.push((label, History::read(&path)?));
    }
    let names: Vec<&str> = hs.iter().map(|(l, _)| l.as_str()).collect();
    let title = names.join(" vs ");
    // Each run about its state at t = 0, the first row of its history: a run that starts at
    // rest in static equilibrium (`run.initial = "static"`, the default) starts at 0, and the
    // legend gives the value it is taken about.
    let over = |col: &str, unit: &str| -> Result<Vec<Series>> {
        hs.iter()
            .map(|(l, h)| {
                let mut s = h.series(col, l)?;
                let start = s.points.first().map_or(0.0, |p| p.1);
                for p in &mut s.points {
                    p.1 -= start;
                }
                s.name = format!("{l} (at rest {col} = {} {unit})", static_value(start));
                Ok(s)
            })
            .collect()
    };
    let wheels = time_figure(
        format!("{title}: wheel displacements about rest at t = 0"),
        wheel_columns("x")
            .iter()
            .map(|w| {
                Ok(panel(
                    &format!("{}, {} about rest (m)", w.column, w.wheel_label()),
                    over(w.column, "m")?,
                ))
            })
            .collect::<Result<_>>()?,
    );
    let body = time_figure(
        format!("{title}: chassis about rest at t = 0"),
        vec![
            panel("bounce xp about rest (m)", over(BOUNCE, "m")?),
            panel("pitch theta1 about rest (rad)", over(PITCH, "rad")?),
            panel("roll theta2 about rest (rad)", over(ROLL, "rad")?),
        ],
    );
    let mut out = draw(&wheels, &dir.join("compare_wheels"))?;
    out.extend(draw(&body, &dir.join("compare_chassis"))?);
    Ok(out)
}
