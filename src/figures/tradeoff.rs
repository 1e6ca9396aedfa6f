//! The comfort vs road-holding trade-off of a sweep: every successful case as a point of two
//! `sweep.csv` columns (by default the first seat point's total vibration value against the
//! largest dynamic load coefficient of the four wheels), with the Pareto front of the cases
//! that minimise both, its cases numbered without overlapping labels, a table of their factors
//! beside the chart and every case in `tradeoff.csv`.

use super::plot::{
    legend_corner, range, tick, titled_panels, write_figure, Corner, Series, COLOURS,
};
use crate::error::{Error, Result};
use crate::metrics::{Unit, DOF_METRICS, TRAVEL_METRICS, WHEEL_METRICS};
use crate::model::DOF_NAMES;
use crate::sweep::{AxisKind, CaseReader, CaseStatus, Param};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::{Path, PathBuf};

/// The sweep's table of results.
pub const SWEEP_CSV: &str = "sweep.csv";
/// The sweep's header (scenario and axes).
pub const SWEEP_JSON: &str = "sweep.json";
/// The `sweep.csv` column of a case's status.
const STATUS: &str = "status";
/// With at most this many cases the table beside the trade-off chart lists every case; with
/// more, only the Pareto-optimal (the numbered) ones. Every case is in `tradeoff.csv`.
pub const LABEL_ALL_MAX: usize = 12;
/// Radius of a marker, px (as the other figures').
const MARKER_RADIUS: i32 = 5;
/// The road-holding metric of the default y axis, in every wheel's `wheels.<i>.` columns.
const DYNAMIC_LOAD_COEFFICIENT: &str = "dynamic_load_coefficient";

/// A quantity drawn along one axis of the trade-off.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Measure {
    /// A numeric `sweep.csv` column.
    Column(String),
    /// The largest of `wheels.1..4.dynamic_load_coefficient` of each case.
    LargestDynamicLoadCoefficient,
}

impl Measure {
    /// The axis label, with the unit where the column's metric has one.
    pub fn label(&self) -> String {
        match self {
            Measure::LargestDynamicLoadCoefficient => "largest dynamic load coefficient (-)".into(),
            Measure::Column(c) => match unit_of(c) {
                Some(u) => format!("{c} ({u})"),
                None => c.clone(),
            },
        }
    }
}

/// The unit of a `sweep.csv` column, from the metric tables that name it.
pub fn unit_of(column: &str) -> Option<&'static str> {
    let parts: Vec<&str> = column.split('.').collect();
    match parts.as_slice() {
        ["wheels", _, name] => WHEEL_METRICS
            .iter()
            .find(|m| m.name == *name)
            .map(|m| m.unit),
        ["travel", _, name] => TRAVEL_METRICS
            .iter()
            .find(|m| m.name == *name)
            .map(|m| m.unit),
        // Total vibration values and weighted r.m.s. of seat translations (ISO 2631-1).
        ["comfort", _, "av"] | ["comfort", _, _, "aw"] => Some("m/s^2"),
        // A spectral sweep's columns (`spectral.json` flattened).
        ["comfort", _, "x" | "y" | "z"] => Some("m/s^2"),
        ["comfort", _, "roll" | "pitch"] => Some("rad/s^2"),
        ["dynamic_load_coefficient", _] => Some("-"),
        ["static_load_n", _] => Some("N"),
        // The spectral method's own units: a DOF's, a travel's, a load's, a point's axis'.
        ["rms", q] => crate::analysis::spectral::quantities(&[])
            .iter()
            .find(|x| x.name == *q)
            .map(|x| x.unit)
            .or_else(|| {
                let axis = q.strip_prefix("a_")?.rsplit('_').next()?;
                crate::comfort::Axis::ALL
                    .into_iter()
                    .find(|a| a.name() == axis)
                    .map(|a| a.unit())
            }),
        [single] => DOF_NAMES.iter().find_map(|dof| {
            let metric = single.strip_prefix(dof)?.strip_prefix('_')?;
            let m = DOF_METRICS.iter().find(|m| m.name == metric)?;
            Some(match m.unit {
                Unit::Seconds => "s",
                Unit::OfDof if dof.starts_with("theta") => "rad",
                Unit::OfDof => "m",
            })
        }),
        _ => None,
    }
}

