//! Tyre enveloping by a rolling circle: the path of the lowest point of a rigid circle of radius
//! `R` rolling on a wheel track of elevation `h`,
//!
//! ```text
//! h_e(s) = max over |xi - s| <= R of [ h(xi) + sqrt(R^2 - (xi - s)^2) ] - R,
//! ```
//!
//! which bridges grooves narrower than the tyre instead of dropping into them (point contact).
//! It is computed once, before a run, on a uniform grid and interpolated linearly afterwards.
//!
//! # Algorithm
//!
//! Write `g_s(xi) = h(xi) + k(xi - s)` with the circle's drop `k(d) = sqrt(R^2 - d^2) - R`
//! (`<= 0`, exactly 0 at `d = 0`, so `h_e >= h` holds exactly and a flat road gives exactly 0).
//!
//! 1. Grid: `n = ceil((to - from) / dx_max)` intervals with `dx_max = min(1 mm, R / 200)`,
//!    `s_j = from + j dx`, and `M = floor(R / dx)` cells of window on each side.
//! 2. `h` is sampled once on the extended grid `from + k dx`, `k = -M ..= n + M`, and `k(m dx)`
//!    is tabulated once for `m = -M ..= M`. The grid candidates of `s_j` are then
//!    `h[j + m] + k[m]`: an add and a compare each, no square root, a loop the compiler
//!    vectorises.
//! 3. Breakpoints of `h` (kinks, steps, ends of features, profile samples: `h` is smooth between
//!    them) inside the window are candidates too, with their exact `k(b - s)`. At a breakpoint the
//!    elevation is taken as the largest of `h(b)` and `h` a few ulps either side, so the corner of
//!    a step is found whichever side `h(b)` itself belongs to.
//! 4. Refinement: the discrete maximum misses the continuous one by at most
//!    `tau = dx^2 / 8 * max(-g'')`, bounded with `4 / R` for the circle (contact angles up to
//!    about 50 degrees) plus the largest second difference of the sampled `h` away from
//!    breakpoints. Every discrete local maximum within `tau` of the best (at most
//!    [`MAX_SEEDS`]) is refined on the smooth pieces next to it with Brent's parabolic/golden
//!    search to `1e-8 m` in `xi`, which puts `g` within far less than `1e-9 m` of its maximum
//!    on a smooth piece. A breakpoint candidate is refined on both sides (the maximum may lie
//!    just beside a smooth edge); a grid candidate within the bracket formed by its neighbours.
//!
//! Every value compared is `g_s` evaluated at a point of the window, so `h_e` never exceeds the
//! true maximum; it falls short of it only by Brent's tolerance, or where two separate local
//! maxima of `g_s` tie within `tau` and more than [`MAX_SEEDS`] of them do.
//!
//! # Cost
//!
//! With `N = n + 1` grid points and `W = 2 M + 1` window cells: `N + 2 M` evaluations of `h`,
//! about `2 N W` additions and comparisons (one pass for the maximum, one for the seeds), one
//! square root per breakpoint inside each window, and about 5 to 20 evaluations of `h` per seed
//! for the refinement. Memory: the samples, the output curve and nothing per window. A 1 km
//! track at `R = 0.4 m` is `N = 1e6`, `W = 801`.

use super::Road;
use crate::curve::Curve;
use crate::error::{Error, Result};
use std::cell::Cell;

/// Largest grid spacing (m), whatever the radius.
pub const MAX_SPACING: f64 = 1e-3;
/// The grid spacing is at most `radius / SPACING_DIVISOR`.
pub const SPACING_DIVISOR: f64 = 200.0;
/// Most grid points an envelope may have (a 20 km track at 1 mm): more is refused rather than
/// risking an allocation the machine cannot hold.
pub const MAX_GRID_POINTS: usize = 20_000_000;
/// Most local maxima of one window refined.
pub const MAX_SEEDS: usize = 8;
/// Brent's absolute tolerance on the contact abscissa (m). At a smooth maximum the elevation
/// error is about `|g''| tol^2 / 2`, far below 1e-9 m.
const TOL_XI: f64 = 1e-8;
/// Iteration cap of one Brent search (each iteration at least shrinks the bracket by the golden
/// ratio every other step, so 100 is never reached on a bracket of a few millimetres).
const MAX_BRENT_ITERATIONS: usize = 100;
/// Name given to the curve in errors.
const SOURCE: &str = "rolling-circle envelope";

