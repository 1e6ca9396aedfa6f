//! Vehicle parameters (paper Section 3) with their units and valid ranges.

use crate::curve::Element;

/// Parameters of one axle: wheels 1 and 3 (front) or 2 and 4 (rear).
#[derive(Debug, Clone, PartialEq)]
pub struct Axle {
    /// Unsprung mass of one wheel, `m_i`, kg (> 0).
    pub unsprung_mass: f64,
    /// Tyre vertical stiffness, `k_i1`, N/m (> 0).
    pub tire_stiffness: f64,
    /// Tyre vertical damping, `c_i1`, N s/m (>= 0).
    pub tire_damping: f64,
    /// Suspension spring, `F(deflection)`; deflection in m, positive in extension.
    pub spring: Element,
    /// Suspension damper, `F(velocity)`; velocity in m/s, positive in extension.
    pub damper: Element,
    /// Bump stop, if any (not scaled by the stiffness factor, not linearised).
    pub bump_stop: Option<super::suspension::Stop>,
    /// Rebound stop, if any.
    pub rebound_stop: Option<super::suspension::Stop>,
    /// Tyre radius, m (> 0), for tyre enveloping.
    pub tire_radius: Option<f64>,
}

/// The vehicle of paper Fig. 1.
#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    /// Sprung (platform) mass `m_p`, kg (> 0).
    pub sprung_mass: f64,
    /// Distance from the centre of mass to the front axle, `a1`, m (> 0).
    pub cg_to_front: f64,
    /// Distance from the centre of mass to the rear axle, `a2`, m (> 0).
    pub cg_to_rear: f64,
    /// Track width, `a3`, m (> 0): the corners sit at +-a3/2.
    pub track: f64,
    /// Roll moment of inertia `I_xx`, kg m^2 (> 0).
    pub roll_inertia: f64,
    /// Pitch moment of inertia `I_yy`, kg m^2 (> 0).
    pub pitch_inertia: f64,
    /// Gravitational acceleration `g`, m/s^2 (>= 0).
    pub gravity: f64,
    /// Front axle (wheels 1 and 3).
    pub front: Axle,
    /// Rear axle (wheels 2 and 4).
    pub rear: Axle,
    /// How the tyres meet the road.
    pub tire_contact: super::tyre::Contact,
}

impl Axle {
    /// The axle's tyre.
    pub fn tyre(&self, contact: super::tyre::Contact) -> super::tyre::Tyre {
        super::tyre::Tyre {
            stiffness: self.tire_stiffness,
            damping: self.tire_damping,
            contact,
        }
    }

    /// The axle's suspension (one corner's spring and damper).
    pub fn suspension(&self) -> super::suspension::CornerSuspension {
        super::suspension::CornerSuspension {
            spring: self.spring.clone(),
            damper: self.damper.clone(),
            bump_stop: self.bump_stop.clone(),
            rebound_stop: self.rebound_stop.clone(),
        }
    }
}

impl Vehicle {
    /// Wheelbase `a1 + a2`, m.
    pub fn wheelbase(&self) -> f64 {
        self.cg_to_front + self.cg_to_rear
    }

    /// The mass matrix diagonal in DOF order: `m1 m2 m3 m4 m_p I_yy I_xx`.
    pub fn mass_diagonal(&self) -> [f64; super::DOF] {
        [
            self.front.unsprung_mass,
            self.rear.unsprung_mass,
            self.front.unsprung_mass,
            self.rear.unsprung_mass,
            self.sprung_mass,
            self.pitch_inertia,
            self.roll_inertia,
        ]
    }

    /// The same vehicle with both springs replaced by their equivalent linear rates.
    pub fn with_linear_springs(&self) -> Vehicle {
        let mut v = self.clone();
        v.front.spring = v.front.spring.linearised();
        v.rear.spring = v.rear.spring.linearised();
        v
    }

    /// The axle of corner `i` (0 FL, 1 RL, 2 FR, 3 RR).
    pub fn axle(&self, corner: usize) -> &Axle {
        if corner.is_multiple_of(2) {
            &self.front
        } else {
            &self.rear
        }
    }
}

/// Paper Eq. (5): `I_xx = m_p (a3^2 + a4^2) / 12`.
pub fn roll_inertia_eq5(sprung_mass: f64, track: f64, height: f64) -> f64 {
    sprung_mass * (track * track + height * height) / 12.0
}

/// Paper Eq. (5): `I_yy = m_p ((a1 + a2)^2 + a4^2) / 12 + m_p ((a2 - a1) / 2)^2`.
pub fn pitch_inertia_eq5(sprung_mass: f64, a1: f64, a2: f64, height: f64) -> f64 {
    let wb = a1 + a2;
    let off = (a2 - a1) / 2.0;
    sprung_mass * (wb * wb + height * height) / 12.0 + sprung_mass * off * off
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The reference notes give Eq. (5) values of 2075.2 / 6212.9 (roll) and 7137.7 / 20435.4
    /// (pitch) kg m^2 for the unloaded / loaded truck.
    #[test]
    fn eq5_matches_the_reference_values() {
        let close = |a: f64, b: f64| (a - b).abs() < 0.06;
        assert!(close(roll_inertia_eq5(3240.0, 1.7, 2.19), 2075.2));
        assert!(close(roll_inertia_eq5(9700.0, 1.7, 2.19), 6212.9));
        assert!(close(pitch_inertia_eq5(3240.0, 1.218, 2.682, 2.19), 7137.7));
        assert!(close(
            pitch_inertia_eq5(9700.0, 2.613, 1.287, 2.19),
            20435.4
        ));
    }
}
