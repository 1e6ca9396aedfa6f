//! Bode figures of a frequency response: magnitude and phase of bounce, pitch, roll and the
//! front-right and rear-right wheels (`bode`), and of the other outputs of `frf.csv`: the
//! vertical acceleration of the comfort point (`bode_accel_point`), the tyre forces
//! (`bode_tyre_forces`) and the suspension deflections (`bode_suspension_deflections`).

use super::panel;
use super::plot::{draw, Figure, Panel, Series};
use crate::analysis::frf::{output_names, NOUT};
use crate::error::{Error, Result};
use crate::metrics::WHEEL_NAMES;
use nalgebra::Complex;
use std::path::{Path, PathBuf};

/// The responses drawn, by their name in [`output_names`], with their unit per metre of road.
const DRAWN: [(&str, &str); 5] = [
    ("xp", "m/m"),
    ("theta1", "rad/m"),
    ("theta2", "rad/m"),
    ("x3", "m/m"),
    ("x4", "m/m"),
];

/// Draw [`bode_chart`] into `dir/bode.png` and `.svg`.
pub fn bode_figure(
    title: &str,
    input: &str,
    f_hz: &[f64],
    resp: &[[Complex<f64>; NOUT]],
    dir: &Path,
) -> Result<Vec<PathBuf>> {
    let stem = dir.join("bode");
    draw(&bode_chart(title, input, f_hz, resp, &stem)?, &stem)
}

/// The file stems of the figures [`frf_figures`] draws besides `bode`, in the order drawn:
/// the comfort point's vertical acceleration, the tyre forces and the suspension deflections.
pub const OUTPUT_FIGURES: [&str; 3] = [
    "bode_accel_point",
    "bode_tyre_forces",
    "bode_suspension_deflections",
];

/// Draw every figure of `vdyn frf --plot` into `dir`: `bode` ([`bode_chart`]) and the
/// [`OUTPUT_FIGURES`] ([`output_charts`]), each as `.png` and `.svg`. `point` says where
/// `accel_point` is taken (`comfort point driver (...)`). Returns the paths written.
pub fn frf_figures(
    title: &str,
    input: &str,
    point: &str,
    f_hz: &[f64],
    resp: &[[Complex<f64>; NOUT]],
    dir: &Path,
) -> Result<Vec<PathBuf>> {
    let mut paths = bode_figure(title, input, f_hz, resp, dir)?;
    let stems: Vec<PathBuf> = OUTPUT_FIGURES.iter().map(|s| dir.join(s)).collect();
    for (chart, stem) in output_charts(title, input, point, f_hz, resp, &stems)?
        .iter()
        .zip(&stems)
    {
        paths.extend(draw(chart, stem)?);
    }
    Ok(paths)
}

/// The y label of the phase panel: the phase of each response, wrapped.
pub const PHASE_LABEL: &str = "phase, wrapped to (-180, 180] (deg)";

/// A response whose largest magnitude is below this fraction of the largest of all drawn is
/// zero for the input (roll under an input on both tracks: rounding noise of 1e-17).
const ZERO_FRACTION: f64 = 1e-6;

/// One response of a chart: its output name in [`output_names`], its unit per metre of road
/// and its legend entry.
struct Drawn {
    name: String,
    unit: &'static str,
    label: String,
}

/// Bode chart of a frequency response to `input` (its name in the title: `road`, `wheel3`,
/// ...): `resp[i]` is the response at `f_hz[i]`, its outputs in [`output_names`] order. One
/// magnitude panel per unit (m/m, then rad/m), then the phase of every response wrapped to
/// (-180, 180] degrees, as `arg` gives it, the line broken where it wraps (a rear wheel's
/// input delayed by the wheelbase turns its phase through many turns: unwrapped, it would
/// reach thousands of degrees). Each response keeps one colour in every panel (its place in
/// [`DRAWN`]). A response that is zero for this input (below 1e-6 of the largest) is drawn
/// nowhere but named in the legend of its magnitude panel and of the phase panel as
/// `<name>: zero for this input`. `stem` names the figure in errors.
pub fn bode_chart(
    title: &str,
    input: &str,
    f_hz: &[f64],
    resp: &[[Complex<f64>; NOUT]],
    stem: &Path,
) -> Result<Figure> {
    let drawn: Vec<Drawn> = DRAWN
        .iter()
        .map(|(name, unit)| Drawn {
            name: name.to_string(),
            unit,
            label: format!("{name} ({unit})"),
        })
        .collect();
    chart(
        format!("{title}: frequency response to {input}"),
        &drawn,
        &|unit| format!("magnitude ({unit})"),
        f_hz,
        resp,
        stem,
    )
}

