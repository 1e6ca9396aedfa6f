//! Road holding and working space, per wheel: the tyre load against its static value (dynamic
//! load coefficient), lift-offs and time off the road (unilateral tyres) or tyre tension
//! (bilateral tyres, where a real wheel would have left the road), and the suspension travel
//! from its static deflection with the time on each stop.
//!
//! Durations and crossing times are resolved within a step by linear interpolation of the
//! quantity that changes sign (tyre deflection, tyre force, deflection past a stop), so they do
//! not depend on the output grid and converge with the step. With a method that hands over its
//! steps whole ([`DenseStep`]), the r.m.s. figures are integrals of the squared interpolants
//! over each step and the time in tension is interpolated between the step's quarter points.

use super::{lower, raise};
use crate::integrate::poly;
use crate::integrate::{DenseStep, Interval, Sample};
use crate::model::{Contact, Reference};

/// Road holding of one wheel over a run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelLoad {
    /// Tyre load at rest, N.
    pub static_load_n: f64,
    /// Smallest tyre load, N (0 while off the road).
    pub min_load_n: f64,
    /// Largest tyre load, N.
    pub max_load_n: f64,
    /// Time-weighted standard deviation of the load about its static value, divided by it.
    pub dynamic_load_coefficient: f64,
    /// Contact -> no contact transitions (unilateral; 0 for bilateral tyres, which are not
    /// followed off the road).
    pub lift_offs: u64,
    /// Total time off the road, s (unilateral; 0 for bilateral tyres).
    pub airborne_s: f64,
    /// Time of the first lift-off, s (unilateral; none if the wheel never left the road).
    pub first_lift_off_t: Option<f64>,
    /// Total time the tyre pulled, s (bilateral; 0 for unilateral tyres, which never pull).
    pub tension_s: f64,
    /// Largest pull of the tyre, N (bilateral; 0 if it never pulled).
    pub max_tension_n: f64,
}

/// Suspension travel of one corner over a run, from its static deflection.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Travel {
    /// Suspension deflection at rest, m (extension +).
    pub static_deflection_m: f64,
    /// Largest compression beyond the static deflection, m.
    pub max_compression_m: f64,
    /// Largest extension beyond the static deflection, m.
    pub max_extension_m: f64,
    /// Time-weighted r.m.s. of the deflection about its static value, m.
    pub rms_m: f64,
    /// Compression travel left to the bump stop at rest, m (negative: engaged at rest).
    pub to_bump_stop_at_rest_m: Option<f64>,
    /// Extension travel left to the rebound stop at rest, m (negative: engaged at rest).
    pub to_rebound_stop_at_rest_m: Option<f64>,
    /// Time on the bump stop, s.
    pub bump_stop_s: f64,
    /// Time on the rebound stop, s.
    pub rebound_stop_s: f64,
    /// Largest stop force, N (magnitude).
    pub max_stop_force_n: f64,
}

/// A reported value: a number, a count, or nothing (`null` in JSON, empty in CSV).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// A measured quantity.
    Number(f64),
    /// A count.
    Count(u64),
    /// Not applicable or never happened (e.g. no first lift-off, no stop).
    Missing,
}

impl From<Option<f64>> for Value {
    fn from(v: Option<f64>) -> Value {
        v.map_or(Value::Missing, Value::Number)
    }
}

impl serde::Serialize for Value {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match *self {
            Value::Number(v) => s.serialize_f64(v),
            Value::Count(n) => s.serialize_u64(n),
            Value::Missing => s.serialize_none(),
        }
    }
}

impl<'de> serde::Deserialize<'de> for Value {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Value, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = Value;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number or null")
            }
            fn visit_f64<E>(self, v: f64) -> Result<Value, E> {
                Ok(Value::Number(v))
            }
            fn visit_u64<E>(self, v: u64) -> Result<Value, E> {
                Ok(Value::Count(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Value, E> {
                u64::try_from(v)
                    .map(Value::Count)
                    .map_err(|_| E::custom("a count cannot be negative"))
            }
            fn visit_unit<E>(self) -> Result<Value, E> {
                Ok(Value::Missing)
            }
            fn visit_none<E>(self) -> Result<Value, E> {
                Ok(Value::Missing)
            }
        }
        d.deserialize_any(V)
    }
}

