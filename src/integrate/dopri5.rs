//! Dormand–Prince 5(4) with error control, stops at the road's breakpoints, located switching
//! events and output sampled from its dense output.
//!
//! The method is the `DOPRI5` of Hairer, Nørsett and Wanner (*Solving Ordinary Differential
//! Equations I*, 2nd ed., Section II.5 and its code): seven stages, the last at the step's end
//! (FSAL: it is the next step's first), the embedded fourth-order solution for the error
//! estimate and the fourth-order continuous extension for dense output.
//!
//! **Step control.** The error of a step is the largest over the 14 state components of
//! `|err_i| / (atol + rtol max(|y0_i|, |y1_i|))` (the maximum, not Hairer's root mean square,
//! so that every component stays within its tolerance; see docs/model.md); a step with error `<= 1` is accepted. The next
//! step is `h / fac` with the PI controller of Hairer's code: `fac = err^0.17 / err_prev^0.04 /
//! 0.9`, limited to `[1/10, 5]` (at most five times longer, at most ten times shorter); after a
//! rejection the step may not grow. `err_prev` is the error of the last accepted step (at least
//! 1e-4).
//!
//! **Breakpoints.** No step crosses a time where a wheel's road input has a kink, a step, or
//! starts or ends ([`crate::model::Model::input_breakpoints`]): a step that would is shortened to
//! end exactly there (a step within 1 % of it is stretched to it, so that no sliver is left),
//! and the next step starts from the derivative just after it.
//!
//! **Events.** The [`Switches`] (tyre contact, stop engagement) are watched on the dense output
//! of every accepted step, at its end and at three interior points; a change of side is located
//! by bisection on the dense output to [`EVENT_TOLERANCE`] and the step is taken again to end
//! just after it, so that the forces are smooth within every step. A change found within
//! [`EVENT_SKIP`] of the step's start (the step before ended on it, and rounding left the state a
//! hair on the old side) is not an event.
//!
//! **Output.** The observer of the run (the summary) sees the initial sample, every accepted
//! step as a whole ([`DenseStep`]: the displacements on the dense output, the suspension
//! deflections and the tyre forces as interpolants, for statistics integrated over the step),
//! the extremes inside each step of the seven displacements, the four tyre forces, the four
//! suspension deflections and the bounce acceleration, located on the dense output (see
//! [`Run::extremes`]), and every step's end; it samples no grid. Every [`GridFeed`] (history,
//! comfort filters) sees the times of its own grid, also from the dense output. Each sample
//! inside a step costs one evaluation of the equations of motion (for its derivative and corner
//! record), counted apart from the method's.

use super::poly::{self, Polys};
use super::Stats;
use super::{check_finite, DenseStep, GridFeed, Integrator, Interval, Method, Observer, Sample};
use crate::error::{Error, Result};
use crate::model::{CornerRecord, Derivative, Scratch, State, Switches, DOF, NSTATE};

/// Tolerances and step limit of the method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Relative tolerance (> 0).
    pub rtol: f64,
    /// Absolute tolerance, in the state's units (m, rad, m/s, rad/s alike) (> 0).
    pub atol: f64,
    /// Largest step, s (> 0).
    pub max_step: f64,
}

/// A step shorter than this is [`Error::StepTooSmall`], s.
pub const MIN_STEP: f64 = 1e-12;
/// More accepted and rejected steps than this is [`Error::TooManySteps`].
pub const MAX_STEPS: u64 = 10_000_000;
/// Events are located to this width of time, s.
pub const EVENT_TOLERANCE: f64 = 1e-10;
/// A change of side within this of a step's start is not an event, s.
pub const EVENT_SKIP: f64 = 1e-9;
/// How far from a breakpoint the stages next to it are evaluated, s: the last stage of a step
/// that ends at a breakpoint this much before it, the first stage of the next step this much
/// after, so that each sees the road input on its own side of a kink (at the breakpoint itself
/// rounding decides which side the wheel is on). At least 1e-11 s, and 1e-14 of the time so that
/// it stays above the rounding of late times.
#[inline]
fn nudge(t: f64) -> f64 {
    1e-11_f64.max(t.abs() * 1e-14)
}

