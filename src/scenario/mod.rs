//! Scenario files: TOML in, validated domain types out.
//!
//! [`Scenario::from_file`] parses the TOML into the serde mirror of [`raw`], merges the vehicle
//! preset, loads the curve and profile tables (paths relative to the scenario file) and checks
//! every value once. The simulation core never sees TOML.

pub mod presets;
pub mod raw;

use crate::curve::{Curve, Element, DAMPER_HEADER, SPRING_HEADER};
use crate::error::{Error, Result};
use crate::model::vehicle::{pitch_inertia_eq5, roll_inertia_eq5};
use crate::model::{Axle, Feature, Kinematics, Model, Road, Side, Vehicle, DOF};
use crate::output::HistoryFormat;
use crate::table;
use raw::{ElementSpec, InitialName, InitialSpec, RawAxle, RawRoad, RawScenario, RoadKind};
use std::path::{Path, PathBuf};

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
    /// Simulated time, s (> 0, a whole multiple of `step`).
    pub duration: f64,
    /// RK4 step, s (> 0).
    pub step: f64,
    /// History sampling interval, s: a whole multiple of `step`.
    pub output_step: f64,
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

    /// Output every this many steps.
    pub fn output_stride(&self) -> u64 {
        (self.output_step / self.step).round() as u64
    }

    /// Speed in m/s.
    pub fn speed(&self) -> f64 {
        self.speed_kmh / 3.6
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
    /// Run settings.
    pub run: RunSettings,
    /// `[comfort] point`: `[x, y]` in chassis coordinates (m, x forward from the centre of
    /// mass, y to the left) where `vdyn frf` reports the vertical acceleration.
    pub comfort_point: [f64; 2],
}

struct Ctx<'a> {
    file: &'a Path,
    dir: &'a Path,
}

