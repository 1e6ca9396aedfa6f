//! Welch's estimate of a profile's displacement PSD, and the ISO 8608 class it implies.
//!
//! Welch (IEEE Trans. Audio Electroacoust. 15(2), 1967): segments of `segment` samples with 50 %
//! overlap, each with its mean removed and a periodic Hann window
//! `w_j = (1 - cos(2 pi j / segment)) / 2`; one-sided
//! `G(n_k) = 2 dx |X_k|^2 / sum_j w_j^2` (not doubled at 0 and at the Nyquist frequency), averaged
//! over the segments, `n_k = k / (segment dx)`, in m^2 per cycle/m (m^3).

use super::iso8608::{Class, N0};
use realfft::RealFftPlanner;

/// The band of ISO 8608's class fit, cycles/m (ISO 8608 Table 3's 0.011-2.83 cycles/m).
pub const FIT_BAND: (f64, f64) = (0.011, 2.83);

/// A generated road whose frequency band overlaps [`FIT_BAND`] by less than this ratio of its
/// ends (two octaves) is not classified: too few bins carry its power to fit a level to.
pub const MIN_FIT_BAND_RATIO: f64 = 4.0;

/// The band the class fit uses for a road whose power lies in `[n_min, n_max]` cycles/m (a
/// generated road's band; `(0, inf)` for a measured one): its overlap with [`FIT_BAND`], so
/// that the bins beyond `n_max`, which hold no power, do not pull the fit down a class or two.
/// `None` when the overlap is narrower than [`MIN_FIT_BAND_RATIO`].
pub fn fit_band(n_min: f64, n_max: f64) -> Option<(f64, f64)> {
    let (lo, hi) = (FIT_BAND.0.max(n_min), FIT_BAND.1.min(n_max));
    (hi >= MIN_FIT_BAND_RATIO * lo).then_some((lo, hi))
}

/// A one-sided PSD.
#[derive(Debug, Clone, PartialEq)]
pub struct Psd {
    /// Spatial frequencies, cycles/m, from 0 up to the Nyquist frequency.
    pub n: Vec<f64>,
    /// PSD, m^3.
    pub g: Vec<f64>,
}

/// Welch PSD of `y` sampled every `dx` m, with segments of `segment` samples (>= 2; at most
/// `y.len()`, else one segment of all of `y`).
pub fn welch(y: &[f64], dx: f64, segment: usize) -> Psd {
    let seg = segment.min(y.len());
    if seg < 2 {
        return Psd {
            n: vec![0.0],
            g: vec![0.0],
        };
    }
    let step = (seg / 2).max(1);
    let count = 1 + (y.len() - seg) / step;
    let window: Vec<f64> = (0..seg)
        .map(|j| 0.5 * (1.0 - (2.0 * std::f64::consts::PI * j as f64 / seg as f64).cos()))
        .collect();
    let power: f64 = window.iter().map(|w| w * w).sum();
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(seg);
    let mut input = fft.make_input_vec();
    let mut spectrum = fft.make_output_vec();
    let bins = spectrum.len();
    let mut g = vec![0.0; bins];
    for s in 0..count {
        let part = &y[s * step..s * step + seg];
        let mean = part.iter().sum::<f64>() / seg as f64;
        for ((x, v), w) in input.iter_mut().zip(part).zip(&window) {
            *x = (v - mean) * w;
        }
        // The buffers have the planned lengths: processing cannot fail.
        if fft.process(&mut input, &mut spectrum).is_err() {
            continue;
        }
        for (k, c) in spectrum.iter().enumerate() {
            let one_sided = if k == 0 || (seg.is_multiple_of(2) && k == bins - 1) {
                1.0
            } else {
                2.0
            };
            g[k] += one_sided * dx * c.norm_sqr() / power;
        }
    }
    for v in &mut g {
        *v /= count as f64;
    }
    let n = (0..bins).map(|k| k as f64 / (seg as f64 * dx)).collect();
    Psd { n, g }
}

/// The Welch segment `vdyn road` uses for `samples` samples: the largest power of two of at
/// most half of them (so at least three half-overlapping segments), at least 2.
pub fn segment_for(samples: usize) -> usize {
    let mut seg = 2usize;
    while seg * 2 <= samples / 2 {
        seg *= 2;
    }
    seg
}

