//! Modal analysis of the model linearised at its static equilibrium: undamped natural
//! frequencies and mode shapes (symmetric eigenproblem), and damped frequencies and damping
//! ratios from the eigenvalues of the 14 x 14 state matrix, each mode named from its shape.

use super::linear::Linearisation;
use crate::model::{DOF, DOF_NAMES};
use nalgebra::{Complex, SVector};
use serde::Serialize;
use std::f64::consts::PI;

/// One mode of the damped, linearised model. In the modes JSON its keys appear in alphabetical
/// order, as the fields are declared.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mode {
    /// Damped natural frequency, Hz (0 for an overdamped mode).
    pub damped_frequency_hz: f64,
    /// Damping ratio (>= 1: overdamped).
    pub damping_ratio: f64,
    /// Where the damped values come from: `state matrix` (its eigenvalue) or
    /// `modal projection` (overdamped or unmatched modes).
    pub damping_source: &'static str,
    /// Share of the mode's kinetic energy in each DOF (sums to 1).
    pub energy_share: [f64; DOF],
    /// The motion of the shape, e.g. `bounce`, `pitch`, `roll`, `front axle hop
    /// (in phase)`, `rear axle tramp (anti-phase)`, `warp (diagonal)`.
    pub name: String,
    /// Undamped natural frequency, Hz.
    pub natural_frequency_hz: f64,
    /// Undamped mode shape, DOF order, largest component 1.
    pub shape: [f64; DOF],
}

/// The modes JSON (`vdyn modes --json`): keys in alphabetical order.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModesReport {
    /// DOF names, the order of `equilibrium` and of every shape.
    pub dofs: [&'static str; DOF],
    /// The displacements linearised at, m and rad.
    pub equilibrium: [f64; DOF],
    /// The modes, by natural frequency.
    pub modes: Vec<Mode>,
    /// Scenario name.
    pub scenario: String,
    /// State-matrix eigenvalues as `[re, im]`, 1/s, by modulus.
    pub state_eigenvalues: Vec<[f64; 2]>,
}

impl ModesReport {
    /// The report of scenario `name` from its linearisation.
    pub fn new(name: &str, lin: &Linearisation) -> ModesReport {
        ModesReport {
            dofs: DOF_NAMES,
            equilibrium: lin.q,
            modes: modes(lin),
            scenario: name.to_string(),
            state_eigenvalues: lin.eigenvalues().iter().map(|l| [l.re, l.im]).collect(),
        }
    }
}

/// A wheel component at most this fraction of the largest is small: the axle it belongs to
/// takes no part in a one-axle wheel mode.
pub const WHEEL_SMALL: f64 = 0.25;

/// A wheel component at least this fraction of the largest takes full part in a wheel mode.
pub const WHEEL_LARGE: f64 = 0.5;

/// Name a mode from its shape.
///
/// A body mode (the body DOFs xp, theta1, theta2 hold more than half the kinetic energy,
/// `share`) is named by the body DOF with the most: `bounce`, `pitch` or `roll`. A wheel mode
/// is named by the signs and sizes of its four wheel components (x1 front left, x2 rear left,
/// x3 front right, x4 rear right), each taken as a fraction of the largest:
///
/// - one axle at least [`WHEEL_LARGE`] on both wheels, the other at most [`WHEEL_SMALL`] on
///   both: `front axle hop (in phase)` (the two wheels of the axle move together) or `front
///   axle tramp (anti-phase)` (they move opposite), and the same of the `rear axle`;
/// - all four at least [`WHEEL_LARGE`], by their signs: `axle hop (both axles in phase)`
///   `[1, 1, 1, 1]`, `axle hop (front against rear)` `[1, -1, 1, -1]`, `axle tramp (both axles
///   in phase)` `[1, 1, -1, -1]`, `warp (diagonal)` `[1, -1, -1, 1]`;
/// - anything else is a mix: `wheel mix (A + B)`, A and B the two one-axle motions (front or
///   rear axle hop or tramp) that hold most of the wheel components' sum of squares, e.g.
///   `wheel mix (front axle hop + rear axle hop)` for `[1, 0.4, 1, 0.4]`.
pub(crate) fn name_of(shape: &[f64; DOF], share: &[f64; DOF]) -> String {
    let body = share[4] + share[5] + share[6];
    if body > 0.5 {
        let names = ["bounce", "pitch", "roll"];
        let k = (4..7)
            .max_by(|&a, &b| share[a].total_cmp(&share[b]))
            .unwrap_or(4);
        return names[k - 4].to_string();
    }
    let w = [shape[0], shape[1], shape[2], shape[3]];
    let big = w.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
    if big.is_nan() || big <= 0.0 {
        return "wheel mix".to_string();
    }
    let u = w.map(|x| x / big);
    let large = |i: usize| u[i].abs() >= WHEEL_LARGE;
    let small = |i: usize| u[i].abs() <= WHEEL_SMALL;
    let same = |i: usize, j: usize| u[i] * u[j] > 0.0;
    let phase = |i: usize, j: usize| {
        if same(i, j) {
            "hop (in phase)"
        } else {
            "tramp (anti-phase)"
        }
    };
    // Front: x1, x3; rear: x2, x4.
    if large(0) && large(2) && small(1) && small(3) {
        return format!("front axle {}", phase(0, 2));
    }
    if large(1) && large(3) && small(0) && small(2) {
        return format!("rear axle {}", phase(1, 3));
    }
    if (0..4).all(large) {
        let (front, left) = (same(0, 2), same(0, 1));
        let (rear, right) = (same(1, 3), same(2, 3));
        match (front, rear, left, right) {
            (true, true, true, true) => return "axle hop (both axles in phase)".to_string(),
            (true, true, false, false) => return "axle hop (front against rear)".to_string(),
            (false, false, true, true) => return "axle tramp (both axles in phase)".to_string(),
            (false, false, false, false) => return "warp (diagonal)".to_string(),
            _ => {}
        }
    }
    // Share of the wheel components' sum of squares along each one-axle motion.
    let total: f64 = u.iter().map(|x| x * x).sum();
    let along = |p: [f64; 4]| {
        let dot: f64 = (0..4).map(|i| p[i] * u[i]).sum();
        dot * dot / 2.0 / total
    };
    let mut parts = [
        ("front axle hop", along([1.0, 0.0, 1.0, 0.0])),
        ("front axle tramp", along([1.0, 0.0, -1.0, 0.0])),
        ("rear axle hop", along([0.0, 1.0, 0.0, 1.0])),
        ("rear axle tramp", along([0.0, 1.0, 0.0, -1.0])),
    ];
    parts.sort_by(|a, b| b.1.total_cmp(&a.1));
    format!("wheel mix ({} + {})", parts[0].0, parts[1].0)
}

