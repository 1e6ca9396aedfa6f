//! Ride comfort at the seat points of a run (ISO 2631-1): every point's accelerations on a
//! uniform grid (the integration step, or 1 ms at most), weighted and evaluated per axis with
//! [`crate::comfort`], and combined per point.

use crate::comfort::{Axis, AxisEvaluator, AxisMetrics, BasicMethodNote, PointAxes, PointMetrics};
use crate::error::Result;
use crate::integrate::{GridObserver, Sample};
use crate::model::geometry::point_accelerations;
use crate::model::DOF;
use crate::scenario::SeatPoint;
use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};

/// Largest spacing of the comfort grid, s: the weightings need at least 1 kHz.
pub const MAX_GRID_STEP: f64 = 1e-3;

/// The comfort evaluation of one seat point.
#[derive(Debug, Clone, PartialEq)]
pub struct PointComfort {
    /// The point's name.
    pub name: String,
    /// Per axis: x, y, z, roll, pitch.
    pub axes: PointAxes,
    /// `av`, `av_health` and the comfort label.
    pub combined: PointMetrics,
    /// The ISO 2631-1 6.3 indicators that trip, per axis.
    pub notes: Vec<(Axis, BasicMethodNote)>,
}

impl Serialize for PointComfort {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(None)?;
        for axis in Axis::ALL {
            if let Some(a) = self.axes.get(axis) {
                m.serialize_entry(axis.name(), a)?;
            }
        }
        m.serialize_entry("av", &self.combined.av)?;
        m.serialize_entry("av_health", &self.combined.av_health)?;
        m.serialize_entry("label", &self.combined.label)?;
        let notes: Vec<String> = self
            .notes
            .iter()
            .map(|(a, n)| format!("{}: {n}", a.name()))
            .collect();
        m.serialize_entry("notes", &notes)?;
        m.end()
    }
}

/// The comfort of every seat point, serialised as a map keyed by point name.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Comfort(pub Vec<PointComfort>);

impl Serialize for Comfort {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for p in &self.0 {
            m.serialize_entry(&p.name, p)?;
        }
        m.end()
    }
}

impl Comfort {
    /// Flat names and values for sweep columns: per point `comfort.<point>.av`,
    /// `.av_health`, then per axis `comfort.<point>.<axis>.aw` and `.vdv`.
    pub fn flat(&self) -> Vec<(String, f64)> {
        let mut out = Vec::new();
        for p in &self.0 {
            out.push((format!("comfort.{}.av", p.name), p.combined.av));
            out.push((
                format!("comfort.{}.av_health", p.name),
                p.combined.av_health,
            ));
            for axis in Axis::ALL {
                if let Some(a) = p.axes.get(axis) {
                    out.push((format!("comfort.{}.{}.aw", p.name, axis.name()), a.aw));
                    out.push((format!("comfort.{}.{}.vdv", p.name, axis.name()), a.vdv));
                }
            }
        }
        out
    }

    /// The names of [`Comfort::flat`] for `points`, before any run.
    pub fn flat_names(points: &[SeatPoint]) -> Vec<String> {
        let mut out = Vec::new();
        for p in points {
            out.push(format!("comfort.{}.av", p.name));
            out.push(format!("comfort.{}.av_health", p.name));
            for axis in Axis::ALL {
                out.push(format!("comfort.{}.{}.aw", p.name, axis.name()));
                out.push(format!("comfort.{}.{}.vdv", p.name, axis.name()));
            }
        }
        out
    }
}

/// Evaluates every seat point on a uniform grid of the run.
pub struct ComfortAccumulator {
    points: Vec<(SeatPoint, [AxisEvaluator; 5])>,
    /// The samples the metrics take (the weighting filters run over every sample).
    window: crate::scenario::MetricsWindow,
}

impl ComfortAccumulator {
    /// For `points`, fed at `rate_hz` (at least 1 kHz).
    pub fn new(points: &[SeatPoint], rate_hz: f64) -> Result<ComfortAccumulator> {
        let points = points
            .iter()
            .map(|p| {
                let mut evaluators = Vec::with_capacity(5);
                for axis in Axis::ALL {
                    evaluators.push(AxisEvaluator::for_axis(axis, rate_hz)?);
                }
                let mut it = evaluators.into_iter();
                let five = std::array::from_fn(|_| it.next().expect("five axes"));
                Ok((p.clone(), five))
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(ComfortAccumulator {
            points,
            window: crate::scenario::MetricsWindow {
                from: f64::NEG_INFINITY,
                to: f64::INFINITY,
            },
        })
    }

    /// The metrics taken over the samples within `window` only; the weighting filters still
    /// run from the start of the run, so that the window begins with filters in their steady
    /// state.
    pub fn with_window(mut self, window: crate::scenario::MetricsWindow) -> ComfortAccumulator {
        self.window = window;
        self
    }

    /// The evaluation of the run so far.
    pub fn finish(&self) -> Comfort {
        Comfort(
            self.points
                .iter()
                .map(|(p, ev)| {
                    let mut axes = PointAxes::default();
                    let mut notes = Vec::new();
                    for (axis, e) in Axis::ALL.into_iter().zip(ev) {
                        let m: AxisMetrics = e.metrics();
                        notes.extend(m.basic_method_notes().into_iter().map(|n| (axis, n)));
                        axes.set(axis, m);
                    }
                    PointComfort {
                        name: p.name.clone(),
                        combined: PointMetrics::from_axes(&axes),
                        axes,
                        notes,
                    }
                })
                .collect(),
        )
    }
}

impl GridObserver for ComfortAccumulator {
    #[inline]
    fn sample(&mut self, s: &Sample) -> Result<()> {
        let platform = [s.dy[DOF + 4], s.dy[DOF + 5], s.dy[DOF + 6]];
        let inside = self.window.holds(s.t);
        for (p, ev) in &mut self.points {
            let [ax, ay, az] = point_accelerations(p.x, p.y, p.z, platform);
            // Axis::ALL order: x, y, z, roll (theta2''), pitch (theta1'').
            for (e, a) in ev.iter_mut().zip([ax, ay, az, platform[2], platform[1]]) {
                if inside {
                    e.push(a);
                } else {
                    e.filter_only(a);
                }
            }
        }
        Ok(())
    }
}
