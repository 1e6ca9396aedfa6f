//! Whether an equilibrium is stable: the eigenvalues of the model linearised there, and when
//! it is not, the motion that grows, named as modes are.

use super::linear::Linearisation;
use super::modes::name_of;
use crate::model::DOF;

/// The growth rate (1/s) below which a positive real part of an eigenvalue is taken as the
/// finite-difference noise of a marginal mode (an undamped or free motion, whose exact real part
/// is 0), relative to the largest eigenvalue modulus: 1e-6 |lambda|_max, and at least 1e-6 1/s.
/// A growth rate that small takes at least 1e6 oscillation periods of the stiffest mode to
/// double an amplitude.
pub const UNSTABLE_RELATIVE_TOLERANCE: f64 = 1e-6;

/// Why `lin` (normally the model at its static equilibrium) is an unstable equilibrium, if it
/// is: the largest real part of its state matrix's eigenvalues is positive beyond
/// [`UNSTABLE_RELATIVE_TOLERANCE`]; the sentence names it and, when the tangent stiffness has a
/// negative eigenvalue, the motion that grows (by the DOF group holding most of the energy of
/// its eigenvector, as modes are named). The central-difference linearisation is the one to
/// judge by: at a kink of a curve (a damper at zero velocity) it takes the mean of the two
/// slopes, as a small oscillation about the kink sees; one-sided differences would pair the
/// compression slope of one corner with the rebound slope of another, an unphysical mix.
pub fn instability(lin: &Linearisation) -> Option<String> {
    let eigenvalues = lin.eigenvalues();
    let lambda_max = eigenvalues.iter().map(|l| l.norm()).fold(0.0, f64::max);
    let worst = eigenvalues
        .iter()
        .copied()
        .max_by(|a, b| a.re.total_cmp(&b.re))?;
    let tolerance = UNSTABLE_RELATIVE_TOLERANCE * lambda_max.max(1.0);
    if worst.re <= tolerance {
        return None;
    }
    let mut text = format!(
        "the static equilibrium is unstable: the model linearised there has an eigenvalue \
         {:.4} {} {:.4}i 1/s, whose real part is positive (a disturbance grows as \
         exp({:.4} t))",
        worst.re,
        if worst.im < 0.0 { '-' } else { '+' },
        worst.im.abs(),
        worst.re
    );
    let eig = lin.undamped_eigen();
    let (k, w2) = eig
        .eigenvalues
        .iter()
        .copied()
        .enumerate()
        .fold((0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
    if w2 < 0.0 {
        let shape: [f64; DOF] = std::array::from_fn(|i| eig.eigenvectors[(i, k)] / lin.m[i].sqrt());
        let mass: f64 = (0..DOF).map(|i| lin.m[i] * shape[i] * shape[i]).sum();
        let share: [f64; DOF] = std::array::from_fn(|i| lin.m[i] * shape[i] * shape[i] / mass);
        text += &format!(
            "; the tangent stiffness is negative for the {} motion (omega^2 = {w2:.4e} \
             1/s^2): a spring or stop whose rate is negative there",
            name_of(&shape, &share)
        );
    }
    Some(text)
}
