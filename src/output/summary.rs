//! Run summaries: per-DOF extremes, amplitude and RMS over every integration step, peak
//! platform acceleration, force extremes per wheel, and table extrapolation counts.

use crate::error::{Error, Result};
use crate::integrate::Observer;
use crate::model::{CornerRecord, State, DOF, DOF_NAMES};
use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};

/// A state component whose magnitude reaches this is taken as divergence.
pub const DIVERGENCE_BOUND: f64 = 1e6;

/// Wheel names in corner order.
pub const WHEEL_NAMES: [&str; 4] = ["front_left", "rear_left", "front_right", "rear_right"];

/// Column names of the per-DOF table (`summary.csv` after the `dof` column, and the sweep's
/// per-DOF columns); [`DofStats::values`] returns values in this order.
pub const DOF_STAT_COLUMNS: [&str; 8] = [
    "initial",
    "min",
    "max",
    "peak_to_peak",
    "amplitude",
    "rms",
    "t_min",
    "t_max",
];

/// Statistics of one DOF over a run (m or rad; times in s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct DofStats {
    /// Value at t = 0.
    pub initial: f64,
    /// Minimum.
    pub min: f64,
    /// Maximum.
    pub max: f64,
    /// `max - min`.
    pub peak_to_peak: f64,
    /// `max |x - initial|`.
    pub amplitude: f64,
    /// RMS of `x - initial`.
    pub rms: f64,
    /// Time of the minimum.
    pub t_min: f64,
    /// Time of the maximum.
    pub t_max: f64,
}

impl DofStats {
    /// Values in [`DOF_STAT_COLUMNS`] order.
    pub fn values(&self) -> [f64; 8] {
        [
            self.initial,
            self.min,
            self.max,
            self.peak_to_peak,
            self.amplitude,
            self.rms,
            self.t_min,
            self.t_max,
        ]
    }
}

/// The seven DOFs' statistics, serialised as a map keyed by DOF name in DOF order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dofs(pub [DofStats; DOF]);

impl Serialize for Dofs {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(DOF))?;
        for (name, st) in DOF_NAMES.iter().zip(&self.0) {
            m.serialize_entry(name, st)?;
        }
        m.end()
    }
}

/// A value and when it occurred.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Peak {
    /// The value.
    pub value: f64,
    /// Time, s.
    pub t: f64,
}

/// Extremes at one wheel, N and m.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WheelStats {
    /// Wheel name.
    pub wheel: &'static str,
    /// Minimum tyre force (most compressive), N.
    pub tire_force_min: f64,
    /// Maximum tyre force, N.
    pub tire_force_max: f64,
    /// Minimum suspension force, N.
    pub susp_force_min: f64,
    /// Maximum suspension force, N.
    pub susp_force_max: f64,
    /// Minimum suspension deflection, m.
    pub susp_defl_min: f64,
    /// Maximum suspension deflection, m.
    pub susp_defl_max: f64,
    /// Steps at which the spring was evaluated outside its table.
    pub spring_extrapolated_steps: u64,
    /// Steps at which the damper was evaluated outside its table.
    pub damper_extrapolated_steps: u64,
}

/// The summary of one run (`summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Number of integration steps.
    pub steps: u64,
    /// RK4 step, s.
    pub step: f64,
    /// Simulated time, s.
    pub duration: f64,
    /// Per-DOF statistics.
    pub dofs: Dofs,
    /// Largest |bounce acceleration| of the platform, m/s^2.
    pub peak_platform_acceleration: Peak,
    /// Per-wheel extremes and extrapolation counts.
    pub wheels: Vec<WheelStats>,
    /// Total steps with any curve evaluated outside its table, summed over elements.
    pub extrapolated_samples: u64,
}

/// Accumulates a [`Summary`] over every step; also stops a run whose state is no longer finite.
#[derive(Debug, Clone)]
pub struct SummaryBuilder {
    count: u64,
    last_t: f64,
    initial: [f64; DOF],
    min: [f64; DOF],
    max: [f64; DOF],
    t_min: [f64; DOF],
    t_max: [f64; DOF],
    sum_sq: [f64; DOF],
    acc: Peak,
    tire: [(f64, f64); 4],
    susp: [(f64, f64); 4],
    defl: [(f64, f64); 4],
    spring_out: [u64; 4],
    damper_out: [u64; 4],
}

impl Default for SummaryBuilder {
    fn default() -> Self {
        Self::new()
    }
}

impl SummaryBuilder {
    /// An empty accumulator.
    pub fn new() -> SummaryBuilder {
        let empty = (f64::INFINITY, f64::NEG_INFINITY);
        SummaryBuilder {
            count: 0,
            last_t: 0.0,
            initial: [0.0; DOF],
            min: [f64::INFINITY; DOF],
            max: [f64::NEG_INFINITY; DOF],
            t_min: [0.0; DOF],
            t_max: [0.0; DOF],
            sum_sq: [0.0; DOF],
            acc: Peak { value: 0.0, t: 0.0 },
            tire: [empty; 4],
            susp: [empty; 4],
            defl: [empty; 4],
            spring_out: [0; 4],
            damper_out: [0; 4],
        }
    }

