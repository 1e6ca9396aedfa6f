//! Time integration behind one observer contract that serves a fixed-step and an adaptive method
//! alike.
//!
//! An integrator hands its [`Observer`] the initial sample and then every accepted step: the
//! sample at the step's end (time, state, derivative, corner record) and the [`Interval`] the
//! step covered, with the state and derivative at its start, so that an observer can weigh the
//! sample by the step's length (time-weighted statistics) or interpolate inside the step. Uniform
//! output grids (histories, later comfort filters) are built on top of that by [`grid`], whatever
//! the steps were. The divergence guard is part of every integration.
//!
//! Every method is an [`Integrator`] ([`Rk4`], [`Dopri5`]), run through the one entry point
//! [`integrate`], which picks the model's variant once (see [`crate::model::variant`]) and
//! returns the method's own counts ([`rk4::Rk4Stats`], [`dopri5::Dopri5Stats`]), each of which
//! reads as the summary's [`Stats`].

pub mod dopri5;
pub mod grid;
pub mod poly;
pub mod rk4;

use crate::error::{Error, Result};
use crate::model::{CornerRecord, Derivative, Model, State, WithDerivative, DOF};
use crate::named::named_enum;

pub use dopri5::Dopri5;
pub use grid::{Grid, GridFeed, GridObserver, OutputGrid};
pub use rk4::Rk4;

named_enum! {
    /// The integration method (`run.integrator`).
    #[derive(Default)]
    pub enum Method: "integrator" {
        /// Classic fourth-order Runge-Kutta with the fixed `run.step` (the paper's method).
        #[default]
        Rk4 = "rk4",
        /// Dormand–Prince 5(4), adaptive and error-controlled (`run.rtol`, `run.atol`,
        /// `run.max_step`), with road breakpoints, located switching events and dense output.
        Dopri5 = "dopri5",
    }
}

/// An integration method: from `y0` at `t = 0`, the observer fed the initial sample and every
/// accepted step (and, as the method says, samples inside steps), each feed the samples of its
/// grid. Returns the final state and what the integration cost, in the method's own terms.
pub trait Integrator {
    /// The method's counts.
    type Stats: Into<Stats>;

    /// Integrate the equations `eqs` of one model variant.
    fn integrate<D: Derivative, O: Observer + ?Sized>(
        &mut self,
        eqs: D,
        y0: State,
        observer: &mut O,
        feeds: &mut [GridFeed<'_>],
    ) -> Result<(State, Self::Stats)>;
}

/// Integrate `model` from `y0` at `t = 0` with `method` (see [`Integrator`]), monomorphised for
/// the model's variant: the entry point of every method.
pub fn integrate<I: Integrator, O: Observer + ?Sized>(
    model: &Model,
    method: &mut I,
    y0: State,
    observer: &mut O,
    feeds: &mut [GridFeed<'_>],
) -> Result<(State, I::Stats)> {
    struct Job<'a, 'g, I, O: ?Sized> {
        method: &'a mut I,
        y0: State,
        observer: &'a mut O,
        feeds: &'a mut [GridFeed<'g>],
    }
    impl<I: Integrator, O: Observer + ?Sized> WithDerivative for Job<'_, '_, I, O> {
        type Output = Result<(State, I::Stats)>;
        fn with<D: Derivative>(self, eqs: D) -> Self::Output {
            self.method
                .integrate(eqs, self.y0, self.observer, self.feeds)
        }
    }
    model.with_variant(Job {
        method,
        y0,
        observer,
        feeds,
    })
}

/// What an integration cost (`summary.json` `integrator`), whichever the method.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct Stats {
    /// `rk4` or `dopri5`.
    pub method: &'static str,
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps (always 0 for RK4).
    pub rejected: u64,
    /// Evaluations of the equations of motion by the method (all stages, accepted or not).
    pub evaluations: u64,
    /// Steps ended at a located switch of the forces (tyre contact, stop engagement).
    pub events: u64,
    /// Further evaluations for outputs: samples taken inside steps (output grids, extremes).
    pub output_evaluations: u64,
}

/// The solution at one time.
#[derive(Debug, Clone, Copy)]
pub struct Sample<'a> {
    /// Time, s.
    pub t: f64,
    /// State.
    pub y: &'a State,
    /// Its time derivative `f(t, y)`.
    pub dy: &'a State,
    /// Corner quantities at `(t, y)`.
    pub rec: &'a CornerRecord,
}

