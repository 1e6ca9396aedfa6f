//! The serde mirror of the scenario TOML. Every table denies unknown keys; every key is optional
//! here so that presets and defaults can be merged, and validation (in `validate`) can
//! name the key path of anything missing or out of range.

use super::{Enveloping, LinearFit, StiffnessScaling, SuspensionModel};
use crate::model::{Contact, Kinematics, Side};
use crate::named::named_enum;
use crate::roadgen::Coherence;
use serde::de::{self, Deserializer, Visitor};
use serde::Deserialize;
use std::fmt;

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawScenario {
    pub name: Option<String>,
    pub description: Option<String>,
    #[serde(default)]
    pub vehicle: RawVehicle,
    #[serde(default)]
    pub suspension: RawSuspension,
    #[serde(default)]
    pub road: RawRoad,
    #[serde(default)]
    pub run: RawRun,
    #[serde(default)]
    pub comfort: RawComfort,
    #[serde(default)]
    pub tire: RawTire,
    #[serde(default)]
    pub metrics: RawMetrics,
    #[serde(default)]
    pub spectral: RawSpectral,
}

/// `[spectral]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSpectral {
    pub linearisation: Option<super::SpectralLinearisation>,
}

/// `[metrics]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawMetrics {
    pub window: Option<WindowSpec>,
}

/// `metrics.window = "run" | "road" | { from = T0, to = T1 }` (s).
#[derive(Debug, Clone, PartialEq)]
pub enum WindowSpec {
    /// The whole run.
    Run,
    /// While all four wheels are on the road section.
    Road,
    /// An interval of the run, s.
    Interval { from: f64, to: f64 },
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInterval {
    from: f64,
    to: f64,
}

impl<'de> Deserialize<'de> for WindowSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = WindowSpec;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("\"run\", \"road\" or an interval `{ from = T0_S, to = T1_S }`")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<WindowSpec, E> {
                match v {
                    "run" => Ok(WindowSpec::Run),
                    "road" => Ok(WindowSpec::Road),
                    other => Err(E::invalid_value(de::Unexpected::Str(other), &self)),
                }
            }
            fn visit_map<A: de::MapAccess<'de>>(self, map: A) -> Result<WindowSpec, A::Error> {
                let r = RawInterval::deserialize(de::value::MapAccessDeserializer::new(map))?;
                Ok(WindowSpec::Interval {
                    from: r.from,
                    to: r.to,
                })
            }
        }
        d.deserialize_any(V)
    }
}

/// `run.duration`: a time in s, or `"road"` (until the rear wheels have left the road, plus
/// `run.settle`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DurationSpec {
    /// Seconds.
    Seconds(f64),
    /// Fitted to the road.
    Road,
}

impl<'de> Deserialize<'de> for DurationSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = DurationSpec;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a simulated time in s or \"road\"")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<DurationSpec, E> {
                match v {
                    "road" => Ok(DurationSpec::Road),
                    other => Err(E::invalid_value(de::Unexpected::Str(other), &self)),
                }
            }
            fn visit_f64<E>(self, v: f64) -> Result<DurationSpec, E> {
                Ok(DurationSpec::Seconds(v))
            }
            fn visit_i64<E>(self, v: i64) -> Result<DurationSpec, E> {
                Ok(DurationSpec::Seconds(v as f64))
            }
            fn visit_u64<E>(self, v: u64) -> Result<DurationSpec, E> {
                Ok(DurationSpec::Seconds(v as f64))
            }
        }
        d.deserialize_any(V)
    }
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawTire {
    pub contact: Option<Contact>,
    pub enveloping: Option<Enveloping>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawComfort {
    /// `[behind_front_axle, left_of_centre]`, m.
    pub point: Option<[f64; 2]>,
    pub points: Option<Vec<RawSeatPoint>>,
}

/// A `[comfort] points` entry, placed in the body: from the front axle, the centre line and the
/// centre of mass's height.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSeatPoint {
    pub name: Option<String>,
    pub behind_front_axle: Option<f64>,
    pub left_of_centre: Option<f64>,
    pub above_cg: Option<f64>,
    /// The former keys, from the centre of mass (which moves with the payload). They are read
    /// only to be refused with a message naming the keys that replace them, so that an old file
    /// is never misread.
    pub x: Option<toml::Value>,
    pub y: Option<toml::Value>,
    pub z: Option<toml::Value>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawVehicle {
    pub preset: Option<String>,
    pub sprung_mass: Option<f64>,
    pub cg_to_front: Option<f64>,
    pub cg_to_rear: Option<f64>,
    pub track: Option<f64>,
    pub height: Option<f64>,
    pub roll_inertia: Option<f64>,
    pub pitch_inertia: Option<f64>,
    pub gravity: Option<f64>,
    #[serde(default)]
    pub front: RawAxle,
    #[serde(default)]
    pub rear: RawAxle,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawAxle {
    pub unsprung_mass: Option<f64>,
    pub tire_stiffness: Option<f64>,
    pub tire_damping: Option<f64>,
    pub spring: Option<ElementSpec>,
    pub damper: Option<ElementSpec>,
    pub bump_stop: Option<StopSpec>,
    pub rebound_stop: Option<StopSpec>,
    pub tire_radius: Option<f64>,
}

/// A travel stop in the TOML: `{ at = -0.24, force = 2.0e6 }` (a rate, N/m) or
/// `{ at = ..., force = "curves/bump_stop.csv" }`, or `"none"` to remove a preset's stop.
#[derive(Debug, Clone, PartialEq)]
pub enum StopSpec {
    None,
    Stop(RawStop),
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawStop {
    pub at: Option<f64>,
    pub force: Option<ElementSpec>,
}

impl<'de> Deserialize<'de> for StopSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = StopSpec;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str(
                    "a stop `{ at = DEFLECTION_M, force = RATE_N_PER_M or \"CSV\" }` or \"none\"",
                )
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<StopSpec, E> {
                match v {
                    "none" => Ok(StopSpec::None),
                    other => Err(E::invalid_value(de::Unexpected::Str(other), &self)),
                }
            }
            fn visit_map<A: de::MapAccess<'de>>(self, map: A) -> Result<StopSpec, A::Error> {
                RawStop::deserialize(de::value::MapAccessDeserializer::new(map)).map(StopSpec::Stop)
            }
        }
        d.deserialize_any(V)
    }
}

