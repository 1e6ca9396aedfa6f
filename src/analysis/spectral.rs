//! The spectral (frequency-domain) method: r.m.s. responses of the model linearised at its
//! static equilibrium to an ISO 8608 random road, from the road's PSD and the frequency
//! responses, without a time-domain run.
//!
//! With `H_L`, `H_R` a response's frequency responses to the left track (wheels 1 and 2) and
//! to the right track (wheels 3 and 4), each rear wheel seeing its track `wheelbase / speed`
//! later ([`frf::FrfInput::Track`]), the response's one-sided displacement PSD over road
//! spatial frequency `n` (cycles/m) is (e.g. Cebon, *Handbook of Vehicle-Road Interaction*,
//! 1999, Section 4.3; Dodds and Robson, J. Sound Vib. 31(2), 1973)
//!
//! `S(n) = Gd(n) [|H_L|^2 + |H_R|^2 + 2 rho(n) Re(H_L conj(H_R))]`, at `f = v n`,
//!
//! with `Gd(n)` the road's PSD (ISO 8608 Eq. (4)) and `rho(n)` the coherence of its tracks
//! ([`crate::roadgen::Iso8608::coherence_at`]): the generated right track is
//! `rho z_L + sqrt(1 - rho^2) z_independent`, so its cross-spectrum with the left is
//! `rho Gd`. A PSD in `n` integrates over `n`: the r.m.s. is `sqrt(integral S dn)` over the
//! road's band `[n_min, n_max]` (trapezoids on a log-spaced grid). The ISO 2631-1 weighted
//! r.m.s. of an acceleration multiplies `S` by `|W(f)|^2` of the axis's analog weighting
//! ([`analog_magnitude`]) before integrating; the axes of a point combine into `av` by
//! [`PointMetrics::from_axes`].
//!
//! `road.side` and `road.right_offset` apply as in the time domain: a track that does not see
//! the road contributes nothing, and a right track shifted by `d` m reaches its wheels `d / v`
//! later (a factor `exp(-i 2 pi f d / v)` on `H_R`).
//!
//! The method is that of the model linearised at rest: nonlinear curves count with their
//! slopes at the static equilibrium, and tyres that may leave the road (`contact =
//! "unilateral"`) are taken to stay on it.

use super::frf::{self, FrfInput, NOUT};
use super::linear::Matrices;
use super::statistical::{self, Spread};
use crate::comfort::{analog_magnitude, Axis, AxisMetrics, PointAxes, PointMetrics};
use crate::error::{Error, Result};
use crate::metrics::Warning;
use crate::model::{Model, Reference, Side, DOF, DOF_NAMES};
use crate::output::columns::{SUSP_DEFL, TIRE_LOAD};
use crate::roadgen::Iso8608;
use crate::scenario::{Scenario, SpectralLinearisation};
use nalgebra::Complex;
use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;
use std::f64::consts::PI;

/// Default number of points of the log-spaced grid over `[n_min, n_max]`.
pub const DEFAULT_POINTS: usize = 2000;

/// Header of the first two columns of `spectral_psd.csv`.
pub const PSD_CSV_AXES: [&str; 2] = ["n_cycles_per_m", "f_hz"];

/// Suffix of the name of a weighted acceleration's PSD column (`a_driver_z_weighted`).
pub const WEIGHTED_SUFFIX: &str = "_weighted";

/// One response quantity of the spectral method.
#[derive(Debug, Clone, PartialEq)]
pub struct Quantity {
    /// Name: the history column's (`x3`, `susp_defl1`, `tire_load2`) or `a_<point>_<axis>`.
    pub name: String,
    /// Unit of the quantity (its PSD is in unit^2 per cycle/m).
    pub unit: &'static str,
    /// For a point acceleration: the comfort point (index into `Spectral::points`) and axis.
    pub axis: Option<(usize, Axis)>,
}

/// The weighted r.m.s. of the axes of one comfort point.
#[derive(Debug, Clone, PartialEq)]
pub struct PointComfort {
    /// The point's name.
    pub name: String,
    /// Weighted r.m.s. `aw` per axis, in [`Axis::ALL`] order, m/s^2 or rad/s^2.
    pub aw: [f64; 5],
    /// `av` and the comfort reading, combined as ISO 2631-1 8.2 does.
    pub metrics: PointMetrics,
}