/// Whether `column` is a seat point's total vibration value `comfort.<point>.av`.
pub fn is_comfort_total(column: &str) -> bool {
    column
        .strip_prefix("comfort.")
        .and_then(|r| r.strip_suffix(".av"))
        .is_some_and(|p| !p.is_empty() && !p.contains('.'))
}

/// The short name of an axis kind in a case label: the initials of its words (`s` for
/// stiffness, `fd` for front_damping).
pub fn axis_abbreviation(kind: AxisKind) -> String {
    kind.name()
        .split('_')
        .filter_map(|w| w.chars().next())
        .collect()
}

/// One successful case of the table.
#[derive(Debug, Clone)]
struct Row {
    /// Line of `sweep.csv` (the header is line 1).
    line: usize,
    /// The case number of its `case` column (its 0-based place among the table's rows when
    /// the column is not a number).
    case: usize,
    /// Its factors, e.g. `s=0.9 d=1.2`.
    label: String,
    /// Every column, `None` where the cell is not a finite number.
    values: Vec<Option<f64>>,
}

/// The successful cases of a whole sweep's `sweep.csv`, with the scenario and axes of its
/// `sweep.json`.
#[derive(Debug, Clone)]
pub struct SweepTable {
    path: PathBuf,
    scenario: String,
    names: Vec<String>,
    /// The columns of the swept axes: (name, column index), in axis order.
    axes: Vec<(String, usize)>,
    rows: Vec<Row>,
    failed: usize,
}

impl SweepTable {
    /// Read `dir/sweep.json` (its header) and `dir/sweep.csv`. Unreadable or malformed files,
    /// a table that lacks an axis' column or the status column, and one with fewer than two
    /// successful cases (too few for a trade-off) are input errors naming the file; failed
    /// cases are left out (and counted).
    pub fn read(dir: &Path) -> Result<SweepTable> {
        let table = Self::read_any(dir)?;
        if table.rows.len() < 2 {
            return Err(Error::Invalid {
                file: table.path,
                key: STATUS.into(),
                message: format!(
                    "{} successful case(s) ({} failed); a trade-off needs at least 2",
                    table.rows.len(),
                    table.failed
                ),
            });
        }
        Ok(table)
    }

    /// [`SweepTable::read`] without its check on the number of successful cases: any
    /// number, none included (the metrics figure of a sweep draws what there is).
    pub fn read_any(dir: &Path) -> Result<SweepTable> {
        let json = dir.join(SWEEP_JSON);
        let mut header = CaseReader::open(&json)?;
        let end = header.read_to_end()?;
        if !end.complete {
            return Err(Error::Invalid {
                file: json,
                key: "complete".into(),
                message: format!(
                    "an interrupted sweep ({} case(s) missing): finish it with `vdyn sweep ... \
                     --resume` first",
                    end.missing.len()
                ),
            });
        }
        let header = header.header();
        let path = dir.join(SWEEP_CSV);
        let text = crate::error::read_text(&path)?;
        let table_err = |line: Option<usize>, message: String| Error::Table {
            source_name: path.display().to_string(),
            row: line,
            message,
        };
        let mut r = csv::Reader::from_reader(text.as_bytes());
        let names: Vec<String> = r
            .headers()
            .map_err(|e| table_err(Some(1), e.to_string()))?
            .iter()
            .map(String::from)
            .collect();
        let find = |name: &str| {
            names
                .iter()
                .position(|n| n == name)
                .ok_or_else(|| Error::Invalid {
                    file: path.clone(),
                    key: name.to_string(),
                    message: "no such column (not a table written by `vdyn sweep`?)".into(),
                })
        };
        let status = find(STATUS)?;
        let axes = header
            .axes
            .iter()
            .map(|a| {
                let label = match &a.param {
                    Param::Factor(kind) => axis_abbreviation(*kind),
                    // A key is short enough and says what it is (`run.speed_kmh=40`).
                    Param::Key(key) => key.clone(),
                };
                Ok((label, find(a.param.name())?))
            })
            .collect::<Result<Vec<_>>>()?;
        let axis_columns: Vec<(String, usize)> = header
            .axes
            .iter()
            .zip(&axes)
            .map(|(a, (_, j))| (a.param.name().to_string(), *j))
            .collect();
        let case_column = names.iter().position(|n| n == "case");
        let mut rows = Vec::new();
        let mut failed = 0;
        for rec in r.records() {
            let rec = rec.map_err(|e| {
                let line = e.position().map(|p| p.line() as usize);
                table_err(line, e.to_string())
            })?;
            let line = rec.position().map_or(0, |p| p.line() as usize);
            if rec.get(status) != Some(CaseStatus::Ok.name()) {
                failed += 1;
                continue;
            }
            let label = axes
                .iter()
                .map(|(abbr, j)| format!("{abbr}={}", rec.get(*j).unwrap_or_default()))
                .collect::<Vec<_>>()
                .join(" ");
            let values = rec
                .iter()
                .map(|c| c.trim().parse::<f64>().ok().filter(|v| v.is_finite()))
                .collect();
            let case = case_column
                .and_then(|j| rec.get(j)?.trim().parse().ok())
                .unwrap_or(rows.len());
            rows.push(Row {
                line,
                case,
                label,
                values,
            });
        }
        Ok(SweepTable {
            path,
            scenario: header.scenario.clone(),
            names,
            axes: axis_columns,
            rows,
            failed,
        })
    }