impl Ctx<'_> {
    fn invalid(&self, key: &str, message: impl Into<String>) -> Error {
        Error::Invalid {
            file: self.file.to_path_buf(),
            key: key.to_string(),
            message: message.into(),
        }
    }

    /// An error in a file named by `key`, tagged with the scenario file and key.
    fn referenced(&self, key: &str, e: Error) -> Error {
        Error::Referenced {
            file: self.file.to_path_buf(),
            key: key.to_string(),
            inner: Box::new(e),
        }
    }

    fn required(&self, key: &str, v: Option<f64>, what: &str) -> Result<f64> {
        v.ok_or_else(|| self.invalid(key, format!("missing: expected {what}")))
    }

    fn positive(&self, key: &str, v: f64, unit: &str) -> Result<f64> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(self.invalid(key, format!("is {v}, expected a positive value in {unit}")))
        }
    }

    fn non_negative(&self, key: &str, v: f64, unit: &str) -> Result<f64> {
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(self.invalid(key, format!("is {v}, expected a value >= 0 in {unit}")))
        }
    }

    fn finite(&self, key: &str, v: f64, unit: &str) -> Result<f64> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.invalid(key, format!("is {v}, expected a finite value in {unit}")))
        }
    }

    fn read(&self, rel: &str) -> Result<(String, String)> {
        let path = self.dir.join(rel);
        let text = crate::error::read_text(&path)?;
        Ok((path.display().to_string(), text))
    }

    fn element(&self, key: &str, spec: &ElementSpec, spring: bool) -> Result<Element> {
        match spec {
            ElementSpec::Rate(r) => {
                if spring {
                    self.positive(key, *r, "N/m").map(Element::Linear)
                } else {
                    self.non_negative(key, *r, "N s/m").map(Element::Linear)
                }
            }
            ElementSpec::File(f) => {
                if let Some(name) = f.strip_prefix(presets::BUILTIN_PREFIX) {
                    return presets::builtin_curve(name)
                        .unwrap_or_else(|| {
                            Err(self.invalid(key, format!("no built-in curve `{name}`")))
                        })
                        .map(Element::Table);
                }
                let header = if spring { SPRING_HEADER } else { DAMPER_HEADER };
                self.read(f)
                    .and_then(|(name, text)| Curve::from_csv(&name, &text, header))
                    .map(Element::Table)
                    .map_err(|e| self.referenced(key, e))
            }
        }
    }

    fn axle(&self, key: &str, raw: &RawAxle) -> Result<Axle> {
        let k = |s: &str| format!("{key}.{s}");
        let spec = |s: &str, v: &Option<ElementSpec>| {
            v.clone().ok_or_else(|| {
                self.invalid(
                    &k(s),
                    "missing: expected a linear rate (number) or a CSV curve path (string)",
                )
            })
        };
        Ok(Axle {
            unsprung_mass: self.positive(
                &k("unsprung_mass"),
                self.required(&k("unsprung_mass"), raw.unsprung_mass, "a mass in kg")?,
                "kg",
            )?,
            tire_stiffness: self.positive(
                &k("tire_stiffness"),
                self.required(
                    &k("tire_stiffness"),
                    raw.tire_stiffness,
                    "a stiffness in N/m",
                )?,
                "N/m",
            )?,
            tire_damping: self.non_negative(
                &k("tire_damping"),
                raw.tire_damping.unwrap_or(0.0),
                "N s/m",
            )?,
            spring: self.element(&k("spring"), &spec("spring", &raw.spring)?, true)?,
            damper: self.element(&k("damper"), &spec("damper", &raw.damper)?, false)?,
        })
    }

    fn road(&self, raw: &RawRoad) -> Result<Road> {
        let kind = raw.kind.unwrap_or(RoadKind::Flat);
        let kind_name = match kind {
            RoadKind::Flat => "flat",
            RoadKind::SpeedBump => "speed_bump",
            RoadKind::Hole => "hole",
            RoadKind::Cobblestone => "cobblestone",
            RoadKind::Sine => "sine",
            RoadKind::Profile => "profile",
        };
        let allowed: &[&str] = match kind {
            RoadKind::Flat => &[],
            RoadKind::SpeedBump => &["length", "height"],
            RoadKind::Hole => &["length", "depth"],
            RoadKind::Cobblestone => &["stone_width", "gap", "depth", "length"],
            RoadKind::Sine => &["amplitude", "wavelength", "cycles"],
            RoadKind::Profile => &["file"],
        };
        let given: [(&str, bool); 9] = [
            ("length", raw.length.is_some()),
            ("height", raw.height.is_some()),
            ("depth", raw.depth.is_some()),
            ("stone_width", raw.stone_width.is_some()),
            ("gap", raw.gap.is_some()),
            ("amplitude", raw.amplitude.is_some()),
            ("wavelength", raw.wavelength.is_some()),
            ("cycles", raw.cycles.is_some()),
            ("file", raw.file.is_some()),
        ];
        for (key, present) in given {
            if present && !allowed.contains(&key) {
                return Err(self.invalid(
                    &format!("road.{key}"),
                    format!(
                        "is not a key of road kind `{kind_name}` (its keys: {})",
                        if allowed.is_empty() {
                            "none".to_string()
                        } else {
                            allowed.join(", ")
                        }
                    ),
                ));
            }
        }
        let need = |key: &str, v: Option<f64>, unit: &str| -> Result<f64> {
            let full = format!("road.{key}");
            let v = self.required(
                &full,
                v,
                &format!("a value in {unit} for road kind `{kind_name}`"),
            )?;
            self.positive(&full, v, unit)
        };
        let feature = match kind {
            RoadKind::Flat => Feature::Flat,
            RoadKind::SpeedBump => Feature::SpeedBump {
                length: need("length", raw.length, "m")?,
                height: need("height", raw.height, "m")?,
            },
            RoadKind::Hole => Feature::Hole {
                length: need("length", raw.length, "m")?,
                depth: need("depth", raw.depth, "m")?,
            },
            RoadKind::Cobblestone => Feature::Cobblestone {
                stone_width: self.positive(
                    "road.stone_width",
                    raw.stone_width.unwrap_or(0.1),
                    "m",
                )?,
                gap: self.positive("road.gap", raw.gap.unwrap_or(0.01), "m")?,
                depth: self.positive("road.depth", raw.depth.unwrap_or(0.01), "m")?,
                length: match raw.length {
                    Some(l) => self.positive("road.length", l, "m")?,
                    None => f64::INFINITY,
                },
            },
            RoadKind::Sine => Feature::Sine {
                amplitude: self.finite(
                    "road.amplitude",
                    self.required(
                        "road.amplitude",
                        raw.amplitude,
                        "a value in m for road kind `sine`",
                    )?,
                    "m",
                )?,
                wavelength: need("wavelength", raw.wavelength, "m")?,
                cycles: match raw.cycles {
                    Some(c) => self.positive("road.cycles", c, "wavelengths")?,
                    None => f64::INFINITY,
                },
            },
            RoadKind::Profile => {
                let file = raw.file.as_deref().ok_or_else(|| {
                    self.invalid(
                        "road.file",
                        "missing: expected the path of a CSV profile `distance_m,left_m[,right_m]`",
                    )
                })?;
                let load = || -> Result<Feature> {
                    let (name, text) = self.read(file)?;
                    let t = table::parse(&name, &text, &["distance_m", "left_m"], &["right_m"])?;
                    let x = &t.columns[0];
                    let left = Curve::new(&name, x.clone(), t.columns[1].clone())?;
                    let right = match t.columns.get(2) {
                        Some(r) => Curve::new(&name, x.clone(), r.clone())?,
                        None => left.clone(),
                    };
                    Ok(Feature::Profile { left, right })
                };
                load().map_err(|e| self.referenced("road.file", e))?
            }
        };
        let default_offset = match &feature {
            Feature::Cobblestone { stone_width, .. } => stone_width / 2.0,
            _ => 0.0,
        };
        Ok(Road {
            feature,
            start: self.finite("road.start", raw.start.unwrap_or(2.0), "m")?,
            side: match raw.side.unwrap_or(raw::SideName::Both) {
                raw::SideName::Both => Side::Both,
                raw::SideName::Left => Side::Left,
                raw::SideName::Right => Side::Right,
            },
            right_offset: self.finite(
                "road.right_offset",
                raw.right_offset.unwrap_or(default_offset),
                "m",
            )?,
        })
    }
}