// The Dormand–Prince tableau.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Fifth-order minus fourth-order weights.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output.
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;
// PI controller (Hairer's DOPRI5 defaults).
const SAFETY: f64 = 0.9;
const BETA: f64 = 0.04;
const EXPO1: f64 = 0.2 - BETA * 0.75;
const FAC_MIN: f64 = 0.2; // 1 / largest growth (5)
const FAC_MAX: f64 = 10.0; // 1 / largest shrink (1/10)

/// The continuous extension of one accepted step: `y(t0 + theta h)` for `theta` in `[0, 1]`.
#[derive(Debug, Clone, Copy)]
pub struct Dense {
    t0: f64,
    h: f64,
    r: [State; 5],
}

impl Default for Dense {
    fn default() -> Dense {
        Dense {
            t0: 0.0,
            h: 0.0,
            r: [[0.0; NSTATE]; 5],
        }
    }
}

impl Dense {
    /// State at time `t` (inside the step).
    #[inline(always)]
    pub fn state(&self, t: f64) -> State {
        self.state_at((t - self.t0) / self.h)
    }

    /// State at the fraction `th` of the step.
    #[inline(always)]
    fn state_at(&self, th: f64) -> State {
        std::array::from_fn(|i| self.component(th, i))
    }

    #[inline(always)]
    fn component(&self, th: f64, i: usize) -> f64 {
        let th1 = 1.0 - th;
        let r = &self.r;
        r[0][i] + th * (r[1][i] + th1 * (r[2][i] + th * (r[3][i] + th1 * r[4][i])))
    }
}

/// Dormand–Prince 5(4) from `t = 0` to `t_end`, ending steps at `breakpoints` (sorted times;
/// those outside `(0, t_end)` are ignored) and at the switches of `switches`. The observer sees
/// the initial sample, every step, the extremes inside it and its end, as the module
/// documentation describes; each feed sees its own grid.
#[derive(Debug, Clone)]
pub struct Dopri5<'a, W: Switches> {
    /// End time, s (> 0).
    pub t_end: f64,
    /// Tolerances and largest step.
    pub settings: Settings,
    /// Times no step crosses, s, sorted.
    pub breakpoints: &'a [f64],
    /// Where the forces switch.
    pub switches: W,
}

/// What a dopri5 integration cost.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Dopri5Stats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps.
    pub rejected: u64,
    /// Evaluations of the equations of motion by the method (all stages, accepted or not).
    pub evaluations: u64,
    /// Steps ended at a located switch of the forces.
    pub events: u64,
    /// Evaluations for samples inside steps (output grids, extremes).
    pub output_evaluations: u64,
}

impl From<Dopri5Stats> for Stats {
    fn from(s: Dopri5Stats) -> Stats {
        Stats {
            method: Method::Dopri5.name(),
            steps: s.steps,
            rejected: s.rejected,
            evaluations: s.evaluations,
            events: s.events,
            output_evaluations: s.output_evaluations,
        }
    }
}

impl<W: Switches> Integrator for Dopri5<'_, W> {
    type Stats = Dopri5Stats;

    fn integrate<D: Derivative, O: Observer + ?Sized>(
        &mut self,
        eqs: D,
        y0: State,
        observer: &mut O,
        feeds: &mut [GridFeed<'_>],
    ) -> Result<(State, Dopri5Stats)> {
        Run::new(eqs, &self.settings, self.switches.count()).solve(
            y0,
            self.t_end,
            self.breakpoints,
            &mut self.switches,
            observer,
            feeds,
        )
    }
}

impl<D: Derivative> Run<D> {
    fn new(eqs: D, settings: &Settings, switch_count: usize) -> Self {
        Run {
            eqs,
            settings: *settings,
            scratch: Scratch::default(),
            stats: Dopri5Stats::default(),
            k: [[0.0; NSTATE]; 7],
            rec_end: CornerRecord::default(),
            rec_start: CornerRecord::default(),
            unused: CornerRecord::default(),
            tyre_end: (f64::NAN, [0.0; 4]),
            tyre_quarters: [[0.0; 4]; 5],
            state_poly: [[0.0; NSTATE]; 5],
            defl_poly: [[0.0; 4]; 5],
            masses: {
                let m = eqs.model().mass_diagonal();
                [m[0], m[1], m[2], m[3]]
            },
            extreme_segments: [0; 4],
            y1: [0.0; NSTATE],
            dense: Dense::default(),
            sides: Vec::with_capacity(switch_count),
            prev: Prev {
                t: 0.0,
                y: [0.0; NSTATE],
                dy: [0.0; NSTATE],
            },
        }
    }
}