fn invalid(message: String) -> Error {
    Error::Table {
        source_name: SOURCE.to_string(),
        row: None,
        message,
    }
}

/// The circle's drop `sqrt(R^2 - d^2) - R` below its lowest point at horizontal distance `d`
/// (`|d| <= R`, clamped to the rim beyond), written without cancellation.
#[inline]
fn drop(d: f64, radius: f64) -> f64 {
    let a = d.abs().min(radius);
    let chord = ((radius - a) * (radius + a)).max(0.0).sqrt();
    -(a * a) / (radius + chord)
}

/// The uniform grid of an envelope.
#[derive(Debug, Clone, Copy)]
struct Grid {
    from: f64,
    dx: f64,
    /// Number of intervals: points `0 ..= n`.
    n: usize,
    /// Window half-width in cells, `floor(R / dx)`.
    half: usize,
}

impl Grid {
    fn new(from: f64, to: f64, radius: f64) -> Result<Grid> {
        if !(from.is_finite() && to.is_finite() && from < to) {
            return Err(invalid(format!(
                "the range [{from}, {to}] must be finite and increasing"
            )));
        }
        if !(radius.is_finite() && radius > 0.0) {
            return Err(invalid(format!(
                "the radius {radius} m must be finite and positive"
            )));
        }
        let dx_max = MAX_SPACING.min(radius / SPACING_DIVISOR);
        let cells = ((to - from) / dx_max).ceil();
        // `cells` is positive, possibly infinite (a range of width beyond f64::MAX), never NaN.
        if cells >= MAX_GRID_POINTS as f64 {
            return Err(invalid(format!(
                "{} m at a spacing of {dx_max:e} m needs more than {MAX_GRID_POINTS} grid points",
                to - from
            )));
        }
        let n = (cells as usize).max(1);
        let dx = (to - from) / n as f64;
        let half = (radius / dx).floor() as usize;
        Ok(Grid { from, dx, n, half })
    }

    /// Abscissa of grid index `k` (may be negative or beyond `n`).
    #[inline]
    fn at(&self, k: i64) -> f64 {
        self.from + k as f64 * self.dx
    }
}

/// The enveloped elevation `h_e` of a track of elevation `h` under a circle of `radius` (m),
/// sampled on a uniform grid over `[from, to]` of spacing at most `min(1 mm, radius / 200)`.
/// `breakpoints` lists where `h` has a kink or a step (any order; those outside
/// `[from - radius, to + radius]` are ignored): `h` must be smooth between them. The curve's
/// slope on each grid segment is `dh_e/ds` there; it is meant to be evaluated within
/// `[from, to]`.
///
/// Fails, rather than panicking, on a non-finite or empty range, a radius that is not positive,
/// a range needing more than [`MAX_GRID_POINTS`] points, or a non-finite `h`.
pub fn rolling_circle(
    h: &dyn Fn(f64) -> f64,
    breakpoints: &[f64],
    from: f64,
    to: f64,
    radius: f64,
) -> Result<Curve> {
    let grid = Grid::new(from, to, radius)?;
    Envelope::new(h, breakpoints, grid, radius)?.run()
}

/// [`rolling_circle`] of one track of `road` (`right` selects the right wheels' track), with
/// the track's breakpoints.
pub fn envelope_track(road: &Road, right: bool, from: f64, to: f64, radius: f64) -> Result<Curve> {
    // Validate before listing breakpoints, whose number grows with the range.
    let grid = Grid::new(from, to, radius)?;
    let breakpoints = road.track_breakpoints(right, from - radius, to + radius);
    let hint = Cell::new(0);
    let h = |s: f64| {
        let mut segment = hint.get();
        let value = road.track(s, right, &mut segment).0;
        hint.set(segment);
        value
    };
    Envelope::new(&h, &breakpoints, grid, radius)?.run()
}

