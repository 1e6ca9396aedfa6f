//! Frequency response of the model linearised at its static equilibrium, from road elevation
//! to the DOFs, suspension deflections, tyre forces and the vertical acceleration of a chassis
//! point.
//!
//! With `K`, `C` the tangent stiffness and damping (tyres included) and `M` the mass matrix,
//! a harmonic road input `z_i = Z_i e^{i w t}` gives `(K - w^2 M + i w C) Q = F`, with tyre
//! forcing `F_i = (k_i1 + i w c_i1) Z_i` on wheel `i`. Responses are per metre of road
//! elevation amplitude.

use super::linear::{Linearisation, Matrices};
use crate::model::{ChassisPoint, Model, DOF, DOF_NAMES};
use nalgebra::Complex;

/// Road input of a frequency response.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FrfInput {
    /// Both tracks in phase; the rear wheels see the front input `delay` seconds later
    /// (the wheelbase divided by the speed, [`road_delay`]; 0 for the whole vehicle in phase).
    Road { delay: f64 },
    /// One wheel alone (0 FL, 1 RL, 2 FR, 3 RR).
    Wheel(usize),
    /// One track alone: the left (wheels 1 and 2) or, with `right`, the right (wheels 3 and 4);
    /// its rear wheel sees the front input `delay` seconds later.
    Track { right: bool, delay: f64 },
}

/// The delay of the rear wheels' input behind the front ones for `model` at its speed
/// (wheelbase / speed, paper Fig. 4); `None` at standstill.
pub fn road_delay(model: &Model) -> Option<f64> {
    crate::model::road::wheelbase_delay(model.vehicle().wheelbase(), model.speed())
}

/// Number of FRF outputs.
pub const NOUT: usize = DOF + 4 + 4 + 1;

/// FRF output names, in order; units per metre of road input: m/m and rad/m for the DOFs,
/// m/m for deflections, N/m for tyre forces, (m/s^2)/m for the acceleration.
pub fn output_names() -> Vec<String> {
    let mut v: Vec<String> = DOF_NAMES.iter().map(|s| s.to_string()).collect();
    v.extend((1..=4).map(|i| format!("susp_defl{i}")));
    v.extend((1..=4).map(|i| format!("tire_force{i}")));
    v.push("accel_point".into());
    v
}

/// Complex responses at frequency `f_hz` of `model` linearised by `lin`. `point` is `[x, y]` in
/// chassis coordinates (m, x forward from the centre of mass, y to the left).
pub fn response(
    model: &Model,
    lin: &Linearisation,
    input: FrfInput,
    point: [f64; 2],
    f_hz: &[f64],
) -> Vec<[Complex<f64>; NOUT]> {
    response_of(model, &lin.matrices(), input, point, f_hz)
}

/// [`response`] from the matrices of the linearised model alone.
pub fn response_of(
    model: &Model,
    matrices: &Matrices,
    input: FrfInput,
    point: [f64; 2],
    f_hz: &[f64],
) -> Vec<[Complex<f64>; NOUT]> {
    let (m, k, c) = (matrices.m, matrices.k, matrices.c);
    let tyres = model.tyres();
    let corners = model.corners();
    let point = ChassisPoint::at(point[0], point[1]);
    f_hz.iter()
        .map(|&f| {
            let w = 2.0 * std::f64::consts::PI * f;
            let z: [Complex<f64>; 4] = match input {
                FrfInput::Road { delay } => {
                    let rear = Complex::from_polar(1.0, -w * delay);
                    [Complex::new(1.0, 0.0), rear, Complex::new(1.0, 0.0), rear]
                }
                FrfInput::Wheel(n) => {
                    std::array::from_fn(|i| Complex::new(f64::from(u8::from(i == n)), 0.0))
                }
                FrfInput::Track { right, delay } => {
                    let (front, rear) =
                        (Complex::new(1.0, 0.0), Complex::from_polar(1.0, -w * delay));
                    let zero = Complex::new(0.0, 0.0);
                    // Wheel order 1 FL, 2 RL, 3 FR, 4 RR.
                    if right {
                        [zero, zero, front, rear]
                    } else {
                        [front, rear, zero, zero]
                    }
                }
            };
            // The tyre's dynamic stiffness k + i w c (the linear tyre force of model::tyre).
            let tyre: [Complex<f64>; 4] =
                std::array::from_fn(|i| Complex::new(tyres[i].stiffness, w * tyres[i].damping));
            let dyn_k: [[Complex<f64>; DOF]; DOF] = std::array::from_fn(|i| {
                std::array::from_fn(|j| {
                    Complex::new(
                        k[(i, j)] - if i == j { w * w * m[i] } else { 0.0 },
                        w * c[(i, j)],
                    )
                })
            });
            let rhs: [Complex<f64>; DOF] = std::array::from_fn(|i| {
                if i < 4 {
                    tyre[i] * z[i]
                } else {
                    Complex::new(0.0, 0.0)
                }
            });
            let [q] = solve_dof(&dyn_k, &[rhs]).unwrap_or([[Complex::new(0.0, 0.0); DOF]]);
            let mut out = [Complex::new(0.0, 0.0); NOUT];
            out[..DOF].copy_from_slice(&q);
            for i in 0..4 {
                out[DOF + i] = corners[i].linear(&q) - q[i];
                out[DOF + 4 + i] = tyre[i] * (q[i] - z[i]);
            }
            out[NOUT - 1] = point.linear(&q) * (-w * w);
            out
        })
        .collect()
}

