//! The history's columns, defined once: each group of columns has its names, its unit and the
//! part of a sample it copies. The CSV header, the `.npy` field list, every row and the figures'
//! column look-ups all come from [`GROUPS`].

use crate::integrate::Sample;
use crate::model::DOF;

/// A group of history columns.
#[derive(Clone, Copy)]
pub struct Group {
    /// Column names, in file order.
    pub names: &'static [&'static str],
    /// Unit of the values.
    pub unit: &'static str,
    /// What the values are.
    pub doc: &'static str,
    /// Copy the group's values of a sample into `out` (`names.len()` values).
    fill: fn(&Sample, &mut [f64]),
}

/// Time.
pub const TIME: Group = Group {
    names: &["t"],
    unit: "s",
    doc: "time",
    fill: |s, o| o[0] = s.t,
};
/// Road elevation under each wheel.
pub const ROAD: Group = Group {
    names: &["z1", "z2", "z3", "z4"],
    unit: "m",
    doc: "road elevation under wheel i",
    fill: |s, o| o.copy_from_slice(&s.rec.z),
};
/// The DOFs.
pub const DISPLACEMENT: Group = Group {
    names: &crate::model::DOF_NAMES,
    unit: "m, rad",
    doc: "displacements (DOF order)",
    fill: |s, o| o.copy_from_slice(&s.y[..DOF]),
};
/// Their velocities.
pub const VELOCITY: Group = Group {
    names: &[
        "v_x1", "v_x2", "v_x3", "v_x4", "v_xp", "v_theta1", "v_theta2",
    ],
    unit: "m/s, rad/s",
    doc: "velocities",
    fill: |s, o| o.copy_from_slice(&s.y[DOF..]),
};
/// Their accelerations.
pub const ACCELERATION: Group = Group {
    names: &[
        "a_x1", "a_x2", "a_x3", "a_x4", "a_xp", "a_theta1", "a_theta2",
    ],
    unit: "m/s^2, rad/s^2",
    doc: "accelerations",
    fill: |s, o| o.copy_from_slice(&s.dy[DOF..]),
};
/// Suspension deflections.
pub const SUSP_DEFL: Group = Group {
    names: &["susp_defl1", "susp_defl2", "susp_defl3", "susp_defl4"],
    unit: "m",
    doc: "suspension deflection u_i - x_i (extension +)",
    fill: |s, o| o.copy_from_slice(&s.rec.susp_defl),
};
/// Suspension forces.
pub const SUSP_FORCE: Group = Group {
    names: &["susp_force1", "susp_force2", "susp_force3", "susp_force4"],
    unit: "N",
    doc: "suspension force F_i2 (tension +)",
    fill: |s, o| o.copy_from_slice(&s.rec.susp_force),
};
/// Tyre forces.
pub const TIRE_FORCE: Group = Group {
    names: &["tire_force1", "tire_force2", "tire_force3", "tire_force4"],
    unit: "N",
    doc: "tyre force F_i1 (tension +)",
    fill: |s, o| o.copy_from_slice(&s.rec.tire_force),
};

/// Tyre contact.
pub const CONTACT: Group = Group {
    names: &["contact1", "contact2", "contact3", "contact4"],
    unit: "-",
    doc: "1 while the tyre touches the road (its deflection is compressive), 0 off the road",
    fill: |s, o| {
        for (v, d) in o.iter_mut().zip(&s.rec.tire_defl) {
            *v = f64::from(u8::from(crate::model::Tyre::in_contact(*d)));
        }
    },
};
/// Stop forces.
pub const STOP_FORCE: Group = Group {
    names: &["stop_force1", "stop_force2", "stop_force3", "stop_force4"],
    unit: "N",
    doc: "the bump and rebound stops' share of susp_force (tension +)",
    fill: |s, o| o.copy_from_slice(&s.rec.stop_force),
};
/// Tyre loads.
pub const TIRE_LOAD: Group = Group {
    names: &["tire_load1", "tire_load2", "tire_load3", "tire_load4"],
    unit: "N",
    doc: "tyre load, -tire_force (compression +): the wheel load",
    fill: |s, o| {
        for (v, f) in o.iter_mut().zip(&s.rec.tire_force) {
            // 0 - f rather than -f: a tyre off the road carries a load of 0, not -0.
            *v = 0.0 - f;
        }
    },
};

/// Every group, in file order.
pub const GROUPS: [Group; 11] = [
    TIME,
    ROAD,
    DISPLACEMENT,
    VELOCITY,
    ACCELERATION,
    SUSP_DEFL,
    SUSP_FORCE,
    TIRE_FORCE,
    CONTACT,
    STOP_FORCE,
    TIRE_LOAD,
];

