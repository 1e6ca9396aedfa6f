//! Polynomials of degree at most 4 in the fraction `theta` of a step, in monomial form
//! (`p(theta) = c[0] + c[1] theta + ... + c[4] theta^4`): the continuous extension of dopri5,
//! cubic Hermite interpolants and quartics through the quarter points, and the exact integral
//! of their squares, from which the summary's r.m.s. values are taken.

/// Coefficients `c[0] ..= c[4]` of `sum_k c[k] theta^k`.
pub type Poly = [f64; 5];

/// `N` polynomials side by side, coefficient first: `c[k][i]` is the coefficient of `theta^k`
/// of the `i`-th (so that the arithmetic runs over `i` in vector registers).
pub type Polys<const N: usize> = [[f64; N]; 5];

/// Polynomial `i` of `c`.
#[inline(always)]
pub fn lane<const N: usize>(c: &Polys<N>, i: usize) -> Poly {
    [c[0][i], c[1][i], c[2][i], c[3][i], c[4][i]]
}

/// `integral over [0, 1] of (c_i(theta) - shift_i)^2` for every `i`, exactly (to rounding):
/// `sum_jk c_j c_k / (j + k + 1)`.
#[inline(always)]
pub fn square_integrals<const N: usize>(c: &Polys<N>, shift: &[f64; N]) -> [f64; N] {
    let mut out = [0.0; N];
    for i in 0..N {
        let c0 = c[0][i] - shift[i];
        let (c1, c2, c3, c4) = (c[1][i], c[2][i], c[3][i], c[4][i]);
        out[i] = c0 * (c0 + c1 + (2.0 / 3.0) * c2 + 0.5 * c3 + 0.4 * c4)
            + c1 * ((1.0 / 3.0) * c1 + 0.5 * c2 + 0.4 * c3 + (1.0 / 3.0) * c4)
            + c2 * (0.2 * c2 + (1.0 / 3.0) * c3 + (2.0 / 7.0) * c4)
            + c3 * ((1.0 / 7.0) * c3 + 0.25 * c4)
            + c4 * c4 * (1.0 / 9.0);
    }
    out
}

/// [`square_integrals`] over `[a, b]` (`0 <= a <= b <= 1`).
pub fn square_integrals_over<const N: usize>(
    c: &Polys<N>,
    shift: &[f64; N],
    a: f64,
    b: f64,
) -> [f64; N] {
    if a == 0.0 && b == 1.0 {
        return square_integrals(c, shift);
    }
    std::array::from_fn(|i| {
        let mut p = lane(c, i);
        p[0] -= shift[i];
        square_integral_over(&p, a, b)
    })
}

/// [`from_dense`] for every component of a state: `r[k][i]` the `k`-th coefficient of
/// component `i` of the continuous extension.
#[inline(always)]
pub fn from_dense_all<const N: usize>(r: &[[f64; N]; 5]) -> Polys<N> {
    let mut c = [[0.0; N]; 5];
    for i in 0..N {
        let p = from_dense([r[0][i], r[1][i], r[2][i], r[3][i], r[4][i]]);
        for k in 0..5 {
            c[k][i] = p[k];
        }
    }
    c
}

/// [`hermite`] for `N` quantities.
#[inline(always)]
pub fn hermite_all<const N: usize>(
    v0: &[f64; N],
    d0: &[f64; N],
    v1: &[f64; N],
    d1: &[f64; N],
    h: f64,
) -> Polys<N> {
    let mut c = [[0.0; N]; 5];
    for i in 0..N {
        let p = hermite(v0[i], d0[i], v1[i], d1[i], h);
        for k in 0..5 {
            c[k][i] = p[k];
        }
    }
    c
}

/// [`through_quarters`] for `N` quantities, `v[k][i]` quantity `i` at `theta = k / 4`.
#[inline(always)]
pub fn through_quarters_all<const N: usize>(v: &[[f64; N]; 5]) -> Polys<N> {
    let mut c = [[0.0; N]; 5];
    for i in 0..N {
        let p = through_quarters([v[0][i], v[1][i], v[2][i], v[3][i], v[4][i]]);
        for k in 0..5 {
            c[k][i] = p[k];
        }
    }
    c
}

/// `1 / (m + 1)` for the powers of a squared polynomial, `m = 0 ..= 8`.
const INV: [f64; 9] = [
    1.0,
    1.0 / 2.0,
    1.0 / 3.0,
    1.0 / 4.0,
    1.0 / 5.0,
    1.0 / 6.0,
    1.0 / 7.0,
    1.0 / 8.0,
    1.0 / 9.0,
];