/// Named values in a fixed order, serialised as a JSON object in that order (a sweep case's
/// wheel and travel figures, keyed by their [`flat_names`]).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Flat(pub Vec<(String, Value)>);

impl serde::Serialize for Flat {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

impl<'de> serde::Deserialize<'de> for Flat {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Flat, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = Flat;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a map of named values")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Flat, A::Error> {
                let mut out = Vec::new();
                while let Some((k, v)) = map.next_entry::<String, Value>()? {
                    out.push((k, v));
                }
                Ok(Flat(out))
            }
        }
        d.deserialize_map(V)
    }
}

/// Which contact model a metric belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Applies {
    /// Both.
    Always,
    /// Unilateral tyres only.
    Unilateral,
    /// Bilateral tyres only.
    Bilateral,
}

impl Applies {
    /// True for `contact`.
    pub fn to(self, contact: Contact) -> bool {
        match self {
            Applies::Always => true,
            Applies::Unilateral => contact == Contact::Unilateral,
            Applies::Bilateral => contact == Contact::Bilateral,
        }
    }
}

/// A wheel or travel metric: its name, unit, doc, which contact model it belongs to and its
/// value. (The per-DOF [`super::Metric`] holds plain numbers; these also hold counts and
/// missing values.)
pub struct CornerMetric<T> {
    /// Name: the JSON key, the `summary.csv` column and the last part of the sweep column.
    pub name: &'static str,
    /// Unit (`-` for ratios and counts).
    pub unit: &'static str,
    /// What it is.
    pub doc: &'static str,
    /// Contact model it is reported for.
    pub applies: Applies,
    /// Its value in a record.
    pub value: fn(&T) -> Value,
}

/// `summary.json` `wheels.<1..4>`, `summary.csv` and sweep columns: road holding.
pub const WHEEL_METRICS: [CornerMetric<WheelLoad>; 9] = [
    CornerMetric {
        name: "static_load_n",
        unit: "N",
        doc: "tyre load at rest in static equilibrium",
        applies: Applies::Always,
        value: |w| Value::Number(w.static_load_n),
    },
    CornerMetric {
        name: "min_load_n",
        unit: "N",
        doc: "smallest tyre load (0 while the wheel is off the road)",
        applies: Applies::Always,
        value: |w| Value::Number(w.min_load_n),
    },
    CornerMetric {
        name: "max_load_n",
        unit: "N",
        doc: "largest tyre load",
        applies: Applies::Always,
        value: |w| Value::Number(w.max_load_n),
    },
    CornerMetric {
        name: "dynamic_load_coefficient",
        unit: "-",
        doc: "time-weighted standard deviation of the tyre load about its static value, divided by it",
        applies: Applies::Always,
        value: |w| Value::Number(w.dynamic_load_coefficient),
    },
    CornerMetric {
        name: "lift_offs",
        unit: "-",
        doc: "number of times the wheel left the road (contact to no contact)",
        applies: Applies::Unilateral,
        value: |w| Value::Count(w.lift_offs),
    },
    CornerMetric {
        name: "airborne_s",
        unit: "s",
        doc: "total time off the road",
        applies: Applies::Unilateral,
        value: |w| Value::Number(w.airborne_s),
    },
    CornerMetric {
        name: "first_lift_off_t",
        unit: "s",
        doc: "time of the first lift-off (null if none)",
        applies: Applies::Unilateral,
        value: |w| w.first_lift_off_t.into(),
    },
    CornerMetric {
        name: "tension_s",
        unit: "s",
        doc: "total time the bilateral tyre pulled the wheel down (a real wheel would have left the road)",
        applies: Applies::Bilateral,
        value: |w| Value::Number(w.tension_s),
    },
    CornerMetric {
        name: "max_tension_n",
        unit: "N",
        doc: "largest pull of the bilateral tyre (0 if it never pulled)",
        applies: Applies::Bilateral,
        value: |w| Value::Number(w.max_tension_n),
    },
];

