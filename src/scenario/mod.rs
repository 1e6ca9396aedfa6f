//! Scenario files: TOML in, validated domain types out.
//!
//! [`Scenario::from_file`] parses the TOML into the serde mirror of [`raw`], merges the vehicle
//! preset ([`presets`]), loads the curve and profile tables (paths relative to the scenario file)
//! and checks every value once (`validate`), filling in [`defaults`]. The simulation core never
//! sees TOML.

pub mod defaults;
pub mod names;
pub mod presets;
pub mod raw;
mod validate;

use crate::curve::Element;
use crate::error::{Error, Result};
use crate::model::road::envelope::envelope_track;
use crate::model::{Kinematics, Model, Road, Vehicle, DOF};
use crate::output::HistoryFormat;
use raw::{RawScenario, RawVehicle};
use std::path::{Path, PathBuf};
use validate::Ctx;

/// Suspension element model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SuspensionModel {
    /// The tabulated curves.
    Nonlinear,
    /// Each curve replaced by its least-squares slope through the origin.
    Linear,
}

/// Multipliers of the suspension forces (paper Fig. 8), per axle. All > 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Factors {
    /// Front spring force multiplier.
    pub front_stiffness: f64,
    /// Rear spring force multiplier.
    pub rear_stiffness: f64,
    /// Front damper force multiplier.
    pub front_damping: f64,
    /// Rear damper force multiplier.
    pub rear_damping: f64,
}

impl Factors {
    /// All ones.
    pub const ONE: Factors = Factors {
        front_stiffness: 1.0,
        rear_stiffness: 1.0,
        front_damping: 1.0,
        rear_damping: 1.0,
    };
}

/// The `[suspension]` table.
#[derive(Debug, Clone, PartialEq)]
pub struct Suspension {
    /// Nonlinear curves or their linear equivalents.
    pub model: SuspensionModel,
    /// Force multipliers.
    pub factors: Factors,
    /// Corner kinematics.
    pub kinematics: Kinematics,
}

/// Initial state of a run.
#[derive(Debug, Clone, PartialEq)]
pub enum Initial {
    /// At rest in static equilibrium (the paper's pre-displacements).
    Static,
    /// At rest, undeflected (all displacements zero).
    Zero,
    /// At rest at the given displacements (DOF order).
    Displacements([f64; DOF]),
}

/// The `[run]` table.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSettings {
    /// Forward speed, km/h (>= 0).
    pub speed_kmh: f64,
    /// Simulated time, s (> 0; with RK4 a whole multiple of `step`).
    pub duration: f64,
    /// RK4 step, s (> 0).
    pub step: f64,
    /// History sampling interval, s (> 0).
    pub output_step: f64,
    /// Integration method.
    pub integrator: crate::integrate::Method,
    /// Tolerances and largest step of the adaptive method (used with `dopri5`).
    pub adaptive: crate::integrate::dopri5::Settings,
    /// Initial state.
    pub initial: Initial,
    /// File format of the history.
    pub history_format: HistoryFormat,
}

impl RunSettings {
    /// Number of RK4 steps.
    pub fn steps(&self) -> u64 {
        (self.duration / self.step).round() as u64
    }

    /// Speed in m/s.
    pub fn speed(&self) -> f64 {
        self.speed_kmh / 3.6
    }
}

impl Scenario {
    /// The scenario run with `method` instead of its `run.integrator` (the command line's
    /// `--integrator`), checked as the key would be: RK4 needs a duration that is a whole
    /// multiple of its step.
    pub fn with_integrator(mut self, method: crate::integrate::Method) -> Result<Scenario> {
        let run = &self.run;
        if method == crate::integrate::Method::Rk4 && !validate::multiple_of(run.duration, run.step)
        {
            return Err(Error::Invalid {
                file: self.source.clone(),
                key: "run.duration".into(),
                message: format!(
                    "is {} s, expected a whole multiple of run.step = {} s (with --integrator rk4)",
                    run.duration, run.step
                ),
            });
        }
        self.run.integrator = method;
        Ok(self)
    }
}

