//! Metrics of a frequency-weighted acceleration a_w(t) (ISO 2631-1 clause 6), their
//! combination over the axes of one point (clause 8.2) and the comfort scale of Annex C.

use super::weighting::{check_rate, Weighting, WeightingFilter};
use crate::error::Result;
use serde::Serialize;

/// Integration time of the running r.m.s. behind MTVV, s (ISO 2631-1 6.3.1, tau = 1 s).
pub const MTVV_TAU_S: f64 = 1.0;

/// An axis of vibration at a point of the seat surface.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Axis {
    /// Fore-and-aft translation, m/s^2.
    X,
    /// Lateral translation, m/s^2.
    Y,
    /// Vertical translation, m/s^2.
    Z,
    /// Rotation about x, rad/s^2.
    Roll,
    /// Rotation about y, rad/s^2.
    Pitch,
}

impl Axis {
    /// All axes, in the order of [`PointAxes`].
    pub const ALL: [Axis; 5] = [Axis::X, Axis::Y, Axis::Z, Axis::Roll, Axis::Pitch];

    /// The axis's name (`x`, `y`, `z`, `roll`, `pitch`).
    pub fn name(self) -> &'static str {
        match self {
            Axis::X => "x",
            Axis::Y => "y",
            Axis::Z => "z",
            Axis::Roll => "roll",
            Axis::Pitch => "pitch",
        }
    }

    /// The weighting of the axis at the seat surface (ISO 2631-1 Table 1): Wk for z, Wd for
    /// x and y, We for rotations.
    pub fn weighting(self) -> Weighting {
        match self {
            Axis::Z => Weighting::Wk,
            Axis::X | Axis::Y => Weighting::Wd,
            Axis::Roll | Axis::Pitch => Weighting::We,
        }
    }

    /// The multiplying factor k of the axis for comfort (ISO 2631-1 8.2, seated, seat
    /// surface): 1 for translations; 0.63 m/rad for roll and 0.40 m/rad for pitch.
    pub fn comfort_factor(self) -> f64 {
        match self {
            Axis::X | Axis::Y | Axis::Z => 1.0,
            Axis::Roll => 0.63,
            Axis::Pitch => 0.40,
        }
    }

    /// The multiplying factor k of the axis for health (ISO 2631-1 7.2): 1.4 for x and y,
    /// 1 for z; rotations are not counted (0).
    pub fn health_factor(self) -> f64 {
        match self {
            Axis::X | Axis::Y => 1.4,
            Axis::Z => 1.0,
            Axis::Roll | Axis::Pitch => 0.0,
        }
    }

    /// The unit of the axis's acceleration.
    pub fn unit(self) -> &'static str {
        match self {
            Axis::X | Axis::Y | Axis::Z => "m/s^2",
            Axis::Roll | Axis::Pitch => "rad/s^2",
        }
    }
}

impl std::str::FromStr for Axis {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Axis, String> {
        Axis::ALL
            .into_iter()
            .find(|a| a.name() == s)
            .ok_or_else(|| format!("unknown axis `{s}`, expected x, y, z, roll or pitch"))
    }
}

/// The metrics of one weighted signal. Accelerations in the signal's unit (m/s^2 or rad/s^2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AxisMetrics {
    /// r.m.s. of a_w over the run, `sqrt(1/T integral a_w^2 dt)` (ISO 2631-1 Eq. (1)).
    pub aw: f64,
    /// Fourth-power vibration dose value `(integral a_w^4 dt)^(1/4)`, m/s^1.75 (Eq. (10)).
    pub vdv: f64,
    /// Maximum transient vibration value: the largest 1 s running r.m.s. (Eqs. (7), (9)).
    pub mtvv: f64,
    /// Crest factor `peak / aw` (6.2.1); 0 for a signal that is zero throughout.
    pub crest: f64,
    /// Largest |a_w|.
    pub peak: f64,
    /// Duration T of the evaluated signal, s (number of samples / sample rate).
    pub duration_s: f64,
}

