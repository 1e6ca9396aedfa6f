//! Validation of the serde mirror ([`super::raw`]) into the domain types: one function per TOML
//! table, each naming the key path of anything missing or out of range.

use super::files::FileCache;
use super::raw::{
    road_kind_keys, ElementSpec, InitialName, InitialSpec, RawAxle, RawComfort, RawRoad, RawRun,
    RawSuspension, RawVehicle, RoadKind,
};
use super::raw::{DurationSpec, RawMetrics, WindowSpec};
use super::raw::{RawTire, StopSpec};
use super::{
    defaults, presets, Enveloping, Factors, Initial, MetricsWindow, RunSettings, SeatPoint,
    Suspension,
};
use crate::curve::{Curve, Element, DAMPER_HEADER, SPRING_HEADER, STOP_HEADER};
use crate::error::{Error, Result};
use crate::model::vehicle::{pitch_inertia_eq5, roll_inertia_eq5};
use crate::model::{Axle, Contact, Feature, Road, Stop, Vehicle, DOF};
use crate::numtext;
use crate::roadgen::iso8608::{Class, Iso8608, Level, CLASS_NAMES};
use std::path::{Path, PathBuf};

/// The position keys of a `[comfort] points` entry, in the order messages list them.
const SEAT_KEYS: [&str; 3] = ["behind_front_axle", "left_of_centre", "above_cg"];

/// Where a scenario comes from: its file (named in messages) and the directory its relative
/// paths resolve against.
pub(super) struct Ctx<'a> {
    pub file: &'a Path,
    pub dir: &'a Path,
    /// Where curve and profile files are read through, if anywhere (else from disk each time).
    pub files: Option<&'a FileCache>,
}