/// Overlay `over` on `base`: every key given in `over` wins.
fn merge_axle(base: RawAxle, over: RawAxle) -> RawAxle {
    RawAxle {
        unsprung_mass: over.unsprung_mass.or(base.unsprung_mass),
        tire_stiffness: over.tire_stiffness.or(base.tire_stiffness),
        tire_damping: over.tire_damping.or(base.tire_damping),
        spring: over.spring.or(base.spring),
        damper: over.damper.or(base.damper),
    }
}

fn multiple_of(value: f64, step: f64) -> bool {
    let k = (value / step).round();
    k >= 1.0 && (k * step - value).abs() <= 1e-9 * value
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
        let de = toml::Deserializer::parse(text).map_err(|e| toml_error(None, e))?;
        let raw: RawScenario = serde_path_to_error::deserialize(de).map_err(|e| {
            let path = e.path().to_string();
            toml_error(Some(path), e.into_inner())
        })?;
        let cx = Ctx { file, dir };
        let mut rv = raw.vehicle;
        let preset = rv.preset.clone();
        if let Some(name) = &preset {
            let base = presets::preset(name).ok_or_else(|| {
                cx.invalid(
                    "vehicle.preset",
                    format!(
                        "unknown preset `{name}`, expected one of: {}",
                        presets::PRESET_NAMES.join(", ")
                    ),
                )
            })?;
            rv = raw::RawVehicle {
                preset: preset.clone(),
                sprung_mass: rv.sprung_mass.or(base.sprung_mass),
                cg_to_front: rv.cg_to_front.or(base.cg_to_front),
                cg_to_rear: rv.cg_to_rear.or(base.cg_to_rear),
                track: rv.track.or(base.track),
                height: rv.height.or(base.height),
                roll_inertia: rv.roll_inertia.or(base.roll_inertia),
                pitch_inertia: rv.pitch_inertia.or(base.pitch_inertia),
                gravity: rv.gravity.or(base.gravity),
                front: merge_axle(base.front, rv.front),
                rear: merge_axle(base.rear, rv.rear),
            };
        }
        let need = |key: &str, v: Option<f64>, unit: &str| -> Result<f64> {
            let v = cx.required(
                key,
                v,
                &format!("a value in {unit} (or a `vehicle.preset`)"),
            )?;
            cx.positive(key, v, unit)
        };
        let sprung_mass = need("vehicle.sprung_mass", rv.sprung_mass, "kg")?;
        let a1 = need("vehicle.cg_to_front", rv.cg_to_front, "m")?;
        let a2 = need("vehicle.cg_to_rear", rv.cg_to_rear, "m")?;
        let track = need("vehicle.track", rv.track, "m")?;
        let height = |what: &str| -> Result<f64> {
            let v = cx.required(
                "vehicle.height",
                rv.height,
                &format!("a height in m, needed for the Eq. (5) default of {what}"),
            )?;
            cx.positive("vehicle.height", v, "m")
        };
        let roll_inertia = match rv.roll_inertia {
            Some(v) => cx.positive("vehicle.roll_inertia", v, "kg m^2")?,
            None => roll_inertia_eq5(sprung_mass, track, height("vehicle.roll_inertia")?),
        };
        let pitch_inertia = match rv.pitch_inertia {
            Some(v) => cx.positive("vehicle.pitch_inertia", v, "kg m^2")?,
            None => pitch_inertia_eq5(sprung_mass, a1, a2, height("vehicle.pitch_inertia")?),
        };
        if let Some(h) = rv.height {
            cx.positive("vehicle.height", h, "m")?;
        }
        let vehicle = Vehicle {
            sprung_mass,
            cg_to_front: a1,
            cg_to_rear: a2,
            track,
            roll_inertia,
            pitch_inertia,
            gravity: cx.non_negative("vehicle.gravity", rv.gravity.unwrap_or(9.81), "m/s^2")?,
            front: cx.axle("vehicle.front", &rv.front)?,
            rear: cx.axle("vehicle.rear", &rv.rear)?,
        };

        let rs = raw.suspension;
        let stiffness = cx.positive(
            "suspension.stiffness_factor",
            rs.stiffness_factor.unwrap_or(1.0),
            "(a multiplier)",
        )?;
        let damping = cx.positive(
            "suspension.damping_factor",
            rs.damping_factor.unwrap_or(1.0),
            "(a multiplier)",
        )?;
        let suspension = Suspension {
            model: match rs.model.unwrap_or(raw::SuspensionModelName::Nonlinear) {
                raw::SuspensionModelName::Nonlinear => SuspensionModel::Nonlinear,
                raw::SuspensionModelName::Linear => SuspensionModel::Linear,
            },
            factors: Factors {
                front_stiffness: stiffness,
                rear_stiffness: stiffness,
                front_damping: damping,
                rear_damping: damping,
            },
            kinematics: match rs.kinematics.unwrap_or(raw::KinematicsName::SmallAngle) {
                raw::KinematicsName::SmallAngle => Kinematics::SmallAngle,
                raw::KinematicsName::Exact => Kinematics::Exact,
            },
        };

        let road = cx.road(&raw.road)?;

        let rr = raw.run;
        let speed_kmh = cx.non_negative(
            "run.speed_kmh",
            cx.required("run.speed_kmh", rr.speed_kmh, "a speed in km/h")?,
            "km/h",
        )?;
        let duration = cx.positive(
            "run.duration",
            cx.required("run.duration", rr.duration, "a simulated time in s")?,
            "s",
        )?;
        let step = cx.positive("run.step", rr.step.unwrap_or(1.0e-4), "s")?;
        let output_step = cx.positive("run.output_step", rr.output_step.unwrap_or(1.0e-3), "s")?;
        if !multiple_of(output_step, step) {
            return Err(cx.invalid(
                "run.output_step",
                format!("is {output_step} s, expected a whole multiple of run.step = {step} s"),
            ));
        }
        if !multiple_of(duration, step) {
            return Err(cx.invalid(
                "run.duration",
                format!("is {duration} s, expected a whole multiple of run.step = {step} s"),
            ));
        }
        let initial = match rr
            .initial
            .unwrap_or(InitialSpec::Named(InitialName::Static))
        {
            InitialSpec::Named(InitialName::Static) => Initial::Static,
            InitialSpec::Named(InitialName::Zero) => Initial::Zero,
            InitialSpec::Displacements(v) => {
                let arr: [f64; DOF] = v.as_slice().try_into().map_err(|_| {
                    cx.invalid(
                        "run.initial",
                        format!(
                            "has {} values, expected 7: [x1, x2, x3, x4, xp, theta1, theta2]",
                            v.len()
                        ),
                    )
                })?;
                for x in arr {
                    cx.finite("run.initial", x, "m or rad")?;
                }
                Initial::Displacements(arr)
            }
        };

        let name = raw.name.unwrap_or_else(|| {
            file.file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "scenario".into())
        });
        if name.is_empty() || name.contains(['/', '\\']) || name == "." || name == ".." {
            return Err(cx.invalid("name", format!("`{name}` cannot name an output directory")));
        }
        let comfort_point = match raw.comfort.point {
            Some([x, y]) => [
                cx.finite("comfort.point", x, "m")?,
                cx.finite("comfort.point", y, "m")?,
            ],
            None => [0.0, 0.0],
        };
        Ok(Scenario {
            comfort_point,
            name,
            description: raw.description,
            source: file.to_path_buf(),
            preset,
            vehicle,
            suspension,
            road,
            run: RunSettings {
                speed_kmh,
                duration,
                step,
                output_step,
                initial,
                history_format: rr.history_format.unwrap_or_default(),
            },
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

    /// The model this scenario simulates.
    pub fn model(&self) -> Model {
        Model::new(
            self.effective_vehicle(),
            self.road.clone(),
            self.suspension.kinematics,
            self.run.speed(),
        )
    }
}