/// A suspension element in the TOML: a linear rate (number) or a CSV path (string).
#[derive(Debug, Clone, PartialEq)]
pub enum ElementSpec {
    Rate(f64),
    File(String),
}

impl<'de> Deserialize<'de> for ElementSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = ElementSpec;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a linear rate (a number) or the path of a CSV curve (a string)")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<ElementSpec, E> {
                Ok(ElementSpec::Rate(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<ElementSpec, E> {
                Ok(ElementSpec::Rate(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<ElementSpec, E> {
                Ok(ElementSpec::Rate(v as f64))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<ElementSpec, E> {
                Ok(ElementSpec::File(v.to_string()))
            }
        }
        d.deserialize_any(V)
    }
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSuspension {
    pub model: Option<SuspensionModel>,
    pub stiffness_factor: Option<f64>,
    pub damping_factor: Option<f64>,
    pub kinematics: Option<Kinematics>,
    pub stiffness_scaling: Option<StiffnessScaling>,
    pub linear_fit: Option<LinearFit>,
}

named_enum! {
    /// `road.kind`.
    pub enum RoadKind: "road kind" {
        /// `flat`.
        Flat = "flat",
        /// `speed_bump`.
        SpeedBump = "speed_bump",
        /// `hole`.
        Hole = "hole",
        /// `cobblestone`.
        Cobblestone = "cobblestone",
        /// `sine`.
        Sine = "sine",
        /// `profile`.
        Profile = "profile",
        /// `iso8608`.
        Iso8608 = "iso8608",
    }
}

/// A road kind's keys besides the keys of every kind (`kind`, `start`, `side`, `right_offset`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RoadKindDef {
    /// The variant.
    pub kind: RoadKind,
    /// The kind-specific keys, in the order messages list them.
    pub keys: &'static [&'static str],
}

/// The road kinds: the one table of each kind's keys.
pub const ROAD_KINDS: [RoadKindDef; 7] = [
    RoadKindDef {
        kind: RoadKind::Flat,
        keys: &[],
    },
    RoadKindDef {
        kind: RoadKind::SpeedBump,
        keys: &["length", "height"],
    },
    RoadKindDef {
        kind: RoadKind::Hole,
        keys: &["length", "depth"],
    },
    RoadKindDef {
        kind: RoadKind::Cobblestone,
        keys: &["stone_width", "gap", "depth", "length"],
    },
    RoadKindDef {
        kind: RoadKind::Sine,
        keys: &["amplitude", "wavelength", "cycles"],
    },
    RoadKindDef {
        kind: RoadKind::Profile,
        keys: &["file"],
    },
    RoadKindDef {
        kind: RoadKind::Iso8608,
        keys: &[
            "class",
            "gd_n0",
            "waviness",
            "n_min",
            "n_max",
            "length",
            "spacing",
            "seed",
            "coherence",
        ],
    },
];

// Row `i` of ROAD_KINDS describes the variant with discriminant `i`, checked at compile time, so
// that `RoadKind::def` can index.
const _: () = {
    let mut i = 0;
    while i < ROAD_KINDS.len() {
        assert!(ROAD_KINDS[i].kind as usize == i);
        i += 1;
    }
};

impl RoadKind {
    /// The kind's row of [`ROAD_KINDS`].
    pub fn def(self) -> &'static RoadKindDef {
        &ROAD_KINDS[self as usize]
    }
}

/// Every kind-specific road key, each once, in the order of first appearance in [`ROAD_KINDS`].
pub fn road_kind_keys() -> Vec<&'static str> {
    let mut all: Vec<&'static str> = Vec::new();
    for key in ROAD_KINDS.iter().flat_map(|d| d.keys.iter()) {
        if !all.contains(key) {
            all.push(key);
        }
    }
    all
}