/// The last sample the stream's observer saw, for the next interval.
struct Prev {
    t: f64,
    y: State,
    dy: State,
}

/// One integration, of the model variant `D` chosen at compile time (see
/// [`crate::model::variant`]) so that the hot loop has no dispatch.
struct Run<D: Derivative> {
    eqs: D,
    settings: Settings,
    scratch: Scratch,
    stats: Dopri5Stats,
    /// Stage derivatives; `k[0]` is the derivative at the current time (the step's start).
    k: [State; 7],
    rec_end: CornerRecord,
    /// The record at the start of the current step (the end of the one before, or the initial
    /// sample's).
    rec_start: CornerRecord,
    unused: CornerRecord,
    /// The tyre forces [`Run::extremes`] computed at the end of the last accepted step and the
    /// time they were computed for (`t + h` as computed there, which may be an ulp from the
    /// step's end; they are reused only when the next step starts at exactly that time, so that
    /// the forces are bit for bit those computed afresh). NaN before the first step.
    tyre_end: (f64, [f64; 4]),
    /// The tyre forces at the quarter points of the current step ([`Run::extremes`]), N.
    tyre_quarters: [[f64; 4]; 5],
    /// The dense output of the current step in monomial form ([`Run::extremes`]).
    state_poly: Polys<NSTATE>,
    /// The suspension deflections of the current step, cubic Hermite interpolants of their
    /// values and rates at its ends ([`Run::extremes`]).
    defl_poly: Polys<4>,
    /// The unsprung masses, kg.
    masses: [f64; 4],
    /// Road look-up hints of [`Run::extremes`], kept from step to step (a hint restarted at
    /// the start of a sampled road would cost a search per look-up).
    extreme_segments: [usize; 4],
    y1: State,
    dense: Dense,
    /// Piece of every switch at the current time.
    sides: Vec<u32>,
    prev: Prev,
}

impl<D: Derivative> Run<D> {
    #[inline(always)]
    fn eval(&mut self, t: f64, y: &State, into: usize) {
        self.stats.evaluations += 1;
        self.eqs
            .deriv::<false>(t, y, &mut self.k[into], &mut self.scratch, &mut self.unused);
    }

