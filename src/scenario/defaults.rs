//! Every default value of the scenario format, in one place. `docs/scenarios.md` states each of
//! them; a test (`tests/scenario_format.rs`) checks that the docs and these constants agree.

use super::{Initial, SuspensionModel};
use crate::model::{Feature, Kinematics, Side};
use crate::output::HistoryFormat;

/// `name` when the scenario file has no stem to take it from.
pub const NAME_FALLBACK: &str = "scenario";

/// `vehicle.gravity`: gravitational acceleration, m/s^2.
pub const GRAVITY: f64 = 9.81;
/// `vehicle.front.tire_damping`, `vehicle.rear.tire_damping` without a preset: tyre damping,
/// N s/m.
pub const TIRE_DAMPING: f64 = 0.0;

/// `tire.contact`.
pub const TIRE_CONTACT: crate::model::Contact = crate::model::Contact::Unilateral;
/// `tire.enveloping`.
pub const TIRE_ENVELOPING: super::Enveloping = super::Enveloping::None;

/// `spectral.linearisation`.
pub const SPECTRAL_LINEARISATION: super::SpectralLinearisation =
    super::SpectralLinearisation::Statistical;

/// `suspension.model`.
pub const SUSPENSION_MODEL: SuspensionModel = SuspensionModel::Nonlinear;
/// `suspension.stiffness_factor`: multiplier of both springs' forces (dimensionless).
pub const STIFFNESS_FACTOR: f64 = 1.0;
/// `suspension.damping_factor`: multiplier of both dampers' forces (dimensionless).
pub const DAMPING_FACTOR: f64 = 1.0;
/// `suspension.stiffness_scaling`: the paper's F(d) x factor.
pub const STIFFNESS_SCALING: super::StiffnessScaling = super::StiffnessScaling::FreeLength;
/// `suspension.linear_fit`: the paper's least-squares slope over the table.
pub const LINEAR_FIT: super::LinearFit = super::LinearFit::Table;
/// `suspension.kinematics`.
pub const KINEMATICS: Kinematics = Kinematics::SmallAngle;

/// `road.kind`.
pub const ROAD_KIND: super::raw::RoadKind = super::raw::RoadKind::Flat;
/// `road.start`: distance the front axle travels before the feature begins, m.
pub const ROAD_START: f64 = 2.0;
/// `road.side`.
pub const ROAD_SIDE: Side = Side::Both;
/// `road.right_offset` for every kind but `cobblestone`: shift of the right track, m.
pub const RIGHT_OFFSET: f64 = 0.0;
/// `road.right_offset` for `cobblestone`, as a fraction of `stone_width` (dimensionless): the
/// right track's grooves sit half a stone after the left track's.
pub const COBBLESTONE_RIGHT_OFFSET_PER_STONE_WIDTH: f64 = 0.5;
/// `road.stone_width` of `cobblestone`, m.
pub const COBBLESTONE_STONE_WIDTH: f64 = 0.1;
/// `road.gap` of `cobblestone`: groove width, m.
pub const COBBLESTONE_GAP: f64 = 0.01;
/// `road.depth` of `cobblestone`: groove depth, m.
pub const COBBLESTONE_DEPTH: f64 = 0.01;
/// `road.length` of `cobblestone`, m: unbounded.
pub const COBBLESTONE_LENGTH: f64 = f64::INFINITY;
/// `road.cycles` of `sine`, wavelengths: unbounded.
pub const SINE_CYCLES: f64 = f64::INFINITY;

/// `road.waviness` of `iso8608`: the exponent w of Gd(n) = Gd(n0) (n / n0)^-w.
pub const ISO8608_WAVINESS: f64 = 2.0;
/// `road.n_min` of `iso8608`: lowest spatial frequency, cycles/m.
pub const ISO8608_N_MIN: f64 = 0.01;
/// `road.n_max` of `iso8608`: highest spatial frequency, cycles/m.
pub const ISO8608_N_MAX: f64 = 10.0;
/// `road.length` of `iso8608`: generated length from `road.start`, m.
pub const ISO8608_LENGTH: f64 = 200.0;
/// `road.seed` of `iso8608`.
pub const ISO8608_SEED: u64 = 1;
/// `road.coherence` of `iso8608`.
pub const ISO8608_COHERENCE: crate::roadgen::Coherence = crate::roadgen::Coherence::Isotropic;
/// `road.spacing` of `iso8608` is `1 / (ISO8608_SAMPLES_PER_WAVELENGTH n_max)` m, and no coarser.
pub const ISO8608_SAMPLES_PER_WAVELENGTH: f64 = crate::roadgen::iso8608::SAMPLES_PER_WAVELENGTH;
/// Most samples a generated road may have (`road.length / road.spacing`).
pub const ISO8608_MAX_SAMPLES: f64 = 2.0e7;

/// `road.right_offset` for `feature` when the scenario does not set it, m.
pub fn right_offset(feature: &Feature) -> f64 {
    match feature {
        Feature::Cobblestone { stone_width, .. } => {
            stone_width * COBBLESTONE_RIGHT_OFFSET_PER_STONE_WIDTH
        }
        _ => RIGHT_OFFSET,
    }
}

/// `run.step`: fixed RK4 step, s.
pub const RUN_STEP: f64 = 1.0e-4;
/// `run.settle`: time after the rear wheels leave the road with `run.duration = "road"`, s.
pub const RUN_SETTLE: f64 = 2.0;
/// `run.output_step`: history sampling interval, s.
pub const RUN_OUTPUT_STEP: f64 = 1.0e-3;
/// `run.integrator`.
pub const RUN_INTEGRATOR: crate::integrate::Method = crate::integrate::Method::Rk4;
/// `run.rtol`: relative tolerance of `dopri5` (dimensionless).
pub const RUN_RTOL: f64 = 1.0e-6;
/// `run.atol`: absolute tolerance of `dopri5` (m, rad, m/s, rad/s).
pub const RUN_ATOL: f64 = 1.0e-9;
/// `run.max_step`: largest step of `dopri5`, s.
pub const RUN_MAX_STEP: f64 = 0.01;
/// Largest displacement (m) `run.initial` may give a wheel or the platform: far beyond any road
/// vehicle's suspension travel and tyre deflection, from which a run can only diverge.
pub const MAX_INITIAL_DISPLACEMENT: f64 = 5.0;
/// Largest pitch or roll angle (rad) `run.initial` may give: 1 rad (57 degrees) is past
/// overturning, where the ride model means nothing.
pub const MAX_INITIAL_ANGLE: f64 = 1.0;
/// `run.initial`.
pub const RUN_INITIAL: Initial = Initial::Static;
/// `run.history_format`.
pub const HISTORY_FORMAT: HistoryFormat = HistoryFormat::Csv;

/// Where `vdyn frf` reports the vertical acceleration without `[comfort] point` or `points`:
/// `[x, y]` in the centre-of-mass frame, m (the centre of mass itself).
pub const COMFORT_POINT: [f64; 2] = [0.0, 0.0];
