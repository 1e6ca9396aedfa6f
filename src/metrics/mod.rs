//! Everything a run summary reports, each quantity defined once: its name (the JSON key, the
//! CSV column and the sweep column), its unit and how to get it. `summary.json`, `summary.csv`,
//! `sweep.csv` and `sweep.json` all read these tables.

pub mod comfort;
pub mod dof;
pub mod summary;
pub mod warning;
pub mod wheel;

pub use comfort::{Comfort, ComfortAccumulator, PointComfort};
pub use dof::{DofStats, DOF_METRICS, SWEEP_DOF_METRICS};
pub use summary::{ByWheel, Dofs, Peak, Summary, SummaryBuilder, WheelStats, WHEEL_NAMES};
pub use warning::{Warning, WarningKind};
pub use wheel::{flat_names, Flat, Travel, Value, WheelLoad, TRAVEL_METRICS, WHEEL_METRICS};

/// `*m = m.min(v)` for a running minimum that is never NaN, as a comparison: the same value
/// (a NaN `v` is ignored, equal values keep `*m`, as `f64::min` compiles on x86-64) without
/// `f64::min`'s NaN masking on every call.
#[inline(always)]
fn lower(m: &mut f64, v: f64) {
    if v < *m {
        *m = v;
    }
}

/// `*m = m.max(v)` for a running maximum that is never NaN (see [`lower`]).
#[inline(always)]
fn raise(m: &mut f64, v: f64) {
    if v > *m {
        *m = v;
    }
}

/// The unit of a metric.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    /// The unit of the DOF it describes: m for x1..x4 and xp, rad for theta1 and theta2.
    OfDof,
    /// Seconds.
    Seconds,
}

/// One reported quantity of a statistics record `T`.
pub struct Metric<T> {
    /// Name: JSON key and CSV column (sweep columns prefix it with the DOF name).
    pub name: &'static str,
    /// Unit.
    pub unit: Unit,
    /// What it is, for the docs.
    pub doc: &'static str,
    /// Read it from a record.
    pub get: fn(&T) -> f64,
    /// Write it into a record (for reading files back).
    pub set: fn(&mut T, f64),
}

/// Index of the metric called `name` in `table`, at compile time: a name that is not in the
/// table is a build error, not a silent fallback.
pub const fn index_of<T>(table: &[Metric<T>], name: &str) -> usize {
    let mut i = 0;
    while i < table.len() {
        if const_str_eq(table[i].name, name) {
            return i;
        }
        i += 1;
    }
    panic!("no metric of that name");
}

const fn const_str_eq(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}