impl<'a> Ctx<'a> {
    pub fn new(file: &'a Path, dir: &'a Path, files: Option<&'a FileCache>) -> Ctx<'a> {
        Ctx { file, dir, files }
    }
    pub fn invalid(&self, key: &str, message: impl Into<String>) -> Error {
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

    /// The path `rel` resolves to.
    fn path(&self, rel: &str) -> PathBuf {
        self.dir.join(rel)
    }

    /// The curve file `rel`, read as a table with `header` (through the cache, if any).
    fn curve(&self, rel: &str, header: [&'static str; 2]) -> Result<Curve> {
        match self.files {
            Some(cache) => cache.curve(&self.path(rel), header),
            None => self
                .read(rel)
                .and_then(|(name, text)| Curve::from_csv(&name, &text, header)),
        }
    }

    fn read(&self, rel: &str) -> Result<(String, std::sync::Arc<str>)> {
        let path = self.path(rel);
        let text = match self.files {
            Some(cache) => cache.read(&path)?,
            None => crate::error::read_text(&path)?.into(),
        };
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
                let (curve, source) = match f.strip_prefix(presets::BUILTIN_PREFIX) {
                    Some(name) => (
                        presets::builtin_curve(name).unwrap_or_else(|| {
                            Err(self.invalid(key, format!("no built-in curve `{name}`")))
                        })?,
                        f.clone(),
                    ),
                    None => {
                        let header = if spring { SPRING_HEADER } else { DAMPER_HEADER };
                        let curve = self.curve(f, header).map_err(|e| self.referenced(key, e))?;
                        (curve, self.path(f).display().to_string())
                    }
                };
                check_non_decreasing(&curve, spring).map_err(|message| {
                    self.referenced(
                        key,
                        Error::Table {
                            source_name: source,
                            row: None,
                            message,
                        },
                    )
                })?;
                Ok(Element::Table(curve))
            }
        }
    }

    /// `[tire]`: the contact model and the enveloping.
    pub fn tire(&self, rt: &RawTire) -> Result<(Contact, Enveloping)> {
        Ok((
            rt.contact.unwrap_or(defaults::TIRE_CONTACT),
            rt.enveloping.unwrap_or(defaults::TIRE_ENVELOPING),
        ))
    }

    /// `[vehicle]`, its preset (if any) already merged in.
    pub fn vehicle(
        &self,
        rv: &RawVehicle,
        tire_contact: Contact,
        enveloping: Enveloping,
    ) -> Result<Vehicle> {
        let need = |key: &str, v: Option<f64>, unit: &str| -> Result<f64> {
            let v = self.required(
                key,
                v,
                &format!("a value in {unit} (or a `vehicle.preset`)"),
            )?;
            self.positive(key, v, unit)
        };
        let sprung_mass = need("vehicle.sprung_mass", rv.sprung_mass, "kg")?;
        let a1 = need("vehicle.cg_to_front", rv.cg_to_front, "m")?;
        let a2 = need("vehicle.cg_to_rear", rv.cg_to_rear, "m")?;
        let track = need("vehicle.track", rv.track, "m")?;
        let height = |what: &str| -> Result<f64> {
            let v = self.required(
                "vehicle.height",
                rv.height,
                &format!("a height in m, needed for the Eq. (5) default of {what}"),
            )?;
            self.positive("vehicle.height", v, "m")
        };
        let roll_inertia = match rv.roll_inertia {
            Some(v) => self.positive("vehicle.roll_inertia", v, "kg m^2")?,
            None => roll_inertia_eq5(sprung_mass, track, height("vehicle.roll_inertia")?),
        };
        let pitch_inertia = match rv.pitch_inertia {
            Some(v) => self.positive("vehicle.pitch_inertia", v, "kg m^2")?,
            None => pitch_inertia_eq5(sprung_mass, a1, a2, height("vehicle.pitch_inertia")?),
        };
        if let Some(h) = rv.height {
            self.positive("vehicle.height", h, "m")?;
        }
        Ok(Vehicle {
            sprung_mass,
            cg_to_front: a1,
            cg_to_rear: a2,
            track,
            roll_inertia,
            pitch_inertia,
            gravity: self.non_negative(
                "vehicle.gravity",
                rv.gravity.unwrap_or(defaults::GRAVITY),
                "m/s^2",
            )?,
            front: self.axle("vehicle.front", &rv.front, enveloping)?,
            rear: self.axle("vehicle.rear", &rv.rear, enveloping)?,
            tire_contact,
        })
    }

    /// `[vehicle.front]` or `[vehicle.rear]`, at key path `key`.
    fn axle(&self, key: &str, raw: &RawAxle, enveloping: Enveloping) -> Result<Axle> {
        let k = |s: &str| format!("{key}.{s}");
        let spec = |s: &str, v: &Option<ElementSpec>| {
            v.clone().ok_or_else(|| {
                self.invalid(
                    &k(s),
                    "missing: expected a linear rate (number) or a CSV curve path (string)",
                )
            })
        };
        let bump_stop = self.stop(&k("bump_stop"), &raw.bump_stop)?;
        let rebound_stop = self.stop(&k("rebound_stop"), &raw.rebound_stop)?;
        if let (Some(b), Some(r)) = (&bump_stop, &rebound_stop) {
            if r.at <= b.at {
                return Err(self.invalid(
                    &k("rebound_stop.at"),
                    format!(
                        "is {} m, expected more than the bump stop's `at` = {} m (deflection is \
                         extension +: the rebound stop sits above the bump stop)",
                        r.at, b.at
                    ),
                ));
            }
        }
        let tire_radius =
            match raw.tire_radius {
                Some(r) => {
                    let r = self.positive(&k("tire_radius"), r, "m")?;
                    if r > crate::model::road::envelope::MAX_RADIUS {
                        return Err(self.invalid(
                            &k("tire_radius"),
                            format!(
                                "is {r} m, expected at most {} m (the largest road-vehicle \
                                 tyres, on mining haul trucks, are about 2 m in radius; is the \
                                 value in mm?)",
                                crate::model::road::envelope::MAX_RADIUS
                            ),
                        ));
                    }
                    Some(r)
                }
                None if enveloping == Enveloping::RollingCircle => return Err(self.invalid(
                    &k("tire_radius"),
                    "missing: `tire.enveloping = \"rolling-circle\"` needs the tyre radius in m",
                )),
                None => None,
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
                raw.tire_damping.unwrap_or(defaults::TIRE_DAMPING),
                "N s/m",
            )?,
            spring: self.element(&k("spring"), &spec("spring", &raw.spring)?, true)?,
            damper: self.element(&k("damper"), &spec("damper", &raw.damper)?, false)?,
            bump_stop,
            rebound_stop,
            tire_radius,
        })
    }

    /// A travel stop at key path `key`.
    fn stop(&self, key: &str, spec: &Option<StopSpec>) -> Result<Option<Stop>> {
        let raw = match spec {
            None | Some(StopSpec::None) => return Ok(None),
            Some(StopSpec::Stop(raw)) => raw,
        };
        let at = self.finite(
            &format!("{key}.at"),
            self.required(
                &format!("{key}.at"),
                raw.at,
                "the suspension deflection in m where the stop touches (extension +)",
            )?,
            "m",
        )?;
        let fkey = format!("{key}.force");
        let force = match &raw.force {
            None => {
                return Err(self.invalid(
                    &fkey,
                    "missing: expected a rate in N/m (number) or a CSV table \
                     `penetration_m,force_n` (string)",
                ))
            }
            Some(ElementSpec::Rate(r)) => Element::Linear(self.positive(&fkey, *r, "N/m")?),
            Some(ElementSpec::File(f)) => {
                let curve = match f.strip_prefix(presets::BUILTIN_PREFIX) {
                    Some(name) => presets::builtin_curve(name).unwrap_or_else(|| {
                        Err(self.invalid(&fkey, format!("no built-in curve `{name}`")))
                    })?,
                    None => self
                        .curve(f, STOP_HEADER)
                        .map_err(|e| self.referenced(&fkey, e))?,
                };
                check_stop_table(&curve).map_err(|m| {
                    self.referenced(
                        &fkey,
                        Error::Table {
                            source_name: self.path(f).display().to_string(),
                            row: None,
                            message: m,
                        },
                    )
                })?;
                Element::Table(curve)
            }
        };
        Ok(Some(Stop { at, force }))
    }

    /// `[suspension]`.
    pub fn suspension(&self, rs: &RawSuspension) -> Result<Suspension> {
        let stiffness = self.positive(
            "suspension.stiffness_factor",
            rs.stiffness_factor.unwrap_or(defaults::STIFFNESS_FACTOR),
            "(a multiplier)",
        )?;
        let damping = self.positive(
            "suspension.damping_factor",
            rs.damping_factor.unwrap_or(defaults::DAMPING_FACTOR),
            "(a multiplier)",
        )?;
        Ok(Suspension {
            model: rs.model.unwrap_or(defaults::SUSPENSION_MODEL),
            factors: Factors {
                front_stiffness: stiffness,
                rear_stiffness: stiffness,
                front_damping: damping,
                rear_damping: damping,
            },
            kinematics: rs.kinematics.unwrap_or(defaults::KINEMATICS),
            stiffness_scaling: rs.stiffness_scaling.unwrap_or(defaults::STIFFNESS_SCALING),
            linear_fit: rs.linear_fit.unwrap_or(defaults::LINEAR_FIT),
        })
    }

    /// `[road]`; `written` is the table as written, which tells the keys the user gave; `track`
    /// (m) is the vehicle's, which the isotropic coherence of a generated road needs. Returns
    /// the road, for a profile the path of its file, and for a generated road its parameters.
    pub fn road(
        &self,
        raw: &RawRoad,
        written: &toml::Table,
        track: f64,
    ) -> Result<(Road, Option<PathBuf>, Option<Iso8608>)> {
        let kind = raw.kind.unwrap_or(defaults::ROAD_KIND);
        let def = kind.def();
        let kind_name = kind.name();
        for key in road_kind_keys() {
            if written.contains_key(key) && !def.keys.contains(&key) {
                return Err(self.invalid(
                    &format!("road.{key}"),
                    format!(
                        "is not a key of road kind `{kind_name}` (its keys: {})",
                        if def.keys.is_empty() {
                            "none".to_string()
                        } else {
                            def.keys.join(", ")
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
        let mut file = None;
        let mut generator = None;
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
                    raw.stone_width.unwrap_or(defaults::COBBLESTONE_STONE_WIDTH),
                    "m",
                )?,
                gap: self.positive(
                    "road.gap",
                    raw.gap.unwrap_or(defaults::COBBLESTONE_GAP),
                    "m",
                )?,
                depth: self.positive(
                    "road.depth",
                    raw.depth.unwrap_or(defaults::COBBLESTONE_DEPTH),
                    "m",
                )?,
                length: match raw.length {
                    Some(l) => self.positive("road.length", l, "m")?,
                    None => defaults::COBBLESTONE_LENGTH,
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
                    None => defaults::SINE_CYCLES,
                },
            },
            RoadKind::Profile => {
                let rel = raw.file.as_deref().ok_or_else(|| {
                    self.invalid(
                        "road.file",
                        "missing: expected the path of a CSV profile `distance_m,left_m[,right_m]`",
                    )
                })?;
                let load = || -> Result<Feature> {
                    let (name, text) = self.read(rel)?;
                    Feature::profile_from_csv(&name, &text)
                };
                let feature = load().map_err(|e| self.referenced("road.file", e))?;
                file = Some(self.path(rel));
                feature
            }
            RoadKind::Iso8608 => {
                let spec = self.iso8608(raw)?;
                let t = spec.generate(track);
                let name = format!("{} (road.kind = \"iso8608\")", self.file.display());
                let feature = Feature::Profile {
                    left: Curve::new(&name, t.distance.clone(), t.left)?.into(),
                    right: Curve::new(&name, t.distance, t.right)?.into(),
                };
                generator = Some(spec);
                feature
            }
        };
        let default_offset = defaults::right_offset(&feature);
        let road = Road {
            feature,
            start: self.finite("road.start", raw.start.unwrap_or(defaults::ROAD_START), "m")?,
            side: raw.side.unwrap_or(defaults::ROAD_SIDE),
            right_offset: self.finite(
                "road.right_offset",
                raw.right_offset.unwrap_or(default_offset),
                "m",
            )?,
        };
        Ok((road, file, generator))
    }

    /// The keys of `kind = "iso8608"`.
    fn iso8608(&self, raw: &RawRoad) -> Result<Iso8608> {
        let level = match (&raw.class, raw.gd_n0) {
            (Some(_), Some(_)) => {
                return Err(self.invalid(
                    "road.gd_n0",
                    "is given together with road.class: give one of them",
                ))
            }
            (None, None) => {
                return Err(self.invalid(
                    "road.class",
                    "missing: expected an ISO 8608 class A .. H (or road.gd_n0 in m^3)",
                ))
            }
            (Some(c), None) => Level::Class(Class::from_name(c).ok_or_else(|| {
                self.invalid(
                    "road.class",
                    format!("is `{c}`, expected one of {}", CLASS_NAMES.join(", ")),
                )
            })?),
            (None, Some(g)) => Level::GdN0(self.positive("road.gd_n0", g, "m^3")?),
        };
        let waviness = raw.waviness.unwrap_or(defaults::ISO8608_WAVINESS);
        let (w_lo, w_hi) = crate::roadgen::iso8608::WAVINESS_RANGE;
        if !(w_lo..=w_hi).contains(&waviness) {
            return Err(self.invalid(
                "road.waviness",
                format!(
                    "is {waviness}, expected the exponent w of Gd(n) = Gd(n0) (n/n0)^-w from \
                     {w_lo} to {w_hi} (ISO 8608 takes 2; measured roads lie between about 1.5 \
                     and 3.5)"
                ),
            ));
        }
        let n_min = self.positive(
            "road.n_min",
            raw.n_min.unwrap_or(defaults::ISO8608_N_MIN),
            "cycles/m",
        )?;
        let n_max = self.positive(
            "road.n_max",
            raw.n_max.unwrap_or(defaults::ISO8608_N_MAX),
            "cycles/m",
        )?;
        if n_min >= n_max {
            return Err(self.invalid(
                "road.n_min",
                format!("is {n_min} cycles/m, expected less than road.n_max = {n_max} cycles/m"),
            ));
        }
        let length = self.positive(
            "road.length",
            raw.length.unwrap_or(defaults::ISO8608_LENGTH),
            "m",
        )?;
        let finest = 1.0 / (defaults::ISO8608_SAMPLES_PER_WAVELENGTH * n_max);
        let spacing = match raw.spacing {
            Some(h) => self.positive("road.spacing", h, "m")?,
            None => finest,
        };
        if spacing > finest * (1.0 + 1e-9) {
            return Err(self.invalid(
                "road.n_max",
                format!(
                    "is {n_max} cycles/m, more than road.spacing = {spacing} m resolves: at most \
                     1 / ({} spacing) = {} cycles/m",
                    defaults::ISO8608_SAMPLES_PER_WAVELENGTH,
                    1.0 / (defaults::ISO8608_SAMPLES_PER_WAVELENGTH * spacing)
                ),
            ));
        }
        if length / spacing > defaults::ISO8608_MAX_SAMPLES {
            return Err(self.invalid(
                "road.spacing",
                format!(
                    "gives {} samples over road.length = {} m, more than the {} allowed",
                    numtext::cell((length / spacing).ceil()),
                    numtext::cell(length),
                    numtext::cell(defaults::ISO8608_MAX_SAMPLES)
                ),
            ));
        }
        let seed = match raw.seed {
            None => defaults::ISO8608_SEED,
            Some(s) => u64::try_from(s).map_err(|_| {
                self.invalid("road.seed", format!("is {s}, expected an integer >= 0"))
            })?,
        };
        let coherence = raw.coherence.unwrap_or(defaults::ISO8608_COHERENCE);
        let spec = Iso8608 {
            level,
            waviness,
            n_min,
            n_max,
            length,
            spacing,
            seed,
            coherence,
        };
        let spec_rms = spec.target_rms();
        let max_rms = crate::roadgen::iso8608::MAX_RMS;
        if spec_rms.is_nan() || spec_rms > max_rms {
            let level_key = match level {
                Level::Class(_) => "road.class",
                Level::GdN0(_) => "road.gd_n0",
            };
            return Err(self.invalid(
                "road.n_min",
                format!(
                    "is {n_min} cycles/m: with {level_key}, road.waviness = {waviness} and \
                     road.n_max = {n_max} cycles/m the road's PSD integrates to an r.m.s. \
                     elevation of {spec_rms:.3e} m, more than the {max_rms} m a road may have \
                     (a larger road.n_min, a smaller waviness or a lower class)"
                ),
            ));
        }
        Ok(spec)
    }

    /// `[run]`; `road` and `wheelbase` (m) give the time of `duration = "road"`.
    pub fn run(&self, rr: &RawRun, road: &Road, wheelbase: f64) -> Result<RunSettings> {
        let speed_kmh = self.non_negative(
            "run.speed_kmh",
            self.required("run.speed_kmh", rr.speed_kmh, "a speed in km/h")?,
            "km/h",
        )?;
        let step = self.positive("run.step", rr.step.unwrap_or(defaults::RUN_STEP), "s")?;
        let output_step = self.positive(
            "run.output_step",
            rr.output_step.unwrap_or(defaults::RUN_OUTPUT_STEP),
            "s",
        )?;
        let spec = rr.duration.ok_or_else(|| {
            self.invalid(
                "run.duration",
                "missing: expected a simulated time in s or \"road\"",
            )
        })?;
        let (duration, settle) = match spec {
            DurationSpec::Seconds(d) => {
                if rr.settle.is_some() {
                    return Err(self.invalid(
                        "run.settle",
                        "applies only with run.duration = \"road\"; remove it, or give \
                         run.duration = \"road\"",
                    ));
                }
                (self.positive("run.duration", d, "s")?, None)
            }
            DurationSpec::Road => {
                let settle = self.non_negative(
                    "run.settle",
                    rr.settle.unwrap_or(defaults::RUN_SETTLE),
                    "s",
                )?;
                let end = self.road_end(road, wheelbase, speed_kmh / 3.6)?;
                (road_duration(end + settle, step, output_step), Some(settle))
            }
        };
        let integrator = rr.integrator.unwrap_or(defaults::RUN_INTEGRATOR);
        // RK4 steps exactly to the end; the adaptive method ends where it is told, and both
        // sample their outputs on any grid.
        // A message about a key the file leaves out says that its value is the default.
        let unset = |key: &str| match key {
            "run.step" if rr.step.is_none() => {
                format!(" (run.step is not set: {step} s is its default)")
            }
            "run.output_step" if rr.output_step.is_none() => {
                format!(" (run.output_step is not set: {output_step} s is its default)")
            }
            _ => String::new(),
        };
        if integrator == crate::integrate::Method::Rk4 && !multiple_of(duration, step) {
            return Err(self.invalid(
                "run.duration",
                format!(
                    "is {duration} s, expected a whole multiple of run.step = {step} s{}",
                    unset("run.step")
                ),
            ));
        }
        if let Some((key, message)) = run_size_problem(duration, step, output_step, integrator) {
            return Err(self.invalid(key, message + &unset(key)));
        }
        let adaptive = crate::integrate::dopri5::Settings {
            rtol: self.positive("run.rtol", rr.rtol.unwrap_or(defaults::RUN_RTOL), "")?,
            atol: self.positive(
                "run.atol",
                rr.atol.unwrap_or(defaults::RUN_ATOL),
                "m, rad, m/s or rad/s",
            )?,
            max_step: self.positive(
                "run.max_step",
                rr.max_step.unwrap_or(defaults::RUN_MAX_STEP),
                "s",
            )?,
        };
        if adaptive.rtol < 1e-13 {
            return Err(self.invalid(
                "run.rtol",
                format!(
                    "is {:e}, below what double precision can resolve; expected at least 1e-13",
                    adaptive.rtol
                ),
            ));
        }
        let initial = match &rr.initial {
            None => defaults::RUN_INITIAL,
            Some(InitialSpec::Named(InitialName::Static)) => Initial::Static,
            Some(InitialSpec::Named(InitialName::Zero)) => Initial::Zero,
            Some(InitialSpec::Displacements(v)) => {
                let arr: [f64; DOF] = v.as_slice().try_into().map_err(|_| {
                    self.invalid(
                        "run.initial",
                        format!(
                            "has {} values, expected 7: [x1, x2, x3, x4, xp, theta1, theta2]",
                            v.len()
                        ),
                    )
                })?;
                for x in arr {
                    self.finite("run.initial", x, "m or rad")?;
                }
                let names = ["x1", "x2", "x3", "x4", "xp", "theta1", "theta2"];
                for (k, x) in arr.iter().enumerate() {
                    let (bound, unit) = if k < 5 {
                        (defaults::MAX_INITIAL_DISPLACEMENT, "m")
                    } else {
                        (defaults::MAX_INITIAL_ANGLE, "rad")
                    };
                    if x.abs() > bound {
                        return Err(self.invalid(
                            "run.initial",
                            format!(
                                "{} = {} {unit} is not a plausible starting displacement: \
                                 expected displacements within +-{bound} m and angles within \
                                 +-{} rad (the static equilibrium is a few centimetres from \
                                 zero; initial = \"static\" starts there)",
                                names[k],
                                numtext::cell(*x),
                                defaults::MAX_INITIAL_ANGLE
                            ),
                        ));
                    }
                }
                Initial::Displacements(arr)
            }
        };
        Ok(RunSettings {
            speed_kmh,
            duration,
            settle,
            step,
            output_step,
            integrator,
            adaptive,
            initial,
            history_format: rr.history_format.unwrap_or(defaults::HISTORY_FORMAT),
        })
    }

    /// The time (s) at which the rear wheels leave the last road feature, for
    /// `run.duration = "road"` at `speed` (m/s).
    fn road_end(&self, road: &Road, wheelbase: f64, speed: f64) -> Result<f64> {
        let key = "run.duration";
        let end = road.feature_end().ok_or_else(|| {
            self.invalid(
                key,
                "is \"road\", but the road is flat (road.kind = \"flat\"): there is no road to \
                 cover; give a simulated time in s",
            )
        })?;
        if !end.is_finite() {
            return Err(self.invalid(
                key,
                "is \"road\", but the road never ends (road.length or road.cycles is not set, so \
                 infinite): give the road a length, or a simulated time in s",
            ));
        }
        if speed <= 0.0 {
            return Err(self.invalid(
                key,
                "is \"road\", but run.speed_kmh is 0: a vehicle at rest never leaves the road; \
                 give a speed > 0 or a simulated time in s",
            ));
        }
        // The rear axle is a wheelbase behind the front one (paper Fig. 4).
        let t = (end + wheelbase).max(0.0) / speed;
        if !t.is_finite() {
            return Err(self.invalid(
                key,
                format!(
                    "is \"road\", but at run.speed_kmh = {} km/h the rear wheels would leave the \
                     road after {t} s: give a larger speed or a simulated time in s",
                    speed * 3.6
                ),
            ));
        }
        Ok(t)
    }

    /// `[metrics] window` of a run of `run` on `road` (`generator`: the road's generator, whose
    /// fades the road window leaves out), the vehicle's `wheelbase` in m.
    pub fn window(
        &self,
        raw: &RawMetrics,
        road: &Road,
        generator: Option<&Iso8608>,
        wheelbase: f64,
        run: &RunSettings,
    ) -> Result<MetricsWindow> {
        let key = "metrics.window";
        let end = run.duration;
        let spec = match &raw.window {
            Some(w) => w.clone(),
            None => match road.feature {
                Feature::Profile { .. } => WindowSpec::Road,
                _ => WindowSpec::Run,
            },
        };
        let written = raw.window.is_some();
        let (from, to) = match spec {
            WindowSpec::Run => (0.0, end),
            WindowSpec::Interval { from, to } => {
                let from = self.finite("metrics.window.from", from, "s")?;
                let to = self.finite("metrics.window.to", to, "s")?;
                if from < 0.0 || to > end * (1.0 + 1e-12) || from >= to {
                    return Err(self.invalid(
                        key,
                        format!(
                            "is {{ from = {from}, to = {to} }} s, expected 0 <= from < to <= \
                             {end} s (run.duration)"
                        ),
                    ));
                }
                (from, to)
            }
            WindowSpec::Road => {
                let trim = generator.map_or(0.0, |g| g.fade_length());
                match road_window(road, trim, wheelbase, run) {
                    // The default takes the stretch of the road the run drives...
                    Ok((t0, t1)) if !written && t0 < end => (t0, t1.min(end)),
                    // ...or, where all four wheels are never on the road within the run (a
                    // profile shorter than the wheelbase, a run that ends before the rear
                    // wheels reach it, a vehicle at rest), the whole run.
                    Ok(_) | Err(_) if !written => (0.0, end),
                    Ok((t0, t1)) if t1 <= end * (1.0 + 1e-12) => (t0, t1),
                    Ok((t0, t1)) => {
                        return Err(self.invalid(
                            key,
                            format!(
                                "is \"road\": all four wheels are on the road from {} s to {} s, \
                                 but run.duration is {end} s; give run.duration = \"road\" (or a \
                                 longer time), or metrics.window = \"run\"",
                                numtext::cell(t0),
                                numtext::cell(t1)
                            ),
                        ))
                    }
                    Err(why) => {
                        return Err(self.invalid(
                            key,
                            format!("is \"road\", but {why}; give \"run\" or an interval"),
                        ))
                    }
                }
            }
        };
        Ok(MetricsWindow { from, to })
    }

    /// `[comfort] points` (or the one-point shorthand `point = [behind_front_axle,
    /// left_of_centre]`, named `point`, at `above_cg = 0`), each converted to the centre-of-mass
    /// frame of a vehicle whose front axle is `cg_to_front` (m) ahead of its centre of mass:
    /// x = cg_to_front - behind_front_axle (forward +), y = left_of_centre, z = above_cg.
    pub fn comfort_points(&self, raw: &RawComfort, cg_to_front: f64) -> Result<Vec<SeatPoint>> {
        let list = match (&raw.points, raw.point) {
            (Some(_), Some(_)) => {
                return Err(self.invalid(
                    "comfort.point",
                    "give either `point` (one point) or `points`, not both",
                ))
            }
            (None, None) => return Ok(Vec::new()),
            (None, Some([b, y])) => {
                let b = self.finite("comfort.point", b, "m (behind the front axle)")?;
                return Ok(vec![SeatPoint {
                    name: "point".into(),
                    x: cg_to_front - b,
                    y: self.finite("comfort.point", y, "m (left of the centre line)")?,
                    z: 0.0,
                    behind_front_axle: b,
                }]);
            }
            (Some(list), None) => list,
        };
        let mut out: Vec<SeatPoint> = Vec::new();
        for (i, p) in list.iter().enumerate() {
            let key = |k: &str| format!("comfort.points[{i}].{k}");
            for (old, p_old) in [("x", &p.x), ("y", &p.y), ("z", &p.z)] {
                if p_old.is_some() {
                    return Err(self.invalid(
                        &key(old),
                        format!(
                            "is no longer a key: points are placed in the body, not from the \
                             centre of mass (which moves with the payload); give `{}`, `{}` \
                             and `{}` instead (m; from the former keys: {} = cg_to_front - x, \
                             {} = y, {} = z)",
                            SEAT_KEYS[0],
                            SEAT_KEYS[1],
                            SEAT_KEYS[2],
                            SEAT_KEYS[0],
                            SEAT_KEYS[1],
                            SEAT_KEYS[2]
                        ),
                    ));
                }
            }
            let name = p
                .name
                .clone()
                .ok_or_else(|| self.invalid(&key("name"), "missing: expected a name"))?;
            let plain = name
                .chars()
                .next()
                .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
                && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
            if !plain {
                return Err(self.invalid(
                    &key("name"),
                    format!(
                        "`{name}` is not a plain identifier (letters, digits and `_`, not \
                         starting with a digit): it names output columns"
                    ),
                ));
            }
            if out.iter().any(|q| q.name == name) {
                return Err(
                    self.invalid(&key("name"), format!("`{name}` is used by another point"))
                );
            }
            let coordinate = |k: &str, v: Option<f64>, what: &str| -> Result<f64> {
                let v = self.required(&key(k), v, &format!("a distance in m {what}"))?;
                self.finite(&key(k), v, "m")
            };
            let b = coordinate(
                SEAT_KEYS[0],
                p.behind_front_axle,
                "behind the front axle (rearward +)",
            )?;
            out.push(SeatPoint {
                x: cg_to_front - b,
                y: coordinate(
                    SEAT_KEYS[1],
                    p.left_of_centre,
                    "left of the centre line (left +)",
                )?,
                z: coordinate(SEAT_KEYS[2], p.above_cg, "above the centre of mass (up +)")?,
                behind_front_axle: b,
                name,
            });
        }
        Ok(out)
    }

    /// The top-level `name`, by default the scenario file's stem.
    pub fn name(&self, name: Option<String>) -> Result<String> {
        let name = name.unwrap_or_else(|| {
            self.file
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| defaults::NAME_FALLBACK.into())
        });
        if name.is_empty() || name.contains(['/', '\\']) || name == "." || name == ".." {
            return Err(self.invalid("name", format!("`{name}` cannot name an output directory")));
        }
        if name.contains('\0') {
            return Err(self.invalid(
                "name",
                format!(
                    "`{}` contains a NUL byte, which no directory name may hold",
                    name.escape_debug()
                ),
            ));
        }
        // NAME_MAX of the usual file systems (ext4, APFS, NTFS in UTF-16 units, at least).
        const MAX_NAME_BYTES: usize = 255;
        if name.len() > MAX_NAME_BYTES {
            return Err(self.invalid(
                "name",
                format!(
                    "is {} bytes long; an output directory name has at most {MAX_NAME_BYTES}",
                    name.len()
                ),
            ));
        }
        Ok(name)
    }
}

/// The most RK4 steps a run may take (`run.duration / run.step`): hours of computing already.
pub const MAX_STEPS: f64 = 1e10;

/// The most rows a history may have (`run.duration / run.output_step`): tens of gigabytes.
pub const MAX_OUTPUT_ROWS: f64 = 1e9;

/// The key and message of a run too long to compute or to write: more than [`MAX_STEPS`] RK4
/// steps (with `rk4`; the adaptive method has its own limit of steps), or a history of more
/// than [`MAX_OUTPUT_ROWS`] rows. Both values are positive and finite here (an overflowing ratio
/// is +inf, which is too many).
pub(super) fn run_size_problem(
    duration: f64,
    step: f64,
    output_step: f64,
    integrator: crate::integrate::Method,
) -> Option<(&'static str, String)> {
    let steps = (duration / step).round();
    if integrator == crate::integrate::Method::Rk4 && steps > MAX_STEPS {
        return Some((
            "run.step",
            format!(
                "is {step} s: run.duration = {duration} s takes {steps:e} RK4 steps, more than \
                 the {MAX_STEPS:e} allowed"
            ),
        ));
    }
    let rows = (duration / output_step + 1e-9).floor() + 1.0;
    if rows > MAX_OUTPUT_ROWS {
        return Some((
            "run.output_step",
            format!(
                "is {output_step} s: run.duration = {duration} s gives a history of {rows:e} \
                 rows, more than the {MAX_OUTPUT_ROWS:e} allowed"
            ),
        ));
    }
    None
}

/// The times `(t0, t1)` (s, `0 <= t0 < t1`) during which all four wheels of a vehicle of
/// `wheelbase` (m) driving at `run`'s speed are on the road section of `road`, `trim` metres
/// cut off each end of it (a generated road's fades): from the rear wheels' arrival on the
/// section to the front wheels' departure. Else why there are none.
fn road_window(
    road: &Road,
    trim: f64,
    wheelbase: f64,
    run: &RunSettings,
) -> std::result::Result<(f64, f64), String> {
    let Some((a, b)) = road.common_section(trim) else {
        return Err("the road is flat".into());
    };
    if !b.is_finite() {
        return Err("the road never ends (road.length or road.cycles is not set)".into());
    }
    let speed = run.speed();
    if speed <= 0.0 {
        return Err("run.speed_kmh is 0: the wheels never drive the road".into());
    }
    // The rear axle is a wheelbase behind the front one (paper Fig. 4).
    let (t0, t1) = ((a + wheelbase) / speed, b / speed);
    if t0 >= t1 || t1 <= 0.0 {
        return Err(format!(
            "the road section [{}, {}] m is shorter than the wheelbase ({wheelbase} m): all four \
             wheels are never on it",
            numtext::cell(a),
            numtext::cell(b)
        ));
    }
    Ok((t0.max(0.0), t1))
}

/// `run.duration = "road"`: the time `t` (s) rounded up to a whole number of output steps and
/// then of RK4 steps, so that the history's last row is the end of the run and RK4 steps
/// exactly to it, whichever integrator runs it; at least one output step.
pub(super) fn road_duration(t: f64, step: f64, output_step: f64) -> f64 {
    // 1e-9 of a step absorbs the rounding of a time that is already on the grid.
    let rows = (t / output_step - 1e-9).ceil().max(1.0);
    let d = times(rows, output_step);
    if multiple_of(d, step) {
        d
    } else {
        times((d / step - 1e-9).ceil(), step)
    }
}

/// `k * step` for a whole `k`, as `k / (1 / step)` when `1 / step` is a whole number (a step of
/// 1e-3 s gives 14.354 s for k = 14354, not 14.354000000000001).
fn times(k: f64, step: f64) -> f64 {
    let per_second = (1.0 / step).round();
    if per_second >= 1.0 && (per_second * step - 1.0).abs() <= 1e-12 {
        k / per_second
    } else {
        k * step
    }
}

pub(super) fn multiple_of(value: f64, step: f64) -> bool {
    let k = (value / step).round();
    k >= 1.0 && (k * step - value).abs() <= 1e-9 * value
}

/// At most this many decreasing segments are listed in a message (then a count of the rest).
const LISTED_SEGMENTS: usize = 3;

/// The segments of `c` along which its force decreases, as "data rows i and i + 1 (x a -> b
/// unit, force c -> d N)" (1-based data rows, the header and comments not counted), at most
/// [`LISTED_SEGMENTS`] of them and the number of the others; `None` when there are none.
fn decreasing_rows(c: &Curve, x_name: &str, unit: &str) -> Option<String> {
    let all: Vec<usize> = c.decreasing_segments().collect();
    let (x, y) = (c.x(), c.y());
    let listed: Vec<String> = all
        .iter()
        .take(LISTED_SEGMENTS)
        .map(|&i| {
            format!(
                "data rows {} and {} ({x_name} {} -> {} {unit}, force_n {} -> {} N)",
                i + 1,
                i + 2,
                numtext::cell(x[i]),
                numtext::cell(x[i + 1]),
                numtext::cell(y[i]),
                numtext::cell(y[i + 1])
            )
        })
        .collect();
    let mut text = listed.first()?.clone();
    for l in &listed[1..] {
        text += "; ";
        text += l;
    }
    if all.len() > LISTED_SEGMENTS {
        text += &format!(" and {} more", all.len() - LISTED_SEGMENTS);
    }
    Some(text)
}

/// A spring (`spring`) or damper table must be non-decreasing: a stable passive element pushes
/// back harder the further it is deflected (or the faster it moves).
fn check_non_decreasing(c: &Curve, spring: bool) -> std::result::Result<(), String> {
    let (x_name, unit) = if spring {
        (SPRING_HEADER[0], "m")
    } else {
        (DAMPER_HEADER[0], "m/s")
    };
    let Some(rows) = decreasing_rows(c, x_name, unit) else {
        return Ok(());
    };
    let rule = if spring {
        "a spring's force must be non-decreasing in its deflection. Signs: deflection is \
         extension + (compression -) and force is tension + (compression -), so a \
         compressed spring has a negative deflection and a negative force, more negative the \
         more it is compressed (e.g. -0.1 m, -10000 N then 0.1 m, 10000 N)"
    } else {
        "a damper's force must be non-decreasing in its velocity. Signs: velocity is the \
         extension rate (+ extending, - compressing) and force is tension + (compression -), \
         so a damper in compression has a negative velocity and a negative force (e.g. \
         -1 m/s, -2600 N then 1 m/s, 5000 N)"
    };
    Err(format!("force_n decreases between {rows}: {rule}"))
}

/// A stop table's own rules: it starts at (0, 0) and its force is >= 0 and non-decreasing.
fn check_stop_table(c: &Curve) -> std::result::Result<(), String> {
    let (x, y) = (c.x(), c.y());
    if x[0] != 0.0 || y[0] != 0.0 {
        return Err(format!(
            "the first row is ({}, {}), expected 0,0: no force at first touch",
            x[0], y[0]
        ));
    }
    if let Some(rows) = decreasing_rows(c, STOP_HEADER[0], "m") {
        return Err(format!(
            "force_n decreases between {rows}: a stop's force must be non-decreasing in its \
             penetration. Signs: a stop table is penetration into the stop (m, >= 0, from \
             first touch) against the force it pushes back with (N, >= 0), for a bump stop \
             and a rebound stop alike"
        ));
    }
    Ok(())
}