/// The step that ended at a sample.
#[derive(Debug, Clone, Copy)]
pub struct Interval<'a> {
    /// Time the step started at, s.
    pub t0: f64,
    /// Its length, s, as the method took it (exactly `step` for fixed-step RK4, whose sample
    /// times `n * step` are rounded individually).
    pub h: f64,
    /// State at the start.
    pub y0: &'a State,
    /// Derivative at the start.
    pub dy0: &'a State,
}

/// An accepted step of a method with a continuous extension (dopri5), as a whole, for
/// observers that integrate over time: time-weighted statistics taken as integrals over the
/// step rather than as sums over samples. Each quantity is a polynomial in the fraction `theta`
/// of the step, `p(theta) = sum_k c[k] theta^k`, `t = t0 + theta h`, in the side-by-side
/// monomial form of [`poly::Polys`].
#[derive(Debug, Clone, Copy)]
pub struct DenseStep<'a> {
    /// Time the step started at, s.
    pub t0: f64,
    /// Its length, s.
    pub h: f64,
    /// The seven displacements on the method's dense output (fourth-order continuous
    /// extension), DOF order.
    pub displacement: &'a poly::Polys<DOF>,
    /// Each corner's suspension deflection, m: the cubic Hermite interpolant of its values and
    /// rates at the step's ends.
    pub susp_defl: &'a poly::Polys<4>,
    /// Each tyre's force, N (tension +): the quartic through its values at the quarter points
    /// of the step.
    pub tire_force: &'a poly::Polys<4>,
    /// The tyre forces at `theta = 0, 1/4, 1/2, 3/4, 1`, N, of which `tire_force` is the
    /// interpolant.
    pub tire_force_quarters: &'a [[f64; 4]; 5],
}

/// Receives the solution as it is computed. An error stops the integration and is returned.
pub trait Observer {
    /// The initial sample (`step` is `None`), then the sample at the end of every accepted step
    /// with the step it ended.
    fn observe(&mut self, sample: &Sample, step: Option<&Interval>) -> Result<()>;

    /// A method with a continuous extension calls this for every accepted step, before the
    /// samples inside it and at its end. The default ignores it.
    #[inline(always)]
    fn dense_step(&mut self, _step: &DenseStep) -> Result<()> {
        Ok(())
    }
}

/// An observer that does nothing.
pub struct NoObserver;

impl Observer for NoObserver {
    #[inline(always)]
    fn observe(&mut self, _: &Sample, _: Option<&Interval>) -> Result<()> {
        Ok(())
    }
}

/// Two observers fed the same samples, `first` first.
pub struct Both<'a, A: Observer + ?Sized, B: Observer + ?Sized> {
    /// Sees every sample first.
    pub first: &'a mut A,
    /// Then this one.
    pub second: &'a mut B,
}

impl<A: Observer + ?Sized, B: Observer + ?Sized> Observer for Both<'_, A, B> {
    #[inline(always)]
    fn observe(&mut self, sample: &Sample, step: Option<&Interval>) -> Result<()> {
        self.first.observe(sample, step)?;
        self.second.observe(sample, step)
    }

    #[inline(always)]
    fn dense_step(&mut self, step: &DenseStep) -> Result<()> {
        self.first.dense_step(step)?;
        self.second.dense_step(step)
    }
}

/// A state component whose magnitude reaches this is taken as divergence.
pub const DIVERGENCE_BOUND: f64 = 1e6;

/// The divergence guard: a state that is not finite, or beyond any physical scale (1e6 m, rad,
/// m/s or rad/s), is [`Error::Diverged`] at time `t`. An unstable explicit integration grows
/// geometrically and passes this long before overflowing.
#[inline(always)]
pub fn check_finite(t: f64, y: &State) -> Result<()> {
    if y.iter().all(|v| v.abs() < DIVERGENCE_BOUND) {
        Ok(())
    } else {
        Err(Error::Diverged { time: t })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn non_finite_or_huge_state_is_divergence() {
        for bad in [f64::NAN, f64::INFINITY, -2e6] {
            let mut y = [0.0; 14];
            y[9] = bad;
            let e = check_finite(0.7, &y);
            assert!(matches!(e, Err(Error::Diverged { time }) if time == 0.7));
        }
        assert!(check_finite(0.0, &[9.9e5; 14]).is_ok());
    }
}
