//! The figures of vdyn's results, built on [`crate::plot`]: run histories (paper Figs. 4-7),
//! comparisons of runs (Figs. 5-6), sweeps (Figs. 9-10), suspension curves with their linear
//! fits and scaled versions (Figs. 3 and 8), and Bode plots.

use crate::error::{Error, Result};
use crate::frf::NOUT;
use crate::model::DOF_NAMES;
use crate::plot::{draw, Figure, Panel, Series};
use crate::scenario::Scenario;
use crate::sweep::{Axis, CaseResult};
use nalgebra::Complex;
use std::path::{Path, PathBuf};

/// Largest number of points drawn per line; longer histories are decimated evenly.
const MAX_POINTS: usize = 20_000;

/// The columns of a history (`history.csv` or `history.npy`), decimated to at most
/// [`MAX_POINTS`] rows.
pub struct History {
    /// Column names.
    pub names: Vec<String>,
    /// `rows[k][j]`: column j of kept row k.
    pub rows: Vec<Vec<f64>>,
}

impl History {
    /// Read `path` (`.npy` by its extension, CSV otherwise), keeping every n-th row so that at
    /// most [`MAX_POINTS`] remain.
    pub fn read(path: &Path) -> Result<History> {
        let err = |m: String| Error::Table {
            source_name: path.display().to_string(),
            row: None,
            message: m,
        };
        let (names, rows) = if path.extension().is_some_and(|e| e == "npy") {
            Self::read_npy(path).map_err(err)?
        } else {
            Self::read_csv(path, &err)?
        };
        if rows.is_empty() || names.first().map(String::as_str) != Some("t") {
            return Err(err("not a vdyn history (no rows, or no `t` column)".into()));
        }
        Ok(History { names, rows })
    }

    fn keep(k: usize, total: usize) -> bool {
        let every = total.div_ceil(MAX_POINTS).max(1);
        k.is_multiple_of(every) || k + 1 == total
    }

    fn read_npy(path: &Path) -> std::result::Result<(Vec<String>, Vec<Vec<f64>>), String> {
        let bytes = std::fs::read(path).map_err(|e| e.to_string())?;
        let h = crate::output::parse_npy(&bytes)?;
        let ncols = h.names.len();
        let total = h.values.len() / ncols;
        let rows = h
            .values
            .chunks_exact(ncols)
            .enumerate()
            .filter(|(k, _)| Self::keep(*k, total))
            .map(|(_, r)| r.to_vec())
            .collect();
        Ok((h.names, rows))
    }

    fn read_csv(
        path: &Path,
        err: &dyn Fn(String) -> Error,
    ) -> Result<(Vec<String>, Vec<Vec<f64>>)> {
        let text = crate::error::read_text(path)?;
        let total = text.lines().count().saturating_sub(1);
        let mut r = csv::Reader::from_reader(text.as_bytes());
        let names: Vec<String> = r
            .headers()
            .map_err(|e| err(e.to_string()))?
            .iter()
            .map(String::from)
            .collect();
        let mut rows = Vec::new();
        for (k, rec) in r.records().enumerate() {
            let rec = rec.map_err(|e| err(e.to_string()))?;
            if Self::keep(k, total) {
                rows.push(rec.iter().map(|c| c.parse().unwrap_or(f64::NAN)).collect());
            }
        }
        Ok((names, rows))
    }

    /// Time series of column `name` (empty if absent).
    pub fn series(&self, name: &str, label: &str) -> Series {
        let j = self.names.iter().position(|n| n == name);
        Series {
            name: label.to_string(),
            points: match j {
                Some(j) => self.rows.iter().map(|r| (r[0], r[j])).collect(),
                None => Vec::new(),
            },
        }
    }
}

fn panel(y_label: &str, series: Vec<Series>) -> Panel {
    Panel {
        y_label: y_label.to_string(),
        series,
        log_y: false,
    }
}

fn time_figure(title: String, panels: Vec<Panel>) -> Figure {
    Figure {
        title,
        x_label: "time t (s)".into(),
        log_x: false,
        panels,
    }
}

const WHEEL: [&str; 4] = ["front left", "rear left", "front right", "rear right"];

