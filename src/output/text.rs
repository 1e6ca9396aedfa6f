//! Numbers in terminal text: at most [`TEXT_DIGITS`] significant digits, so that a value
//! computed from others reads as written (`255.25`, not `255.25000000000003`). Files keep the
//! shortest text that reads back to the same `f64` ([`super::columns::number_cell`]).

/// Significant digits of a number in terminal text.
pub const TEXT_DIGITS: usize = 6;

/// `x` with at most [`TEXT_DIGITS`] significant digits, trailing zeros dropped: plain decimals
/// for magnitudes in [1e-4, 1e6) (`255.25`, `0.0349446`, `200000`), exponent form outside
/// (`1.5e6`, `2.5e-7`); `0` for zero (never `-0`), and `NaN`, `inf`, `-inf` as Rust writes them.
pub fn num(x: f64) -> String {
    if !x.is_finite() {
        return x.to_string();
    }
    if x == 0.0 {
        return "0".into();
    }
    // The exponent of the value rounded to TEXT_DIGITS digits (9.999996e5 rounds to 1e6).
    let rounded: f64 = format!("{x:.*e}", TEXT_DIGITS - 1).parse().unwrap_or(x);
    let e = rounded.abs().log10().floor() as i32;
    if (-4..6).contains(&e) {
        let decimals = (TEXT_DIGITS as i32 - 1 - e).max(0) as usize;
        trim_zeros(format!("{rounded:.decimals$}"))
    } else {
        let s = format!("{x:.*e}", TEXT_DIGITS - 1);
        match s.split_once('e') {
            Some((mantissa, exp)) => format!("{}e{exp}", trim_zeros(mantissa.to_string())),
            None => s,
        }
    }
}

/// `s` without the zeros that end its decimals, nor a bare `.`.
fn trim_zeros(s: String) -> String {
    if !s.contains('.') {
        return s;
    }
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}
