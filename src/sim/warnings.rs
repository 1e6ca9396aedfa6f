//! Warnings: inputs that run, but whose results may not mean what they seem. Each is a
//! [`Warning`]: a stable [`WarningKind`], one sentence, and the fields its kind has (wheel,
//! element, value, limit); the binary prints the sentence as `warning: ...`, `summary.json` and
//! every sweep case list the objects.
//!
//! Some are known before the run from the scenario and the static equilibrium
//! ([`before_run`]): a stop engaged at rest, an element resting outside its table, a road
//! feature the wheels never reach or pass too fast for the step, a sampled profile that ends
//! before the run does. One is known only after it ([`after_run`]): a curve evaluated far
//! beyond its table, from the extremes of the deflections and deflection rates that
//! [`Extremes`] records during the run by comparisons only (no allocation in the loop).

use crate::curve::Element;
use crate::error::Result;
use crate::integrate::{Interval, Method, Observer, Sample};
use crate::metrics::warning::{axle, wheel, Warning, WarningKind, WHEELS};
use crate::model::road::rear_distance;
use crate::model::Feature;
use crate::sim::Simulation;

/// A curve evaluated beyond its table's end by more than this share of the table's span
/// (last minus first abscissa) is warned about: the linear extension of the end segment is a
/// guess that far out.
pub const FAR_EXTRAPOLATION: f64 = 0.10;

/// A mode made by an engaged stop with fewer RK4 steps per period than this is warned about
/// (kind `coarse_when_engaged`): RK4 is stable there, but its phase and amplitude errors on the
/// stop are no longer small (at 3.4 steps per period a 1e10 N/m stop's contact time and peak
/// force differed from dopri5's by 10 to 30 %).
pub const MIN_STEPS_PER_PERIOD: f64 = 10.0;

/// A road feature passed in fewer RK4 steps than this is warned about: the wheel input is
/// resolved by too few samples for the step's accuracy.
pub const MIN_STEPS_PER_FEATURE: f64 = 10.0;

/// Extremes over a run of each corner's suspension deflection (m) and deflection rate (m/s):
/// where its spring, stops and damper were evaluated. An observer of every sample.
#[derive(Debug, Clone, Copy)]
pub struct Extremes {
    /// `(min, max)` deflection per corner, m.
    pub deflection: [(f64, f64); 4],
    /// `(min, max)` deflection rate per corner, m/s.
    pub rate: [(f64, f64); 4],
}

impl Default for Extremes {
    fn default() -> Extremes {
        let empty = (f64::INFINITY, f64::NEG_INFINITY);
        Extremes {
            deflection: [empty; 4],
            rate: [empty; 4],
        }
    }
}

#[inline(always)]
fn widen(range: &mut (f64, f64), v: f64) {
    if v < range.0 {
        range.0 = v;
    }
    if v > range.1 {
        range.1 = v;
    }
}

impl Observer for Extremes {
    #[inline(always)]
    fn observe(&mut self, sample: &Sample, _: Option<&Interval>) -> Result<()> {
        for i in 0..4 {
            widen(&mut self.deflection[i], sample.rec.susp_defl[i]);
            widen(&mut self.rate[i], sample.rec.susp_vel[i]);
        }
        Ok(())
    }
}

/// One sentence per stop that is engaged with the vehicle at rest.
pub fn stops_engaged_at_rest(sim: &Simulation) -> Vec<Warning> {
    let r = sim.reference();
    let mut out = Vec::new();
    for i in 0..4 {
        let into = [
            ("bump", r.bump_at[i].map(|at| at - r.static_deflection[i])),
            (
                "rebound",
                r.rebound_at[i].map(|at| r.static_deflection[i] - at),
            ),
        ];
        for (which, depth) in into {
            if let Some(d) = depth.filter(|d| *d > 0.0) {
                out.push(
                    Warning::new(
                        WarningKind::StopEngagedAtRest,
                        format!(
                            "the {which} stop of {} is engaged at rest, {d:.4} m into it",
                            wheel(i)
                        ),
                    )
                    .at_corner(i)
                    .element(format!("{which} stop"))
                    .value(d, 0.0),
                );
            }
        }
    }
    out
}