/// The figures of one run, next to its history: road inputs, wheel displacements, bounce,
/// pitch and roll.
pub fn run_figures(name: &str, history: &Path, dir: &Path) -> Result<Vec<PathBuf>> {
    let h = History::read(history)?;
    let each = |prefix: &str| -> Vec<Series> {
        (1..=4)
            .map(|i| {
                h.series(
                    &format!("{prefix}{i}"),
                    &format!("{prefix}{i} ({})", WHEEL[i - 1]),
                )
            })
            .collect()
    };
    let figs = [
        (
            "road",
            time_figure(
                format!("{name}: road inputs"),
                vec![panel("elevation z (m)", each("z"))],
            ),
        ),
        (
            "wheels",
            time_figure(
                format!("{name}: wheel displacements"),
                vec![panel("displacement x (m)", each("x"))],
            ),
        ),
        (
            "bounce",
            time_figure(
                format!("{name}: bounce"),
                vec![panel("bounce xp (m)", vec![h.series("xp", "xp")])],
            ),
        ),
        (
            "pitch_roll",
            time_figure(
                format!("{name}: pitch and roll"),
                vec![
                    panel("pitch theta1 (rad)", vec![h.series("theta1", "theta1")]),
                    panel("roll theta2 (rad)", vec![h.series("theta2", "theta2")]),
                ],
            ),
        ),
    ];
    let mut out = Vec::new();
    for (stem, fig) in figs {
        out.extend(draw(&fig, &dir.join(stem))?);
    }
    Ok(out)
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
    let over = |col: &str| -> Vec<Series> { hs.iter().map(|(l, h)| h.series(col, l)).collect() };
    let wheels = time_figure(
        format!("{title}: wheel displacements"),
        (1..=4)
            .map(|i| {
                panel(
                    &format!("x{i}, {} (m)", WHEEL[i - 1]),
                    over(&format!("x{i}")),
                )
            })
            .collect(),
    );
    let body = time_figure(
        format!("{title}: chassis"),
        vec![
            panel("bounce xp (m)", over("xp")),
            panel("pitch theta1 (rad)", over("theta1")),
            panel("roll theta2 (rad)", over("theta2")),
        ],
    );
    let mut out = draw(&wheels, &dir.join("compare_wheels"))?;
    out.extend(draw(&body, &dir.join("compare_chassis"))?);
    Ok(out)
}

/// Amplitude of every DOF against the first axis' factor; with two axes, one line per value of
/// the second (paper Figs. 9-10).
pub fn sweep_figure(
    name: &str,
    axes: &[Axis],
    cases: &[CaseResult],
    dir: &Path,
) -> Result<Vec<PathBuf>> {
    if axes.is_empty() || axes.len() > 2 {
        return Err(Error::Invalid {
            file: dir.to_path_buf(),
            key: "axes".into(),
            message: format!(
                "a sweep figure needs 1 or 2 axes, this sweep has {}",
                axes.len()
            ),
        });
    }
    let groups: Vec<(String, Option<f64>)> = if axes.len() == 2 {
        axes[1]
            .values
            .iter()
            .map(|v| (format!("{} = {v}", axes[1].kind.name()), Some(*v)))
            .collect()
    } else {
        vec![("amplitude".to_string(), None)]
    };
    let panels = DOF_NAMES
        .iter()
        .enumerate()
        .map(|(k, dof)| {
            let unit = if dof.starts_with("theta") { "rad" } else { "m" };
            let series = groups
                .iter()
                .map(|(label, second)| Series {
                    name: label.clone(),
                    points: cases
                        .iter()
                        .filter(|c| second.is_none_or(|v| c.values.get(1) == Some(&v)))
                        .filter_map(|c| c.dofs.map(|d| (c.values[0], d[k].amplitude)))
                        .collect(),
                })
                .collect();
            panel(&format!("{dof} amplitude ({unit})"), series)
        })
        .collect();
    let fig = Figure {
        title: format!(
            "{name}: amplitude vs {} factor (representative curves)",
            axes[0].kind.name()
        ),
        x_label: format!("{} factor (-)", axes[0].kind.name()),
        log_x: false,
        panels,
    };
    draw(&fig, &dir.join("sweep_amplitudes"))
}

