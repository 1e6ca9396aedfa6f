//! The suspension between the platform and a wheel: a spring and a damper in parallel, each a
//! tabulated curve or a linear rate, paper Eq. (3), plus bump and rebound stops that engage at
//! fixed deflections. The one home of the suspension force and its strain energy.

use crate::curve::{Curve, Element, SegmentCache};

/// Look-up hints of one corner's elements (the curve segments used last); the default is
/// valid for any suspension, hints filled by one suspension are valid for it only.
#[derive(Debug, Clone, Copy, Default)]
pub struct Hints {
    spring: SegmentCache,
    damper: SegmentCache,
    bump: SegmentCache,
    rebound: SegmentCache,
}

/// A travel stop: engages at deflection `at` and then pushes back with `force(penetration)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Stop {
    /// Suspension deflection at which it touches, m (the spring table's axis: extension +, from
    /// the free length).
    pub at: f64,
    /// Force (N, >= 0) against penetration (m, >= 0): a rate or a table from (0, 0).
    pub force: Element,
}

impl Stop {
    #[inline(always)]
    fn push(&self, penetration: f64, hint: &mut SegmentCache) -> f64 {
        self.force.force_cached(penetration, hint)
    }

    fn energy(&self, penetration: f64) -> f64 {
        element_energy(&self.force, penetration)
    }
}

/// The suspension of one corner.
#[derive(Debug, Clone, PartialEq)]
pub struct CornerSuspension {
    /// Spring force `F(d)`, N, deflection `d = u_i - x_i` in m, extension and tension positive.
    pub spring: Element,
    /// Damper force `F(v)`, N, deflection rate in m/s, extension and tension positive.
    pub damper: Element,
    /// Bump stop: engaged when `d < at`, it adds `-F(at - d)` (pushes the ends apart).
    pub bump_stop: Option<Stop>,
    /// Rebound stop: engaged when `d > at`, it adds `+F(d - at)` (pulls them together).
    pub rebound_stop: Option<Stop>,
}

impl CornerSuspension {
    /// Suspension force `F_i2 = S(d) + D(d') + stops`, N (tension +), and the stops' share.
    #[inline(always)]
    pub fn force(&self, deflection: f64, rate: f64, hints: &mut Hints) -> (f64, f64) {
        self.force_with::<true>(deflection, rate, hints)
    }

    /// [`CornerSuspension::force`] with the stops looked at only when `STOPS`: `false` is for a
    /// suspension without stops (see [`CornerSuspension::has_stops`]), where it gives the same
    /// values without testing for them.
    #[inline(always)]
    pub fn force_with<const STOPS: bool>(
        &self,
        deflection: f64,
        rate: f64,
        hints: &mut Hints,
    ) -> (f64, f64) {
        let f = self.spring.force_cached(deflection, &mut hints.spring)
            + self.damper.force_cached(rate, &mut hints.damper);
        if !STOPS {
            debug_assert!(!self.has_stops());
            return (f, 0.0);
        }
        let stop = self.stop_force(deflection, hints);
        // Only an engaged stop adds anything: no `+ 0.0` that could turn a -0 force into +0.
        if stop != 0.0 {
            (f + stop, stop)
        } else {
            (f, 0.0)
        }
    }

    #[inline(always)]
    fn stop_force(&self, d: f64, hints: &mut Hints) -> f64 {
        let mut f = 0.0;
        if let Some(b) = &self.bump_stop {
            if d < b.at {
                f -= b.push(b.at - d, &mut hints.bump);
            }
        }
        if let Some(r) = &self.rebound_stop {
            if d > r.at {
                f += r.push(d - r.at, &mut hints.rebound);
            }
        }
        f
    }

    /// True when the suspension has a bump or a rebound stop.
    pub fn has_stops(&self) -> bool {
        self.bump_stop.is_some() || self.rebound_stop.is_some()
    }

    /// Which stops are engaged at `deflection`: (bump, rebound).
    #[inline(always)]
    pub fn engaged(&self, deflection: f64) -> (bool, bool) {
        (
            self.bump_stop.as_ref().is_some_and(|b| deflection < b.at),
            self.rebound_stop
                .as_ref()
                .is_some_and(|r| deflection > r.at),
        )
    }