/// The precomputed data of one envelope.
struct Envelope<'a> {
    h: &'a dyn Fn(f64) -> f64,
    grid: Grid,
    radius: f64,
    /// `h` at grid indices `-half ..= n + half` (`samples[k + half]`).
    samples: Vec<f64>,
    /// `drop(m dx)` for `m = -half ..= half` (`drops[m + half]`).
    drops: Vec<f64>,
    /// Breakpoints within reach, sorted, and the elevation taken at each.
    breaks: Vec<f64>,
    break_h: Vec<f64>,
    /// Tolerance `tau` within which local maxima are refined.
    tau: f64,
}

/// A local maximum to refine: its abscissa, its value, and whether it is a breakpoint.
#[derive(Debug, Clone, Copy)]
struct Seed {
    xi: f64,
    g: f64,
    is_break: bool,
}

impl<'a> Envelope<'a> {
    fn new(
        h: &'a dyn Fn(f64) -> f64,
        breakpoints: &[f64],
        grid: Grid,
        radius: f64,
    ) -> Result<Envelope<'a>> {
        let half = grid.half as i64;
        let samples: Vec<f64> = (-half..=grid.n as i64 + half)
            .map(|k| h(grid.at(k)))
            .collect();
        if let Some(k) = samples.iter().position(|v| !v.is_finite()) {
            let s = grid.at(k as i64 - half);
            return Err(invalid(format!("the elevation at {s} m is not finite")));
        }
        let drops = (-half..=half)
            .map(|m| drop(m as f64 * grid.dx, radius))
            .collect();
        let (lo, hi) = (grid.from - radius, grid.at(grid.n as i64) + radius);
        let mut breaks: Vec<f64> = breakpoints
            .iter()
            .copied()
            .filter(|b| (lo..=hi).contains(b))
            .collect();
        breaks.sort_by(f64::total_cmp);
        breaks.dedup();
        let mut break_h = Vec::with_capacity(breaks.len());
        for &b in &breaks {
            let ulps = 4.0 * f64::EPSILON * b.abs().max(1.0);
            let v = h(b).max(h(b - ulps)).max(h(b + ulps));
            if !v.is_finite() {
                return Err(invalid(format!("the elevation at {b} m is not finite")));
            }
            break_h.push(v);
        }
        // Largest |h''| from second differences whose three samples lie on one smooth piece.
        let mut curvature: f64 = 0.0;
        let mut next_break = 0;
        for k in 1..samples.len() - 1 {
            let (a, c) = (grid.at(k as i64 - 1 - half), grid.at(k as i64 + 1 - half));
            while next_break < breaks.len() && breaks[next_break] < a {
                next_break += 1;
            }
            if next_break < breaks.len() && breaks[next_break] <= c {
                continue;
            }
            curvature = curvature.max((samples[k + 1] - 2.0 * samples[k] + samples[k - 1]).abs());
        }
        curvature /= grid.dx * grid.dx;
        let tau = grid.dx * grid.dx / 8.0 * (4.0 / radius + curvature);
        Ok(Envelope {
            h,
            grid,
            radius,
            samples,
            drops,
            breaks,
            break_h,
            tau,
        })
    }

    fn run(&self) -> Result<Curve> {
        let n = self.grid.n;
        let width = self.drops.len();
        let mut x = Vec::with_capacity(n + 1);
        let mut y = Vec::with_capacity(n + 1);
        let (mut first_break, mut end_break) = (0, 0);
        for j in 0..=n {
            let s = self.grid.at(j as i64);
            let window = &self.samples[j..j + width];
            while first_break < self.breaks.len() && self.breaks[first_break] < s - self.radius {
                first_break += 1;
            }
            end_break = end_break.max(first_break);
            while end_break < self.breaks.len() && self.breaks[end_break] <= s + self.radius {
                end_break += 1;
            }
            let mut best = window_max(window, &self.drops);
            for b in first_break..end_break {
                best = best.max(self.break_h[b] + drop(self.breaks[b] - s, self.radius));
            }
            let seeds = self.seeds(j as i64, s, window, first_break..end_break, best - self.tau);
            for seed in seeds.iter().flatten() {
                best = best.max(self.refine(s, *seed));
            }
            x.push(s);
            y.push(best);
        }
        Curve::new(SOURCE, x, y)
    }

    /// `g_s(xi)`, for `xi` within the window of `s`.
    #[inline]
    fn g(&self, s: f64, xi: f64) -> f64 {
        (self.h)(xi) + drop(xi - s, self.radius)
    }

    /// The discrete local maxima of the window of `s` at or above `threshold`: grid points no
    /// lower than their grid neighbours, and breakpoints. The highest [`MAX_SEEDS`] are kept.
    fn seeds(
        &self,
        j: i64,
        s: f64,
        window: &[f64],
        breaks: std::ops::Range<usize>,
        threshold: f64,
    ) -> [Option<Seed>; MAX_SEEDS] {
        let mut seeds = [None; MAX_SEEDS];
        let mut push = |seed: Seed| {
            let slot = seeds
                .iter_mut()
                .min_by(|a, b| key(a).total_cmp(&key(b)))
                .filter(|slot| key(slot) < seed.g);
            if let Some(slot) = slot {
                *slot = Some(seed);
            }
        };
        let value = |i: usize| window[i] + self.drops[i];
        let half = self.grid.half as i64;
        let last = window.len() - 1;
        for (c, (hc, dc)) in window
            .chunks(LANES)
            .zip(self.drops.chunks(LANES))
            .enumerate()
        {
            let any = hc
                .iter()
                .zip(dc)
                .fold(false, |any, (h, d)| any | (h + d >= threshold));
            if !any {
                continue;
            }
            for i in c * LANES..c * LANES + hc.len() {
                let v = value(i);
                let left = if i > 0 {
                    value(i - 1)
                } else {
                    f64::NEG_INFINITY
                };
                let right = if i < last {
                    value(i + 1)
                } else {
                    f64::NEG_INFINITY
                };
                if v >= threshold && v >= left && v >= right {
                    push(Seed {
                        xi: self.grid.at(j + i as i64 - half),
                        g: v,
                        is_break: false,
                    });
                }
            }
        }
        for b in breaks {
            let v = self.break_h[b] + drop(self.breaks[b] - s, self.radius);
            if v >= threshold {
                push(Seed {
                    xi: self.breaks[b],
                    g: v,
                    is_break: true,
                });
            }
        }
        seeds
    }

    /// The nearest candidate strictly beside `xi` (`side` = -1 left, +1 right) within the
    /// window of `s`: a grid point, a breakpoint or the window's edge; with its value.
    fn neighbour(&self, s: f64, xi: f64, side: f64) -> (f64, f64) {
        let dx = self.grid.dx;
        let r = self.radius;
        // The grid point beside xi: the next one when xi is (to rounding) a grid point.
        let t = (xi - self.grid.from) / dx;
        let nearest = t.round();
        let k = if (t - nearest).abs() < 1e-6 {
            nearest + side
        } else if side < 0.0 {
            t.floor()
        } else {
            t.ceil()
        } as i64;
        let half = self.grid.half as i64;
        let grid_x = self.grid.at(k);
        let index = k + half;
        // (abscissa, value), the value NaN until known.
        let mut best = (s + side * r, f64::NAN);
        if (grid_x - s).abs() <= r && index >= 0 && (index as usize) < self.samples.len() {
            best = (grid_x, self.samples[index as usize] + drop(grid_x - s, r));
        }
        // A breakpoint between xi and that point.
        let i = self.breaks.partition_point(|&b| b < xi);
        let b = if side < 0.0 {
            i.checked_sub(1).map(|i| (self.breaks[i], i))
        } else {
            let i = if self.breaks.get(i) == Some(&xi) {
                i + 1
            } else {
                i
            };
            self.breaks.get(i).map(|&b| (b, i))
        };
        if let Some((b, i)) = b {
            if (b - best.0) * side < 0.0 && (b - xi) * side > 0.0 && (b - s).abs() <= r {
                return (b, self.break_h[i] + drop(b - s, r));
            }
        }
        if best.1.is_nan() {
            best.1 = self.g(s, best.0);
        }
        best
    }

    /// The best value of `g_s` found near a seed.
    fn refine(&self, s: f64, seed: Seed) -> f64 {
        let (left, g_left) = self.neighbour(s, seed.xi, -1.0);
        let (right, g_right) = self.neighbour(s, seed.xi, 1.0);
        let g = |xi: f64| self.g(s, xi);
        if seed.is_break {
            // A kink: each side is a smooth piece.
            refine_side(&g, seed.xi, seed.g, left, g_left)
                .max(refine_side(&g, seed.xi, seed.g, right, g_right))
        } else if seed.g >= g_left && seed.g >= g_right {
            brent_max(&g, left, right, seed.xi, seed.g)
        } else {
            // A higher breakpoint next to it is a seed of its own.
            seed.g
        }
    }
}

