//! A validated scenario assembled into the model it simulates: suspension factors applied,
//! curves linearised or replaced by their tangents for `model = "linear"`, springs scaled about
//! the ride height (both found from a static equilibrium), the enveloped tracks of the tyres
//! computed once. [`crate::Simulation::prepare`] does this first.

use crate::analysis::static_equilibrium;
use crate::curve::Element;
use crate::error::{Error, Result};
use crate::model::road::envelope::envelope_track;
use crate::model::{Model, Vehicle};
use crate::scenario::{Enveloping, LinearFit, Scenario, StiffnessScaling, SuspensionModel};

/// The vehicle as simulated with `stiffness_scaling = "free-length"` and
/// `linear_fit = "table"`: factors applied, curves linearised for `model = "linear"`.
/// ([`model_of`] also handles both `"ride-height"` settings, which need the static
/// equilibrium.)
pub fn effective_vehicle(s: &Scenario) -> Result<Vehicle> {
    let f = s.suspension.factors;
    let linear = s.suspension.model == SuspensionModel::Linear;
    let adapt = |e: &Element, factor: f64, what: &str| {
        let e = if linear { e.linearised() } else { e.clone() };
        e.scaled(factor)
            .map_err(|e| factor_error(s, what, factor, e))
    };
    let mut v = s.vehicle.clone();
    v.front.spring = adapt(&s.vehicle.front.spring, f.front_stiffness, "front spring")?;
    v.rear.spring = adapt(&s.vehicle.rear.spring, f.rear_stiffness, "rear spring")?;
    v.front.damper = adapt(&s.vehicle.front.damper, f.front_damping, "front damper")?;
    v.rear.damper = adapt(&s.vehicle.rear.damper, f.rear_damping, "rear damper")?;
    Ok(v)
}

/// The input error of a factor whose scaled curve (`what`: `front spring`, ...) cannot be
/// evaluated in double precision (`e`, from [`Element::scaled`]).
fn factor_error(s: &Scenario, what: &str, factor: f64, e: Error) -> Error {
    let key = if what.ends_with("spring") {
        "suspension.stiffness_factor"
    } else {
        "suspension.damping_factor"
    };
    Error::Invalid {
        file: s.source.clone(),
        key: key.into(),
        message: format!(
            "scales the {what} by {factor} in all (this factor times a sweep's {} \
             factors, if any), and the scaled curve cannot be held in double precision: {e}",
            if what.ends_with("spring") {
                "--stiffness, --front-stiffness or --rear-stiffness"
            } else {
                "--damping, --front-damping or --rear-damping"
            }
        ),
    }
}

/// The vehicle with its curves linearised for `model = "linear"`, the springs scaled by
/// `stiffness` (front, rear) and the dampers by the damping factors. With `pivots` (front,
/// rear static deflections, m) the springs are scaled about them (`"ride-height"`), else
/// about the free length. `fit_at` (front, rear static deflections, m) is where
/// `linear_fit = "ride-height"` takes the springs' tangents; `None` for the table fit.
fn adapted_vehicle(
    s: &Scenario,
    stiffness: [f64; 2],
    pivots: Option<[f64; 2]>,
    fit_at: Option<[f64; 2]>,
) -> Result<Vehicle> {
    let f = s.suspension.factors;
    let linear = s.suspension.model == SuspensionModel::Linear;
    let base = |e: &Element, at: Option<f64>| -> Result<Element> {
        if !linear {
            return Ok(e.clone());
        }
        match (e, at) {
            (Element::Table(c), Some(d)) => tangent_line(c, d),
            _ => Ok(e.linearised()),
        }
    };
    let damper = |e: &Element| match (e, fit_at) {
        (Element::Table(c), Some(_)) if linear => Element::Linear(c.mean_slope_at(0.0)),
        _ if linear => e.linearised(),
        _ => e.clone(),
    };
    let spring = |e: &Element, factor: f64, k: usize| -> Result<Element> {
        let e = base(e, fit_at.map(|a| a[k]))?;
        let what = if k == 0 {
            "front spring"
        } else {
            "rear spring"
        };
        match pivots {
            None => e.scaled(factor),
            Some(p) => scaled_about(&e, factor, p[k]),
        }
        .map_err(|e| factor_error(s, what, factor, e))
    };
    let mut v = s.vehicle.clone();
    v.front.spring = spring(&s.vehicle.front.spring, stiffness[0], 0)?;
    v.rear.spring = spring(&s.vehicle.rear.spring, stiffness[1], 1)?;
    v.front.damper = damper(&s.vehicle.front.damper)
        .scaled(f.front_damping)
        .map_err(|e| factor_error(s, "front damper", f.front_damping, e))?;
    v.rear.damper = damper(&s.vehicle.rear.damper)
        .scaled(f.rear_damping)
        .map_err(|e| factor_error(s, "rear damper", f.rear_damping, e))?;
    Ok(v)
}