/// The stiffest tangent rate (N/m) of a stop's force curve: a linear rate, or the steepest
/// segment of a table (whose last segment also extends beyond it).
pub fn stiffest_rate(force: &Element) -> f64 {
    match force {
        Element::Linear(k) => *k,
        Element::Table(c) => c
            .x()
            .windows(2)
            .zip(c.y().windows(2))
            .map(|(x, y)| (y[1] - y[0]) / (x[1] - x[0]))
            .fold(0.0, f64::max),
    }
}

/// With RK4, one warning per stop with which the fixed step would be unstable: the model
/// linearised at rest with the stop's stiffest rate added on its corner's deflection
/// ([`crate::analysis::linear::one_sided_eigenvalues_stiffened`]) has a mode past RK4's
/// stability region at `run.step`. The check at rest ([`crate::sim::Stability::check`]) sees
/// the stops open; a stop that engages during the run makes the model stiffer, and RK4 then
/// runs at a step it is not stable for, with no other sign of it. The tyres are in contact at
/// rest, their stiffest state, so the rest check already covers them. The value is the step
/// (s), the limit the largest stable one with the stop engaged.
pub fn unstable_when_engaged(sim: &Simulation) -> Vec<Warning> {
    let run = &sim.scenario.run;
    if run.integrator != Method::Rk4 {
        return Vec::new();
    }
    let rest = crate::model::rest_state(&sim.equilibrium);
    let mut out = Vec::new();
    for (i, s) in sim.model.suspensions().iter().enumerate() {
        for (which, stop) in [("bump", &s.bump_stop), ("rebound", &s.rebound_stop)] {
            let Some(stop) = stop else { continue };
            let k = stiffest_rate(&stop.force);
            if k.is_nan() || k <= 0.0 {
                continue;
            }
            let Ok(eigenvalues) =
                crate::analysis::linear::one_sided_eigenvalues_stiffened(&sim.model, &rest, i, k)
            else {
                continue;
            };
            if crate::integrate::rk4::is_stable(run.step, &eigenvalues) {
                // Stable, but is the stop's mode resolved? Only where the stop makes the model
                // faster than it is at rest (whose modes the step was chosen for).
                let fastest = eigenvalues.iter().map(|l| l.norm()).fold(0.0, f64::max);
                let at_rest = sim.stability.map_or(0.0, |st| st.lambda_max);
                let per_period = 2.0 * std::f64::consts::PI / (fastest * run.step);
                if fastest > at_rest && per_period < MIN_STEPS_PER_PERIOD {
                    let resolving = 2.0 * std::f64::consts::PI / (fastest * MIN_STEPS_PER_PERIOD);
                    out.push(
                        Warning::new(
                            WarningKind::CoarseWhenEngaged,
                            format!(
                                "with the {which} stop of {} engaged ({k:e} N/m at its \
                                 stiffest) the fastest mode has {per_period:.1} RK4 steps of {} \
                                 s per period, fewer than {MIN_STEPS_PER_PERIOD}: stable, but \
                                 the motion on the stop is resolved coarsely (a run.step of at \
                                 most {resolving:.3e} s gives {MIN_STEPS_PER_PERIOD}, or \
                                 integrator = \"dopri5\")",
                                wheel(i),
                                run.step
                            ),
                        )
                        .at_corner(i)
                        .element(format!("{} {which} stop", axle(i)))
                        .value(per_period, MIN_STEPS_PER_PERIOD),
                    );
                }
                continue;
            }
            let limit = crate::integrate::rk4::largest_stable_step(&eigenvalues);
            out.push(
                Warning::new(
                    WarningKind::UnstableWhenEngaged,
                    format!(
                        "run.step = {} s is past RK4's stability limit with the {which} stop of \
                         {} engaged ({:e} N/m at its stiffest): stable up to {limit:.3e} s; the \
                         check at rest sees the stop open, so results while it is engaged may \
                         be wrong without other sign (a run.step of at most {limit:.3e} s, or \
                         integrator = \"dopri5\")",
                        run.step,
                        wheel(i),
                        k
                    ),
                )
                .at_corner(i)
                .element(format!("{} {which} stop", axle(i)))
                .value(run.step, limit),
            );
        }
    }
    out
}