    /// Whether the spring and the damper are evaluated outside their tables.
    #[inline(always)]
    pub fn outside(&self, deflection: f64, rate: f64) -> (bool, bool) {
        (
            self.spring.is_outside(deflection),
            self.damper.is_outside(rate),
        )
    }

    /// Strain energy of the spring and the stops at `deflection`, J: `integral_0^d S(x) dx` plus
    /// `integral_0^p F(p) dp` of each engaged stop.
    pub fn energy(&self, deflection: f64) -> f64 {
        let mut e = element_energy(&self.spring, deflection);
        if let Some(b) = &self.bump_stop {
            if deflection < b.at {
                e += b.energy(b.at - deflection);
            }
        }
        if let Some(r) = &self.rebound_stop {
            if deflection > r.at {
                e += r.energy(deflection - r.at);
            }
        }
        e
    }
}

/// `integral_0^d F(x) dx` of an element.
fn element_energy(e: &Element, d: f64) -> f64 {
    match e {
        Element::Linear(k) => 0.5 * k * d * d,
        Element::Table(c) => integrate_curve(c, d),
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

    fn plain(spring: Element) -> CornerSuspension {
        CornerSuspension {
            spring,
            damper: Element::Linear(0.0),
            bump_stop: None,
            rebound_stop: None,
        }
    }

    #[test]
    fn strain_energy_of_a_table_is_the_exact_integral() {
        // F = 2x for x < 0, 6x for x > 0: integral_0^d is x^2 or 3x^2.
        let c = Curve::new("t", vec![-1.0, 0.0, 1.0], vec![-2.0, 0.0, 6.0]).unwrap();
        let s = plain(Element::Table(c));
        assert!((s.energy(0.5) - 0.75).abs() < 1e-15);
        assert!((s.energy(-0.5) - 0.25).abs() < 1e-15);
        assert!((s.energy(2.0) - 12.0).abs() < 1e-12); // extended beyond the table
    }

    #[test]
    fn stops_push_back_beyond_their_positions() {
        let mut s = plain(Element::Linear(1e4));
        s.bump_stop = Some(Stop {
            at: -0.2,
            force: Element::Linear(1e6),
        });
        let table = Curve::new("r", vec![0.0, 0.01, 0.02], vec![0.0, 100.0, 1100.0]).unwrap();
        s.rebound_stop = Some(Stop {
            at: 0.05,
            force: Element::Table(table),
        });
        let mut h = Hints::default();
        // Between the stops: the spring alone.
        assert_eq!(s.force(-0.1, 0.0, &mut h), (-1000.0, 0.0));
        // 1 cm into the bump stop: spring -2100 N, stop pushes apart (compression, -) 1e4 N.
        let (f, stop) = s.force(-0.21, 0.0, &mut h);
        assert!((stop + 1e4).abs() < 1e-9 && (f + 2100.0 + 1e4).abs() < 1e-9);
        // 1.5 cm past the rebound stop: table 600 N, pulling (+).
        let (f, stop) = s.force(0.065, 0.0, &mut h);
        assert!((stop - 600.0).abs() < 1e-9 && (f - 650.0 - 600.0).abs() < 1e-9);
        assert_eq!(s.engaged(-0.21), (true, false));
        assert_eq!(s.engaged(0.065), (false, true));
        // Energy: spring 0.5 k d^2 plus the stop's 0.5 k p^2.
        let e = s.energy(-0.21);
        assert!((e - (0.5 * 1e4 * 0.21 * 0.21 + 0.5 * 1e6 * 0.01 * 0.01)).abs() < 1e-9);
        // Table stop energy: trapezoids 0.5 * 0.01 * 100 + 0.5 * 0.005 * (100 + 600).
        let e = s.energy(0.065) - 0.5 * 1e4 * 0.065 * 0.065;
        assert!((e - (0.5 + 1.75)).abs() < 1e-9, "{e}");
    }
}
