//! The model linearised about a state: the Jacobian of the equations of motion by finite
//! differences, and from it, once, the stiffness and damping matrices `K`, `C` (tyres included)
//! with the diagonal mass matrix `M`, so that `M q'' + C q' + K q = forcing` near the state.
//! Equilibrium, modes, frequency response and the step stability check all build on this.

use crate::model::{rest_state, Model, State, DOF, DOF_NAMES, NSTATE};
use nalgebra::{Complex, SMatrix, Schur, SymmetricEigen};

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

/// Iterations allowed to each eigen-solver (nalgebra's Schur and symmetric QR iterations count
/// them over the whole matrix; LAPACK allows 30 per eigenvalue, 420 for 14). A finite matrix of
/// this size converges in a few dozen; one with non-finite or absurd entries would iterate
/// forever without a limit.
pub const MAX_EIGEN_ITERATIONS: usize = 100 * NSTATE;

/// The name of state component `j`: a DOF's displacement or velocity.
fn state_name(j: usize) -> String {
    if j < DOF {
        format!("{} displacement", DOF_NAMES[j])
    } else {
        format!("{} velocity", DOF_NAMES[j - DOF])
    }
}

/// The name of the rate of state component `i`: a DOF's velocity or acceleration.
fn rate_name(i: usize) -> String {
    if i < DOF {
        format!("{} velocity", DOF_NAMES[i])
    } else {
        format!("{} acceleration", DOF_NAMES[i - DOF])
    }
}

/// An error naming the first non-finite entry of a Jacobian, if there is one.
fn check_finite(a: &StateMatrix) -> Result<(), String> {
    let Some((k, v)) = a.iter().enumerate().find(|(_, v)| !v.is_finite()) else {
        return Ok(());
    };
    // Column-major: entry k is row k % NSTATE, column k / NSTATE.
    let (i, j) = (k % NSTATE, k / NSTATE);
    Err(format!(
        "the derivative of the {} with respect to the {} is {v}: a vehicle parameter (a \
         length, mass, inertia, rate or curve) is too large or too small for double precision",
        rate_name(i),
        state_name(j)
    ))
}

/// The eigenvalues of a state matrix (unsorted), by a Schur decomposition limited to
/// [`MAX_EIGEN_ITERATIONS`]; an error for a non-finite matrix or one that does not converge.
pub fn eigenvalues_of(a: &StateMatrix) -> Result<Vec<Complex<f64>>, String> {
    check_finite(a)?;
    let schur = Schur::try_new(*a, f64::EPSILON, MAX_EIGEN_ITERATIONS).ok_or_else(|| {
        format!(
            "the eigenvalues of its state matrix did not converge in {MAX_EIGEN_ITERATIONS} \
             iterations"
        )
    })?;
    Ok(schur.complex_eigenvalues().iter().copied().collect())
}

/// The mass, stiffness and damping matrices of the model linearised at rest at displacements
/// `q`, road at `t = 0`, by central differences: what a frequency response needs, without the
/// eigen-analysis of [`Linearisation`].
#[derive(Debug, Clone)]
pub struct Matrices {
    /// Mass matrix diagonal, DOF order.
    pub m: [f64; DOF],
    /// Tangent stiffness `K = -M d(q'')/dq`, N/m (and N m/rad).
    pub k: DofMatrix,
    /// Tangent damping `C = -M d(q'')/dq'`, N s/m.
    pub c: DofMatrix,
}

impl Matrices {
    /// Linearise `model` at rest at `q`; an error (the reason) when the Jacobian is not finite.
    pub fn at(model: &Model, q: &[f64; DOF]) -> Result<Matrices, String> {
        let a = jacobian(model, 0.0, &rest_state(q), Difference::Central);
        check_finite(&a)?;
        Ok(Matrices::of(model, &a))
    }

    /// `M`, `K` and `C` of `model` from its state matrix `a`.
    fn of(model: &Model, a: &StateMatrix) -> Matrices {
        let m = model.mass_diagonal();
        Matrices {
            k: DofMatrix::from_fn(|i, j| -m[i] * a[(DOF + i, j)]),
            c: DofMatrix::from_fn(|i, j| -m[i] * a[(DOF + i, DOF + j)]),
            m,
        }
    }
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
    /// Eigenvalues of `a`, sorted by modulus (see [`Linearisation::eigenvalues`]).
    eigenvalues: Vec<Complex<f64>>,
    /// The eigen-decomposition of `M^-1/2 K M^-1/2` (symmetrised), for the undamped modes.
    symmetric: SymmetricEigen<f64, nalgebra::Const<DOF>>,
}