/// The warnings known before the run: stops engaged at rest, elements resting outside their
/// tables, road features never reached or passed in too few steps, a profile that ends before
/// the run does, and what looks physically wrong ([`super::plausibility::implausible`]: mode
/// frequencies and damping out of the usual ranges, too few history rows).
pub fn before_run(sim: &Simulation) -> Vec<Warning> {
    let mut out = stops_engaged_at_rest(sim);
    out.extend(outside_at_rest(sim));
    out.extend(unstable_when_engaged(sim));
    out.extend(road_reach(sim));
    out.extend(super::plausibility::implausible(sim));
    out
}

/// The warnings known after the run, from the extremes it recorded: curves evaluated far
/// beyond their tables.
pub fn after_run(sim: &Simulation, extremes: &Extremes) -> Vec<Warning> {
    far_extrapolation(sim, extremes)
}

/// One sentence per element evaluated outside its table with the vehicle at rest.
fn outside_at_rest(sim: &Simulation) -> Vec<Warning> {
    let r = sim.reference();
    let mut out = Vec::new();
    for (i, s) in sim.model.suspensions().iter().enumerate() {
        let d = r.static_deflection[i];
        let mut check = |what: &str, e: &Element, q: f64, quantity: &str, unit: &str| {
            if let Element::Table(c) = e {
                if c.is_outside(q) {
                    let (lo, hi) = c.range();
                    let end = if q < lo { lo } else { hi };
                    out.push(
                        Warning::new(
                            WarningKind::RestOutsideTable,
                            format!(
                                "{} rests outside its {} {what} table: {quantity} {q:.4} {unit} \
                                 at static equilibrium, the table covers [{lo}, {hi}] {unit}, \
                                 so its force there is extrapolated",
                                wheel(i),
                                axle(i)
                            ),
                        )
                        .at_corner(i)
                        .element(format!("{} {what}", axle(i)))
                        .value(q, end),
                    );
                }
            }
        };
        check("spring", &s.spring, d, "deflection", "m");
        check("damper", &s.damper, 0.0, "velocity", "m/s");
        if let Some(b) = s.bump_stop.as_ref().filter(|b| d < b.at) {
            check("bump stop", &b.force, b.at - d, "penetration", "m");
        }
        if let Some(rb) = s.rebound_stop.as_ref().filter(|rb| d > rb.at) {
            check("rebound stop", &rb.force, d - rb.at, "penetration", "m");
        }
    }
    out
}

/// The road distances (front axle's frame) where the feature starts and, for a sampled
/// profile, ends, on the tracks that carry it: `(start, end)` per track, `end` infinite for an
/// analytic feature; none for a flat road.
fn feature_tracks(sim: &Simulation) -> Vec<(&'static str, f64, f64)> {
    let road = &sim.scenario.road;
    if road.feature == Feature::Flat {
        return Vec::new();
    }
    let tracks: &[(&str, bool)] = match road.side {
        crate::model::Side::Both => &[("left", false), ("right", true)],
        crate::model::Side::Left => &[("left", false)],
        crate::model::Side::Right => &[("right", true)],
    };
    tracks
        .iter()
        .map(|&(name, right)| {
            let offset = road.start + if right { road.right_offset } else { 0.0 };
            let (lo, hi) = match &road.feature {
                Feature::Profile { left, right: r } => (if right { r } else { left }).range(),
                f => (f.support().0, f64::INFINITY),
            };
            (name, offset + lo, offset + hi)
        })
        .collect()
}

/// A feature's length for [`MIN_STEPS_PER_FEATURE`] and what to call it: a bump's or hole's
/// length, a cobblestone road's groove, a sine's wavelength; none for a flat road or a
/// sampled profile (whose samples have no one length).
fn feature_length(f: &Feature) -> Option<(f64, &'static str)> {
    match f {
        Feature::SpeedBump { length, .. } => Some((*length, "speed bump")),
        Feature::Hole { length, .. } => Some((*length, "hole")),
        Feature::Cobblestone { gap, .. } => Some((*gap, "cobblestone groove")),
        Feature::Sine { wavelength, .. } => Some((*wavelength, "sine wavelength")),
        Feature::Flat | Feature::Profile { .. } => None,
    }
}

