//! ISO 8608 random road profiles: the displacement PSD of a road class, the coherence of the two
//! wheel tracks, and the synthesis of a seeded realisation as a sum of cosines (evaluated by an
//! inverse FFT, see [`Iso8608::generate`]).
//!
//! ISO 8608:2016 Eq. (4): `Gd(n) = Gd(n0) (n / n0)^-w`, `n0 = 0.1` cycles/m, `Gd` the one-sided
//! displacement PSD in m^2 per cycle/m (m^3). The classes A..H have geometric-mean `Gd(n0)` of
//! 16e-6 m^3 times 4 per class (ISO 8608 Table 3); their boundaries are the geometric means of
//! neighbouring classes (A < 32e-6 <= B < 128e-6 <= ...).
//!
//! Synthesis (the sum of cosines of e.g. Cebon, *Handbook of Vehicle-Road Interaction*, 1999,
//! Section 3.6): `z_L(s) = sum_k A_k cos(2 pi n_k s + phi_k)`, `n_k = n_min + (k + 1/2) dn`,
//! `dn = 1/length`, `A_k = sqrt(2 Gd(n_k) dn)`, and for the right track
//! `z_R(s) = sum_k A_k [rho_k cos(2 pi n_k s + phi_k) + sqrt(1 - rho_k^2) cos(2 pi n_k s + psi_k)]`,
//! so that the coherence of the two tracks at `n_k` is `rho_k`. The isotropic coherence is Kamash
//! and Robson's (J. Sound Vib. 57(1), 1978, 89-100): `rho(n) = 2/Gamma(nu) (pi n B)^nu
//! K_nu(2 pi n B)`, `nu = w/2`, `B` the track (for `w = 2`: `2 pi n B K_1(2 pi n B)`).

use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;
use std::fmt;

/// The reference spatial frequency `n0` of ISO 8608, cycles/m.
pub const N0: f64 = 0.1;

/// `Gd(n0)` of class A (the geometric mean of its band), m^3; each next class is 4 times more.
pub const CLASS_A_GD_N0: f64 = 16.0e-6;

/// The ISO 8608 class names, in order.
pub const CLASS_NAMES: [&str; 8] = ["A", "B", "C", "D", "E", "F", "G", "H"];

/// Length of the raised-cosine fade-in and fade-out at each end of a generated road, m: the
/// profile is multiplied by `(1 - cos(pi s / T)) / 2` over its first `T` metres (and mirrored
/// over its last), `T = min(FADE_LENGTH, length / 10)`, so that it starts and ends at 0 with zero
/// slope instead of stepping.
pub const FADE_LENGTH: f64 = 5.0;

/// Samples per shortest wavelength: the default spacing is `1 / (SAMPLES_PER_WAVELENGTH n_max)`,
/// and a spacing coarser than that is an error.
pub const SAMPLES_PER_WAVELENGTH: f64 = 10.0;

/// The waviness `w` a road may have (inclusive): ISO 8608 takes w = 2; measured roads lie
/// between about 1.5 and 3.5 (Dodds and Robson, J. Sound Vib. 31(2), 1973; Andren, Int. J.
/// Vehicle Design 40, 2006), and this range holds them with room to spare. Beyond it the PSD
/// is no road's, and the isotropic coherence's Bessel function of order w/2 grows costly.
pub const WAVINESS_RANGE: (f64, f64) = (0.5, 5.0);

/// The largest r.m.s. elevation a generated road may have, m ([`Iso8608::target_rms`], the
/// square root of the PSD integrated over `[n_min, n_max]`): a road a metre r.m.s. is a
/// terrain no wheel follows, and past it the PSD's low-frequency end (a tiny `n_min`, a steep
/// waviness) has left the physical range, up to the overflow of `Gd` itself.
pub const MAX_RMS: f64 = 1.0;

/// An ISO 8608 road class, A (0) .. H (7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct Class(u8);

impl Class {
    /// The class of name `A` .. `H`.
    pub fn from_name(name: &str) -> Option<Class> {
        CLASS_NAMES
            .iter()
            .position(|c| *c == name)
            .map(|i| Class(i as u8))
    }

    /// Its geometric-mean `Gd(n0)`, m^3 (ISO 8608 Table 3).
    pub fn gd_n0(self) -> f64 {
        CLASS_A_GD_N0 * 4f64.powi(self.0 as i32)
    }

