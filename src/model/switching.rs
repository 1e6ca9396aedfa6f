//! Where the forces of the model stop being smooth, for an integrator that must not step across
//! such a point: the times at which a wheel's road input has a kink or starts
//! ([`Model::input_breakpoints`]), and the switch functions of tyre contact and stop engagement
//! ([`Switches`], implemented for a model by [`ModelSwitches`]).

use super::eom::{Model, State};
use super::geometry::Kinematics;
use super::road::Feature;
use super::tyre::{Contact, Tyre};

/// Breakpoints closer than this (s) are one.
const MERGE: f64 = 1e-10;

impl Model {
    /// Times in `(0, t_end)` at which the road input of some wheel has a kink, a step, or
    /// starts or ends, sorted and without near-duplicates (closer than 1e-10 s): each breakpoint
    /// of a track (see [`crate::model::Road::track_breakpoints`]) reached by the front wheels at
    /// `s / v` and by the rear wheels `wheelbase / v` later. With tyre enveloping the wheels
    /// follow a sampled envelope instead, whose kinks are found in its samples
    /// (`envelope_kinks`). None at standstill, where the inputs do not change.
    pub fn input_breakpoints(&self, t_end: f64) -> Vec<f64> {
        let v = self.speed();
        if v.is_nan() || v <= 0.0 || !t_end.is_finite() {
            return Vec::new();
        }
        let wheelbase = self.vehicle().wheelbase();
        let mut times = Vec::new();
        let mut push = |s: f64, behind: f64| {
            let t = (s + behind) / v;
            if t > 0.0 && t < t_end {
                times.push(t);
            }
        };
        // Wheels 1 FL, 2 RL, 3 FR, 4 RR: right track?, distance behind the front axle.
        let wheels = [
            (false, 0.0),
            (false, wheelbase),
            (true, 0.0),
            (true, wheelbase),
        ];
        match self.enveloped_road() {
            None => {
                for (right, behind) in wheels {
                    let (from, to) = (-behind, v * t_end - behind);
                    for s in self.road().track_breakpoints(right, from, to) {
                        push(s, behind);
                    }
                }
            }
            Some(tracks) => {
                for (track, (_, behind)) in tracks.iter().zip(wheels) {
                    for s in envelope_kinks(track) {
                        push(s, behind);
                    }
                }
            }
        }
        times.sort_by(f64::total_cmp);
        times.dedup_by(|b, a| *b - *a < MERGE);
        times
    }

    /// An upper bound of the number of [`Model::input_breakpoints`] before `t_end`, found
    /// without listing them: on a cobblestone road of narrow stones they are too many to list
    /// (and far more than the adaptive method's [`crate::integrate::dopri5::MAX_STEPS`], each
    /// ending a step).
    pub fn input_breakpoint_bound(&self, t_end: f64) -> f64 {
        let v = self.speed();
        if v.is_nan() || v <= 0.0 || !t_end.is_finite() || self.enveloped_road().is_some() {
            return 0.0;
        }
        let wheelbase = self.vehicle().wheelbase();
        [
            (false, 0.0),
            (false, wheelbase),
            (true, 0.0),
            (true, wheelbase),
        ]
        .iter()
        .map(|&(right, behind)| {
            self.road()
                .track_breakpoint_bound(right, -behind, v * t_end - behind)
        })
        .sum()
    }

    /// Longest step the road allows, s: a sampled profile's smallest sample spacing over the
    /// speed (the wheels then cross at most one sample per step), infinite otherwise.
    pub fn input_step_cap(&self) -> f64 {
        let v = self.speed();
        match &self.road().feature {
            Feature::Profile { left, right } if v > 0.0 => {
                let spacing = |x: &[f64]| {
                    x.windows(2)
                        .map(|w| w[1] - w[0])
                        .fold(f64::INFINITY, f64::min)
                };
                spacing(left.x()).min(spacing(right.x())) / v
            }
            _ => f64::INFINITY,
        }
    }
}

