//! Road profile tables (`road.kind = "profile"`, `distance_m,left_m[,right_m]`) through
//! `vdyn::model::Feature::profile_from_csv`, then the road built on it: elevations, slopes and
//! breakpoints of both tracks, and the rolling-circle envelope of tyre enveloping.
//!
//! Checked: no panic; an accepted profile is two curves on the same distances; elevations are
//! finite and held beyond the ends; the breakpoints are the samples, sorted; the envelope (over
//! at most 2 m of the profile, a 0.38 m tyre) lies on or above the profile and below its highest
//! point.
#![no_main]

use libfuzzer_sys::fuzz_target;
use vdyn::model::road::envelope::envelope_track;
use vdyn::model::{Feature, Road, Side};

/// Longest stretch of profile enveloped, m (a 1 mm grid: 2000 points).
const ENVELOPE_SPAN: f64 = 2.0;
const RADIUS: f64 = 0.38;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(feature) = Feature::profile_from_csv("fuzz.csv", text) else {
        return;
    };
    let Feature::Profile { left, right } = &feature else {
        panic!("profile_from_csv gave {feature:?}");
    };
    assert_eq!(left.x(), right.x());
    let x = left.x().to_vec();
    let (first, last) = (x[0], x[x.len() - 1]);
    let road = Road {
        feature: feature.clone(),
        start: 0.0,
        side: Side::Both,
        right_offset: 0.0,
    };
    for right_track in [false, true] {
        let curve = if right_track { right } else { left };
        let y = curve.y();
        let mut segment = 0;
        let mut queries = vec![first - 1.0, last + 1.0, f64::NEG_INFINITY, f64::INFINITY];
        queries.extend(x.windows(2).map(|w| w[0] + 0.5 * (w[1] - w[0])));
        queries.extend(&x);
        for s in queries {
            let (h, slope) = road.track(s, right_track, &mut segment);
            assert!(h.is_finite(), "elevation {h} at {s}");
            if s <= first {
                assert_eq!((h, slope), (y[0], 0.0), "not held before the start at {s}");
            }
            if s >= last {
                assert_eq!(
                    (h, slope),
                    (y[y.len() - 1], 0.0),
                    "not held after the end at {s}"
                );
            }
        }
        let b = road.track_breakpoints(right_track, f64::NEG_INFINITY, f64::INFINITY);
        assert_eq!(b, x, "the breakpoints are not the samples");
        // The envelope over the first ENVELOPE_SPAN m of the profile, and half a metre either side.
        let (from, to) = (
            first - 0.5,
            first.max(last.min(first + ENVELOPE_SPAN)) + 0.5,
        );
        if !(to - from).is_finite() || to - from <= 0.0 || to - from > ENVELOPE_SPAN + 1.5 {
            continue; // Distances so large that the 1 m margin is lost to rounding.
        }
        let Ok(env) = envelope_track(&road, right_track, from, to, RADIUS) else {
            continue;
        };
        let top = y.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let scale = 1.0 + y.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let mut segment = 0;
        for (s, he) in env.x().iter().zip(env.y()) {
            let h = road.track(*s, right_track, &mut segment).0;
            assert!(he.is_finite(), "envelope {he} at {s}");
            assert!(
                *he >= h - 1e-9 * scale,
                "envelope {he} below the road {h} at {s}"
            );
            assert!(
                *he <= top + 1e-9 * scale,
                "envelope {he} above the highest point {top} at {s}"
            );
        }
    }
});
