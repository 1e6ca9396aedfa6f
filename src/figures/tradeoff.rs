//! The comfort vs road-holding trade-off of a sweep: every successful case as a point of two
//! `sweep.csv` columns (by default the first seat point's total vibration value against the
//! largest dynamic load coefficient of the four wheels), labelled by its factors, with the
//! Pareto front of the cases that minimise both.

use super::plot::{draw, Figure, Panel, Series};
use crate::error::{Error, Result};
use crate::metrics::{Unit, DOF_METRICS, TRAVEL_METRICS, WHEEL_METRICS};
use crate::model::DOF_NAMES;
use crate::sweep::{AxisKind, CaseReader, CaseStatus, Param};
use std::path::{Path, PathBuf};

/// The sweep's table of results.
pub const SWEEP_CSV: &str = "sweep.csv";
/// The sweep's header (scenario and axes).
pub const SWEEP_JSON: &str = "sweep.json";
/// The `sweep.csv` column of a case's status.
const STATUS: &str = "status";
/// With at most this many cases every case is labelled; with more, only the Pareto-optimal.
pub const LABEL_ALL_MAX: usize = 12;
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
            rows.push(Row {
                line,
                label,
                values,
            });
        }
        Ok(SweepTable {
            path,
            scenario: header.scenario.clone(),
            names,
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

/// Draw `dir/tradeoff.{png,svg}`: `y` against `x` over the successful cases of `table`, each
/// labelled by its factors (only the Pareto-optimal ones when there are more than
/// [`LABEL_ALL_MAX`]), and the Pareto front minimising both as a line.
pub fn tradeoff_figure(
    table: &SweepTable,
    x: &Measure,
    y: &Measure,
    dir: &Path,
) -> Result<Vec<PathBuf>> {
    let xs = table.values(x)?;
    let ys = table.values(y)?;
    let points: Vec<(f64, f64)> = xs.into_iter().zip(ys).collect();
    let labels = table.labels();
    let front = pareto_front(&points);
    let label_all = points.len() <= LABEL_ALL_MAX;
    let case_labels = if label_all {
        labels.iter().map(|l| l.to_string()).collect()
    } else {
        Vec::new()
    };
    let front_points: Vec<(f64, f64)> = front.iter().map(|&i| points[i]).collect();
    let front_labels = if label_all {
        Vec::new()
    } else {
        front.iter().map(|&i| labels[i].to_string()).collect()
    };
    let failed = match table.failed_cases() {
        0 => String::new(),
        n => format!(", {n} failed left out"),
    };
    let fig = Figure {
        title: format!(
            "{}: trade-off over {} cases{failed} (Pareto front minimising both)",
            table.scenario(),
            points.len()
        ),
        x_label: x.label(),
        log_x: false,
        panels: vec![Panel {
            y_label: y.label(),
            series: vec![
                Series::markers("cases", points, case_labels),
                Series::line("Pareto front", front_points.clone()),
                Series::markers("Pareto-optimal cases", front_points, front_labels),
            ],
            log_y: false,
            include_zero: false,
        }],
    };
    draw(&fig, &dir.join("tradeoff"))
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
            rows: (0..2)
                .map(|line| Row {
                    line,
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