/// Where the slope of a densely sampled envelope turns abruptly (the rolling circle's contact
/// jumps from one edge to another, or it starts or stops touching a feature): a sample whose
/// second difference is a local peak above 1e-12 m and more than four times those three samples
/// away on either side. The interpolant is smoothed over the samples next to it, so those are
/// returned too.
fn envelope_kinks(c: &crate::curve::Curve) -> Vec<f64> {
    let (x, y) = (c.x(), c.y());
    let n = x.len();
    let d2 = |k: usize| (y[k + 1] - 2.0 * y[k] + y[k - 1]).abs();
    let mut out = Vec::new();
    for k in 4..n.saturating_sub(4) {
        let here = d2(k);
        if here > 1e-12
            && here > 4.0 * d2(k - 3).max(d2(k + 3))
            && here >= d2(k - 1)
            && here >= d2(k + 1)
        {
            out.extend([x[k - 1], x[k], x[k + 1]]);
        }
    }
    out
}

/// Piecewise definitions of the forces (tyre in contact or not, a stop engaged or not, the
/// segment of a table a deflection is on): the method ends a step wherever one of them changes
/// its piece.
pub trait Switches {
    /// Number of switches.
    fn count(&self) -> usize;
    /// The piece switch `j` is on at `(t, y)`.
    fn region(&mut self, j: usize, t: f64, y: &State) -> u32;
}

/// No switches.
pub struct NoSwitches;

impl Switches for NoSwitches {
    fn count(&self) -> usize {
        0
    }
    fn region(&mut self, _: usize, _: f64, _: &State) -> u32 {
        0
    }
}

/// One switch of the model's forces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Switch {
    /// Wheel `i`'s unilateral tyre touches the road (deflection `x_i - z_i < 0`).
    Tyre(usize),
    /// Corner `i`'s bump stop is engaged (deflection below its `at`).
    Bump(usize),
    /// Corner `i`'s rebound stop is engaged (deflection above its `at`).
    Rebound(usize),
}

/// The switches of a model: tyre contact of unilateral tyres and engagement of every stop.
///
/// The table points of the spring and damper curves are kinks too, but not switches: tried as
/// switches they cost more than they saved (the hole case needed 11 772 evaluations instead of
/// 7 602 for 348 events), the error control handles them well.
#[derive(Debug, Clone)]
pub struct ModelSwitches<'a> {
    model: &'a Model,
    list: Vec<Switch>,
    segments: [usize; 4],
}

impl<'a> ModelSwitches<'a> {
    /// The switches of `model`.
    pub fn new(model: &'a Model) -> ModelSwitches<'a> {
        let mut list = Vec::new();
        for i in 0..4 {
            if model.tyres()[i].contact == Contact::Unilateral {
                list.push(Switch::Tyre(i));
            }
            let s = &model.suspensions()[i];
            if s.bump_stop.is_some() {
                list.push(Switch::Bump(i));
            }
            if s.rebound_stop.is_some() {
                list.push(Switch::Rebound(i));
            }
        }
        ModelSwitches {
            model,
            list,
            segments: [0; 4],
        }
    }

    /// Suspension deflection at corner `i`.
    fn deflection(&self, i: usize, y: &State) -> f64 {
        let q = &y[..super::DOF];
        let corner = &self.model.corners()[i];
        let (u, j1, j2) = match self.model.kinematics() {
            Kinematics::SmallAngle => corner.displacement::<false>(q, [(0.0, 1.0); 2]),
            Kinematics::Exact => corner.displacement::<true>(q, [q[5].sin_cos(), q[6].sin_cos()]),
        };
        let _ = (j1, j2);
        u - q[i]
    }
}

impl Switches for ModelSwitches<'_> {
    fn count(&self) -> usize {
        self.list.len()
    }

    fn region(&mut self, j: usize, t: f64, y: &State) -> u32 {
        let s = self.model.suspensions();
        match self.list[j] {
            Switch::Tyre(i) => {
                let (z, _) = self.model.wheel_inputs(t, &mut self.segments);
                Tyre::in_contact(y[i] - z[i]) as u32
            }
            Switch::Bump(i) => s[i].engaged(self.deflection(i, y)).0 as u32,
            Switch::Rebound(i) => s[i].engaged(self.deflection(i, y)).1 as u32,
        }
    }
}
