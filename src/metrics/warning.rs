//! What a warning is: a stable [`WarningKind`], one sentence, and the fields its kind has
//! (wheel, element, value, limit). A run's [`crate::metrics::Summary`] lists them; the checks
//! that find them run with the simulation (its `warnings` module), which this layer does
//! not import.

use serde::{Deserialize, Serialize};

/// What a warning is about: a stable snake_case name that scripts may match on (listed in
/// docs/outputs.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WarningKind {
    /// The wheels (or the rear wheels) never reach the road feature.
    FeatureNotReached,
    /// The front wheels drive past the end of a sampled road profile.
    PastProfileEnd,
    /// A curve evaluated during the run far beyond its table.
    Extrapolation,
    /// A road feature passed in too few RK4 steps.
    CoarseStep,
    /// A bump or rebound stop engaged with the vehicle at rest.
    StopEngagedAtRest,
    /// An element resting outside its table at static equilibrium.
    RestOutsideTable,
    /// RK4's fixed step is stable at rest but not with a travel stop engaged: the stiffest
    /// configuration the run can reach.
    UnstableWhenEngaged,
    /// With RK4, a stop that when engaged makes a mode with too few steps per period.
    CoarseWhenEngaged,
    /// An input that runs but looks physically wrong (a mode frequency or damping out of the
    /// usual range, too few history rows).
    Implausible,
    /// The spectral method's Gaussian tyre load is below 0 (the wheel off the road) with a
    /// probability above 1 %, where no linear method can be trusted.
    SpectralLiftOff,
}

impl WarningKind {
    /// Every kind, in the order of the docs.
    pub const ALL: [WarningKind; 10] = [
        WarningKind::FeatureNotReached,
        WarningKind::PastProfileEnd,
        WarningKind::Extrapolation,
        WarningKind::CoarseStep,
        WarningKind::StopEngagedAtRest,
        WarningKind::RestOutsideTable,
        WarningKind::UnstableWhenEngaged,
        WarningKind::CoarseWhenEngaged,
        WarningKind::Implausible,
        WarningKind::SpectralLiftOff,
    ];

    /// The kind's name, as in `summary.json`, `sweep.json` and `sweep.csv`.
    pub fn name(self) -> &'static str {
        match self {
            WarningKind::FeatureNotReached => "feature_not_reached",
            WarningKind::PastProfileEnd => "past_profile_end",
            WarningKind::Extrapolation => "extrapolation",
            WarningKind::CoarseStep => "coarse_step",
            WarningKind::StopEngagedAtRest => "stop_engaged_at_rest",
            WarningKind::RestOutsideTable => "rest_outside_table",
            WarningKind::UnstableWhenEngaged => "unstable_when_engaged",
            WarningKind::CoarseWhenEngaged => "coarse_when_engaged",
            WarningKind::Implausible => "implausible",
            WarningKind::SpectralLiftOff => "spectral_lift_off",
        }
    }
}

impl std::fmt::Display for WarningKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One warning: its kind, a sentence, and the fields its kind has. In JSON an object
/// `{ "kind", "message", "wheel"?, "element"?, "value"?, "limit"? }` (absent fields left out).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Warning {
    /// What it is about.
    pub kind: WarningKind,
    /// One sentence for people.
    pub message: String,
    /// The wheel it concerns, 1 to 4 in the paper's order (1 FL, 2 RL, 3 FR, 4 RR).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wheel: Option<usize>,
    /// The element or quantity it concerns (`front spring`, `bump stop`, `road`, ...).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub element: Option<String>,
    /// The value found, in the unit of the message.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub value: Option<f64>,
    /// The limit it was compared with, in the same unit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limit: Option<f64>,
}

impl Warning {
    /// A warning of `kind` with `message` and no fields yet.
    pub fn new(kind: WarningKind, message: String) -> Warning {
        Warning {
            kind,
            message,
            wheel: None,
            element: None,
            value: None,
            limit: None,
        }
    }

    /// The same, about wheel `corner` (0-based; stored 1-based).
    pub fn at_corner(mut self, corner: usize) -> Warning {
        self.wheel = Some(corner + 1);
        self
    }

    /// The same, about `element`.
    pub fn element(mut self, element: impl Into<String>) -> Warning {
        self.element = Some(element.into());
        self
    }

    /// The same, with the value found and the limit it was compared with.
    pub fn value(mut self, value: f64, limit: f64) -> Warning {
        self.value = Some(value);
        self.limit = Some(limit);
        self
    }
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

/// Wheel names in the paper's order (1 FL, 2 RL, 3 FR, 4 RR), for messages.
pub const WHEELS: [&str; 4] = ["front left", "rear left", "front right", "rear right"];

/// "wheel 1 (front left)".
pub(crate) fn wheel(i: usize) -> String {
    format!("wheel {} ({})", i + 1, WHEELS[i])
}

/// "front" or "rear", the axle of corner `i`.
pub(crate) fn axle(i: usize) -> &'static str {
    if i.is_multiple_of(2) {
        "front"
    } else {
        "rear"
    }
}