    /// The `sweep.csv` file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The swept scenario.
    pub fn scenario(&self) -> &str {
        &self.scenario
    }

    /// Number of successful cases.
    pub fn ok_cases(&self) -> usize {
        self.rows.len()
    }

    /// Number of failed cases (left out).
    pub fn failed_cases(&self) -> usize {
        self.failed
    }

    /// The columns with a finite number in every successful case, in file order.
    pub fn numeric_columns(&self) -> Vec<&str> {
        self.names
            .iter()
            .enumerate()
            .filter(|(j, _)| {
                !self.rows.is_empty()
                    && self
                        .rows
                        .iter()
                        .all(|r| r.values.get(*j).copied().flatten().is_some())
            })
            .map(|(_, n)| n.as_str())
            .collect()
    }

    /// The seat points' total vibration values `comfort.<point>.av` among the numeric
    /// columns, in file order.
    pub fn comfort_columns(&self) -> Vec<&str> {
        self.numeric_columns()
            .into_iter()
            .filter(|c| is_comfort_total(c))
            .collect()
    }

    /// Why there is no default x axis (when [`SweepTable::default_x`] is `None`), for a message:
    /// the table has no comfort column (the scenario has no `[comfort] points`), or its comfort
    /// columns lack a finite number (empty, `inf`, `NaN`) in some successful case.
    pub fn no_default_x_reason(&self) -> String {
        let comfort: Vec<&str> = self
            .names
            .iter()
            .map(String::as_str)
            .filter(|c| is_comfort_total(c))
            .collect();
        if comfort.is_empty() {
            "no comfort columns (`comfort.<point>.av`: the sweep's scenario has no [comfort] \
             points)"
                .to_string()
        } else {
            format!(
                "the comfort columns ({}) are empty or not finite (inf, NaN) in some \
                 successful case, so none can be the x axis",
                comfort.join(", ")
            )
        }
    }

    /// The default x axis: the first seat point's total vibration value, if the sweep has one.
    pub fn default_x(&self) -> Option<Measure> {
        self.comfort_columns()
            .first()
            .map(|c| Measure::Column(c.to_string()))
    }

    /// The value of `column` in every successful case. A column the table lacks, or one
    /// without a number in some successful case, is [`Error::Invalid`] naming the file and
    /// the column (and the numeric columns there are, or the line).
    pub fn column(&self, column: &str) -> Result<Vec<f64>> {
        let bad = |message: String| Error::Invalid {
            file: self.path.clone(),
            key: column.to_string(),
            message,
        };
        let Some(j) = self.names.iter().position(|n| n == column) else {
            return Err(bad(format!(
                "no such column; the numeric columns are: {}",
                self.numeric_columns().join(", ")
            )));
        };
        self.rows
            .iter()
            .map(|r| {
                r.values.get(j).copied().flatten().ok_or_else(|| {
                    bad(format!(
                        "line {} has no number in this column; the numeric columns are: {}",
                        r.line,
                        self.numeric_columns().join(", ")
                    ))
                })
            })
            .collect()
    }

