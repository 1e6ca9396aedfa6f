//! Run summaries: per-DOF extremes, amplitude and RMS over every accepted integration step, peak
//! platform acceleration, force extremes per wheel, and table extrapolation counts.
//!
//! Statistics are time-weighted. With a fixed-step method (RK4) each sample stands for the step
//! that ended at it (the initial sample for the first step): every weight is exactly 1 and the
//! RMS is the plain mean over the samples. A method with a continuous extension (dopri5) hands
//! over every step as a whole ([`DenseStep`]), and the r.m.s. values are integrals over it: of
//! the squared dense output for the displacements, of the squared interpolants of the
//! suspension deflections and tyre loads for the wheels' figures ([`super::wheel`]), each
//! exact for the polynomial (no sampling grid). Extremes are taken over the samples in both
//! cases; the adaptive method delivers a sample at every extreme it locates inside a step.

use super::dof::{DofStats, DOF_METRICS};
use super::wheel::{CornerAccumulator, Travel, Value, WheelLoad, TRAVEL_METRICS, WHEEL_METRICS};
use super::{lower, raise};
use crate::error::Result;
use crate::integrate::poly;
use crate::integrate::{DenseStep, Interval, Observer, Sample};
use crate::model::{Contact, Reference};
use crate::model::{DOF, DOF_NAMES};
use crate::numtext;
use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};

/// Wheel names in corner order.
pub const WHEEL_NAMES: [&str; 4] = ["front_left", "rear_left", "front_right", "rear_right"];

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

/// Extremes at one wheel, N and m, and its road holding.
#[derive(Debug, Clone, PartialEq)]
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
    /// Road holding.
    pub load: WheelLoad,
    /// Contact model (selects the road-holding metrics reported).
    pub contact: Contact,
}

impl Serialize for WheelStats {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(None)?;
        m.serialize_entry("wheel", self.wheel)?;
        m.serialize_entry("tire_force_min", &self.tire_force_min)?;
        m.serialize_entry("tire_force_max", &self.tire_force_max)?;
        m.serialize_entry("susp_force_min", &self.susp_force_min)?;
        m.serialize_entry("susp_force_max", &self.susp_force_max)?;
        m.serialize_entry("susp_defl_min", &self.susp_defl_min)?;
        m.serialize_entry("susp_defl_max", &self.susp_defl_max)?;
        m.serialize_entry("spring_extrapolated_steps", &self.spring_extrapolated_steps)?;
        m.serialize_entry("damper_extrapolated_steps", &self.damper_extrapolated_steps)?;
        for metric in WHEEL_METRICS.iter().filter(|x| x.applies.to(self.contact)) {
            m.serialize_entry(metric.name, &(metric.value)(&self.load))?;
        }
        m.end()
    }
}

/// Four per-corner records serialised as a map keyed `"1"` .. `"4"` (the paper's wheel
/// numbers), as `summary.json` `wheels` and `travel` are.
#[derive(Debug, Clone, PartialEq)]
pub struct ByWheel<T>(pub [T; 4]);

impl<T: Serialize> Serialize for ByWheel<T> {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(4))?;
        for (i, v) in self.0.iter().enumerate() {
            m.serialize_entry(&(i + 1).to_string(), v)?;
        }
        m.end()
    }
}

impl Serialize for Travel {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(TRAVEL_METRICS.len()))?;
        for metric in &TRAVEL_METRICS {
            m.serialize_entry(metric.name, &(metric.value)(self))?;
        }
        m.end()
    }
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
    /// The interval over which the r.m.s. values, the comfort metrics and the dynamic load
    /// coefficients are taken (`[metrics] window`); extremes, amplitudes, peaks, counts and
    /// times cover the whole run.
    pub window: crate::scenario::MetricsWindow,
    /// Per-DOF statistics.
    pub dofs: Dofs,
    /// Largest |bounce acceleration| of the platform, m/s^2.
    pub peak_platform_acceleration: Peak,
    /// Per-wheel extremes, extrapolation counts and road holding, keyed "1" .. "4".
    pub wheels: ByWheel<WheelStats>,
    /// Per-corner suspension travel, keyed "1" .. "4".
    pub travel: ByWheel<Travel>,
    /// Total steps with any curve evaluated outside its table, summed over elements.
    pub extrapolated_samples: u64,
    /// The integration method and what it cost.
    pub integrator: crate::integrate::Stats,
    /// Ride comfort (ISO 2631-1) at the seat points, keyed by point name (absent without
    /// `[comfort] points`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub comfort: Option<super::comfort::Comfort>,
    /// Inputs that ran but whose results may not mean what they seem, each a kind, a sentence
    /// and its fields (see [`super::warning`]; found by the simulation's checks before and
    /// after the run); empty when there are none.
    pub warnings: Vec<super::warning::Warning>,
}

