//! Statistical (equivalent) linearisation: each nonlinear element of the model replaced by the
//! straight line that fits it best, in the mean-square sense, for the Gaussian motion the
//! element actually sees (Roberts and Spanos, *Random Vibration and Statistical Linearization*,
//! 1990, ch. 4; for vehicles e.g. Cebon 1999, Section 4.4).
//!
//! For an element force `F(q)` whose input `q ~ N(mu, sigma^2)` (a deflection or a deflection
//! rate), the gain and the mean force that minimise `E[(F(q) - F0 - k (q - mu))^2]` are
//!
//! `k_eq = E[F'(q)]` (Price's theorem; the Gaussian's own derivative integrates by parts) and
//! `F0 = E[F(q)]`,
//!
//! both in closed form for the piecewise-linear curves of the model ([`Kinked`]). The spring,
//! the bump and rebound stops of a corner act on the same deflection and are one law; the damper
//! acts on the deflection rate, whose mean is 0 in a stationary response, so an asymmetric
//! damper's mean force `E[D(v)]` is a constant force on the corner (it shifts the mean ride
//! height). A unilateral tyre pushes with `max(0, L)`, `L` the load of the linear tyre
//! (compression +): its gain is `P(L > 0)` on both its rate and its damping, and `P(L < 0)` is
//! the wheel's lift-off probability.
//!
//! The sigmas come from the spectral solution of the equivalent model itself, so the gains are a
//! fixed point, found by iteration from the tangents ([`fixed_point`]); the mean state is the
//! static equilibrium of the equivalent model, whose elements pass through `E[F]` at the mean.

use super::equilibrium::static_equilibrium;
use crate::curve::{Curve, Element};
use crate::model::{rest_state, Contact, CornerSuspension, Model, Stop, Tyre, DOF};
use std::f64::consts::{FRAC_1_SQRT_2, PI};
use std::path::Path;

/// Relative change of every sigma and mean (over its sigma) between two iterations below
/// which the fixed point is taken as found.
pub const TOLERANCE: f64 = 1e-6;

/// The most iterations [`fixed_point`] makes before it gives up.
pub const MAX_ITERATIONS: usize = 200;

/// Lift-off probability above which a wheel's linear (spectral) response is not to be trusted.
pub const LIFT_OFF_LIMIT: f64 = 0.01;

/// Standard normal density.
fn density(z: f64) -> f64 {
    (-0.5 * z * z).exp() / (2.0 * PI).sqrt()
}

/// Standard normal distribution function `P(N(0, 1) < z)`, accurate in both tails.
pub fn normal_cdf(z: f64) -> f64 {
    0.5 * libm::erfc(-z * FRAC_1_SQRT_2)
}

/// A continuous piecewise-linear function on the whole line:
/// `f(x) = a + b x + sum_k dk max(0, x - xk)` (slope `b` left of every kink, each kink adding
/// `dk`). The tables of the model extend their end segments linearly, so every element, and the
/// sum of a spring and its stops, is one of these.
#[derive(Debug, Clone, PartialEq)]
pub struct Kinked {
    a: f64,
    b: f64,
    /// `(xk, dk)`.
    kinks: Vec<(f64, f64)>,
}

impl Kinked {
    /// `f(x) = rate x`.
    pub fn linear(rate: f64) -> Kinked {
        Kinked {
            a: 0.0,
            b: rate,
            kinks: Vec::new(),
        }
    }

    /// The curve of `table` (linearly extended beyond its ends, as the model evaluates it).
    pub fn of_curve(table: &Curve) -> Kinked {
        let (x, y) = (table.x(), table.y());
        let slope = |i: usize| (y[i + 1] - y[i]) / (x[i + 1] - x[i]);
        let b = slope(0);
        let kinks = (1..x.len() - 1)
            .map(|i| (x[i], slope(i) - slope(i - 1)))
            .filter(|(_, d)| *d != 0.0)
            .collect();
        Kinked {
            a: y[0] - b * x[0],
            b,
            kinks,
        }
    }

    /// The force law of `element`.
    pub fn of_element(element: &Element) -> Kinked {
        match element {
            Element::Linear(k) => Kinked::linear(*k),
            Element::Table(c) => Kinked::of_curve(c),
        }
    }