/// The accelerations of a chassis point at `[x, y, z]` (m, chassis coordinates: x forward, y
/// left, z up from the centre of mass) from the DOF accelerations `qdd` (DOF order; real
/// values or complex amplitudes), small angle, paper Eq. (2) conventions (positive `theta1`
/// lowers the front, positive `theta2` raises the left), in the order x (fore-aft), y
/// (lateral), z (vertical), roll, pitch:
/// `a_x = z theta1''`, `a_y = -z theta2''`, `a_z = xp'' - x theta1'' + y theta2''`,
/// roll `theta2''`, pitch `theta1''`.
pub fn point_accelerations<T>(qdd: &[T; DOF], point: [f64; 3]) -> [T; 5]
where
    T: Copy + std::ops::Add<Output = T> + std::ops::Mul<f64, Output = T>,
{
    let [x, y, z] = point;
    let [ax, ay, az] =
        crate::model::geometry::point_accelerations(x, y, z, [qdd[4], qdd[5], qdd[6]]);
    [ax, ay, az, qdd[6], qdd[5]]
}

/// The highest frequency a response is computed at, Hz: far above every mode of a ride model
/// (wheel hop at 10-20 Hz) and the ISO 2631-1 band (to 80 Hz), and far below where `w^2 M`
/// overflows the complex solve (about 1e100 Hz, which wrote NaN).
pub const MAX_FREQUENCY_HZ: f64 = 1.0e4;

/// `n` frequencies spaced logarithmically from `fmin` to `fmax` (both included).
pub fn log_frequencies(fmin: f64, fmax: f64, n: usize) -> Vec<f64> {
    if n == 1 {
        return vec![fmin];
    }
    let (a, b) = (fmin.ln(), fmax.ln());
    (0..n)
        .map(|i| (a + (b - a) * i as f64 / (n - 1) as f64).exp())
        .collect()
}

/// `frf.csv`: `f_hz`, then magnitude and phase (degrees) of every output of [`output_names`].
pub fn to_csv(f_hz: &[f64], resp: &[[Complex<f64>; NOUT]]) -> String {
    use std::fmt::Write as _;
    let mut csv = String::from("f_hz");
    for n in output_names() {
        let _ = write!(csv, ",{n}_mag,{n}_phase_deg");
    }
    csv.push('\n');
    let mut fmt = crate::numtext::Shortest::new();
    for (f, row) in f_hz.iter().zip(resp) {
        csv += fmt.format(*f);
        for c in row {
            csv.push(',');
            csv += fmt.format(c.norm());
            csv.push(',');
            csv += fmt.format(c.arg().to_degrees());
        }
        csv.push('\n');
    }
    csv
}

/// The solutions `x` of `a x = b` for each right-hand side of `rhs`, by Gaussian elimination with
/// partial pivoting on a copy of `a` (a `DOF` x `DOF` complex dynamic stiffness), `None` when
/// `a` is singular. Written out for this size: several times fewer instructions than the
/// generic LU, which matters when a spectral solution is repeated per iteration and per case.
pub fn solve_dof<const R: usize>(
    a: &[[Complex<f64>; DOF]; DOF],
    rhs: &[[Complex<f64>; DOF]; R],
) -> Option<[[Complex<f64>; DOF]; R]> {
    let mut a = *a;
    let mut x = *rhs;
    let size = |z: Complex<f64>| z.re.abs() + z.im.abs();
    for col in 0..DOF {
        let pivot = (col..DOF).max_by(|&i, &j| size(a[i][col]).total_cmp(&size(a[j][col])))?;
        if size(a[pivot][col]) == 0.0 || !size(a[pivot][col]).is_finite() {
            return None;
        }
        if pivot != col {
            a.swap(pivot, col);
            for b in x.iter_mut() {
                b.swap(pivot, col);
            }
        }
        let inv = a[col][col].inv();
        for row in col + 1..DOF {
            let f = a[row][col] * inv;
            if f == Complex::new(0.0, 0.0) {
                continue;
            }
            let pivot_row = a[col];
            for (x, v) in a[row][col + 1..].iter_mut().zip(&pivot_row[col + 1..]) {
                *x -= f * v;
            }
            for b in x.iter_mut() {
                let v = b[col];
                b[row] -= f * v;
            }
        }
    }
    for b in x.iter_mut() {
        for row in (0..DOF).rev() {
            let mut s = b[row];
            for k in row + 1..DOF {
                s -= a[row][k] * b[k];
            }
            b[row] = s / a[row][row];
        }
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{SMatrix, SVector};

    #[test]
    fn the_written_out_solver_solves_what_the_generic_lu_solves() {
        // A dynamic-stiffness-like matrix whose first pivot is small (pivoting needed) and a
        // matrix with a zero column (singular).
        let c = |re: f64, im: f64| Complex::new(re, im);
        let a: [[Complex<f64>; DOF]; DOF] = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let (x, y) = (i as f64, j as f64);
                if i == j {
                    c(if i == 0 { 1e-9 } else { 10.0 + x }, 0.3 * x)
                } else {
                    c((x - y).sin(), 0.1 * (x + y).cos())
                }
            })
        });
        let b: [[Complex<f64>; DOF]; 2] = [
            std::array::from_fn(|i| c(1.0, i as f64)),
            std::array::from_fn(|i| c(-(i as f64), 2.0)),
        ];
        let x = solve_dof(&a, &b).unwrap();
        let m = SMatrix::<Complex<f64>, DOF, DOF>::from_fn(|i, j| a[i][j]);
        for (x, b) in x.iter().zip(&b) {
            let want = m.lu().solve(&SVector::from_column_slice(b)).unwrap();
            for i in 0..DOF {
                assert!((x[i] - want[i]).norm() < 1e-12 * want.norm(), "{i}");
            }
        }
        let mut singular = a;
        for row in singular.iter_mut() {
            row[3] = c(0.0, 0.0);
        }
        assert!(solve_dof(&singular, &b).is_none());
    }
}
