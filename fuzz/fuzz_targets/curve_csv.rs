//! Suspension curve tables (`curves/*.csv`: springs, dampers, travel stops) through
//! `vdyn::Curve::from_csv`, then every way the model evaluates a curve.
//!
//! Input: the CSV text; it is read with each of the three headers (only the one its first line
//! names can be accepted).
//!
//! Checked: no panic; an accepted curve has at least two points, finite, x strictly
//! increasing; the binary search, the hinted search and the segment cache give the same value
//! everywhere (inside, between and beyond the points, at +-inf and NaN); the curve goes through
//! its points; scaling and the equivalent rate do not panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use vdyn::curve::{SegmentCache, DAMPER_HEADER, SPRING_HEADER, STOP_HEADER};
use vdyn::{Curve, Element};

fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

fn check(c: &Curve) {
    let (x, y) = (c.x(), c.y());
    assert!(x.len() >= 2 && x.len() == y.len());
    assert!(x.windows(2).all(|w| w[0] < w[1]));
    assert!(x.iter().chain(y).all(|v| v.is_finite()));
    let mut queries = vec![f64::NEG_INFINITY, f64::INFINITY, f64::NAN, 0.0];
    for (i, &xi) in x.iter().enumerate() {
        queries.push(xi);
        queries.push(xi - 1.0);
        queries.push(xi + 1.0);
        if let Some(&next) = x.get(i + 1) {
            queries.push(xi + 0.5 * (next - xi));
        }
    }
    let mut hint = 0;
    let mut cache = SegmentCache::default();
    // Forwards then backwards, so the hinted search and the cache walk both ways.
    for q in queries.iter().chain(queries.iter().rev()) {
        let v = c.eval(*q);
        assert!(
            same(c.eval_from(*q, &mut hint), v),
            "eval_from({q}) != eval({q}) = {v}"
        );
        assert!(
            same(c.eval_cached(*q, &mut cache), v),
            "eval_cached({q}) != eval({q}) = {v}"
        );
        let _ = c.slope_at(*q);
        assert_eq!(c.is_outside(*q), *q < x[0] || *q > x[x.len() - 1]);
    }
    // Through its points, up to the rounding of `intercept + slope x`: the intercept holds the
    // rounding of the table's largest terms (a -1e300 N row leaves ~1e284 N of it everywhere).
    let (xmax, ymax) = (
        x.iter().fold(0.0_f64, |m, v| m.max(v.abs())),
        y.iter().fold(0.0_f64, |m, v| m.max(v.abs())),
    );
    for (xi, yi) in x.iter().zip(y) {
        let v = c.eval(*xi);
        let scale = 1.0 + ymax + c.slope_at(*xi).abs() * xmax;
        if scale.is_finite() {
            assert!(
                (v - yi).abs() <= 1e-9 * scale,
                "eval({xi}) = {v}, the table says {yi}"
            );
        }
    }
    let e = Element::Table(c.clone());
    let _ = e.equivalent_rate();
    let _ = e.linearised();
    // A scaled table is checked as a new one: accepted, it evaluates to finite forces at its
    // points.
    for factor in [1.3, 1e-300, 1e300] {
        if let Ok(s) = e.scaled(factor) {
            let _ = s.force(0.0) + s.tangent(0.0);
            assert!(c.x().iter().all(|&x| s.force(x).is_finite()), "scaled by {factor}");
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    for header in [SPRING_HEADER, DAMPER_HEADER, STOP_HEADER] {
        if let Ok(c) = Curve::from_csv("fuzz.csv", text, header) {
            check(&c);
            // The same points given in memory make the same curve (compared by its points: an
            // overflowing slope makes the segments NaN, which compare unequal).
            let again = Curve::new("fuzz.csv", c.x().to_vec(), c.y().to_vec()).unwrap();
            assert_eq!((again.x(), again.y()), (c.x(), c.y()));
        }
    }
});
