//! Modal analysis of the model linearised at its static equilibrium: undamped natural
//! frequencies and mode shapes (symmetric eigenproblem), and damped frequencies and damping
//! ratios from the eigenvalues of the 14 x 14 state matrix, each mode named by its dominant
//! motion.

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
    /// Dominant motion, e.g. `bounce`, `pitch`, `roll`, `front axle hop (in phase)`.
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

/// Name a mode by the DOF group that holds most of its kinetic energy.
pub(crate) fn name_of(shape: &[f64; DOF], share: &[f64; DOF]) -> String {
    let groups = [
        ("front axle", share[0] + share[2]),
        ("rear axle", share[1] + share[3]),
        ("bounce", share[4]),
        ("pitch", share[5]),
        ("roll", share[6]),
    ];
    let (name, _) = groups
        .iter()
        .copied()
        .fold(("", -1.0), |a, b| if b.1 > a.1 { b } else { a });
    let phase = |a: f64, b: f64| {
        if a * b >= 0.0 {
            "in phase"
        } else {
            "anti-phase"
        }
    };
    match name {
        "front axle" => format!("front axle hop ({})", phase(shape[0], shape[2])),
        "rear axle" => format!("rear axle hop ({})", phase(shape[1], shape[3])),
        other => other.to_string(),
    }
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