/// The least-squares `Gd(n0)` (m^3) of `Gd(n) = Gd(n0) (n / n0)^-w` fitted to the PSD's bins in
/// `band` (cycles/m; [`FIT_BAND`], or the part of it a generated road covers), in logarithms with each bin weighted by `1/n` (equal weight per unit of
/// `ln n`, as a fit on a logarithmic frequency axis): `ln Gd(n0) = sum_i (ln G_i + w ln(n_i /
/// n0)) / n_i / sum_i 1 / n_i`. Bins with `G <= 0` are left out; `Some(0)` when no bin of the
/// band has power (a flat road), `None` when the PSD has no bin in the band.
pub fn fit_gd_n0(psd: &Psd, waviness: f64, band: (f64, f64)) -> Option<f64> {
    let (lo, hi) = band;
    let mut in_band = 0usize;
    let (mut num, mut den) = (0.0, 0.0);
    for (&n, &g) in psd.n.iter().zip(&psd.g) {
        if n < lo || n > hi {
            continue;
        }
        in_band += 1;
        // A PSD below 1e-30 m^3 is rounding noise of a flat profile.
        if g > 1e-30 {
            let w = 1.0 / n;
            num += w * (g.ln() + waviness * (n / N0).ln());
            den += w;
        }
    }
    if in_band == 0 {
        None
    } else if den == 0.0 {
        Some(0.0)
    } else {
        Some((num / den).exp())
    }
}

/// The ISO 8608 class of a fitted `Gd(n0)`.
pub fn class_of(gd_n0: f64) -> Class {
    Class::of_gd_n0(gd_n0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn a_sine_has_its_mean_square_in_the_psd() {
        // A sine of amplitude a at a bin frequency: the PSD integrates to a^2 / 2 (Parseval).
        let dx = 0.1;
        let a = 0.02;
        let f = 50.0 / (1024.0 * dx); // bin 50 of a 1024-sample segment
        let y: Vec<f64> = (0..8192)
            .map(|j| a * (2.0 * PI * f * j as f64 * dx).sin())
            .collect();
        let p = welch(&y, dx, 1024);
        let dn = p.n[1] - p.n[0];
        let total: f64 = p.g.iter().sum::<f64>() * dn;
        assert!((total / (a * a / 2.0) - 1.0).abs() < 0.02, "{total}");
        let peak =
            p.g.iter()
                .enumerate()
                .max_by(|x, y| x.1.total_cmp(y.1))
                .unwrap()
                .0;
        assert_eq!(peak, 50);
    }

    #[test]
    fn white_noise_has_a_flat_psd_of_its_variance() {
        // A deterministic pseudo-random sequence: variance s2 spread over [0, 1/(2 dx)].
        let mut state = 12345u64;
        let y: Vec<f64> = (0..65536)
            .map(|_| {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            })
            .collect();
        let dx = 0.05;
        let p = welch(&y, dx, 512);
        let want = (1.0 / 12.0) * 2.0 * dx; // variance / (Nyquist band)
        let mid = &p.g[10..240];
        let mean = mid.iter().sum::<f64>() / mid.len() as f64;
        assert!((mean / want - 1.0).abs() < 0.03, "{mean} vs {want}");
    }

    #[test]
    fn fit_recovers_a_power_law() {
        let n: Vec<f64> = (0..2000).map(|k| k as f64 * 0.005).collect();
        let g: Vec<f64> = n.iter().map(|&n| 256e-6 * (n / N0).powi(-2)).collect();
        let gd = fit_gd_n0(&Psd { n, g }, 2.0, FIT_BAND).unwrap();
        assert!((gd / 256e-6 - 1.0).abs() < 1e-12);
        assert_eq!(class_of(gd).name(), "C");
        let flat = Psd {
            n: vec![0.0, 0.1, 0.2],
            g: vec![0.0; 3],
        };
        assert_eq!(fit_gd_n0(&flat, 2.0, FIT_BAND), Some(0.0));
        assert_eq!(segment_for(20001), 8192);
        assert_eq!(segment_for(3), 2);
    }
}
