//! Numeric CSV tables with a fixed header: the one reader behind suspension curves and road
//! profiles, so both report malformed input the same way (source, line, what was expected).

use crate::error::{Error, Result};
use crate::numtext;

/// A validated numeric table: `columns[j][i]` is row `i` of column `j`. The first column is
/// strictly increasing and every value is finite.
#[derive(Debug, Clone)]
pub(crate) struct Table {
    pub columns: Vec<Vec<f64>>,
}

/// A CSV reader as every numeric table of vdyn is read: a header row, cells trimmed, `#` lines
/// are comments, rows of any length (their length is checked by the caller, with the line).
pub(crate) fn reader<R: std::io::Read>(r: R) -> csv::Reader<R> {
    csv::ReaderBuilder::new()
        .has_headers(true)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .flexible(true)
        .from_reader(r)
}

/// Parse `text` as CSV whose header is `required` followed by up to `optional.len()` of
/// `optional` columns, in that order. `source_name` names the file in messages.
pub(crate) fn parse(
    source_name: &str,
    text: &str,
    required: &[&str],
    optional: &[&str],
) -> Result<Table> {
    let err = |row: Option<usize>, message: String| Error::Table {
        source_name: source_name.to_string(),
        row,
        message,
    };
    let mut reader = reader(text.as_bytes());
    let headers = reader
        .headers()
        .map_err(|e| err(Some(1), format!("cannot read the header: {e}")))?
        .clone();
    let ncols = headers.len();
    let header_ok = ncols >= required.len()
        && ncols <= required.len() + optional.len()
        && headers
            .iter()
            .zip(required.iter().chain(optional.iter()))
            .all(|(h, want)| h == *want);
    if !header_ok {
        return Err(err(
            Some(1),
            format!(
                "header is `{}`, expected `{}`{}",
                headers.iter().collect::<Vec<_>>().join(","),
                required.join(","),
                if optional.is_empty() {
                    String::new()
                } else {
                    format!(" (optionally followed by `{}`)", optional.join(","))
                }
            ),
        ));
    }
    let mut columns = vec![Vec::new(); ncols];
    let mut lines = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| {
            let line = e.position().map(|p| p.line() as usize);
            err(line, format!("cannot read the row: {e}"))
        })?;
        let line = record.position().map(|p| data_line(text, p));
        lines.push(line);
        if record.len() != ncols {
            return Err(err(
                line,
                format!("has {} cells, expected {ncols}", record.len()),
            ));
        }
        for (j, cell) in record.iter().enumerate() {
            let value: f64 = cell.parse().map_err(|_| {
                err(
                    line,
                    format!(
                        "`{}` = `{cell}` is not a number",
                        headers.get(j).unwrap_or("?")
                    ),
                )
            })?;
            if !value.is_finite() {
                return Err(err(
                    line,
                    format!(
                        "`{}` = `{cell}` is not finite",
                        headers.get(j).unwrap_or("?")
                    ),
                ));
            }
            if j == 0 {
                if let Some(&prev) = columns[0].last() {
                    if value <= prev {
                        return Err(err(
                            line,
                            format!(
                                "`{}` must be strictly increasing, but {} follows {}",
                                headers.get(0).unwrap_or("?"),
                                numtext::cell(value),
                                numtext::cell(prev)
                            ),
                        ));
                    }
                }
            }
            columns[j].push(value);
        }
    }
    if columns[0].len() < 2 {
        return Err(err(
            None,
            format!(
                "has {} data row(s), at least 2 are needed",
                columns[0].len()
            ),
        ));
    }
    for j in 1..ncols {
        if let Some((i, reason)) = overflowing_segment(&columns[0], &columns[j]) {
            let name = |k: usize| headers.get(k).unwrap_or("?").to_string();
            let at = |k: usize| lines[k].map_or(String::from("?"), |l| l.to_string());
            return Err(err(
                lines[i + 1],
                format!(
                    "the segment between lines {} and {} (`{}` {} -> {} over `{}` {} -> {}) \
                     cannot be evaluated in double precision: {reason}",
                    at(i),
                    at(i + 1),
                    name(j),
                    numtext::cell(columns[j][i]),
                    numtext::cell(columns[j][i + 1]),
                    name(0),
                    numtext::cell(columns[0][i]),
                    numtext::cell(columns[0][i + 1]),
                ),
            ));
        }
    }
    Ok(Table { columns })
}

