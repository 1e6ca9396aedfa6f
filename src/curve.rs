//! Suspension element characteristics: tabulated force curves (paper Fig. 3) or linear rates.
//!
//! A spring maps deflection (m, positive in extension) to force (N, positive in tension); a damper
//! maps velocity (m/s, positive in extension) to force. Tables are interpolated piecewise-linearly
//! (the paper's "linear interpolation considering two subsequent values"), and outside the table
//! the end segment is extended linearly.

use crate::error::Result;
use crate::table;
use std::sync::Arc;

/// Column names of a spring table.
pub const SPRING_HEADER: [&str; 2] = ["deflection_m", "force_n"];
/// Column names of a damper table.
pub const DAMPER_HEADER: [&str; 2] = ["velocity_m_s", "force_n"];
/// Column names of a travel stop table.
pub const STOP_HEADER: [&str; 2] = ["penetration_m", "force_n"];

/// Segments [`Curve::eval_from`] walks from its hint before it searches the table by bisection
/// instead: a few steps cover every query of a simulation that moves smoothly along the table.
pub const HINT_WALK: usize = 8;

#[cfg(test)]
thread_local! {
    /// Segments examined by [`Curve::eval_from`] on this thread (tests only): the cost of the
    /// look-ups as a count.
    pub(crate) static VISITS: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
}

/// Add `n` to [`VISITS`] (tests only; nothing otherwise).
#[inline(always)]
fn count_visits(_n: u64) {
    #[cfg(test)]
    VISITS.with(|v| v.set(v.get() + _n));
}

/// A validated piecewise-linear curve: at least two points, x strictly increasing, all finite.
/// Segment slopes and intercepts are precomputed so that an evaluation is one multiply-add.
/// The points are shared: a clone (a generated road's profile of 10^5 points in every copy of a
/// scenario or a model) copies three pointers, not the table.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    x: Arc<[f64]>,
    y: Arc<[f64]>,
    /// `segments[i]`: the line through points i and i+1, valid on `[lo, hi)`; the first
    /// segment reaches down to -inf and the last up to +inf (linear extension), so a search
    /// always stops inside the table.
    segments: Arc<[Segment]>,
}

/// One interpolation segment, `y = intercept + slope x` on `[lo, hi)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Segment {
    lo: f64,
    hi: f64,
    slope: f64,
    intercept: f64,
}

impl Curve {
    /// Build from points; `source_name` names the data in errors. The same rules as for a CSV
    /// table apply (at least two points, finite, x strictly increasing).
    pub fn new(source_name: &str, x: Vec<f64>, y: Vec<f64>) -> Result<Curve> {
        table::check_points(source_name, &x, &y)?;
        Ok(Curve::from_validated(x, y))
    }

    /// Parse a CSV table with the given header (see [`SPRING_HEADER`], [`DAMPER_HEADER`]).
    pub fn from_csv(source_name: &str, text: &str, header: [&str; 2]) -> Result<Curve> {
        let mut t = table::parse(source_name, text, &header, &[])?;
        let y = t.columns.pop().unwrap_or_default();
        let x = t.columns.pop().unwrap_or_default();
        Ok(Curve::from_validated(x, y))
    }

    fn from_validated(x: Vec<f64>, y: Vec<f64>) -> Curve {
        let last = x.len() - 2;
        let segments = (0..=last)
            .map(|i| {
                let slope = (y[i + 1] - y[i]) / (x[i + 1] - x[i]);
                Segment {
                    lo: if i == 0 { f64::NEG_INFINITY } else { x[i] },
                    hi: if i == last { f64::INFINITY } else { x[i + 1] },
                    slope,
                    intercept: y[i] - slope * x[i],
                }
            })
            .collect();
        Curve {
            x: x.into(),
            y: y.into(),
            segments,
        }
    }

    /// Index of the segment holding `q` (binary search).
    fn segment_of(&self, q: f64) -> usize {
        self.x[1..self.x.len() - 1].partition_point(|&xi| xi <= q)
    }

    /// The tabulated abscissae.
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// The tabulated ordinates.
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// The curve with every force multiplied by `factor` (paper Fig. 8), checked as a new table
    /// is: a large factor on a table near the limits of double precision can overflow a force or
    /// a segment's slope, which is an error ([`Error::Table`](crate::Error::Table)) rather than
    /// a curve that evaluates to infinity.
    pub fn scaled(&self, factor: f64) -> Result<Curve> {
        Curve::new(
            &format!("the table scaled by {factor}"),
            self.x.to_vec(),
            self.y.iter().map(|v| v * factor).collect(),
        )
    }

