//! Uniform output times fed by any method ([`GridFeed`]): [`Grid`] turns the accepted steps of an integrator
//! into samples at `t_k = k * dt`. A grid time that coincides with the end of a step (to a
//! millionth of the step, as with RK4 and an output step that is a whole number of steps) takes
//! that sample as it is; a grid time inside a step is interpolated (cubic Hermite on the states
//! and derivatives at the step's ends, fourth-order accurate like RK4) and the derivative and
//! corner record are evaluated there.

use super::{Interval, Observer, Sample};
use crate::error::Result;
use crate::model::{CornerRecord, Model, Scratch, State, NSTATE};

/// Output times `t_k = k * dt`, `k = 0 .. count`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutputGrid {
    /// Spacing, s (> 0).
    pub dt: f64,
    /// Number of samples.
    pub count: u64,
}

impl OutputGrid {
    /// The grid of spacing `dt` over `[0, duration]`: the last time is the largest `k dt` not past
    /// `duration` (to 1e-9 of a spacing). Scenario validation bounds the count
    /// (`run.output_step`).
    pub fn new(dt: f64, duration: f64) -> OutputGrid {
        let last = (duration / dt + 1e-9).floor();
        OutputGrid {
            dt,
            // Saturating: a count past u64 (a grid no scenario validation lets through) must
            // not wrap to a small one.
            count: (last as u64).saturating_add(1),
        }
    }

    /// Time of sample `k`, s.
    #[inline(always)]
    pub fn time(&self, k: u64) -> f64 {
        k as f64 * self.dt
    }
}

/// Receives the samples on an output grid, in time order.
pub trait GridObserver {
    /// One sample.
    fn sample(&mut self, sample: &Sample) -> Result<()>;
}

/// A uniform grid and the observer of its samples, as every [`super::Integrator`] takes them:
/// RK4 interpolates them inside its steps (through a [`Grid`]), dopri5 takes them from its dense
/// output.
pub struct GridFeed<'a> {
    /// The times.
    pub grid: OutputGrid,
    /// Gets the sample at each.
    pub observer: &'a mut dyn GridObserver,
    pub(super) next: u64,
}

impl<'a> GridFeed<'a> {
    /// Feed `observer` the samples of `grid`.
    pub fn new(grid: OutputGrid, observer: &'a mut dyn GridObserver) -> GridFeed<'a> {
        GridFeed {
            grid,
            observer,
            next: 0,
        }
    }

    pub(super) fn next_time(&self) -> Option<f64> {
        (self.next < self.grid.count).then(|| self.grid.time(self.next))
    }
}

/// An [`Observer`] that feeds a [`GridObserver`] the samples of an [`OutputGrid`].
pub struct Grid<'a, G: GridObserver + ?Sized> {
    model: &'a Model,
    grid: OutputGrid,
    next: u64,
    inner: &'a mut G,
    scratch: Scratch,
    interpolated: u64,
}

impl<'a, G: GridObserver + ?Sized> Grid<'a, G> {
    /// Sample `model`'s solution on `grid` into `inner`.
    pub fn new(model: &'a Model, grid: OutputGrid, inner: &'a mut G) -> Grid<'a, G> {
        Grid {
            model,
            grid,
            next: 0,
            inner,
            scratch: Scratch::default(),
            interpolated: 0,
        }
    }

    /// Number of samples interpolated inside steps (each cost an evaluation of the equations
    /// of motion).
    pub fn interpolated_count(&self) -> u64 {
        self.interpolated
    }

    /// Number of samples delivered so far.
    pub fn delivered(&self) -> u64 {
        self.next
    }

    fn interpolated(&mut self, t: f64, step: &Interval, end: &Sample) -> Result<()> {
        self.interpolated += 1;
        let y = hermite(step, end, t);
        let mut dy = [0.0; NSTATE];
        let mut rec = CornerRecord::default();
        self.model
            .deriv::<true>(t, &y, &mut dy, &mut self.scratch, &mut rec);
        self.inner.sample(&Sample {
            t,
            y: &y,
            dy: &dy,
            rec: &rec,
        })
    }
}

impl<G: GridObserver + ?Sized> Observer for Grid<'_, G> {
    #[inline]
    fn observe(&mut self, sample: &Sample, step: Option<&Interval>) -> Result<()> {
        let h = step.map_or(0.0, |s| s.h);
        let tol = 1e-6 * h;
        while self.next < self.grid.count {
            let t = self.grid.time(self.next);
            if (t - sample.t).abs() <= tol {
                self.inner.sample(sample)?;
            } else if t < sample.t {
                // A grid time before the initial sample has nothing to interpolate from.
                if let Some(s) = step {
                    self.interpolated(t, s, sample)?;
                }
            } else {
                break;
            }
            self.next += 1;
        }
        Ok(())
    }
}

/// The cubic Hermite interpolant of a step at `t`: matches the states and derivatives at both
/// ends.
pub fn hermite(step: &Interval, end: &Sample, t: f64) -> State {
    let h = end.t - step.t0;
    let s = (t - step.t0) / h;
    let (s2, s3) = (s * s, s * s * s);
    let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
    let h10 = s3 - 2.0 * s2 + s;
    let h01 = -2.0 * s3 + 3.0 * s2;
    let h11 = s3 - s2;
    std::array::from_fn(|i| {
        h00 * step.y0[i] + h10 * h * step.dy0[i] + h01 * end.y[i] + h11 * h * end.dy[i]
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_counts_its_samples() {
        assert_eq!(OutputGrid::new(1e-3, 3.0).count, 3001);
        assert_eq!(OutputGrid::new(0.3, 1.0).count, 4);
        assert_eq!(OutputGrid::new(0.25, 1.0).count, 5);
    }

    #[test]
    fn hermite_is_exact_for_cubics() {
        // y = t^3 - t, y' = 3t^2 - 1 on [0.5, 0.9].
        let f = |t: f64| t * t * t - t;
        let d = |t: f64| 3.0 * t * t - 1.0;
        let y0 = [f(0.5); NSTATE];
        let dy0 = [d(0.5); NSTATE];
        let y1 = [f(0.9); NSTATE];
        let dy1 = [d(0.9); NSTATE];
        let rec = CornerRecord::default();
        let step = Interval {
            t0: 0.5,
            h: 0.4,
            y0: &y0,
            dy0: &dy0,
        };
        let end = Sample {
            t: 0.9,
            y: &y1,
            dy: &dy1,
            rec: &rec,
        };
        for t in [0.5, 0.6, 0.77, 0.9] {
            assert!((hermite(&step, &end, t)[3] - f(t)).abs() < 1e-15, "{t}");
        }
    }
}
