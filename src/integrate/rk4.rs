//! Classic fourth-order Runge-Kutta with a fixed step, and its linear stability test.
//!
//! The workspace (two states and two first-stage derivatives used in turn, three more stage
//! derivatives and one stage state) lives on the stack and is reused for every step; the loop
//! neither allocates, validates nor copies states. Time is `t = n * step`, never
//! accumulated (see `run` for its rounding). The first stage derivative
//! `k1 = f(t_n, y_n)` of every step is the derivative at the sample the previous step ended at,
//! so it is handed to the observer together with the corner record of that evaluation: outputs
//! cost no extra evaluation of the equations of motion.

use super::{check_finite, Both, Grid, GridFeed, GridObserver, Integrator, Interval, Observer};
use super::{Method, Sample, Stats};
use crate::error::Result;
use crate::model::{CornerRecord, Derivative, Scratch, State, NSTATE};
use nalgebra::Complex;

/// Classic RK4: `steps` steps of `step` seconds from `t = 0`. The observer sees the initial
/// sample and the end of every step; each grid feed sees the samples of its grid, a time that
/// falls inside a step interpolated there (see [`super::grid`]). A state that stops being finite
/// is [`crate::Error::Diverged`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rk4 {
    /// The step, s (> 0).
    pub step: f64,
    /// Number of steps.
    pub steps: u64,
}

/// What an RK4 integration cost.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Rk4Stats {
    /// Steps taken.
    pub steps: u64,
    /// Evaluations of the equations of motion by the method: one at the start, four per step.
    pub evaluations: u64,
    /// Evaluations for grid samples interpolated inside steps.
    pub output_evaluations: u64,
}

impl From<Rk4Stats> for Stats {
    fn from(s: Rk4Stats) -> Stats {
        Stats {
            method: Method::Rk4.name(),
            steps: s.steps,
            rejected: 0,
            evaluations: s.evaluations,
            events: 0,
            output_evaluations: s.output_evaluations,
        }
    }
}

/// Every grid of a run with more than two, fed in turn.
struct Grids<'s, 'g, 'o>(&'s mut [Grid<'g, dyn GridObserver + 'o>]);

impl Observer for Grids<'_, '_, '_> {
    fn observe(&mut self, sample: &Sample, step: Option<&Interval>) -> Result<()> {
        self.0.iter_mut().try_for_each(|g| g.observe(sample, step))
    }
}

impl Integrator for Rk4 {
    type Stats = Rk4Stats;