/// An indicator of ISO 2631-1 6.3 past which the basic (r.m.s.) method may underestimate
/// the effect of shocks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BasicMethodIndicator {
    /// `crest > 9` (6.2.1).
    Crest,
    /// `mtvv / aw > 1.5` (Eq. (11)).
    MtvvRatio,
    /// `vdv / (aw T^(1/4)) > 1.75` (Eq. (12)).
    VdvRatio,
}

impl BasicMethodIndicator {
    /// The indicators with their limits: the one table of the 6.3 check.
    pub const LIMITS: [(BasicMethodIndicator, f64); 3] = [
        (BasicMethodIndicator::Crest, 9.0),
        (BasicMethodIndicator::MtvvRatio, 1.5),
        (BasicMethodIndicator::VdvRatio, 1.75),
    ];

    /// How the indicator is written (`crest factor`, `MTVV/aw`, `VDV/(aw T^1/4)`).
    pub fn label(self) -> &'static str {
        match self {
            BasicMethodIndicator::Crest => "crest factor",
            BasicMethodIndicator::MtvvRatio => "MTVV/aw",
            BasicMethodIndicator::VdvRatio => "VDV/(aw T^1/4)",
        }
    }

    fn value(self, m: &AxisMetrics) -> f64 {
        match self {
            BasicMethodIndicator::Crest => m.crest,
            BasicMethodIndicator::MtvvRatio => m.mtvv / m.aw,
            BasicMethodIndicator::VdvRatio => m.vdv / (m.aw * m.duration_s.powf(0.25)),
        }
    }
}

/// An indicator that trips the 6.3 check, with its value and limit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BasicMethodNote {
    pub indicator: BasicMethodIndicator,
    pub value: f64,
    pub limit: f64,
}

impl std::fmt::Display for BasicMethodNote {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} = {:.3} > {}: the basic r.m.s. method may underestimate the shocks \
             (ISO 2631-1 6.3); see mtvv and vdv",
            self.indicator.label(),
            self.value,
            self.limit
        )
    }
}

impl AxisMetrics {
    /// The indicators of ISO 2631-1 6.3 that this signal trips (none for a zero signal).
    pub fn basic_method_notes(&self) -> Vec<BasicMethodNote> {
        if self.aw <= 0.0 {
            return Vec::new();
        }
        BasicMethodIndicator::LIMITS
            .into_iter()
            .map(|(indicator, limit)| BasicMethodNote {
                indicator,
                value: indicator.value(self),
                limit,
            })
            .filter(|n| n.value > n.limit)
            .collect()
    }
}

/// Streaming metrics of a signal that is already weighted, sampled at a uniform rate.
/// Allocates its 1 s window once; [`MetricsAccumulator::push`] does not allocate.
#[derive(Debug, Clone)]
pub struct MetricsAccumulator {
    dt: f64,
    n: u64,
    sum2: f64,
    sum4: f64,
    peak: f64,
    /// a_w^2 of the last `window.len()` samples (a ring; zeros before the start).
    window: Vec<f64>,
    at: usize,
    window_sum: f64,
    window_max: f64,
}

impl MetricsAccumulator {
    /// An accumulator for samples at `rate_hz` (Hz, finite and positive).
    pub fn new(rate_hz: f64) -> MetricsAccumulator {
        // The running r.m.s. of Eq. (7) with a rectangle rule: tau fs samples per window.
        let len = ((MTVV_TAU_S * rate_hz).round() as usize).max(1);
        MetricsAccumulator {
            dt: 1.0 / rate_hz,
            n: 0,
            sum2: 0.0,
            sum4: 0.0,
            peak: 0.0,
            window: vec![0.0; len],
            at: 0,
            window_sum: 0.0,
            window_max: 0.0,
        }
    }

    /// Add one weighted sample.
    #[inline]
    pub fn push(&mut self, aw: f64) {
        let sq = aw * aw;
        self.n += 1;
        self.sum2 += sq;
        self.sum4 += sq * sq;
        self.peak = self.peak.max(aw.abs());
        self.window_sum += sq - self.window[self.at];
        self.window[self.at] = sq;
        self.at += 1;
        if self.at == self.window.len() {
            self.at = 0;
            // Once per window, sum afresh so that rounding cannot pile up over a long run.
            self.window_sum = self.window.iter().sum();
        }
        self.window_max = self.window_max.max(self.window_sum);
    }