/// The coefficients of `p^2`, degree 8.
#[inline(always)]
fn squared(p: &Poly) -> [f64; 9] {
    let mut q = [0.0; 9];
    for j in 0..5 {
        q[2 * j] += p[j] * p[j];
        for k in j + 1..5 {
            q[j + k] += 2.0 * p[j] * p[k];
        }
    }
    q
}

/// `integral of p(theta)^2 over [0, 1]`, exactly (to rounding).
#[inline(always)]
pub fn square_integral(p: &Poly) -> f64 {
    let q = squared(p);
    let mut s = 0.0;
    for m in 0..9 {
        s += q[m] * INV[m];
    }
    s
}

/// `integral of p(theta)^2 over [a, b]` (`0 <= a <= b <= 1`), exactly (to rounding).
pub fn square_integral_over(p: &Poly, a: f64, b: f64) -> f64 {
    if a == 0.0 && b == 1.0 {
        return square_integral(p);
    }
    let q = squared(p);
    let (mut pa, mut pb) = (a, b);
    let mut s = 0.0;
    for m in 0..9 {
        s += q[m] * INV[m] * (pb - pa);
        pa *= a;
        pb *= b;
    }
    s
}

/// `p(theta)`.
#[inline(always)]
pub fn value(p: &Poly, theta: f64) -> f64 {
    p[0] + theta * (p[1] + theta * (p[2] + theta * (p[3] + theta * p[4])))
}

/// The monomial form of dopri5's continuous extension `r0 + theta (r1 + (1 - theta) (r2 +
/// theta (r3 + (1 - theta) r4)))` (Hairer's `contd5`).
#[inline(always)]
pub fn from_dense(r: [f64; 5]) -> Poly {
    let [r0, r1, r2, r3, r4] = r;
    [r0, r1 + r2, r3 + r4 - r2, -(r3 + 2.0 * r4), r4]
}

/// The cubic Hermite interpolant of values `v0`, `v1` and time rates `d0`, `d1` (per second)
/// at the ends of a step of length `h`.
#[inline(always)]
pub fn hermite(v0: f64, d0: f64, v1: f64, d1: f64, h: f64) -> Poly {
    let (s0, s1) = (h * d0, h * d1);
    let dv = v1 - v0;
    [v0, s0, 3.0 * dv - 2.0 * s0 - s1, s0 + s1 - 2.0 * dv, 0.0]
}

/// The quartic through `v[k]` at `theta = k / 4`, `k = 0 ..= 4` (Newton's forward differences
/// in `s = 4 theta`, expanded).
#[inline(always)]
pub fn through_quarters(v: [f64; 5]) -> Poly {
    let d1 = v[1] - v[0];
    let d2 = v[2] - 2.0 * v[1] + v[0];
    let d3 = v[3] - 3.0 * v[2] + 3.0 * v[1] - v[0];
    let d4 = v[4] - 4.0 * v[3] + 6.0 * v[2] - 4.0 * v[1] + v[0];
    // In powers of s: p = v0 + d1 s + d2 s(s-1)/2 + d3 s(s-1)(s-2)/6 + d4 s(s-1)(s-2)(s-3)/24.
    let b1 = d1 - d2 / 2.0 + d3 / 3.0 - d4 / 4.0;
    let b2 = d2 / 2.0 - d3 / 2.0 + 11.0 * d4 / 24.0;
    let b3 = d3 / 6.0 - d4 / 4.0;
    let b4 = d4 / 24.0;
    [v[0], 4.0 * b1, 16.0 * b2, 64.0 * b3, 256.0 * b4]
}

