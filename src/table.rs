//! Numeric CSV tables with a fixed header: the one reader behind suspension curves and road
//! profiles, so both report malformed input the same way (source, line, what was expected).

use crate::error::{Error, Result};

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
    for record in reader.records() {
        let record = record.map_err(|e| {
            let line = e.position().map(|p| p.line() as usize);
            err(line, format!("cannot read the row: {e}"))
        })?;
        let line = record.position().map(|p| p.line() as usize);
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
                                "`{}` must be strictly increasing, but {value} follows {prev}",
                                headers.get(0).unwrap_or("?")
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
    Ok(Table { columns })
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
            return Err(err(format!("point {} ({a}, {b}) is not finite", i + 1)));
        }
        if i > 0 && *a <= x[i - 1] {
            return Err(err(format!(
                "x must be strictly increasing at point {}",
                i + 1
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn msg(r: Result<Table>) -> String {
        r.unwrap_err().to_string()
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