/// Accumulates a [`Summary`] over every step; also stops a run whose state is no longer finite.
#[derive(Debug, Clone)]
pub struct SummaryBuilder {
    count: u64,
    /// Weights are step lengths divided by the first step's, so that equal steps weigh exactly 1.
    unit_step: f64,
    /// The sum of the weights; with [`DenseStep`]s, the time covered in the window, s.
    weight: f64,
    /// Steps arrive as [`DenseStep`]s: the r.m.s. values are integrals over them and samples
    /// weigh nothing.
    dense: bool,
    /// The initial sample's squared deviations are zero by definition; its weight is added with
    /// the first step.
    initial_pending: bool,
    last_t: f64,
    /// The window of the r.m.s. values, s: samples outside it weigh 0 there (steps count by
    /// the part of them inside it).
    window: crate::scenario::MetricsWindow,
    initial: [f64; DOF],
    min: [f64; DOF],
    max: [f64; DOF],
    t_min: [f64; DOF],
    t_max: [f64; DOF],
    /// Weighted sums of the squared deviations from the initial displacements; with
    /// [`DenseStep`]s, their integrals over time, unit^2 s.
    sum_sq: [f64; DOF],
    acc: Peak,
    tire: [(f64, f64); 4],
    susp: [(f64, f64); 4],
    defl: [(f64, f64); 4],
    spring_out: [u64; 4],
    damper_out: [u64; 4],
    corners: CornerAccumulator,
}

impl Default for SummaryBuilder {
    fn default() -> Self {
        Self::new()
    }
}

impl SummaryBuilder {
    /// An empty accumulator whose wheel figures are measured against a vehicle with no static
    /// load (for tests of the DOF statistics).
    pub fn new() -> SummaryBuilder {
        SummaryBuilder::with_reference(Reference::default())
    }

    /// An empty accumulator measuring the wheels against `reference`.
    pub fn with_reference(reference: Reference) -> SummaryBuilder {
        let empty = (f64::INFINITY, f64::NEG_INFINITY);
        SummaryBuilder {
            count: 0,
            unit_step: 0.0,
            weight: 0.0,
            dense: false,
            initial_pending: false,
            last_t: 0.0,
            window: crate::scenario::MetricsWindow {
                from: f64::NEG_INFINITY,
                to: f64::INFINITY,
            },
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
            corners: CornerAccumulator::new(reference),
        }
    }

    /// The r.m.s. values (DOFs, suspension travel, tyre load) taken over `window` only.
    pub fn with_window(mut self, window: crate::scenario::MetricsWindow) -> SummaryBuilder {
        self.window = window;
        self
    }

    /// The finished summary.
    pub fn finish(&self, scenario: &str, step: f64) -> Summary {
        let n = if self.weight > 0.0 { self.weight } else { 1.0 };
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
        let (loads, travel) = self.corners.finish();
        let contact = self.corners.contact();
        let wheels = std::array::from_fn(|i| WheelStats {
            wheel: WHEEL_NAMES[i],
            tire_force_min: self.tire[i].0,
            tire_force_max: self.tire[i].1,
            susp_force_min: self.susp[i].0,
            susp_force_max: self.susp[i].1,
            susp_defl_min: self.defl[i].0,
            susp_defl_max: self.defl[i].1,
            spring_extrapolated_steps: self.spring_out[i],
            damper_extrapolated_steps: self.damper_out[i],
            load: loads[i],
            contact,
        });
        Summary {
            scenario: scenario.to_string(),
            steps: self.count.saturating_sub(1),
            step,
            duration: self.last_t,
            window: crate::scenario::MetricsWindow {
                from: self.window.from.max(0.0),
                to: self.window.to.min(self.last_t),
            },
            dofs: Dofs(dofs),
            peak_platform_acceleration: self.acc,
            wheels: ByWheel(wheels),
            travel: ByWheel(travel),
            comfort: None,
            warnings: Vec::new(),
            integrator: crate::integrate::Stats::default(),
            extrapolated_samples: self.spring_out.iter().sum::<u64>()
                + self.damper_out.iter().sum::<u64>(),
        }
    }
}

#[inline(always)]
fn widen(range: &mut (f64, f64), v: f64) {
    lower(&mut range.0, v);
    raise(&mut range.1, v);
}

impl Observer for SummaryBuilder {
    #[inline(always)]
    fn observe(&mut self, sample: &Sample, step: Option<&Interval>) -> Result<()> {
        let Sample { t, y, dy, rec } = *sample;
        let inside = self.window.holds(t);
        let w = match step {
            None => {
                self.initial.copy_from_slice(&y[..DOF]);
                self.initial_pending = inside;
                0.0
            }
            Some(_) if self.dense => 0.0,
            Some(s) => {
                if self.unit_step == 0.0 {
                    self.unit_step = s.h;
                }
                // Outside the window a sample weighs nothing in the r.m.s. values.
                let w = if inside { s.h / self.unit_step } else { 0.0 };
                if self.initial_pending {
                    // The initial sample deviates by zero; it only adds its weight.
                    self.initial_pending = false;
                    self.weight += w;
                }
                w
            }
        };
        self.weight += w;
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
            self.sum_sq[i] += w * (d * d);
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
        self.corners.sample(sample, step, w);
        self.count += 1;
        self.last_t = t;
        Ok(())
    }