    /// The force of a corner's spring and stops against its deflection: the spring, plus
    /// `-F(at - d)` of a bump stop for `d < at` and `+F(d - at)` of a rebound stop for `d > at`
    /// (as [`CornerSuspension::force`]).
    pub fn of_spring_and_stops(s: &CornerSuspension) -> Kinked {
        let mut law = Kinked::of_element(&s.spring);
        if let Some(stop) = &s.bump_stop {
            law.add_bump(stop);
        }
        if let Some(stop) = &s.rebound_stop {
            law.add_rebound(stop);
        }
        law
    }

    /// Add `g(d) = -F(at - d)` for `d < at`, 0 beyond: with `F(p) = sum_j ej max(0, p - pj)`
    /// (`pj >= 0`, the stop's law from (0, 0)), each term is `-ej max(0, c - d)` with
    /// `c = at - pj`, and `max(0, c - d) = max(0, d - c) - (d - c)`.
    fn add_bump(&mut self, stop: &Stop) {
        for (p, e) in stop_terms(&stop.force) {
            let c = stop.at - p;
            self.a -= e * c;
            self.b += e;
            self.kinks.push((c, -e));
        }
    }

    /// Add `g(d) = F(d - at)` for `d > at`, 0 before: kinks at `at + pj`.
    fn add_rebound(&mut self, stop: &Stop) {
        for (p, e) in stop_terms(&stop.force) {
            self.kinks.push((stop.at + p, e));
        }
    }

    /// True when the function is a straight line.
    pub fn is_straight(&self) -> bool {
        self.kinks.is_empty()
    }

    /// `f(x)`.
    pub fn value(&self, x: f64) -> f64 {
        self.a
            + self.b * x
            + self
                .kinks
                .iter()
                .map(|(k, d)| d * (x - k).max(0.0))
                .sum::<f64>()
    }

    /// `E[f(q)]` for `q ~ N(mu, sigma^2)`: `E[max(0, q - xk)] = m Phi(m / s) + s phi(m / s)`,
    /// `m = mu - xk`; with `sigma = 0`, `f(mu)`.
    pub fn mean(&self, mu: f64, sigma: f64) -> f64 {
        let ramp = |m: f64| {
            if sigma > 0.0 {
                let z = m / sigma;
                m * normal_cdf(z) + sigma * density(z)
            } else {
                m.max(0.0)
            }
        };
        self.a
            + self.b * mu
            + self
                .kinks
                .iter()
                .map(|(k, d)| d * ramp(mu - k))
                .sum::<f64>()
    }

    /// `E[f'(q)]` for `q ~ N(mu, sigma^2)`: `b + sum_k dk Phi((mu - xk) / sigma)`; with
    /// `sigma = 0` the tangent at `mu`, the mean of the two one-sided slopes at a kink (as a
    /// central difference gives).
    pub fn gain(&self, mu: f64, sigma: f64) -> f64 {
        let step = |m: f64| {
            if sigma > 0.0 {
                normal_cdf(m / sigma)
            } else if m > 0.0 {
                1.0
            } else if m < 0.0 {
                0.0
            } else {
                0.5
            }
        };
        self.b
            + self
                .kinks
                .iter()
                .map(|(k, d)| d * step(mu - k))
                .sum::<f64>()
    }
}

/// A stop's force law `F(p)` from (0, 0) as `sum_j ej max(0, p - pj)` over `p >= 0`: the first
/// slope at `p = 0`, then each kink of its table beyond 0.
fn stop_terms(force: &Element) -> Vec<(f64, f64)> {
    let law = Kinked::of_element(force);
    // The slope just right of 0: the line's and every kink's at or left of 0.
    let first = law.b
        + law
            .kinks
            .iter()
            .filter(|(p, _)| *p <= 0.0)
            .map(|(_, d)| d)
            .sum::<f64>();
    let mut terms = vec![(0.0, first)];
    terms.extend(law.kinks.iter().filter(|(p, _)| *p > 0.0).copied());
    terms
}

/// The Gaussian motion of each corner's elements: what one spectral solution gives.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Spread {
    /// Mean suspension deflection, m (extension +).
    pub deflection_mean: [f64; 4],
    /// Its standard deviation, m.
    pub deflection_sd: [f64; 4],
    /// Standard deviation of the deflection rate, m/s (its mean is 0).
    pub rate_sd: [f64; 4],
    /// Mean tyre load, N (compression +).
    pub load_mean: [f64; 4],
    /// Standard deviation of the tyre load of the linear tyre, N.
    pub load_sd: [f64; 4],
}

