//! The model linearised about a state: the Jacobian of the equations of motion by finite
//! differences, and from it, once, the stiffness and damping matrices `K`, `C` (tyres included)
//! with the diagonal mass matrix `M`, so that `M q'' + C q' + K q = forcing` near the state.
//! Equilibrium, modes, frequency response and the step stability check all build on this.

use crate::model::{Model, State, DOF, NSTATE};
use nalgebra::{Complex, SMatrix};

/// The 14x14 state matrix `A = df/dy`.
pub type StateMatrix = SMatrix<f64, NSTATE, NSTATE>;
/// A 7x7 matrix over the DOFs.
pub type DofMatrix = SMatrix<f64, DOF, DOF>;

/// How the Jacobian is differenced. At a kink of a tabulated curve the one-sided differences
/// see the slope of one side each; the central difference averages them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Difference {
    /// `(f(y + h) - f(y)) / h`
    Forward,
    /// `(f(y) - f(y - h)) / h`
    Backward,
    /// `(f(y + h) - f(y - h)) / 2h`
    Central,
}

/// The finite-difference perturbation of a state component of size `value`.
pub(crate) fn perturbation(value: f64) -> f64 {
    1e-7 * (1.0 + value.abs())
}

/// Jacobian of `f(t, y)` with respect to `y` by finite differences.
pub fn jacobian(model: &Model, t: f64, y: &State, diff: Difference) -> StateMatrix {
    let mut a = StateMatrix::zeros();
    let f0 = model.eval(t, y);
    for j in 0..NSTATE {
        let h = perturbation(y[j]);
        let mut yp = *y;
        let mut ym = *y;
        let (fp, fm, width) = match diff {
            Difference::Forward => {
                yp[j] += h;
                (model.eval(t, &yp), f0, h)
            }
            Difference::Backward => {
                ym[j] -= h;
                (f0, model.eval(t, &ym), h)
            }
            Difference::Central => {
                yp[j] += h;
                ym[j] -= h;
                (model.eval(t, &yp), model.eval(t, &ym), 2.0 * h)
            }
        };
        for i in 0..NSTATE {
            a[(i, j)] = (fp[i] - fm[i]) / width;
        }
    }
    a
}

/// The state at rest at the given displacements.
pub fn rest_state(q: &[f64; DOF]) -> State {
    let mut y = [0.0; NSTATE];
    y[..DOF].copy_from_slice(q);
    y
}

/// The model linearised at rest at displacements `q` (normally the static equilibrium), road at
/// `t = 0`, by central differences.
#[derive(Debug, Clone)]
pub struct Linearisation {
    /// Displacements it was taken at.
    pub q: [f64; DOF],
    /// The state matrix `A`.
    pub a: StateMatrix,
    /// Mass matrix diagonal, DOF order.
    pub m: [f64; DOF],
    /// Tangent stiffness `K = -M d(q'')/dq`, N/m (and N m/rad).
    pub k: DofMatrix,
    /// Tangent damping `C = -M d(q'')/dq'`, N s/m.
    pub c: DofMatrix,
}

impl Linearisation {
    /// Linearise `model` at rest at `q`.
    pub fn at(model: &Model, q: &[f64; DOF]) -> Linearisation {
        let a = jacobian(model, 0.0, &rest_state(q), Difference::Central);
        let m = model.mass_diagonal();
        Linearisation {
            q: *q,
            k: DofMatrix::from_fn(|i, j| -m[i] * a[(DOF + i, j)]),
            c: DofMatrix::from_fn(|i, j| -m[i] * a[(DOF + i, DOF + j)]),
            a,
            m,
        }
    }

    /// Eigenvalues `lambda` (1/s) of the state matrix, sorted by modulus: complex pairs
    /// `-zeta w_n +- i w_d` for oscillating modes, real for overdamped motions.
    pub fn eigenvalues(&self) -> Vec<Complex<f64>> {
        let mut l: Vec<Complex<f64>> = self.a.complex_eigenvalues().iter().copied().collect();
        l.sort_by(|x, y| x.norm().total_cmp(&y.norm()).then(x.im.total_cmp(&y.im)));
        l
    }
}

/// The eigenvalues of the state matrices at `y` from forward and from backward differences
/// (14 of each), so that a kink of a curve at the linearisation point counts with each side's
/// slope, the stiffer one included: what an explicit step must stay stable for.
pub fn one_sided_eigenvalues(model: &Model, y: &State) -> Vec<Complex<f64>> {
    [Difference::Forward, Difference::Backward]
        .into_iter()
        .flat_map(|d| {
            jacobian(model, 0.0, y, d)
                .complex_eigenvalues()
                .iter()
                .copied()
                .collect::<Vec<_>>()
        })
        .collect()
}
