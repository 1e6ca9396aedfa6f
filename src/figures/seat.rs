//! Figures of the seat points of a run: the unweighted accelerations `a_<point>_z`, `_x`, `_y`
//! of each `[comfort] points` entry found in the history, each with its ISO 2631-1 weighted
//! signal (Wk for z, Wd for x and y) computed from the history with the comfort filters.

use super::history::{scan, RowVisitor, MAX_POINTS};
use super::plot::{draw, Series};
use super::{panel, time_figure};
use crate::comfort::{check_rate, Axis, AxisEvaluator, Resampler, MIN_RATE_HZ};
use crate::error::Result;
use crate::model::DOF_NAMES;
use std::path::{Path, PathBuf};

/// The axes of a seat point's figure, top to bottom.
pub const SEAT_AXES: [Axis; 3] = [Axis::Z, Axis::X, Axis::Y];

/// The history column of the acceleration of seat point `point` along `axis`:
/// `a_<point>_<axis>`.
pub fn seat_column(point: &str, axis: Axis) -> String {
    format!("a_{point}_{}", axis.name())
}

/// The seat points of a history, in column order: the names `<point>` of its columns
/// `a_<point>_z` where `<point>` is not a DOF name (`a_x1` .. `a_theta2` are the DOFs' own
/// accelerations).
pub fn seat_points(names: &[String]) -> Vec<String> {
    let suffix = format!("_{}", Axis::Z.name());
    names
        .iter()
        .filter_map(|n| n.strip_prefix("a_")?.strip_suffix(suffix.as_str()))
        .filter(|p| !p.is_empty() && !DOF_NAMES.contains(p))
        .map(str::to_string)
        .collect()
}

/// Keeps at most [`MAX_POINTS`] of a stream of unknown length: every `stride`-th point,
/// doubling the stride (and dropping every other point kept) when the limit is passed.
#[derive(Debug, Clone)]
struct Decimator {
    stride: usize,
    seen: usize,
    kept: Vec<(f64, f64)>,
}

impl Decimator {
    fn new() -> Decimator {
        Decimator {
            stride: 1,
            seen: 0,
            kept: Vec::new(),
        }
    }

    fn push(&mut self, t: f64, v: f64) {
        if self.seen.is_multiple_of(self.stride) {
            self.kept.push((t, v));
            if self.kept.len() > MAX_POINTS {
                let mut k = 0;
                self.kept.retain(|_| {
                    k += 1;
                    k % 2 == 1
                });
                self.stride *= 2;
            }
        }
        self.seen += 1;
    }
}

/// One axis of one seat point: its column, its weighting filter once the rate is known, and
/// the points kept of the unweighted and the weighted signal.
struct Channel {
    axis: Axis,
    column: usize,
    run: Option<(Resampler, AxisEvaluator)>,
    emitted: u64,
    raw: Decimator,
    weighted: Decimator,
}

/// Streams the seat channels of a history through their weighting filters at the history's
/// rate, or at [`MIN_RATE_HZ`] (linear resampling) when the history is slower.
struct SeatVisitor {
    /// (point, its channels).
    points: Vec<(String, Vec<Channel>)>,
    first: Option<(f64, Vec<f64>)>,
    t0: f64,
    rate_hz: f64,
}

impl SeatVisitor {
    fn feed(&mut self, t: f64, values: &[f64]) {
        let (t0, rate) = (self.t0, self.rate_hz);
        for ch in self.points.iter_mut().flat_map(|(_, c)| c.iter_mut()) {
            let Some((resampler, eval)) = &mut ch.run else {
                continue;
            };
            let (raw, weighted, emitted) = (&mut ch.raw, &mut ch.weighted, &mut ch.emitted);
            resampler.push(t, values[ch.column], |a| {
                let tk = t0 + *emitted as f64 / rate;
                raw.push(tk, a);
                weighted.push(tk, eval.push(a));
                *emitted += 1;
            });
        }
    }
}

impl RowVisitor for SeatVisitor {
    fn header(&mut self, names: &[String]) -> Result<()> {
        self.points = seat_points(names)
            .into_iter()
            .map(|p| {
                let channels = SEAT_AXES
                    .into_iter()
                    .filter_map(|axis| {
                        let col = seat_column(&p, axis);
                        Some(Channel {
                            axis,
                            column: names.iter().position(|n| *n == col)?,
                            run: None,
                            emitted: 0,
                            raw: Decimator::new(),
                            weighted: Decimator::new(),
                        })
                    })
                    .collect();
                (p, channels)
            })
            .collect();
        Ok(())
    }