    /// Least-squares slope through the origin over the tabulated points,
    /// `sum(x y) / sum(x^2)`: the paper's "equivalent" linear coefficient.
    pub fn equivalent_rate(&self) -> f64 {
        let sxy: f64 = self.x.iter().zip(self.y.iter()).map(|(x, y)| x * y).sum();
        let sxx: f64 = self.x.iter().map(|x| x * x).sum();
        sxy / sxx
    }

    /// Indices `i` of the segments along which the curve decreases (`y[i + 1] < y[i]`), in
    /// order: none for a non-decreasing curve.
    pub fn decreasing_segments(&self) -> impl Iterator<Item = usize> + '_ {
        self.y
            .windows(2)
            .enumerate()
            .filter(|(_, w)| w[1] < w[0])
            .map(|(i, _)| i)
    }

    /// The first and last tabulated abscissae.
    pub fn range(&self) -> (f64, f64) {
        (self.x[0], self.x[self.x.len() - 1])
    }

    /// Half the sum of the slopes of the segments either side of `q`: the tangent at a
    /// breakpoint taken as the mean of the two one-sided slopes, the slope itself inside a
    /// segment (where both sides are the same segment).
    pub fn mean_slope_at(&self, q: f64) -> f64 {
        let right = self.segment_of(q);
        let left = self.x[1..self.x.len() - 1].partition_point(|&xi| xi < q);
        0.5 * (self.segments[left].slope + self.segments[right].slope)
    }

    /// True when `q` lies outside the tabulated range (evaluation extrapolates).
    #[inline]
    pub fn is_outside(&self, q: f64) -> bool {
        q < self.x[0] || q > self.x[self.x.len() - 1]
    }

    /// Evaluate at `q` by binary search.
    pub fn eval(&self, q: f64) -> f64 {
        let s = &self.segments[self.segment_of(q)];
        s.intercept + s.slope * q
    }

    /// Local slope (tangent) at `q`; at a tabulated point, the slope of the segment to its right.
    pub fn slope_at(&self, q: f64) -> f64 {
        self.segments[self.segment_of(q)].slope
    }

    /// Evaluate at `q`, starting the segment search at `*segment` and leaving there the segment
    /// used. Successive queries of a smooth simulation move at most a segment or two, so this is
    /// a couple of comparisons; a query farther than [`HINT_WALK`] segments from the hint (a
    /// hint left at the start of a long table, a jump back in time) is a binary search, so that
    /// no query costs more than O(log n) whatever the hint. `*segment` must be a valid segment
    /// index (`< number of points - 1`); 0 always is.
    #[inline(always)]
    pub fn eval_from(&self, q: f64, segment: &mut usize) -> f64 {
        let segs: &[Segment] = &self.segments;
        let mut i = (*segment).min(segs.len() - 1);
        // The end segments are unbounded, so both walks stop inside the table for any finite
        // `q`; +inf passes `q >= hi` even on the last segment (whose `hi` is +inf), so the
        // upward walk also stops there: every `q` has a segment, +-inf the end ones. A NaN
        // `q` compares false and leaves the segment as it was.
        let mut walked = 0;
        while q < segs[i].lo && walked < HINT_WALK {
            i -= 1;
            walked += 1;
        }
        while q >= segs[i].hi && i + 1 < segs.len() && walked < HINT_WALK {
            i += 1;
            walked += 1;
        }
        count_visits(walked as u64 + 1);
        if walked == HINT_WALK && !(q >= segs[i].lo && (q < segs[i].hi || i + 1 == segs.len())) {
            i = self.segment_of(q);
            count_visits(u64::from(usize::BITS - segs.len().leading_zeros()));
        }
        *segment = i;
        let s = &segs[i];
        s.intercept + s.slope * q
    }

    /// Evaluate at `q` through `cache`, a copy of the segment used last: a query inside it is
    /// two comparisons and one multiply-add that touch neither the table nor its length; any
    /// other query searches from the cached index ([`Curve::eval_from`]) and refills the cache.
    /// The value is the same as [`Curve::eval`]'s. A cache belongs to one curve: any
    /// [`SegmentCache::default`] is valid for every curve, a cache filled by another curve is not.
    #[inline(always)]
    pub fn eval_cached(&self, q: f64, cache: &mut SegmentCache) -> f64 {
        let s = &cache.segment;
        if q >= s.lo && q < s.hi {
            s.intercept + s.slope * q
        } else {
            self.refill(q, cache)
        }
    }

    #[cold]
    #[inline(never)]
    fn refill(&self, q: f64, cache: &mut SegmentCache) -> f64 {
        let v = self.eval_from(q, &mut cache.index);
        cache.segment = self.segments[cache.index];
        v
    }
}

