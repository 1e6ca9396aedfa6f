//! Random roads and road roughness: ISO 8608 profiles generated from a class and a seed
//! ([`iso8608`]), Welch's PSD and the ISO 8608 class it implies ([`psd`]), and the
//! International Roughness Index ([`iri`]).
//!
//! A generated road becomes an ordinary sampled profile (`Feature::Profile`, distance from
//! `road.start`, linear interpolation, end values held), so the model simulates it like a
//! measured one. [`road_csv`] gives that profile as the `road.csv` a `kind = "profile"` scenario
//! reads back to the same run; [`driven_tracks`] samples the road of any scenario as its wheels
//! see it, and [`analyse`] reports its r.m.s., ISO 8608 class and IRI.

pub mod iri;
pub mod iso8608;
pub mod psd;

pub use iso8608::{Class, Coherence, Iso8608, Level, Tracks};

use crate::model::{Feature, Road, Side};
use serde::Serialize;

/// Header of `road.csv`: distance from the road's start, left and right elevation.
pub const ROAD_CSV_HEADER: [&str; 3] = ["distance_m", "left_m", "right_m"];

/// Samples per metre at which [`driven_tracks`] samples analytic road kinds (and non-uniform
/// profiles): every 1 cm.
pub const SAMPLES_PER_METRE: f64 = 100.0;

/// Most samples [`driven_tracks`] takes of a road (2 000 km at 1 cm, 480 MB of tracks): a
/// longer road is an error naming what sets its length, not an allocation that aborts.
pub const MAX_DRIVEN_SAMPLES: f64 = 2.0e8;

/// `road.csv` text of `tracks`: the header, then one row per sample, each number in the
/// shortest form that reads back to the same `f64`.
pub fn tracks_csv(tracks: &Tracks) -> String {
    let mut out = ROAD_CSV_HEADER.join(",");
    out.push('\n');
    for ((x, l), r) in tracks.distance.iter().zip(&tracks.left).zip(&tracks.right) {
        out.push_str(&format!("{x},{l},{r}\n"));
    }
    out
}

/// The generated profile of a road made by `generator` (a scenario's `kind = "iso8608"`
/// road: its `road_generator` and `road`) as `road.csv`, exactly the samples the model
/// interpolates (before `road.side` and `road.right_offset`, which apply to it as to any
/// profile): the same scenario with `kind = "profile"` and `file` naming this text runs
/// identically. `None` for other roads (no generator).
pub fn road_csv(generator: Option<&Iso8608>, road: &Road) -> Option<String> {
    generator?;
    match &road.feature {
        Feature::Profile { left, right } => Some(tracks_csv(&Tracks {
            distance: left.x().to_vec(),
            left: left.y().to_vec(),
            right: right.y().to_vec(),
        })),
        _ => None,
    }
}

/// The grid of `x` if it is uniform (to 1e-6 of its interval).
fn uniform(x: &[f64]) -> bool {
    let n = x.len();
    if n < 2 {
        return false;
    }
    let h = (x[n - 1] - x[0]) / (n - 1) as f64;
    x.iter()
        .enumerate()
        .all(|(j, &v)| (v - (x[0] + j as f64 * h)).abs() <= 1e-6 * h)
}

