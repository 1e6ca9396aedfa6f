//! The tyre: a spring-damper between the wheel and the road, paper Eq. (3), either glued to the
//! road (the paper's bilateral tyre, which may pull) or unilateral (it only pushes, and the
//! wheel leaves the road when it would pull). The one home of the tyre force and its strain
//! energy.

use crate::named::named_enum;

named_enum! {
    /// How the tyre meets the road (`tire.contact`).
    #[derive(Default)]
    pub enum Contact: "tyre contact" {
        /// The tyre only pushes: no force when the wheel is off the road, and the damper can
        /// never make it pull.
        #[default]
        Unilateral = "unilateral",
        /// The paper's model: a linear spring-damper that also pulls the wheel down.
        Bilateral = "bilateral",
    }
}

/// Vertical tyre parameters of one wheel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tyre {
    /// Vertical stiffness `k_i1`, N/m (> 0).
    pub stiffness: f64,
    /// Vertical damping `c_i1`, N s/m (>= 0).
    pub damping: f64,
    /// Contact model.
    pub contact: Contact,
}

impl Tyre {
    /// Tyre force `F_i1`, N, tension positive, from the deflection `delta = x_i - z_i` (m,
    /// extension positive) and its rate (m/s):
    /// - bilateral (paper Eq. (3)): `k delta + c delta'`;
    /// - unilateral: 0 when `delta >= 0` (the wheel is off the road), else
    ///   `min(0, k delta + c delta')`.
    #[inline(always)]
    pub fn force(&self, deflection: f64, rate: f64) -> f64 {
        let linear = self.stiffness * deflection + self.damping * rate;
        match self.contact {
            Contact::Bilateral => linear,
            Contact::Unilateral => {
                if deflection >= 0.0 {
                    0.0
                } else {
                    linear.min(0.0)
                }
            }
        }
    }

    /// True when the tyre touches the road: its deflection is compressive (`delta < 0`).
    #[inline(always)]
    pub fn in_contact(deflection: f64) -> bool {
        deflection < 0.0
    }

    /// Strain energy at `deflection`, J (none off the road for a unilateral tyre).
    pub fn energy(&self, deflection: f64) -> f64 {
        match self.contact {
            Contact::Unilateral if deflection >= 0.0 => 0.0,
            _ => 0.5 * self.stiffness * deflection * deflection,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tyre(contact: Contact) -> Tyre {
        Tyre {
            stiffness: 1e6,
            damping: 1e3,
            contact,
        }
    }

    #[test]
    fn unilateral_tyre_never_pulls() {
        let (u, b) = (tyre(Contact::Unilateral), tyre(Contact::Bilateral));
        // Compressed and compressing: both push the same.
        assert_eq!(u.force(-0.01, -0.5), b.force(-0.01, -0.5));
        assert_eq!(u.force(-0.01, -0.5), -10_500.0);
        // Compressed but extending fast: the damper would pull; the unilateral tyre gives 0.
        assert_eq!(b.force(-0.001, 2.0), 1_000.0);
        assert_eq!(u.force(-0.001, 2.0), 0.0);
        // Off the road.
        assert_eq!(u.force(0.02, -1.0), 0.0);
        assert_eq!(b.force(0.02, 0.0), 20_000.0);
        assert_eq!(u.energy(0.02), 0.0);
        assert_eq!(b.energy(0.02), 200.0);
        assert!(Tyre::in_contact(-1e-9) && !Tyre::in_contact(0.0));
    }
}
