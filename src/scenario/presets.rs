//! The paper's light truck in its two load states (paper Section 3), with the shipped
//! representative curves embedded in the binary so that a preset scenario runs from anywhere.

use super::raw::{ElementSpec, RawAxle, RawVehicle};
use crate::curve::{Curve, DAMPER_HEADER, SPRING_HEADER};
use crate::error::Result;

/// Names accepted by `vehicle.preset`.
pub const PRESET_NAMES: [&str; 2] = ["light-truck-unloaded", "light-truck-loaded"];

/// Embedded curve tables: (name used in `ElementSpec::File` as `builtin:<name>`, CSV text).
const BUILTIN_CURVES: [(&str, &str); 4] = [
    (
        "front_spring",
        include_str!("../../curves/front_spring.csv"),
    ),
    ("rear_spring", include_str!("../../curves/rear_spring.csv")),
    (
        "front_damper",
        include_str!("../../curves/front_damper.csv"),
    ),
    ("rear_damper", include_str!("../../curves/rear_damper.csv")),
];

/// Prefix marking an embedded curve in an [`ElementSpec::File`].
pub const BUILTIN_PREFIX: &str = "builtin:";

/// The embedded curve `name` (e.g. `front_spring`), if there is one.
pub fn builtin_curve(name: &str) -> Option<Result<Curve>> {
    BUILTIN_CURVES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(n, text)| {
            let header = if n.ends_with("spring") {
                SPRING_HEADER
            } else {
                DAMPER_HEADER
            };
            Curve::from_csv(&format!("{BUILTIN_PREFIX}{n}"), text, header)
        })
}

fn axle(front: bool) -> RawAxle {
    let (m, kt, ct, tag) = if front {
        (30.0, 1.0e6, 500.0, "front")
    } else {
        (60.0, 2.0e6, 1000.0, "rear")
    };
    RawAxle {
        unsprung_mass: Some(m),
        tire_stiffness: Some(kt),
        tire_damping: Some(ct),
        spring: Some(ElementSpec::File(format!("{BUILTIN_PREFIX}{tag}_spring"))),
        damper: Some(ElementSpec::File(format!("{BUILTIN_PREFIX}{tag}_damper"))),
    }
}

/// The preset's vehicle table, or `None` for an unknown name. Inertias are the values the paper
/// adopts (within 0.4 % of its Eq. (5)).
pub fn preset(name: &str) -> Option<RawVehicle> {
    let (mp, a1, a2, ixx, iyy) = match name {
        "light-truck-unloaded" => (3240.0, 1.218, 2.682, 2084.0, 7138.0),
        "light-truck-loaded" => (9700.0, 2.613, 1.287, 6240.0, 20432.0),
        _ => return None,
    };
    Some(RawVehicle {
        preset: Some(name.to_string()),
        sprung_mass: Some(mp),
        cg_to_front: Some(a1),
        cg_to_rear: Some(a2),
        track: Some(1.7),
        height: Some(2.19),
        roll_inertia: Some(ixx),
        pitch_inertia: Some(iyy),
        gravity: Some(9.81),
        front: axle(true),
        rear: axle(false),
    })
}