/// One flat table for every road kind, so that a key of another kind gets a message naming the
/// kind (serde's internally tagged enums would report it as merely unknown). Which kind-specific
/// keys a kind accepts is [`ROAD_KINDS`]'s business.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRoad {
    pub kind: Option<RoadKind>,
    pub start: Option<f64>,
    pub side: Option<Side>,
    pub right_offset: Option<f64>,
    pub length: Option<f64>,
    pub height: Option<f64>,
    pub depth: Option<f64>,
    pub stone_width: Option<f64>,
    pub gap: Option<f64>,
    pub amplitude: Option<f64>,
    pub wavelength: Option<f64>,
    pub cycles: Option<f64>,
    pub file: Option<String>,
    pub class: Option<String>,
    pub gd_n0: Option<f64>,
    pub waviness: Option<f64>,
    pub n_min: Option<f64>,
    pub n_max: Option<f64>,
    pub spacing: Option<f64>,
    pub seed: Option<i64>,
    pub coherence: Option<Coherence>,
}

named_enum! {
    /// The named initial states of `run.initial` (besides a displacement vector).
    pub enum InitialName: "initial state" {
        /// `static`: at rest in static equilibrium.
        Static = "static",
        /// `zero`: at rest, undeflected.
        Zero = "zero",
    }
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRun {
    pub speed_kmh: Option<f64>,
    pub duration: Option<DurationSpec>,
    pub settle: Option<f64>,
    pub step: Option<f64>,
    pub output_step: Option<f64>,
    pub initial: Option<InitialSpec>,
    pub history_format: Option<crate::output::HistoryFormat>,
    pub integrator: Option<crate::integrate::Method>,
    pub rtol: Option<f64>,
    pub atol: Option<f64>,
    pub max_step: Option<f64>,
}

/// `initial = "static" | "zero"` or an explicit displacement vector
/// `[x1, x2, x3, x4, xp, theta1, theta2]` (at rest).
#[derive(Debug, Clone, PartialEq)]
pub enum InitialSpec {
    Named(InitialName),
    Displacements(Vec<f64>),
}

impl<'de> Deserialize<'de> for InitialSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = InitialSpec;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                for name in InitialName::NAMES {
                    write!(f, "\"{name}\", ")?;
                }
                f.write_str("or seven displacements [x1, x2, x3, x4, xp, theta1, theta2]")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<InitialSpec, E> {
                v.parse()
                    .map(InitialSpec::Named)
                    .map_err(|_: String| E::invalid_value(de::Unexpected::Str(v), &self))
            }
            fn visit_seq<A: de::SeqAccess<'de>>(self, mut seq: A) -> Result<InitialSpec, A::Error> {
                let mut v = Vec::new();
                while let Some(x) = seq.next_element::<f64>()? {
                    v.push(x);
                }
                Ok(InitialSpec::Displacements(v))
            }
        }
        d.deserialize_any(V)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_road_kind_has_its_row() {
        assert_eq!(ROAD_KINDS.map(|d| d.kind), RoadKind::ALL);
        for def in ROAD_KINDS {
            let raw: RawRoad = toml::from_str(&format!("kind = \"{}\"", def.kind)).unwrap();
            assert_eq!(raw.kind, Some(def.kind));
            assert_eq!(def.kind.def(), &def);
        }
    }

    #[test]
    fn every_kind_key_is_a_road_key_and_listed_once() {
        // The order of first appearance: the order in which the messages check them.
        assert_eq!(
            road_kind_keys(),
            [
                "length",
                "height",
                "depth",
                "stone_width",
                "gap",
                "amplitude",
                "wavelength",
                "cycles",
                "file",
                "class",
                "gd_n0",
                "waviness",
                "n_min",
                "n_max",
                "spacing",
                "seed",
                "coherence"
            ]
        );
        for key in road_kind_keys() {
            let value = match key {
                "file" => "\"p.csv\"",
                "class" => "\"C\"",
                "coherence" => "\"isotropic\"",
                "seed" => "1",
                _ => "1.0",
            };
            let raw: Result<RawRoad, _> = toml::from_str(&format!("{key} = {value}"));
            assert!(raw.is_ok(), "`{key}` is not a field of RawRoad");
        }
    }
}