/// The result of the spectral method for one scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectral {
    /// Speed, m/s.
    pub speed: f64,
    /// The road's band, cycles/m.
    pub n_min: f64,
    /// The road's band, cycles/m.
    pub n_max: f64,
    /// The grid of spatial frequencies, cycles/m (log-spaced over `[n_min, n_max]`).
    pub n: Vec<f64>,
    /// The temporal frequencies `f = v n`, Hz.
    pub f_hz: Vec<f64>,
    /// The quantities, in output order: DOFs, suspension travel, tyre loads, then the five
    /// accelerations of each comfort point.
    pub quantities: Vec<Quantity>,
    /// `psd[k][j]`: one-sided PSD of quantity `k` at `n[j]`, unit^2 per cycle/m.
    pub psd: Vec<Vec<f64>>,
    /// `weighted_psd[k][j]`: the same PSD times `|W(f_j)|^2` of the axis's weighting, for the
    /// point accelerations (empty for the other quantities).
    pub weighted_psd: Vec<Vec<f64>>,
    /// Standard deviation of each quantity about its mean, `sqrt(integral psd dn)`.
    pub sd: Vec<f64>,
    /// r.m.s. of each quantity about its static value, `sqrt(sd^2 + (mean - static)^2)`: the
    /// standard deviation where the mean is the static value (tangent linearisation, the
    /// accelerations and the tyre loads always), and with the mean shift of the statistical
    /// linearisation where it is not. What a run's summary gives.
    pub rms: Vec<f64>,
    /// Weighted values per comfort point, in `comfort_points` order.
    pub comfort: Vec<PointComfort>,
    /// Tyre load at rest per wheel, N.
    pub static_load: [f64; 4],
    /// Dynamic load coefficient per wheel: r.m.s. of the load about its static value over the
    /// static load.
    pub dynamic_load_coefficient: [f64; 4],
    /// How the nonlinear elements were linearised.
    pub linearisation: SpectralLinearisation,
    /// Iterations of the statistical linearisation's fixed point (0: tangent, or a linear
    /// model).
    pub iterations: usize,
    /// The mean state the responses are taken about, DOF order (m, rad): the static
    /// equilibrium, or with statistical linearisation that of the equivalent model.
    pub mean: [f64; DOF],
    /// Mean suspension deflection per wheel, m (extension +).
    pub mean_deflection: [f64; 4],
    /// Each wheel's lift-off probability `P(tyre load < 0)` of the Gaussian tyre load.
    pub lift_off_probability: [f64; 4],
    /// What makes the linear responses doubtful (`spectral_lift_off`).
    pub warnings: Vec<Warning>,
}

/// The quantities of the spectral method for `points` (the comfort points' names), in output
/// order; the one list behind the JSON keys, the CSV header and the table.
pub fn quantities(points: &[String]) -> Vec<Quantity> {
    let mut q: Vec<Quantity> = DOF_NAMES
        .iter()
        .enumerate()
        .map(|(i, n)| Quantity {
            name: n.to_string(),
            unit: if i < 5 { "m" } else { "rad" },
            axis: None,
        })
        .collect();
    for (names, unit) in [(SUSP_DEFL.names, "m"), (TIRE_LOAD.names, "N")] {
        q.extend(names.iter().map(|n| Quantity {
            name: n.to_string(),
            unit,
            axis: None,
        }));
    }
    for (p, name) in points.iter().enumerate() {
        q.extend(Axis::ALL.into_iter().map(|a| Quantity {
            name: format!("a_{name}_{}", a.name()),
            unit: a.unit(),
            axis: Some((p, a)),
        }));
    }
    q
}

/// `integral y dn` by trapezoids over the grid `n`.
fn trapezoid(n: &[f64], y: &[f64]) -> f64 {
    n.windows(2)
        .zip(y.windows(2))
        .map(|(n, y)| 0.5 * (y[0] + y[1]) * (n[1] - n[0]))
        .sum()
}

/// The generated road of `scenario`, or the error saying it has none.
fn generated_road(scenario: &Scenario) -> Result<&Iso8608> {
    scenario
        .road_generator
        .as_ref()
        .ok_or_else(|| Error::SpectralRoad {
            file: scenario.source.clone(),
            road: scenario.road_label().to_string(),
        })
}

