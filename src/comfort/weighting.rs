//! Frequency weightings Wk, Wd and We of ISO 2631-1:1997 Annex A (parameters as in
//! ISO 8041-1:2017 Table 3): their analog magnitude, and a digital realisation as a cascade
//! of biquads for a uniform sample rate.
//!
//! Analog definition, with `s = j 2 pi f` and `w_i = 2 pi f_i` (ISO 2631-1 Eqs. (A.1)-(A.5)):
//!
//! * band-limiting high pass `H_h(s) = 1 / (1 + sqrt 2 w1 / s + (w1 / s)^2)` and low pass
//!   `H_l(s) = 1 / (1 + sqrt 2 s / w2 + (s / w2)^2)` (second-order Butterworth, Q = 1 / sqrt 2);
//! * acceleration-velocity transition `H_t(s) = (1 + s / w3) / (1 + s / (Q4 w4) + (s / w4)^2)`;
//! * upward step `H_s(s) = (1 + s / (Q5 w5) + (s / w5)^2) / (1 + s / (Q6 w6) + (s / w6)^2)
//!   (w5 / w6)^2` (Wk only; Wd and We have none, `f5 = f6 = infinity`);
//! * `W(s) = K H_h H_l H_t H_s` with the gain `K = 1` for all three weightings.
//!
//! Digital realisation: each second-order section is mapped by the bilinear transform with its
//! frequency pre-warped at the section's characteristic frequency (f1, f2, f4, and sqrt(f5 f6)
//! for the step), so that each section is exact at that frequency; the sections run in cascade,
//! each in direct form II transposed. At 1 kHz the largest error over the one-third-octave
//! centres 0.5 to 31.5 Hz is about 0.3 % (at 31.5 Hz, from the frequency warping of the
//! 100 Hz low pass and the 12.5 Hz transition); at 10 kHz it is below 0.01 %.

use crate::error::{Error, Result};
use nalgebra::Complex;
use serde::Serialize;
use std::f64::consts::{PI, SQRT_2};

/// The lowest sample rate the digital weightings are made for, Hz (a step of 1 ms). The
/// band limit f2 = 100 Hz then lies at a tenth of the sample rate.
pub const MIN_RATE_HZ: f64 = 1000.0;

/// A frequency weighting of ISO 2631-1 for whole-body vibration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Weighting {
    /// Vertical (z) acceleration at the seat, for health, comfort and perception.
    Wk,
    /// Horizontal (x, y) acceleration at the seat.
    Wd,
    /// Rotational (roll, pitch, yaw) acceleration at the seat.
    We,
}

/// Parameters of one weighting (ISO 8041-1 Table 3; ISO 2631-1 Table A.2). Frequencies in Hz.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    /// Band-limiting high-pass corner, Hz.
    pub f1: f64,
    /// Band-limiting low-pass corner, Hz.
    pub f2: f64,
    /// Acceleration-velocity transition: numerator corner, Hz.
    pub f3: f64,
    /// Acceleration-velocity transition: denominator corner, Hz.
    pub f4: f64,
    /// Quality factor of the transition's denominator.
    pub q4: f64,
    /// Upward step `(f5, q5, f6, q6)`, Hz and quality factors; `None` when there is no step.
    pub step: Option<(f64, f64, f64, f64)>,
    /// Overall gain K.
    pub gain: f64,
}

impl Weighting {
    /// All weightings.
    pub const ALL: [Weighting; 3] = [Weighting::Wk, Weighting::Wd, Weighting::We];

    /// The weighting's parameters: the one constant table of this module.
    pub fn params(self) -> Params {
        match self {
            Weighting::Wk => Params {
                f1: 0.4,
                f2: 100.0,
                f3: 12.5,
                f4: 12.5,
                q4: 0.63,
                step: Some((2.37, 0.91, 3.35, 0.91)),
                gain: 1.0,
            },
            Weighting::Wd => Params {
                f1: 0.4,
                f2: 100.0,
                f3: 2.0,
                f4: 2.0,
                q4: 0.63,
                step: None,
                gain: 1.0,
            },
            Weighting::We => Params {
                f1: 0.4,
                f2: 100.0,
                f3: 1.0,
                f4: 1.0,
                q4: 0.63,
                step: None,
                gain: 1.0,
            },
        }
    }