    /// The class whose band holds `gd_n0` (m^3): A below 32e-6, B below 128e-6, ..., H from
    /// 131072e-6 up (the band boundaries are the geometric means of neighbouring classes).
    pub fn of_gd_n0(gd_n0: f64) -> Class {
        let mut class = 0u8;
        while class < 7 && gd_n0 >= 2.0 * Class(class).gd_n0() {
            class += 1;
        }
        Class(class)
    }

    /// `A` .. `H`.
    pub fn name(self) -> &'static str {
        CLASS_NAMES[self.0 as usize]
    }
}

impl fmt::Display for Class {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(self.name())
    }
}

crate::named::named_enum! {
    /// How the right track relates to the left (`road.coherence`).
    pub enum Coherence: "coherence" {
        /// Kamash and Robson's isotropic surface: the coherence falls with `n B`.
        Isotropic = "isotropic",
        /// Both tracks the same (coherence 1).
        Identical = "identical",
        /// Independent tracks of the same PSD (coherence 0).
        Independent = "independent",
    }
}

/// Where `Gd(n0)` came from: a class or a value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Level {
    /// `road.class`.
    Class(Class),
    /// `road.gd_n0`, m^3.
    GdN0(f64),
}

/// A validated `kind = "iso8608"` road.
#[derive(Debug, Clone, PartialEq)]
pub struct Iso8608 {
    /// `Gd(n0)`: a class or a value (> 0, m^3).
    pub level: Level,
    /// Waviness `w` (> 0): the PSD falls as `n^-w`.
    pub waviness: f64,
    /// Lowest spatial frequency, cycles/m (> 0).
    pub n_min: f64,
    /// Highest spatial frequency, cycles/m (> `n_min`, <= `1 / (10 spacing)`).
    pub n_max: f64,
    /// Generated length from the road's start, m (> 0).
    pub length: f64,
    /// Sample spacing, m (> 0); the samples are `j length / ceil(length / spacing)`.
    pub spacing: f64,
    /// Seed of the phases.
    pub seed: u64,
    /// Relation of the right track to the left.
    pub coherence: Coherence,
}

/// Two sampled wheel tracks on a common uniform grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Tracks {
    /// Distance from the road's start, m, strictly increasing, uniform.
    pub distance: Vec<f64>,
    /// Left track elevation, m.
    pub left: Vec<f64>,
    /// Right track elevation, m.
    pub right: Vec<f64>,
}

impl Tracks {
    /// Sample interval, m (0 for fewer than two samples).
    pub fn spacing(&self) -> f64 {
        let n = self.distance.len();
        if n < 2 {
            0.0
        } else {
            (self.distance[n - 1] - self.distance[0]) / (n - 1) as f64
        }
    }
}

/// Isotropic coherence of two tracks `track` m apart at spatial frequency `n` for waviness `w`
/// (Kamash and Robson 1978): `2/Gamma(w/2) (pi n B)^(w/2) K_{w/2}(2 pi n B)`, in [0, 1].
pub fn isotropic_coherence(n: f64, track: f64, waviness: f64) -> f64 {
    let nu = waviness / 2.0;
    let x = 2.0 * PI * n * track;
    if x <= 0.0 {
        return 1.0;
    }
    // Beyond this K_nu(x) ~ e^-x is below 1e-300 of anything that matters (and the Bessel
    // routine's I_nu would overflow).
    if x > 600.0 {
        return 0.0;
    }
    let k = puruspe::besselik(nu, x).1;
    let rho = 2.0 / puruspe::gamma(nu) * (x / 2.0).powf(nu) * k;
    if rho.is_finite() {
        rho.clamp(0.0, 1.0)
    } else {
        0.0
    }
}

impl Iso8608 {
    /// `Gd(n0)`, m^3.
    pub fn gd_n0(&self) -> f64 {
        match self.level {
            Level::Class(c) => c.gd_n0(),
            Level::GdN0(g) => g,
        }
    }

    /// ISO 8608 Eq. (4): `Gd(n) = Gd(n0) (n / n0)^-w`, m^3.
    pub fn gd(&self, n: f64) -> f64 {
        self.gd_n0() * libm::pow(n / N0, -self.waviness)
    }