/// The road the wheels drive (a scenario's `road`), on a uniform grid, distance measured from
/// `road.start`, `road.side` and `road.right_offset` applied: a profile (measured or generated)
/// at its own samples when they are uniform, else at 1 cm over its extent; an
/// analytic kind at 1 cm over the front axle's `travel` in the run, m
/// (`speed * duration`, at least two samples). More than [`MAX_DRIVEN_SAMPLES`] samples is an
/// input error naming `run.duration` (an analytic road) or `road.file` (a non-uniform profile)
/// of the scenario `file`.
pub fn driven_tracks(road: &Road, travel: f64, file: &std::path::Path) -> crate::Result<Tracks> {
    let (left_on, right_on) = match road.side {
        Side::Both => (true, true),
        Side::Left => (true, false),
        Side::Right => (false, true),
    };
    if let Feature::Profile { left, right } = &road.feature {
        if uniform(left.x()) && left.x() == right.x() {
            // The samples themselves (an interpolation at a knot may differ from it in the last
            // bit); the right track shifted by `right_offset` is interpolated.
            let x = left.x();
            let mut seg = 0;
            let r: Vec<f64> = if !right_on {
                vec![0.0; x.len()]
            } else if road.right_offset == 0.0 {
                right.y().to_vec()
            } else {
                x.iter()
                    .map(|&s| road.feature.eval(s - road.right_offset, true, &mut seg).0)
                    .collect()
            };
            return Ok(Tracks {
                distance: x.to_vec(),
                left: if left_on {
                    left.y().to_vec()
                } else {
                    vec![0.0; x.len()]
                },
                right: r,
            });
        }
    }
    let (a, b, key) = match &road.feature {
        Feature::Profile { left, .. } => {
            let x = left.x();
            (x[0], x[x.len() - 1], "road.file")
        }
        _ => (-road.start, travel - road.start, "run.duration"),
    };
    let samples = (b - a) * SAMPLES_PER_METRE;
    if !samples.is_finite() || samples > MAX_DRIVEN_SAMPLES {
        return Err(crate::Error::Invalid {
            file: file.to_path_buf(),
            key: key.into(),
            message: format!(
                "gives a road of {:e} m to sample every {} m, more than the {MAX_DRIVEN_SAMPLES:e} \
                 samples `vdyn road` takes: a shorter run or road",
                b - a,
                1.0 / SAMPLES_PER_METRE
            ),
        });
    }
    let grid = spaced(a, b);
    let mut segs = [0usize; 2];
    let mut left = Vec::with_capacity(grid.len());
    let mut right = Vec::with_capacity(grid.len());
    for &x in &grid {
        left.push(road.track(road.start + x, false, &mut segs[0]).0);
        right.push(road.track(road.start + x, true, &mut segs[1]).0);
    }
    Ok(Tracks {
        distance: grid,
        left,
        right,
    })
}

/// `[a, b]` every `1 / SAMPLES_PER_METRE` m, at least two samples: `(a S + j) / S`, which for
/// `a` on the grid is the correctly rounded decimal (`-1.99`, not `-1.9899999999999998`).
fn spaced(a: f64, b: f64) -> Vec<f64> {
    let s = SAMPLES_PER_METRE;
    let m = (((b - a) * s).round() as usize).max(1);
    (0..=m).map(|j| (a * s + j as f64) / s).collect()
}

/// What `road.json` says of one track.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrackReport {
    /// Root mean square of the elevation over the samples, m.
    pub rms_m: f64,
    /// `Gd(n0)` fitted at w = 2 over [`RoadReport::fit_band`] ([`psd::fit_gd_n0`]), m^3; `None`
    /// when the road is too short to have a Welch bin in that band, or when a generated road's
    /// band is too narrow to classify (`fit_band` null).
    pub gd_n0_m3: Option<f64>,
    /// The ISO 8608 class of `gd_n0_m3`.
    pub class: Option<String>,
    /// IRI, m/km ([`iri::iri`]); `None` for a road shorter than 11 m.
    pub iri_m_per_km: Option<f64>,
}

/// `road.json`: the road of a scenario and its roughness.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RoadReport {
    /// Scenario name.
    pub scenario: String,
    /// Sample interval, m.
    pub spacing_m: f64,
    /// Distance the samples cover, m.
    pub length_m: f64,
    /// Samples per Welch segment.
    pub welch_segment: usize,
    /// The band of the class fit, cycles/m: 0.011-2.83 ([`psd::FIT_BAND`]), or its overlap
    /// with a generated road's `[n_min, n_max]` ([`psd::fit_band`]); `None` when that overlap
    /// is too narrow to classify.
    pub fit_band: Option<(f64, f64)>,
    /// Why the road is not classified by ISO 8608 ([`not_random`]): it has no spectrum to
    /// classify (a flat road, a single obstacle, a deterministic pattern, a profile too short);
    /// `None` for a random road. When set, `fit_band` and each track's `gd_n0_m3` and `class`
    /// are `None`.
    pub not_random: Option<String>,
    /// Left track.
    pub left: TrackReport,
    /// Right track.
    pub right: TrackReport,
}

/// r.m.s. of `y`.
pub fn rms(y: &[f64]) -> f64 {
    if y.is_empty() {
        return 0.0;
    }
    (y.iter().map(|v| v * v).sum::<f64>() / y.len() as f64).sqrt()
}

/// The band of the class fit for a scenario's road (see [`psd::fit_band`]): the overlap of
/// 0.011-2.83 cycles/m with a generated road's `[n_min, n_max]` (its `generator`), all of it
/// otherwise.
pub fn fit_band_of(generator: Option<&Iso8608>) -> Option<(f64, f64)> {
    match generator {
        Some(g) => psd::fit_band(g.n_min, g.n_max),
        None => Some(psd::FIT_BAND),
    }
}

/// Wavelengths of the lowest frequency of the class fit ([`psd::FIT_BAND`], 0.011 cycles/m)
/// that a sampled profile must span to be classified as a random road: 3, 273 m.
pub const MIN_PROFILE_WAVELENGTHS: f64 = 3.0;

