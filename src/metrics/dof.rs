//! Statistics of one DOF over a run, and their schema.

use super::{index_of, Metric, Unit};
use serde::de::{self, MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// Statistics of one DOF over a run (m or rad; times in s). The names and units are those of
/// [`DOF_METRICS`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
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
    /// Time-weighted RMS of `x - initial`.
    pub rms: f64,
    /// Time of the minimum.
    pub t_min: f64,
    /// Time of the maximum.
    pub t_max: f64,
}

/// The per-DOF metrics, in the order of `summary.json`, `summary.csv` (after its `dof` column)
/// and `sweep.json`.
pub const DOF_METRICS: [Metric<DofStats>; 8] = [
    Metric {
        name: "initial",
        unit: Unit::OfDof,
        doc: "value at t = 0",
        get: |s| s.initial,
        set: |s, v| s.initial = v,
    },
    Metric {
        name: "min",
        unit: Unit::OfDof,
        doc: "minimum",
        get: |s| s.min,
        set: |s, v| s.min = v,
    },
    Metric {
        name: "max",
        unit: Unit::OfDof,
        doc: "maximum",
        get: |s| s.max,
        set: |s, v| s.max = v,
    },
    Metric {
        name: "peak_to_peak",
        unit: Unit::OfDof,
        doc: "max - min",
        get: |s| s.peak_to_peak,
        set: |s, v| s.peak_to_peak = v,
    },
    Metric {
        name: "amplitude",
        unit: Unit::OfDof,
        doc: "largest |x - initial|",
        get: |s| s.amplitude,
        set: |s, v| s.amplitude = v,
    },
    Metric {
        name: "rms",
        unit: Unit::OfDof,
        doc: "time-weighted r.m.s. of x - initial",
        get: |s| s.rms,
        set: |s, v| s.rms = v,
    },
    Metric {
        name: "t_min",
        unit: Unit::Seconds,
        doc: "time of the minimum",
        get: |s| s.t_min,
        set: |s, v| s.t_min = v,
    },
    Metric {
        name: "t_max",
        unit: Unit::Seconds,
        doc: "time of the maximum",
        get: |s| s.t_max,
        set: |s, v| s.t_max = v,
    },
];

/// The per-DOF metrics that `sweep.csv` carries for every DOF (`<dof>_<metric>`), in column
/// order, as indices into [`DOF_METRICS`] (resolved at compile time).
pub const SWEEP_DOF_METRICS: [usize; 4] = [
    index_of(&DOF_METRICS, "amplitude"),
    index_of(&DOF_METRICS, "peak_to_peak"),
    index_of(&DOF_METRICS, "min"),
    index_of(&DOF_METRICS, "max"),
];

impl DofStats {
    /// Values in [`DOF_METRICS`] order.
    pub fn values(&self) -> [f64; DOF_METRICS.len()] {
        std::array::from_fn(|k| (DOF_METRICS[k].get)(self))
    }
}

impl Serialize for DofStats {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(DOF_METRICS.len()))?;
        for metric in &DOF_METRICS {
            m.serialize_entry(metric.name, &(metric.get)(self))?;
        }
        m.end()
    }
}

impl<'de> Deserialize<'de> for DofStats {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = DofStats;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a map of DOF statistics")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<DofStats, A::Error> {
                let mut stats = DofStats::default();
                let mut seen = [false; DOF_METRICS.len()];
                while let Some(key) = map.next_key::<String>()? {
                    let k = DOF_METRICS
                        .iter()
                        .position(|m| m.name == key)
                        .ok_or_else(|| de::Error::unknown_field(&key, &["a DOF statistic name"]))?;
                    if seen[k] {
                        return Err(de::Error::duplicate_field(DOF_METRICS[k].name));
                    }
                    seen[k] = true;
                    (DOF_METRICS[k].set)(&mut stats, map.next_value()?);
                }
                if let Some(k) = seen.iter().position(|s| !s) {
                    return Err(de::Error::missing_field(DOF_METRICS[k].name));
                }
                Ok(stats)
            }
        }
        d.deserialize_map(V)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_keys_are_the_table_names_and_read_back() {
        let s = DofStats {
            initial: 1.0,
            min: 2.0,
            max: 3.0,
            peak_to_peak: 4.0,
            amplitude: 5.0,
            rms: 6.0,
            t_min: 7.0,
            t_max: 8.0,
        };
        let text = serde_json::to_string(&s).unwrap();
        assert_eq!(
            text,
            r#"{"initial":1.0,"min":2.0,"max":3.0,"peak_to_peak":4.0,"amplitude":5.0,"rms":6.0,"t_min":7.0,"t_max":8.0}"#
        );
        assert_eq!(serde_json::from_str::<DofStats>(&text).unwrap(), s);
        assert_eq!(s.values(), [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]);
        assert!(serde_json::from_str::<DofStats>(r#"{"initial":1.0}"#).is_err());
        let extra = text.replace("\"rms\"", "\"rns\"");
        assert!(serde_json::from_str::<DofStats>(&extra).is_err());
    }

    #[test]
    fn sweep_metrics_are_resolved_by_name() {
        let names: Vec<&str> = SWEEP_DOF_METRICS
            .iter()
            .map(|&k| DOF_METRICS[k].name)
            .collect();
        assert_eq!(names, ["amplitude", "peak_to_peak", "min", "max"]);
    }
}
