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