    /// The finished summary.
    pub fn finish(&self, scenario: &str, step: f64) -> Summary {
        let n = self.count.max(1) as f64;
        let dofs = std::array::from_fn(|i| DofStats {
            initial: self.initial[i],
            min: self.min[i],
            max: self.max[i],
            peak_to_peak: self.max[i] - self.min[i],
            amplitude: (self.max[i] - self.initial[i]).max(self.initial[i] - self.min[i]),
            rms: (self.sum_sq[i] / n).sqrt(),
            t_min: self.t_min[i],
            t_max: self.t_max[i],
        });
        let wheels = (0..4)
            .map(|i| WheelStats {
                wheel: WHEEL_NAMES[i],
                tire_force_min: self.tire[i].0,
                tire_force_max: self.tire[i].1,
                susp_force_min: self.susp[i].0,
                susp_force_max: self.susp[i].1,
                susp_defl_min: self.defl[i].0,
                susp_defl_max: self.defl[i].1,
                spring_extrapolated_steps: self.spring_out[i],
                damper_extrapolated_steps: self.damper_out[i],
            })
            .collect();
        Summary {
            scenario: scenario.to_string(),
            steps: self.count.saturating_sub(1),
            step,
            duration: self.last_t,
            dofs: Dofs(dofs),
            peak_platform_acceleration: self.acc,
            wheels,
            extrapolated_samples: self.spring_out.iter().sum::<u64>()
                + self.damper_out.iter().sum::<u64>(),
        }
    }
}

#[inline(always)]
fn widen(range: &mut (f64, f64), v: f64) {
    range.0 = range.0.min(v);
    range.1 = range.1.max(v);
}

impl Observer for SummaryBuilder {
    #[inline(always)]
    fn observe(&mut self, n: u64, t: f64, y: &State, dy: &State, rec: &CornerRecord) -> Result<()> {
        // Divergence: not finite, or beyond any physical scale (1e6 m, rad, m/s or rad/s); an
        // unstable explicit integration grows geometrically and passes this long before
        // overflowing.
        if !y.iter().all(|v| v.abs() < DIVERGENCE_BOUND) {
            return Err(Error::Diverged { time: t });
        }
        if n == 0 {
            self.initial.copy_from_slice(&y[..DOF]);
        }
        for (i, &x) in y[..DOF].iter().enumerate() {
            if x < self.min[i] {
                self.min[i] = x;
                self.t_min[i] = t;
            }
            if x > self.max[i] {
                self.max[i] = x;
                self.t_max[i] = t;
            }
            let d = x - self.initial[i];
            self.sum_sq[i] += d * d;
        }
        let a = dy[DOF + 4].abs();
        if a > self.acc.value {
            self.acc = Peak { value: a, t };
        }
        for i in 0..4 {
            widen(&mut self.tire[i], rec.tire_force[i]);
            widen(&mut self.susp[i], rec.susp_force[i]);
            widen(&mut self.defl[i], rec.susp_defl[i]);
            self.spring_out[i] += rec.spring_outside[i] as u64;
            self.damper_out[i] += rec.damper_outside[i] as u64;
        }
        self.count += 1;
        self.last_t = t;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Statistics of a known sampled signal, computed by hand: x = 1, 3, 0, 2 (initial 1).
    #[test]
    fn statistics_of_a_known_signal() {
        let mut b = SummaryBuilder::new();
        let rec = CornerRecord::default();
        for (n, x) in [1.0, 3.0, 0.0, 2.0].into_iter().enumerate() {
            let mut y = [0.0; 14];
            y[4] = x;
            b.observe(n as u64, n as f64 * 0.5, &y, &[0.0; 14], &rec)
                .unwrap();
        }
        let s = b.finish("t", 0.5);
        let xp = s.dofs.0[4];
        assert_eq!(
            (xp.initial, xp.min, xp.max, xp.peak_to_peak),
            (1.0, 0.0, 3.0, 3.0)
        );
        assert_eq!((xp.t_min, xp.t_max, xp.amplitude), (1.0, 0.5, 2.0));
        // deviations 0, 2, -1, 1: rms = sqrt(6 / 4)
        assert!((xp.rms - 1.5_f64.sqrt()).abs() < 1e-15);
        assert_eq!((s.steps, s.duration), (3, 1.5));
    }

    #[test]
    fn non_finite_or_huge_state_is_divergence() {
        let rec = CornerRecord::default();
        for bad in [f64::NAN, f64::INFINITY, 2e6] {
            let mut y = [0.0; 14];
            y[9] = bad;
            let e = SummaryBuilder::new().observe(7, 0.7, &y, &[0.0; 14], &rec);
            assert!(matches!(e, Err(Error::Diverged { time }) if time == 0.7));
        }
    }
}