/// Road warnings: the feature never reached by the front (or the rear) wheels, a sampled
/// profile whose end the front wheels pass, a feature passed in fewer than
/// [`MIN_STEPS_PER_FEATURE`] RK4 steps.
fn road_reach(sim: &Simulation) -> Vec<Warning> {
    let s = &sim.scenario;
    let run = &s.run;
    let v = run.speed();
    let front_end = v * run.duration;
    let rear_end = rear_distance(front_end, s.vehicle.wheelbase());
    let tracks = feature_tracks(sim);
    let mut out = Vec::new();
    let Some(first) = tracks.iter().map(|t| t.1).min_by(f64::total_cmp) else {
        return out;
    };
    let travel = format!(
        "at run.speed_kmh = {} km/h for run.duration = {} s the front wheels reach road \
         distance {front_end:.3} m, the rear wheels {rear_end:.3} m",
        run.speed_kmh, run.duration
    );
    let not_reached = |message: String, reach: f64| {
        Warning::new(WarningKind::FeatureNotReached, message)
            .element("road")
            .value(reach, first)
    };
    if front_end < first {
        out.push(not_reached(
            format!(
                "the wheels never reach the road feature, which starts at road distance \
                 {first:.3} m: {travel}"
            ),
            front_end,
        ));
    } else if rear_end < first {
        out.push(not_reached(
            format!(
                "the rear wheels never reach the road feature, which starts at road distance \
                 {first:.3} m: {travel}"
            ),
            rear_end,
        ));
    }
    // With `run.duration = "road"` the front wheels pass the profile's end by design: the run
    // goes on until the rear wheels have left it.
    if let (Feature::Profile { .. }, None) = (&s.road.feature, run.settle) {
        let passed: Vec<&(&str, f64, f64)> = tracks
            .iter()
            .filter(|t| v > 0.0 && front_end > t.2)
            .collect();
        if let Some(end) = passed.iter().map(|t| t.2).min_by(f64::total_cmp) {
            let on = match passed.as_slice() {
                [one] => format!("its {} track", one.0),
                _ => "both tracks".to_string(),
            };
            out.push(
                Warning::new(
                    WarningKind::PastProfileEnd,
                    format!(
                        "the front wheels drive past the end of the sampled road profile ({on}) \
                         at road distance {end:.3} m (t = {:.3} s); from there on its last \
                         elevation is held constant ({travel})",
                        end / v
                    ),
                )
                .element("road")
                .value(front_end, end),
            );
        }
    }
    if let (Method::Rk4, Some((length, what))) = (run.integrator, feature_length(&s.road.feature)) {
        let steps = length / v / run.step;
        if v > 0.0 && front_end >= first && steps < MIN_STEPS_PER_FEATURE {
            out.push(
                Warning::new(
                    WarningKind::CoarseStep,
                    format!(
                        "at {} km/h the {what} ({length} m) is passed in {steps:.1} RK4 steps of \
                         {} s, fewer than {MIN_STEPS_PER_FEATURE}: the wheel input is resolved \
                         coarsely (a run.step of at most {:.3e} s gives {MIN_STEPS_PER_FEATURE})",
                        run.speed_kmh,
                        run.step,
                        length / v / MIN_STEPS_PER_FEATURE
                    ),
                )
                .element(what)
                .value(steps, MIN_STEPS_PER_FEATURE),
            );
        }
    }
    out
}

/// The farthest evaluation of one element beyond its table, for a message.
struct Farthest {
    /// Where it was evaluated.
    at: f64,
    /// The table end it is beyond.
    end: f64,
    /// How far beyond, as a share of the table's span.
    share: f64,
    /// The corner.
    corner: usize,
}

/// The farthest of `(corner, element, min, max)` evaluations beyond the table's ends, if any
/// is beyond by more than [`FAR_EXTRAPOLATION`] of its span.
fn farthest(evaluations: &[(usize, &Element, f64, f64)]) -> Option<Farthest> {
    let mut best: Option<Farthest> = None;
    for &(corner, e, lo, hi) in evaluations {
        let Element::Table(c) = e else { continue };
        if lo > hi {
            continue; // never evaluated
        }
        let (a, b) = c.range();
        let span = b - a;
        for (at, end, beyond) in [(hi, b, hi - b), (lo, a, a - lo)] {
            let share = beyond / span;
            if share > FAR_EXTRAPOLATION && best.as_ref().is_none_or(|f| share > f.share) {
                best = Some(Farthest {
                    at,
                    end,
                    share,
                    corner,
                });
            }
        }
    }
    best
}