    /// Coherence of the tracks at `n` for a vehicle of track `track` (m).
    pub fn coherence_at(&self, n: f64, track: f64) -> f64 {
        match self.coherence {
            Coherence::Identical => 1.0,
            Coherence::Independent => 0.0,
            Coherence::Isotropic => isotropic_coherence(n, track, self.waviness),
        }
    }

    /// Number of cosines: `round((n_max - n_min) length)`, at least 1.
    pub fn components(&self) -> usize {
        (((self.n_max - self.n_min) * self.length).round() as usize).max(1)
    }

    /// Number of sample intervals: `ceil(length / spacing)`, at least 1.
    pub fn intervals(&self) -> usize {
        ((self.length / self.spacing * (1.0 - 1e-12)).ceil() as usize).max(1)
    }

    /// The spatial frequencies `n_k = n_min + (k + 1/2) / length`, cycles/m.
    pub fn frequencies(&self) -> Vec<f64> {
        (0..self.components())
            .map(|k| self.n_min + (k as f64 + 0.5) / self.length)
            .collect()
    }

    /// The seeded phases `(phi, psi)`, each in [0, 2 pi): ChaCha8 (`rand_chacha::ChaCha8Rng::
    /// seed_from_u64(seed)`), each phase `2 pi (u >> 11) 2^-53` of one `next_u64` `u`, first
    /// every `phi_k`, then every `psi_k`.
    pub fn phases(&self) -> (Vec<f64>, Vec<f64>) {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let k = self.components();
        let mut phase = || 2.0 * PI * ((rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64));
        let phi: Vec<f64> = (0..k).map(|_| phase()).collect();
        let psi: Vec<f64> = (0..k).map(|_| phase()).collect();
        (phi, psi)
    }

    /// Length of the fade at each end, m: [`FADE_LENGTH`], or a tenth of a shorter road.
    pub fn fade_length(&self) -> f64 {
        FADE_LENGTH.min(self.length / 10.0)
    }

    /// The raised-cosine fade at distance `s` of `[0, length]`.
    pub fn fade(&self, s: f64) -> f64 {
        let t = self.fade_length();
        let edge = s.min(self.length - s);
        if edge >= t {
            1.0
        } else if edge <= 0.0 {
            0.0
        } else {
            0.5 * (1.0 - libm::cos(PI * edge / t))
        }
    }

    /// Generate both tracks for a vehicle of track `track` (m) on `[0, length]`.
    ///
    /// Each track is `Re sum_k C_k exp(i 2 pi n_k s)` with `C_k = A_k e^{i phi_k}` (left) and
    /// `A_k (rho_k e^{i phi_k} + sqrt(1 - rho_k^2) e^{i psi_k})` (right). At the samples
    /// `s_j = j h`, `h = length / m`, the phase splits as `2 pi n_k s_j = 2 pi n_c s_j +
    /// 2 pi k j / m` with `n_c = n_min + 1/(2 length)` (the half-bin offset), so
    /// `z_j = Re[e^{i 2 pi n_c s_j} X_{j mod m}]`, `X` the inverse DFT of length `m` of the
    /// `C_k`: O(m log m) instead of the O(K m) of the direct sum (a 5 km road took a minute
    /// that way). The DFT is rustfft's scalar planner: its SIMD planners pick their kernels by
    /// the CPU they run on, and a road should not change in its last bits from one machine to
    /// the next with the same seed (the twiddles and the isotropic coherence still go through
    /// the platform's `sin`, `cos`, `exp`, so the bits may differ in round-off across
    /// platforms). `K < m` always (`n_max <= 1 / (10 spacing)`); a component past `m` would
    /// alias onto `k mod m`, which the sum does exactly.
    pub fn generate(&self, track: f64) -> Tracks {
        use rustfft::num_complex::Complex64;
        let m = self.intervals();
        let distance: Vec<f64> = (0..=m).map(|j| j as f64 * self.length / m as f64).collect();
        let n = self.frequencies();
        let (phi, psi) = self.phases();
        let dn = 1.0 / self.length;
        let mut cl = vec![Complex64::new(0.0, 0.0); m];
        let mut cr = cl.clone();
        for k in 0..n.len() {
            let a = (2.0 * self.gd(n[k]) * dn).sqrt();
            let rho = self.coherence_at(n[k], track);
            let (sp, cp) = libm::sincos(phi[k]);
            let (sq, cq) = libm::sincos(psi[k]);
            let q = (1.0 - rho * rho).max(0.0).sqrt();
            cl[k % m] += Complex64::new(a * cp, a * sp);
            cr[k % m] += Complex64::new(a * (rho * cp + q * cq), a * (rho * sp + q * sq));
        }
        let fft = rustfft::FftPlannerScalar::new().plan_fft_inverse(m);
        fft.process(&mut cl);
        fft.process(&mut cr);
        let w = 2.0 * PI * (self.n_min + 0.5 * dn);
        let mut left = vec![0.0; m + 1];
        let mut right = vec![0.0; m + 1];
        for j in 0..=m {
            let (s, c) = libm::sincos(w * distance[j]);
            let f = self.fade(distance[j]);
            let (l, r) = (cl[j % m], cr[j % m]);
            left[j] = f * (c * l.re - s * l.im);
            right[j] = f * (c * r.re - s * r.im);
        }
        if self.coherence == Coherence::Identical {
            // The same sums in the same order: bit-identical already; kept explicit.
            right.clone_from(&left);
        }
        Tracks {
            distance,
            left,
            right,
        }
    }