/// The spectral method for `scenario`, whose assembled model is `model` with static
/// equilibrium `equilibrium` (as a [`crate::Simulation`] holds them), on a grid of `points`
/// log-spaced spatial frequencies over its road's band (at least 2; fewer are taken as 2), the
/// nonlinear elements linearised as `scenario.spectral_linearisation` says.
/// Errors: the scenario's road is not `kind = "iso8608"`, or its speed is 0 (both input
/// errors), or the model does not linearise there, or its statistical linearisation does not
/// settle ([`Error::Linearisation`]).
pub fn spectral(
    scenario: &Scenario,
    model: &Model,
    equilibrium: &[f64; DOF],
    points: usize,
) -> Result<Spectral> {
    let road = generated_road(scenario)?;
    let delay = frf::road_delay(model).ok_or_else(|| Error::SpectralStandstill {
        file: scenario.source.clone(),
    })?;
    let grid = Grid::new(scenario, road, model.speed(), delay, points);
    let (mut s, iterations) = match scenario.spectral_linearisation {
        SpectralLinearisation::Tangent => {
            (solve(scenario, road, &grid, model, equilibrium, delay)?, 0)
        }
        SpectralLinearisation::Statistical => {
            let mut evaluate = |m: &Model, mean: &[f64; DOF]| spread(scenario, &grid, m, mean);
            let eq = statistical::fixed_point(&scenario.source, model, equilibrium, &mut evaluate)?;
            let mut s = solve(scenario, road, &grid, &eq.model, &eq.mean, delay)?;
            if eq.iterations > 0 {
                // The equivalent tyre's rates are scaled by its contact probability, and so is
                // the sigma of its load: the probability is the linear tyre's, from the fixed
                // point.
                s.lift_off_probability = eq.lift_off;
            }
            (s, eq.iterations)
        }
    };
    // The rms about the static state: the mean shift of the DOFs and the suspension
    // deflections counts (the tyre loads' mean is the static load, the accelerations' 0).
    let at_rest = Reference::at_rest(model, equilibrium).static_deflection;
    let statics = equilibrium.iter().chain(&at_rest);
    let means = s.mean.iter().chain(&s.mean_deflection);
    for (k, (m, st)) in means.zip(statics).enumerate() {
        s.rms[k] = s.sd[k].hypot(m - st);
    }
    s.linearisation = scenario.spectral_linearisation;
    s.iterations = iterations;
    s.warnings = lift_off_warnings(&s.lift_off_probability);
    Ok(s)
}

/// The `spectral_lift_off` warnings of wheels whose lift-off probability passes
/// [`statistical::LIFT_OFF_LIMIT`].
fn lift_off_warnings(p: &[f64; 4]) -> Vec<Warning> {
    use crate::metrics::warning::{WarningKind, WHEELS};
    (0..4)
        .filter(|&i| p[i] > statistical::LIFT_OFF_LIMIT)
        .map(|i| {
            Warning::new(
                WarningKind::SpectralLiftOff,
                format!(
                    "wheel {} ({}) leaves the road with probability {:.3} (Gaussian tyre load); \
                     above {} no linear method can be trusted: run the time domain",
                    i + 1,
                    WHEELS[i],
                    p[i],
                    statistical::LIFT_OFF_LIMIT
                ),
            )
            .at_corner(i)
            .value(p[i], statistical::LIFT_OFF_LIMIT)
        })
        .collect()
}

/// The frequency grid of a spectral solution, with everything on it that depends on the road,
/// the speed and the seats but not on the vehicle's linearisation: computed once for the
/// solutions of a statistical linearisation's iterations.
struct Grid {
    /// Spatial frequencies, cycles/m.
    n: Vec<f64>,
    /// Temporal frequencies, Hz.
    f_hz: Vec<f64>,
    /// The road's PSD `Gd(n)`, m^3.
    gd: Vec<f64>,
    /// The coherence of its tracks at the vehicle's track width.
    rho: Vec<f64>,
    /// The right track's lag behind the left (`road.right_offset`), `exp(-i w d / v)`.
    shift: Vec<Complex<f64>>,
    /// The rear wheels' input relative to the front ones', `exp(-i w delay)`.
    rear: Vec<Complex<f64>>,
    /// The tracks that see the road (left, right).
    on: (f64, f64),
    /// Trapezoid weights: `integral y dn = sum weight_j y_j`.
    weight: Vec<f64>,
    /// `|W(f)|^2` of each axis's weighting, [`Axis::ALL`] order.
    weighting: [Vec<f64>; 5],
}

