//! The suspension between the platform and a wheel: a spring and a damper in parallel, each a
//! tabulated curve or a linear rate, paper Eq. (3). The one home of the suspension force and its
//! strain energy.

use crate::curve::{Curve, Element};

/// Look-up hints of one corner's elements (curve segments); any value is valid.
#[derive(Debug, Clone, Copy, Default)]
pub struct Hints {
    spring: usize,
    damper: usize,
}

/// The suspension of one corner.
#[derive(Debug, Clone, PartialEq)]
pub struct CornerSuspension {
    /// Spring force `F(d)`, N, deflection `d = u_i - x_i` in m, extension and tension positive.
    pub spring: Element,
    /// Damper force `F(v)`, N, deflection rate in m/s, extension and tension positive.
    pub damper: Element,
}

impl CornerSuspension {
    /// Suspension force `F_i2 = S(d) + D(d')`, N (tension +).
    #[inline(always)]
    pub fn force(&self, deflection: f64, rate: f64, hints: &mut Hints) -> f64 {
        self.spring.force_from(deflection, &mut hints.spring)
            + self.damper.force_from(rate, &mut hints.damper)
    }

    /// Whether the spring and the damper are evaluated outside their tables.
    #[inline(always)]
    pub fn outside(&self, deflection: f64, rate: f64) -> (bool, bool) {
        (
            self.spring.is_outside(deflection),
            self.damper.is_outside(rate),
        )
    }

    /// Strain energy of the spring at `deflection`, J: `integral_0^d S(x) dx`.
    pub fn energy(&self, deflection: f64) -> f64 {
        match &self.spring {
            Element::Linear(k) => 0.5 * k * deflection * deflection,
            Element::Table(c) => integrate_curve(c, deflection),
        }
    }
}

/// `integral_0^d F(x) dx` of a piecewise-linear curve (trapezoids are exact on it).
fn integrate_curve(c: &Curve, d: f64) -> f64 {
    // Every sub-interval between 0, d and the breakpoints inside lies within one segment.
    let mut pts: Vec<f64> = c
        .x()
        .iter()
        .copied()
        .filter(|&x| (x > 0.0_f64.min(d)) && (x < 0.0_f64.max(d)))
        .collect();
    pts.push(0.0);
    pts.push(d);
    pts.sort_by(f64::total_cmp);
    let area: f64 = pts
        .windows(2)
        .map(|w| 0.5 * (c.eval(w[0]) + c.eval(w[1])) * (w[1] - w[0]))
        .sum();
    if d >= 0.0 {
        area
    } else {
        -area
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strain_energy_of_a_table_is_the_exact_integral() {
        // F = 2x for x < 0, 6x for x > 0: integral_0^d is x^2 or 3x^2.
        let c = Curve::new("t", vec![-1.0, 0.0, 1.0], vec![-2.0, 0.0, 6.0]).unwrap();
        let s = CornerSuspension {
            spring: Element::Table(c),
            damper: Element::Linear(0.0),
        };
        assert!((s.energy(0.5) - 0.75).abs() < 1e-15);
        assert!((s.energy(-0.5) - 0.25).abs() < 1e-15);
        assert!((s.energy(2.0) - 12.0).abs() < 1e-12); // extended beyond the table
    }
}