/// A validated scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Name (default: the file stem); names the output directory.
    pub name: String,
    /// Free text.
    pub description: Option<String>,
    /// The file it came from (for messages).
    pub source: PathBuf,
    /// The preset the vehicle started from, if any.
    pub preset: Option<String>,
    /// The vehicle, with its curves as given (before factors and linearisation).
    pub vehicle: Vehicle,
    /// Suspension settings.
    pub suspension: Suspension,
    /// The road.
    pub road: Road,
    /// For a profile road, the file its elevations came from (for messages and summaries).
    pub road_file: Option<PathBuf>,
    /// Run settings.
    pub run: RunSettings,
    /// `[comfort] point`: `[x, y]` in chassis coordinates (m, x forward from the centre of
    /// mass, y to the left) where `vdyn frf` reports the vertical acceleration: the first of
    /// `comfort_points`, or the centre of mass.
    pub comfort_point: [f64; 2],
    /// `[comfort] points`: the seat points evaluated by ISO 2631-1 (empty: none).
    pub comfort_points: Vec<SeatPoint>,
    /// `[tire] enveloping`.
    pub enveloping: Enveloping,
    /// For a generated road (`kind = "iso8608"`), its parameters; `road.feature` holds the
    /// generated profile (see [`crate::roadgen`]).
    pub road_generator: Option<crate::roadgen::Iso8608>,
}

/// A point of the chassis where ride comfort is evaluated (a seat).
#[derive(Debug, Clone, PartialEq)]
pub struct SeatPoint {
    /// Name: a plain identifier (letters, digits, `_`; not starting with a digit), unique.
    pub name: String,
    /// Forward of the centre of mass, m.
    pub x: f64,
    /// To the left of it, m.
    pub y: f64,
    /// Above it, m.
    pub z: f64,
}

/// How a tyre follows the road's shape (`[tire] enveloping`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Enveloping {
    /// Point contact: the wheel follows the road elevation under it (the paper's).
    #[default]
    None,
    /// The wheel follows the lowest point of a rigid circle of the axle's `tire_radius`
    /// rolling on its track.
    RollingCircle,
}

impl Scenario {
    /// Read and validate a scenario file.
    pub fn from_file(path: &Path) -> Result<Scenario> {
        let text = crate::error::read_text(path)?;
        let dir = path.parent().unwrap_or(Path::new("."));
        Scenario::from_toml(&text, path, dir)
    }

    /// Validate scenario `text`; `file` names it in messages (and gives the default name),
    /// relative paths resolve against `dir`.
    pub fn from_toml(text: &str, file: &Path, dir: &Path) -> Result<Scenario> {
        let toml_error = |path: Option<String>, e: toml::de::Error| Error::Toml {
            file: file.to_path_buf(),
            key: path.filter(|p| !p.is_empty() && p != "."),
            message: e.to_string().trim_end().to_string(),
        };
        // The typed pass names every unknown or mistyped key with its line and column.
        let de = toml::Deserializer::parse(text).map_err(|e| toml_error(None, e))?;
        let raw: RawScenario = serde_path_to_error::deserialize(de).map_err(|e| {
            let path = e.path().to_string();
            toml_error(Some(path), e.into_inner())
        })?;
        // The untyped pass tells which keys were written, for the preset overlay and the road.
        let written: toml::Table = text.parse().map_err(|e| toml_error(None, e))?;
        let table = |key: &str| match written.get(key) {
            Some(toml::Value::Table(t)) => t.clone(),
            _ => toml::Table::new(),
        };
        let cx = Ctx { file, dir };
        let preset = raw.vehicle.preset.clone();
        let rv = match &preset {
            None => raw.vehicle,
            Some(name) => {
                let mut base = presets::preset(name)
                    .ok_or_else(|| {
                        cx.invalid(
                            "vehicle.preset",
                            format!(
                                "unknown preset `{name}`, expected one of: {}",
                                presets::PRESET_NAMES.join(", ")
                            ),
                        )
                    })?
                    .map_err(|e| toml_error(Some("vehicle".into()), e))?;
                presets::overlay(&mut base, &table("vehicle"));
                serde_path_to_error::deserialize::<_, RawVehicle>(toml::Value::Table(base))
                    .map_err(|e| {
                        let path = format!("vehicle.{}", e.path());
                        toml_error(Some(path), e.into_inner())
                    })?
            }
        };
        let (contact, enveloping) = cx.tire(&raw.tire)?;
        let vehicle = cx.vehicle(&rv, contact, enveloping)?;
        let suspension = cx.suspension(&raw.suspension)?;
        let (road, road_file, road_generator) =
            cx.road(&raw.road, &table("road"), vehicle.track)?;
        let run = cx.run(&raw.run)?;
        let name = cx.name(raw.name)?;
        let comfort_points = cx.comfort_points(&raw.comfort)?;
        let comfort_point = match comfort_points.first() {
            Some(p) => [p.x, p.y],
            None => cx.comfort(&raw.comfort)?,
        };
        Ok(Scenario {
            comfort_point,
            comfort_points,
            enveloping,
            name,
            description: raw.description,
            source: file.to_path_buf(),
            preset,
            vehicle,
            suspension,
            road,
            road_file,
            run,
            road_generator,
        })
    }