/// The charts of the outputs of a frequency response besides the DOFs, in [`OUTPUT_FIGURES`]
/// order, drawn as [`bode_chart`] draws the DOFs (magnitude on a log axis, phase wrapped, one
/// colour per response, a response zero for the input listed as such): the vertical
/// acceleration `accel_point` at `point` ((m/s^2)/m), the tyre forces `tire_force1..4` (N/m)
/// and the suspension deflections `susp_defl1..4` (m/m), all per metre of road elevation
/// amplitude, as `frf.csv` holds them. `stems[k]` names chart `k` in errors.
pub fn output_charts(
    title: &str,
    input: &str,
    point: &str,
    f_hz: &[f64],
    resp: &[[Complex<f64>; NOUT]],
    stems: &[PathBuf],
) -> Result<Vec<Figure>> {
    let wheels = |prefix: &str, unit: &'static str| -> Vec<Drawn> {
        WHEEL_NAMES
            .iter()
            .enumerate()
            .map(|(i, wheel)| Drawn {
                name: format!("{prefix}{}", i + 1),
                unit,
                label: format!("{prefix}{}, {}", i + 1, wheel.replace('_', " ")),
            })
            .collect()
    };
    let charts: [(String, Vec<Drawn>, &str); 3] = [
        (
            format!("vertical acceleration at {point}"),
            vec![Drawn {
                name: "accel_point".into(),
                unit: "(m/s^2)/m",
                label: "accel_point".into(),
            }],
            "magnitude ((m/s^2)/m of road)",
        ),
        (
            "tyre forces".into(),
            wheels("tire_force", "N/m"),
            "tyre force magnitude (N/m of road)",
        ),
        (
            "suspension deflections".into(),
            wheels("susp_defl", "m/m"),
            "deflection magnitude (m/m of road)",
        ),
    ];
    charts
        .iter()
        .zip(stems)
        .map(|((what, drawn, magnitude), stem)| {
            chart(
                format!("{title}: {what}, frequency response to {input}"),
                drawn,
                &|_| magnitude.to_string(),
                f_hz,
                resp,
                stem,
            )
        })
        .collect()
}

