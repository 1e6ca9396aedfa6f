//! How scenario and model values read in user-facing text: the TOML spellings, never Rust's
//! Debug forms. A choice (`nonlinear`, `small-angle`, `right`) reads as its name, from its one
//! definition (see `named_enum!`); a road feature reads as its key and values
//! (`hole 1 m x 0.15 m`).

use super::Scenario;
use crate::curve::Curve;
use crate::model::Feature;
use std::fmt;
use std::path::Path;

/// A road feature in words, with the profile's file when it is known: `hole 1 m x 0.15 m`,
/// `profile road.csv: 2001 points, distance [0, 100] m, elevation left [-0.01, 0.02] m,
/// right [-0.01, 0.02] m`. A profile is summarised, never listed.
#[derive(Debug, Clone, Copy)]
pub struct RoadLabel<'a> {
    /// The feature.
    pub feature: &'a Feature,
    /// The file a profile came from.
    pub file: Option<&'a Path>,
    /// The parameters a generated profile came from.
    pub generated: Option<&'a crate::roadgen::Iso8608>,
}

/// `lo..hi` of `v` (NaN-free: curves hold finite values only).
fn range(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
            (lo.min(x), hi.max(x))
        })
}

/// `length 3 m`, or `length unbounded` for an infinite length.
fn extent(f: &mut fmt::Formatter, key: &str, v: f64, unit: &str) -> fmt::Result {
    if v.is_finite() {
        write!(f, "{key} {v}{unit}")
    } else {
        write!(f, "{key} unbounded")
    }
}

fn profile(f: &mut fmt::Formatter, left: &Curve, right: &Curve) -> fmt::Result {
    let x = left.x();
    let (x0, x1) = range(x);
    let (l0, l1) = range(left.y());
    let (r0, r1) = range(right.y());
    // Terminal text: six significant digits (a generated elevation has 17).
    let n = crate::numtext::num;
    write!(
        f,
        "{} points, distance [{}, {}] m, elevation left [{}, {}] m, right [{}, {}] m",
        x.len(),
        n(x0),
        n(x1),
        n(l0),
        n(l1),
        n(r0),
        n(r1)
    )
}

impl fmt::Display for RoadLabel<'_> {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self.feature {
            Feature::Flat => f.write_str("flat"),
            Feature::SpeedBump { length, height } => {
                write!(f, "speed_bump {length} m x {height} m")
            }
            Feature::Hole { length, depth } => write!(f, "hole {length} m x {depth} m"),
            Feature::Cobblestone {
                stone_width,
                gap,
                depth,
                length,
            } => {
                write!(
                    f,
                    "cobblestone stone_width {stone_width} m, gap {gap} m, depth {depth} m, "
                )?;
                extent(f, "length", *length, " m")
            }
            Feature::Sine {
                amplitude,
                wavelength,
                cycles,
            } => {
                write!(
                    f,
                    "sine amplitude {amplitude} m, wavelength {wavelength} m, "
                )?;
                extent(f, "cycles", *cycles, "")
            }
            Feature::Profile { left, right } if self.generated.is_some() => {
                if let Some(spec) = self.generated {
                    write!(f, "{spec}: ")?;
                }
                profile(f, left, right)
            }
            Feature::Profile { left, right } => {
                f.write_str("profile")?;
                if let Some(file) = self.file {
                    write!(f, " {}", file.display())?;
                }
                f.write_str(": ")?;
                profile(f, left, right)
            }
        }
    }
}

impl fmt::Display for Feature {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        RoadLabel {
            feature: self,
            file: None,
            generated: None,
        }
        .fmt(f)
    }
}

