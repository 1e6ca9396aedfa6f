//! Scenario files: TOML in, validated domain types out.
//!
//! [`Scenario::from_file`] parses the TOML into the serde mirror of [`raw`], merges the vehicle
//! preset ([`presets`]), loads the curve and profile tables (paths relative to the scenario file)
//! and checks every value once (`validate`), filling in [`defaults`]. The simulation core never
//! sees TOML.

pub mod defaults;
mod files;
pub mod names;
mod overrides;
pub mod presets;
pub mod raw;
mod validate;

pub use files::FileCache;
pub use overrides::ScenarioSource;

use crate::error::{Error, Result};
use crate::model::{Kinematics, Road, Vehicle, DOF};
use crate::named::named_enum;
use crate::output::HistoryFormat;
use raw::{RawScenario, RawVehicle};
use std::path::{Path, PathBuf};
use validate::Ctx;

named_enum! {
    /// Suspension element model (`suspension.model`).
    pub enum SuspensionModel: "suspension model" {
        /// The tabulated curves.
        Nonlinear = "nonlinear",
        /// Each curve replaced by its least-squares slope through the origin.
        Linear = "linear",
    }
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

named_enum! {
    /// How a stiffness factor scales a spring (`suspension.stiffness_scaling`).
    pub enum StiffnessScaling: "stiffness scaling" {
        /// `F'(d) = factor F(d)` (paper Fig. 8): the free length stays, so the ride height
        /// changes with the factor.
        FreeLength = "free-length",
        /// `F'(d) = F(d_s) + factor (F(d) - F(d_s))`, with `d_s` the axle's static deflection
        /// at factor 1: the preload is adjusted so that the vehicle keeps its ride height.
        RideHeight = "ride-height",
    }
}

named_enum! {
    /// Which straight line replaces a curve with `model = "linear"` (`suspension.linear_fit`).
    pub enum LinearFit: "linear fit" {
        /// The least-squares slope through the origin over the table's points (the paper's
        /// "equivalent" coefficient, [`Element::equivalent_rate`]).
        Table = "table",
        /// The tangent at the static state: a spring becomes the tangent line of its curve at
        /// the axle's static deflection `d_s` (`F(d_s) + k (d - d_s)`, so the ride height is
        /// kept), a damper its tangent rate at zero velocity (through the origin). At a
        /// breakpoint the tangent is the mean of the two one-sided slopes.
        RideHeight = "ride-height",
    }
}

named_enum! {
    /// How the spectral method linearises the nonlinear elements (`spectral.linearisation`).
    pub enum SpectralLinearisation: "spectral linearisation" {
        /// Each element replaced by its gain for the Gaussian motion it sees, `E[F']`, at the
        /// fixed point of the spectral solution ([`crate::analysis::statistical`]).
        Statistical = "statistical",
        /// Each element's tangent at the static equilibrium.
        Tangent = "tangent",
    }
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
    /// How the stiffness factors scale the springs.
    pub stiffness_scaling: StiffnessScaling,
    /// Which line replaces each curve with `model = "linear"`.
    pub linear_fit: LinearFit,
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
    /// Simulated time, s (> 0; with RK4 a whole multiple of `step`). With
    /// `duration = "road"` the time computed from the road (see [`RunSettings::settle`]).
    pub duration: f64,
    /// With `duration = "road"`, the time after the rear wheels leave the last road feature,
    /// s (>= 0; default 2): the duration is that time rounded up to a whole number of output
    /// steps and then of RK4 steps. `None` for a duration given in seconds.
    pub settle: Option<f64>,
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
    /// Number of RK4 steps: exact, as validation bounds it (at most 1e10).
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
        if let Some((key, message)) =
            validate::run_size_problem(run.duration, run.step, run.output_step, method)
        {
            return Err(Error::Invalid {
                file: self.source.clone(),
                key: key.into(),
                message: format!("{message} (with --integrator {})", method.name()),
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
    /// When the scenario overrides the preset's `sprung_mass` and not its inertias: how the
    /// preset's inertias were scaled to the new mass.
    pub scaled_inertias: Option<ScaledInertias>,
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
    /// Where `vdyn frf` reports the vertical acceleration: `[x, y]` in the centre-of-mass frame
    /// (m, x forward from the centre of mass, y to the left) of the first of `comfort_points`
    /// (`[comfort] point` is a one-point shorthand), or the centre of mass.
    pub comfort_point: [f64; 2],
    /// `[comfort] points`: the seat points evaluated by ISO 2631-1 (empty: none).
    pub comfort_points: Vec<SeatPoint>,
    /// `[tire] enveloping`.
    pub enveloping: Enveloping,
    /// `[metrics] window`, resolved to times of this run.
    pub metrics_window: MetricsWindow,
    /// For a generated road (`kind = "iso8608"`), its parameters; `road.feature` holds the
    /// generated profile (see [`crate::roadgen`]).
    pub road_generator: Option<crate::roadgen::Iso8608>,
    /// `[spectral] linearisation`.
    pub spectral_linearisation: SpectralLinearisation,
}

/// A preset's inertias scaled to the sprung mass a scenario gives it: I = I_preset m / m_preset
/// for each inertia the scenario does not write, so that the radii of gyration sqrt(I / m) stay
/// the preset's (a heavier body of the same shape).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScaledInertias {
    /// The preset's sprung mass, kg.
    pub preset_mass: f64,
    /// The scenario's sprung mass over the preset's (> 0, not 1).
    pub ratio: f64,
    /// The preset's `roll_inertia`, kg m^2, if it was scaled (`None`: the scenario writes it).
    pub roll: Option<f64>,
    /// The preset's `pitch_inertia`, kg m^2, if it was scaled (`None`: the scenario writes it).
    pub pitch: Option<f64>,
}

/// `[metrics] window`: the interval of the run over which the summary's r.m.s. values,
/// comfort metrics and dynamic load coefficients are taken, s (`0 <= from < to <= duration`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct MetricsWindow {
    /// Start, s.
    #[serde(rename = "from_s")]
    pub from: f64,
    /// End, s.
    #[serde(rename = "to_s")]
    pub to: f64,
}

impl MetricsWindow {
    /// Whether time `t` (s) lies in the window (to 1e-9 s, so that a bound on a step's time
    /// holds that step).
    #[inline(always)]
    pub fn holds(&self, t: f64) -> bool {
        t >= self.from - 1e-9 && t <= self.to + 1e-9
    }
}

/// A point of the chassis where ride comfort is evaluated (a seat). It is written in the body
/// (`behind_front_axle`, `left_of_centre`, `above_cg`) and held here in the centre-of-mass frame
/// of the model (paper Eq. (2): x forward, y left, z up), `x = cg_to_front - behind_front_axle`,
/// so that it stays at the same physical place when the payload moves the centre of mass.
#[derive(Debug, Clone, PartialEq)]
pub struct SeatPoint {
    /// Name: a plain identifier (letters, digits, `_`; not starting with a digit), unique.
    pub name: String,
    /// Forward of the centre of mass, m.
    pub x: f64,
    /// To the left of it (and of the centre line), m.
    pub y: f64,
    /// Above it, m.
    pub z: f64,
    /// Behind the front axle, m (rearward +), as written.
    pub behind_front_axle: f64,
}

named_enum! {
    /// How a tyre follows the road's shape (`[tire] enveloping`).
    #[derive(Default)]
    pub enum Enveloping: "enveloping" {
        /// Point contact: the wheel follows the road elevation under it (the paper's).
        #[default]
        None = "none",
        /// The wheel follows the lowest point of a rigid circle of the axle's `tire_radius`
        /// rolling on its track.
        RollingCircle = "rolling-circle",
    }
}

impl Scenario {
    /// Read and validate a scenario file.
    pub fn from_file(path: &Path) -> Result<Scenario> {
        let text = crate::error::read_text(path)?;
        let dir = path.parent().unwrap_or(Path::new("."));
        Scenario::from_toml(&text, path, dir)
    }

    /// Validate scenario `text` given in memory; relative paths (curve and profile files)
    /// resolve against `base_dir`, and messages name it `<string>`.
    pub fn from_toml_str(text: &str, base_dir: &Path) -> Result<Scenario> {
        Scenario::from_toml(text, Path::new("<string>"), base_dir)
    }

    /// Validate scenario `text`; `file` names it in messages (and gives the default name),
    /// relative paths resolve against `dir`.
    pub fn from_toml(text: &str, file: &Path, dir: &Path) -> Result<Scenario> {
        let (raw, written) = parse_text(text, file)?;
        Scenario::from_raw(raw, &written, Ctx::new(file, dir, None))
    }

    /// [`Scenario::from_toml`] reading the curve and profile files through `files`, which reads
    /// each file once and hands out the same text afterwards.
    pub fn from_toml_cached(
        text: &str,
        file: &Path,
        dir: &Path,
        files: &FileCache,
    ) -> Result<Scenario> {
        let (raw, written) = parse_text(text, file)?;
        Scenario::from_raw(raw, &written, Ctx::new(file, dir, Some(files)))
    }

    /// Validate a scenario given as a TOML table (a file's text already parsed, perhaps with
    /// keys set), exactly as its text would be; messages name keys without lines.
    pub fn from_table(
        table: &toml::Table,
        file: &Path,
        dir: &Path,
        files: Option<&FileCache>,
    ) -> Result<Scenario> {
        let raw: RawScenario = serde_path_to_error::deserialize(toml::Value::Table(table.clone()))
            .map_err(|e| {
                let path = e.path().to_string();
                toml_error(file, Some(path), e.into_inner())
            })?;
        Scenario::from_raw(raw, table, Ctx::new(file, dir, files))
    }

    /// Validate the typed mirror `raw` of the TOML; `written` is the same TOML untyped, which
    /// tells which keys were written (for the preset overlay and the road).
    fn from_raw(raw: RawScenario, written: &toml::Table, cx: Ctx) -> Result<Scenario> {
        let file = cx.file;
        let toml_error = |path: Option<String>, e: toml::de::Error| toml_error(file, path, e);
        let table = |key: &str| match written.get(key) {
            Some(toml::Value::Table(t)) => t.clone(),
            _ => toml::Table::new(),
        };
        let preset = raw.vehicle.preset.clone();
        let mut scaled_inertias = None;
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
                let own = presets::inertias_of(&base);
                let written = table("vehicle");
                presets::overlay(&mut base, &written);
                let mut rv =
                    serde_path_to_error::deserialize::<_, RawVehicle>(toml::Value::Table(base))
                        .map_err(|e| {
                            let path = format!("vehicle.{}", e.path());
                            toml_error(Some(path), e.into_inner())
                        })?;
                scaled_inertias = presets::scale_inertias(own, &written, &mut rv);
                rv
            }
        };
        let (contact, enveloping) = cx.tire(&raw.tire)?;
        let vehicle = cx.vehicle(&rv, contact, enveloping)?;
        let suspension = cx.suspension(&raw.suspension)?;
        let (road, road_file, road_generator) =
            cx.road(&raw.road, &table("road"), vehicle.track)?;
        let run = cx.run(&raw.run, &road, vehicle.wheelbase())?;
        let metrics_window = cx.window(
            &raw.metrics,
            &road,
            road_generator.as_ref(),
            vehicle.wheelbase(),
            &run,
        )?;
        let name = cx.name(raw.name)?;
        let comfort_points = cx.comfort_points(&raw.comfort, vehicle.cg_to_front)?;
        let comfort_point = comfort_points
            .first()
            .map_or(defaults::COMFORT_POINT, |p| [p.x, p.y]);
        Ok(Scenario {
            metrics_window,
            comfort_point,
            comfort_points,
            enveloping,
            name,
            description: raw.description,
            source: file.to_path_buf(),
            preset,
            scaled_inertias,
            vehicle,
            suspension,
            road,
            road_file,
            run,
            road_generator,
            spectral_linearisation: raw
                .spectral
                .linearisation
                .unwrap_or(defaults::SPECTRAL_LINEARISATION),
        })
    }
}

/// A TOML error of scenario `file` at key path `path` (none, or the root, for a syntax error).
fn toml_error(file: &Path, path: Option<String>, e: toml::de::Error) -> Error {
    Error::Toml {
        file: file.to_path_buf(),
        key: path.filter(|p| !p.is_empty() && p != "."),
        message: e.to_string().trim_end().to_string(),
    }
}

/// Parse scenario text twice: typed, which names every unknown or mistyped key with its line
/// and column, and untyped, which tells which keys were written.
fn parse_text(text: &str, file: &Path) -> Result<(RawScenario, toml::Table)> {
    let de = toml::Deserializer::parse(text).map_err(|e| toml_error(file, None, e))?;
    let raw: RawScenario = serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        toml_error(file, Some(path), e.into_inner())
    })?;
    let written: toml::Table = text.parse().map_err(|e| toml_error(file, None, e))?;
    Ok((raw, written))
}