impl Linearisation {
    /// Linearise `model` at rest at `q`, with the eigenvalues of the state matrix and the
    /// symmetric eigen-decomposition of the undamped problem. An error (with the reason) when
    /// the Jacobian is not finite or an eigen-solver does not converge.
    pub fn at(model: &Model, q: &[f64; DOF]) -> Result<Linearisation, String> {
        let a = jacobian(model, 0.0, &rest_state(q), Difference::Central);
        let mut eigenvalues = eigenvalues_of(&a)?;
        eigenvalues.sort_by(|x, y| x.norm().total_cmp(&y.norm()).then(x.im.total_cmp(&y.im)));
        let m = model.mass_diagonal();
        let sq: [f64; DOF] = std::array::from_fn(|i| m[i].sqrt());
        let s = DofMatrix::from_fn(|i, j| -sq[i] * a[(DOF + i, j)] / sq[j]);
        let s = (s + s.transpose()) * 0.5;
        let symmetric = s
            .iter()
            .all(|v| v.is_finite())
            .then(|| SymmetricEigen::try_new(s, f64::EPSILON, MAX_EIGEN_ITERATIONS))
            .flatten()
            .ok_or_else(|| {
                "its undamped eigenproblem M^-1/2 K M^-1/2 is not finite or did not converge"
                    .to_string()
            })?;
        let Matrices { m, k, c } = Matrices::of(model, &a);
        Ok(Linearisation {
            q: *q,
            k,
            c,
            a,
            m,
            eigenvalues,
            symmetric,
        })
    }

    /// Its mass, stiffness and damping matrices.
    pub fn matrices(&self) -> Matrices {
        Matrices {
            m: self.m,
            k: self.k,
            c: self.c,
        }
    }

    /// Eigenvalues `lambda` (1/s) of the state matrix, sorted by modulus: complex pairs
    /// `-zeta w_n +- i w_d` for oscillating modes, real for overdamped motions.
    pub fn eigenvalues(&self) -> Vec<Complex<f64>> {
        self.eigenvalues.clone()
    }

    /// The symmetric eigen-decomposition of `M^-1/2 K M^-1/2`: `omega^2` and the mass-scaled
    /// mode shapes of the undamped modes.
    pub(crate) fn undamped_eigen(&self) -> &SymmetricEigen<f64, nalgebra::Const<DOF>> {
        &self.symmetric
    }
}

/// The eigenvalues of the state matrices at `y` from forward and from backward differences
/// (14 of each), so that a kink of a curve at the linearisation point counts with each side's
/// slope, the stiffer one included: what an explicit step must stay stable for. An error (the
/// reason) as for [`eigenvalues_of`].
pub fn one_sided_eigenvalues(model: &Model, y: &State) -> Result<Vec<Complex<f64>>, String> {
    let mut all = Vec::with_capacity(2 * NSTATE);
    for d in [Difference::Forward, Difference::Backward] {
        all.extend(eigenvalues_of(&jacobian(model, 0.0, y, d))?);
    }
    Ok(all)
}

/// [`one_sided_eigenvalues`] of `model` at rest at `y` with a stiffness `k` (N/m) added on the
/// suspension deflection of `corner` (0-based): the tangent rate of a travel stop engaged
/// there, whose force acts on the same deflection `d = u - x` as the spring. The tangent
/// stiffness grows by `k g g^T`, `g = dd/dq` the corner's small-angle Jacobian row (paper
/// Eq. (2)) minus the wheel's unit column, so row `r` of the state matrix's acceleration block
/// loses `k g_r g / m_r`. The stop's tangent rate is added even where the state leaves it
/// open: this is the model as it would be with the stop engaged.
pub fn one_sided_eigenvalues_stiffened(
    model: &Model,
    y: &State,
    corner: usize,
    k: f64,
) -> Result<Vec<Complex<f64>>, String> {
    let m = model.mass_diagonal();
    let [a4, a5, a6] = model.corners()[corner].jacobian_row();
    let mut g = [0.0; DOF];
    (g[4], g[5], g[6]) = (a4, a5, a6);
    g[corner] -= 1.0;
    let mut all = Vec::with_capacity(2 * NSTATE);
    for d in [Difference::Forward, Difference::Backward] {
        let mut a = jacobian(model, 0.0, y, d);
        for r in 0..DOF {
            for c in 0..DOF {
                a[(DOF + r, c)] -= k * g[r] * g[c] / m[r];
            }
        }
        all.extend(eigenvalues_of(&a)?);
    }
    Ok(all)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn non_finite_state_matrices_are_refused_without_iterating() {
        for bad in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
            let mut a = StateMatrix::identity();
            a[(DOF + 2, 2)] = bad;
            let e = eigenvalues_of(&a).unwrap_err();
            assert!(
                e.contains(&format!("{} acceleration", DOF_NAMES[2]))
                    && e.contains(&format!("{} displacement", DOF_NAMES[2])),
                "{e}"
            );
        }
    }

    #[test]
    fn bounded_eigenvalues_of_a_finite_matrix_are_nalgebras() {
        // A damped oscillator per DOF: lambda = -1 +- 2i, |lambda|^2 = 5.
        let mut a = StateMatrix::zeros();
        for i in 0..DOF {
            a[(i, DOF + i)] = 1.0;
            a[(DOF + i, i)] = -5.0;
            a[(DOF + i, DOF + i)] = -2.0;
        }
        let l = eigenvalues_of(&a).unwrap();
        assert_eq!(l.len(), NSTATE);
        for x in &l {
            assert!(
                (x.re + 1.0).abs() < 1e-9 && (x.im.abs() - 2.0).abs() < 1e-9,
                "{x}"
            );
        }
        let reference: Vec<Complex<f64>> = a.complex_eigenvalues().iter().copied().collect();
        assert_eq!(l, reference);
    }
}
