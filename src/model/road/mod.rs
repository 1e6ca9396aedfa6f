//! Road inputs: the elevation `h(s)` of a wheel track as a function of the distance `s` along the
//! road, and the wheel inputs `z_i(t)` of paper Fig. 4.
//!
//! The front wheels see `h(v t)`, the rear wheels `h(v t - (a1 + a2))` (the paper's wheelbase
//! delay). The input rate is `v h'(s)`, with `h'` computed analytically.

pub mod envelope;
mod profile;

pub(crate) use profile::smooth_at as smooth_profile_at;

use crate::curve::Curve;
use crate::named::named_enum;
use std::f64::consts::PI;
use std::sync::Arc;

named_enum! {
    /// Which wheel track carries the feature (`road.side`).
    pub enum Side: "road side" {
        /// Both tracks (left and right wheels).
        Both = "both",
        /// Left wheels (1, 2) only.
        Left = "left",
        /// Right wheels (3, 4) only.
        Right = "right",
    }
}

/// The shape of a road feature, starting at `s = 0` (the [`Road`] shifts it by `start`).
#[derive(Debug, Clone, PartialEq)]
pub enum Feature {
    /// A flat road: `h = 0`.
    Flat,
    /// Haversine bump: `h = H/2 (1 - cos(2 pi s / L))` on `[0, L]`.
    SpeedBump { length: f64, height: f64 },
    /// Haversine hole: `h = -D/2 (1 - cos(2 pi s / L))` on `[0, L]`.
    Hole { length: f64, depth: f64 },
    /// Stones of width `w` separated by haversine grooves of width `gap` and depth `depth`,
    /// over `[0, length]` (length may be infinite).
    Cobblestone {
        stone_width: f64,
        gap: f64,
        depth: f64,
        length: f64,
    },
    /// `h = A sin(2 pi s / lambda)` over `cycles` wavelengths (may be infinite).
    Sine {
        amplitude: f64,
        wavelength: f64,
        cycles: f64,
    },
    /// Measured elevation: left and right tracks, linear interpolation, end values held.
    /// Shared, not copied, by the clones of a road (a sweep's cases, a model and its scenario):
    /// a generated road holds a million points.
    Profile { left: Arc<Curve>, right: Arc<Curve> },
}

/// A road: a feature placed at `start` on the chosen side, the right track optionally shifted.
#[derive(Debug, Clone, PartialEq)]
pub struct Road {
    /// The feature's shape.
    pub feature: Feature,
    /// Distance (m) the front axle travels before the feature begins.
    pub start: f64,
    /// Which track sees the feature.
    pub side: Side,
    /// The right track sees `h(s - right_offset)`, m.
    pub right_offset: f64,
}

/// Haversine `-D/2 (1 - cos(2 pi s/L))` and its derivative on `[0, L]`, zero outside.
#[inline]
fn haversine(s: f64, length: f64, amplitude: f64) -> (f64, f64) {
    if !(0.0..=length).contains(&s) {
        return (0.0, 0.0);
    }
    let w = 2.0 * PI / length;
    let (sin, cos) = (w * s).sin_cos();
    (amplitude / 2.0 * (1.0 - cos), amplitude / 2.0 * w * sin)
}

/// Column names of a road profile table: distance, left track elevation...
pub const PROFILE_HEADER: [&str; 2] = ["distance_m", "left_m"];
/// ...and the optional right track elevation (the left one when absent).
pub const PROFILE_OPTIONAL: [&str; 1] = ["right_m"];

impl Feature {
    /// Parse a road profile CSV (`distance_m,left_m[,right_m]`, see [`PROFILE_HEADER`]) into a
    /// [`Feature::Profile`]; `source_name` names it in errors. The rules of a curve table apply.
    pub fn profile_from_csv(source_name: &str, text: &str) -> crate::error::Result<Feature> {
        let t = crate::table::parse(source_name, text, &PROFILE_HEADER, &PROFILE_OPTIONAL)?;
        let x = &t.columns[0];
        let left = Arc::new(Curve::new(source_name, x.clone(), t.columns[1].clone())?);
        let right = match t.columns.get(2) {
            Some(r) => Arc::new(Curve::new(source_name, x.clone(), r.clone())?),
            None => left.clone(),
        };
        Ok(Feature::Profile { left, right })
    }
}