    /// The weighting's name as printed (`Wk`, `Wd`, `We`).
    pub fn name(self) -> &'static str {
        match self {
            Weighting::Wk => "Wk",
            Weighting::Wd => "Wd",
            Weighting::We => "We",
        }
    }
}

/// An analog second-order section `(b0 s^2 + b1 s + b2) / (a0 s^2 + a1 s + a2)` with the
/// angular frequency (rad/s) at which its bilinear transform is pre-warped.
#[derive(Debug, Clone, Copy)]
struct AnalogSection {
    b: [f64; 3],
    a: [f64; 3],
    warp: f64,
}

impl AnalogSection {
    fn response(&self, s: Complex<f64>) -> Complex<f64> {
        let poly = |c: &[f64; 3]| s * s * c[0] + s * c[1] + c[2];
        poly(&self.b) / poly(&self.a)
    }
}

/// The weighting's sections (ISO 2631-1 Eqs. (A.1)-(A.4)) written as ratios of polynomials in s;
/// the gain K is folded into the first. The second value is the number of sections in use.
fn analog_sections(w: Weighting) -> ([AnalogSection; 4], usize) {
    let p = w.params();
    let ang = |f: f64| 2.0 * PI * f;
    let (w1, w2, w3, w4) = (ang(p.f1), ang(p.f2), ang(p.f3), ang(p.f4));
    // H_h = s^2 / (s^2 + sqrt 2 w1 s + w1^2).
    let high = AnalogSection {
        b: [p.gain, 0.0, 0.0],
        a: [1.0, SQRT_2 * w1, w1 * w1],
        warp: w1,
    };
    // H_l = w2^2 / (s^2 + sqrt 2 w2 s + w2^2).
    let low = AnalogSection {
        b: [0.0, 0.0, w2 * w2],
        a: [1.0, SQRT_2 * w2, w2 * w2],
        warp: w2,
    };
    // H_t = (w4^2 / w3 s + w4^2) / (s^2 + w4 / Q4 s + w4^2).
    let transition = AnalogSection {
        b: [0.0, w4 * w4 / w3, w4 * w4],
        a: [1.0, w4 / p.q4, w4 * w4],
        warp: w4,
    };
    let identity = AnalogSection {
        b: [0.0, 0.0, 1.0],
        a: [0.0, 0.0, 1.0],
        warp: w1,
    };
    match p.step {
        Some((f5, q5, f6, q6)) => {
            let (w5, w6) = (ang(f5), ang(f6));
            // H_s = (s^2 + w5 / Q5 s + w5^2) / (s^2 + w6 / Q6 s + w6^2): the factor (w5 / w6)^2
            // of Eq. (A.4) cancels against the leading coefficients.
            let step = AnalogSection {
                b: [1.0, w5 / q5, w5 * w5],
                a: [1.0, w6 / q6, w6 * w6],
                warp: (w5 * w6).sqrt(),
            };
            ([high, low, transition, step], 4)
        }
        None => ([high, low, transition, identity], 3),
    }
}

/// |W(j 2 pi f)| of the analog weighting at `f_hz` (Hz), ISO 2631-1 Annex A.
pub fn analog_magnitude(weighting: Weighting, f_hz: f64) -> f64 {
    let s = Complex::new(0.0, 2.0 * PI * f_hz);
    let (sections, n) = analog_sections(weighting);
    sections[..n]
        .iter()
        .fold(Complex::new(1.0, 0.0), |h, sec| h * sec.response(s))
        .norm()
}

/// One digital second-order section in direct form II transposed:
/// `y = b0 x + s1; s1 = b1 x - a1 y + s2; s2 = b2 x - a2 y`.
#[derive(Debug, Clone, Copy)]
struct Biquad {
    b: [f64; 3],
    /// `a1, a2` (a0 normalised to 1).
    a: [f64; 2],
    state: [f64; 2],
}

impl Biquad {
    /// Bilinear transform `s = k (z - 1) / (z + 1)` with `k = w_p / tan(w_p / (2 fs))`, so the
    /// digital response equals the analog one at the pre-warp frequency `w_p`.
    fn bilinear(sec: &AnalogSection, fs: f64) -> Biquad {
        let k = sec.warp / (sec.warp / (2.0 * fs)).tan();
        let map = |c: &[f64; 3]| {
            let (c2, c1, c0) = (c[0] * k * k, c[1] * k, c[2]);
            [c2 + c1 + c0, 2.0 * (c0 - c2), c2 - c1 + c0]
        };
        let b = map(&sec.b);
        let a = map(&sec.a);
        Biquad {
            b: [b[0] / a[0], b[1] / a[0], b[2] / a[0]],
            a: [a[1] / a[0], a[2] / a[0]],
            state: [0.0; 2],
        }
    }