/// The real roots of `a x^2 + b x + c` strictly inside `(0, 1)`, at most two.
#[inline]
pub fn quadratic_roots_inside(a: f64, b: f64, c: f64) -> [Option<f64>; 2] {
    let inside = |x: f64| (x > 0.0 && x < 1.0).then_some(x);
    if a == 0.0 {
        return if b != 0.0 {
            [inside(-c / b), None]
        } else {
            [None, None]
        };
    }
    let disc = b * b - 4.0 * a * c;
    if disc.is_nan() || disc < 0.0 {
        return [None, None];
    }
    // The form without cancellation.
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    let x1 = q / a;
    let x2 = if q != 0.0 { c / q } else { f64::NAN };
    [inside(x1), inside(x2)]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A polynomial of exact binary coefficients: its square's integral by hand.
    #[test]
    fn square_integral_of_a_known_polynomial() {
        // (1 + theta)^2 integrated over [0, 1] is 7/3; over [0.5, 1] it is (8 - 3.375) / 3.
        let p = [1.0, 1.0, 0.0, 0.0, 0.0];
        assert!((square_integral(&p) - 7.0 / 3.0).abs() < 1e-15);
        assert!((square_integral_over(&p, 0.5, 1.0) - (8.0 - 3.375) / 3.0).abs() < 1e-15);
        // theta^4 squared: 1/9.
        assert!((square_integral(&[0.0, 0.0, 0.0, 0.0, 1.0]) - 1.0 / 9.0).abs() < 1e-16);
        // Against a fine midpoint rule on a general quartic, over part of the step.
        let p = [0.3, -1.2, 2.5, -0.7, 1.9];
        let (a, b, n) = (0.2, 0.85, 200_000);
        let dx = (b - a) / n as f64;
        let mid: f64 = (0..n)
            .map(|k| value(&p, a + (k as f64 + 0.5) * dx).powi(2) * dx)
            .sum();
        assert!((square_integral_over(&p, a, b) - mid).abs() < 1e-9);
    }

    /// The monomial forms agree with the forms they come from.
    #[test]
    fn monomial_forms_match_their_definitions() {
        let r = [0.4, -0.3, 1.1, 0.7, -2.0];
        let p = from_dense(r);
        for th in [0.0, 0.13, 0.5, 0.77, 1.0] {
            let th1 = 1.0 - th;
            let direct = r[0] + th * (r[1] + th1 * (r[2] + th * (r[3] + th1 * r[4])));
            assert!((value(&p, th) - direct).abs() < 1e-14, "{th}");
        }
        // Hermite: values and rates at both ends.
        let (v0, d0, v1, d1, h) = (0.2, -3.0, -0.1, 5.0, 0.01);
        let p = hermite(v0, d0, v1, d1, h);
        let slope = |p: &Poly, th: f64| p[1] + th * (2.0 * p[2] + th * (3.0 * p[3]));
        assert!((value(&p, 0.0) - v0).abs() < 1e-15 && (value(&p, 1.0) - v1).abs() < 1e-15);
        assert!((slope(&p, 0.0) / h - d0).abs() < 1e-12 && (slope(&p, 1.0) / h - d1).abs() < 1e-12);
        // A quartic is its own interpolant through the quarter points.
        let q = [0.3, -1.2, 2.5, -0.7, 1.9];
        let v = std::array::from_fn(|k| value(&q, k as f64 / 4.0));
        let p = through_quarters(v);
        for k in 0..5 {
            assert!((p[k] - q[k]).abs() < 1e-12, "{k}: {} vs {}", p[k], q[k]);
        }
    }

    /// The side-by-side forms give what the single ones give.
    #[test]
    fn side_by_side_forms_match_the_single_ones() {
        let c: Polys<2> = [
            [0.3, 1.0],
            [-1.2, 0.5],
            [2.5, -0.25],
            [-0.7, 0.0],
            [1.9, 3.0],
        ];
        let shift = [0.1, -0.2];
        let full = square_integrals(&c, &shift);
        let part = square_integrals_over(&c, &shift, 0.3, 0.6);
        for i in 0..2 {
            let mut p = lane(&c, i);
            p[0] -= shift[i];
            assert!((full[i] - square_integral(&p)).abs() < 1e-13, "{i}");
            assert!(
                (part[i] - square_integral_over(&p, 0.3, 0.6)).abs() < 1e-15,
                "{i}"
            );
        }
    }

    #[test]
    fn quadratic_roots_inside_the_unit_interval() {
        // (x - 0.25)(x - 0.5) = x^2 - 0.75 x + 0.125.
        let r = quadratic_roots_inside(1.0, -0.75, 0.125);
        let mut got: Vec<f64> = r.iter().flatten().copied().collect();
        got.sort_by(f64::total_cmp);
        assert_eq!(got, vec![0.25, 0.5]);
        assert_eq!(quadratic_roots_inside(1.0, 0.0, 1.0), [None, None]);
        assert_eq!(quadratic_roots_inside(0.0, 2.0, -1.0), [Some(0.5), None]);
        assert_eq!(quadratic_roots_inside(1.0, -3.0, 2.0), [None, None]); // roots 1 and 2
    }
}
