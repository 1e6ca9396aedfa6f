//! The history columns the figures draw, looked up in the history's own schema
//! ([`HISTORY_COLUMNS`]) rather than spelled again here.

use crate::metrics::WHEEL_NAMES;
use crate::output::HISTORY_COLUMNS;

/// One per-wheel column of the history.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WheelColumn {
    /// Column name, e.g. `x3`.
    pub column: &'static str,
    /// Wheel index, 0-based, in [`WHEEL_NAMES`] order.
    pub wheel: usize,
}

impl WheelColumn {
    /// The wheel's name for a legend or axis label (`front right`).
    pub fn wheel_label(&self) -> String {
        WHEEL_NAMES[self.wheel].replace('_', " ")
    }
}

/// The per-wheel columns `{prefix}1` .. `{prefix}4` of [`HISTORY_COLUMNS`] (road inputs for
/// `z`, wheel displacements for `x`), in file order. Columns whose suffix is not a wheel
/// number (`xp` for prefix `x`) are not wheel columns.
pub fn wheel_columns(prefix: &str) -> Vec<WheelColumn> {
    HISTORY_COLUMNS
        .iter()
        .filter_map(|c| {
            let n: usize = c.strip_prefix(prefix)?.parse().ok()?;
            (1..=WHEEL_NAMES.len()).contains(&n).then_some(WheelColumn {
                column: c,
                wheel: n - 1,
            })
        })
        .collect()
}

/// Chassis bounce, pitch and roll: the columns of the body figures.
pub const BOUNCE: &str = "xp";
/// Chassis pitch.
pub const PITCH: &str = "theta1";
/// Chassis roll.
pub const ROLL: &str = "theta2";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wheel_columns_are_the_four_wheels_in_order() {
        let z: Vec<&str> = wheel_columns("z").iter().map(|w| w.column).collect();
        assert_eq!(z, ["z1", "z2", "z3", "z4"]);
        let x = wheel_columns("x");
        let names: Vec<&str> = x.iter().map(|w| w.column).collect();
        assert_eq!(names, ["x1", "x2", "x3", "x4"]);
        assert_eq!(x[2].wheel_label(), "front right");
        assert_eq!(x[1].wheel_label(), "rear left");
        // `v_x1` is a velocity, not a displacement: the prefix must match from the start.
        assert!(wheel_columns("v_").is_empty());
    }

    #[test]
    fn chassis_columns_exist_in_the_history() {
        for c in [BOUNCE, PITCH, ROLL] {
            assert!(HISTORY_COLUMNS.contains(&c), "{c}");
        }
        assert_eq!(
            [BOUNCE, PITCH, ROLL],
            crate::model::DOF_NAMES[4..],
            "bounce, pitch and roll are the chassis DOFs"
        );
    }
}
