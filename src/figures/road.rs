//! Figures of a road: its two tracks against distance, and their Welch PSDs against the ISO 8608
//! class boundaries on logarithmic axes.

use crate::error::Result;
use crate::figures::plot::{draw, Figure, Panel, Series};
use crate::roadgen::iso8608::{Class, N0};
use crate::roadgen::psd::Psd;
use crate::roadgen::Tracks;
use std::path::{Path, PathBuf};

/// Draw `road_profile.{png,svg}` and `road_psd.{png,svg}` of `tracks` and their PSDs
/// (`[left, right]`) into `dir`; returns the paths written.
pub fn road_figures(
    title: &str,
    tracks: &Tracks,
    psds: &[Psd; 2],
    dir: &Path,
) -> Result<Vec<PathBuf>> {
    let track = |name: &str, y: &[f64]| {
        Series::line(
            name,
            tracks
                .distance
                .iter()
                .copied()
                .zip(y.iter().copied())
                .collect(),
        )
    };
    let profile = Figure {
        title: format!("{title}: road profile"),
        x_label: "distance from road start (m)".into(),
        log_x: false,
        panels: vec![Panel {
            y_label: "elevation (m)".into(),
            series: vec![track("left", &tracks.left), track("right", &tracks.right)],
            log_y: false,
            include_zero: false,
        }],
    };
    let mut written = draw(&profile, &dir.join("road_profile"))?;
    // Leakage far below the road's own PSD (past a generated road's n_max) would only stretch
    // the axis: bins below 1e-9 of the peak are left out.
    let peak = psds
        .iter()
        .flat_map(|p| p.g.iter().copied())
        .fold(0.0, f64::max);
    let positive = |p: &Psd| -> Vec<(f64, f64)> {
        p.n.iter()
            .copied()
            .zip(p.g.iter().copied())
            .filter(|(n, g)| *n > 0.0 && *g > 1e-9 * peak)
            .collect()
    };
    let mut series = vec![
        Series::line("left (Welch)", positive(&psds[0])),
        Series::line("right (Welch)", positive(&psds[1])),
    ];
    let all: Vec<(f64, f64)> = series.iter().flat_map(|s| s.points.clone()).collect();
    if let (Some(lo), Some(hi)) = (
        all.iter().map(|p| p.0).reduce(f64::min),
        all.iter().map(|p| p.0).reduce(f64::max),
    ) {
        // The class boundaries Gd(n0) = 2 x the class's geometric mean, drawn where they pass
        // within a class of the PSD's values reduced to n0 (at w = 2).
        let at_n0 = |(n, g): &(f64, f64)| g * (n / N0).powi(2);
        let g_lo = all.iter().map(at_n0).fold(f64::INFINITY, f64::min);
        let g_hi = all.iter().map(at_n0).fold(0.0, f64::max);
        for c in 0..7u8 {
            let Some(class) = Class::from_name(crate::roadgen::iso8608::CLASS_NAMES[c as usize])
            else {
                continue;
            };
            let bound = 2.0 * class.gd_n0();
            if bound < g_lo / 4.0 || bound > g_hi * 4.0 {
                continue;
            }
            let next = crate::roadgen::iso8608::CLASS_NAMES[c as usize + 1];
            series.push(Series::line(
                format!("{class}/{next} boundary"),
                vec![
                    (lo, bound * (lo / N0).powi(-2)),
                    (hi, bound * (hi / N0).powi(-2)),
                ],
            ));
        }
    }
    let psd = Figure {
        title: format!("{title}: displacement PSD and ISO 8608 class boundaries (w = 2)"),
        x_label: "spatial frequency n (cycles/m)".into(),
        log_x: true,
        panels: vec![Panel {
            y_label: "Gd (m^3)".into(),
            series,
            log_y: true,
            include_zero: false,
        }],
    };
    written.extend(draw(&psd, &dir.join("road_psd"))?);
    Ok(written)
}
