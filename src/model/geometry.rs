//! Chassis geometry: where the corners and any other chassis point sit, and how they move with
//! the platform's bounce, pitch and roll (paper Eq. (2)). The one home of the levers, the
//! half-track and point kinematics, for the equations of motion, the frequency response and the
//! comfort points alike.
//!
//! Chassis coordinates: x forward from the centre of mass, y to the left. A point at `(x, y)`
//! moves vertically by `u = xp + l theta1 + s theta2` (small angle) with lever `l = -x` and side
//! `s = y`: positive `theta1` lowers the front, positive `theta2` raises the left.

use super::vehicle::Vehicle;
use super::DOF;
use crate::named::named_enum;

named_enum! {
    /// Corner kinematics of paper Eq. (2) (`suspension.kinematics`).
    pub enum Kinematics: "kinematics" {
        /// The paper's small-rotation form `u_i = xp + l_i theta1 + s_i theta2`.
        SmallAngle = "small-angle",
        /// The sin/cos form `u_i = xp + l_i sin(theta1) + s_i cos(theta1) sin(theta2)`.
        Exact = "exact",
    }
}

/// A point fixed to the chassis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChassisPoint {
    /// Pitch lever `l = -x`, m (negative ahead of the centre of mass).
    pub lever: f64,
    /// Roll lever `s = y`, m (positive on the left).
    pub side: f64,
}

impl ChassisPoint {
    /// The point at `x` (m, forward) and `y` (m, left) from the centre of mass.
    pub fn at(x: f64, y: f64) -> ChassisPoint {
        ChassisPoint { lever: -x, side: y }
    }

    /// Vertical displacement `u` and the Jacobian row `(du/dtheta1, du/dtheta2)` (`du/dxp` = 1)
    /// at displacements `q` (DOF order), paper Eq. (2). `trig` holds `(sin, cos)` of theta1 and
    /// theta2 for the exact form; `EXACT` is a compile-time choice so that the small-angle path
    /// carries no trigonometry at all (a run-time match let the optimiser compute `sin_cos`
    /// speculatively).
    #[inline(always)]
    pub fn displacement<const EXACT: bool>(
        &self,
        q: &[f64],
        trig: [(f64, f64); 2],
    ) -> (f64, f64, f64) {
        let xp = q[4];
        if EXACT {
            let [(s1, c1), (s2, c2)] = trig;
            (
                xp + self.lever * s1 + self.side * c1 * s2,
                self.lever * c1 - self.side * s1 * s2,
                self.side * c1 * c2,
            )
        } else {
            (
                xp + self.lever * q[5] + self.side * q[6],
                self.lever,
                self.side,
            )
        }
    }

    /// The small-angle Jacobian row of the point with respect to `(xp, theta1, theta2)`, the
    /// linearisation of [`ChassisPoint::displacement`] at zero rotation.
    pub fn jacobian_row(&self) -> [f64; 3] {
        [1.0, self.lever, self.side]
    }

    /// The small-angle displacement from the platform DOFs of `q` (DOF order, any scalar that
    /// is a linear combination of them: displacements, complex amplitudes, accelerations).
    pub fn linear<T>(&self, q: &[T; DOF]) -> T
    where
        T: Copy + std::ops::Add<Output = T> + std::ops::Mul<f64, Output = T>,
    {
        q[4] + q[5] * self.lever + q[6] * self.side
    }
}

/// Accelerations `(a_x, a_y, a_z)` (m/s^2) of a point of the chassis at `x` (forward), `y`
/// (left), `z` (up) from the centre of mass, from the platform's accelerations `xp''`,
/// `theta1''`, `theta2''` (small angle, kinematic, consistent with paper Eq. (2)): vertical
/// `a_z = xp'' - x theta1'' + y theta2''`, fore-aft `a_x = z theta1''` (the nose pitching down
/// throws a point above the centre of mass forward), lateral `a_y = -z theta2''`. Any scalar
/// that is linear in the accelerations works: values in time, complex amplitudes in frequency.
#[inline(always)]
pub fn point_accelerations<T>(x: f64, y: f64, z: f64, platform: [T; 3]) -> [T; 3]
where
    T: Copy + std::ops::Add<Output = T> + std::ops::Mul<f64, Output = T>,
{
    let [a_xp, a_pitch, a_roll] = platform;
    [
        a_pitch * z,
        a_roll * (-z),
        ChassisPoint::at(x, y).linear(&[a_xp, a_xp, a_xp, a_xp, a_xp, a_pitch, a_roll]),
    ]
}

/// The four corners of a vehicle, in the paper's order 1 FL, 2 RL, 3 FR, 4 RR: levers
/// `l = (-a1, +a2, -a1, +a2)`, sides `s = (+a3/2, +a3/2, -a3/2, -a3/2)`.
pub fn corners(v: &Vehicle) -> [ChassisPoint; 4] {
    let (a1, a2, h) = (v.cg_to_front, v.cg_to_rear, v.track / 2.0);
    [
        ChassisPoint::at(a1, h),
        ChassisPoint::at(-a2, h),
        ChassisPoint::at(a1, -h),
        ChassisPoint::at(-a2, -h),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_and_small_angle_agree_at_zero_rotation_and_to_first_order() {
        let p = ChassisPoint::at(2.0, -0.85);
        let q = [0.0, 0.0, 0.0, 0.0, 0.1, 0.0, 0.0];
        let small = p.displacement::<false>(&q, [(0.0, 1.0); 2]);
        let exact = p.displacement::<true>(&q, [(0.0, 1.0); 2]);
        assert_eq!(small, exact);
        assert_eq!(small, (0.1, -2.0, -0.85));
        let q: [f64; 7] = [0.0, 0.0, 0.0, 0.0, 0.0, 1e-4, 2e-4];
        let trig = [q[5].sin_cos(), q[6].sin_cos()];
        let (ue, _, _) = p.displacement::<true>(&q, trig);
        let (us, _, _) = p.displacement::<false>(&q, trig);
        assert!((ue - us).abs() < 1e-7, "{ue} vs {us}");
        assert_eq!(p.linear(&q), us);
    }
}