/// Why `road` (a scenario's, with its `generator`), sampled over `length_m`, is no random road
/// that ISO 8608 can classify, or `None` when it is one: a generated road (`kind = "iso8608"`,
/// a generator) always is, a
/// sampled profile when it spans [`MIN_PROFILE_WAVELENGTHS`] wavelengths of the fit band's
/// lowest frequency; a flat road, a single obstacle (speed bump, hole) and the deterministic
/// patterns (cobblestone, sine) have no spectrum to classify.
pub fn not_random(generator: Option<&Iso8608>, road: &Road, length_m: f64) -> Option<String> {
    if generator.is_some() {
        return None;
    }
    let n = crate::numtext::num;
    match &road.feature {
        Feature::Flat => Some("a flat road".into()),
        Feature::SpeedBump { .. } => Some("a single obstacle, a speed bump".into()),
        Feature::Hole { .. } => Some("a single obstacle, a hole".into()),
        Feature::Cobblestone { .. } => Some("a deterministic pattern of cobblestones".into()),
        Feature::Sine { .. } => Some("a deterministic sine wave".into()),
        Feature::Profile { .. } => {
            let least = MIN_PROFILE_WAVELENGTHS / psd::FIT_BAND.0;
            (length_m < least).then(|| {
                format!(
                    "a sampled profile of {} m, shorter than {} wavelengths ({least:.0} m) of \
                     the {} cycles/m the class fit starts at",
                    n(length_m),
                    n(MIN_PROFILE_WAVELENGTHS),
                    psd::FIT_BAND.0
                )
            })
        }
    }
}

/// The report of `tracks` and the Welch PSDs of its left and right tracks (segments of
/// [`psd::segment_for`] samples); the class is fitted over `fit_band` (none when `None`).
pub fn analyse(
    scenario: &str,
    tracks: &Tracks,
    fit_band: Option<(f64, f64)>,
) -> (RoadReport, [psd::Psd; 2]) {
    let dx = tracks.spacing();
    let seg = psd::segment_for(tracks.distance.len());
    let one = |y: &[f64]| {
        let p = psd::welch(y, dx, seg);
        let gd = fit_band.and_then(|band| psd::fit_gd_n0(&p, 2.0, band));
        let report = TrackReport {
            rms_m: rms(y),
            gd_n0_m3: gd,
            class: gd.map(|g| psd::class_of(g).name().to_string()),
            iri_m_per_km: iri::iri(y, dx),
        };
        (report, p)
    };
    let (left, pl) = one(&tracks.left);
    let (right, pr) = one(&tracks.right);
    let n = tracks.distance.len();
    let length = if n > 0 {
        tracks.distance[n - 1] - tracks.distance[0]
    } else {
        0.0
    };
    (
        RoadReport {
            scenario: scenario.to_string(),
            spacing_m: dx,
            length_m: length,
            welch_segment: seg,
            fit_band,
            not_random: None,
            left,
            right,
        },
        [pl, pr],
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;
    use std::path::Path;

    /// A class C road generated up to n_max = 1 cycle/m is class C, not class A: the bins
    /// between 1 and 2.83 cycles/m, which hold no power, are not fitted. A band too narrow to
    /// fit (n_min = 0.5, n_max = 1) is not classified.
    #[test]
    fn a_band_limited_road_is_classified_on_its_band() {
        let report = |n_min: f64, n_max: f64| {
            let toml = format!(
                "[vehicle]\npreset = \"light-truck-loaded\"\n[road]\nkind = \"iso8608\"\n\
                 class = \"C\"\nn_min = {n_min}\nn_max = {n_max}\nlength = 1000.0\n[run]\n\
                 speed_kmh = 60.0\nduration = 60.0\n"
            );
            let s = Scenario::from_toml(&toml, Path::new("c.toml"), Path::new(".")).unwrap();
            analyse(
                &s.name,
                &driven_tracks(&s.road, s.run.speed() * s.run.duration, &s.source).unwrap(),
                fit_band_of(s.road_generator.as_ref()),
            )
            .0
        };
        let r = report(0.01, 1.0);
        assert_eq!(r.fit_band, Some((0.011, 1.0)));
        assert_eq!(r.left.class.as_deref(), Some("C"), "{r:?}");
        assert_eq!(r.right.class.as_deref(), Some("C"), "{r:?}");
        let narrow = report(0.5, 1.0);
        assert_eq!((narrow.fit_band, narrow.left.class), (None, None));
    }
}