/// Lanes of the vectorised window loops.
const LANES: usize = 8;

fn key(seed: &Option<Seed>) -> f64 {
    seed.map_or(f64::NEG_INFINITY, |s| s.g)
}

/// `max_i (h[i] + d[i])` with independent lanes, so that the loop vectorises.
#[inline]
fn window_max(h: &[f64], d: &[f64]) -> f64 {
    let mut acc = [f64::NEG_INFINITY; LANES];
    let hc = h.chunks_exact(LANES);
    let dc = d.chunks_exact(LANES);
    let (hr, dr) = (hc.remainder(), dc.remainder());
    for (hs, ds) in hc.zip(dc) {
        for l in 0..LANES {
            let v = hs[l] + ds[l];
            acc[l] = if v > acc[l] { v } else { acc[l] };
        }
    }
    for (l, (a, b)) in hr.iter().zip(dr).enumerate() {
        let v = a + b;
        acc[l] = if v > acc[l] { v } else { acc[l] };
    }
    acc.into_iter().fold(f64::NEG_INFINITY, f64::max)
}

/// The maximum of a smooth `g` on the interval from `w` (value `gw`, the best value known)
/// to `p` (value `gp`). The midpoint and, if it is not higher, the vertex of the parabola through
/// the three values decide whether a maximum higher than `gw` lies inside; if so, Brent's search
/// finds it.
fn refine_side(g: &dyn Fn(f64) -> f64, w: f64, gw: f64, p: f64, gp: f64) -> f64 {
    if p == w {
        return gw;
    }
    let m = 0.5 * (w + p);
    let gm = g(m);
    let (lo, hi) = if w < p { (w, p) } else { (p, w) };
    if gm >= gw && gm >= gp {
        return brent_max(g, lo, hi, m, gm);
    }
    // Parabola through (w, gw), (m, gm), (p, gp): equally spaced, half-width e = m - w.
    let curvature = gw - 2.0 * gm + gp;
    if curvature < 0.0 {
        let e = m - w;
        // Vertex at t = (gw - gp) / (2 curvature) half-widths from m towards p.
        let v = m + e * (gw - gp) / (2.0 * curvature);
        if (v - w) * (m - w) > 0.0 && (v - w).abs() < (m - w).abs() {
            let gv = g(v);
            if gv > gw {
                let (a, b) = if w < m { (w, m) } else { (m, w) };
                return brent_max(g, a, b, v, gv).max(gm);
            }
        }
    }
    gw.max(gm)
}

