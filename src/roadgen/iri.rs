//! The International Roughness Index, ASTM E1926-08 (after Sayers, *On the calculation of
//! International Roughness Index from longitudinal road profile*, TRR 1501, 1995).
//!
//! The golden car: a quarter car with, per unit sprung mass, tyre rate `k1 = 653` 1/s^2,
//! suspension rate `k2 = 63.3` 1/s^2, damping `c = 6.0` 1/s and unsprung mass ratio
//! `mu = 0.15`, driven at 80 km/h. Its state `x = [z_s, z_s', z_u, z_u']` obeys `x' = A x + B y`
//! with
//!
//! ```text
//! A = [    0       1        0          0   ]      B = [    0    ]
//!     [  -k2      -c       k2          c   ]          [    0    ]
//!     [    0       0        0          1   ]          [    0    ]
//!     [ k2/mu    c/mu  -(k1+k2)/mu  -c/mu  ]          [  k1/mu  ]
//! ```
//!
//! The input `y` is the profile's slope smoothed by a 0.25 m moving average (for a sample
//! interval `dx`, `(p[i + K] - p[i]) / (K dx)`, `K = max(round(0.25 / dx), 1)`), so the states are
//! slopes too. The discrete solution at `dt = dx / V` holds the input over each step:
//! `x[i+1] = ST x[i] + PR y[i]`, `ST = exp(A dt)`, `PR = A^-1 (ST - I) B`. The states start at
//! `z_s = z_u = (p(11 m) - p(0)) / 11 m`, `z_s' = z_u' = 0`, and the IRI is the mean of
//! `|z_s - z_u|` over the `N - K` filtered slopes, in m/m (x 1000 for m/km).

use nalgebra::{Matrix4, Vector4};

/// Golden car tyre rate per sprung mass, 1/s^2.
pub const K1: f64 = 653.0;
/// Golden car suspension rate per sprung mass, 1/s^2.
pub const K2: f64 = 63.3;
/// Golden car suspension damping per sprung mass, 1/s.
pub const C: f64 = 6.0;
/// Golden car unsprung to sprung mass ratio.
pub const MU: f64 = 0.15;
/// Golden car speed, m/s (80 km/h).
pub const SPEED: f64 = 80.0 / 3.6;
/// Moving-average base length of the pre-filter, m.
pub const BASE_LENGTH: f64 = 0.25;
/// Length over which the initial slope is averaged, m.
pub const INIT_LENGTH: f64 = 11.0;

/// The continuous state matrix `A` and input vector `B` of the golden car.
pub fn continuous() -> (Matrix4<f64>, Vector4<f64>) {
    #[rustfmt::skip]
    let a = Matrix4::new(
        0.0, 1.0, 0.0, 0.0,
        -K2, -C, K2, C,
        0.0, 0.0, 0.0, 1.0,
        K2 / MU, C / MU, -(K1 + K2) / MU, -C / MU,
    );
    (a, Vector4::new(0.0, 0.0, 0.0, K1 / MU))
}

/// The discrete coefficients `(ST, PR)` for sample interval `dx` (m): `ST = exp(A dx / V)`,
/// `PR = A^-1 (ST - I) B`. `None` if `A` were singular (it is not).
pub fn coefficients(dx: f64) -> Option<(Matrix4<f64>, Vector4<f64>)> {
    let (a, b) = continuous();
    let st = (a * (dx / SPEED)).exp();
    let inv = a.try_inverse()?;
    let pr = inv * (st - Matrix4::identity()) * b;
    Some((st, pr))
}

/// IRI (m/km) of profile `p` (m) sampled every `dx` m; `None` when the profile is shorter than
/// the 11 m the initial state needs or has no filtered slope.
pub fn iri(p: &[f64], dx: f64) -> Option<f64> {
    if dx.is_nan() || dx <= 0.0 || p.len() < 2 {
        return None;
    }
    let i11 = (INIT_LENGTH / dx).round() as usize;
    let k = ((BASE_LENGTH / dx).round() as usize).max(1);
    if i11 >= p.len() || k >= p.len() {
        return None;
    }
    let (st, pr) = coefficients(dx)?;
    let z0 = (p[i11] - p[0]) / (i11 as f64 * dx);
    let mut z = Vector4::new(z0, 0.0, z0, 0.0);
    let base = k as f64 * dx;
    let steps = p.len() - k;
    let mut sum = 0.0;
    for i in 0..steps {
        let slope = (p[i + k] - p[i]) / base;
        z = st * z + pr * slope;
        sum += (z[0] - z[2]).abs();
    }
    Some(sum / steps as f64 * 1000.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sayers (1995) / ASTM E1926: the coefficients at 0.25 m, to 6 significant figures.
    /// `PR[0]`, the smallest, agrees to 2e-5 only: it is the integral of `e^{A t} B`'s first
    /// element, which starts at third order in `t`, and the published value (computed in single
    /// precision) carries the cancellation of `ST - I`; the double-precision value is checked
    /// against the independent augmented-matrix form below.
    #[test]
    fn coefficients_at_a_quarter_metre_are_sayers() {
        let (st, pr) = coefficients(0.25).unwrap();
        let want_pr = [0.005476107, 1.388776, 0.2275968, 35.79262];
        let want_st = [0.9966071, 0.01091514, -0.002083274, 0.0003190145];
        for i in 0..4 {
            let tol = if i == 0 { 2e-5 } else { 5e-7 };
            assert!(
                (pr[i] / want_pr[i] - 1.0).abs() < tol,
                "PR[{i}] = {} vs {}",
                pr[i],
                want_pr[i]
            );
            assert!(
                (st[(0, i)] / want_st[i] - 1.0).abs() < 5e-7,
                "ST[0,{i}] = {} vs {}",
                st[(0, i)],
                want_st[i]
            );
        }
        // Van Loan: exp([[A, B], [0, 0]] dt) holds int_0^dt e^{A s} ds B in its last column.
        let (a, b) = continuous();
        let dt = 0.25 / SPEED;
        let mut m = nalgebra::SMatrix::<f64, 5, 5>::zeros();
        m.fixed_view_mut::<4, 4>(0, 0).copy_from(&(a * dt));
        m.fixed_view_mut::<4, 1>(0, 4).copy_from(&(b * dt));
        let e = m.exp();
        for i in 0..4 {
            assert!((e[(i, 4)] / pr[i] - 1.0).abs() < 1e-10, "PR[{i}]");
        }
    }

    #[test]
    fn a_flat_road_has_no_roughness() {
        assert_eq!(iri(&vec![0.0; 2000], 0.1), Some(0.0));
        // A constant grade too: the initial slope is the grade, nothing moves.
        let ramp: Vec<f64> = (0..2000).map(|j| 0.01 * j as f64 * 0.1).collect();
        assert!(iri(&ramp, 0.1).unwrap() < 1e-9);
        assert_eq!(iri(&[0.0; 50], 0.1), None);
    }
}