/// `summary.json` `travel.<1..4>`, `summary.csv` and sweep columns: working space.
pub const TRAVEL_METRICS: [CornerMetric<Travel>; 9] = [
    CornerMetric {
        name: "static_deflection_m",
        unit: "m",
        doc: "suspension deflection at rest (extension +, from the spring's free length)",
        applies: Applies::Always,
        value: |t| Value::Number(t.static_deflection_m),
    },
    CornerMetric {
        name: "max_compression_m",
        unit: "m",
        doc: "largest compression beyond the static deflection",
        applies: Applies::Always,
        value: |t| Value::Number(t.max_compression_m),
    },
    CornerMetric {
        name: "max_extension_m",
        unit: "m",
        doc: "largest extension beyond the static deflection",
        applies: Applies::Always,
        value: |t| Value::Number(t.max_extension_m),
    },
    CornerMetric {
        name: "rms_m",
        unit: "m",
        doc: "time-weighted r.m.s. of the deflection about its static value",
        applies: Applies::Always,
        value: |t| Value::Number(t.rms_m),
    },
    CornerMetric {
        name: "to_bump_stop_at_rest_m",
        unit: "m",
        doc: "compression travel left to the bump stop at rest (negative: engaged at rest; null: no stop)",
        applies: Applies::Always,
        value: |t| t.to_bump_stop_at_rest_m.into(),
    },
    CornerMetric {
        name: "to_rebound_stop_at_rest_m",
        unit: "m",
        doc: "extension travel left to the rebound stop at rest (negative: engaged at rest; null: no stop)",
        applies: Applies::Always,
        value: |t| t.to_rebound_stop_at_rest_m.into(),
    },
    CornerMetric {
        name: "bump_stop_s",
        unit: "s",
        doc: "time on the bump stop",
        applies: Applies::Always,
        value: |t| Value::Number(t.bump_stop_s),
    },
    CornerMetric {
        name: "rebound_stop_s",
        unit: "s",
        doc: "time on the rebound stop",
        applies: Applies::Always,
        value: |t| Value::Number(t.rebound_stop_s),
    },
    CornerMetric {
        name: "max_stop_force_n",
        unit: "N",
        doc: "largest force of either stop (magnitude)",
        applies: Applies::Always,
        value: |t| Value::Number(t.max_stop_force_n),
    },
];

/// The flat names of the corner metrics for `contact`, in column order: `wheels.<i>.<name>`
/// for every wheel, then `travel.<i>.<name>` (the JSON paths of `summary.json`).
pub fn flat_names(contact: Contact) -> Vec<String> {
    let mut out = Vec::new();
    for i in 1..=4 {
        for m in WHEEL_METRICS.iter().filter(|m| m.applies.to(contact)) {
            out.push(format!("wheels.{i}.{}", m.name));
        }
    }
    for i in 1..=4 {
        for m in TRAVEL_METRICS.iter().filter(|m| m.applies.to(contact)) {
            out.push(format!("travel.{i}.{}", m.name));
        }
    }
    out
}

/// The values of [`flat_names`], in the same order.
pub fn flat_values(contact: Contact, wheels: &[WheelLoad; 4], travel: &[Travel; 4]) -> Vec<Value> {
    let mut out = Vec::new();
    for w in wheels {
        for m in WHEEL_METRICS.iter().filter(|m| m.applies.to(contact)) {
            out.push((m.value)(w));
        }
    }
    for t in travel {
        for m in TRAVEL_METRICS.iter().filter(|m| m.applies.to(contact)) {
            out.push((m.value)(t));
        }
    }
    out
}

/// Time within a step of length `h` during which a quantity going linearly from `a0` to `a1`
/// satisfies `inside` (evaluated at the ends; a change of side is placed at the zero crossing).
#[inline(always)]
fn time_inside(a0: f64, a1: f64, h: f64, inside: impl Fn(f64) -> bool) -> f64 {
    match (inside(a0), inside(a1)) {
        (true, true) => h,
        (false, false) => 0.0,
        (true, false) => h * crossing(a0, a1),
        (false, true) => h * (1.0 - crossing(a0, a1)),
    }
}

/// Fraction of the step at which a linear quantity from `a0` to `a1` crosses zero.
#[inline(always)]
fn crossing(a0: f64, a1: f64) -> f64 {
    if a0 == a1 {
        0.5
    } else {
        (a0 / (a0 - a1)).clamp(0.0, 1.0)
    }
}