/// The static deflection of each axle (front, rear; m) of `model` at rest in static
/// equilibrium, road at t = 0: the mean of its two wheels' (equal when the vehicle rests
/// level across, e.g. on any road that is flat where it starts). `why` says in an error
/// what the equilibrium was needed for.
fn axle_rest_deflections(s: &Scenario, model: &Model, why: &str) -> Result<[f64; 2]> {
    let q = static_equilibrium(model).map_err(|message| Error::NoEquilibrium {
        file: s.source.clone(),
        message: format!("{why}: {message}"),
    })?;
    let d = model.record(0.0, &crate::model::rest_state(&q)).susp_defl;
    // Wheels 1 and 3 are the front axle's, 2 and 4 the rear's.
    Ok([0.5 * (d[0] + d[2]), 0.5 * (d[1] + d[3])])
}

/// The model scenario `s` simulates. With tyre enveloping the tracks the wheels follow are
/// computed here, once, over the distance the run covers; an envelope that cannot be
/// computed (a grid too large) is an input error naming `tire.enveloping`. With
/// `stiffness_scaling = "ride-height"` the springs are scaled about each axle's static
/// deflection at factor 1, found here from the static equilibrium of the model with
/// unscaled springs; with `model = "linear"` and `linear_fit = "ride-height"` the curves
/// are replaced by their tangents at the static state of the nonlinear model with unscaled
/// springs (no equilibrium is an [`Error::NoEquilibrium`]).
pub fn model_of(s: &Scenario) -> Result<Model> {
    let tracks = enveloped_tracks(s)?;
    let build = |vehicle: Vehicle| {
        let model = Model::new(
            vehicle,
            s.road.clone(),
            s.suspension.kinematics,
            s.run.speed(),
        );
        match &tracks {
            None => model,
            Some(t) => model.with_enveloped_road(t.clone()),
        }
    };
    let f = s.suspension.factors;
    let stiffness = [f.front_stiffness, f.rear_stiffness];
    let fit_at = match (s.suspension.model, s.suspension.linear_fit) {
        (SuspensionModel::Linear, LinearFit::RideHeight) => Some(axle_rest_deflections(
            s,
            &build(s.vehicle.clone()),
            "with the curves as tabulated (linear_fit = \"ride-height\" takes their \
                 tangents there)",
        )?),
        _ => None,
    };
    let vehicle = match s.suspension.stiffness_scaling {
        StiffnessScaling::FreeLength => adapted_vehicle(s, stiffness, None, fit_at)?,
        // At factor 1 both scalings are the curves themselves.
        StiffnessScaling::RideHeight if stiffness == [1.0, 1.0] => {
            adapted_vehicle(s, stiffness, None, fit_at)?
        }
        StiffnessScaling::RideHeight => {
            let unscaled = build(adapted_vehicle(s, [1.0, 1.0], None, fit_at)?);
            let pivots = axle_rest_deflections(
                s,
                &unscaled,
                "with the springs at factor 1 (ride-height scaling)",
            )?;
            adapted_vehicle(s, stiffness, Some(pivots), fit_at)?
        }
    };
    Ok(build(vehicle))
}