/// The first `i` whose segment from point `i` to `i + 1` cannot be evaluated in double
/// precision, and why: the span of its abscissae or its slope overflows (1e300 over 1e-300), or
/// its line, `intercept + slope q` as every evaluation computes it, overflows at one of its own
/// points. Such a table would give infinite or NaN forces.
fn overflowing_segment(x: &[f64], y: &[f64]) -> Option<(usize, &'static str)> {
    (0..x.len().saturating_sub(1)).find_map(|i| {
        let (dx, dy) = (x[i + 1] - x[i], y[i + 1] - y[i]);
        let slope = dy / dx;
        let intercept = y[i] - slope * x[i];
        let reason = if !dx.is_finite() || !dy.is_finite() {
            "the difference of its values overflows"
        } else if !slope.is_finite() {
            "its slope overflows"
        } else if !(intercept.is_finite()
            && (intercept + slope * x[i]).is_finite()
            && (intercept + slope * x[i + 1]).is_finite())
        {
            "its line, extended to 0 as it is evaluated, overflows"
        } else {
            return None;
        };
        Some((i, reason))
    })
}

/// The 1-based line of the record read from `pos`: the reader reports where it started
/// reading, before the comment (`#`) and empty lines it skips, so those are skipped here too.
fn data_line(text: &str, pos: &csv::Position) -> usize {
    let mut line = pos.line() as usize;
    let rest = text.get(pos.byte() as usize..).unwrap_or("");
    for l in rest.split('\n') {
        let l = l.strip_suffix('\r').unwrap_or(l);
        if !(l.is_empty() || l.starts_with('#')) {
            break;
        }
        line += 1;
    }
    line
}