impl Grid {
    fn new(scenario: &Scenario, road: &Iso8608, speed: f64, delay: f64, points: usize) -> Grid {
        let n = frf::log_frequencies(road.n_min, road.n_max, points.max(2));
        let f_hz: Vec<f64> = n.iter().map(|n| speed * n).collect();
        let right_lag = scenario.road.right_offset / speed;
        let track = scenario.vehicle.track;
        let on = |b: bool| if b { 1.0 } else { 0.0 };
        let (left_on, right_on) = match scenario.road.side {
            Side::Both => (true, true),
            Side::Left => (true, false),
            Side::Right => (false, true),
        };
        let last = n.len() - 1;
        let weight = (0..=last)
            .map(|j| 0.5 * (n[j.min(last - 1) + 1] - n[j.max(1) - 1]))
            .collect();
        Grid {
            gd: n.iter().map(|&n| road.gd(n)).collect(),
            rho: n.iter().map(|&n| road.coherence_at(n, track)).collect(),
            shift: f_hz
                .iter()
                .map(|f| Complex::from_polar(1.0, -2.0 * PI * f * right_lag))
                .collect(),
            rear: f_hz
                .iter()
                .map(|f| Complex::from_polar(1.0, -(2.0 * PI * f) * delay))
                .collect(),
            on: (on(left_on), on(right_on)),
            weight,
            weighting: Axis::ALL.map(|axis| {
                f_hz.iter()
                    .map(|&f| analog_magnitude(axis.weighting(), f).powi(2))
                    .collect()
            }),
            n,
            f_hz,
        }
    }

    /// The one-sided PSD at point `j` of a response whose amplitudes to the left and the right
    /// track alone are `hl` and `hr`.
    #[inline]
    fn psd(&self, j: usize, hl: Complex<f64>, hr: Complex<f64>) -> f64 {
        let (a, b) = (hl * self.on.0, hr * self.shift[j] * self.on.1);
        // Non-negative in exact arithmetic ((1 - rho)(|a|^2 + |b|^2) at least); rounding
        // can leave a response that cancels by symmetry a hair below 0.
        (self.gd[j] * (a.norm_sqr() + b.norm_sqr() + 2.0 * self.rho[j] * (a * b.conj()).re))
            .max(0.0)
    }
}

/// The linearised model of `model` at rest at `mean`, or [`Error::Linearisation`].
fn matrices(scenario: &Scenario, model: &Model, mean: &[f64; DOF]) -> Result<Matrices> {
    Matrices::at(model, mean).map_err(|message| Error::Linearisation {
        file: scenario.source.clone(),
        message,
    })
}

/// The element motion of `model` at rest at `mean` on `grid`, as a statistical linearisation's
/// iteration needs it and nothing more: per corner the sigma of the suspension deflection, of
/// its rate (`integral S_d (2 pi f)^2 dn`) and of the tyre load. One complex LU per frequency
/// serves both tracks.
fn spread(scenario: &Scenario, grid: &Grid, model: &Model, mean: &[f64; DOF]) -> Result<Spread> {
    let Matrices { m, k, c } = matrices(scenario, model, mean)?;
    let tyres = model.tyres();
    let corners = model.corners();
    let zero = Complex::new(0.0, 0.0);
    let (mut var_d, mut var_v, mut var_l) = ([0.0; 4], [0.0; 4], [0.0; 4]);
    for j in 0..grid.n.len() {
        if j % 4096 == 0 {
            crate::interrupt::check()?;
        }
        let w = 2.0 * PI * grid.f_hz[j];
        let dyn_k: [[Complex<f64>; DOF]; DOF] = std::array::from_fn(|r| {
            std::array::from_fn(|s| {
                Complex::new(
                    k[(r, s)] - if r == s { w * w * m[r] } else { 0.0 },
                    w * c[(r, s)],
                )
            })
        });
        let tyre: [Complex<f64>; 4] =
            std::array::from_fn(|i| Complex::new(tyres[i].stiffness, w * tyres[i].damping));
        let rear = grid.rear[j];
        let one = Complex::new(1.0, 0.0);
        // Wheel order 1 FL, 2 RL, 3 FR, 4 RR: the left track's inputs, then the right's.
        let z = [[one, rear, zero, zero], [zero, zero, one, rear]];
        let rhs = z.map(|z| std::array::from_fn(|i| if i < 4 { tyre[i] * z[i] } else { zero }));
        let q = frf::solve_dof(&dyn_k, &rhs).unwrap_or([[zero; DOF]; 2]);
        for i in 0..4 {
            let defl = q.map(|q| corners[i].linear(&q) - q[i]);
            let s_d = grid.psd(j, defl[0], defl[1]);
            let load = [0, 1].map(|t| -(tyre[i] * (q[t][i] - z[t][i])));
            let s_l = grid.psd(j, load[0], load[1]);
            var_d[i] += grid.weight[j] * s_d;
            var_v[i] += grid.weight[j] * w * w * s_d;
            var_l[i] += grid.weight[j] * s_l;
        }
    }
    Ok(statistical::spread_of(
        model,
        mean,
        var_d.map(f64::sqrt),
        var_v.map(f64::sqrt),
        var_l.map(f64::sqrt),
    ))
}