/// Accumulates [`WheelLoad`] and [`Travel`] of the four corners over a run.
#[derive(Debug, Clone)]
pub struct CornerAccumulator {
    reference: Reference,
    loads: [WheelLoad; 4],
    travel: [Travel; 4],
    load_sq: [f64; 4],
    travel_sq: [f64; 4],
    weight: f64,
    /// Steps arrive as [`DenseStep`]s (see [`CornerAccumulator::dense_step`]).
    dense: bool,
    /// Any corner has a stop (else the stop times are not followed).
    stops: bool,
    /// The previous sample's quantities that cross zero within a step, kept only for what the
    /// contact model and the stops need: tyre deflection (unilateral: lift-offs, time off the
    /// road), tyre force (bilateral: time in tension), suspension deflection (time on a stop).
    prev_tire_defl: [f64; 4],
    prev_tire_force: [f64; 4],
    prev_susp_defl: [f64; 4],
    /// A previous sample has been seen.
    has_prev: bool,
}

impl CornerAccumulator {
    /// Start measuring against `reference`.
    pub fn new(reference: Reference) -> CornerAccumulator {
        let loads = std::array::from_fn(|i| WheelLoad {
            static_load_n: reference.static_load[i],
            min_load_n: f64::INFINITY,
            max_load_n: f64::NEG_INFINITY,
            ..WheelLoad::default()
        });
        let travel = std::array::from_fn(|i| {
            let ds = reference.static_deflection[i];
            Travel {
                static_deflection_m: ds,
                max_compression_m: f64::NEG_INFINITY,
                max_extension_m: f64::NEG_INFINITY,
                to_bump_stop_at_rest_m: reference.bump_at[i].map(|at| ds - at),
                to_rebound_stop_at_rest_m: reference.rebound_at[i].map(|at| at - ds),
                ..Travel::default()
            }
        });
        CornerAccumulator {
            reference,
            loads,
            travel,
            load_sq: [0.0; 4],
            travel_sq: [0.0; 4],
            weight: 0.0,
            dense: false,
            stops: (0..4)
                .any(|i| reference.bump_at[i].is_some() || reference.rebound_at[i].is_some()),
            prev_tire_defl: [0.0; 4],
            prev_tire_force: [0.0; 4],
            prev_susp_defl: [0.0; 4],
            has_prev: false,
        }
    }

    /// One sample with its weight `w` (see the summary's time weighting); `step` is the step
    /// that ended at it (`None` for the initial sample).
    #[inline(always)]
    pub fn sample(&mut self, s: &Sample, step: Option<&Interval>, w: f64) {
        let rec = s.rec;
        let r = &self.reference;
        self.weight += w;
        for i in 0..4 {
            // 0 - f rather than -f: a tyre off the road carries a load of 0, not -0.
            let load = 0.0 - rec.tire_force[i];
            let l = &mut self.loads[i];
            lower(&mut l.min_load_n, load);
            raise(&mut l.max_load_n, load);
            let dl = load - r.static_load[i];
            self.load_sq[i] += w * dl * dl;
            raise(&mut l.max_tension_n, rec.tire_force[i]);
            let d = rec.susp_defl[i];
            let t = &mut self.travel[i];
            let rel = d - r.static_deflection[i];
            raise(&mut t.max_compression_m, -rel);
            raise(&mut t.max_extension_m, rel);
            self.travel_sq[i] += w * rel * rel;
            if self.stops {
                raise(&mut t.max_stop_force_n, rec.stop_force[i].abs());
            }
        }
        let unilateral = r.contact == Contact::Unilateral;
        if let (Some(step), true) = (step, self.has_prev) {
            let h = step.h;
            for i in 0..4 {
                let l = &mut self.loads[i];
                if unilateral {
                    // Off the road: tyre deflection >= 0.
                    let (delta0, delta1) = (self.prev_tire_defl[i], rec.tire_defl[i]);
                    l.airborne_s += time_inside(delta0, delta1, h, |x| x >= 0.0);
                    if delta0 < 0.0 && delta1 >= 0.0 {
                        l.lift_offs += 1;
                        if l.first_lift_off_t.is_none() {
                            l.first_lift_off_t = Some(step.t0 + h * crossing(delta0, delta1));
                        }
                    }
                } else if !self.dense {
                    // A unilateral tyre never pulls: its time in tension stays 0.
                    let f0 = self.prev_tire_force[i];
                    l.tension_s += time_inside(f0, rec.tire_force[i], h, |f| f > 0.0);
                }
                if self.stops {
                    let (d0, d1) = (self.prev_susp_defl[i], rec.susp_defl[i]);
                    let t = &mut self.travel[i];
                    if let Some(at) = r.bump_at[i] {
                        t.bump_stop_s += time_inside(d0 - at, d1 - at, h, |x| x < 0.0);
                    }
                    if let Some(at) = r.rebound_at[i] {
                        t.rebound_stop_s += time_inside(d0 - at, d1 - at, h, |x| x > 0.0);
                    }
                }
            }
        }
        if unilateral {
            self.prev_tire_defl = rec.tire_defl;
        } else {
            self.prev_tire_force = rec.tire_force;
        }
        if self.stops {
            self.prev_susp_defl = rec.susp_defl;
        }
        self.has_prev = true;
    }