    fn integrate<D: Derivative, O: Observer + ?Sized>(
        &mut self,
        eqs: D,
        y0: State,
        observer: &mut O,
        feeds: &mut [GridFeed<'_>],
    ) -> Result<(State, Rk4Stats)> {
        let Rk4 { step, steps } = *self;
        let mut grids: Vec<Grid<'_, dyn GridObserver + '_>> = feeds
            .iter_mut()
            .map(|f| Grid::new(eqs.model(), f.grid, &mut *f.observer))
            .collect();
        // The observers of one or two grids (a run's comfort and history) are chained at
        // compile time.
        let last = match grids.as_mut_slice() {
            [] => run(eqs, y0, step, steps, observer)?,
            [a] => run(
                eqs,
                y0,
                step,
                steps,
                &mut Both {
                    first: observer,
                    second: a,
                },
            )?,
            [a, b] => run(
                eqs,
                y0,
                step,
                steps,
                &mut Both {
                    first: observer,
                    second: &mut Both {
                        first: a,
                        second: b,
                    },
                },
            )?,
            more => run(
                eqs,
                y0,
                step,
                steps,
                &mut Both {
                    first: observer,
                    second: &mut Grids(more),
                },
            )?,
        };
        let output_evaluations = grids.iter().map(|g| g.interpolated_count()).sum();
        Ok((
            last,
            Rk4Stats {
                steps,
                evaluations: 1 + 4 * steps,
                output_evaluations,
            },
        ))
    }
}

/// The stage derivatives and stage state of one step.
struct Stages {
    k2: State,
    k3: State,
    k4: State,
    tmp: State,
    scratch: Scratch,
    unused: CornerRecord,
}

/// One RK4 step from `(t, y)` with first stage `k1`, its end written to `y_end` (the caller
/// evaluates the end's derivative, the next step's first stage). Separate arguments tell the
/// compiler that the buffers do not overlap.
#[inline(always)]
#[allow(clippy::too_many_arguments)] // the step's buffers, kept apart on purpose (see above)
fn advance<D: Derivative>(
    eqs: &D,
    t: f64,
    step: f64,
    half: f64,
    sixth: f64,
    y: &State,
    k1: &State,
    y_end: &mut State,
    w: &mut Stages,
) {
    let Stages {
        k2,
        k3,
        k4,
        tmp,
        scratch,
        unused,
    } = w;
    for i in 0..NSTATE {
        tmp[i] = y[i] + half * k1[i];
    }
    eqs.deriv::<false>(t + half, tmp, k2, scratch, unused);
    for i in 0..NSTATE {
        tmp[i] = y[i] + half * k2[i];
    }
    eqs.deriv::<false>(t + half, tmp, k3, scratch, unused);
    for i in 0..NSTATE {
        tmp[i] = y[i] + step * k3[i];
    }
    eqs.deriv::<false>(t + step, tmp, k4, scratch, unused);
    for i in 0..NSTATE {
        y_end[i] = y[i] + sixth * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
}

/// The loop: `steps` steps of `step` from `y0` at `t = 0`, the final state returned.
fn run<D: Derivative, O: Observer + ?Sized>(
    eqs: D,
    y0: State,
    step: f64,
    steps: u64,
    observer: &mut O,
) -> Result<State> {
    // Two state buffers and two first-stage buffers: a step reads the state and derivative
    // at its start from one pair and writes those at its end into the other, then the pairs
    // swap roles (only the references move). The observer's interval refers to the start pair
    // as it is, so nothing is copied per step.
    let mut states = [y0; 2];
    let mut firsts = [[0.0; NSTATE]; 2];
    let [y_a, y_b] = &mut states;
    let [k1_a, k1_b] = &mut firsts;
    let (mut y, mut y_end) = (y_a, y_b);
    let (mut k1, mut k1_end) = (k1_a, k1_b);
    let mut w = Stages {
        k2: [0.0; NSTATE],
        k3: [0.0; NSTATE],
        k4: [0.0; NSTATE],
        tmp: [0.0; NSTATE],
        scratch: Scratch::default(),
        unused: CornerRecord::default(),
    };
    let mut rec = CornerRecord::default();
    let half = 0.5 * step;
    let sixth = step / 6.0;
    // t_n = n * step, never accumulated. When the step is the reciprocal of a whole number
    // (1e-4 = 1 / 10 000) it is computed as n / 10 000 instead: the same time to within an ulp,
    // but correctly rounded, so that outputs read 0.009 rather than 0.009000000000000001.
    let rate = (1.0 / step).round();
    let whole_rate = rate >= 1.0 && (rate * step - 1.0).abs() < 1e-12;
    let time = |n: u64| {
        if whole_rate {
            n as f64 / rate
        } else {
            n as f64 * step
        }
    };
    check_finite(0.0, y)?;
    eqs.deriv::<true>(0.0, y, k1, &mut w.scratch, &mut rec);
    let initial = Sample {
        t: 0.0,
        y,
        dy: k1,
        rec: &rec,
    };
    observer.observe(&initial, None)?;
    for n in 0..steps {
        let t = time(n);
        advance(&eqs, t, step, half, sixth, y, k1, y_end, &mut w);
        let t1 = time(n + 1);
        check_finite(t1, y_end)?;
        if n.is_multiple_of(crate::interrupt::CHECK_EVERY) {
            crate::interrupt::check()?;
        }
        // The next step's first stage, and the derivative the observer sees at this sample.
        eqs.deriv::<true>(t1, y_end, k1_end, &mut w.scratch, &mut rec);
        let interval = Interval {
            t0: t,
            h: step,
            y0: y,
            dy0: k1,
        };
        let end = Sample {
            t: t1,
            y: y_end,
            dy: k1_end,
            rec: &rec,
        };
        observer.observe(&end, Some(&interval))?;
        // The end of this step is the start of the next.
        std::mem::swap(&mut y, &mut y_end);
        std::mem::swap(&mut k1, &mut k1_end);
    }
    Ok(*y)
}

/// RK4's stability function `R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24`: one step of the method
/// multiplies the mode `y' = lambda y` by `R(step lambda)`.
pub fn stability_function(z: Complex<f64>) -> Complex<f64> {
    let one = Complex::new(1.0, 0.0);
    one + z * (one + z * (one / 2.0 + z * (one / 6.0 + z / 24.0)))
}

/// Growth per step allowed beyond that of the exact solution, for rounding: the eigenvalues of
/// an undamped model come out of the solver with real parts of rounding size.
const GROWTH_TOLERANCE: f64 = 1e-9;

/// True when RK4 with `step` does not amplify any of the modes `eigenvalues` beyond what the
/// exact solution does: `|R(step lambda)| <= max(1, |exp(step lambda)|)` for each (to
/// [`GROWTH_TOLERANCE`]). For a stable linearisation this is `|R| <= 1`, RK4's region of absolute
/// stability, which reaches 2.785 on the negative real axis and 2 sqrt 2 on the imaginary axis
/// but only about 2.6 in between.
pub fn is_stable(step: f64, eigenvalues: &[Complex<f64>]) -> bool {
    eigenvalues.iter().all(|&l| {
        let z = l * step;
        let exact = z.re.exp();
        stability_function(z).norm() <= exact.max(1.0) + GROWTH_TOLERANCE
    })
}

/// The largest step for which [`is_stable`] holds for `eigenvalues`, s (infinite when there are
/// none or all are zero). Scans upward from 0 in steps of 1/1000 of `3.2 / max |lambda|` (every
/// point of RK4's region lies within `|z| < 2.97`) to the first unstable step, then bisects to
/// the boundary, so that it finds the first loss of stability even if the region were not
/// star-shaped.
pub fn largest_stable_step(eigenvalues: &[Complex<f64>]) -> f64 {
    let max = eigenvalues.iter().map(|l| l.norm()).fold(0.0, f64::max);
    if max == 0.0 || !max.is_finite() {
        return if max == 0.0 { f64::INFINITY } else { 0.0 };
    }
    let top = 3.2 / max;
    const SCAN: u32 = 1000;
    let mut lo = 0.0;
    let mut hi = None;
    for k in 1..=SCAN {
        let h = top * f64::from(k) / f64::from(SCAN);
        if is_stable(h, eigenvalues) {
            lo = h;
        } else {
            hi = Some(h);
            break;
        }
    }
    let Some(mut hi) = hi else {
        // Only modes that grow faster than RK4 amplifies (positive real parts): any step.
        return f64::INFINITY;
    };
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if is_stable(mid, eigenvalues) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{PI, SQRT_2};

    fn boundary(angle_from_negative_axis: f64) -> f64 {
        let dir = Complex::from_polar(1.0, PI - angle_from_negative_axis);
        largest_stable_step(&[dir])
    }

    #[test]
    fn region_boundary_matches_the_known_points() {
        // Negative real axis: the real root of R(z) = -1, z = -2.785293563...
        assert!(
            (boundary(0.0) - 2.785_293_563).abs() < 1e-8,
            "{}",
            boundary(0.0)
        );
        // Imaginary axis: |R(iy)|^2 = 1 - y^6/72 + y^8/576 = 1 at y = 2 sqrt 2.
        assert!((boundary(PI / 2.0) - 2.0 * SQRT_2).abs() < 1e-6);
        // In between it is smaller: at zeta = 0.5 (60 degrees from the negative axis) about 2.6,
        // below the 2.8 that a modulus test assumes.
        let b = boundary(0.5f64.acos());
        assert!(b > 2.5 && b < 2.7, "{b}");
        // Every boundary point lies within |z| < 2.97 (the farthest, about 2.96, near 82
        // degrees from the negative real axis), which the scan's range covers.
        for k in 0..=900 {
            let b = boundary(f64::from(k) * PI / 1800.0);
            assert!(b < 2.97 && b > 2.5, "{k} deci-degrees: {b}");
        }
    }

    #[test]
    fn stability_function_is_the_taylor_polynomial() {
        let z = Complex::new(-0.3, 0.7);
        let taylor = (0..5).fold(
            (Complex::new(0.0, 0.0), Complex::new(1.0, 0.0)),
            |(s, t), k| (s + t, t * z / f64::from(k + 1)),
        );
        assert!((stability_function(z) - taylor.0).norm() < 1e-15);
    }

    #[test]
    fn one_step_of_the_integrator_multiplies_a_mode_by_r() {
        // The undamped free wheel of a model is not a scalar mode; check R on y' = lambda y by
        // the same stage formulas.
        let l = Complex::new(-3.0, 4.0);
        let h = 0.2;
        let f = |y: Complex<f64>| l * y;
        let y0 = Complex::new(1.0, 0.0);
        let k1 = f(y0);
        let k2 = f(y0 + k1 * (h / 2.0));
        let k3 = f(y0 + k2 * (h / 2.0));
        let k4 = f(y0 + k3 * h);
        let y1 = y0 + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        assert!((y1 - stability_function(l * h)).norm() < 1e-15);
    }
}
