//! The serde mirror of the scenario TOML. Every table denies unknown keys; every key is optional
//! here so that presets and defaults can be merged, and validation (in the parent module) can name
//! the key path of anything missing or out of range.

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
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawComfort {
    pub point: Option<[f64; 2]>,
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
    pub model: Option<SuspensionModelName>,
    pub stiffness_factor: Option<f64>,
    pub damping_factor: Option<f64>,
    pub kinematics: Option<KinematicsName>,
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum SuspensionModelName {
    Nonlinear,
    Linear,
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum KinematicsName {
    SmallAngle,
    Exact,
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum RoadKind {
    Flat,
    SpeedBump,
    Hole,
    Cobblestone,
    Sine,
    Profile,
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum SideName {
    Both,
    Left,
    Right,
}

/// One flat table for every road kind, so that a key of another kind gets a message naming the
/// kind (serde's internally tagged enums would report it as merely unknown).
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRoad {
    pub kind: Option<RoadKind>,
    pub start: Option<f64>,
    pub side: Option<SideName>,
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
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum InitialName {
    Static,
    Zero,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRun {
    pub speed_kmh: Option<f64>,
    pub duration: Option<f64>,
    pub step: Option<f64>,
    pub output_step: Option<f64>,
    pub initial: Option<InitialSpec>,
    pub history_format: Option<crate::output::HistoryFormat>,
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
                f.write_str(
                    "\"static\", \"zero\", or seven displacements [x1, x2, x3, x4, xp, theta1, theta2]",
                )
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<InitialSpec, E> {
                match v {
                    "static" => Ok(InitialSpec::Named(InitialName::Static)),
                    "zero" => Ok(InitialSpec::Named(InitialName::Zero)),
                    other => Err(E::invalid_value(de::Unexpected::Str(other), &self)),
                }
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
