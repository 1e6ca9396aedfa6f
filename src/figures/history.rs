//! Reading a run's history (`history.csv` or `history.npy`) back for its figures, and picking
//! its series by column name.

use super::plot::Series;
use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// Largest number of points drawn per line; longer histories are decimated evenly.
pub const MAX_POINTS: usize = 20_000;

/// The columns of a history (`history.csv` or `history.npy`), decimated to at most
/// [`MAX_POINTS`] rows. Every value is finite and the first column is the time `t`.
pub struct History {
    path: PathBuf,
    names: Vec<String>,
    /// `rows[k][j]`: column j of kept row k.
    rows: Vec<Vec<f64>>,
}

impl History {
    /// Read `path` (`.npy` by its extension, CSV otherwise), keeping every n-th row so that at
    /// most [`MAX_POINTS`] remain. A cell that is not a finite number is an error naming the
    /// line (CSV) or the row (npy); so is a history without rows or without a leading `t`
    /// column.
    pub fn read(path: &Path) -> Result<History> {
        let err = |row: Option<usize>, message: String| Error::Table {
            source_name: path.display().to_string(),
            row,
            message,
        };
        let (names, rows) = if path.extension().is_some_and(|e| e == "npy") {
            Self::read_npy(path, &err)?
        } else {
            Self::read_csv(path, &err)?
        };
        if names.first().map(String::as_str) != Some("t") {
            return Err(err(
                None,
                "not a vdyn history (its first column is not `t`)".into(),
            ));
        }
        if rows.is_empty() {
            return Err(err(None, "not a vdyn history (no rows)".into()));
        }
        Ok(History {
            path: path.to_path_buf(),
            names,
            rows,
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

    /// Number of rows kept.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// True when no row was kept (never, for a history that [`History::read`] accepted).
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// Whether row `k` of `total` is kept.
    fn keep(k: usize, total: usize) -> bool {
        let every = total.div_ceil(MAX_POINTS).max(1);
        k.is_multiple_of(every) || k + 1 == total
    }

    fn read_npy(
        path: &Path,
        err: &dyn Fn(Option<usize>, String) -> Error,
    ) -> Result<(Vec<String>, Vec<Vec<f64>>)> {
        let bytes = std::fs::read(path).map_err(|error| Error::Read {
            path: path.to_path_buf(),
            error,
        })?;
        let h = crate::output::parse_npy(&bytes).map_err(|m| err(None, m))?;
        let ncols = h.names.len();
        if ncols == 0 {
            return Ok((h.names, Vec::new()));
        }
        let total = h.values.len() / ncols;
        let mut rows = Vec::new();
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
            if Self::keep(k, total) {
                rows.push(r.to_vec());
            }
        }
        Ok((h.names, rows))
    }

    fn read_csv(
        path: &Path,
        err: &dyn Fn(Option<usize>, String) -> Error,
    ) -> Result<(Vec<String>, Vec<Vec<f64>>)> {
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
        let mut rows = Vec::new();
        for (k, rec) in r.records().enumerate() {
            let rec = rec.map_err(csv_err)?;
            // Every cell is checked, kept row or not: a damaged file is reported, not thinned.
            let line = rec.position().map(|p| p.line() as usize);
            let row = rec
                .iter()
                .zip(&names)
                .map(|(cell, name)| match cell.trim().parse::<f64>() {
                    Ok(v) if v.is_finite() => Ok(v),
                    _ => Err(err(
                        line,
                        format!("column `{name}`: `{cell}` is not a finite number"),
                    )),
                })
                .collect::<Result<Vec<f64>>>()?;
            if Self::keep(k, total) {
                rows.push(row);
            }
        }
        Ok((names, rows))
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
        Ok(Series {
            name: label.to_string(),
            points: self.rows.iter().map(|r| (r[t], r[j])).collect(),
        })
    }
}