    /// Every column name of the table, in file order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The value of `column` in every successful case, `None` where the cell is not a finite
    /// number; `None` for a column the table lacks.
    pub fn cells(&self, column: &str) -> Option<Vec<Option<f64>>> {
        let j = self.names.iter().position(|n| n == column)?;
        Some(
            self.rows
                .iter()
                .map(|r| r.values.get(j).copied().flatten())
                .collect(),
        )
    }

    /// The values of `m` in every successful case.
    pub fn values(&self, m: &Measure) -> Result<Vec<f64>> {
        match m {
            Measure::Column(c) => self.column(c),
            Measure::LargestDynamicLoadCoefficient => {
                let mut largest = vec![f64::NEG_INFINITY; self.rows.len()];
                for wheel in 1..=crate::metrics::WHEEL_NAMES.len() {
                    let c = self.column(&format!("wheels.{wheel}.{DYNAMIC_LOAD_COEFFICIENT}"))?;
                    for (l, v) in largest.iter_mut().zip(c) {
                        *l = l.max(v);
                    }
                }
                Ok(largest)
            }
        }
    }

    /// The factors of every successful case (`s=0.9 d=1.2`), in file order.
    pub fn labels(&self) -> Vec<&str> {
        self.rows.iter().map(|r| r.label.as_str()).collect()
    }
}

/// The Pareto front of `points` when both coordinates are minimised: the indices of the
/// points that no other point dominates (none is at least as small in both and smaller in
/// one), ordered by x then y. Equal points are on the front together; points with a
/// coordinate that is not finite are never on it.
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len())
        .filter(|&i| points[i].0.is_finite() && points[i].1.is_finite())
        .collect();
    order.sort_by(|&a, &b| {
        let (pa, pb) = (points[a], points[b]);
        pa.0.total_cmp(&pb.0).then(pa.1.total_cmp(&pb.1))
    });
    let mut front: Vec<usize> = Vec::new();
    for i in order {
        let p = points[i];
        // Sorted by x: p is dominated exactly when an earlier point has a smaller y, or the
        // same y with a smaller x. The last front point has the smallest y so far.
        let keep = match front.last() {
            None => true,
            Some(&l) => p.1 < points[l].1 || p == points[l],
        };
        if keep {
            front.push(i);
        }
    }
    front
}

/// The stem of the trade-off figure and of its table `tradeoff.csv`.
pub const TRADEOFF_STEM: &str = "tradeoff";
/// Width of the table beside the chart, px.
const TABLE_WIDTH: u32 = 340;
/// Font size of the case numbers beside the points, px (as the other figures' point labels).
const LABEL_FONT: f64 = 16.0;
/// Font size and row height of the table, px.
const TABLE_FONT: f64 = 14.0;
const TABLE_ROW: i32 = 19;
/// Top of the table's first row, and the room kept below its last for the closing line, px.
const TABLE_TOP: i32 = 46;
const TABLE_FOOT: i32 = 30;
/// The colour of the table's closing line.
const FOOT_GREY: RGBColor = RGBColor(90, 90, 90);
/// Space kept between a label and anything else, px.
const LABEL_PAD: i32 = 2;

/// The name of a measure in `tradeoff.csv`: its column, or `largest_dynamic_load_coefficient`.
fn measure_name(m: &Measure) -> String {
    match m {
        Measure::Column(c) => c.clone(),
        Measure::LargestDynamicLoadCoefficient => "largest_dynamic_load_coefficient".into(),
    }
}

