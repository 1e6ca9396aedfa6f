//! Static equilibrium: Newton's method on the full nonlinear force balance, with restarts and
//! dynamic relaxation for curves that defeat it.

use super::linear::perturbation;
use crate::model::{Model, DOF, NSTATE};
use nalgebra::{SMatrix, SVector};

/// Scaled static residual: the generalised forces at rest divided by a weight scale, so that
/// every entry is dimensionless and of order one when far from equilibrium.
fn static_residual(model: &Model, q: &[f64; DOF], scale: &[f64; DOF]) -> SVector<f64, DOF> {
    let mut y = [0.0; NSTATE];
    y[..DOF].copy_from_slice(q);
    let dy = model.eval(0.0, &y);
    let m = model.mass_diagonal();
    SVector::from_fn(|i, _| m[i] * dy[DOF + i] / scale[i])
}

/// Static equilibrium with the road at `t = 0`: the displacements at which every generalised
/// force balances, found by damped Newton iteration from the undeflected state. Curves with a
/// kink or a flat stretch at zero deflection (free play, a stop at the free length) can stall
/// Newton there; then it starts again from the equilibrium of the model with every spring
/// replaced by its equivalent linear rate, which lies beyond the kink, then with one-sided
/// slopes, and last by dynamic relaxation, which needs no smoothness at all. Returns the
/// displacements in DOF order or a description of why no equilibrium was found.
pub fn static_equilibrium(model: &Model) -> Result<[f64; DOF], String> {
    let scale = residual_scale(model);
    let first = match newton(model, [0.0; DOF], &scale, Slopes::Central) {
        Ok(q) => return Ok(q),
        Err(e) => e,
    };
    let linear = model.with_linear_springs();
    newton(&linear, [0.0; DOF], &scale, Slopes::Central)
        .and_then(|start| newton(model, start, &scale, Slopes::Central))
        // A very stiff stretch next to zero deflection (a stop at the free length) also
        // dominates the linear rate. Central differences straddling the kink average the two
        // slopes and crawl; one-sided slopes taken in the direction Newton is moving see the
        // soft side and step straight past it.
        .or_else(|_| newton(model, [0.0; DOF], &scale, Slopes::Directional))
        .or_else(|_| dynamic_relaxation(model, &scale))
        .map_err(|_| {
            format!(
                "{first}; neither did restarts from the equilibrium with linear springs, with \
                 one-sided slopes, or by dynamic relaxation"
            )
        })
}

/// Static equilibrium by dynamic relaxation: the vehicle, with fictitious masses that make
/// every DOF equally fast, released from the undeflected state and brought to rest by kinetic
/// damping (velocities zeroed at every peak of kinetic energy). Slower than Newton but it needs
/// no smoothness: it walks over any number of kinks. The masses are raised whenever the motion
/// grows (a stiffer segment reached); the result is polished by Newton when it can be.
fn dynamic_relaxation(model: &Model, scale: &[f64; DOF]) -> Result<[f64; DOF], String> {
    const ITERATIONS: usize = 500_000;
    let mut q = [0.0; DOF];
    let mut masses = [0.0f64; DOF];
    raise_masses(model, &q, scale, &mut masses);
    let mut v = [0.0f64; DOF];
    let mut r = static_residual(model, &q, scale);
    let mut r_at_masses = r.amax();
    let mut kinetic = 0.0;
    for _ in 0..ITERATIONS {
        let norm = r.amax();
        if norm < 1e-12 {
            break;
        }
        if norm > 10.0 * r_at_masses {
            raise_masses(model, &q, scale, &mut masses);
            r_at_masses = norm;
            v = [0.0; DOF];
            kinetic = 0.0;
        }
        for i in 0..DOF {
            v[i] += r[i] / masses[i];
        }
        let k: f64 = (0..DOF).map(|i| masses[i] * v[i] * v[i]).sum();
        if k < kinetic {
            v = [0.0; DOF];
            kinetic = 0.0;
            continue;
        }
        kinetic = k;
        for i in 0..DOF {
            q[i] += v[i];
        }
        r = static_residual(model, &q, scale);
        if q.iter().any(|x| !x.is_finite()) {
            return Err("dynamic relaxation diverged".into());
        }
    }
    match newton(model, q, scale, Slopes::Directional) {
        Ok(polished) => Ok(polished),
        Err(_) if r.amax() < 1e-10 => Ok(q),
        Err(e) => Err(e),
    }
}

/// Raise `masses` to the Gershgorin bound of the residual's Jacobian at `q` (twice the row's
/// absolute sum), which keeps the unit-step explicit iteration of [`dynamic_relaxation`] stable.
fn raise_masses(model: &Model, q: &[f64; DOF], scale: &[f64; DOF], masses: &mut [f64; DOF]) {
    let jac = static_jacobian(model, q, scale, Slopes::Central, &[0.0; DOF]);
    for (i, m) in masses.iter_mut().enumerate() {
        let row: f64 = jac.row(i).iter().map(|x| x.abs()).sum();
        *m = m.max(2.0 * row).max(f64::MIN_POSITIVE);
    }
}