/// The segment of a curve used last, copied, with its index (see [`Curve::eval_cached`]).
#[derive(Debug, Clone, Copy)]
pub struct SegmentCache {
    index: usize,
    segment: Segment,
}

impl Default for SegmentCache {
    /// No segment: the first query searches from the first segment.
    fn default() -> SegmentCache {
        SegmentCache {
            index: 0,
            segment: Segment {
                lo: f64::INFINITY,
                hi: f64::NEG_INFINITY,
                slope: 0.0,
                intercept: 0.0,
            },
        }
    }
}

/// A suspension element: a tabulated curve or a linear rate (N/m for springs, N s/m for dampers).
#[derive(Debug, Clone, PartialEq)]
pub enum Element {
    /// `F = rate * q`.
    Linear(f64),
    /// Piecewise-linear table.
    Table(Curve),
}

impl Element {
    /// The element with its force multiplied by `factor`; an error where a scaled table
    /// overflows ([`Curve::scaled`]) or a rate is not finite.
    pub fn scaled(&self, factor: f64) -> Result<Element> {
        match self {
            Element::Linear(k) if (k * factor).is_finite() => Ok(Element::Linear(k * factor)),
            Element::Linear(k) => Err(crate::Error::Table {
                source_name: format!("the rate {k} scaled by {factor}"),
                row: None,
                message: "is not a finite number".into(),
            }),
            Element::Table(c) => Ok(Element::Table(c.scaled(factor)?)),
        }
    }

    /// The equivalent linear rate: the rate itself, or the table's least-squares slope.
    pub fn equivalent_rate(&self) -> f64 {
        match self {
            Element::Linear(k) => *k,
            Element::Table(c) => c.equivalent_rate(),
        }
    }

    /// The element replaced by its equivalent linear rate (`model = "linear"`).
    pub fn linearised(&self) -> Element {
        Element::Linear(self.equivalent_rate())
    }

    /// Force at `q` (no segment hint; for set-up code, not the integration loop).
    pub fn force(&self, q: f64) -> f64 {
        match self {
            Element::Linear(k) => k * q,
            Element::Table(c) => c.eval(q),
        }
    }

    /// Tangent stiffness (or damping) at `q`.
    pub fn tangent(&self, q: f64) -> f64 {
        match self {
            Element::Linear(k) => *k,
            Element::Table(c) => c.slope_at(q),
        }
    }

    /// Tangent stiffness (or damping) at `q`, at a breakpoint of a table the mean of the two
    /// one-sided slopes (see [`Curve::mean_slope_at`]).
    pub fn mean_tangent(&self, q: f64) -> f64 {
        match self {
            Element::Linear(k) => *k,
            Element::Table(c) => c.mean_slope_at(q),
        }
    }

    /// Force at `q` with a segment hint (see [`Curve::eval_from`]).
    #[inline(always)]
    pub fn force_from(&self, q: f64, segment: &mut usize) -> f64 {
        match self {
            Element::Linear(k) => k * q,
            Element::Table(c) => c.eval_from(q, segment),
        }
    }

    /// Force at `q` through a segment cache (see [`Curve::eval_cached`]).
    #[inline(always)]
    pub fn force_cached(&self, q: f64, cache: &mut SegmentCache) -> f64 {
        match self {
            Element::Linear(k) => k * q,
            Element::Table(c) => c.eval_cached(q, cache),
        }
    }