/// One spectral solution of `model` linearised at rest at `mean` (its tangents there), on
/// `grid` ([`Error::Linearisation`] when it does not linearise there).
fn solve(
    scenario: &Scenario,
    road: &Iso8608,
    grid: &Grid,
    model: &Model,
    mean: &[f64; DOF],
    delay: f64,
) -> Result<Spectral> {
    let v = model.speed();
    let (n, f_hz) = (&grid.n, &grid.f_hz);
    let lin = matrices(scenario, model, mean)?;
    let left = frf::response_of(
        model,
        &lin,
        FrfInput::Track {
            right: false,
            delay,
        },
        [0.0, 0.0],
        f_hz,
    );
    let right = frf::response_of(
        model,
        &lin,
        FrfInput::Track { right: true, delay },
        [0.0, 0.0],
        f_hz,
    );
    let seats: Vec<[f64; 3]> = scenario
        .comfort_points
        .iter()
        .map(|p| [p.x, p.y, p.z])
        .collect();
    let names: Vec<String> = scenario
        .comfort_points
        .iter()
        .map(|p| p.name.clone())
        .collect();
    let quantities = quantities(&names);
    let nq = quantities.len();
    let mut psd = vec![Vec::with_capacity(n.len()); nq];
    let mut weighted_psd: Vec<Vec<f64>> = quantities
        .iter()
        .map(|q| Vec::with_capacity(if q.axis.is_some() { n.len() } else { 0 }))
        .collect();
    let slots: Vec<Option<usize>> = quantities
        .iter()
        .map(|q| {
            q.axis
                .and_then(|(_, axis)| Axis::ALL.iter().position(|a| *a == axis))
        })
        .collect();
    let mut hl = vec![Complex::new(0.0, 0.0); nq];
    let mut hr = vec![Complex::new(0.0, 0.0); nq];
    for j in 0..n.len() {
        if j % 4096 == 0 {
            // A million frequencies take seconds: a signal stops them (see crate::interrupt).
            crate::interrupt::check()?;
        }
        let w = 2.0 * PI * f_hz[j];
        outputs(&left[j], w, &seats, &mut hl);
        outputs(&right[j], w, &seats, &mut hr);
        for k in 0..nq {
            let s = grid.psd(j, hl[k], hr[k]);
            psd[k].push(s);
            if let Some(slot) = slots[k] {
                weighted_psd[k].push(s * grid.weighting[slot][j]);
            }
        }
    }
    let sd: Vec<f64> = psd.iter().map(|s| trapezoid(n, s).sqrt()).collect();
    let rms = sd.clone();
    let mut comfort: Vec<PointComfort> = names
        .iter()
        .map(|name| PointComfort {
            name: name.clone(),
            aw: [0.0; 5],
            metrics: PointMetrics::from_axes(&PointAxes::default()),
        })
        .collect();
    for (k, q) in quantities.iter().enumerate() {
        if let Some((p, axis)) = q.axis {
            let slot = Axis::ALL.iter().position(|a| *a == axis).unwrap_or(0);
            comfort[p].aw[slot] = trapezoid(n, &weighted_psd[k]).sqrt();
        }
    }
    for c in &mut comfort {
        let mut axes = PointAxes::default();
        for (axis, aw) in Axis::ALL.into_iter().zip(c.aw) {
            axes.set(axis, only_aw(aw));
        }
        c.metrics = PointMetrics::from_axes(&axes);
    }
    let rest = Reference::at_rest(model, mean);
    let static_load = rest.static_load;
    let load = |i: usize| {
        quantities
            .iter()
            .position(|q| q.name == TIRE_LOAD.names[i])
            .map_or(0.0, |k| rms[k])
    };
    let dynamic_load_coefficient = std::array::from_fn(|i| load(i) / static_load[i]);
    let lift_off_probability =
        std::array::from_fn(|i| statistical::lift_off_probability(static_load[i], load(i)));
    Ok(Spectral {
        speed: v,
        n_min: road.n_min,
        n_max: road.n_max,
        n: n.clone(),
        f_hz: f_hz.clone(),
        quantities,
        psd,
        weighted_psd,
        sd,
        rms,
        comfort,
        static_load,
        dynamic_load_coefficient,
        linearisation: SpectralLinearisation::Tangent,
        iterations: 0,
        mean: *mean,
        mean_deflection: rest.static_deflection,
        lift_off_probability,
        warnings: Vec::new(),
    })
}

