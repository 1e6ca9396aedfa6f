//! Physical plausibility of a prepared scenario: a static equilibrium that no vehicle could
//! rest in is refused ([`check_rest`], an input error naming the key most likely at fault and
//! its unit), and what runs but looks wrong for a road vehicle is warned about
//! ([`implausible`], kind [`WarningKind::Implausible`]). The limits are one table of constants
//! here; docs/scenarios.md gives them with their reasons.

use super::Simulation;
use crate::analysis::modes::{modes, Mode};
use crate::analysis::Linearisation;
use crate::curve::Element;
use crate::error::{Error, Result};
use crate::metrics::warning::{axle, wheel, Warning, WarningKind};
use crate::model::{Model, DOF};
use std::path::Path;

/// Largest static pitch or roll, rad (11.5 degrees): the small-angle kinematics of paper
/// Eq. (2) stand for a few degrees; a vehicle at rest on level ground pitches and rolls far
/// less.
pub const MAX_STATIC_ANGLE: f64 = 0.2;
/// Largest static tyre compression as a share of the tyre radius: a tyre compressed by half
/// its radius rests on its rim.
pub const MAX_TYRE_DEFLECTION_PER_RADIUS: f64 = 0.5;
/// Largest static tyre compression where no `tire_radius` is given, m: half of a 0.30 m
/// radius, about the smallest road tyre's.
pub const MAX_TYRE_DEFLECTION: f64 = 0.15;
/// Usual natural frequencies of a road vehicle's body modes (bounce, pitch, roll), Hz: from
/// about 1 Hz for cars and laden trucks to 3 or 4 Hz for unladen trucks with steel springs.
pub const BODY_FREQUENCY_HZ: (f64, f64) = (0.5, 4.0);
/// Usual natural frequencies of wheel hop, Hz: about 10 Hz for cars to 30 Hz for stiff truck
/// tyres carrying light axles.
pub const HOP_FREQUENCY_HZ: (f64, f64) = (3.0, 60.0);
/// Usual damping ratios of the body modes: about 0.2 to 0.4 for passenger cars, rarely below
/// 0.1 even with worn dampers; overdamped far beyond 1.
pub const BODY_DAMPING_RATIO: (f64, f64) = (0.05, 1.5);
/// Fewest history rows before a warning: fewer than 100 samples of a run cannot show its
/// motion (nor a figure of it).
pub const MIN_HISTORY_ROWS: u64 = 100;

fn invalid(file: &Path, key: String, message: String) -> Error {
    Error::Invalid {
        file: file.to_path_buf(),
        key,
        message,
    }
}

/// A spring as its key's value reads: `is 88.35 N/m` or `(a table, equivalent rate 88350.0
/// N/m)`.
fn spring_value(e: &Element) -> String {
    match e {
        Element::Linear(k) => format!("is {k} N/m"),
        Element::Table(c) => format!("(a table, equivalent rate {:.1} N/m)", c.equivalent_rate()),
    }
}

/// The first of `items` with the largest `key` (the lowest wheel number among equals, which
/// the two wheels of an axle always are on a level road).
fn first_max(items: impl Iterator<Item = usize>, key: impl Fn(usize) -> f64) -> Option<usize> {
    items.fold(None, |best, i| match best {
        Some(b) if key(i) <= key(b) => Some(b),
        _ => Some(i),
    })
}

/// The road under the wheels at t = 0 when it is not level there: the wheel with the largest
/// elevation and that elevation.
fn uneven_start(z: &[f64; 4]) -> Option<(usize, f64)> {
    let i = first_max(0..4, |i| z[i].abs())?;
    (z[i] != 0.0).then_some((i, z[i]))
}

/// The likely cause of an unlevel rest when the road is level: the spring with the largest
/// static compression, its key and a sentence on its units.
fn softest_spring(model: &Model, deflection: &[f64; 4]) -> (String, String) {
    let i = first_max(0..4, |i| deflection[i].abs()).unwrap_or(0);
    let s = &model.suspensions()[i];
    let key = format!("vehicle.{}.spring", axle(i));
    let sentence = format!(
        "{} {}, and at rest it is deflected {:.3} m at {} (the front springs {:.3} m, the rear \
         {:.3} m): spring rates are in N/m and table forces in N, was it given in kN/m or kN?",
        key,
        spring_value(&s.spring),
        deflection[i],
        wheel(i),
        deflection[0],
        deflection[1]
    );
    (key, sentence)
}