    /// The metrics of the samples pushed so far.
    pub fn metrics(&self) -> AxisMetrics {
        let duration_s = self.n as f64 * self.dt;
        let aw = if self.n == 0 {
            0.0
        } else {
            (self.sum2 / self.n as f64).sqrt()
        };
        let peak = self.peak;
        AxisMetrics {
            aw,
            // Eq. (10) with a rectangle rule.
            vdv: (self.sum4 * self.dt).powf(0.25),
            // The window holds tau fs samples, so (sum dt / tau) = sum / len; windows that
            // reach back before the start count the missing samples as zero.
            mtvv: (self.window_max / self.window.len() as f64).sqrt(),
            crest: if aw > 0.0 { peak / aw } else { 0.0 },
            peak,
            duration_s,
        }
    }
}

/// Weighting filter and metrics of one axis: push the raw acceleration sample by sample,
/// then [`AxisEvaluator::finish`].
#[derive(Debug, Clone)]
pub struct AxisEvaluator {
    filter: WeightingFilter,
    acc: MetricsAccumulator,
}

impl AxisEvaluator {
    /// An evaluator with `weighting` at the sample rate `rate_hz` (Hz, at least
    /// [`super::MIN_RATE_HZ`]; [`crate::Error::SampleRate`] otherwise).
    pub fn new(weighting: Weighting, rate_hz: f64) -> Result<AxisEvaluator> {
        check_rate(rate_hz)?;
        Ok(AxisEvaluator {
            filter: WeightingFilter::new(weighting, rate_hz)?,
            acc: MetricsAccumulator::new(rate_hz),
        })
    }

    /// The evaluator of `axis` with its weighting ([`Axis::weighting`]).
    pub fn for_axis(axis: Axis, rate_hz: f64) -> Result<AxisEvaluator> {
        AxisEvaluator::new(axis.weighting(), rate_hz)
    }

    /// Add one unweighted acceleration sample; returns the weighted value.
    #[inline]
    pub fn push(&mut self, a: f64) -> f64 {
        let aw = self.filter.push(a);
        self.acc.push(aw);
        aw
    }

    /// Add one unweighted acceleration sample to the weighting filter only, not to the
    /// metrics (a sample outside the window they are taken over); returns the weighted value.
    #[inline]
    pub fn filter_only(&mut self, a: f64) -> f64 {
        self.filter.push(a)
    }

    /// The metrics of the weighted signal so far (the evaluator can go on).
    pub fn metrics(&self) -> AxisMetrics {
        self.acc.metrics()
    }

    /// The metrics of the weighted signal.
    pub fn finish(self) -> AxisMetrics {
        self.acc.metrics()
    }
}

/// The axes evaluated at one point; absent axes count as zero.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct PointAxes {
    pub x: Option<AxisMetrics>,
    pub y: Option<AxisMetrics>,
    pub z: Option<AxisMetrics>,
    pub roll: Option<AxisMetrics>,
    pub pitch: Option<AxisMetrics>,
}

impl PointAxes {
    /// The metrics of one axis, if evaluated.
    pub fn get(&self, axis: Axis) -> Option<&AxisMetrics> {
        match axis {
            Axis::X => self.x.as_ref(),
            Axis::Y => self.y.as_ref(),
            Axis::Z => self.z.as_ref(),
            Axis::Roll => self.roll.as_ref(),
            Axis::Pitch => self.pitch.as_ref(),
        }
    }

    /// Set the metrics of one axis.
    pub fn set(&mut self, axis: Axis, metrics: AxisMetrics) {
        let slot = match axis {
            Axis::X => &mut self.x,
            Axis::Y => &mut self.y,
            Axis::Z => &mut self.z,
            Axis::Roll => &mut self.roll,
            Axis::Pitch => &mut self.pitch,
        };
        *slot = Some(metrics);
    }

    /// `sqrt(sum k^2 aw^2)` over the evaluated axes with the factor `k` of each axis.
    fn vector_sum(&self, k: fn(Axis) -> f64) -> f64 {
        Axis::ALL
            .into_iter()
            .filter_map(|a| self.get(a).map(|m| (k(a) * m.aw).powi(2)))
            .sum::<f64>()
            .sqrt()
    }
}

