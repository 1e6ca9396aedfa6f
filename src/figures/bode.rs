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

/// Bode figure of a frequency response: `resp[i]` is the response at `f_hz[i]`, its outputs in
/// [`output_names`] order.
pub fn bode_figure(
    title: &str,
    f_hz: &[f64],
    resp: &[[Complex<f64>; NOUT]],
    dir: &Path,
) -> Result<Vec<PathBuf>> {
    let stem = dir.join("bode");
    let names = output_names();
    let all = DRAWN
        .iter()
        .map(|(name, unit)| {
            let k = names
                .iter()
                .position(|n| n == name)
                .ok_or_else(|| Error::Figure {
                    path: stem.clone(),
                    message: format!("the frequency response has no output `{name}`"),
                })?;
            Ok((k, format!("{name} ({unit})")))
        })
        .collect::<Result<Vec<_>>>()?;
    // A response that is zero by symmetry (roll for inputs on both tracks) is rounding noise:
    // leave it out rather than let it set the magnitude axis.
    let peak = |k: usize| resp.iter().map(|r| r[k].norm()).fold(0.0, f64::max);
    let top = all.iter().map(|(k, _)| peak(*k)).fold(0.0, f64::max);
    let picks: Vec<(usize, String)> = all
        .into_iter()
        .filter(|(k, _)| peak(*k) > 1e-6 * top)
        .collect();
    let line = |k: usize, label: &str, phase: bool| {
        Series::line(
            label,
            f_hz.iter()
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
        )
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
    draw(&fig, &stem)
}
