//! The paper's light truck in its two load states (paper Section 3), with the shipped
//! representative curves embedded in the binary so that a preset scenario runs from anywhere.
//!
//! A preset is a `[vehicle]` table written in TOML, exactly as a user would write it. The user's
//! `[vehicle]` table is laid over it key by key ([`overlay`]) before the result is deserialised
//! once, so a new vehicle key needs no merge code.

use super::raw::RawVehicle;
use super::ScaledInertias;
use crate::curve::{Curve, DAMPER_HEADER, SPRING_HEADER, STOP_HEADER};
use crate::error::Result;

/// The keys both load states share: geometry, tyres, the embedded curves and the stops.
///
/// The stops and the tyre radius are representative, not the paper's (its model has neither):
/// a 0.38 m tyre radius (a 7.50 R16 light-truck tyre); bump stops 0.25 m into compression from
/// the springs' free length and rebound stops at the free length, which leaves the loaded truck
/// (static deflections about 0.18 m front, 0.13 m rear) 0.07 m and 0.12 m of bump travel and the
/// unloaded one more, as on a real truck.
const LIGHT_TRUCK: &str = r#"
track = 1.7
height = 2.19

[front]
unsprung_mass = 30.0
tire_stiffness = 1.0e6
tire_damping = 500.0
spring = "builtin:front_spring"
damper = "builtin:front_damper"
tire_radius = 0.38
bump_stop = { at = -0.25, force = "builtin:bump_stop" }
rebound_stop = { at = 0.0, force = "builtin:rebound_stop" }

[rear]
unsprung_mass = 60.0
tire_stiffness = 2.0e6
tire_damping = 1000.0
spring = "builtin:rear_spring"
damper = "builtin:rear_damper"
tire_radius = 0.38
bump_stop = { at = -0.25, force = "builtin:bump_stop" }
rebound_stop = { at = 0.0, force = "builtin:rebound_stop" }
"#;

/// Each preset: its name and the keys it adds to [`LIGHT_TRUCK`]. Inertias are the values the
/// paper adopts (within 0.4 % of its Eq. (5)).
const PRESETS: [(&str, &str); 2] = [
    (
        "light-truck-unloaded",
        r#"
sprung_mass = 3240.0
cg_to_front = 1.218
cg_to_rear = 2.682
roll_inertia = 2084.0
pitch_inertia = 7138.0
"#,
    ),
    (
        "light-truck-loaded",
        r#"
sprung_mass = 9700.0
cg_to_front = 2.613
cg_to_rear = 1.287
roll_inertia = 6240.0
pitch_inertia = 20432.0
"#,
    ),
];

/// Names accepted by `vehicle.preset`.
pub const PRESET_NAMES: [&str; PRESETS.len()] = {
    let mut names = [""; PRESETS.len()];
    let mut i = 0;
    while i < PRESETS.len() {
        names[i] = PRESETS[i].0;
        i += 1;
    }
    names
};

/// Embedded curve tables: (name used in `ElementSpec::File` as `builtin:<name>`, CSV text).
const BUILTIN_CURVES: [(&str, &str); 6] = [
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
    ("bump_stop", include_str!("../../curves/bump_stop.csv")),
    (
        "rebound_stop",
        include_str!("../../curves/rebound_stop.csv"),
    ),
];

/// Prefix marking an embedded curve in an [`ElementSpec::File`](super::raw::ElementSpec::File).
pub const BUILTIN_PREFIX: &str = "builtin:";

/// The embedded curve `name` (e.g. `front_spring`), if there is one. Each is parsed once per
/// process (a sweep validates the scenario of every case, and parsing a table costs more than
/// the rest of that validation).
pub fn builtin_curve(name: &str) -> Option<Result<Curve>> {
    static PARSED: std::sync::OnceLock<Vec<Result<Curve, String>>> = std::sync::OnceLock::new();
    let parsed = PARSED.get_or_init(|| {
        BUILTIN_CURVES
            .iter()
            .map(|(n, text)| {
                let header = if n.ends_with("spring") {
                    SPRING_HEADER
                } else if n.ends_with("stop") {
                    STOP_HEADER
                } else {
                    DAMPER_HEADER
                };
                Curve::from_csv(&format!("{BUILTIN_PREFIX}{n}"), text, header)
                    .map_err(|e| e.to_string())
            })
            .collect()
    });
    let k = BUILTIN_CURVES.iter().position(|(n, _)| *n == name)?;
    // An embedded table that does not parse cannot happen in a tested build; it is still an
    // error, not a panic.
    Some(parsed[k].clone().map_err(|message| crate::Error::Table {
        source_name: format!("{BUILTIN_PREFIX}{name}"),
        row: None,
        message,
    }))
}

/// The preset's `[vehicle]` table, or `None` for an unknown name. The error (embedded text that
/// is not TOML) cannot happen in a tested build.
pub fn preset(name: &str) -> Option<Result<toml::Table, toml::de::Error>> {
    let (_, own) = PRESETS.iter().find(|(n, _)| *n == name)?;
    let table = || -> Result<toml::Table, toml::de::Error> {
        let mut table: toml::Table = LIGHT_TRUCK.parse()?;
        overlay(&mut table, &own.parse()?);
        Ok(table)
    };
    Some(table())
}