/// Spring and damper curves of a scenario with their least-squares linear fits and the curves
/// scaled by `factors` (paper Figs. 3 and 8).
pub fn curve_figures(s: &Scenario, factors: &[f64], dir: &Path) -> Result<Vec<PathBuf>> {
    let element_panel = |label: &str, e: &crate::curve::Element, unit: &str, span: f64| {
        let xs: Vec<f64> = match e {
            crate::curve::Element::Table(c) => c.x().to_vec(),
            crate::curve::Element::Linear(_) => vec![-span, 0.0, span],
        };
        let mut series = vec![Series {
            name: format!("{label} curve"),
            points: xs.iter().map(|&x| (x, e.force(x))).collect(),
        }];
        let k = e.equivalent_rate();
        series.push(Series {
            name: format!("linear fit {k:.0} {unit}"),
            points: vec![(xs[0], k * xs[0]), (xs[xs.len() - 1], k * xs[xs.len() - 1])],
        });
        for f in factors.iter().filter(|f| (**f - 1.0).abs() > 1e-12) {
            series.push(Series {
                name: format!("x {f}"),
                points: xs.iter().map(|&x| (x, f * e.force(x))).collect(),
            });
        }
        panel(&format!("{label} force (N)"), series)
    };
    let v = &s.vehicle;
    let springs = Figure {
        title: format!("{}: springs (representative curves, tension +)", s.name),
        x_label: "deflection (m, extension +)".into(),
        log_x: false,
        panels: vec![
            element_panel("front spring", &v.front.spring, "N/m", 0.3),
            element_panel("rear spring", &v.rear.spring, "N/m", 0.3),
        ],
    };
    let dampers = Figure {
        title: format!("{}: dampers (representative curves, tension +)", s.name),
        x_label: "velocity (m/s, extension +)".into(),
        log_x: false,
        panels: vec![
            element_panel("front damper", &v.front.damper, "N s/m", 1.0),
            element_panel("rear damper", &v.rear.damper, "N s/m", 1.0),
        ],
    };
    let mut out = draw(&springs, &dir.join("springs"))?;
    out.extend(draw(&dampers, &dir.join("dampers"))?);
    Ok(out)
}

/// Bode figure of a frequency response: magnitude and phase of bounce, pitch, roll and the
/// front-right and rear-right wheels.
pub fn bode_figure(
    title: &str,
    f_hz: &[f64],
    resp: &[[Complex<f64>; NOUT]],
    dir: &Path,
) -> Result<Vec<PathBuf>> {
    let all = [
        (4, "xp (m/m)"),
        (5, "theta1 (rad/m)"),
        (6, "theta2 (rad/m)"),
        (2, "x3 (m/m)"),
        (3, "x4 (m/m)"),
    ];
    // A response that is zero by symmetry (roll for inputs on both tracks) is rounding noise:
    // leave it out rather than let it set the magnitude axis.
    let peak = |k: usize| resp.iter().map(|r| r[k].norm()).fold(0.0, f64::max);
    let top = all.iter().map(|(k, _)| peak(*k)).fold(0.0, f64::max);
    let picks: Vec<(usize, &str)> = all
        .into_iter()
        .filter(|(k, _)| peak(*k) > 1e-6 * top)
        .collect();
    let line = |k: usize, label: &str, phase: bool| Series {
        name: label.to_string(),
        points: f_hz
            .iter()
            .zip(resp)
            .map(|(f, r)| {
                (
                    *f,
                    if phase {
                        r[k].arg().to_degrees()
                    } else {
                        r[k].norm()
                    },
                )
            })
            .collect(),
    };
    let fig = Figure {
        title: format!("{title}: frequency response to road elevation"),
        x_label: "frequency (Hz)".into(),
        log_x: true,
        panels: vec![
            Panel {
                y_label: "magnitude (per m of road)".into(),
                series: picks.iter().map(|(k, l)| line(*k, l, false)).collect(),
                log_y: true,
            },
            panel(
                "phase (deg)",
                picks.iter().map(|(k, l)| line(*k, l, true)).collect(),
            ),
        ],
    };
    draw(&fig, &dir.join("bode"))
}
