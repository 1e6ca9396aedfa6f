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
    f_hz: &[f64],
    resp: &[[Complex<f64>; NOUT]],
    dir: &Path,
) -> Result<Vec<PathBuf>> {
    let stem = dir.join("bode");
    draw(&bode_chart(title, f_hz, resp, &stem)?, &stem)
}

/// Bode chart of a frequency response: `resp[i]` is the response at `f_hz[i]`, its outputs in
/// [`output_names`] order. One magnitude panel per unit (m/m, then rad/m), then the phase of
/// every response, unwrapped along the frequency axis ([`unwrap_degrees`]). `stem` names the
/// figure in errors.
pub fn bode_chart(
    title: &str,
    f_hz: &[f64],
    resp: &[[Complex<f64>; NOUT]],
    stem: &Path,
) -> Result<Figure> {
    let names = output_names();
    let all = DRAWN
        .iter()
        .map(|(name, unit)| {
            let k = names
                .iter()
                .position(|n| n == name)
                .ok_or_else(|| Error::Figure {
                    path: stem.to_path_buf(),
                    message: format!("the frequency response has no output `{name}`"),
                })?;
            Ok((k, *unit, format!("{name} ({unit})")))
        })
        .collect::<Result<Vec<_>>>()?;
    // A response that is zero by symmetry (roll for inputs on both tracks) is rounding noise:
    // leave it out rather than let it set the magnitude axis.
    let peak = |k: usize| resp.iter().map(|r| r[k].norm()).fold(0.0, f64::max);
    let top = all.iter().map(|(k, _, _)| peak(*k)).fold(0.0, f64::max);
    let picks: Vec<(usize, &str, String)> = all
        .into_iter()
        .filter(|(k, _, _)| peak(*k) > 1e-6 * top)
        .collect();
    let magnitude = |k: usize, label: &str| {
        Series::line(
            label,
            f_hz.iter()
                .zip(resp)
                .map(|(f, r)| (*f, r[k].norm()))
                .collect(),
        )
    };
    let phase = |k: usize, label: &str| {
        let wrapped: Vec<f64> = resp.iter().map(|r| r[k].arg().to_degrees()).collect();
        Series::line(
            label,
            f_hz.iter().copied().zip(unwrap_degrees(&wrapped)).collect(),
        )
    };
    let mut panels = Vec::new();
    for unit in ["m/m", "rad/m"] {
        let series: Vec<Series> = picks
            .iter()
            .filter(|(_, u, _)| *u == unit)
            .map(|(k, _, l)| magnitude(*k, l))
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
        "phase, unwrapped (deg)",
        picks.iter().map(|(k, _, l)| phase(*k, l)).collect(),
    ));
    Ok(Figure {
        title: format!("{title}: frequency response to road elevation"),
        x_label: "frequency (Hz)".into(),
        log_x: true,
        panels,
    })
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