/// `tradeoff.csv`: one row per successful case, in file order: its case number, its value of
/// each swept axis, both measures and whether it is Pareto-optimal (`true`, `false`). Numbers
/// in their shortest round-trip form.
pub fn tradeoff_csv(
    table: &SweepTable,
    x: &Measure,
    y: &Measure,
    points: &[(f64, f64)],
    front: &[usize],
) -> String {
    let mut header = vec!["case".to_string()];
    header.extend(table.axes.iter().map(|(n, _)| n.clone()));
    header.extend([measure_name(x), measure_name(y), "pareto".into()]);
    let mut out = header.join(",") + "\n";
    for (k, (r, p)) in table.rows.iter().zip(points).enumerate() {
        let mut cells = vec![r.case.to_string()];
        cells.extend(table.axes.iter().map(|(_, j)| {
            r.values
                .get(*j)
                .copied()
                .flatten()
                .map(|v| v.to_string())
                .unwrap_or_default()
        }));
        cells.extend([
            p.0.to_string(),
            p.1.to_string(),
            front.contains(&k).to_string(),
        ]);
        out += &(cells.join(",") + "\n");
    }
    out
}

/// What the trade-off chart draws.
struct Tradeoff {
    title: String,
    x_label: String,
    y_label: String,
    points: Vec<(f64, f64)>,
    /// The Pareto-optimal points, ordered along the front.
    front: Vec<usize>,
    /// The short label of each point (`#12`).
    numbers: Vec<String>,
    /// The table's rows: (point, Pareto-optimal).
    table_rows: Vec<(usize, bool)>,
    /// The factors of each point (`s=0.9 d=1.2`).
    values: Vec<String>,
    /// Whether the table lists every case (few of them) or the Pareto-optimal ones only.
    all_listed: bool,
}

/// A box in pixels: left, top, right, bottom.
type Rect = (i32, i32, i32, i32);
/// A label to place: its marker's centre and its text's size, px.
type LabelSpec = ((i32, i32), (i32, i32));

fn overlaps(a: Rect, b: Rect) -> bool {
    a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3
}

fn padded(r: Rect, pad: i32) -> Rect {
    (r.0 - pad, r.1 - pad, r.2 + pad, r.3 + pad)
}

/// The top-left corners at which to try a label of `size` beside the marker at `c`, nearest
/// first: right, left, above, below and the four diagonals, at growing distances.
fn candidates(c: (i32, i32), size: (i32, i32)) -> Vec<(i32, i32, usize)> {
    let (w, h) = size;
    let mut out = Vec::new();
    for ring in 1..=12usize {
        let d = ring as i32 * (MARKER_RADIUS + 4);
        let e = (d as f64 * std::f64::consts::FRAC_1_SQRT_2).round() as i32;
        for (x, y) in [
            (c.0 + d, c.1 - h / 2),
            (c.0 - d - w, c.1 - h / 2),
            (c.0 - w / 2, c.1 - d - h),
            (c.0 - w / 2, c.1 + d),
            (c.0 + e, c.1 - e - h),
            (c.0 - e - w, c.1 - e - h),
            (c.0 + e, c.1 + e),
            (c.0 - e - w, c.1 + e),
        ] {
            out.push((x, y, ring));
        }
    }
    out
}

/// Place a label of each size in `labels` (marker centre, text size) inside `bounds`: the
/// nearest candidate spot that overlaps no label placed before it, no marker of `markers` and
/// no box of `avoid`; failing that, one that overlaps no label (it may cover a marker).
/// `None` for a label that finds no spot. A label placed beyond the first ring gets a leader
/// line (the `bool`).
fn place_labels(
    labels: &[LabelSpec],
    markers: &[(i32, i32)],
    avoid: &[Rect],
    bounds: Rect,
) -> Vec<Option<(Rect, bool)>> {
    let r = MARKER_RADIUS + 1;
    let marker_boxes: Vec<Rect> = markers
        .iter()
        .map(|&(x, y)| (x - r, y - r, x + r, y + r))
        .collect();
    let mut placed: Vec<Rect> = Vec::new();
    labels
        .iter()
        .map(|&(c, size)| {
            let inside =
                |b: Rect| b.0 >= bounds.0 && b.1 >= bounds.1 && b.2 <= bounds.2 && b.3 <= bounds.3;
            let boxes: Vec<(Rect, usize)> = candidates(c, size)
                .into_iter()
                .map(|(x, y, ring)| ((x, y, x + size.0, y + size.1), ring))
                .filter(|(b, _)| inside(*b))
                .filter(|(b, _)| !placed.iter().any(|p| overlaps(padded(*b, LABEL_PAD), *p)))
                .collect();
            let clear = |b: &Rect| {
                !marker_boxes.iter().any(|m| overlaps(*b, *m))
                    && !avoid.iter().any(|a| overlaps(*b, *a))
            };
            let chosen = boxes
                .iter()
                .find(|(b, _)| clear(b))
                .or_else(|| boxes.first())
                .copied();
            chosen.map(|(b, ring)| {
                placed.push(padded(b, LABEL_PAD));
                (b, ring > 1)
            })
        })
        .collect()
}