    /// The r.m.s. the PSD implies over `[n_min, n_max]`: `sqrt(int Gd dn)`, m.
    pub fn target_rms(&self) -> f64 {
        let (a, b, w) = (self.n_min, self.n_max, self.waviness);
        let g = self.gd_n0() * libm::pow(N0, w);
        let integral = if (w - 1.0).abs() < 1e-12 {
            g * (b / a).ln()
        } else {
            g * (libm::pow(b, 1.0 - w) - libm::pow(a, 1.0 - w)) / (1.0 - w)
        };
        integral.sqrt()
    }
}

impl fmt::Display for Iso8608 {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("iso8608 ")?;
        match self.level {
            Level::Class(c) => write!(f, "class {c}")?,
            Level::GdN0(g) => write!(f, "gd_n0 {g} m^3")?,
        }
        write!(
            f,
            ", waviness {}, n_min {} cycles/m, n_max {} cycles/m, length {} m, spacing {} m, \
             seed {}, coherence {}",
            self.waviness,
            self.n_min,
            self.n_max,
            self.length,
            self.spacing,
            self.seed,
            self.coherence
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec() -> Iso8608 {
        Iso8608 {
            level: Level::Class(Class(2)),
            waviness: 2.0,
            n_min: 0.05,
            n_max: 2.0,
            length: 50.0,
            spacing: 0.05,
            seed: 7,
            coherence: Coherence::Isotropic,
        }
    }

    #[test]
    fn classes_and_their_bands() {
        let c = Class::from_name("C").unwrap();
        assert_eq!(c.gd_n0(), 256e-6);
        assert_eq!(Class::from_name("H").unwrap().gd_n0(), 262144e-6);
        assert_eq!(Class::from_name("I"), None);
        assert_eq!(Class::from_name("c"), None);
        assert_eq!(Class::of_gd_n0(31.9e-6).name(), "A");
        assert_eq!(Class::of_gd_n0(32.1e-6).name(), "B");
        assert_eq!(Class::of_gd_n0(256e-6).name(), "C");
        assert_eq!(Class::of_gd_n0(511e-6).name(), "C");
        assert_eq!(Class::of_gd_n0(513e-6).name(), "D");
        assert_eq!(Class::of_gd_n0(1.0).name(), "H");
        assert_eq!(Class::of_gd_n0(0.0).name(), "A");
    }

    #[test]
    fn bessel_k_matches_known_values() {
        // Abramowitz & Stegun Table 9.8: K0(1) = 0.4210244382, K1(1) = 0.6019072302,
        // K0(2) = 0.1138938727, K1(2) = 0.1398658818.
        for (nu, x, want) in [
            (0.0, 1.0, 0.421_024_438_2),
            (1.0, 1.0, 0.601_907_230_2),
            (0.0, 2.0, 0.113_893_872_7),
            (1.0, 2.0, 0.139_865_881_8),
        ] {
            let k = puruspe::besselik(nu, x).1;
            assert!((k / want - 1.0).abs() < 1e-9, "K{nu}({x}) = {k}");
        }
        for x in [0.1, 0.7, 3.0, 20.0] {
            let k = puruspe::besselik(0.5, x).1;
            let want = (PI / (2.0 * x)).sqrt() * (-x).exp();
            assert!((k / want - 1.0).abs() < 1e-10, "K1/2({x}) = {k} vs {want}");
        }
    }

    #[test]
    fn isotropic_coherence_limits_and_w2_form() {
        let b = 1.7;
        for n in [0.01, 0.1, 0.3, 1.0] {
            let x = 2.0 * PI * n * b;
            let want = x * puruspe::besselik(1.0, x).1;
            assert!((isotropic_coherence(n, b, 2.0) - want).abs() < 1e-12);
        }
        // K_{1/2}: for w = 1, rho = 2/Gamma(1/2) (x/2)^(1/2) sqrt(pi/(2x)) e^-x = e^-x.
        for n in [0.02, 0.2] {
            let x = 2.0 * PI * n * b;
            assert!((isotropic_coherence(n, b, 1.0) - (-x).exp()).abs() < 1e-10);
        }
        assert!(isotropic_coherence(1e-6, b, 2.0) > 0.9999);
        assert_eq!(isotropic_coherence(100.0, b, 2.0), 0.0);
    }

    /// Every sample `j` of `road`'s tracks for a track width `track` against the direct sum of
    /// cosines (the module's formula term by term, with the fade), to 1e-10 of the r.m.s.
    fn assert_direct_sum(s: &Iso8608, track: f64, samples: &[usize]) {
        let t = s.generate(track);
        let n = s.frequencies();
        let (phi, psi) = s.phases();
        let dn = 1.0 / s.length;
        let rms = s.target_rms();
        for &j in samples {
            let x = t.distance[j];
            let (mut l, mut r) = (0.0, 0.0);
            for k in 0..n.len() {
                let a = (2.0 * s.gd(n[k]) * dn).sqrt();
                let rho = s.coherence_at(n[k], track);
                let th = 2.0 * PI * n[k] * x;
                l += a * (th + phi[k]).cos();
                r += a
                    * (rho * (th + phi[k]).cos() + (1.0 - rho * rho).sqrt() * (th + psi[k]).cos());
            }
            let f = s.fade(x);
            let length = s.length;
            assert!(
                (t.left[j] - f * l).abs() < 1e-10 * rms,
                "{length} m left {j}"
            );
            assert!(
                (t.right[j] - f * r).abs() < 1e-10 * rms,
                "{length} m right {j}"
            );
        }
    }

    #[test]
    fn the_fft_synthesis_matches_the_direct_sum_of_cosines() {
        let s = spec();
        assert_direct_sum(&s, 1.7, &[0, 1, 63, 64, 65, 200, 517, 999, 1000]);
        let t = s.generate(1.7);
        assert_eq!(t.left[0], 0.0);
        assert_eq!(*t.left.last().unwrap(), 0.0);
        assert_eq!(t.distance.len(), 1001);
        assert_eq!(t.distance[20], 1.0);
    }

    /// A road of 5 km (100 000 samples, not a power of two; 9 750 cosines) and one whose
    /// sample count is prime (1009) both match the direct sum: the FFT path holds for any
    /// length, and the long road is made in a moment (the direct sum over every sample took
    /// over a minute).
    #[test]
    fn long_roads_and_prime_sample_counts_match_the_direct_sum() {
        for (length, spacing) in [(5000.0, 0.05), (50.0, 50.0 / 1009.0)] {
            let s = Iso8608 {
                length,
                spacing,
                ..spec()
            };
            let m = s.intervals();
            assert_eq!(s.generate(1.5).distance.len(), m + 1);
            assert_direct_sum(&s, 1.5, &[1, 7, m / 3, m / 2 + 1, m - 1]);
        }
    }

    #[test]
    fn identical_and_independent_tracks() {
        let mut s = spec();
        s.coherence = Coherence::Identical;
        let t = s.generate(1.7);
        assert_eq!(t.left, t.right);
        s.coherence = Coherence::Independent;
        let u = s.generate(1.7);
        // The left track does not depend on the coherence.
        assert_eq!(t.left, u.left);
        assert_ne!(u.left, u.right);
    }
}