    fn solve<O: Observer + ?Sized, W: Switches>(
        &mut self,
        y0: State,
        t_end: f64,
        breakpoints: &[f64],
        switches: &mut W,
        observer: &mut O,
        feeds: &mut [GridFeed<'_>],
    ) -> Result<(State, Dopri5Stats)> {
        let mut t = 0.0;
        let mut y = y0;
        check_finite(0.0, &y)?;
        let mut rec = CornerRecord::default();
        {
            let mut dy = [0.0; NSTATE];
            self.eqs
                .deriv::<true>(0.0, &y, &mut dy, &mut self.scratch, &mut rec);
            self.stats.evaluations += 1;
            self.k[0] = dy;
        }
        let initial = Sample {
            t: 0.0,
            y: &y,
            dy: &self.k[0],
            rec: &rec,
        };
        observer.observe(&initial, None)?;
        self.prev = Prev {
            t: 0.0,
            y,
            dy: self.k[0],
        };
        self.rec_start = rec;
        for f in feeds.iter_mut() {
            if f.grid.count > 0 {
                f.observer.sample(&initial)?;
                f.next = 1;
            }
        }
        self.sides = (0..switches.count())
            .map(|j| switches.region(j, 0.0, &y))
            .collect();
        let mut bp = breakpoints
            .iter()
            .copied()
            .filter(|&b| b > 0.0 && b < t_end);
        let mut next_bp = bp.next();
        let mut h = self.initial_step(&y, t_end);
        let mut err_prev: f64 = 1e-4;
        let mut rejected_last = false;
        let mut total: u64 = 0;
        while t < t_end {
            total += 1;
            if total.is_multiple_of(crate::interrupt::CHECK_EVERY) {
                crate::interrupt::check()?;
            }
            if total > MAX_STEPS {
                return Err(Error::TooManySteps {
                    time: t,
                    limit: MAX_STEPS,
                });
            }
            // Skip breakpoints already reached (to within the shortest step).
            while next_bp.is_some_and(|b| b <= t + MIN_STEP) {
                next_bp = bp.next();
            }
            let stop = next_bp.unwrap_or(t_end).min(t_end);
            h = h.min(self.settings.max_step);
            // What the controller asked for, before a stop cut it short.
            let h_wanted = h;
            let mut at_stop = false;
            if t + 1.01 * h >= stop {
                h = stop - t;
                at_stop = true;
            }
            if h < MIN_STEP {
                return Err(Error::StepTooSmall { time: t, step: h });
            }
            let mut t1 = if at_stop { stop } else { t + h };
            let last_stage = if at_stop { stop - nudge(stop) } else { t1 };
            let mut err = self.trial(t, &y, h, last_stage);
            let accepted = err <= 1.0; // false for a NaN error too
            if !accepted {
                // Rejected (a non-finite error too: the step was far too long).
                self.stats.rejected += 1;
                let fac11 = if err.is_finite() {
                    err.powf(EXPO1)
                } else {
                    1e3
                };
                h /= (fac11 / SAFETY).min(FAC_MAX);
                rejected_last = true;
                continue;
            }
            // A switch inside the step: take it again to end just after the first one.
            let mut event = false;
            if let Some(te) = self.first_switch(t, h, switches) {
                let h_event = te - t;
                if h_event < h {
                    let err2 = self.trial(t, &y, h_event, te);
                    if err2 <= 1.0 {
                        h = h_event;
                        t1 = te;
                        err = err2;
                        at_stop = false;
                        event = true;
                    }
                    // Otherwise the shorter step failed its own test (rare): retry with it as
                    // a normal step size, which finds the switch again.
                    else {
                        self.stats.rejected += 1;
                        h = h_event;
                        rejected_last = true;
                        continue;
                    }
                }
            }
            check_finite(t1, &self.y1)?;
            self.stats.steps += 1;
            if event {
                self.stats.events += 1;
            }
            // The last stage is the derivative (with the record) at the end.
            let y1 = self.y1;
            let dy1 = self.k[6];
            self.emit(t, &y, t1, &y1, &dy1, observer, feeds)?;
            self.rec_start = self.rec_end;
            // Next step.
            if at_stop && next_bp.is_some_and(|b| (b - t1).abs() <= MIN_STEP) {
                // Past a breakpoint the road input may turn: the first stage from just after.
                self.eval(t1 + nudge(t1), &y1, 0);
            } else {
                self.k[0] = self.k[6];
            }
            for j in 0..self.sides.len() {
                self.sides[j] = switches.region(j, t1, &y1);
            }
            t = t1;
            y = y1;
            // Step size for the next step (PI control).
            let fac11 = err.powf(EXPO1);
            let fac = (fac11 / err_prev.powf(BETA) / SAFETY).clamp(FAC_MIN, FAC_MAX);
            let mut h_new = h / fac;
            err_prev = err.max(1e-4);
            if rejected_last {
                h_new = h_new.min(h);
            }
            rejected_last = false;
            if !event && !at_stop {
                h = h_new;
            } else {
                // A step cut short by a stop or switch says little about the next: go on with
                // what the controller asked for before, unless this step allows more.
                h = h_new.max(h_wanted);
            }
        }
        Ok((y, self.stats))
    }

    /// One trial step of length `h` from `(t, y)` (stage 1 in `k[0]`), its last two stages
    /// (both at the step's end) evaluated at `t1` (`t + h`, the event it stops at, which rounding may put an ulp away, or just
    /// before the breakpoint it stops at): stages, the solution in `y1`, the last stage with the
    /// record in `rec_end`, the dense output, and the scaled error returned.
    fn trial(&mut self, t: f64, y: &State, h: f64, t1: f64) -> f64 {
        let mut s = [0.0; NSTATE];
        macro_rules! stage {
            ($into:expr, $c:expr, $($a:expr => $k:expr),+) => {
                for i in 0..NSTATE {
                    s[i] = y[i] + h * (0.0 $(+ $a * self.k[$k][i])+);
                }
                self.eval(t + $c * h, &s, $into);
            };
        }
        stage!(1, C2, A21 => 0);
        stage!(2, C3, A31 => 0, A32 => 1);
        stage!(3, C4, A41 => 0, A42 => 1, A43 => 2);
        stage!(4, C5, A51 => 0, A52 => 1, A53 => 2, A54 => 3);
        // The sixth stage is at the step's end too (c6 = 1): at `t1`, like the last.
        for i in 0..NSTATE {
            s[i] = y[i]
                + h * (A61 * self.k[0][i]
                    + A62 * self.k[1][i]
                    + A63 * self.k[2][i]
                    + A64 * self.k[3][i]
                    + A65 * self.k[4][i]);
        }
        self.eval(t1, &s, 5);
        let k = &self.k;
        for i in 0..NSTATE {
            self.y1[i] = y[i]
                + h * (A71 * k[0][i]
                    + A73 * k[2][i]
                    + A74 * k[3][i]
                    + A75 * k[4][i]
                    + A76 * k[5][i]);
        }
        let y1 = self.y1;
        self.stats.evaluations += 1;
        self.eqs.deriv::<true>(
            t1,
            &y1,
            &mut self.k[6],
            &mut self.scratch,
            &mut self.rec_end,
        );
        let k = &self.k;
        let mut sum = 0.0;
        for i in 0..NSTATE {
            let e = h
                * (E1 * k[0][i]
                    + E3 * k[2][i]
                    + E4 * k[3][i]
                    + E5 * k[4][i]
                    + E6 * k[5][i]
                    + E7 * k[6][i]);
            let sk = self.settings.atol + self.settings.rtol * y[i].abs().max(y1[i].abs());
            sum = f64::max(sum, (e / sk).abs());
        }
        // Dense output coefficients.
        let d = &mut self.dense;
        d.t0 = t;
        d.h = h;
        for i in 0..NSTATE {
            let diff = y1[i] - y[i];
            let bspl = h * k[0][i] - diff;
            d.r[0][i] = y[i];
            d.r[1][i] = diff;
            d.r[2][i] = bspl;
            d.r[3][i] = diff - h * k[6][i] - bspl;
            d.r[4][i] = h
                * (D1 * k[0][i]
                    + D3 * k[2][i]
                    + D4 * k[3][i]
                    + D5 * k[4][i]
                    + D6 * k[5][i]
                    + D7 * k[6][i]);
        }
        sum
    }

    /// The initial step of Hairer's code (`hinit`), for order 5.
    fn initial_step(&mut self, y: &State, t_end: f64) -> f64 {
        let Settings {
            rtol,
            atol,
            max_step,
        } = self.settings;
        let f0 = self.k[0];
        let sk: State = std::array::from_fn(|i| atol + rtol * y[i].abs());
        let norm = |v: &State| -> f64 {
            (v.iter()
                .zip(&sk)
                .map(|(a, s)| (a / s) * (a / s))
                .sum::<f64>()
                / NSTATE as f64)
                .sqrt()
        };
        let (dnf, dny) = (norm(&f0), norm(y));
        let mut h = if dnf <= 1e-5 || dny <= 1e-5 {
            1e-6
        } else {
            0.01 * dny / dnf
        };
        h = h.min(max_step).min(t_end);
        let y1: State = std::array::from_fn(|i| y[i] + h * f0[i]);
        let mut f1 = [0.0; NSTATE];
        self.stats.evaluations += 1;
        self.eqs
            .deriv::<false>(h, &y1, &mut f1, &mut self.scratch, &mut self.unused);
        let diff: State = std::array::from_fn(|i| f1[i] - f0[i]);
        let der2 = norm(&diff) / h;
        let der12 = der2.max(dnf);
        let h1 = if der12 <= 1e-15 {
            (h * 1e-3).max(1e-6)
        } else {
            (0.01 / der12).powf(0.2)
        };
        (100.0 * h).min(h1).min(max_step).min(t_end)
    }

    /// The earliest change of side of a switch inside the accepted trial step `[t, t + h]`, to
    /// [`EVENT_TOLERANCE`]: the time just after it.
    fn first_switch<W: Switches>(&mut self, t: f64, h: f64, switches: &mut W) -> Option<f64> {
        let n = self.sides.len();
        if n == 0 {
            return None;
        }
        const THETAS: [f64; 4] = [0.25, 0.5, 0.75, 1.0];
        let mut best: Option<f64> = None;
        for j in 0..n {
            let start_side = self.sides[j];
            let mut lo = t;
            for &th in &THETAS {
                let tt = if th == 1.0 { t + h } else { t + th * h };
                if best.is_some_and(|b| lo >= b) {
                    break;
                }
                let state = if th == 1.0 {
                    self.y1
                } else {
                    self.dense.state(tt)
                };
                if switches.region(j, tt, &state) != start_side {
                    // Bisect [lo, tt]: lo on the start side, hi on the other.
                    let mut a = lo;
                    let mut b = tt;
                    while b - a > EVENT_TOLERANCE {
                        let m = 0.5 * (a + b);
                        if m <= a || m >= b {
                            break;
                        }
                        if switches.region(j, m, &self.dense.state(m)) == start_side {
                            a = m;
                        } else {
                            b = m;
                        }
                    }
                    if b - t > EVENT_SKIP && best.is_none_or(|x| b < x) {
                        best = Some(b);
                    }
                    break;
                }
                lo = tt;
            }
        }
        best
    }

    /// Deliver the accepted step `[t, t1]` (solution `y1`, derivative `dy1` and record
    /// `rec_end` at its end): the step as a whole ([`DenseStep`]), then the extremes inside it
    /// and the feeds' grid points, and the end.
    #[allow(clippy::too_many_arguments)]
    fn emit<O: Observer + ?Sized>(
        &mut self,
        t: f64,
        y: &State,
        t1: f64,
        y1: &State,
        dy1: &State,
        observer: &mut O,
        feeds: &mut [GridFeed<'_>],
    ) -> Result<()> {
        // Times within this of the step's end are served by the end sample.
        let tol = 1e-9_f64.min(0.5 * (t1 - t));
        let h = t1 - t;
        let extremes = self.extremes(t, y, t1, y1, tol);
        {
            let s = &self.state_poly;
            let displacement: Polys<DOF> =
                std::array::from_fn(|k| std::array::from_fn(|i| s[k][i]));
            let tire_force = poly::through_quarters_all(&self.tyre_quarters);
            observer.dense_step(&DenseStep {
                t0: t,
                h,
                displacement: &displacement,
                susp_defl: &self.defl_poly,
                tire_force: &tire_force,
                tire_force_quarters: &self.tyre_quarters,
            })?;
        }
        let mut ext = extremes.iter().copied().flatten().peekable();
        let mut rec = CornerRecord::default();
        loop {
            // The next time anyone wants inside the step.
            let mut next = f64::INFINITY;
            if let Some(&e) = ext.peek() {
                next = e;
            }
            for f in feeds.iter() {
                if let Some(s) = f.next_time() {
                    next = next.min(s);
                }
            }
            if next > t1 - tol {
                break;
            }
            let ys = self.dense.state(next);
            let mut dys = [0.0; NSTATE];
            self.eqs
                .deriv::<true>(next, &ys, &mut dys, &mut self.scratch, &mut rec);
            self.stats.output_evaluations += 1;
            let sample = Sample {
                t: next,
                y: &ys,
                dy: &dys,
                rec: &rec,
            };
            let mut to_stream = false;
            while ext.peek().is_some_and(|&e| e <= next + tol) {
                ext.next();
                to_stream = true;
            }
            if to_stream {
                self.send_to_stream(&sample, observer)?;
            }
            for f in feeds.iter_mut() {
                if f.next_time().is_some_and(|s| s <= next + tol) {
                    f.observer.sample(&sample)?;
                    f.next += 1;
                }
            }
        }
        let rec_end = self.rec_end;
        let end = Sample {
            t: t1,
            y: y1,
            dy: dy1,
            rec: &rec_end,
        };
        self.send_to_stream(&end, observer)?;
        for f in feeds.iter_mut() {
            while let Some(s) = f.next_time().filter(|&s| s <= t1 + tol) {
                // The end sample at the grid's own time (they differ by less than `tol`).
                f.observer.sample(&Sample { t: s, ..end })?;
                f.next += 1;
            }
        }
        Ok(())
    }

    fn send_to_stream<O: Observer + ?Sized>(&mut self, s: &Sample, observer: &mut O) -> Result<()> {
        let interval = Interval {
            t0: self.prev.t,
            h: s.t - self.prev.t,
            y0: &self.prev.y,
            dy0: &self.prev.dy,
        };
        observer.observe(s, Some(&interval))?;
        self.prev.t = s.t;
        self.prev.y = *s.y;
        self.prev.dy = *s.dy;
        Ok(())
    }

    /// Times inside the step (farther than `tol` from its ends) where a displacement, a tyre
    /// force, a suspension deflection or the bounce acceleration has an extreme on the dense
    /// output: a displacement where its velocity changes sign (checked at quarter steps, then
    /// bisected to 1e-6 of the step), a tyre force where its value at an interior quarter point
    /// passes both neighbours (then moved to the vertex of the parabola through the three), a
    /// suspension force likewise (its values at the quarter points from the wheel's equation of
    /// motion, the dense output's wheel acceleration and the tyre force), a
    /// deflection where its cubic Hermite interpolant (values and rates at the ends) is
    /// stationary, the acceleration where the dense bounce velocity has an inflection. Sorted.
    /// Keeps the tyre forces at the quarter points in `tyre_quarters`.
    ///
    /// Must be called once for every accepted step, in order, and for no other: it keeps the
    /// tyre forces at the step's end for the next call.
    fn extremes(
        &mut self,
        t: f64,
        y: &State,
        t1: f64,
        y1: &State,
        tol: f64,
    ) -> [Option<f64>; EXTREMES] {
        let h = t1 - t;
        let mut out = [None; EXTREMES];
        let mut n = 0;
        // Displacements and velocities at the quarter points (the ends are the step's own).
        let mut x = [[0.0; DOF]; 5];
        let mut v = [[0.0; DOF]; 5];
        x[0].copy_from_slice(&y[..DOF]);
        v[0].copy_from_slice(&y[DOF..]);
        x[4].copy_from_slice(&y1[..DOF]);
        v[4].copy_from_slice(&y1[DOF..]);
        for q in 1..4 {
            let th = q as f64 / 4.0;
            for i in 0..DOF {
                x[q][i] = self.dense.component(th, i);
                v[q][i] = self.dense.component(th, DOF + i);
            }
        }
        #[allow(clippy::needless_range_loop)] // `i` indexes the DOFs of every row of `v`
        for i in 0..DOF {
            for q in 0..4 {
                let (va, vb) = (v[q][i], v[q + 1][i]);
                if (va < 0.0) == (vb < 0.0) {
                    continue;
                }
                let (mut a, mut b) = (q as f64 / 4.0, (q + 1) as f64 / 4.0);
                let neg_a = va < 0.0;
                while (b - a) * h > 1e-6 * h.max(1e-9) && b - a > 1e-12 {
                    let m = 0.5 * (a + b);
                    if (self.dense.component(m, DOF + i) < 0.0) == neg_a {
                        a = m;
                    } else {
                        b = m;
                    }
                }
                let te = t + 0.5 * (a + b) * h;
                if te > t + tol && te < t1 - tol {
                    out[n] = Some(te);
                    n += 1;
                }
            }
        }
        // Tyre forces: an interior quarter point above (below) both neighbours is refined to
        // the vertex of the parabola through the three. The forces at the start are those the
        // step before computed at its end, when it ended at this very time.
        let mut segments = self.extreme_segments;
        let mut f = [[0.0; 4]; 5];
        let first = if self.tyre_end.0 == t {
            f[0] = self.tyre_end.1;
            1
        } else {
            0
        };
        for (k, row) in f.iter_mut().enumerate().skip(first) {
            let (z, zd) = self
                .eqs
                .model()
                .wheel_inputs(t + k as f64 / 4.0 * h, &mut segments);
            for i in 0..4 {
                row[i] = self.eqs.model().tyres()[i].force(x[k][i] - z[i], v[k][i] - zd[i]);
            }
        }
        self.tyre_end = (t + h, f[4]);
        self.tyre_quarters = f;
        self.extreme_segments = segments;
        #[allow(clippy::needless_range_loop)] // `i` indexes the wheels of every row of `f`
        for i in 0..4 {
            for k in 1..4 {
                let (l, c, r) = (f[k - 1][i], f[k][i], f[k + 1][i]);
                if !((c > l && c >= r) || (c < l && c <= r)) {
                    continue;
                }
                let curvature = l - 2.0 * c + r;
                let offset = if curvature != 0.0 {
                    (0.5 * (l - r) / curvature).clamp(-1.0, 1.0)
                } else {
                    0.0
                };
                let te = t + (k as f64 + offset) / 4.0 * h;
                if te > t + tol && te < t1 - tol && n < EXTREMES {
                    out[n] = Some(te);
                    n += 1;
                }
            }
        }
        // Suspension forces: from the wheels' equations of motion, F2 = m (a + g) + F1 with
        // the wheel's acceleration the derivative of its dense velocity, at the quarter points;
        // an interior one beyond both neighbours is refined as the tyre forces are (the
        // constant m g left out).
        self.state_poly = poly::from_dense_all(&self.dense.r);
        #[allow(clippy::needless_range_loop)] // `i` indexes the wheels of every row of `f`
        for i in 0..4 {
            let p = poly::lane(&self.state_poly, DOF + i);
            let m = self.masses[i] / h;
            let g: [f64; 5] = std::array::from_fn(|k| {
                let th = k as f64 / 4.0;
                m * (p[1] + th * (2.0 * p[2] + th * (3.0 * p[3] + th * 4.0 * p[4]))) + f[k][i]
            });
            for k in 1..4 {
                let (l, c, r) = (g[k - 1], g[k], g[k + 1]);
                if !((c > l && c >= r) || (c < l && c <= r)) {
                    continue;
                }
                let curvature = l - 2.0 * c + r;
                let offset = if curvature != 0.0 {
                    (0.5 * (l - r) / curvature).clamp(-1.0, 1.0)
                } else {
                    0.0
                };
                let te = t + (k as f64 + offset) / 4.0 * h;
                if te > t + tol && te < t1 - tol && n < EXTREMES {
                    out[n] = Some(te);
                    n += 1;
                }
            }
        }
        // Suspension deflections: where the derivative of the cubic Hermite interpolant of
        // the deflection and its rate at the step's ends vanishes.
        let (a, b) = (&self.rec_start, &self.rec_end);
        self.defl_poly = poly::hermite_all(&a.susp_defl, &a.susp_vel, &b.susp_defl, &b.susp_vel, h);
        for i in 0..4 {
            let p = poly::lane(&self.defl_poly, i);
            for th in poly::quadratic_roots_inside(3.0 * p[3], 2.0 * p[2], p[1])
                .into_iter()
                .flatten()
            {
                let te = t + th * h;
                if te > t + tol && te < t1 - tol && n < EXTREMES {
                    out[n] = Some(te);
                    n += 1;
                }
            }
        }
        // The platform's bounce acceleration: where the second derivative of the dense
        // output's bounce velocity vanishes (its first derivative matches the acceleration at
        // both ends of the step).
        {
            let p = poly::lane(&self.state_poly, DOF + 4);
            for th in poly::quadratic_roots_inside(12.0 * p[4], 6.0 * p[3], 2.0 * p[2])
                .into_iter()
                .flatten()
            {
                let te = t + th * h;
                if te > t + tol && te < t1 - tol && n < EXTREMES {
                    out[n] = Some(te);
                    n += 1;
                }
            }
        }
        out[..n].sort_by(|a, b| a.unwrap().total_cmp(&b.unwrap()));
        out
    }
}

/// Room for the extremes of one step: four quarters of seven displacements, three interior
/// quarter points of four tyre forces and of four suspension forces, two roots for each of four
/// suspension deflections and for the bounce acceleration.
const EXTREMES: usize = 4 * DOF + 2 * 3 * 4 + 2 * 4 + 2;

#[cfg(test)]
mod tests {
    use super::*;

    /// The tableau's consistency conditions: rows sum to their nodes, the fifth-order weights
    /// sum to 1, the error weights to 0.
    #[test]
    fn tableau_is_consistent() {
        let close = |a: f64, b: f64| assert!((a - b).abs() < 1e-14, "{a} vs {b}");
        close(A21, C2);
        close(A31 + A32, C3);
        close(A41 + A42 + A43, C4);
        close(A51 + A52 + A53 + A54, C5);
        close(A61 + A62 + A63 + A64 + A65, 1.0);
        close(A71 + A73 + A74 + A75 + A76, 1.0);
        close(E1 + E3 + E4 + E5 + E6 + E7, 0.0);
        // Fifth order: sum b_i c_i^4 = 1/5.
        let b = [A71, 0.0, A73, A74, A75, A76];
        let c = [0.0, C2, C3, C4, C5, 1.0];
        let m4: f64 = b.iter().zip(&c).map(|(b, c)| b * c.powi(4)).sum();
        close(m4, 0.2);
    }
}