/// A preset's sprung mass (kg) and roll and pitch inertias (kg m^2), from its `[vehicle]` table
/// ([`preset`]); `None` where the table lacks one (no preset does).
pub fn inertias_of(table: &toml::Table) -> Option<[f64; 3]> {
    let get = |key: &str| table.get(key).and_then(toml::Value::as_float);
    Some([
        get("sprung_mass")?,
        get("roll_inertia")?,
        get("pitch_inertia")?,
    ])
}

/// Where the user's `[vehicle]` table `written` overrides the preset's sprung mass and not an
/// inertia, that inertia of `rv` (the preset with `written` laid over it) becomes the preset's
/// `own` inertia times the mass ratio, I = I_preset (m / m_preset): the radius of gyration
/// sqrt(I / m) is kept. `None` when nothing was scaled: the mass not written, equal to the
/// preset's, or not a positive number (which validation reports), or both inertias written.
pub fn scale_inertias(
    own: Option<[f64; 3]>,
    written: &toml::Table,
    rv: &mut RawVehicle,
) -> Option<ScaledInertias> {
    let [preset_mass, roll, pitch] = own?;
    if !written.contains_key("sprung_mass") {
        return None;
    }
    let m = rv.sprung_mass?;
    if !(m.is_finite() && m > 0.0) || m == preset_mass {
        return None;
    }
    let ratio = m / preset_mass;
    let scale = |key: &str, preset: f64, value: &mut Option<f64>| {
        if written.contains_key(key) {
            return None;
        }
        *value = Some(preset * ratio);
        Some(preset)
    };
    let roll = scale("roll_inertia", roll, &mut rv.roll_inertia);
    let pitch = scale("pitch_inertia", pitch, &mut rv.pitch_inertia);
    (roll.is_some() || pitch.is_some()).then_some(ScaledInertias {
        preset_mass,
        ratio,
        roll,
        pitch,
    })
}

/// Lay `over` on `base` key by key: a key of `over` replaces the same key of `base`, except that
/// two tables (`front`, `rear`) are overlaid in turn, recursively.
pub fn overlay(base: &mut toml::Table, over: &toml::Table) {
    for (key, value) in over {
        match (base.get_mut(key), value) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => overlay(b, o),
            _ => {
                base.insert(key.clone(), value.clone());
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::raw::ElementSpec;

    fn vehicle(table: toml::Table) -> RawVehicle {
        toml::Value::Table(table).try_into().unwrap()
    }

    #[test]
    fn every_preset_is_a_valid_vehicle_table_with_builtin_curves() {
        for name in PRESET_NAMES {
            let v = vehicle(preset(name).unwrap().unwrap());
            for axle in [&v.front, &v.rear] {
                assert!(axle.unsprung_mass.is_some() && axle.tire_stiffness.is_some());
                for spec in [&axle.spring, &axle.damper] {
                    let Some(ElementSpec::File(f)) = spec else {
                        panic!("{name}: not a file: {spec:?}")
                    };
                    let curve = f.strip_prefix(BUILTIN_PREFIX).unwrap();
                    builtin_curve(curve).unwrap().unwrap();
                }
            }
        }
    }

    #[test]
    fn presets_carry_the_papers_numbers() {
        // Paper Section 3: m_p, a1, a2, I_xx, I_yy of each load state.
        let want = [
            (
                "light-truck-unloaded",
                [3240.0, 1.218, 2.682, 2084.0, 7138.0],
            ),
            (
                "light-truck-loaded",
                [9700.0, 2.613, 1.287, 6240.0, 20432.0],
            ),
        ];
        for (name, [mp, a1, a2, ixx, iyy]) in want {
            let v = vehicle(preset(name).unwrap().unwrap());
            assert_eq!(v.sprung_mass, Some(mp), "{name}");
            assert_eq!(v.cg_to_front, Some(a1), "{name}");
            assert_eq!(v.cg_to_rear, Some(a2), "{name}");
            assert_eq!(v.roll_inertia, Some(ixx), "{name}");
            assert_eq!(v.pitch_inertia, Some(iyy), "{name}");
            assert_eq!((v.track, v.height), (Some(1.7), Some(2.19)), "{name}");
            assert_eq!(v.front.tire_damping, Some(500.0));
            assert_eq!(v.rear.tire_stiffness, Some(2.0e6));
        }
        assert!(preset("light-truck").is_none());
    }

    #[test]
    fn overlay_replaces_leaves_and_merges_tables() {
        let mut base: toml::Table = "a = 1\n[front]\nx = 1\ny = 2\n".parse().unwrap();
        let over: toml::Table = "b = 3\n[front]\ny = 5\n".parse().unwrap();
        overlay(&mut base, &over);
        let want: toml::Table = "a = 1\nb = 3\n[front]\nx = 1\ny = 5\n".parse().unwrap();
        assert_eq!(base, want);
    }
}
