//! The figure of `vdyn psd`: the Welch PSD of each column on log-log axes, and the spatial PSD
//! of the road columns against the ISO 8608 class boundaries (as `vdyn road --plot` draws a
//! road's PSD).

use super::plot::{draw, Figure, Panel, Series};
use crate::error::Result;
use crate::roadgen::iso8608::{Class, CLASS_NAMES, N0};
use crate::spectrum::PsdOutput;
use std::path::{Path, PathBuf};

/// The positive points of `(x, y)`: a logarithmic axis has no place for the rest (the PSD at
/// 0 Hz, a column without power).
fn positive(x: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    x.iter()
        .copied()
        .zip(y.iter().copied())
        .filter(|(x, y)| *x > 0.0 && *y > 0.0)
        .collect()
}

/// Draw `<stem>.{png,svg}`: one series per column against frequency, and, when `psd` has
/// spatial PSDs, `<stem>_spatial.{png,svg}` with the ISO 8608 class boundaries `2 Gd(n0) (n /
/// n0)^-2` (w = 2) that pass within a class of them. Returns the paths written.
pub fn psd_figures(title: &str, psd: &PsdOutput, stem: &Path) -> Result<Vec<PathBuf>> {
    let series = psd
        .columns
        .iter()
        .zip(&psd.psd)
        .enumerate()
        .map(|(k, (c, g))| Series::line(c.as_str(), positive(&psd.f_hz, g)).coloured(k))
        .collect();
    let fig = Figure {
        title: format!(
            "{title}: Welch PSD (Hann, {} segments of {} s, df = {} Hz)",
            psd.segments,
            psd.segment as f64 / psd.rate_hz,
            psd.df_hz
        ),
        x_label: "frequency f (Hz)".into(),
        log_x: true,
        panels: vec![Panel {
            y_label: "PSD ((unit)^2/Hz)".into(),
            series,
            log_y: true,
            include_zero: false,
        }],
    };
    let mut written = draw(&fig, stem)?;
    let Some(spatial) = &psd.spatial else {
        return Ok(written);
    };
    let mut series: Vec<Series> = spatial
        .psd
        .iter()
        .map(|(j, g)| Series::line(psd.columns[*j].as_str(), positive(&spatial.n, g)).coloured(*j))
        .collect();
    let all: Vec<(f64, f64)> = series.iter().flat_map(|s| s.points.clone()).collect();
    if let (Some(lo), Some(hi)) = (
        all.iter().map(|p| p.0).reduce(f64::min),
        all.iter().map(|p| p.0).reduce(f64::max),
    ) {
        let at_n0 = |(n, g): &(f64, f64)| g * (n / N0).powi(2);
        let g_lo = all.iter().map(at_n0).fold(f64::INFINITY, f64::min);
        let g_hi = all.iter().map(at_n0).fold(0.0, f64::max);
        for pair in CLASS_NAMES.windows(2) {
            let Some(class) = Class::from_name(pair[0]) else {
                continue;
            };
            let bound = 2.0 * class.gd_n0();
            if bound < g_lo / 4.0 || bound > g_hi * 4.0 {
                continue;
            }
            let mut line = Series::line(
                format!("{}/{} boundary", pair[0], pair[1]),
                vec![
                    (lo, bound * (lo / N0).powi(-2)),
                    (hi, bound * (hi / N0).powi(-2)),
                ],
            );
            line.style = super::plot::Style::Reference;
            series.push(line);
        }
    }
    let speed = crate::numtext::num(spatial.speed_m_s * 3.6);
    let fig = Figure {
        title: format!(
            "{title}: spatial PSD at {speed} km/h and ISO 8608 class boundaries (w = 2)"
        ),
        x_label: "spatial frequency n (cycles/m)".into(),
        log_x: true,
        panels: vec![Panel {
            y_label: "Gd (m^2/(cycles/m))".into(),
            series,
            log_y: true,
            include_zero: false,
        }],
    };
    let mut spatial_stem = stem.as_os_str().to_os_string();
    spatial_stem.push("_spatial");
    written.extend(draw(&fig, Path::new(&spatial_stem))?);
    Ok(written)
}
