//! Whole-body vibration of a seated person by ISO 2631-1:1997: frequency weighting of an
//! acceleration signal, its metrics (r.m.s., VDV, MTVV, crest factor, peak), the combination
//! of the axes of one point, and the comfort scale of Annex C.
//!
//! A simulation observer makes one [`AxisEvaluator`] per axis of a seat point at the output
//! rate (at least [`MIN_RATE_HZ`]), pushes each acceleration sample, and combines the finished
//! [`AxisMetrics`] with [`PointMetrics::from_axes`]:
//!
//! ```
//! use vdyn::comfort::{Axis, AxisEvaluator, PointAxes, PointMetrics};
//!
//! let fs = 1000.0;
//! let mut z = AxisEvaluator::for_axis(Axis::Z, fs).unwrap();
//! for k in 0..20_000 {
//!     let t = k as f64 / fs;
//!     z.push((2.0 * std::f64::consts::PI * 4.0 * t).sin()); // 1 m/s^2 at 4 Hz
//! }
//! let z = z.finish();
//! // Wk(4 Hz) = 0.967: the r.m.s. of the weighted sine is 0.967 / sqrt 2.
//! assert!((z.aw / (0.967 / 2f64.sqrt()) - 1.0).abs() < 0.01);
//! let point = PointMetrics::from_axes(&PointAxes { z: Some(z), ..Default::default() });
//! assert_eq!(point.label.as_str(), "fairly uncomfortable");
//! ```

mod metrics;
mod signal;
mod weighting;

pub use metrics::{
    Axis, AxisEvaluator, AxisMetrics, BasicMethodIndicator, BasicMethodNote, ComfortLabel,
    MetricsAccumulator, PointAxes, PointMetrics, MTVV_TAU_S,
};
pub use signal::{
    axis_of_column, CsvEvaluation, CsvSignal, Resampling, MIN_DURATION_S, STEP_TOLERANCE,
    TIME_COLUMN,
};
// The seat figures and the in-memory evaluation (`crate::api::comfort`) resample a signal the
// way `vdyn comfort` resamples a file, within the bounds it keeps.
pub(crate) use signal::{Resampler, MAX_ACCELERATION, MAX_RATE_HZ, MAX_UPSAMPLING};
pub use weighting::{
    analog_magnitude, check_rate, Params, Weighting, WeightingFilter, MIN_RATE_HZ,
};