    /// A whole step of a method with a continuous extension, `[a, b]` the part of it inside the
    /// window (fractions of the step): the squared deviations of the tyre load and of the
    /// suspension deflection from their static values integrated over that part (their samples
    /// then weigh nothing), and the time in tension of a bilateral tyre interpolated linearly
    /// between the quarter points.
    #[inline(always)]
    pub fn dense_step(&mut self, step: &DenseStep, a: f64, b: f64) {
        self.dense = true;
        let r = &self.reference;
        let h = step.h;
        if b > a {
            self.weight += (b - a) * h;
            // load - static = -(tire_force + static).
            let minus_static = r.static_load.map(|l| -l);
            let load = poly::square_integrals_over(step.tire_force, &minus_static, a, b);
            let travel = poly::square_integrals_over(step.susp_defl, &r.static_deflection, a, b);
            for i in 0..4 {
                self.load_sq[i] += h * load[i];
                self.travel_sq[i] += h * travel[i];
            }
        }
        if r.contact == Contact::Bilateral {
            let q = step.tire_force_quarters;
            for (i, load) in self.loads.iter_mut().enumerate() {
                for k in 0..4 {
                    load.tension_s += time_inside(q[k][i], q[k + 1][i], 0.25 * h, |f| f > 0.0);
                }
            }
        }
    }

    /// The figures so far.
    pub fn finish(&self) -> ([WheelLoad; 4], [Travel; 4]) {
        let n = if self.weight > 0.0 { self.weight } else { 1.0 };
        let mut loads = self.loads;
        let mut travel = self.travel;
        for i in 0..4 {
            loads[i].dynamic_load_coefficient =
                (self.load_sq[i] / n).sqrt() / self.reference.static_load[i];
            travel[i].rms_m = (self.travel_sq[i] / n).sqrt();
        }
        (loads, travel)
    }

    /// The contact model measured.
    pub fn contact(&self) -> Contact {
        self.reference.contact
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_inside_places_changes_at_the_zero_crossing() {
        assert_eq!(time_inside(1.0, 2.0, 0.1, |x| x >= 0.0), 0.1);
        assert_eq!(time_inside(-1.0, -2.0, 0.1, |x| x >= 0.0), 0.0);
        assert!((time_inside(-1.0, 3.0, 0.1, |x| x >= 0.0) - 0.075).abs() < 1e-15);
        assert!((time_inside(1.0, -3.0, 0.1, |x| x >= 0.0) - 0.025).abs() < 1e-15);
        assert!((crossing(-1.0, 3.0) - 0.25).abs() < 1e-15);
    }

    #[test]
    fn flat_names_follow_the_contact_model() {
        let u = flat_names(Contact::Unilateral);
        let b = flat_names(Contact::Bilateral);
        assert!(u.contains(&"wheels.3.airborne_s".to_string()));
        assert!(!u.contains(&"wheels.3.tension_s".to_string()));
        assert!(b.contains(&"wheels.1.max_tension_n".to_string()));
        assert!(u.contains(&"travel.4.bump_stop_s".to_string()));
        assert_eq!(u.len(), 4 * (7 + 9));
        assert_eq!(b.len(), 4 * (6 + 9));
    }
}