/// The metrics of an axis known only by its weighted r.m.s. (what
/// [`PointMetrics::from_axes`] combines); the time-domain metrics (VDV, MTVV, crest factor,
/// peak) have no spectral counterpart here and are left at 0.
fn only_aw(aw: f64) -> AxisMetrics {
    AxisMetrics {
        aw,
        vdv: 0.0,
        mtvv: 0.0,
        crest: 0.0,
        peak: 0.0,
        duration_s: 0.0,
    }
}

/// The complex responses of every quantity of [`quantities`] from one frequency's FRF outputs
/// `r` at angular frequency `w` (rad/s), for seat points `seats`, into `out`.
fn outputs(r: &[Complex<f64>; NOUT], w: f64, seats: &[[f64; 3]], out: &mut [Complex<f64>]) {
    out[..DOF].copy_from_slice(&r[..DOF]);
    out[DOF..DOF + 4].copy_from_slice(&r[DOF..DOF + 4]);
    // The tyre load is -tire_force (compression +).
    for i in 0..4 {
        out[DOF + 4 + i] = -r[DOF + 4 + i];
    }
    // q'' = -w^2 q for a harmonic response.
    let qdd: [Complex<f64>; DOF] = std::array::from_fn(|i| r[i] * (-w * w));
    let mut k = DOF + 8;
    for seat in seats {
        for a in frf::point_accelerations(&qdd, *seat) {
            out[k] = a;
            k += 1;
        }
    }
}

/// `spectral_psd.csv`: `n_cycles_per_m`, `f_hz`, then the PSD of every quantity (unit^2 per
/// cycle/m), then the weighted PSD of every point acceleration (`<name>_weighted`).
pub fn to_csv(s: &Spectral) -> String {
    let mut csv = PSD_CSV_AXES.join(",");
    for q in &s.quantities {
        csv.push(',');
        csv.push_str(&q.name);
    }
    for q in s.quantities.iter().filter(|q| q.axis.is_some()) {
        csv.push(',');
        csv.push_str(&q.name);
        csv.push_str(WEIGHTED_SUFFIX);
    }
    csv.push('\n');
    let mut fmt = crate::numtext::Shortest::new();
    for j in 0..s.n.len() {
        csv += fmt.format(s.n[j]);
        csv.push(',');
        csv += fmt.format(s.f_hz[j]);
        for p in &s.psd {
            csv.push(',');
            csv += fmt.format(p[j]);
        }
        for p in s.weighted_psd.iter().filter(|p| !p.is_empty()) {
            csv.push(',');
            csv += fmt.format(p[j]);
        }
        csv.push('\n');
    }
    csv
}

/// A map serialised in the order of its entries.
struct Ordered<'a, V>(&'a [(String, V)]);

impl<V: Serialize> Serialize for Ordered<'_, V> {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in self.0 {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

/// The weighted values of one point in `spectral.json`.
#[derive(Serialize)]
struct ComfortEntry<'a> {
    x: f64,
    y: f64,
    z: f64,
    roll: f64,
    pitch: f64,
    av: f64,
    label: &'a str,
}

/// `spectral.json`.
#[derive(Serialize)]
struct Report<'a> {
    scenario: &'a str,
    speed_kmh: f64,
    n_min_cycles_per_m: f64,
    n_max_cycles_per_m: f64,
    points: usize,
    linearisation: &'static str,
    iterations: usize,
    tolerance: f64,
    rms: Ordered<'a, f64>,
    sd: Ordered<'a, f64>,
    mean: Ordered<'a, f64>,
    comfort: Ordered<'a, ComfortEntry<'a>>,
    static_load_n: Ordered<'a, f64>,
    dynamic_load_coefficient: Ordered<'a, f64>,
    lift_off_probability: Ordered<'a, f64>,
    warnings: &'a [Warning],
}