/// The chart of the responses `drawn`, titled `title`: one magnitude panel per unit (in the
/// order the units first appear in `drawn`, labelled by `magnitude(unit)`), then the wrapped
/// phase of all of them (see [`bode_chart`]).
fn chart(
    title: String,
    drawn: &[Drawn],
    magnitude_label: &dyn Fn(&str) -> String,
    f_hz: &[f64],
    resp: &[[Complex<f64>; NOUT]],
    stem: &Path,
) -> Result<Figure> {
    let names = output_names();
    let all = drawn
        .iter()
        .enumerate()
        .map(|(colour, d)| {
            let k = names
                .iter()
                .position(|n| *n == d.name)
                .ok_or_else(|| Error::Figure {
                    path: stem.to_path_buf(),
                    message: format!("the frequency response has no output `{}`", d.name),
                })?;
            Ok((k, colour, d))
        })
        .collect::<Result<Vec<_>>>()?;
    let peak = |k: usize| resp.iter().map(|r| r[k].norm()).fold(0.0, f64::max);
    let top = all.iter().map(|(k, ..)| peak(*k)).fold(0.0, f64::max);
    let zero = |k: usize| peak(k) <= ZERO_FRACTION * top;
    let zero_entry = |label: &str, colour: usize| {
        Series::line(format!("{label}: zero for this input"), Vec::new()).coloured(colour)
    };
    let magnitude = |k: usize, label: String, colour: usize| {
        Series::line(
            label,
            f_hz.iter()
                .zip(resp)
                .map(|(f, r)| (*f, r[k].norm()))
                .collect(),
        )
        .coloured(colour)
    };
    let phase = |k: usize, label: String, colour: usize| {
        let wrapped: Vec<f64> = resp
            .iter()
            .map(|r| wrap_degrees(r[k].arg().to_degrees()))
            .collect();
        let mut points = Vec::with_capacity(f_hz.len());
        for (i, (f, p)) in f_hz.iter().zip(&wrapped).enumerate() {
            // A jump of more than half a turn is the wrap: the line breaks there.
            if i > 0 && (p - wrapped[i - 1]).abs() > 180.0 {
                points.push((*f, f64::NAN));
            }
            points.push((*f, *p));
        }
        Series::line(label, points).coloured(colour)
    };
    let mut units: Vec<&str> = Vec::new();
    for d in drawn {
        if !units.contains(&d.unit) {
            units.push(d.unit);
        }
    }
    let mut panels = Vec::new();
    for unit in units {
        let series: Vec<Series> = all
            .iter()
            .filter(|(.., d)| d.unit == unit)
            .map(|&(k, colour, d)| {
                if zero(k) {
                    zero_entry(&d.label, colour)
                } else {
                    magnitude(k, d.label.clone(), colour)
                }
            })
            .collect();
        panels.push(Panel {
            y_label: magnitude_label(unit),
            series,
            log_y: true,
            include_zero: false,
        });
    }
    panels.push(panel(
        PHASE_LABEL,
        all.iter()
            .map(|&(k, colour, d)| {
                if zero(k) {
                    zero_entry(&d.label, colour)
                } else {
                    phase(k, d.label.clone(), colour)
                }
            })
            .collect(),
    ));
    Ok(Figure {
        title,
        x_label: "frequency (Hz)".into(),
        log_x: true,
        panels,
    })
}

/// `p` degrees wrapped to (-180, 180].
pub fn wrap_degrees(p: f64) -> f64 {
    let w = p - 360.0 * (p / 360.0).round();
    if w <= -180.0 {
        w + 360.0
    } else {
        w
    }
}

/// A phase in degrees made continuous: where it jumps by more than 180 degrees from one point
/// to the next (the wrap of `arg` at ±180), whole turns of 360 degrees are added or taken off
/// every later point. The first point is kept as it is.
pub fn unwrap_degrees(wrapped: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(wrapped.len());
    let mut turns = 0.0;
    for (k, &p) in wrapped.iter().enumerate() {
        if k > 0 {
            let d = p - wrapped[k - 1];
            turns -= (d / 360.0).round();
        }
        out.push(p + 360.0 * turns);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrapping_maps_every_phase_into_the_half_open_turn() {
        assert_eq!(wrap_degrees(-180.0), 180.0);
        assert_eq!(wrap_degrees(180.0), 180.0);
        assert!((wrap_degrees(-6500.0) + 20.0).abs() < 1e-9);
        assert_eq!(wrap_degrees(540.0), 180.0);
        assert!((wrap_degrees(-190.0) - 170.0).abs() < 1e-12);
    }

    #[test]
    fn unwrapping_removes_the_jumps_of_the_wrapped_phase() {
        // A phase falling linearly by 50 degrees a point through three turns, wrapped to
        // (-180, 180] as arg() gives it, unwraps to the straight line.
        let truth: Vec<f64> = (0..25).map(|k| 10.0 - 50.0 * k as f64).collect();
        let wrapped: Vec<f64> = truth
            .iter()
            .map(|p| Complex::from_polar(1.0, p.to_radians()).arg().to_degrees())
            .collect();
        assert!(wrapped.iter().all(|p| p.abs() <= 180.0));
        for (u, t) in unwrap_degrees(&wrapped).iter().zip(&truth) {
            assert!((u - t).abs() < 1e-9, "{u} vs {t}");
        }
        assert_eq!(unwrap_degrees(&[]), Vec::<f64>::new());
    }
}
