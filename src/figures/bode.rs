//! Bode figure of a frequency response: magnitude and phase of bounce, pitch, roll and the
//! front-right and rear-right wheels.

use super::panel;
use super::plot::{draw, Figure, Panel, Series};
use crate::analysis::frf::{output_names, NOUT};
use crate::error::{Error, Result};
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

/// The y label of the phase panel: the phase of each response, wrapped.
pub const PHASE_LABEL: &str = "phase, wrapped to (-180, 180] (deg)";

/// A response whose largest magnitude is below this fraction of the largest of all drawn is
/// zero for the input (roll under an input on both tracks: rounding noise of 1e-17).
const ZERO_FRACTION: f64 = 1e-6;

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
    let names = output_names();
    let all = DRAWN
        .iter()
        .enumerate()
        .map(|(colour, (name, unit))| {
            let k = names
                .iter()
                .position(|n| n == name)
                .ok_or_else(|| Error::Figure {
                    path: stem.to_path_buf(),
                    message: format!("the frequency response has no output `{name}`"),
                })?;
            Ok((k, colour, *name, *unit))
        })
        .collect::<Result<Vec<_>>>()?;
    let peak = |k: usize| resp.iter().map(|r| r[k].norm()).fold(0.0, f64::max);
    let top = all.iter().map(|(k, ..)| peak(*k)).fold(0.0, f64::max);
    let zero = |k: usize| peak(k) <= ZERO_FRACTION * top;
    let zero_entry = |name: &str, unit: &str, colour: usize| {
        Series::line(format!("{name} ({unit}): zero for this input"), Vec::new()).coloured(colour)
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
    let mut panels = Vec::new();
    for unit in ["m/m", "rad/m"] {
        let series: Vec<Series> = all
            .iter()
            .filter(|(.., u)| *u == unit)
            .map(|&(k, colour, name, u)| {
                if zero(k) {
                    zero_entry(name, u, colour)
                } else {
                    magnitude(k, format!("{name} ({u})"), colour)
                }
            })
            .collect();
        if !series.is_empty() {
            panels.push(Panel {
                y_label: format!("magnitude ({unit})"),
                series,
                log_y: true,
                include_zero: false,
            });
        }
    }
    panels.push(panel(
        PHASE_LABEL,
        all.iter()
            .map(|&(k, colour, name, u)| {
                if zero(k) {
                    zero_entry(name, u, colour)
                } else {
                    phase(k, format!("{name} ({u})"), colour)
                }
            })
            .collect(),
    ));
    Ok(Figure {
        title: format!("{title}: frequency response to {input}"),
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