    #[inline]
    fn push(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.state[0];
        self.state[0] = self.b[1] * x - self.a[0] * y + self.state[1];
        self.state[1] = self.b[2] * x - self.a[1] * y;
        y
    }

    fn response(&self, z: Complex<f64>) -> Complex<f64> {
        let zi = z.inv();
        let num = zi * zi * self.b[2] + zi * self.b[1] + self.b[0];
        let den = zi * zi * self.a[1] + zi * self.a[0] + 1.0;
        num / den
    }
}

/// A weighting filter for a uniform sample rate: streaming, no allocation per sample.
#[derive(Debug, Clone)]
pub struct WeightingFilter {
    weighting: Weighting,
    rate_hz: f64,
    sections: [Biquad; 4],
    n: usize,
}

impl WeightingFilter {
    /// The filter of `weighting` at the sample rate `rate_hz` (Hz, at least [`MIN_RATE_HZ`]).
    pub fn new(weighting: Weighting, rate_hz: f64) -> Result<WeightingFilter> {
        check_rate(rate_hz)?;
        let (analog, n) = analog_sections(weighting);
        Ok(WeightingFilter {
            weighting,
            rate_hz,
            sections: analog.map(|s| Biquad::bilinear(&s, rate_hz)),
            n,
        })
    }

    /// Filter one sample (the filter starts at rest).
    #[inline]
    pub fn push(&mut self, x: f64) -> f64 {
        self.sections[..self.n]
            .iter_mut()
            .fold(x, |v, sec| sec.push(v))
    }

    /// The weighting this filter realises.
    pub fn weighting(&self) -> Weighting {
        self.weighting
    }

    /// The sample rate, Hz.
    pub fn rate_hz(&self) -> f64 {
        self.rate_hz
    }

    /// |H(e^{j 2 pi f / fs})| of the digital filter at `f_hz` (Hz), from its coefficients.
    pub fn magnitude(&self, f_hz: f64) -> f64 {
        let z = Complex::from_polar(1.0, 2.0 * PI * f_hz / self.rate_hz);
        self.sections[..self.n]
            .iter()
            .fold(Complex::new(1.0, 0.0), |h, sec| h * sec.response(z))
            .norm()
    }
}

/// Reject sample rates that are not finite or below [`MIN_RATE_HZ`] with
/// [`Error::SampleRate`] (a relative 1e-9 of slack lets `1 / 0.001` pass).
pub fn check_rate(rate_hz: f64) -> Result<()> {
    let message = if !rate_hz.is_finite() {
        "is not a finite rate".to_string()
    } else if rate_hz < MIN_RATE_HZ * (1.0 - 1e-9) {
        format!(
            "is below the {MIN_RATE_HZ} Hz the ISO 2631-1 weighting filters need (a step of at \
             most 1 ms)"
        )
    } else {
        return Ok(());
    };
    Err(Error::SampleRate { rate_hz, message })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Pre-warping makes each digital section exact at its pre-warp frequency, whatever fs.
    #[test]
    fn each_section_is_exact_at_its_prewarp_frequency() {
        for w in Weighting::ALL {
            let (analog, n) = analog_sections(w);
            for sec in &analog[..n] {
                for fs in [1000.0, 4000.0] {
                    let d = Biquad::bilinear(sec, fs);
                    let z = Complex::from_polar(1.0, sec.warp / fs);
                    let s = Complex::new(0.0, sec.warp);
                    let (hd, ha) = (d.response(z), sec.response(s));
                    assert!(
                        (hd - ha).norm() < 1e-9 * ha.norm(),
                        "{} {:?}",
                        w.name(),
                        sec
                    );
                }
            }
        }
    }

    #[test]
    fn filter_starts_at_rest_and_passes_no_dc() {
        let mut f = WeightingFilter::new(Weighting::Wk, 1000.0).unwrap();
        assert_eq!(f.push(0.0), 0.0);
        // A constant input decays to zero through the 0.4 Hz high pass.
        let mut y = 0.0;
        for _ in 0..60_000 {
            y = f.push(1.0);
        }
        assert!(y.abs() < 1e-6, "{y}");
    }
}