/// Brent's method (parabolic interpolation safeguarded by golden sections) for the maximum of
/// `g` on `[a, b]`, starting from an interior point `x` of value `gx` no lower than `g` at the
/// ends. Returns the best value found.
fn brent_max(g: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64, x: f64, gx: f64) -> f64 {
    const CGOLD: f64 = 0.381_966_011_250_105_1;
    // Minimise f = -g.
    let (mut x, mut w, mut v) = (x, x, x);
    let (mut fx, mut fw, mut fv) = (-gx, -gx, -gx);
    let (mut d, mut e): (f64, f64) = (0.0, 0.0);
    for _ in 0..MAX_BRENT_ITERATIONS {
        let xm = 0.5 * (a + b);
        let tol1 = TOL_XI + 4.0 * f64::EPSILON * x.abs();
        let tol2 = 2.0 * tol1;
        if (x - xm).abs() <= tol2 - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol1 {
            let r = (x - w) * (fx - fv);
            let q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            let mut q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            let e_prev = e;
            if p.abs() < (0.5 * q * e_prev).abs() && p > q * (a - x) && p < q * (b - x) {
                e = d;
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = tol1.copysign(xm - x);
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= xm { a - x } else { b - x };
            d = CGOLD * e;
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else {
            x + tol1.copysign(d)
        };
        let fu = -g(u);
        if fu <= fx {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            (v, w, x) = (w, x, u);
            (fv, fw, fx) = (fw, fx, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                (v, w) = (w, u);
                (fv, fw) = (fw, fu);
            } else if fu <= fv || v == x || v == w {
                v = u;
                fv = fu;
            }
        }
    }
    -fx
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::road::{Feature, Side};

    /// A road carrying `feature` from 0 on both tracks.
    fn road(feature: Feature) -> Road {
        Road {
            feature,
            start: 0.0,
            side: Side::Both,
            right_offset: 0.0,
        }
    }

    /// Pseudo-random numbers in [-1, 1) (xorshift64), reproducible.
    fn noise(seed: u64, count: usize) -> Vec<f64> {
        let mut state = seed;
        (0..count)
            .map(|_| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 11) as f64 / (1u64 << 52) as f64 - 1.0
            })
            .collect()
    }

    /// The exact envelope of a polyline with held ends: on each straight piece `h + circle`
    /// is concave, so its maximum is at the piece's stationary point `xi - s = m R /
    /// sqrt(1 + m^2)` or at an end of the piece or of the window.
    fn polyline_envelope(xs: &[f64], ys: &[f64], s: f64, r: f64) -> f64 {
        let h = |x: f64| {
            if x <= xs[0] {
                return ys[0];
            }
            if x >= xs[xs.len() - 1] {
                return ys[ys.len() - 1];
            }
            let i = xs.partition_point(|&v| v <= x) - 1;
            ys[i] + (ys[i + 1] - ys[i]) * (x - xs[i]) / (xs[i + 1] - xs[i])
        };
        let mut candidates = vec![s - r, s, s + r];
        for i in 0..xs.len() {
            candidates.push(xs[i]);
            if i + 1 < xs.len() {
                let m = (ys[i + 1] - ys[i]) / (xs[i + 1] - xs[i]);
                let xi = s + m * r / (1.0 + m * m).sqrt();
                if (xs[i]..=xs[i + 1]).contains(&xi) {
                    candidates.push(xi);
                }
            }
        }
        candidates
            .into_iter()
            .filter(|&xi| (xi - s).abs() <= r)
            .map(|xi| h(xi) + (r * r - (xi - s) * (xi - s)).sqrt() - r)
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// Brute-force reference: the maximum over a 1 um grid of the window (error below
    /// `|g''| (0.5 um)^2 / 2`, about 1e-11 m for the shapes used here).
    fn dense_envelope(h: &dyn Fn(f64) -> f64, s: f64, r: f64) -> f64 {
        let n = (2.0 * r / 1e-6).ceil() as i64;
        (0..=n)
            .map(|k| s - r + 2.0 * r * k as f64 / n as f64)
            .map(|xi| h(xi) + (r * r - (xi - s) * (xi - s)).max(0.0).sqrt() - r)
            .fold(f64::NEG_INFINITY, f64::max)
    }

    #[test]
    fn grid_is_fine_enough() {
        for (from, to, r) in [(0.0, 1.0, 0.4), (-3.0, 2.0, 0.1), (5.0, 5.001, 0.3)] {
            let c = rolling_circle(&|_| 0.0, &[], from, to, r).unwrap();
            let x = c.x();
            assert_eq!(x[0], from);
            assert!((x[x.len() - 1] - to).abs() < 1e-12);
            let dx_max = 1e-3_f64.min(r / 200.0);
            assert!(x.windows(2).all(|w| w[1] - w[0] <= dx_max * (1.0 + 1e-9)));
        }
    }

    #[test]
    fn flat_road_is_exactly_flat() {
        let c = rolling_circle(&|_| 0.0, &[], -1.0, 2.0, 0.35).unwrap();
        assert!(c.y().iter().all(|&y| y == 0.0));
        let c = envelope_track(&Road::flat(), true, 0.0, 1.0, 0.4).unwrap();
        assert!(c.y().iter().all(|&y| y == 0.0));
    }

    #[test]
    fn step_is_met_by_the_rim() {
        let (step, height, r) = (1.0, 0.05, 0.4);
        // Both conventions for the corner itself: it belongs to the top, or to the bottom.
        let up_at = |x: f64| if x >= step { height } else { 0.0 };
        let up_after = |x: f64| if x > step { height } else { 0.0 };
        let expected = |s: f64| {
            if s >= step {
                height
            } else if step - s <= r {
                (height - r + (r * r - (step - s) * (step - s)).sqrt()).max(0.0)
            } else {
                0.0
            }
        };
        // Where the rim first touches the corner: sqrt(R^2 - (step - s)^2) = R - H.
        let touch = step - (r * r - (r - height) * (r - height)).sqrt();
        for h in [&up_at as &dyn Fn(f64) -> f64, &up_after] {
            for (from, to) in [
                (0.0, 1.5),
                (touch, touch + 0.3),
                (touch - 1e-4, touch + 1e-4),
            ] {
                let c = rolling_circle(h, &[step], from, to, r).unwrap();
                for (&s, &y) in c.x().iter().zip(c.y()) {
                    assert!(
                        (y - expected(s)).abs() < 1e-9,
                        "s = {s}: {y} vs {}",
                        expected(s)
                    );
                }
            }
        }
        // Just past the touching point the rim has risen; just before, the wheel is on the flat.
        let c = rolling_circle(&up_at, &[step], touch - 0.02, touch + 0.02, r).unwrap();
        let rising = c.x().iter().zip(c.y()).filter(|(&s, _)| s > touch + 1e-6);
        assert!(rising.clone().count() > 10 && rising.clone().all(|(_, &y)| y > 0.0));
        assert!(c
            .x()
            .iter()
            .zip(c.y())
            .filter(|(&s, _)| s < touch)
            .all(|(_, &y)| y == 0.0));
    }

    #[test]
    fn wide_bump_is_followed() {
        let bump = road(Feature::SpeedBump {
            length: 20.0,
            height: 0.05,
        });
        let c = envelope_track(&bump, false, -1.0, 21.0, 0.3).unwrap();
        let mut seg = 0;
        for (&s, &y) in c.x().iter().zip(c.y()) {
            let h = bump.track(s, false, &mut seg).0;
            assert!(y >= h, "s = {s}: {y} below the road {h}");
            assert!(y - h < 1e-4, "s = {s}: {y} vs {h}");
        }
    }

    #[test]
    fn cobblestone_grooves_are_bridged() {
        let (gap, r) = (0.01, 0.4);
        let cob = road(Feature::Cobblestone {
            stone_width: 0.1,
            gap,
            depth: 0.01,
            length: f64::INFINITY,
        });
        let c = envelope_track(&cob, false, 0.0, 2.0, r).unwrap();
        let mut seg = 0;
        // The rim resting on both edges of a groove of width w sits sqrt(R^2 - (w/2)^2) - R low.
        let resting = (r * r - gap * gap / 4.0).sqrt() - r;
        let mut deepest: f64 = 0.0;
        for (&s, &y) in c.x().iter().zip(c.y()) {
            let h = cob.track(s, false, &mut seg).0;
            assert!(y >= h, "s = {s}: {y} below the road {h}");
            assert!(y >= resting - 1e-9, "s = {s}: {y} dips below {resting}");
            deepest = deepest.min(y);
        }
        // It does dip by about that much: the rim touches slightly inside the rounded edges,
        // which lifts it by R (h')^2-order terms, far less than 1e-7 m here.
        assert!(deepest < resting + 1e-7, "{deepest} vs {resting}");
        // Whereas the point contact falls 10 mm into the groove.
        assert!((cob.track(0.105, false, &mut seg).0 + 0.01).abs() < 1e-12);
    }

    #[test]
    fn random_profiles_match_the_exact_polyline_envelope() {
        // (length, sample spacing, amplitude, radius): contact at vertices, inside segments,
        // and samples denser than the grid.
        for (seed, (length, spacing, amplitude, r)) in [
            (20.0, 0.05, 0.01, 0.3),
            (20.0, 0.2, 0.05, 0.3),
            (2.0, 3e-4, 1e-3, 0.25),
            (3.0, 0.01, 0.02, 0.05),
        ]
        .into_iter()
        .enumerate()
        {
            let n = (length / spacing) as usize;
            let xs: Vec<f64> = (0..=n).map(|i| i as f64 * spacing).collect();
            let ys: Vec<f64> = noise(seed as u64 + 1, n + 1)
                .into_iter()
                .map(|v| amplitude * v)
                .collect();
            let curve = Curve::new("random", xs.clone(), ys.clone()).unwrap();
            let profile = road(Feature::Profile {
                left: curve.clone(),
                right: curve,
            });
            let c = envelope_track(&profile, true, -0.5, length + 0.5, r).unwrap();
            for (&s, &y) in c.x().iter().zip(c.y()) {
                let want = polyline_envelope(&xs, &ys, s, r);
                assert!(
                    (y - want).abs() < 1e-9,
                    "case {seed}, s = {s}: {y} vs {want}"
                );
            }
        }
    }

    #[test]
    fn smooth_shapes_match_a_dense_search() {
        // A narrow hole the tyre partly bridges and a short bump it rolls over: contact on the
        // smooth parts of the shapes, away from any breakpoint.
        for (feature, r) in [
            (
                Feature::Hole {
                    length: 0.1,
                    depth: 0.05,
                },
                0.3,
            ),
            (
                Feature::SpeedBump {
                    length: 0.3,
                    height: 0.08,
                },
                0.3,
            ),
            (
                Feature::Cobblestone {
                    stone_width: 0.02,
                    gap: 0.03,
                    depth: 0.01,
                    length: f64::INFINITY,
                },
                0.02,
            ),
        ] {
            let track = road(feature);
            let c = envelope_track(&track, false, -0.4, 0.4, r).unwrap();
            let h = |x: f64| track.track(x, false, &mut 0).0;
            for (&s, &y) in c.x().iter().zip(c.y()).step_by(29) {
                let want = dense_envelope(&h, s, r);
                assert!((y - want).abs() < 1e-9, "{track:?} s = {s}: {y} vs {want}");
            }
        }
    }

    #[test]
    fn bad_input_is_an_error_not_a_panic() {
        let flat = |_: f64| 0.0;
        for (from, to, r) in [
            (1.0, 1.0, 0.3),
            (2.0, 1.0, 0.3),
            (0.0, 1.0, 0.0),
            (0.0, 1.0, -0.3),
            (f64::NAN, 1.0, 0.3),
            (0.0, f64::INFINITY, 0.3),
            (0.0, 1.0, f64::NAN),
            (0.0, 1e9, 0.3),
            (-1e308, 1e308, 0.3),
            (1e17, 1e17 + 64.0, 0.3),
        ] {
            assert!(
                rolling_circle(&flat, &[], from, to, r).is_err(),
                "{from} {to} {r}"
            );
        }
        assert!(rolling_circle(
            &|x| if x > 0.5 { f64::NAN } else { 0.0 },
            &[],
            0.0,
            1.0,
            0.3
        )
        .is_err());
        // Breakpoints out of order, repeated, non-finite or far away are accepted.
        let c = rolling_circle(&flat, &[0.7, f64::NAN, 0.2, 0.2, -1e300], 0.0, 1.0, 0.3).unwrap();
        assert!(c.y().iter().all(|&y| y == 0.0));
    }

    /// Timing, not a test: `cargo test --release --lib envelope -- --ignored --nocapture`.
    #[test]
    #[ignore = "timing print for an optimised build"]
    fn time_one_kilometre() {
        let spacing = 0.05;
        let n = (1000.0 / spacing) as usize;
        let xs: Vec<f64> = (0..=n).map(|i| i as f64 * spacing).collect();
        let ys: Vec<f64> = noise(7, n + 1).into_iter().map(|v| 0.01 * v).collect();
        let curve = Curve::new("random", xs, ys).unwrap();
        let profile = road(Feature::Profile {
            left: curve.clone(),
            right: curve,
        });
        let t = std::time::Instant::now();
        let c = envelope_track(&profile, false, 0.0, 1000.0, 0.4).unwrap();
        eprintln!(
            "1 km random profile, R = 0.4 m: {} points in {:.3} s",
            c.x().len(),
            t.elapsed().as_secs_f64()
        );
    }
}