/// Jacobian of the static residual at `q` by finite differences: central, or with
/// [`Slopes::Directional`] one-sided in the sign of `direction` (central where it is 0).
fn static_jacobian(
    model: &Model,
    q: &[f64; DOF],
    scale: &[f64; DOF],
    slopes: Slopes,
    direction: &[f64; DOF],
) -> SMatrix<f64, DOF, DOF> {
    let mut jac = SMatrix::<f64, DOF, DOF>::zeros();
    for j in 0..DOF {
        let h = perturbation(q[j]);
        let (ahead, behind) = match (slopes, direction[j]) {
            (Slopes::Directional, d) if d > 0.0 => (h, 0.0),
            (Slopes::Directional, d) if d < 0.0 => (0.0, h),
            _ => (h, h),
        };
        let (mut qp, mut qm) = (*q, *q);
        qp[j] += ahead;
        qm[j] -= behind;
        let col = (static_residual(model, &qp, scale) - static_residual(model, &qm, scale))
            / (ahead + behind);
        jac.set_column(j, &col);
    }
    jac
}

/// How [`newton`] differentiates the residual.
#[derive(Clone, Copy, PartialEq)]
enum Slopes {
    /// Central differences.
    Central,
    /// One-sided differences in the direction of the previous Newton step (central at first).
    Directional,
}

/// Generalised-force scales that make the residual's components comparable (N, N m).
fn residual_scale(model: &Model) -> [f64; DOF] {
    let v = model.vehicle();
    let weight = (v.sprung_mass + 2.0 * v.front.unsprung_mass + 2.0 * v.rear.unsprung_mass)
        * v.gravity.max(1.0);
    let m = model.mass_diagonal();
    let g = v.gravity.max(1.0);
    let arm = v.wheelbase();
    [
        m[0] * g + weight * 1e-3,
        m[1] * g + weight * 1e-3,
        m[2] * g + weight * 1e-3,
        m[3] * g + weight * 1e-3,
        weight,
        weight * arm,
        weight * v.track,
    ]
}

/// Damped Newton iteration on the static residual from `q0`, the Jacobian by finite
/// differences of the residual.
fn newton(
    model: &Model,
    q0: [f64; DOF],
    scale: &[f64; DOF],
    slopes: Slopes,
) -> Result<[f64; DOF], String> {
    let mut q = q0;
    let mut direction = [0.0f64; DOF];
    let mut r = static_residual(model, &q, scale);
    // Converged once the scaled residual is below CONVERGED; then a few more iterations polish
    // it to rounding level, keeping the best iterate (rounding can make the last bits cycle).
    const CONVERGED: f64 = 1e-12;
    const POLISH: usize = 3;
    const ROUNDING_FLOOR: f64 = 1e-8;
    let mut best = (r.amax(), q);
    let mut previous = f64::INFINITY;
    let mut polished = 0;
    for _ in 0..200 {
        let norm = r.amax();
        if norm < best.0 {
            best = (norm, q);
        }
        if best.0 < CONVERGED {
            if polished == POLISH || best.0 == 0.0 {
                return Ok(best.1);
            }
            polished += 1;
        }
        let jac = static_jacobian(model, &q, scale, slopes, &direction);
        let Some(dq) = jac.lu().solve(&(-r)) else {
            return Err("the stiffness matrix is singular (a corner without a spring?)".into());
        };
        direction = std::array::from_fn(|i| dq[i]);
        // With very stiff tables (1e10 N/m) the forces' own rounding keeps the residual above
        // CONVERGED; a residual that no longer falls, with a Newton correction at rounding
        // level, then means there is nothing left to gain.
        let size = q.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        let stalled = norm > 0.5 * previous && dq.amax() <= 1e-14 * size;
        if best.0 >= CONVERGED && norm < ROUNDING_FLOOR && stalled {
            return Ok(best.1);
        }
        previous = norm;
        // Backtracking: accept the full Newton step unless it increases the residual's 2-norm
        // (the Newton direction always decreases it locally; the max-norm need not).
        let mut alpha = 1.0;
        loop {
            let trial: [f64; DOF] = std::array::from_fn(|i| q[i] + alpha * dq[i]);
            let rt = static_residual(model, &trial, scale);
            if rt.norm() <= r.norm() || alpha < 1e-6 || best.0 < CONVERGED {
                q = trial;
                r = rt;
                break;
            }
            alpha *= 0.5;
        }
        if q.iter().any(|x| !x.is_finite()) {
            return Err("Newton's method diverged".into());
        }
    }
    if best.0 < CONVERGED {
        return Ok(best.1);
    }
    Err(format!(
        "Newton's method did not converge in 200 iterations (scaled residual {:e})",
        best.0
    ))
}