impl Feature {
    /// Elevation (m) and slope dh/ds of the left (`right == false`) or right track at local
    /// distance `s` from the feature's start. `segment` is a look-up hint for profiles.
    #[inline]
    pub fn eval(&self, s: f64, right: bool, segment: &mut usize) -> (f64, f64) {
        match self {
            Feature::Flat => (0.0, 0.0),
            Feature::SpeedBump { length, height } => haversine(s, *length, *height),
            Feature::Hole { length, depth } => haversine(s, *length, -*depth),
            Feature::Cobblestone {
                stone_width,
                gap,
                depth,
                length,
            } => {
                if !(0.0..=*length).contains(&s) {
                    return (0.0, 0.0);
                }
                let sigma = s % (stone_width + gap);
                if sigma < *stone_width {
                    (0.0, 0.0)
                } else {
                    haversine(sigma - stone_width, *gap, -*depth)
                }
            }
            Feature::Sine {
                amplitude,
                wavelength,
                cycles,
            } => {
                if s < 0.0 || s > cycles * wavelength {
                    return (0.0, 0.0);
                }
                let w = 2.0 * PI / wavelength;
                let (sin, cos) = (w * s).sin_cos();
                (amplitude * sin, amplitude * w * cos)
            }
            Feature::Profile { left, right: r } => {
                profile::at(if right { r } else { left }, s, segment)
            }
        }
    }

    /// The local distances `[lo, hi]` outside which the feature is flat: [`Feature::eval`]
    /// gives exactly `(0, 0)` below `lo` and above `hi` (an empty range for a flat road). A
    /// profile, which holds its end values, has none: `(-inf, inf)`.
    pub fn support(&self) -> (f64, f64) {
        match self {
            Feature::Flat => (f64::INFINITY, f64::NEG_INFINITY),
            Feature::SpeedBump { length, .. }
            | Feature::Hole { length, .. }
            | Feature::Cobblestone { length, .. } => (0.0, *length),
            Feature::Sine {
                wavelength, cycles, ..
            } => (0.0, cycles * wavelength),
            Feature::Profile { .. } => (f64::NEG_INFINITY, f64::INFINITY),
        }
    }

    /// The local distances `[lo, hi]` the feature covers: its [`Feature::support`], and for a
    /// profile (which holds its end values beyond its samples) its first and last sample of
    /// track `right`. Empty (`lo > hi`) for a flat road; `hi` may be infinite.
    pub fn extent(&self, right: bool) -> (f64, f64) {
        match self {
            Feature::Profile { left, right: r } => {
                let x = if right { r.x() } else { left.x() };
                (x[0], x[x.len() - 1])
            }
            _ => self.support(),
        }
    }

    /// Local distances (from the feature's start, up to `up_to`) where the elevation of the
    /// left (`right == false`) or right track has a kink, a step, or starts or ends: both ends of
    /// a bump, hole or sine span, every groove edge of a cobblestone road, every sample of a
    /// profile. Sorted ascending, duplicates removed. Between two breakpoints the elevation is
    /// smooth. A cobblestone road of infinite length with an infinite `up_to` returns its start
    /// only: its edges cannot all be listed.
    pub fn breakpoints(&self, right: bool, up_to: f64) -> Vec<f64> {
        self.breakpoints_within(right, f64::NEG_INFINITY, up_to)
    }

    /// An upper bound of the number of [`Feature::breakpoints`] within `[lo, hi]` (local
    /// distances), found without listing them: a cobblestone road's grow with the range (two
    /// edges a period), without bound as its stones get narrower.
    pub fn breakpoint_bound(&self, lo: f64, hi: f64) -> f64 {
        match self {
            Feature::Cobblestone {
                stone_width,
                gap,
                length,
                ..
            } => {
                let period = stone_width + gap;
                let (lo, hi) = (lo.max(0.0), hi.min(*length));
                if !(period > 0.0 && period.is_finite() && hi.is_finite() && lo <= hi) {
                    return 2.0;
                }
                2.0 * ((hi / period).floor() - (lo / period).floor() + 1.0) + 2.0
            }
            Feature::Profile { left, .. } => left.x().len() as f64,
            _ => 2.0,
        }
    }