/// `spectral.json` of `s` for scenario `name`: the speed, the band, the grid size, the
/// linearisation with its iterations and tolerance, `rms.<quantity>` (about the static
/// state), `sd.<quantity>` (about the mean), `mean.<quantity>` (the
/// mean state: DOFs, suspension deflections, tyre loads), `comfort.<point>.{x, y, z, roll,
/// pitch, av, label}`, `static_load_n.<1..4>`, `dynamic_load_coefficient.<1..4>`,
/// `lift_off_probability.<1..4>` and `warnings`.
pub fn to_json(name: &str, s: &Spectral) -> serde_json::Result<String> {
    let rms: Vec<(String, f64)> = s
        .quantities
        .iter()
        .zip(&s.rms)
        .map(|(q, r)| (q.name.clone(), *r))
        .collect();
    let sd: Vec<(String, f64)> = s
        .quantities
        .iter()
        .zip(&s.sd)
        .map(|(q, r)| (q.name.clone(), *r))
        .collect();
    let comfort: Vec<(String, ComfortEntry)> = s
        .comfort
        .iter()
        .map(|c| {
            let [x, y, z, roll, pitch] = c.aw;
            let entry = ComfortEntry {
                x,
                y,
                z,
                roll,
                pitch,
                av: c.metrics.av,
                label: c.metrics.label.as_str(),
            };
            (c.name.clone(), entry)
        })
        .collect();
    let wheels = |v: &[f64; 4]| -> Vec<(String, f64)> {
        v.iter()
            .enumerate()
            .map(|(i, x)| ((i + 1).to_string(), *x))
            .collect()
    };
    let (loads, dlc) = (wheels(&s.static_load), wheels(&s.dynamic_load_coefficient));
    let lift_off = wheels(&s.lift_off_probability);
    let mean_values = s
        .mean
        .iter()
        .chain(&s.mean_deflection)
        .chain(&s.static_load);
    let mean: Vec<(String, f64)> = s
        .quantities
        .iter()
        .zip(mean_values)
        .map(|(q, m)| (q.name.clone(), *m))
        .collect();
    let report = Report {
        scenario: name,
        speed_kmh: s.speed * 3.6,
        n_min_cycles_per_m: s.n_min,
        n_max_cycles_per_m: s.n_max,
        points: s.n.len(),
        linearisation: s.linearisation.name(),
        iterations: s.iterations,
        tolerance: statistical::TOLERANCE,
        rms: Ordered(&rms),
        sd: Ordered(&sd),
        mean: Ordered(&mean),
        comfort: Ordered(&comfort),
        static_load_n: Ordered(&loads),
        dynamic_load_coefficient: Ordered(&dlc),
        lift_off_probability: Ordered(&lift_off),
        warnings: &s.warnings,
    };
    Ok(serde_json::to_string_pretty(&report)? + "\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trapezoid_integrates_lines_exactly() {
        let n = frf::log_frequencies(0.1, 10.0, 50);
        let y: Vec<f64> = n.iter().map(|x| 3.0 * x + 1.0).collect();
        let want = 1.5 * (100.0 - 0.01) + 9.9;
        assert!((trapezoid(&n, &y) - want).abs() < 1e-12 * want);
    }

    #[test]
    fn quantity_names_follow_the_history_and_the_points() {
        let q = quantities(&["driver".to_string()]);
        let names: Vec<&str> = q.iter().map(|q| q.name.as_str()).collect();
        assert_eq!(names[0], "x1");
        assert_eq!(names[6], "theta2");
        assert_eq!(names[7], "susp_defl1");
        assert_eq!(names[14], "tire_load4");
        assert_eq!(
            &names[15..],
            &[
                "a_driver_x",
                "a_driver_y",
                "a_driver_z",
                "a_driver_roll",
                "a_driver_pitch"
            ]
        );
        assert_eq!(q[17].axis, Some((0, Axis::Z)));
        assert_eq!(q[5].unit, "rad");
        assert_eq!(q[18].unit, "rad/s^2");
    }
}