    fn row(&mut self, _k: usize, _total: usize, values: &[f64]) -> Result<()> {
        if self.points.is_empty() {
            return Ok(());
        }
        // `t` is column 0.
        let t = values[0];
        match self.first.take() {
            None if self.rate_hz.is_nan() => {
                self.first = Some((t, values.to_vec()));
                Ok(())
            }
            Some((t0, first)) => {
                // The rate is the history's output rate (its first step), raised to the
                // filters' least rate when lower, as `vdyn comfort` does.
                let file_rate = 1.0 / (t - t0);
                self.rate_hz = if check_rate(file_rate).is_ok() {
                    file_rate
                } else {
                    MIN_RATE_HZ
                };
                self.t0 = t0;
                for ch in self.points.iter_mut().flat_map(|(_, c)| c.iter_mut()) {
                    let eval = AxisEvaluator::for_axis(ch.axis, self.rate_hz)?;
                    ch.run = Some((Resampler::new(t0, self.rate_hz), eval));
                }
                self.feed(t0, &first);
                self.feed(t, values);
                Ok(())
            }
            None => {
                self.feed(t, values);
                Ok(())
            }
        }
    }
}

/// One axis of a seat point: the unweighted acceleration and its weighted signal against
/// time, decimated to at most [`MAX_POINTS`] each.
#[derive(Debug, Clone)]
pub struct SeatAxis {
    /// The axis, which picks the weighting ([`Axis::weighting`]).
    pub axis: Axis,
    /// The history column, `a_<point>_<axis>`.
    pub column: String,
    /// (t, a) at the filters' rate, m/s^2.
    pub unweighted: Vec<(f64, f64)>,
    /// (t, a_w), m/s^2.
    pub weighted: Vec<(f64, f64)>,
    /// The rate the filter ran at, Hz: the history's (from its first step), or
    /// [`MIN_RATE_HZ`] with linear resampling when the history is slower.
    pub rate_hz: f64,
}

/// The signals of one seat point: its axes found in the history, in [`SEAT_AXES`] order.
#[derive(Debug, Clone)]
pub struct SeatPoint {
    /// The point's name.
    pub name: String,
    /// Its axes.
    pub axes: Vec<SeatAxis>,
}

/// The seat points of the history at `path` ([`seat_points`]) with their weighted signals,
/// computed from every row of the history (not the decimated one the other figures draw).
/// Empty for a history without seat points.
pub fn seat_signals(path: &Path) -> Result<Vec<SeatPoint>> {
    let mut v = SeatVisitor {
        points: Vec::new(),
        first: None,
        t0: 0.0,
        rate_hz: f64::NAN,
    };
    scan(path, &mut v)?;
    let rate_hz = v.rate_hz;
    Ok(v.points
        .into_iter()
        .map(|(name, channels)| SeatPoint {
            axes: channels
                .into_iter()
                .map(|ch| SeatAxis {
                    axis: ch.axis,
                    column: seat_column(&name, ch.axis),
                    unweighted: ch.raw.kept,
                    weighted: ch.weighted.kept,
                    rate_hz,
                })
                .collect(),
            name,
        })
        .collect())
}

/// The figures `seat_<point>` of every seat point of the history at `history` (see
/// [`seat_points`]): one panel per axis found (z, x, y), each with the unweighted
/// acceleration and its weighted signal ([`seat_signals`]). None for a history without seat
/// points.
pub fn seat_figures(name: &str, history: &Path, dir: &Path) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for point in seat_signals(history)? {
        let panels = point
            .axes
            .into_iter()
            .map(|a| {
                let w = a.axis.weighting().name();
                panel(
                    &format!("{} ({})", a.column, a.axis.unit()),
                    vec![
                        Series::line("unweighted", a.unweighted),
                        Series::line(format!("{w}-weighted (ISO 2631-1)"), a.weighted),
                    ],
                )
            })
            .collect();
        let fig = time_figure(
            format!("{name}: seat point {}, accelerations", point.name),
            panels,
        );
        out.extend(draw(&fig, &dir.join(format!("seat_{}", point.name)))?);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seat_points_are_the_z_columns_that_are_not_dofs() {
        let names: Vec<String> = [
            "t",
            "a_x1",
            "a_theta2",
            "a_driver_z",
            "a_driver_x",
            "a_rear_bench_z",
            "a_xp_z",
            "a__z",
            "v_driver_z",
        ]
        .map(String::from)
        .to_vec();
        assert_eq!(seat_points(&names), ["driver", "rear_bench"]);
        assert_eq!(seat_column("driver", Axis::Y), "a_driver_y");
    }

    #[test]
    fn decimator_keeps_at_most_max_points_evenly() {
        let mut d = Decimator::new();
        let n = 5 * MAX_POINTS + 7;
        for k in 0..n {
            d.push(k as f64, 0.0);
        }
        assert!(d.kept.len() <= MAX_POINTS);
        assert!(d.kept.len() > MAX_POINTS / 2);
        let step = d.kept[1].0 - d.kept[0].0;
        assert!(d
            .kept
            .windows(2)
            .all(|w| (w[1].0 - w[0].0 - step).abs() < 1e-9));
        assert_eq!(d.kept[0].0, 0.0);
    }
}