    /// The [`Feature::breakpoints`] within `[lo, hi]` (local distances).
    fn breakpoints_within(&self, right: bool, lo: f64, hi: f64) -> Vec<f64> {
        let span =
            |end: f64| -> Vec<f64> { [0.0, end].into_iter().filter(|b| b.is_finite()).collect() };
        let mut out = match self {
            Feature::Flat => Vec::new(),
            Feature::SpeedBump { length, .. } | Feature::Hole { length, .. } => span(*length),
            Feature::Sine {
                wavelength, cycles, ..
            } => span(cycles * wavelength),
            Feature::Cobblestone {
                stone_width,
                gap,
                length,
                ..
            } => cobblestone_edges(*stone_width, *gap, *length, lo, hi),
            Feature::Profile { left, right: r } => (if right { r } else { left }).x().to_vec(),
        };
        out.retain(|b| (lo..=hi).contains(b));
        out.sort_by(f64::total_cmp);
        out.dedup();
        out
    }
}

/// Stone and groove edges of a cobblestone road within `[lo, hi]`: the start, `k p + w` (a
/// groove begins) and `(k + 1) p` (the next stone begins) with period `p = w + gap`, and the end
/// when finite. Nothing periodic is listed when the bound is infinite or the period not positive.
fn cobblestone_edges(stone_width: f64, gap: f64, length: f64, lo: f64, hi: f64) -> Vec<f64> {
    let mut out = vec![0.0];
    if length.is_finite() {
        out.push(length);
    }
    let period = stone_width + gap;
    let lo = lo.max(0.0);
    let hi = hi.min(length);
    if !(period > 0.0 && period.is_finite() && hi.is_finite() && lo <= hi) {
        return out;
    }
    // Periods k with k p <= hi and (k + 1) p >= lo. The float-to-integer casts saturate.
    let first = (lo / period).floor().max(0.0) as u64;
    let last = (hi / period).floor() as u64;
    for k in first..=last {
        let start = k as f64 * period;
        out.extend(
            [start + stone_width, start + period]
                .into_iter()
                .filter(|e| (lo..=hi).contains(e)),
        );
    }
    out
}

/// Road distance of the rear axle when the front axle is at `s_front`: the rear wheels see the
/// road `wheelbase` metres later (paper Fig. 4).
#[inline(always)]
pub fn rear_distance(s_front: f64, wheelbase: f64) -> f64 {
    s_front - wheelbase
}

/// Time (s) by which the rear wheels follow the front ones over the same road point, at `speed`
/// (m/s); `None` at standstill, where the rear never reaches the front's road.
pub fn wheelbase_delay(wheelbase: f64, speed: f64) -> Option<f64> {
    (speed > 0.0).then(|| wheelbase / speed)
}

impl Road {
    /// A flat road.
    pub fn flat() -> Road {
        Road {
            feature: Feature::Flat,
            start: 0.0,
            side: Side::Both,
            right_offset: 0.0,
        }
    }

