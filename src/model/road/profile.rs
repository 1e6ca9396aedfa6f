//! Sampled road profiles: linear interpolation between the samples, end values held.

use crate::curve::Curve;

/// Profile value and slope at `s`: linear interpolation, end values held (slope 0 outside).
/// `segment` is a look-up hint.
#[inline]
pub(crate) fn at(c: &Curve, s: f64, segment: &mut usize) -> (f64, f64) {
    let x = c.x();
    let y = c.y();
    if s <= x[0] {
        return (y[0], 0.0);
    }
    if s >= x[x.len() - 1] {
        return (y[y.len() - 1], 0.0);
    }
    let h = c.eval_from(s, segment);
    let i = *segment;
    (h, (y[i + 1] - y[i]) / (x[i + 1] - x[i]))
}

/// Value and slope at `s` of the C1 interpolant of the samples: cubic Hermite between them, with
/// slopes by central differences (one-sided at the ends); end values held (slope 0 outside).
/// For a densely sampled smooth shape (a tyre envelope) its value is within the linear
/// interpolant's error and its slope is continuous, so the road input rate has no jump at every
/// sample (which an adaptive integrator would meet as a discontinuity). `segment` is a look-up
/// hint.
#[inline]
pub(crate) fn smooth_at(c: &Curve, s: f64, segment: &mut usize) -> (f64, f64) {
    let x = c.x();
    let y = c.y();
    let n = x.len();
    if s <= x[0] {
        return (y[0], 0.0);
    }
    if s >= x[n - 1] {
        return (y[n - 1], 0.0);
    }
    c.eval_from(s, segment);
    let i = *segment;
    let slope = |k: usize| {
        let (a, b) = (k.saturating_sub(1), (k + 1).min(n - 1));
        (y[b] - y[a]) / (x[b] - x[a])
    };
    let h = x[i + 1] - x[i];
    let t = (s - x[i]) / h;
    let (m0, m1) = (h * slope(i), h * slope(i + 1));
    let (y0, y1) = (y[i], y[i + 1]);
    let t2 = t * t;
    let t3 = t2 * t;
    let value = (2.0 * t3 - 3.0 * t2 + 1.0) * y0
        + (t3 - 2.0 * t2 + t) * m0
        + (3.0 * t2 - 2.0 * t3) * y1
        + (t3 - t2) * m1;
    let d = (6.0 * t2 - 6.0 * t) * y0
        + (3.0 * t2 - 4.0 * t + 1.0) * m0
        + (6.0 * t - 6.0 * t2) * y1
        + (3.0 * t2 - 2.0 * t) * m1;
    (value, d / h)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The C1 interpolant reproduces a cubic's values between samples to the order of its
    /// central-difference slopes, its slope is continuous across samples, and flat stays 0.
    #[test]
    fn smooth_interpolant_is_c1_and_close() {
        let x: Vec<f64> = (0..=200).map(|k| k as f64 * 1e-3).collect();
        let f = |s: f64| (s * 20.0).sin() * 0.05;
        let y: Vec<f64> = x.iter().map(|&s| f(s)).collect();
        let c = Curve::new("t", x.clone(), y).unwrap();
        let mut seg = 0;
        for &xk in &x[1..199] {
            let s = xk + 0.37e-3;
            let (v, _) = smooth_at(&c, s, &mut seg);
            // central-difference slopes: error O(dx^2 f''') * dx.
            assert!((v - f(s)).abs() < 1e-8, "at {s}: {v} vs {}", f(s));
            let left = smooth_at(&c, xk - 1e-12, &mut seg).1;
            let right = smooth_at(&c, xk + 1e-12, &mut seg).1;
            assert!((left - right).abs() < 1e-6, "slope jumps at {xk}");
        }
        let flat = Curve::new("f", vec![0.0, 1.0, 2.0], vec![0.0; 3]).unwrap();
        assert_eq!(smooth_at(&flat, 0.5, &mut seg), (0.0, 0.0));
    }
}