/// One sentence per axle and element (spring, damper, bump stop, rebound stop) evaluated
/// during the run beyond its table by more than [`FAR_EXTRAPOLATION`] of the table's span,
/// with its farthest evaluation.
fn far_extrapolation(sim: &Simulation, x: &Extremes) -> Vec<Warning> {
    let s = sim.model.suspensions();
    let mut out = Vec::new();
    for (axle_name, corners) in [("front", [0, 2]), ("rear", [1, 3])] {
        let springs: Vec<_> = corners
            .iter()
            .map(|&i| (i, &s[i].spring, x.deflection[i].0, x.deflection[i].1))
            .collect();
        let dampers: Vec<_> = corners
            .iter()
            .map(|&i| (i, &s[i].damper, x.rate[i].0, x.rate[i].1))
            .collect();
        // A stop is evaluated only while engaged, at penetrations from 0 to the deepest.
        let bumps: Vec<_> = corners
            .iter()
            .filter_map(|&i| {
                let b = s[i].bump_stop.as_ref()?;
                let deepest = b.at - x.deflection[i].0;
                (deepest > 0.0).then_some((i, &b.force, 0.0, deepest))
            })
            .collect();
        let rebounds: Vec<_> = corners
            .iter()
            .filter_map(|&i| {
                let r = s[i].rebound_stop.as_ref()?;
                let deepest = x.deflection[i].1 - r.at;
                (deepest > 0.0).then_some((i, &r.force, 0.0, deepest))
            })
            .collect();
        for (what, quantity, unit, evaluations) in [
            ("spring", "a deflection", "m", springs),
            ("damper", "a velocity", "m/s", dampers),
            ("bump stop", "a penetration", "m", bumps),
            ("rebound stop", "a penetration", "m", rebounds),
        ] {
            if let Some(f) = farthest(&evaluations) {
                out.push(
                    Warning::new(
                        WarningKind::Extrapolation,
                        format!(
                            "the {axle_name} {what} was evaluated at {quantity} of {:.3} {unit} \
                             (at wheel {}, {}), its table ends at {} {unit}: extrapolated {:.3} \
                             {unit} beyond it, {:.1}% of the table's span (warned beyond {:.0}%)",
                            f.at,
                            f.corner + 1,
                            WHEELS[f.corner],
                            f.end,
                            (f.at - f.end).abs(),
                            100.0 * f.share,
                            100.0 * FAR_EXTRAPOLATION
                        ),
                    )
                    .at_corner(f.corner)
                    .element(format!("{axle_name} {what}"))
                    .value(f.at, f.end),
                );
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::Curve;

    /// A table over [0, 2] (span 2) is far beyond its ends past 2.2 or below -0.2; the farthest
    /// of several evaluations is the one reported, as a share of the span.
    #[test]
    fn far_means_beyond_an_end_by_more_than_a_tenth_of_the_span() {
        let e = Element::Table(Curve::new("t", vec![0.0, 1.0, 2.0], vec![0.0, 1.0, 3.0]).unwrap());
        assert!(farthest(&[(0, &e, -0.19, 2.19)]).is_none());
        assert!(farthest(&[(0, &e, 0.5, 1.5)]).is_none());
        let f = farthest(&[(0, &e, -0.3, 2.1), (2, &e, 0.0, 2.5)]).unwrap();
        assert_eq!((f.corner, f.at, f.end), (2, 2.5, 2.0));
        assert!((f.share - 0.25).abs() < 1e-12);
        let f = farthest(&[(1, &e, -0.5, 1.0)]).unwrap();
        assert_eq!((f.at, f.end), (-0.5, 0.0));
        // A linear rate has no table; a range never widened (min > max) was never evaluated.
        assert!(farthest(&[(0, &Element::Linear(1.0), -9.0, 9.0)]).is_none());
        assert!(farthest(&[(0, &e, f64::INFINITY, f64::NEG_INFINITY)]).is_none());
    }
}