    /// True when `q` is outside the table (never for a linear rate).
    #[inline]
    pub fn is_outside(&self, q: f64) -> bool {
        match self {
            Element::Linear(_) => false,
            Element::Table(c) => c.is_outside(q),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A look-up far from its hint costs O(log n) segments, not a walk from the hint (found as
    /// an adaptive run over a 200 m enveloped road that spent 94 % of its time walking the
    /// envelope from its start): the value and segment are those of the binary search.
    #[test]
    fn far_lookups_cost_a_bisection_not_a_walk() {
        let n = 100_000;
        let x: Vec<f64> = (0..n).map(|k| k as f64 * 0.01).collect();
        let y: Vec<f64> = x.iter().map(|v| (v * 3.0).sin()).collect();
        let c = Curve::new("t", x, y).unwrap();
        let visits = || VISITS.with(|v| v.get());
        for q in [999.123, 0.5, 500.0, 998.0, -1.0, f64::INFINITY, 3.0] {
            let mut seg = 0;
            if q < 400.0 {
                seg = n - 2;
            }
            let before = visits();
            let v = c.eval_from(q, &mut seg);
            let cost = visits() - before;
            // 17 = ceil(log2(1e5)) halvings after the walk.
            assert!(cost <= (HINT_WALK + 1 + 17) as u64, "{q}: {cost} segments");
            assert_eq!(seg, c.segment_of(q), "{q}");
            assert_eq!(v, c.eval(q), "{q}");
        }
        // A NaN leaves the hint where it was.
        let mut seg = 7;
        c.eval_from(f64::NAN, &mut seg);
        assert_eq!(seg, 7);
    }

    fn tri() -> Curve {
        Curve::new("t", vec![-1.0, 0.0, 2.0], vec![-3.0, 0.0, 2.0]).unwrap()
    }

    #[test]
    fn interpolates_and_extends_end_segments() {
        let c = tri();
        assert_eq!(c.eval(-0.5), -1.5);
        assert_eq!(c.eval(1.0), 1.0);
        assert_eq!(c.eval(-2.0), -6.0); // slope 3 extended
        assert_eq!(c.eval(4.0), 4.0); // slope 1 extended
        assert!(c.is_outside(-1.5) && c.is_outside(2.5) && !c.is_outside(0.3));
    }

    #[test]
    fn hinted_and_binary_search_agree_everywhere() {
        let c = tri();
        let mut seg = 0;
        for k in -400..=400 {
            let q = k as f64 * 0.01 * if k % 3 == 0 { -1.0 } else { 1.0 };
            assert_eq!(c.eval_from(q, &mut seg), c.eval(q), "q = {q}");
        }
        let mut seg = 1;
        assert_eq!(c.eval_from(-5.0, &mut seg), -15.0);
        assert_eq!(seg, 0);
    }

    #[test]
    fn cached_and_binary_search_agree_everywhere() {
        let c = tri();
        let mut cache = SegmentCache::default();
        for k in -400..=400 {
            let q = k as f64 * 0.01 * if k % 3 == 0 { -1.0 } else { 1.0 };
            assert_eq!(c.eval_cached(q, &mut cache), c.eval(q), "q = {q}");
        }
        // On a breakpoint the segment to its right is used, as by the search.
        for q in [0.0, -1.0, 2.0, 0.0] {
            assert_eq!(c.eval_cached(q, &mut cache), c.eval(q), "q = {q}");
        }
        assert!(c.eval_cached(f64::NAN, &mut cache).is_nan());
        assert_eq!(c.eval_cached(1.0, &mut cache), 1.0);
    }

    #[test]
    fn infinite_queries_take_the_end_segments() {
        let c = tri();
        for start in 0..2 {
            let mut seg = start;
            assert_eq!(c.eval_from(f64::INFINITY, &mut seg), f64::INFINITY);
            assert_eq!(seg, 1);
            assert_eq!(c.eval_from(f64::NEG_INFINITY, &mut seg), f64::NEG_INFINITY);
            assert_eq!(seg, 0);
        }
        let mut cache = SegmentCache::default();
        for q in [f64::INFINITY, 1.0, f64::NEG_INFINITY, f64::INFINITY] {
            assert_eq!(c.eval_cached(q, &mut cache), c.eval(q), "q = {q}");
        }
        assert_eq!(c.eval(f64::INFINITY), f64::INFINITY);
        assert_eq!(c.slope_at(f64::NEG_INFINITY), 3.0);
        assert!(c.eval_cached(f64::NAN, &mut cache).is_nan());
    }

    #[test]
    fn equivalent_rate_is_least_squares_through_origin() {
        // Points on y = 5x give exactly 5; sum(xy)/sum(x^2) for (1,1),(2,3): 7/5.
        let c = Curve::new("t", vec![-1.0, 0.5, 2.0], vec![-5.0, 2.5, 10.0]).unwrap();
        assert!((c.equivalent_rate() - 5.0).abs() < 1e-12);
        let c = Curve::new("t", vec![1.0, 2.0], vec![1.0, 3.0]).unwrap();
        assert!((c.equivalent_rate() - 1.4).abs() < 1e-12);
    }

    #[test]
    fn scaling_scales_forces_and_rate() {
        let c = tri().scaled(1.3).unwrap();
        assert!((c.eval(1.0) - 1.3).abs() < 1e-12);
        assert!((Element::Linear(2.0).scaled(1.5).unwrap().equivalent_rate() - 3.0).abs() < 1e-15);
    }
}