/// The rules of [`parse`] for points given in memory: same length, at least two, all finite,
/// x strictly increasing. Messages name the 1-based point.
pub(crate) fn check_points(source_name: &str, x: &[f64], y: &[f64]) -> Result<()> {
    let err = |message: String| Error::Table {
        source_name: source_name.to_string(),
        row: None,
        message,
    };
    if x.len() != y.len() {
        return Err(err(format!(
            "{} x values but {} y values",
            x.len(),
            y.len()
        )));
    }
    if x.len() < 2 {
        return Err(err(format!(
            "has {} point(s), at least 2 are needed",
            x.len()
        )));
    }
    for (i, (a, b)) in x.iter().zip(y).enumerate() {
        if !a.is_finite() || !b.is_finite() {
            return Err(err(format!(
                "point {} ({}, {}) is not finite",
                i + 1,
                numtext::cell(*a),
                numtext::cell(*b)
            )));
        }
        if i > 0 && *a <= x[i - 1] {
            return Err(err(format!(
                "x must be strictly increasing at point {}",
                i + 1
            )));
        }
    }
    if let Some((i, reason)) = overflowing_segment(x, y) {
        return Err(err(format!(
            "the segment between points {} ({}, {}) and {} ({}, {}) cannot be evaluated in \
             double precision: {reason}",
            i + 1,
            numtext::cell(x[i]),
            numtext::cell(y[i]),
            i + 2,
            numtext::cell(x[i + 1]),
            numtext::cell(y[i + 1])
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn msg(r: Result<Table>) -> String {
        r.unwrap_err().to_string()
    }

    /// A segment whose slope (1e300 over 1e-300), span of values, or line overflows is
    /// refused with its lines and the reason, in a file and in memory; steep but representable
    /// segments are kept. Lines are counted past comment lines.
    #[test]
    fn segments_that_overflow_double_precision_are_refused() {
        let parts = |text: &str| msg(parse("s.csv", text, &["a", "b"], &[]));
        let m = parts("a,b\n0,0\n1e-300,1e300\n1,1e300\n");
        assert!(
            m.contains("s.csv, line 3:")
                && m.contains("between lines 2 and 3")
                && m.contains("`b` 0 -> 1e300 over `a` 0 -> 1e-300")
                && m.contains("its slope overflows"),
            "{m}"
        );
        // A comment line between the rows: the lines are those of the file.
        let m = parts("a,b\n0,0\n# c\n\n1e-300,1e300\n");
        assert!(
            m.contains("line 5:") && m.contains("between lines 2 and 5"),
            "{m}"
        );
        // Finite slope and intercept, but the line overflows at the second point.
        let m = parts("a,b\n1,0\n3,1.5e308\n");
        assert!(m.contains("extended to 0"), "{m}");
        // Finite slope, the intercept overflows.
        let m = parts("a,b\n1e300,0\n1.00001e300,1e305\n");
        assert!(m.contains("extended to 0"), "{m}");
        // The span of the abscissae overflows.
        let m = parts("a,b\n-1e308,0\n1e308,1\n");
        assert!(m.contains("difference of its values overflows"), "{m}");
        assert!(parse("s.csv", "a,b\n0,0\n1e-9,1e6\n", &["a", "b"], &[]).is_ok());
        let e = check_points("p", &[0.0, 1e-300], &[0.0, 1e300]).unwrap_err();
        assert!(
            e.to_string()
                .contains("points 1 (0, 0) and 2 (1e-300, 1e300)"),
            "{e}"
        );
        assert!(check_points("p", &[0.0, 1.0], &[-1e300, 1e300]).is_ok());
    }

    /// A row error after a comment line names the row's own line.
    #[test]
    fn row_errors_after_comment_lines_name_their_own_line() {
        let m = msg(parse(
            "s.csv",
            "a,b\n0,0\n# c\n# d\nx,1\n",
            &["a", "b"],
            &[],
        ));
        assert!(m.contains("line 5"), "{m}");
        let m = msg(parse("s.csv", "a,b\n1,0\n#\n0.5,1\n", &["a", "b"], &[]));
        assert!(m.contains("line 4") && m.contains("0.5 follows 1"), "{m}");
    }

    #[test]
    fn reads_required_and_optional_columns() {
        let t = parse("p.csv", "a,b,c\n0,1,2\n1,3,4\n", &["a", "b"], &["c"]).unwrap();
        assert_eq!(
            t.columns,
            vec![vec![0.0, 1.0], vec![1.0, 3.0], vec![2.0, 4.0]]
        );
        let t = parse("p.csv", "a,b\n0,1\n1,3\n", &["a", "b"], &["c"]).unwrap();
        assert_eq!(t.columns.len(), 2);
    }

    #[test]
    fn names_the_line_of_a_bad_cell() {
        let m = msg(parse("s.csv", "a,b\n0,1\n1,x\n", &["a", "b"], &[]));
        assert!(
            m.contains("s.csv, line 3") && m.contains("`b` = `x`"),
            "{m}"
        );
        let m = msg(parse("s.csv", "a,b\n0,1\n1,NaN\n", &["a", "b"], &[]));
        assert!(m.contains("line 3") && m.contains("not finite"), "{m}");
        let m = msg(parse("s.csv", "a,b\n0,1\n0,2\n", &["a", "b"], &[]));
        assert!(
            m.contains("line 3") && m.contains("strictly increasing"),
            "{m}"
        );
        let m = msg(parse("s.csv", "a,b\n0,1\n", &["a", "b"], &[]));
        assert!(m.contains("at least 2"), "{m}");
        let m = msg(parse("s.csv", "x,y\n0,1\n1,2\n", &["a", "b"], &[]));
        assert!(m.contains("line 1") && m.contains("expected `a,b`"), "{m}");
        let m = msg(parse("s.csv", "a,b\n0,1\n1,2,3\n", &["a", "b"], &[]));
        assert!(m.contains("line 3") && m.contains("3 cells"), "{m}");
    }
}
