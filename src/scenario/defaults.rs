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

/// `suspension.model`.
pub const SUSPENSION_MODEL: SuspensionModel = SuspensionModel::Nonlinear;
/// `suspension.stiffness_factor`: multiplier of both springs' forces (dimensionless).
pub const STIFFNESS_FACTOR: f64 = 1.0;
/// `suspension.damping_factor`: multiplier of both dampers' forces (dimensionless).
pub const DAMPING_FACTOR: f64 = 1.0;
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
/// `run.output_step`: history sampling interval, s.
pub const RUN_OUTPUT_STEP: f64 = 1.0e-3;
/// `run.initial`.
pub const RUN_INITIAL: Initial = Initial::Static;
/// `run.history_format`.
pub const HISTORY_FORMAT: HistoryFormat = HistoryFormat::Csv;

/// `comfort.point`: `[x, y]` in chassis coordinates, m (the centre of mass).
pub const COMFORT_POINT: [f64; 2] = [0.0, 0.0];