/// Number of history columns.
pub const NCOLS: usize = {
    let mut n = 0;
    let mut g = 0;
    while g < GROUPS.len() {
        n += GROUPS[g].names.len();
        g += 1;
    }
    n
};

/// The history columns, in file order.
pub const HISTORY_COLUMNS: [&str; NCOLS] = {
    let mut out = [""; NCOLS];
    let (mut j, mut g) = (0, 0);
    while g < GROUPS.len() {
        let mut k = 0;
        while k < GROUPS[g].names.len() {
            out[j] = GROUPS[g].names[k];
            j += 1;
            k += 1;
        }
        g += 1;
    }
    out
};

/// The columns of one run's history: [`HISTORY_COLUMNS`], then for each seat point (in the
/// order of `[comfort] points`) its unweighted accelerations `a_<point>_x`, `a_<point>_y`,
/// `a_<point>_z` (m/s^2; roll and pitch are the body's `a_theta2` and `a_theta1`).
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    names: Vec<String>,
    points: Vec<[f64; 3]>,
}

/// The axes of a seat point's history columns, in column order.
pub const POINT_AXES: [&str; 3] = ["x", "y", "z"];

impl Layout {
    /// The fixed columns and those of the seat points `(name, [x, y, z])`.
    pub fn new<'a>(points: impl IntoIterator<Item = (&'a str, [f64; 3])>) -> Layout {
        let mut names: Vec<String> = HISTORY_COLUMNS.iter().map(|s| s.to_string()).collect();
        let mut coords = Vec::new();
        for (name, xyz) in points {
            for axis in POINT_AXES {
                names.push(point_column(name, axis));
            }
            coords.push(xyz);
        }
        Layout {
            names,
            points: coords,
        }
    }

    /// The fixed columns only.
    pub fn fixed() -> Layout {
        Layout::new(std::iter::empty())
    }

    /// Column names, in file order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Number of columns.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// True when there are no columns (never: `t` is always there).
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// Fill `out` (`len()` values) with one sample's row.
    #[inline]
    pub fn fill(&self, s: &Sample, out: &mut [f64]) {
        out[..NCOLS].copy_from_slice(&row(s));
        let platform = [s.dy[DOF + 4], s.dy[DOF + 5], s.dy[DOF + 6]];
        for (k, [x, y, z]) in self.points.iter().enumerate() {
            let a = crate::model::geometry::point_accelerations(*x, *y, *z, platform);
            out[NCOLS + 3 * k..NCOLS + 3 * k + 3].copy_from_slice(&a);
        }
    }
}

/// The history column of a seat point's acceleration along `axis` (`x`, `y`, `z`).
pub fn point_column(point: &str, axis: &str) -> String {
    format!("a_{point}_{axis}")
}

/// The values of one history row, in [`HISTORY_COLUMNS`] order.
#[inline]
pub fn row(s: &Sample) -> [f64; NCOLS] {
    let mut r = [0.0; NCOLS];
    let mut j = 0;
    for g in &GROUPS {
        let n = g.names.len();
        (g.fill)(s, &mut r[j..j + n]);
        j += n;
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::CornerRecord;

    #[test]
    fn every_group_fills_its_own_columns() {
        let y: [f64; 14] = std::array::from_fn(|i| 100.0 + i as f64);
        let dy: [f64; 14] = std::array::from_fn(|i| 200.0 + i as f64);
        let rec = CornerRecord {
            z: [1.0, 2.0, 3.0, 4.0],
            susp_defl: [5.0, 6.0, 7.0, 8.0],
            susp_force: [9.0, 10.0, 11.0, 12.0],
            tire_force: [13.0, 14.0, 15.0, 16.0],
            ..CornerRecord::default()
        };
        let r = row(&Sample {
            t: 0.5,
            y: &y,
            dy: &dy,
            rec: &rec,
        });
        let at = |name: &str| r[HISTORY_COLUMNS.iter().position(|c| *c == name).unwrap()];
        assert_eq!(at("t"), 0.5);
        assert_eq!(at("z3"), 3.0);
        assert_eq!(at("x1"), 100.0);
        assert_eq!(at("theta2"), 106.0);
        assert_eq!(at("v_x1"), 107.0);
        assert_eq!(at("a_xp"), 211.0);
        assert_eq!(at("susp_defl4"), 8.0);
        assert_eq!(at("susp_force1"), 9.0);
        assert_eq!(at("tire_force2"), 14.0);
        let mut names = HISTORY_COLUMNS.to_vec();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), NCOLS, "column names are unique");
    }
}