/// An error unless the vehicle's static equilibrium `q` (road at t = 0) is one a vehicle can
/// rest in: every tyre compressed less than half its radius ([`MAX_TYRE_DEFLECTION_PER_RADIUS`],
/// or [`MAX_TYRE_DEFLECTION`] without a radius), every tyre carrying load (unless gravity is 0,
/// where nothing carries any), pitch and roll within [`MAX_STATIC_ANGLE`]. The error names the
/// key most likely at fault and its unit; `file` is the scenario's.
pub fn check_rest(model: &Model, q: &[f64; DOF], file: &Path) -> Result<()> {
    let rec = model.record(0.0, &crate::model::rest_state(q));
    let v = model.vehicle();
    // Tyres compressed onto their rims: the worst one.
    let compression: [f64; 4] = rec.tire_defl.map(|d| -d);
    let limit_of = |i: usize| {
        let radius = if axle(i) == "front" {
            v.front.tire_radius
        } else {
            v.rear.tire_radius
        };
        match radius {
            Some(r) => (
                MAX_TYRE_DEFLECTION_PER_RADIUS * r,
                format!("half of `vehicle.{}.tire_radius` = {r} m", axle(i)),
            ),
            None => (
                MAX_TYRE_DEFLECTION,
                format!("the {MAX_TYRE_DEFLECTION} m allowed where no `tire_radius` is given"),
            ),
        }
    };
    let share = |i: usize| compression[i] / limit_of(i).0;
    let worst = first_max((0..4).filter(|&i| share(i) > 1.0), share);
    if let Some(i) = worst {
        let (limit, why) = limit_of(i);
        let a = if axle(i) == "front" {
            &v.front
        } else {
            &v.rear
        };
        return Err(invalid(
            file,
            format!("vehicle.{}.tire_stiffness", axle(i)),
            format!(
                "is {} N/m: at rest the tyre of {} carries {:.1} N and is compressed {:.3} m, \
                 more than {limit} m ({why}), so the static equilibrium is not physical; tyre \
                 stiffness is in N/m (road tyres have 1e5 to 3e6 N/m): was it given in kN/m? \
                 (Or the load is too large: `vehicle.sprung_mass` is in kg.)",
                a.tire_stiffness,
                wheel(i),
                -rec.tire_force[i],
                compression[i]
            ),
        ));
    }
    // A tyre without load at rest: the wheel hangs in the air (or, bilateral, is pulled down).
    if v.gravity > 0.0 {
        if let Some(i) = (0..4).find(|&i| -rec.tire_force[i] <= 0.0) {
            // A wheel in the air carries exactly nothing: print 0.0, not -0.0.
            let load = -rec.tire_force[i] + 0.0;
            let state = format!(
                "at rest the tyre of {} carries no load ({load:.1} N): the wheel is lifted off \
                 the road, which is no state of rest on it",
                wheel(i)
            );
            let (key, cause) = match uneven_start(&rec.z) {
                Some((j, z)) => (
                    "road.start".to_string(),
                    format!(
                        "the road is not level under the wheels at t = 0 ({} at {z} m): start \
                         the road feature ahead of the front wheels (`road.start` > 0 m)",
                        wheel(j)
                    ),
                ),
                None => {
                    let key = format!("vehicle.{}.spring", axle(i));
                    let cause = format!(
                        "the suspension holds the wheel up at rest: are `{key}` and the stops in \
                         N (tension +), and `vehicle.cg_to_front` and `vehicle.cg_to_rear` in m \
                         as meant?"
                    );
                    (key, cause)
                }
            };
            return Err(invalid(file, key, format!("{state}; {cause}")));
        }
    }
    // A body that rests pitched or rolled by more than small angles.
    for (dof, what) in [(5, "pitches"), (6, "rolls")] {
        let angle = q[dof];
        if angle.abs() <= MAX_STATIC_ANGLE {
            continue;
        }
        let state = format!(
            "the static equilibrium {what} the body by {angle:.3} rad ({:.1} degrees), beyond \
             the {MAX_STATIC_ANGLE} rad a vehicle at rest can mean (and the small-angle \
             kinematics stand for)",
            angle.to_degrees()
        );
        let (key, cause) = match uneven_start(&rec.z) {
            Some((j, z)) => (
                "road.start".to_string(),
                format!(
                    "the road is not level under the wheels at t = 0 ({} at {z} m): start the \
                     road feature ahead of the front wheels (`road.start` > 0 m)",
                    wheel(j)
                ),
            ),
            None => softest_spring(model, &rec.susp_defl),
        };
        return Err(invalid(file, key, format!("{state}; {cause}")));
    }
    Ok(())
}

