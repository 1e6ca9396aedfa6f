//! Reading a run's history (`history.csv` or `history.npy`) back for its figures, and picking
//! its series by column name.

use super::plot::Series;
use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// Largest number of points drawn per line; longer histories are decimated evenly.
pub const MAX_POINTS: usize = 20_000;

/// A reader of a history's rows, one at a time (see [`scan`]).
pub trait RowVisitor {
    /// The column names, in file order, before any row (the first is `t`).
    fn header(&mut self, names: &[String]) -> Result<()>;
    /// Data row `k` (0-based) of `total`; every value is finite.
    fn row(&mut self, k: usize, total: usize, values: &[f64]) -> Result<()>;
}

/// Read the history at `path` (`.npy` by its extension, CSV otherwise) row by row into
/// `visitor`, every row at full resolution. A cell that is not a finite number is an error
/// naming the line (CSV) or the row (npy); so is a history without rows or without a leading
/// `t` column.
pub fn scan(path: &Path, visitor: &mut dyn RowVisitor) -> Result<()> {
    let err = |row: Option<usize>, message: String| Error::Table {
        source_name: path.display().to_string(),
        row,
        message,
    };
    let rows = if path.extension().is_some_and(|e| e == "npy") {
        scan_npy(path, &err, visitor)?
    } else {
        scan_csv(path, &err, visitor)?
    };
    if rows == 0 {
        return Err(err(None, "not a vdyn history (no rows)".into()));
    }
    Ok(())
}

/// The header check shared by both formats: a history's first column is `t`.
fn check_header(
    names: &[String],
    err: &dyn Fn(Option<usize>, String) -> Error,
    visitor: &mut dyn RowVisitor,
) -> Result<()> {
    if names.first().map(String::as_str) != Some("t") {
        return Err(err(
            None,
            "not a vdyn history (its first column is not `t`)".into(),
        ));
    }
    visitor.header(names)
}

/// Returns the number of rows.
fn scan_npy(
    path: &Path,
    err: &dyn Fn(Option<usize>, String) -> Error,
    visitor: &mut dyn RowVisitor,
) -> Result<usize> {
    let bytes = std::fs::read(path).map_err(|error| Error::Read {
        path: path.to_path_buf(),
        error,
    })?;
    let h = crate::output::parse_npy(&bytes).map_err(|m| err(None, m))?;
    check_header(&h.names, err, visitor)?;
    let ncols = h.names.len();
    let total = h.values.len() / ncols;
    for (k, r) in h.values.chunks_exact(ncols).enumerate() {
        if let Some(j) = r.iter().position(|v| !v.is_finite()) {
            return Err(err(
                None,
                format!(
                    "row {} (counted from 1), column `{}`: {} is not a finite number",
                    k + 1,
                    h.names[j],
                    r[j]
                ),
            ));
        }
        poll(k)?;
        visitor.row(k, total, r)?;
    }
    Ok(total)
}

/// Returns the number of rows.
fn scan_csv(
    path: &Path,
    err: &dyn Fn(Option<usize>, String) -> Error,
    visitor: &mut dyn RowVisitor,
) -> Result<usize> {
    let text = crate::error::read_text(path)?;
    let total = text.lines().count().saturating_sub(1);
    let csv_err = |e: csv::Error| {
        let line = e.position().map(|p| p.line() as usize);
        err(line, e.to_string())
    };
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let names: Vec<String> = r
        .headers()
        .map_err(csv_err)?
        .iter()
        .map(String::from)
        .collect();
    check_header(&names, err, visitor)?;
    let mut rows = 0;
    let mut row = Vec::with_capacity(names.len());
    for (k, rec) in r.records().enumerate() {
        let rec = rec.map_err(csv_err)?;
        // Every cell is checked, kept row or not: a damaged file is reported, not thinned.
        let line = rec.position().map(|p| p.line() as usize);
        row.clear();
        for (cell, name) in rec.iter().zip(&names) {
            match cell.trim().parse::<f64>() {
                Ok(v) if v.is_finite() => row.push(v),
                _ => {
                    return Err(err(
                        line,
                        format!("column `{name}`: `{cell}` is not a finite number"),
                    ))
                }
            }
        }
        poll(k)?;
        visitor.row(k, total, &row)?;
        rows += 1;
    }
    Ok(rows)
}

/// Stop reading at a signal: a history of millions of rows takes seconds to read.
fn poll(k: usize) -> Result<()> {
    if k.is_multiple_of(1 << 14) {
        crate::interrupt::check()?;
    }
    Ok(())
}

/// Whether row `k` of `total` is kept so that at most [`MAX_POINTS`] remain (every n-th row,
/// and the last).
fn keep(k: usize, total: usize) -> bool {
    let every = total.div_ceil(MAX_POINTS).max(1);
    k.is_multiple_of(every) || k + 1 == total
}

/// The columns of a history (`history.csv` or `history.npy`), decimated to at most
/// [`MAX_POINTS`] rows. Every value is finite and the first column is the time `t`.
pub struct History {
    path: PathBuf,
    names: Vec<String>,
    /// `rows[k][j]`: column j of kept row k.
    rows: Vec<Vec<f64>>,
}

/// Collects the kept rows of a [`History`].
#[derive(Default)]
struct Keeper {
    names: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl RowVisitor for Keeper {
    fn header(&mut self, names: &[String]) -> Result<()> {
        self.names = names.to_vec();
        Ok(())
    }

    fn row(&mut self, k: usize, total: usize, values: &[f64]) -> Result<()> {
        if keep(k, total) {
            self.rows.push(values.to_vec());
        }
        Ok(())
    }
}

impl History {
    /// Read `path` (`.npy` by its extension, CSV otherwise), keeping every n-th row so that at
    /// most [`MAX_POINTS`] remain. A cell that is not a finite number is an error naming the
    /// line (CSV) or the row (npy); so is a history without rows or without a leading `t`
    /// column.
    pub fn read(path: &Path) -> Result<History> {
        let mut keeper = Keeper::default();
        scan(path, &mut keeper)?;
        Ok(History {
            path: path.to_path_buf(),
            names: keeper.names,
            rows: keeper.rows,
        })
    }

    /// The file this history was read from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Column names, in file order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Whether the history has column `name`.
    pub fn has(&self, name: &str) -> bool {
        self.names.iter().any(|n| n == name)
    }

    /// Number of rows kept.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// True when no row was kept (never, for a history that [`History::read`] accepted).
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// The first and last time of the history, s.
    pub fn time_span(&self) -> (f64, f64) {
        // `t` is column 0 ([`scan`] checks it).
        let t = |r: Option<&Vec<f64>>| r.and_then(|r| r.first().copied()).unwrap_or(0.0);
        (t(self.rows.first()), t(self.rows.last()))
    }

    /// Index of column `name`, or [`Error::MissingColumn`] naming this history's file.
    pub fn column(&self, name: &str) -> Result<usize> {
        self.names
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| Error::MissingColumn {
                path: self.path.clone(),
                column: name.to_string(),
            })
    }

    /// Column `name` against the time `t`, with legend entry `label`. A column the history
    /// lacks is [`Error::MissingColumn`].
    pub fn series(&self, name: &str, label: &str) -> Result<Series> {
        let t = self.column("t")?;
        let j = self.column(name)?;
        Ok(Series::line(
            label,
            self.rows.iter().map(|r| (r[t], r[j])).collect(),
        ))
    }
}