impl Spread {
    /// The largest relative change from `other`: of each sigma over itself, of each mean over
    /// its sigma.
    fn change(&self, other: &Spread) -> f64 {
        let rel = |a: f64, b: f64, scale: f64| {
            if a == b {
                0.0
            } else {
                (a - b).abs() / scale.abs().max(f64::MIN_POSITIVE)
            }
        };
        (0..4)
            .flat_map(|i| {
                [
                    rel(
                        self.deflection_sd[i],
                        other.deflection_sd[i],
                        other.deflection_sd[i],
                    ),
                    rel(self.rate_sd[i], other.rate_sd[i], other.rate_sd[i]),
                    rel(self.load_sd[i], other.load_sd[i], other.load_sd[i]),
                    rel(
                        self.deflection_mean[i],
                        other.deflection_mean[i],
                        other.deflection_sd[i],
                    ),
                ]
            })
            .fold(0.0, f64::max)
    }
}

impl Spread {
    /// The spread a fraction `r` of the way from `self` to `other`.
    fn toward(&self, other: &Spread, r: f64) -> Spread {
        let mix = |a: [f64; 4], b: [f64; 4]| std::array::from_fn(|i| a[i] + r * (b[i] - a[i]));
        Spread {
            deflection_mean: mix(self.deflection_mean, other.deflection_mean),
            deflection_sd: mix(self.deflection_sd, other.deflection_sd),
            rate_sd: mix(self.rate_sd, other.rate_sd),
            load_mean: mix(self.load_mean, other.load_mean),
            load_sd: mix(self.load_sd, other.load_sd),
        }
    }
}

/// The force laws of a model's corners.
#[derive(Debug, Clone)]
struct Laws {
    spring: [Kinked; 4],
    damper: [Kinked; 4],
    tyres: [Tyre; 4],
}

impl Laws {
    fn of(model: &Model) -> Laws {
        let s = model.suspensions();
        Laws {
            spring: std::array::from_fn(|i| Kinked::of_spring_and_stops(&s[i])),
            damper: std::array::from_fn(|i| Kinked::of_element(&s[i].damper)),
            tyres: *model.tyres(),
        }
    }

    /// Corner `i` is a linear spring-damper (no kink, no stop, a damper through the origin).
    fn corner_is_linear(&self, model: &Model, i: usize) -> bool {
        let s = &model.suspensions()[i];
        matches!(s.spring, Element::Linear(_))
            && matches!(s.damper, Element::Linear(_))
            && !s.has_stops()
    }

    /// Nothing to linearise: every corner linear, every tyre bilateral.
    fn all_linear(&self, model: &Model) -> bool {
        (0..4).all(|i| self.corner_is_linear(model, i))
            && self.tyres.iter().all(|t| t.contact == Contact::Bilateral)
    }
}

/// The lift-off probability `P(load < 0)` of a Gaussian load of mean `mean` and standard
/// deviation `sd` (N); 0 or 1 without spread.
pub fn lift_off_probability(mean: f64, sd: f64) -> f64 {
    if sd > 0.0 {
        normal_cdf(-mean / sd)
    } else if mean < 0.0 {
        1.0
    } else {
        0.0
    }
}

/// The equivalent linear model of `model` for the element motion `spread`, and each unilateral
/// tyre's contact probability used for it (1 for a bilateral tyre). Corners that are linear
/// already and bilateral tyres are kept as they are, so a linear vehicle is its own equivalent.
fn equivalent(model: &Model, laws: &Laws, spread: &Spread) -> crate::Result<(Model, [f64; 4])> {
    let mut suspensions = model.suspensions().clone();
    let mut tyres = *model.tyres();
    let mut contact = [1.0; 4];
    for i in 0..4 {
        if !laws.corner_is_linear(model, i) {
            let (mu, sd) = (spread.deflection_mean[i], spread.deflection_sd[i]);
            let k = laws.spring[i].gain(mu, sd);
            let c = laws.damper[i].gain(0.0, spread.rate_sd[i]);
            // The mean force of the spring and stops at the mean deflection plus the damper's
            // mean force (0 for a symmetric damper): the line through it with slope k.
            let f = laws.spring[i].mean(mu, sd) + laws.damper[i].mean(0.0, spread.rate_sd[i]);
            let line = Curve::new(
                "the equivalent linear spring",
                vec![mu - 1.0, mu + 1.0],
                vec![f - k, f + k],
            )?;
            suspensions[i] = CornerSuspension {
                spring: Element::Table(line),
                damper: Element::Linear(c),
                bump_stop: None,
                rebound_stop: None,
            };
        }
        if tyres[i].contact == Contact::Unilateral {
            let p = lift_off_probability(spread.load_mean[i], spread.load_sd[i]);
            contact[i] = 1.0 - p;
            tyres[i] = Tyre {
                stiffness: tyres[i].stiffness * contact[i],
                damping: tyres[i].damping * contact[i],
                contact: Contact::Bilateral,
            };
        }
    }
    Ok((model.with_elements(suspensions, tyres), contact))
}