/// The warnings of kind [`WarningKind::Implausible`]: a body mode (bounce, pitch, roll) with a
/// natural frequency outside [`BODY_FREQUENCY_HZ`] or a damping ratio outside
/// [`BODY_DAMPING_RATIO`], a wheel-hop mode outside [`HOP_FREQUENCY_HZ`], a history of fewer
/// than [`MIN_HISTORY_ROWS`] rows. Each names the value and the range.
pub fn implausible(sim: &Simulation) -> Vec<Warning> {
    let mut out = Vec::new();
    // `prepare` has linearised the model at this state already: this cannot fail then.
    if let Ok(lin) = Linearisation::at(&sim.model, &sim.equilibrium) {
        for m in modes(&lin) {
            out.extend(mode_warnings(&m));
        }
    }
    let run = &sim.scenario.run;
    let rows = sim.output_grid().count;
    if rows < MIN_HISTORY_ROWS {
        out.push(
            Warning::new(
                WarningKind::Implausible,
                format!(
                    "run.output_step = {} s over run.duration = {} s gives {rows} history rows, \
                     fewer than the {MIN_HISTORY_ROWS} that show a run's motion: give a \
                     run.output_step of at most {:.3e} s",
                    run.output_step,
                    run.duration,
                    run.duration / (MIN_HISTORY_ROWS - 1) as f64
                ),
            )
            .element("history rows")
            .value(rows as f64, MIN_HISTORY_ROWS as f64),
        );
    }
    out
}

/// The value's bound that `v` is beyond in `range`, if any.
fn beyond(v: f64, (lo, hi): (f64, f64)) -> Option<f64> {
    if v < lo {
        Some(lo)
    } else if v > hi {
        Some(hi)
    } else {
        None
    }
}

/// The warnings of one mode: its frequency against its class's range, and for a body mode its
/// damping ratio.
fn mode_warnings(m: &Mode) -> Vec<Warning> {
    let body = matches!(m.name.as_str(), "bounce" | "pitch" | "roll");
    let (range, class, check) = if body {
        (
            BODY_FREQUENCY_HZ,
            "a road vehicle's body modes",
            "the sprung mass and inertias (kg, kg m^2), the spring rates (N/m) and the axle \
             distances (m)",
        )
    } else {
        (
            HOP_FREQUENCY_HZ,
            "wheel hop",
            "the unsprung masses (kg) and the tyre and spring rates (N/m)",
        )
    };
    let mut out = Vec::new();
    let f = m.natural_frequency_hz;
    if let Some(limit) = beyond(f, range) {
        out.push(
            Warning::new(
                WarningKind::Implausible,
                format!(
                    "the {} mode's natural frequency is {f:.3} Hz, outside the {} to {} Hz of \
                     {class}: check {check}",
                    m.name, range.0, range.1
                ),
            )
            .element(format!("{} frequency", m.name))
            .value(f, limit),
        );
    }
    let zeta = m.damping_ratio;
    if body {
        if let Some(limit) = beyond(zeta, BODY_DAMPING_RATIO) {
            out.push(
                Warning::new(
                    WarningKind::Implausible,
                    format!(
                        "the {} mode's damping ratio is {zeta:.3}, outside the {} to {} of a \
                         road vehicle's body modes: check the damper rates (N s/m) against the \
                         spring rates (N/m) and the masses (kg)",
                        m.name, BODY_DAMPING_RATIO.0, BODY_DAMPING_RATIO.1
                    ),
                )
                .element(format!("{} damping ratio", m.name))
                .value(zeta, limit),
            );
        }
    }
    out
}