fn render_tradeoff<DB: DrawingBackend>(
    t: &Tradeoff,
    root: &DrawingArea<DB, Shift>,
) -> std::result::Result<(), String> {
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    let areas = titled_panels(root, &t.title, 1)?;
    let area = &areas[0];
    let (width, height) = area.dim_in_pixel();
    let (chart_area, table_area) = area.split_horizontally(width.saturating_sub(TABLE_WIDTH));
    let (x0, x1) = range(t.points.iter().map(|p| p.0), false);
    let (y0, y1) = range(t.points.iter().map(|p| p.1), false);
    let front_points: Vec<(f64, f64)> = t.front.iter().map(|&i| t.points[i]).collect();
    let series = [
        Series::markers("cases", t.points.clone(), Vec::new()),
        Series::line("Pareto front", front_points.clone()),
        Series::markers("Pareto-optimal cases", front_points.clone(), Vec::new()),
    ];
    let mut chart = ChartBuilder::on(&chart_area)
        .margin(12)
        .x_label_area_size(46)
        .y_label_area_size(96)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc(t.x_label.as_str())
        .y_desc(t.y_label.as_str())
        .label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 18))
        .y_label_formatter(&|v| tick(*v, y0, y1, false))
        .x_label_formatter(&|v| tick(*v, x0, x1, false))
        .draw()
        .map_err(e)?;
    let (px, py) = chart.plotting_area().get_pixel_range();
    let bounds: Rect = (px.start, py.start, px.end, py.end);
    // The legend: in the corner the points leave most free (its size estimated as the other
    // figures' is).
    let longest = series
        .iter()
        .map(|s| s.name.chars().count())
        .max()
        .unwrap_or(0);
    let (lw, lh) = (60 + 8 * longest as i32, 10 + 22 * series.len() as i32);
    let (pw, ph) = ((bounds.2 - bounds.0).max(1), (bounds.3 - bounds.1).max(1));
    let corner = legend_corner(
        &series,
        (x0, x1),
        (y0, y1),
        (false, false),
        f64::from(lw) / f64::from(pw),
        f64::from(lh) / f64::from(ph),
    );
    let legend_box: Rect = match corner {
        Corner::UpperRight => (bounds.2 - lw - 10, bounds.1, bounds.2, bounds.1 + lh + 10),
        Corner::UpperLeft => (bounds.0, bounds.1, bounds.0 + lw + 10, bounds.1 + lh + 10),
        Corner::LowerRight => (bounds.2 - lw - 10, bounds.3 - lh - 10, bounds.2, bounds.3),
        Corner::LowerLeft => (bounds.0, bounds.3 - lh - 10, bounds.0 + lw + 10, bounds.3),
    };
    let [case_colour, line_colour, front_colour] = [COLOURS[0], COLOURS[1], COLOURS[2]];
    chart
        .draw_series(
            t.points
                .iter()
                .map(|&p| Circle::new(p, MARKER_RADIUS, case_colour.filled())),
        )
        .map_err(e)?
        .label("cases")
        .legend(move |(x, y)| Circle::new((x + 12, y), MARKER_RADIUS, case_colour.filled()));
    chart
        .draw_series(LineSeries::new(
            front_points.iter().copied(),
            line_colour.stroke_width(2),
        ))
        .map_err(e)?
        .label("Pareto front")
        .legend(move |(x, y)| {
            PathElement::new(vec![(x, y), (x + 24, y)], line_colour.stroke_width(3))
        });
    chart
        .draw_series(
            front_points
                .iter()
                .map(|&p| Circle::new(p, MARKER_RADIUS, front_colour.filled())),
        )
        .map_err(e)?
        .label("Pareto-optimal cases")
        .legend(move |(x, y)| Circle::new((x + 12, y), MARKER_RADIUS, front_colour.filled()));
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 16))
        .position(match corner {
            Corner::UpperRight => SeriesLabelPosition::UpperRight,
            Corner::UpperLeft => SeriesLabelPosition::UpperLeft,
            Corner::LowerRight => SeriesLabelPosition::LowerRight,
            Corner::LowerLeft => SeriesLabelPosition::LowerLeft,
        })
        .draw()
        .map_err(e)?;

    // The Pareto-optimal points' case numbers, placed so that no two overlap.
    let label_style = TextStyle::from(("sans-serif", LABEL_FONT).into_font())
        .pos(Pos::new(HPos::Left, VPos::Top));
    let markers: Vec<(i32, i32)> = t.points.iter().map(|p| chart.backend_coord(p)).collect();
    let labels = t
        .front
        .iter()
        .map(|&i| {
            let (w, h) = chart_area
                .estimate_text_size(&t.numbers[i], &label_style)
                .map_err(e)?;
            Ok((markers[i], (w as i32, h as i32)))
        })
        .collect::<std::result::Result<Vec<_>, String>>()?;
    let base = chart_area.get_base_pixel();
    for (&(c, _), spot) in labels
        .iter()
        .zip(place_labels(&labels, &markers, &[legend_box], bounds))
        .zip(&t.front)
        .map(|((l, s), i)| (l, s.map(|s| (s, *i))))
        .filter_map(|(l, s)| Some((l, s?)))
    {
        let ((b, leader), i) = spot;
        if leader {
            let to = (c.0.clamp(b.0, b.2), c.1.clamp(b.1, b.3));
            chart_area
                .draw(&PathElement::new(
                    vec![(c.0 - base.0, c.1 - base.1), (to.0 - base.0, to.1 - base.1)],
                    RGBColor(120, 120, 120).stroke_width(1),
                ))
                .map_err(e)?;
        }
        chart_area
            .draw(&Text::new(
                t.numbers[i].clone(),
                (b.0 - base.0, b.1 - base.1),
                label_style.clone(),
            ))
            .map_err(e)?;
    }

    // The table: case number and factors of each listed case.
    let style = |colour: &'static RGBColor| {
        TextStyle::from(("sans-serif", TABLE_FONT).into_font())
            .color(colour)
            .pos(Pos::new(HPos::Left, VPos::Top))
    };
    let text = |s: &str, x: i32, y: i32, colour: &'static RGBColor| {
        table_area
            .draw(&Text::new(s.to_string(), (x, y), style(colour)))
            .map_err(e)
    };
    let head = if t.all_listed {
        "case  swept values (* Pareto-optimal)"
    } else {
        "Pareto-optimal case  swept values"
    };
    text(head, 8, 20, &BLACK)?;
    let room = ((height as i32 - TABLE_TOP - TABLE_FOOT) / TABLE_ROW).max(1) as usize;
    let shown = if t.table_rows.len() > room {
        room - 1
    } else {
        t.table_rows.len()
    };
    for (k, &(i, optimal)) in t.table_rows.iter().take(shown).enumerate() {
        let y = TABLE_TOP + k as i32 * TABLE_ROW;
        let colour = if optimal { &COLOURS[2] } else { &BLACK };
        let number = if optimal && t.all_listed {
            format!("{}*", t.numbers[i])
        } else {
            t.numbers[i].clone()
        };
        text(&number, 8, y, colour)?;
        text(&t.values[i], 64, y, &BLACK)?;
    }
    let foot_y = TABLE_TOP + shown as i32 * TABLE_ROW + 4;
    let foot = match t.table_rows.len() - shown {
        0 => "every case: tradeoff.csv".to_string(),
        n => format!("{n} more, and every case: tradeoff.csv"),
    };
    text(&foot, 8, foot_y, &FOOT_GREY)?;
    Ok(())
}