/// What a spectral solution of a model gives the iteration: the element motion, with the tyre
/// loads' sigma of the model as it is (its tyres' rates included).
pub type Evaluate<'a> = dyn FnMut(&Model, &[f64; DOF]) -> crate::Result<Spread> + 'a;

/// The statistical linearisation of a model: its equivalent linear model at the fixed point.
#[derive(Debug, Clone)]
pub struct Equivalent {
    /// The equivalent linear model (the model itself when it is linear).
    pub model: Model,
    /// Its mean state: the static equilibrium of the equivalent model.
    pub mean: [f64; DOF],
    /// Iterations made (0 for a linear model).
    pub iterations: usize,
    /// The element motion at the fixed point.
    pub spread: Spread,
    /// Each wheel's lift-off probability `P(tyre load < 0)` of the Gaussian tyre load.
    pub lift_off: [f64; 4],
}

/// The fixed point of the statistical linearisation of `model`, whose static equilibrium is
/// `equilibrium`, with `evaluate` the spectral solution of a model at its mean state.
/// Iteration 0 is the tangent linearisation at the static equilibrium; each iteration builds
/// the equivalent model of the last spread, takes its static equilibrium as the mean and solves
/// it again, until every sigma and mean changes by less than [`TOLERANCE`] (relative).
/// An error when a solution fails (`evaluate`'s), and [`crate::Error::Linearisation`] of
/// scenario `file` when an equivalent model has no static equilibrium or the iteration does not
/// settle in [`MAX_ITERATIONS`].
pub fn fixed_point(
    file: &Path,
    model: &Model,
    equilibrium: &[f64; DOF],
    evaluate: &mut Evaluate<'_>,
) -> crate::Result<Equivalent> {
    let unusable = |message: String| crate::Error::Linearisation {
        file: file.to_path_buf(),
        message,
    };
    let laws = Laws::of(model);
    let mut spread = evaluate(model, equilibrium)?;
    let lift_off =
        |s: &Spread| std::array::from_fn(|i| lift_off_probability(s.load_mean[i], s.load_sd[i]));
    if laws.all_linear(model) {
        return Ok(Equivalent {
            model: model.clone(),
            mean: *equilibrium,
            iterations: 0,
            lift_off: lift_off(&spread),
            spread,
        });
    }
    let mut last_change = f64::INFINITY;
    let mut relax = 1.0f64;
    for iteration in 1..=MAX_ITERATIONS {
        crate::interrupt::check()?;
        let (next, contact) = equivalent(model, &laws, &spread)?;
        let mean = static_equilibrium(&next).map_err(|e| {
            unusable(format!(
                "the equivalent linear model of its statistical linearisation (iteration \
                 {iteration}) has no static equilibrium: {e}"
            ))
        })?;
        let mut measured = evaluate(&next, &mean)?;
        // The loads' sigma of the linear tyre (the law's own `L`), not of the equivalent one
        // whose rates are scaled by the contact probability.
        for (sd, c) in measured.load_sd.iter_mut().zip(contact) {
            if c > 0.0 {
                *sd /= c;
            }
        }
        let change = measured.change(&spread);
        // Plain substitution converges where the map contracts; near a stiff stop a few sigmas
        // away it can overshoot into a 2-cycle (the gain jumps with the sigma). A change that
        // no longer shrinks halves the step towards the new spread, down to 1/16.
        if change >= last_change {
            relax = (relax * 0.5).max(1.0 / 16.0);
        }
        last_change = change;
        spread = if relax < 1.0 {
            spread.toward(&measured, relax)
        } else {
            measured
        };
        if last_change < TOLERANCE {
            return Ok(Equivalent {
                model: next,
                mean,
                iterations: iteration,
                lift_off: lift_off(&spread),
                spread,
            });
        }
    }
    Err(unusable(format!(
        "its statistical linearisation did not settle in {MAX_ITERATIONS} iterations (last \
         relative change {last_change:.3e}, tolerance {TOLERANCE:e}); `[spectral] \
         linearisation = \"tangent\"` linearises at the static equilibrium instead"
    )))
}