/// Modes of a linearisation (normally at the static equilibrium), sorted by natural frequency.
///
/// Frequencies, shapes and names are those of the undamped problem `K phi = w^2 M phi`. The
/// damped frequency and damping ratio come from the eigenvalues of the 14 x 14 state matrix:
/// each mode takes the complex eigenvalue nearest to the one its modal damping
/// `zeta_p = phi^T C phi / (2 w phi^T M phi)` predicts, `w (-zeta_p + i sqrt(1 - zeta_p^2))`.
/// A mode whose prediction is overdamped, or that has no complex eigenvalue within half its
/// predicted modulus, keeps the modal values (`damped_frequency_hz` 0 when overdamped), and its
/// `damping_source` says so.
pub fn modes(lin: &Linearisation) -> Vec<Mode> {
    let (m, c) = (lin.m, lin.c);
    let eig = lin.eigenvalues();
    let mut taken = vec![false; eig.len()];
    undamped_modes(lin)
        .into_iter()
        .map(
            |UndampedMode {
                 frequency_hz,
                 shape,
             }| {
                let phi = SVector::<f64, DOF>::from_column_slice(&shape);
                let w = 2.0 * PI * frequency_hz;
                let mass: f64 = (0..DOF).map(|i| m[i] * shape[i] * shape[i]).sum();
                let zeta_p = (phi.transpose() * c * phi)[(0, 0)] / (2.0 * w * mass);
                let e: [f64; DOF] = std::array::from_fn(|i| m[i] * shape[i] * shape[i] / mass);
                let mut damped_hz = if zeta_p < 1.0 {
                    frequency_hz * (1.0 - zeta_p * zeta_p).sqrt()
                } else {
                    0.0
                };
                let mut zeta = zeta_p;
                let mut source = "modal projection";
                if zeta_p < 1.0 {
                    let predicted = Complex::new(-zeta_p * w, w * (1.0 - zeta_p * zeta_p).sqrt());
                    let nearest = (0..eig.len())
                        .filter(|&k| !taken[k] && eig[k].im > 1e-9 * eig[k].norm())
                        .min_by(|&x, &y| {
                            (eig[x] - predicted)
                                .norm()
                                .total_cmp(&(eig[y] - predicted).norm())
                        });
                    if let Some(k) = nearest.filter(|&k| (eig[k] - predicted).norm() < 0.5 * w) {
                        taken[k] = true;
                        damped_hz = eig[k].im / (2.0 * PI);
                        zeta = -eig[k].re / eig[k].norm();
                        source = "state matrix";
                    }
                }
                Mode {
                    damped_frequency_hz: damped_hz,
                    damping_ratio: zeta,
                    damping_source: source,
                    energy_share: e,
                    name: name_of(&shape, &e),
                    natural_frequency_hz: frequency_hz,
                    shape,
                }
            },
        )
        .collect()
}

/// One undamped mode of the linearised model.
#[derive(Debug, Clone, PartialEq)]
pub struct UndampedMode {
    /// Natural frequency, Hz.
    pub frequency_hz: f64,
    /// Mode shape in DOF order, scaled to unit largest component.
    pub shape: [f64; DOF],
}

/// Undamped modes of a linearisation: the eigenproblem `K phi = omega^2 M phi` with `K` the
/// tangent stiffness `-M d(qddot)/dq`, solved in the symmetric form `M^-1/2 K M^-1/2`. Sorted
/// by frequency.
pub fn undamped_modes(lin: &Linearisation) -> Vec<UndampedMode> {
    let sq: [f64; DOF] = std::array::from_fn(|i| lin.m[i].sqrt());
    let eig = lin.undamped_eigen();
    let mut modes: Vec<UndampedMode> = (0..DOF)
        .map(|k| {
            let w2 = eig.eigenvalues[k].max(0.0);
            let raw: [f64; DOF] = std::array::from_fn(|i| eig.eigenvectors[(i, k)] / sq[i]);
            let big = raw
                .iter()
                .copied()
                .fold(0.0_f64, |acc, x| if x.abs() > acc.abs() { x } else { acc });
            UndampedMode {
                frequency_hz: w2.sqrt() / (2.0 * std::f64::consts::PI),
                shape: raw.map(|x| x / big),
            }
        })
        .collect();
    modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    modes
}