    /// The r.m.s. integrals over the part of the step inside the window.
    fn dense_step(&mut self, step: &DenseStep) -> Result<()> {
        self.dense = true;
        let (a, b) = self.window_part(step);
        if b > a {
            self.weight += (b - a) * step.h;
            let sq = poly::square_integrals_over(step.displacement, &self.initial, a, b);
            for (s, q) in self.sum_sq.iter_mut().zip(sq) {
                *s += step.h * q;
            }
        }
        self.corners.dense_step(step, a, b);
        Ok(())
    }
}

impl SummaryBuilder {
    /// The part of `step` inside the window, as fractions `(a, b)` of it (`b <= a`: none).
    #[inline(always)]
    fn window_part(&self, step: &DenseStep) -> (f64, f64) {
        let a = ((self.window.from - step.t0) / step.h).clamp(0.0, 1.0);
        let b = ((self.window.to - step.t0) / step.h).clamp(0.0, 1.0);
        (a, b)
    }
}

impl Summary {
    /// `summary.csv`: one row per DOF, columns `dof` and [`DOF_METRICS`], then the wheel
    /// ([`WHEEL_METRICS`]) and travel ([`TRAVEL_METRICS`]) figures of this contact model, filled
    /// on the rows of the wheel DOFs x1 .. x4 and empty on the platform's.
    pub fn to_csv(&self) -> String {
        let contact = self.wheels.0[0].contact;
        let wheel_metrics = || WHEEL_METRICS.iter().filter(move |m| m.applies.to(contact));
        let travel_metrics = || TRAVEL_METRICS.iter().filter(move |m| m.applies.to(contact));
        let mut out = String::from("dof");
        let comfort_names: &[&str] = if self.comfort.is_some() {
            &COMFORT_COLUMNS
        } else {
            &[]
        };
        let comfort_columns = comfort_names.len();
        for name in DOF_METRICS
            .iter()
            .map(|m| m.name)
            .chain(wheel_metrics().map(|m| m.name))
            .chain(travel_metrics().map(|m| m.name))
            .chain(comfort_names.iter().copied())
        {
            out.push(',');
            out += name;
        }
        out.push('\n');
        for (k, (name, st)) in DOF_NAMES.iter().zip(&self.dofs.0).enumerate() {
            out += name;
            for v in st.values() {
                out.push(',');
                out += &numtext::cell(v);
            }
            let corner = (k < 4).then_some(k);
            for m in wheel_metrics() {
                out.push(',');
                out += &csv_cell(corner.map(|i| (m.value)(&self.wheels.0[i].load)));
            }
            for m in travel_metrics() {
                out.push(',');
                out += &csv_cell(corner.map(|i| (m.value)(&self.travel.0[i])));
            }
            for _ in 0..comfort_columns {
                out.push(',');
            }
            out.push('\n');
        }
        // Seat points: one row per point and axis (`a_<point>_<axis>`), the comfort columns
        // filled, the DOF and wheel columns empty.
        if let Some(c) = &self.comfort {
            let empty = DOF_METRICS.len() + wheel_metrics().count() + travel_metrics().count();
            for p in &c.0 {
                for axis in crate::comfort::Axis::ALL {
                    let Some(a) = p.axes.get(axis) else { continue };
                    out += &format!("a_{}_{}", p.name, axis.name());
                    out += &",".repeat(empty);
                    for v in [
                        a.aw,
                        a.vdv,
                        a.mtvv,
                        a.crest,
                        a.peak,
                        p.combined.av,
                        p.combined.av_health,
                    ] {
                        out.push(',');
                        out += &numtext::cell(v);
                    }
                    out.push('\n');
                }
            }
        }
        out
    }

    /// The wheel, travel and comfort figures, named by [`super::wheel::flat_names`] and
    /// [`super::comfort::Comfort::flat_names`].
    pub fn corner_values(&self) -> super::wheel::Flat {
        let loads = std::array::from_fn(|i| self.wheels.0[i].load);
        let values = super::wheel::flat_values(self.contact(), &loads, &self.travel.0);
        let mut flat: Vec<(String, Value)> = super::wheel::flat_names(self.contact())
            .into_iter()
            .zip(values)
            .collect();
        if let Some(c) = &self.comfort {
            flat.extend(c.flat().into_iter().map(|(n, v)| (n, Value::Number(v))));
        }
        super::wheel::Flat(flat)
    }

