//! The `.npy` history: NumPy format version 1.0, a one-dimensional structured array with one
//! little-endian f64 field per history column.

/// The `.npy` (format version 1.0) header of a history of `rows` rows: magic, version, header
/// length, then the array description padded with spaces so that the data starts at a multiple
/// of 64 bytes (to the same length whatever the row count).
pub(crate) fn npy_header(columns: &[String], rows: u64) -> Vec<u8> {
    let dict = |rows: u64| {
        let fields: Vec<String> = columns.iter().map(|c| format!("('{c}', '<f8')")).collect();
        format!(
            "{{'descr': [{}], 'fortran_order': False, 'shape': ({rows},), }}",
            fields.join(", ")
        )
    };
    // Room for the longest row count; the total length is a multiple of 64 as the format asks.
    let longest = 10 + dict(u64::MAX).len() + 1;
    let total = longest.div_ceil(64) * 64;
    let mut text = dict(rows);
    text.extend(std::iter::repeat_n(' ', total - 10 - 1 - text.len()));
    text.push('\n');
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    out.extend_from_slice(&(text.len() as u16).to_le_bytes());
    out.extend_from_slice(text.as_bytes());
    out
}

/// A history read back from a `.npy` file written by [`HistoryWriter`].
pub struct NpyHistory {
    /// Column names.
    pub names: Vec<String>,
    /// Row-major values, `names.len()` per row.
    pub values: Vec<f64>,
}

/// Parse a `.npy` history: a one-dimensional structured array whose fields are all
/// little-endian f64. Errors say what was expected.
pub fn parse_npy(bytes: &[u8]) -> std::result::Result<NpyHistory, String> {
    let rest = bytes
        .strip_prefix(b"\x93NUMPY")
        .ok_or("not a .npy file (no \\x93NUMPY magic)")?;
    let (len, rest) = match rest {
        [1, _, a, b, rest @ ..] => (u16::from_le_bytes([*a, *b]) as usize, rest),
        [2 | 3, _, a, b, c, d, rest @ ..] => (u32::from_le_bytes([*a, *b, *c, *d]) as usize, rest),
        _ => return Err("unsupported .npy version (expected 1, 2 or 3)".into()),
    };
    if rest.len() < len {
        return Err("truncated .npy header".into());
    }
    let (header, data) = rest.split_at(len);
    let header = std::str::from_utf8(header).map_err(|_| "the .npy header is not text")?;
    if !header.contains("'fortran_order': False") {
        return Err("expected 'fortran_order': False in the .npy header".into());
    }
    let descr = header
        .split_once("'descr': [")
        .and_then(|(_, d)| d.split_once(']'))
        .ok_or("expected a structured 'descr': [...] in the .npy header")?
        .0;
    let mut names = Vec::new();
    for field in descr.split("),").map(str::trim).filter(|f| !f.is_empty()) {
        let f = field.trim_start_matches('(').trim_end_matches(')');
        let (name, ty) = f
            .split_once(',')
            .ok_or_else(|| format!("cannot read the field `{field}`"))?;
        if ty.trim() != "'<f8'" {
            return Err(format!(
                "field {} has type {}, expected '<f8'",
                name.trim(),
                ty.trim()
            ));
        }
        names.push(name.trim().trim_matches('\'').to_string());
    }
    let rows: usize = header
        .split_once("'shape': (")
        .and_then(|(_, s)| s.split_once(",)"))
        .and_then(|(n, _)| n.trim().parse().ok())
        .ok_or("expected a one-dimensional 'shape': (N,) in the .npy header")?;
    let expected = rows
        .checked_mul(names.len() * 8)
        .ok_or("the .npy shape is too large")?;
    if names.is_empty() || data.len() != expected {
        return Err(format!(
            "the .npy header promises {rows} rows of {} columns ({expected} bytes), the file holds {} bytes",
            names.len(),
            data.len()
        ));
    }
    let values = data
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().expect("8-byte chunk")))
        .collect();
    Ok(NpyHistory { names, values })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn npy_header_length_is_a_multiple_of_64_whatever_the_row_count() {
        let names = super::super::columns::Layout::fixed().names().to_vec();
        let small = npy_header(&names, 0);
        let large = npy_header(&names, u64::MAX);
        assert_eq!(small.len(), large.len());
        assert_eq!(small.len() % 64, 0);
        assert_eq!(*small.last().unwrap(), b'\n');
        let len = u16::from_le_bytes([small[8], small[9]]) as usize;
        assert_eq!(len + 10, small.len());
    }

    #[test]
    fn malformed_npy_is_an_error_not_a_panic() {
        let good = npy_header(super::super::columns::Layout::fixed().names(), 3);
        for bad in [&b""[..], &b"\x93NUMPY"[..], &good[..20], &good[..]] {
            assert!(parse_npy(bad).is_err());
        }
    }
}