/// The combined values of one point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PointMetrics {
    /// Total value for comfort `sqrt(sum k^2 aw^2)` over all axes with
    /// [`Axis::comfort_factor`] (ISO 2631-1 8.2), m/s^2.
    pub av: f64,
    /// Vector sum for health `sqrt((1.4 awx)^2 + (1.4 awy)^2 + awz^2)` (ISO 2631-1 7.2), m/s^2.
    pub av_health: f64,
    /// The comfort scale's reading of `av` (Annex C).
    pub label: ComfortLabel,
}

impl PointMetrics {
    /// Combine the axes of one point.
    pub fn from_axes(axes: &PointAxes) -> PointMetrics {
        let av = axes.vector_sum(Axis::comfort_factor);
        PointMetrics {
            av,
            av_health: axes.vector_sum(Axis::health_factor),
            label: ComfortLabel::of(av),
        }
    }
}

/// The likely reactions to an overall vibration total value in public transport
/// (ISO 2631-1 Annex C.2.3). The bands overlap; a value gets the highest band it reaches.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum ComfortLabel {
    NotUncomfortable,
    ALittleUncomfortable,
    FairlyUncomfortable,
    Uncomfortable,
    VeryUncomfortable,
    ExtremelyUncomfortable,
}

impl ComfortLabel {
    /// The lower limit of each band above the first, m/s^2: the one table of the scale.
    pub const LOWER_LIMITS: [(ComfortLabel, f64); 5] = [
        (ComfortLabel::ALittleUncomfortable, 0.315),
        (ComfortLabel::FairlyUncomfortable, 0.5),
        (ComfortLabel::Uncomfortable, 0.8),
        (ComfortLabel::VeryUncomfortable, 1.25),
        (ComfortLabel::ExtremelyUncomfortable, 2.0),
    ];

    /// The highest band whose lower limit `av` (m/s^2) reaches.
    pub fn of(av: f64) -> ComfortLabel {
        ComfortLabel::LOWER_LIMITS
            .into_iter()
            .rev()
            .find(|(_, lower)| av >= *lower)
            .map(|(label, _)| label)
            .unwrap_or(ComfortLabel::NotUncomfortable)
    }

    /// The words of Annex C.
    pub fn as_str(self) -> &'static str {
        match self {
            ComfortLabel::NotUncomfortable => "not uncomfortable",
            ComfortLabel::ALittleUncomfortable => "a little uncomfortable",
            ComfortLabel::FairlyUncomfortable => "fairly uncomfortable",
            ComfortLabel::Uncomfortable => "uncomfortable",
            ComfortLabel::VeryUncomfortable => "very uncomfortable",
            ComfortLabel::ExtremelyUncomfortable => "extremely uncomfortable",
        }
    }
}

impl std::fmt::Display for ComfortLabel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl Serialize for ComfortLabel {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_zero_signal_has_zero_metrics_and_no_notes() {
        let mut acc = MetricsAccumulator::new(1000.0);
        for _ in 0..3000 {
            acc.push(0.0);
        }
        let m = acc.metrics();
        assert_eq!(
            (m.aw, m.vdv, m.mtvv, m.crest, m.peak),
            (0.0, 0.0, 0.0, 0.0, 0.0)
        );
        assert!((m.duration_s - 3.0).abs() < 1e-12);
        assert!(m.basic_method_notes().is_empty());
    }

    #[test]
    fn the_running_window_forgets_what_lies_a_second_back() {
        // 2 s of 3 m/s^2, then 5 s of 1 m/s^2: the last window holds 1 only, the largest 3.
        let mut acc = MetricsAccumulator::new(1000.0);
        for k in 0..7000 {
            acc.push(if k < 2000 { 3.0 } else { 1.0 });
        }
        assert!((acc.window_sum / 1000.0 - 1.0).abs() < 1e-12);
        assert!((acc.metrics().mtvv - 3.0).abs() < 1e-12);
    }

    #[test]
    fn axes_parse_by_name() {
        for a in Axis::ALL {
            assert_eq!(a.name().parse::<Axis>(), Ok(a));
        }
        assert!("w".parse::<Axis>().unwrap_err().contains("roll"));
    }
}