/// Draw `dir/tradeoff.{png,svg}`: `y` against `x` over the successful cases of `table`, the
/// Pareto front minimising both as a line, each Pareto-optimal case numbered (`#12`, its
/// `case` in `sweep.csv`) where its label overlaps no other, and beside the chart a table of
/// the numbered cases' factors (every case's, with [`LABEL_ALL_MAX`] cases or fewer). Also
/// writes `dir/tradeoff.csv` ([`tradeoff_csv`]). Returns the three paths.
pub fn tradeoff_figure(
    table: &SweepTable,
    x: &Measure,
    y: &Measure,
    dir: &Path,
) -> Result<Vec<PathBuf>> {
    let xs = table.values(x)?;
    let ys = table.values(y)?;
    let points: Vec<(f64, f64)> = xs.into_iter().zip(ys).collect();
    let front = pareto_front(&points);
    let all_listed = points.len() <= LABEL_ALL_MAX;
    let table_rows = if all_listed {
        (0..points.len()).map(|i| (i, front.contains(&i))).collect()
    } else {
        front.iter().map(|&i| (i, true)).collect()
    };
    let failed = match table.failed_cases() {
        0 => String::new(),
        n => format!(", {n} failed left out"),
    };
    let chart = Tradeoff {
        title: format!(
            "{}: trade-off over {} cases{failed} (Pareto front minimising both)",
            table.scenario(),
            points.len()
        ),
        x_label: x.label(),
        y_label: y.label(),
        numbers: table.rows.iter().map(|r| format!("#{}", r.case)).collect(),
        values: table.labels().iter().map(|l| l.to_string()).collect(),
        points,
        front,
        table_rows,
        all_listed,
    };
    let stem = dir.join(TRADEOFF_STEM);
    let mut out = write_figure(&stem, 1, &|r| render_tradeoff(&chart, r), &|r| {
        render_tradeoff(&chart, r)
    })?;
    let csv_path = stem.with_extension("csv");
    let text = tradeoff_csv(table, x, y, &chart.points, &chart.front);
    let mut set = crate::output::OutputSet::new();
    set.add(crate::output::finished(&csv_path, text.as_bytes())?);
    set.commit()?;
    out.push(csv_path);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A table with comfort columns that are not all finite is not said to lack `[comfort]`
    /// points; one without comfort columns is.
    #[test]
    fn missing_default_x_is_explained_by_what_the_table_has() {
        let table = |names: &[&str], cells: &[Option<f64>]| SweepTable {
            path: PathBuf::from("sw/sweep.csv"),
            scenario: "s".into(),
            names: names.iter().map(|n| n.to_string()).collect(),
            axes: Vec::new(),
            rows: (0..2)
                .map(|line| Row {
                    line,
                    case: line,
                    label: String::new(),
                    values: cells.to_vec(),
                })
                .collect(),
            failed: 0,
        };
        let inf = table(&["status", "comfort.driver.av"], &[None, None]);
        assert!(inf.default_x().is_none());
        let why = inf.no_default_x_reason();
        assert!(
            why.contains("comfort.driver.av") && why.contains("not finite"),
            "{why}"
        );
        assert!(!why.contains("no [comfort] points"), "{why}");
        let none = table(&["status", "ldc_max"], &[None, Some(1.0)]);
        assert!(none.no_default_x_reason().contains("no [comfort] points"));
    }

    #[test]
    fn units_come_from_the_metric_tables() {
        assert_eq!(unit_of("wheels.3.dynamic_load_coefficient"), Some("-"));
        assert_eq!(unit_of("wheels.1.min_load_n"), Some("N"));
        assert_eq!(unit_of("travel.3.max_extension_m"), Some("m"));
        assert_eq!(unit_of("theta2_amplitude"), Some("rad"));
        assert_eq!(unit_of("xp_max"), Some("m"));
        assert_eq!(unit_of("comfort.driver.av"), Some("m/s^2"));
        assert_eq!(unit_of("case"), None);
        assert!(WHEEL_METRICS
            .iter()
            .any(|m| m.name == DYNAMIC_LOAD_COEFFICIENT));
    }

    #[test]
    fn comfort_totals_and_abbreviations() {
        assert!(is_comfort_total("comfort.driver.av"));
        assert!(!is_comfort_total("comfort.driver.z.aw"));
        assert!(!is_comfort_total("comfort..av"));
        let abbr: Vec<String> = AxisKind::ALL.into_iter().map(axis_abbreviation).collect();
        assert_eq!(abbr, ["s", "d", "fs", "rs", "fd", "rd"]);
    }
}