impl Scenario {
    /// The scenario's road feature in words, a profile with its file.
    pub fn road_label(&self) -> RoadLabel<'_> {
        RoadLabel {
            feature: &self.road.feature,
            file: self.road_file.as_deref(),
            generated: self.road_generator.as_ref(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::raw::{RawRoad, RawSuspension, RawTire};
    use super::super::{Enveloping, LinearFit, StiffnessScaling, SuspensionModel};
    use super::*;
    use crate::model::{Contact, Kinematics, Side};

    /// Each choice reads as its TOML spelling: its text parses back through the serde mirror
    /// to the same value.
    #[test]
    fn names_are_the_toml_spellings() {
        fn back<T: serde::de::DeserializeOwned>(key: &str, text: &str) -> T {
            toml::from_str(&format!("{key} = \"{text}\"")).unwrap()
        }
        for (v, want) in [
            (SuspensionModel::Nonlinear, "nonlinear"),
            (SuspensionModel::Linear, "linear"),
        ] {
            assert_eq!(v.to_string(), want);
            assert_eq!(back::<RawSuspension>("model", want).model, Some(v));
        }
        for (v, want) in [
            (Kinematics::SmallAngle, "small-angle"),
            (Kinematics::Exact, "exact"),
        ] {
            assert_eq!(v.to_string(), want);
            assert_eq!(
                back::<RawSuspension>("kinematics", want).kinematics,
                Some(v)
            );
        }
        for (v, want) in [
            (StiffnessScaling::FreeLength, "free-length"),
            (StiffnessScaling::RideHeight, "ride-height"),
        ] {
            assert_eq!(v.to_string(), want);
            let raw = back::<RawSuspension>("stiffness_scaling", want);
            assert_eq!(raw.stiffness_scaling, Some(v));
        }
        for (v, want) in [
            (LinearFit::Table, "table"),
            (LinearFit::RideHeight, "ride-height"),
        ] {
            assert_eq!(v.to_string(), want);
            assert_eq!(
                back::<RawSuspension>("linear_fit", want).linear_fit,
                Some(v)
            );
        }
        for (v, want) in [
            (Side::Both, "both"),
            (Side::Left, "left"),
            (Side::Right, "right"),
        ] {
            assert_eq!(v.to_string(), want);
            assert_eq!(back::<RawRoad>("side", want).side, Some(v));
        }
        for (v, want) in [
            (Contact::Unilateral, "unilateral"),
            (Contact::Bilateral, "bilateral"),
        ] {
            assert_eq!(v.to_string(), want);
            assert_eq!(back::<RawTire>("contact", want).contact, Some(v));
        }
        for (v, want) in [
            (Enveloping::None, "none"),
            (Enveloping::RollingCircle, "rolling-circle"),
        ] {
            assert_eq!(v.to_string(), want);
            assert_eq!(back::<RawTire>("enveloping", want).enveloping, Some(v));
        }
    }

    #[test]
    fn features_read_as_their_keys() {
        let cases = [
            (Feature::Flat, "flat"),
            (
                Feature::Hole {
                    length: 1.0,
                    depth: 0.15,
                },
                "hole 1 m x 0.15 m",
            ),
            (
                Feature::SpeedBump {
                    length: 1.5,
                    height: 0.2,
                },
                "speed_bump 1.5 m x 0.2 m",
            ),
            (
                Feature::Cobblestone {
                    stone_width: 0.1,
                    gap: 0.01,
                    depth: 0.02,
                    length: f64::INFINITY,
                },
                "cobblestone stone_width 0.1 m, gap 0.01 m, depth 0.02 m, length unbounded",
            ),
            (
                Feature::Cobblestone {
                    stone_width: 0.2,
                    gap: 0.05,
                    depth: 0.01,
                    length: 12.5,
                },
                "cobblestone stone_width 0.2 m, gap 0.05 m, depth 0.01 m, length 12.5 m",
            ),
            (
                Feature::Sine {
                    amplitude: -0.05,
                    wavelength: 2.0,
                    cycles: 3.0,
                },
                "sine amplitude -0.05 m, wavelength 2 m, cycles 3",
            ),
            (
                Feature::Sine {
                    amplitude: 0.01,
                    wavelength: 0.5,
                    cycles: f64::INFINITY,
                },
                "sine amplitude 0.01 m, wavelength 0.5 m, cycles unbounded",
            ),
        ];
        for (feature, want) in cases {
            assert_eq!(feature.to_string(), want);
        }
    }

    #[test]
    fn a_profile_is_summarised_with_its_file() {
        let left = Curve::new("p", vec![0.0, 5.0, 10.0], vec![0.0, 0.03, -0.01]).unwrap();
        let right = Curve::new("p", vec![0.0, 5.0, 10.0], vec![0.02, -0.04, 0.0]).unwrap();
        let feature = Feature::Profile {
            left: left.into(),
            right: right.into(),
        };
        let label = RoadLabel {
            feature: &feature,
            file: Some(Path::new("roads/p.csv")),
            generated: None,
        };
        assert_eq!(
            label.to_string(),
            "profile roads/p.csv: 3 points, distance [0, 10] m, \
             elevation left [-0.01, 0.03] m, right [-0.04, 0.02] m"
        );
        assert_eq!(
            feature.to_string(),
            "profile: 3 points, distance [0, 10] m, elevation left [-0.01, 0.03] m, \
             right [-0.04, 0.02] m"
        );
    }
}