    /// The tyres' contact model of the run.
    pub fn contact(&self) -> Contact {
        self.wheels.0[0].contact
    }
}

/// The comfort columns of `summary.csv`, present when the run has seat points.
const COMFORT_COLUMNS: [&str; 7] = ["aw", "vdv", "mtvv", "crest", "peak", "av", "av_health"];

/// A `summary.csv` cell: numbers as elsewhere in the file, counts as integers, nothing empty.
fn csv_cell(v: Option<Value>) -> String {
    match v {
        Some(Value::Number(x)) => numtext::cell(x),
        Some(Value::Count(n)) => n.to_string(),
        Some(Value::Missing) | None => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{CornerRecord, State};

    fn feed(b: &mut SummaryBuilder, samples: &[(f64, f64)]) {
        let rec = CornerRecord::default();
        let dy = [0.0; 14];
        let mut prev: Option<(f64, State)> = None;
        for &(t, x) in samples {
            let mut y = [0.0; 14];
            y[4] = x;
            let sample = Sample {
                t,
                y: &y,
                dy: &dy,
                rec: &rec,
            };
            match &prev {
                None => b.observe(&sample, None).unwrap(),
                Some((t0, y0)) => {
                    let step = Interval {
                        t0: *t0,
                        h: t - t0,
                        y0,
                        dy0: &dy,
                    };
                    b.observe(&sample, Some(&step)).unwrap()
                }
            }
            prev = Some((t, y));
        }
    }

    /// Statistics of a known sampled signal, computed by hand: x = 1, 3, 0, 2 (initial 1).
    #[test]
    fn statistics_of_a_known_signal() {
        let mut b = SummaryBuilder::new();
        feed(&mut b, &[(0.0, 1.0), (0.5, 3.0), (1.0, 0.0), (1.5, 2.0)]);
        let s = b.finish("t", 0.5);
        let xp = s.dofs.0[4];
        assert_eq!(
            (xp.initial, xp.min, xp.max, xp.peak_to_peak),
            (1.0, 0.0, 3.0, 3.0)
        );
        assert_eq!((xp.t_min, xp.t_max, xp.amplitude), (1.0, 0.5, 2.0));
        // deviations 0, 2, -1, 1 with equal steps: rms = sqrt(6 / 4)
        assert!((xp.rms - 1.5_f64.sqrt()).abs() < 1e-15);
        assert_eq!((s.steps, s.duration), (3, 1.5));
    }

    /// With unequal steps each sample weighs the step that ended at it: deviations 0, 2, -1
    /// after steps of 0.5, 0.5 and 2: rms^2 = (0.5 * 0 + 0.5 * 4 + 2 * 1) / 3.
    #[test]
    fn rms_is_time_weighted() {
        let mut b = SummaryBuilder::new();
        feed(&mut b, &[(0.0, 1.0), (0.5, 3.0), (2.5, 0.0)]);
        let xp = b.finish("t", 0.5).dofs.0[4];
        // weights: initial 0.5 (the first step), 0.5, 2.0; sum of squares 0 + 0.5*4 + 2*1
        assert!(
            (xp.rms - (4.0_f64 / 3.0).sqrt()).abs() < 1e-15,
            "{}",
            xp.rms
        );
    }

    /// Within a window [0.4, 1.1] s only the samples at 0.5 s and 1 s count for the r.m.s.
    /// (deviations 2 and -1: rms = sqrt(5 / 2)); the extremes still cover the whole run.
    #[test]
    fn rms_is_taken_over_the_window_and_extremes_over_the_run() {
        let window = crate::scenario::MetricsWindow { from: 0.4, to: 1.1 };
        let mut b = SummaryBuilder::new().with_window(window);
        feed(&mut b, &[(0.0, 1.0), (0.5, 3.0), (1.0, 0.0), (1.5, 2.0)]);
        let s = b.finish("t", 0.5);
        let xp = s.dofs.0[4];
        assert!((xp.rms - 2.5_f64.sqrt()).abs() < 1e-15, "{}", xp.rms);
        assert_eq!((xp.min, xp.max, xp.amplitude), (0.0, 3.0, 2.0));
        assert_eq!((s.window.from, s.window.to), (0.4, 1.1));
    }

    #[test]
    fn summary_csv_has_the_metric_columns() {
        let mut b = SummaryBuilder::new();
        feed(&mut b, &[(0.0, 1.0), (0.5, 3.0)]);
        let csv = b.finish("t", 0.5).to_csv();
        let mut lines = csv.lines();
        assert!(lines.next().unwrap().starts_with(
            "dof,initial,min,max,peak_to_peak,amplitude,rms,t_min,t_max,static_load_n,"
        ));
        assert_eq!(lines.count(), DOF);
    }
}