    /// The vehicle as simulated: factors applied, curves linearised for `model = "linear"`.
    pub fn effective_vehicle(&self) -> Vehicle {
        let f = self.suspension.factors;
        let linear = self.suspension.model == SuspensionModel::Linear;
        let adapt = |e: &Element, factor: f64| {
            let e = if linear { e.linearised() } else { e.clone() };
            e.scaled(factor)
        };
        let mut v = self.vehicle.clone();
        v.front.spring = adapt(&self.vehicle.front.spring, f.front_stiffness);
        v.rear.spring = adapt(&self.vehicle.rear.spring, f.rear_stiffness);
        v.front.damper = adapt(&self.vehicle.front.damper, f.front_damping);
        v.rear.damper = adapt(&self.vehicle.rear.damper, f.rear_damping);
        v
    }

    /// The model this scenario simulates. With tyre enveloping the tracks the wheels follow are
    /// computed here, once, over the distance the run covers; an envelope that cannot be
    /// computed (a grid too large) is an input error naming `tire.enveloping`.
    pub fn model(&self) -> Result<Model> {
        let vehicle = self.effective_vehicle();
        let model = Model::new(
            vehicle.clone(),
            self.road.clone(),
            self.suspension.kinematics,
            self.run.speed(),
        );
        if self.enveloping == Enveloping::None {
            return Ok(model);
        }
        // Both axles' wheels cover [-wheelbase, v T] of road distance; a metre of margin.
        let travelled = self.run.speed() * self.run.duration;
        let (from, to) = (-vehicle.wheelbase() - 1.0, travelled + 1.0);
        let invalid = |e: Error| Error::Invalid {
            file: self.source.clone(),
            key: "tire.enveloping".into(),
            message: e.to_string(),
        };
        let radius = |axle: &crate::model::Axle, key: &str| {
            axle.tire_radius.ok_or_else(|| Error::Invalid {
                file: self.source.clone(),
                key: key.into(),
                message: "missing: tyre enveloping needs the tyre radius in m".into(),
            })
        };
        let (rf, rr) = (
            radius(&vehicle.front, "vehicle.front.tire_radius")?,
            radius(&vehicle.rear, "vehicle.rear.tire_radius")?,
        );
        let mut tracks = Vec::with_capacity(4);
        // Wheel order 1 FL, 2 RL, 3 FR, 4 RR: (right track?, radius); one envelope per distinct
        // (track, radius).
        for (right, r) in [(false, rf), (false, rr), (true, rf), (true, rr)] {
            let done = tracks
                .iter()
                .find(|(rt, rad, _): &&(bool, f64, crate::curve::Curve)| *rt == right && *rad == r)
                .map(|t| t.2.clone());
            let curve = match done {
                Some(c) => c,
                None => envelope_track(&self.road, right, from, to, r).map_err(invalid)?,
            };
            tracks.push((right, r, curve));
        }
        let mut it = tracks.into_iter().map(|t| t.2);
        let four = std::array::from_fn(|_| it.next().expect("four wheels"));
        Ok(model.with_enveloped_road(four))
    }
}