/// The element motion at the mean state `mean` of `model` from the r.m.s. values of one
/// spectral solution: the suspension deflections' and their rates' sigmas and the tyre loads'.
pub fn spread_of(
    model: &Model,
    mean: &[f64; DOF],
    deflection_sd: [f64; 4],
    rate_sd: [f64; 4],
    load_sd: [f64; 4],
) -> Spread {
    let rec = model.record(0.0, &rest_state(mean));
    Spread {
        deflection_mean: rec.susp_defl,
        deflection_sd,
        rate_sd,
        load_mean: rec.tire_force.map(|f| -f),
        load_sd,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `E[g(mu + s xi)]` by a fine midpoint rule over +-10 sigma.
    fn numeric_mean(g: impl Fn(f64) -> f64, mu: f64, s: f64) -> f64 {
        let n = 200_000;
        let h = 20.0 / n as f64;
        (0..n)
            .map(|j| {
                let z = -10.0 + (j as f64 + 0.5) * h;
                g(mu + s * z) * density(z) * h
            })
            .sum()
    }

    fn table() -> Curve {
        // Soft in rebound, progressive in bump: slopes 1e4, 2e4, 5e4 (x < 0 is bump).
        Curve::new(
            "t",
            vec![-0.1, -0.05, 0.0, 0.05],
            vec![-3500.0, -1000.0, 0.0, 500.0],
        )
        .unwrap()
    }

    #[test]
    fn a_table_is_its_curve_everywhere_and_beyond() {
        let c = table();
        let k = Kinked::of_curve(&c);
        for x in [-0.3, -0.1, -0.07, -0.05, -0.01, 0.0, 0.02, 0.05, 0.4] {
            assert!((k.value(x) - c.eval(x)).abs() < 1e-9, "{x}");
        }
    }

    #[test]
    fn gaussian_mean_and_gain_are_the_integrals() {
        let c = table();
        let k = Kinked::of_curve(&c);
        for (mu, s) in [(-0.03, 0.01), (-0.05, 0.02), (0.01, 0.03), (-0.2, 0.001)] {
            let mean = numeric_mean(|x| c.eval(x), mu, s);
            assert!(
                (k.mean(mu, s) - mean).abs() < 1e-6 * mean.abs().max(1.0),
                "{mu} {s}"
            );
            // The gain is d E[F] / d mu (Price): against the numeric mean's difference
            // quotient, and loosely against the numeric mean of the slope (a step function,
            // which the midpoint rule integrates to O(h) only).
            let h = 1e-3 * s;
            let dq = (numeric_mean(|x| c.eval(x), mu + h, s)
                - numeric_mean(|x| c.eval(x), mu - h, s))
                / (2.0 * h);
            assert!(
                (k.gain(mu, s) - dq).abs() < 1e-5 * dq.abs(),
                "{mu} {s} {dq}"
            );
            let gain = numeric_mean(|x| c.slope_at(x), mu, s);
            assert!((k.gain(mu, s) - gain).abs() < 1e-3 * gain.abs(), "{mu} {s}");
        }
        // No spread: the curve and its tangent (the mean slope at a kink).
        assert_eq!(k.mean(-0.05, 0.0), c.eval(-0.05));
        assert!((k.gain(-0.05, 0.0) - 3.5e4).abs() < 1e-6);
    }

    #[test]
    fn stops_join_the_spring_as_the_corner_force_does() {
        let stop_table = Curve::new("s", vec![0.0, 0.01, 0.03], vec![0.0, 1e3, 1e4]).unwrap();
        let s = CornerSuspension {
            spring: Element::Linear(2e4),
            damper: Element::Linear(0.0),
            bump_stop: Some(Stop {
                at: -0.06,
                force: Element::Table(stop_table.clone()),
            }),
            rebound_stop: Some(Stop {
                at: 0.04,
                force: Element::Linear(1e6),
            }),
        };
        let law = Kinked::of_spring_and_stops(&s);
        let mut hints = Default::default();
        for d in [
            -0.2, -0.09, -0.075, -0.065, -0.06, -0.03, 0.0, 0.04, 0.041, 0.1,
        ] {
            let want = s.force(d, 0.0, &mut hints).0;
            assert!(
                (law.value(d) - want).abs() < 1e-6 * want.abs().max(1.0),
                "{d}"
            );
        }
    }
}