/// With tyre enveloping, the elevation each wheel follows (1 FL, 2 RL, 3 FR, 4 RR), over
/// the road distance the run covers; `None` for point contact.
fn enveloped_tracks(s: &Scenario) -> Result<Option<[crate::curve::Curve; 4]>> {
    if s.enveloping == Enveloping::None {
        return Ok(None);
    }
    let vehicle = &s.vehicle;
    // Both axles' wheels cover [-wheelbase, v T] of road distance; a metre of margin.
    let travelled = s.run.speed() * s.run.duration;
    let (from, to) = (-vehicle.wheelbase() - 1.0, travelled + 1.0);
    let invalid = |e: Error| Error::Invalid {
        file: s.source.clone(),
        key: "tire.enveloping".into(),
        message: e.to_string(),
    };
    let radius = |axle: &crate::model::Axle, key: &str| {
        axle.tire_radius.ok_or_else(|| Error::Invalid {
            file: s.source.clone(),
            key: key.into(),
            message: "missing: tyre enveloping needs the tyre radius in m".into(),
        })
    };
    let (rf, rr) = (
        radius(&vehicle.front, "vehicle.front.tire_radius")?,
        radius(&vehicle.rear, "vehicle.rear.tire_radius")?,
    );
    let mut tracks = Vec::with_capacity(4);
    // Wheel order 1 FL, 2 RL, 3 FR, 4 RR: (right track?, radius); one envelope per distinct
    // (track, radius).
    for (right, r) in [(false, rf), (false, rr), (true, rf), (true, rr)] {
        let done = tracks
            .iter()
            .find(|(rt, rad, _): &&(bool, f64, crate::curve::Curve)| *rt == right && *rad == r)
            .map(|t| t.2.clone());
        let curve = match done {
            Some(c) => c,
            // An interruption stays one (exit 130/143), not a bad input.
            None => envelope_track(&s.road, right, from, to, r).map_err(|e| {
                if e.signal().is_some() {
                    e
                } else {
                    invalid(e)
                }
            })?,
        };
        tracks.push((right, r, curve));
    }
    let mut it = tracks.into_iter().map(|t| t.2);
    Ok(Some(std::array::from_fn(|_| {
        it.next().expect("four wheels")
    })))
}

/// Half the span of the two-point table that stands for a linear spring scaled about a
/// deflection, m: far beyond any suspension travel, so that the spring is never evaluated
/// outside its table.
const AFFINE_HALF_SPAN: f64 = 1.0e3;

/// The tangent line of curve `c` at deflection `at` (m), `F(at) + k (d - at)` with `k` the
/// mean of the one-sided slopes there, as the two-point table of that line (see
/// [`AFFINE_HALF_SPAN`]): `linear_fit = "ride-height"`.
fn tangent_line(c: &crate::curve::Curve, at: f64) -> Result<Element> {
    let (f0, k) = (c.eval(at), c.mean_slope_at(at));
    let x = vec![at - AFFINE_HALF_SPAN, at + AFFINE_HALF_SPAN];
    let y = x.iter().map(|d| f0 + k * (d - at)).collect();
    Ok(Element::Table(crate::curve::Curve::new(
        "spring tangent at its static deflection",
        x,
        y,
    )?))
}

/// The spring `e` scaled by `factor` about deflection `pivot` (m):
/// F'(d) = F(pivot) + factor (F(d) - F(pivot)), so that F'(pivot) = F(pivot). For a table that
/// is its forces mapped y' = factor y + (1 - factor) F(pivot), exact for a piecewise-linear
/// curve and built once, so the run evaluates it as fast as any table; a linear rate becomes
/// the two-point table of the same straight line.
fn scaled_about(e: &Element, factor: f64, pivot: f64) -> Result<Element> {
    if factor == 1.0 {
        return Ok(e.clone());
    }
    let preload = (1.0 - factor) * e.force(pivot);
    let name = "spring scaled about its static deflection";
    let (x, y) = match e {
        Element::Table(c) => (
            c.x().to_vec(),
            c.y().iter().map(|y| factor * y + preload).collect(),
        ),
        Element::Linear(_) => {
            let x = vec![pivot - AFFINE_HALF_SPAN, pivot + AFFINE_HALF_SPAN];
            let y = x.iter().map(|d| factor * e.force(*d) + preload).collect();
            (x, y)
        }
    };
    Ok(Element::Table(crate::curve::Curve::new(name, x, y)?))
}
