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
//!    [`MAX_SEEDS`], found by visiting only the window chunks whose maximum reaches that far)
//!    is refined on the smooth pieces next to it, never across a breakpoint:
//!    - a grid candidate, within the bracket of its neighbouring candidates, by successive
//!      parabolic interpolation safeguarded by golden sections ([`bracketed_max`]), stopped when
//!      the parabola through the bracket promises less than `1e-13 m` (a symmetric peak, as on a
//!      flat road, costs no evaluation at all);
//!    - a breakpoint candidate on each side: a probe `1e-7 m` into the piece tells whether `g`
//!      rises there (a rounded groove edge touched just inside the groove), and if so brackets
//!      a maximum for the same search. A grid node on a breakpoint is left to the breakpoint.
//!
//! Every value compared is `g_s` evaluated at a point of the window (with the breakpoint
//! convention of step 3), so `h_e` never exceeds the true maximum; it falls short of it only by
//! the search tolerances (about 1e-12 m), on a shape the grid does not resolve (a smooth piece
//! with two maxima within one cell), or where more than [`MAX_SEEDS`] separate local maxima tie
//! within `tau`.
//!
//! # Cost
//!
//! With `N = n + 1` grid points, `W = 2 M + 1` window cells and `B` breakpoints per window:
//! `N + 2 M` evaluations of `h`, `N W` vectorised additions and comparisons, `N B` square roots
//! (vectorised too), and for the refinement about one to two evaluations of `h` per grid point
//! on typical roads. Memory: the samples and the output curve, nothing per window. A 1 km track
//! at `R = 0.4 m` is `N = 1e6`, `W = 801`: in an optimised build about 0.3 to 0.6 s of CPU on a
//! flat, sine, cobblestone or 5 cm-sampled random track, and about 3 s when a profile has a
//! sample every millimetre (`B = 800`: the square roots dominate).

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
/// The largest circle radius (m): a tyre's (the largest road-vehicle tyres, on mining haul
/// trucks, are about 2 m in radius). The window of each grid point spans `2 R / dx` cells, so
/// the radius bounds the work per point (at most 6 000 cells at 1 mm) and the table of the
/// circle's drop.
pub const MAX_RADIUS: f64 = 3.0;
/// Most local maxima of one window refined.
pub const MAX_SEEDS: usize = 8;
/// Bracket width (m) at which a search for the contact point stops. At a smooth maximum the
/// elevation error is then about `|g''| TOL_XI^2 / 2`, far below 1e-9 m.
const TOL_XI: f64 = 1e-8;
/// Step (m) of the probe into a smooth piece beside a breakpoint.
const PROBE: f64 = 1e-7;
/// A search stops when the parabola through its bracket promises a gain below this (m).
const GAIN_TOL: f64 = 1e-13;
/// Step cap of one search (the bracket at least shrinks by the golden ratio every third step,
/// so a millimetre bracket reaches TOL_XI in about 75 steps at worst).
const MAX_SEARCH_STEPS: usize = 100;
/// Points closer than this many grid cells are one point (a grid node on a breakpoint).
const COINCIDENT: f64 = 1e-6;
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
    // Comparisons rather than f64::min/max (whose NaN rules keep loops scalar); the inputs are
    // finite.
    let a = d.abs();
    let a = if a < radius { a } else { radius };
    let chord = (radius - a) * (radius + a);
    let chord = if chord > 0.0 { chord.sqrt() } else { 0.0 };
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
        if !(radius.is_finite() && radius > 0.0 && radius <= MAX_RADIUS) {
            return Err(invalid(format!(
                "the radius {radius} m must be positive and at most {MAX_RADIUS} m"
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
    // Validate before listing breakpoints, whose number grows with the range: no more of them
    // than grid points (narrower features than the grid resolves are refused, not listed).
    let grid = Grid::new(from, to, radius)?;
    let count = road.track_breakpoint_bound(right, from - radius, to + radius);
    if count > MAX_GRID_POINTS as f64 {
        return Err(invalid(format!(
            "the road has about {count:e} kinks within [{from}, {to}] m, more than the \
             {MAX_GRID_POINTS} grid points an envelope may have"
        )));
    }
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

/// The circle's window at one grid point.
struct Window<'w> {
    /// Grid index of the circle's centre.
    j: i64,
    /// `h` at the window's grid points, `samples[i]` at offset `(i - half) dx`.
    samples: &'w [f64],
    /// Maximum of `samples + drops` over each [`CHUNK`].
    chunk_max: &'w [f64],
    /// Indices of the breakpoints within the window, and `g` at each.
    breaks: std::ops::Range<usize>,
    break_g: &'w [f64],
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
        // Maximum of each CHUNK of the window, so that the seeds pass skips the rest.
        let mut chunk_max = vec![f64::NEG_INFINITY; width.div_ceil(CHUNK)];
        // g at the breakpoints within the window (reused; grows to the most in one window).
        let mut break_g = Vec::new();
        for j in 0..=n {
            if j % 65_536 == 0 {
                // 2e7 points take seconds: a signal stops them (see crate::interrupt).
                crate::interrupt::check()?;
            }
            let s = self.grid.at(j as i64);
            let window = &self.samples[j..j + width];
            while first_break < self.breaks.len() && self.breaks[first_break] < s - self.radius {
                first_break += 1;
            }
            end_break = end_break.max(first_break);
            while end_break < self.breaks.len() && self.breaks[end_break] <= s + self.radius {
                end_break += 1;
            }
            let mut best = window_max(window, &self.drops, &mut chunk_max);
            // The breakpoint candidates, once per window (a loop the compiler vectorises).
            break_g.clear();
            break_g.extend(
                self.breaks[first_break..end_break]
                    .iter()
                    .zip(&self.break_h[first_break..end_break])
                    .map(|(&b, &hb)| hb + drop(b - s, self.radius)),
            );
            best = break_g.iter().fold(best, |m, &v| if v > m { v } else { m });
            let threshold = best - self.tau;
            let win = Window {
                j: j as i64,
                samples: window,
                chunk_max: &chunk_max,
                breaks: first_break..end_break,
                break_g: &break_g,
            };
            let seeds = self.seeds(&win, threshold);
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
    fn seeds(&self, win: &Window, threshold: f64) -> [Option<Seed>; MAX_SEEDS] {
        let Window {
            j,
            samples: window,
            chunk_max,
            ref breaks,
            break_g,
        } = *win;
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
        for (c, _) in chunk_max
            .iter()
            .enumerate()
            .filter(|(_, &m)| m >= threshold)
        {
            for i in c * CHUNK..((c + 1) * CHUNK).min(window.len()) {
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
        for (b, &v) in breaks.clone().zip(break_g) {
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
        // A breakpoint between xi and that point, not coincident with xi.
        let eps = COINCIDENT * dx;
        let b = if side < 0.0 {
            let i = self.breaks.partition_point(|&b| b < xi - eps);
            i.checked_sub(1).map(|i| (self.breaks[i], i))
        } else {
            let i = self.breaks.partition_point(|&b| b <= xi + eps);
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

    /// Whether a breakpoint lies within [`COINCIDENT`] grid cells of `xi`.
    fn is_break_at(&self, xi: f64) -> bool {
        let eps = COINCIDENT * self.grid.dx;
        let i = self.breaks.partition_point(|&b| b < xi - eps);
        self.breaks.get(i).is_some_and(|&b| b <= xi + eps)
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
        } else if self.is_break_at(seed.xi) {
            // A grid point on a kink: the breakpoint's own seed refines both sides.
            seed.g
        } else if seed.g >= g_left && seed.g >= g_right {
            bracketed_max(&g, (left, g_left), (seed.xi, seed.g), (right, g_right))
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

/// Window cells per recorded chunk maximum.
const CHUNK: usize = 4 * LANES;

/// `max_i (h[i] + d[i])`, recording the maximum of each [`CHUNK`] in `chunk_max`. The values
/// are finite (checked at preparation), so `a > b ? a : b` (one SIMD max instruction, no NaN
/// handling) is the maximum, and independent lanes let the loop vectorise.
#[inline]
fn window_max(h: &[f64], d: &[f64], chunk_max: &mut [f64]) -> f64 {
    #[inline(always)]
    fn larger(a: f64, b: f64) -> f64 {
        if a > b {
            a
        } else {
            b
        }
    }
    let mut best = f64::NEG_INFINITY;
    for ((hc, dc), out) in h.chunks(CHUNK).zip(d.chunks(CHUNK)).zip(chunk_max) {
        let mut acc = [f64::NEG_INFINITY; LANES];
        let hs = hc.chunks_exact(LANES);
        let ds = dc.chunks_exact(LANES);
        let (hr, dr) = (hs.remainder(), ds.remainder());
        // Fixed-length lanes (not `k % LANES` indexing), or the loop stays scalar.
        for (hl, dl) in hs.zip(ds) {
            for l in 0..LANES {
                acc[l] = larger(hl[l] + dl[l], acc[l]);
            }
        }
        for (a, b) in hr.iter().zip(dr) {
            acc[0] = larger(a + b, acc[0]);
        }
        let m = acc.into_iter().fold(f64::NEG_INFINITY, larger);
        *out = m;
        best = larger(m, best);
    }
    best
}

/// The maximum of a smooth `g` on the interval from `w` (value `gw`, the best value known)
/// to `p` (value `gp`). A probe [`PROBE`] into the interval tells whether `g` rises from `w`; if
/// it does, the probe brackets a higher maximum and [`bracketed_max`] finds it. (Fitting a
/// parabola through the whole cell instead misjudges the slope at `w` on a shape the grid barely
/// resolves, such as the rounded edge of a 10 mm groove on a 1 mm grid.) If it does not, a
/// maximum inside `(w, w + PROBE)` would gain at most `|g''| PROBE^2 / 4`, below 1e-11 m for
/// `|g''|` up to 4000 1/m.
fn refine_side(g: &dyn Fn(f64) -> f64, w: f64, gw: f64, p: f64, gp: f64) -> f64 {
    let step = PROBE.min(0.5 * (p - w).abs()).copysign(p - w);
    let q = w + step;
    if q == w {
        return gw;
    }
    if gp > gw {
        // Not a maximum on this side: the higher neighbour is a seed of its own.
        return gw;
    }
    let gq = g(q);
    if gq <= gw {
        return gw;
    }
    if w < p {
        bracketed_max(g, (w, gw), (q, gq), (p, gp))
    } else {
        bracketed_max(g, (p, gp), (q, gq), (w, gw))
    }
}

/// The maximum of a smooth `g` within the bracket `a < x < b` (values `ga`, `gx`, `gb`, with
/// `gx` no lower than the ends): successive parabolic interpolation through the bracket, kept
/// inside it and shrinking it every step, with a golden-section step whenever two steps have not
/// halved it. Stops when the parabola through the bracket promises less than [`GAIN_TOL`], or
/// the bracket is narrower than [`TOL_XI`]. Returns the best value found.
fn bracketed_max(g: &dyn Fn(f64) -> f64, a: (f64, f64), x: (f64, f64), b: (f64, f64)) -> f64 {
    const GOLDEN: f64 = 0.381_966_011_250_105_1;
    let ((mut a, mut ga), (mut x, mut gx), (mut b, mut gb)) = (a, x, b);
    let mut widths = [f64::INFINITY; 2];
    for step in 0..MAX_SEARCH_STEPS {
        let width = b - a;
        if width <= TOL_XI || !(a < x && x < b) {
            break;
        }
        // Newton form p(t) = ga + sa (t - a) + c (t - a)(t - x): the vertex and its gain.
        let sa = (gx - ga) / (x - a);
        let sb = (gb - gx) / (b - x);
        let c = (sb - sa) / width;
        let mut u = if c < 0.0 {
            let vertex = 0.5 * (a + x) - sa / (2.0 * c);
            let gain = ga + sa * (vertex - a) + c * (vertex - a) * (vertex - x) - gx;
            if gain < GAIN_TOL {
                break;
            }
            vertex
        } else {
            f64::NAN
        };
        // Safeguards: a step of at least TOL_XI / 2, inside the bracket; golden sections when
        // the parabola is not concave or the bracket shrinks too slowly.
        let slow = step >= 2 && width > 0.5 * widths[1];
        if !u.is_finite() || slow || u <= a || u >= b {
            u = if x - a > b - x {
                x - GOLDEN * (x - a)
            } else {
                x + GOLDEN * (b - x)
            };
        }
        let nudge = 0.5 * TOL_XI;
        if (u - x).abs() < nudge {
            u = if x - a > b - x { x - nudge } else { x + nudge };
        }
        widths = [width, widths[0]];
        let gu = g(u);
        if gu >= gx {
            if u > x {
                (a, ga) = (x, gx);
            } else {
                (b, gb) = (x, gx);
            }
            (x, gx) = (u, gu);
        } else if u > x {
            (b, gb) = (u, gu);
        } else {
            (a, ga) = (u, gu);
        }
    }
    gx
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Stones narrower than any grid resolves are refused before their edges are listed
    /// (found by fuzzing: the list of 1e-12 m stones' edges could not be held in memory).
    #[test]
    fn kinks_beyond_the_grid_limit_are_refused_not_listed() {
        let road = Road {
            feature: crate::model::Feature::Cobblestone {
                stone_width: 1e-12,
                gap: 1e-12,
                depth: 0.01,
                length: f64::INFINITY,
            },
            start: 0.0,
            side: crate::model::Side::Both,
            right_offset: 0.0,
        };
        let e = envelope_track(&road, false, -1.0, 1.0, 0.38).unwrap_err();
        assert!(e.to_string().contains("kinks"), "{e}");
    }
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
                left: curve.clone().into(),
                right: curve.into(),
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
            (
                // The rim touches just inside the rounded groove edges, not on them.
                Feature::Cobblestone {
                    stone_width: 0.1,
                    gap: 0.01,
                    depth: 0.01,
                    length: f64::INFINITY,
                },
                0.4,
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
    fn shifted_track_has_the_shifted_envelope() {
        let cob = Feature::Cobblestone {
            stone_width: 0.08,
            gap: 0.03,
            depth: 0.02,
            length: 1.0,
        };
        let (start, offset, r) = (1.5, 0.37, 0.3);
        let shifted = Road {
            feature: cob.clone(),
            start,
            side: Side::Right,
            right_offset: offset,
        };
        let here = envelope_track(&road(cob), true, -0.5, 1.5, r).unwrap();
        let there = envelope_track(
            &shifted,
            true,
            start + offset - 0.5,
            start + offset + 1.5,
            r,
        )
        .unwrap();
        assert_eq!(here.y().len(), there.y().len());
        for (a, b) in here.y().iter().zip(there.y()) {
            assert!((a - b).abs() < 1e-9, "{a} vs {b}");
        }
        // A 30 mm groove under a 0.3 m circle: bridged, but by less than a 10 mm one.
        let lowest = here.y().iter().fold(0.0_f64, |m, &v| m.min(v));
        let resting = (r * r - 0.015_f64 * 0.015).sqrt() - r;
        assert!(
            lowest < -3e-4 && lowest >= resting - 1e-9,
            "{lowest} vs {resting}"
        );
        // The left track does not carry the feature.
        let left = envelope_track(&shifted, false, 0.0, 4.0, r).unwrap();
        assert!(left.y().iter().all(|&y| y == 0.0));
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
            // A radius past the bound: 1e20 panicked (an index past the drop table), 1e7
            // asked for 160 GB.
            (0.0, 1.0, 1e20),
            (0.0, 1.0, 1e7),
            (0.0, 1.0, MAX_RADIUS * 1.001),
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
            left: curve.clone().into(),
            right: curve.into(),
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