    /// The tracks that carry the feature (`false` left, `true` right), as `road.side` says.
    fn active_tracks(&self) -> &'static [bool] {
        match self.side {
            Side::Both => &[false, true],
            Side::Left => &[false],
            Side::Right => &[true],
        }
    }

    /// Road distances `[from, to]` (of the front axle's travel, m) over which track `right`
    /// carries the feature ([`Feature::extent`] placed at `start`, the right track shifted by
    /// `right_offset`).
    fn track_extent(&self, right: bool) -> (f64, f64) {
        let (lo, hi) = self.feature.extent(right);
        let shift = self.start + if right { self.right_offset } else { 0.0 };
        (lo + shift, hi + shift)
    }

    /// Road distance (m) where the last road feature ends on any track that carries it: a
    /// wheel past it is on flat road for good. `None` for a flat road; infinite for a feature
    /// that never ends.
    pub fn feature_end(&self) -> Option<f64> {
        let (lo, hi) = self.feature.extent(false);
        if lo > hi {
            return None;
        }
        let ends = self.active_tracks().iter().map(|&r| self.track_extent(r).1);
        Some(ends.fold(f64::NEG_INFINITY, f64::max))
    }

    /// Road distances `[from, to]` (m) on which every track that carries the feature is on
    /// it, `trim` metres (>= 0) cut off at each end of each track's extent. `None` for a flat
    /// road; `from >= to` when nothing is left; `to` may be infinite.
    pub fn common_section(&self, trim: f64) -> Option<(f64, f64)> {
        let (lo, hi) = self.feature.extent(false);
        if lo > hi {
            return None;
        }
        let mut section = (f64::NEG_INFINITY, f64::INFINITY);
        for &r in self.active_tracks() {
            let (a, b) = self.track_extent(r);
            section = (section.0.max(a + trim), section.1.min(b - trim));
        }
        Some(section)
    }

    /// Elevation and slope of one track at road distance `s`.
    #[inline]
    pub fn track(&self, s: f64, right: bool, segment: &mut usize) -> (f64, f64) {
        self.track_within(s, right, segment, self.feature.support())
    }

    /// [`Road::track`] given the feature's [`Feature::support`]: outside it the flat road is
    /// returned without evaluating the feature.
    #[inline(always)]
    fn track_within(
        &self,
        s: f64,
        right: bool,
        segment: &mut usize,
        (lo, hi): (f64, f64),
    ) -> (f64, f64) {
        let on = match self.side {
            Side::Both => true,
            Side::Left => !right,
            Side::Right => right,
        };
        if !on {
            return (0.0, 0.0);
        }
        let local = if right {
            s - self.start - self.right_offset
        } else {
            s - self.start
        };
        if local < lo || local > hi {
            return (0.0, 0.0);
        }
        self.feature.eval(local, right, segment)
    }

    /// Breakpoints of one track in road distance within `[from, to]`, sorted (see
    /// [`Feature::breakpoints`]): the feature's shifted by `start` (and `right_offset` on the
    /// right track); none on a track the feature is not on.
    pub fn track_breakpoints(&self, right: bool, from: f64, to: f64) -> Vec<f64> {
        let on = match self.side {
            Side::Both => true,
            Side::Left => !right,
            Side::Right => right,
        };
        if !on {
            return Vec::new();
        }
        let offset = if right {
            self.start + self.right_offset
        } else {
            self.start
        };
        let mut out: Vec<f64> = self
            .feature
            .breakpoints_within(right, from - offset, to - offset)
            .into_iter()
            .map(|b| b + offset)
            .filter(|b| (from..=to).contains(b))
            .collect();
        out.sort_by(f64::total_cmp);
        out.dedup();
        out
    }

    /// An upper bound of the number of [`Road::track_breakpoints`] within `[from, to]`, found
    /// without listing them (see [`Feature::breakpoint_bound`]).
    pub fn track_breakpoint_bound(&self, right: bool, from: f64, to: f64) -> f64 {
        let on = match self.side {
            Side::Both => true,
            Side::Left => !right,
            Side::Right => right,
        };
        if !on {
            return 0.0;
        }
        let offset = if right {
            self.start + self.right_offset
        } else {
            self.start
        };
        self.feature.breakpoint_bound(from - offset, to - offset)
    }

    /// Wheel inputs at time `t`: elevations `z` (m) and rates `zdot` (m/s) of wheels
    /// 1 FL, 2 RL, 3 FR, 4 RR, for speed `v` (m/s) and wheelbase `wheelbase` (m).
    #[inline]
    pub fn inputs(
        &self,
        t: f64,
        v: f64,
        wheelbase: f64,
        segments: &mut [usize; 4],
    ) -> ([f64; 4], [f64; 4]) {
        self.inputs_within(t, v, wheelbase, segments, self.feature.support())
    }

    /// [`Road::inputs`] given the feature's [`Feature::support`] (computed once by the caller).
    #[inline(always)]
    pub fn inputs_within(
        &self,
        t: f64,
        v: f64,
        wheelbase: f64,
        segments: &mut [usize; 4],
        support: (f64, f64),
    ) -> ([f64; 4], [f64; 4]) {
        let s_front = v * t;
        let s_rear = rear_distance(s_front, wheelbase);
        let [g0, g1, g2, g3] = segments;
        let (z1, d1) = self.track_within(s_front, false, g0, support);
        let (z2, d2) = self.track_within(s_rear, false, g1, support);
        let (z3, d3) = self.track_within(s_front, true, g2, support);
        let (z4, d4) = self.track_within(s_rear, true, g3, support);
        ([z1, z2, z3, z4], [v * d1, v * d2, v * d3, v * d4])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A profile without `right_m` has its left track on both sides; the table rules apply.
    #[test]
    fn profiles_parse_from_text() {
        let one = Feature::profile_from_csv("p.csv", "distance_m,left_m\n0,0\n1,0.1\n").unwrap();
        let Feature::Profile { left, right } = &one else {
            panic!("{one:?}")
        };
        assert_eq!(left, right);
        let two = "distance_m,left_m,right_m\n0,0,0\n1,0.1,-0.1\n";
        let Feature::Profile { right, .. } = Feature::profile_from_csv("p.csv", two).unwrap()
        else {
            panic!()
        };
        assert_eq!(right.y(), [0.0, -0.1]);
        for bad in [
            "distance_m,left_m\n0,0\n",
            "distance_m,right_m\n0,0\n1,1\n",
            "x",
        ] {
            assert!(Feature::profile_from_csv("p.csv", bad).is_err(), "{bad}");
        }
    }

    /// The bound holds without listing, and counts the edges of stones too narrow to list
    /// (found by fuzzing: 1e-9 m stones made an adaptive run list billions of edges).
    #[test]
    fn breakpoint_bound_covers_the_list_without_listing() {
        let cob = Feature::Cobblestone {
            stone_width: 0.1,
            gap: 0.01,
            depth: 0.01,
            length: 5.0,
        };
        for (lo, hi) in [
            (0.0, 0.5),
            (-1.0, 10.0),
            (0.3, 0.31),
            (2.0, 1.0),
            (4.0, 1e300),
        ] {
            let listed = cob.breakpoints_within(false, lo, hi).len() as f64;
            assert!(listed <= cob.breakpoint_bound(lo, hi), "[{lo}, {hi}]");
        }
        let fine = Feature::Cobblestone {
            stone_width: 1e-12,
            gap: 1e-12,
            depth: 0.01,
            length: f64::INFINITY,
        };
        assert!(fine.breakpoint_bound(0.0, 1e3) > 9e14);
        assert_eq!(fine.breakpoint_bound(0.0, f64::INFINITY), 2.0);
        let road = Road {
            feature: fine,
            start: 2.0,
            side: Side::Right,
            right_offset: 0.0,
        };
        assert_eq!(road.track_breakpoint_bound(false, 0.0, 1e3), 0.0);
        assert!(road.track_breakpoint_bound(true, 0.0, 1e3) > 9e14);
    }

    fn slope_matches_derivative(f: &Feature, s_values: &[f64]) {
        let mut seg = 0;
        for &s in s_values {
            let h = 1e-7;
            let (_, d) = f.eval(s, false, &mut seg);
            let fd =
                (f.eval(s + h, false, &mut seg).0 - f.eval(s - h, false, &mut seg).0) / (2.0 * h);
            assert!(
                (d - fd).abs() < 1e-6 * (1.0 + d.abs()),
                "{f:?} at {s}: {d} vs {fd}"
            );
        }
    }

    #[test]
    fn features_are_flat_outside_their_support() {
        let profile = Curve::new("p", vec![0.0, 1.0], vec![0.1, 0.2]).unwrap();
        let features = [
            Feature::Flat,
            Feature::SpeedBump {
                length: 1.5,
                height: 0.2,
            },
            Feature::Hole {
                length: 1.0,
                depth: 0.15,
            },
            Feature::Cobblestone {
                stone_width: 0.1,
                gap: 0.01,
                depth: 0.01,
                length: 3.0,
            },
            Feature::Sine {
                amplitude: 0.01,
                wavelength: 2.0,
                cycles: 1.5,
            },
            Feature::Profile {
                left: profile.clone().into(),
                right: profile.into(),
            },
        ];
        let mut seg = 0;
        for f in &features {
            let (lo, hi) = f.support();
            for k in -300..=600 {
                let s = f64::from(k) * 0.01;
                if s < lo || s > hi {
                    assert_eq!(f.eval(s, false, &mut seg), (0.0, 0.0), "{f:?} at {s}");
                }
            }
        }
    }

    #[test]
    fn shapes_match_their_formulas() {
        let mut seg = 0;
        let bump = Feature::SpeedBump {
            length: 1.5,
            height: 0.2,
        };
        assert!((bump.eval(0.75, false, &mut seg).0 - 0.2).abs() < 1e-15);
        assert_eq!(bump.eval(-0.1, false, &mut seg), (0.0, 0.0));
        assert_eq!(bump.eval(1.6, false, &mut seg), (0.0, 0.0));
        let hole = Feature::Hole {
            length: 1.0,
            depth: 0.15,
        };
        assert!((hole.eval(0.5, false, &mut seg).0 + 0.15).abs() < 1e-15);
        let cob = Feature::Cobblestone {
            stone_width: 0.1,
            gap: 0.01,
            depth: 0.01,
            length: f64::INFINITY,
        };
        assert_eq!(cob.eval(0.05, false, &mut seg).0, 0.0);
        // middle of the third groove: 2 * 0.11 + 0.105
        assert!((cob.eval(0.325, false, &mut seg).0 + 0.01).abs() < 1e-12);
        let sine = Feature::Sine {
            amplitude: 0.01,
            wavelength: 2.0,
            cycles: 3.0,
        };
        assert!((sine.eval(0.5, false, &mut seg).0 - 0.01).abs() < 1e-15);
        assert_eq!(sine.eval(6.5, false, &mut seg), (0.0, 0.0));
        slope_matches_derivative(&bump, &[0.1, 0.6, 1.2]);
        slope_matches_derivative(&hole, &[0.1, 0.6, 0.9]);
        slope_matches_derivative(&cob, &[0.102, 0.105, 0.2171]);
        slope_matches_derivative(&sine, &[0.1, 1.3, 5.9]);
    }

    #[test]
    fn profile_interpolates_and_holds_ends() {
        let left = Curve::new("p", vec![0.0, 1.0, 3.0], vec![0.0, 0.1, -0.1]).unwrap();
        let f = Feature::Profile {
            left: left.clone().into(),
            right: left.into(),
        };
        let mut seg = 0;
        assert_eq!(f.eval(-1.0, false, &mut seg), (0.0, 0.0));
        assert!((f.eval(2.0, false, &mut seg).0 - 0.0).abs() < 1e-15);
        assert!((f.eval(2.0, true, &mut seg).1 + 0.1).abs() < 1e-15);
        assert_eq!(f.eval(9.0, false, &mut seg), (-0.1, 0.0));
    }

    #[test]
    fn wheelbase_delay_side_and_offset() {
        let road = Road {
            feature: Feature::Hole {
                length: 1.0,
                depth: 0.1,
            },
            start: 2.0,
            side: Side::Right,
            right_offset: 0.0,
        };
        let mut segs = [0; 4];
        let v = 10.0;
        // front axle at 2.5 m: front right at the bottom of the hole, left untouched.
        let (z, _) = road.inputs(0.25, v, 3.9, &mut segs);
        assert_eq!(z[0], 0.0);
        assert!((z[2] + 0.1).abs() < 1e-15);
        assert_eq!(z[3], 0.0);
        // 3.9 m later the rear right is there.
        let (z, zd) = road.inputs(0.25 + 0.39, v, 3.9, &mut segs);
        assert!((z[3] + 0.1).abs() < 1e-12 && z[1] == 0.0);
        assert!(zd[3].abs() < 1e-9);
        let shifted = Road {
            right_offset: 0.5,
            side: Side::Both,
            ..road
        };
        let (z, _) = shifted.inputs(0.25, v, 3.9, &mut segs);
        assert!((z[0] + 0.1).abs() < 1e-15, "left at the bottom: {z:?}");
        assert!(z[2].abs() < 1e-15, "right only entering: {z:?}");
    }

    #[test]
    fn breakpoints_of_each_feature() {
        assert!(Feature::Flat.breakpoints(false, 100.0).is_empty());
        let bump = Feature::SpeedBump {
            length: 1.5,
            height: 0.2,
        };
        assert_eq!(bump.breakpoints(false, 10.0), vec![0.0, 1.5]);
        assert_eq!(bump.breakpoints(false, 1.0), vec![0.0]);
        let hole = Feature::Hole {
            length: 0.8,
            depth: 0.1,
        };
        assert_eq!(hole.breakpoints(true, 10.0), vec![0.0, 0.8]);
        let sine = Feature::Sine {
            amplitude: 0.01,
            wavelength: 2.0,
            cycles: 2.5,
        };
        assert_eq!(sine.breakpoints(false, 10.0), vec![0.0, 5.0]);
        let endless = Feature::Sine {
            amplitude: 0.01,
            wavelength: 2.0,
            cycles: f64::INFINITY,
        };
        assert_eq!(endless.breakpoints(false, 1e9), vec![0.0]);
        // Stones 0.1 m, grooves 0.02 m: grooves on [0.1, 0.12], [0.22, 0.24], ...
        let cob = Feature::Cobblestone {
            stone_width: 0.1,
            gap: 0.02,
            depth: 0.01,
            length: f64::INFINITY,
        };
        let b = cob.breakpoints(false, 0.5);
        let expected = [0.0, 0.1, 0.12, 0.22, 0.24, 0.34, 0.36, 0.46, 0.48];
        assert_eq!(b.len(), expected.len(), "{b:?}");
        for (got, want) in b.iter().zip(expected) {
            assert!((got - want).abs() < 1e-12, "{b:?}");
        }
        // Each listed edge is where the elevation leaves or returns to the stone level.
        let mut seg = 0;
        for &e in &b[1..] {
            let inside = if expected
                .iter()
                .position(|&x| (x - e).abs() < 1e-12)
                .unwrap()
                % 2
                == 1
            {
                e + 1e-4
            } else {
                e - 1e-4
            };
            assert!(
                cob.eval(inside, false, &mut seg).0 < 0.0,
                "groove beside {e}"
            );
        }
        let short = Feature::Cobblestone {
            stone_width: 0.1,
            gap: 0.02,
            depth: 0.01,
            length: 0.23,
        };
        let b = short.breakpoints(false, 10.0);
        assert_eq!(b.len(), 5, "{b:?}");
        assert!((b[3] - 0.22).abs() < 1e-12 && b[4] == 0.23, "{b:?}");
        assert_eq!(cob.breakpoints(false, f64::INFINITY), vec![0.0]);
        let left = Curve::new("p", vec![-1.0, 0.5, 2.0], vec![0.0, 0.1, 0.0]).unwrap();
        let right = Curve::new("p", vec![0.0, 3.0], vec![0.0, 0.1]).unwrap();
        let profile = Feature::Profile {
            left: left.into(),
            right: right.into(),
        };
        assert_eq!(profile.breakpoints(false, 1.0), vec![-1.0, 0.5]);
        assert_eq!(profile.breakpoints(true, 5.0), vec![0.0, 3.0]);
    }

    #[test]
    fn track_breakpoints_shift_and_select() {
        let road = Road {
            feature: Feature::SpeedBump {
                length: 1.0,
                height: 0.1,
            },
            start: 2.0,
            side: Side::Left,
            right_offset: 0.5,
        };
        assert_eq!(road.track_breakpoints(false, 0.0, 10.0), vec![2.0, 3.0]);
        assert_eq!(road.track_breakpoints(false, 2.5, 10.0), vec![3.0]);
        assert!(road.track_breakpoints(true, 0.0, 10.0).is_empty());
        let both = Road {
            side: Side::Both,
            ..road.clone()
        };
        assert_eq!(both.track_breakpoints(true, 0.0, 10.0), vec![2.5, 3.5]);
        let right = Road {
            side: Side::Right,
            ..road
        };
        assert!(right.track_breakpoints(false, 0.0, 10.0).is_empty());
        assert_eq!(right.track_breakpoints(true, 0.0, 3.0), vec![2.5]);
        // A cobblestone road far down the road: only the edges within the range, computed
        // without listing those before it.
        let cob = Road {
            feature: Feature::Cobblestone {
                stone_width: 0.1,
                gap: 0.02,
                depth: 0.01,
                length: f64::INFINITY,
            },
            start: 1.0,
            side: Side::Both,
            right_offset: 0.0,
        };
        let b = cob.track_breakpoints(false, 1.0e6, 1.0e6 + 0.24);
        assert!(b.len() == 4 || b.len() == 5, "{b:?}");
        assert!(b.windows(2).all(|w| w[0] < w[1]));
        assert!(b.iter().all(|&x| (1.0e6..=1.0e6 + 0.24).contains(&x)));
        let mut seg = 0;
        for &e in &b {
            // At every edge, one side is stone (h = 0) and the other groove (h < 0).
            let l = cob.track(e - 1e-5, false, &mut seg).0;
            let r = cob.track(e + 1e-5, false, &mut seg).0;
            assert!((l == 0.0) != (r == 0.0), "edge {e}: {l} {r}");
        }
    }
}
