//! Numbers as text, for every writer: one leaf with no dependencies in the crate.
//!
//! - [`cell`]: the shortest text that reads back to the same `f64`, plain or in exponent form
//!   by magnitude (`summary.csv`, numbers quoted in messages);
//! - [`Shortest`]: the shortest round-trip text as the bulk CSV writers write it, many numbers
//!   a second into one reused buffer (`history.csv`, `sweep.csv`, `spectral.csv`, `frf.csv`);
//! - [`num`]: at most [`TEXT_DIGITS`] significant digits for people, so that a value computed
//!   from others reads as written (`255.25`, not `255.25000000000003`);
//! - [`plain`], [`fixed`] and [`scientific`]: Rust's decimals, so many decimals, or
//!   `<mantissa>e<exponent>`, without trailing zeros: what [`num`] and the figures' tick labels
//!   are written with.

/// Below this magnitude (and above 0) a `summary.csv` number is written in exponent form: its
/// plain form would start with seven or more zeros (`0.0000000000000000007328345303975491`).
pub const EXPONENT_BELOW: f64 = 1e-7;
/// From this magnitude on a `summary.csv` number is written in exponent form: its plain form
/// would have 16 or more digits before the point.
pub const EXPONENT_FROM: f64 = 1e15;

/// A number as `summary.csv` writes it: the shortest text that reads back to the same `f64`
/// (Rust's, Python's `float()` and pandas agree on it), in plain decimals, or in exponent form
/// (`7.328345303975491e-19`, `2.5e15`) when its magnitude is below [`EXPONENT_BELOW`] or at
/// least [`EXPONENT_FROM`]. Not finite values are written as Rust writes them (`NaN`, `inf`).
pub fn cell(x: f64) -> String {
    let a = x.abs();
    if x != 0.0 && a.is_finite() && !(EXPONENT_BELOW..EXPONENT_FROM).contains(&a) {
        format!("{x:e}")
    } else {
        x.to_string()
    }
}

/// The shortest round-trip text of numbers written in bulk (zmij's, faster than [`cell`] and
/// `Display`): plain decimals for ordinary magnitudes, exponent form for small and large ones.
/// One buffer, reused for every number.
#[derive(Default)]
pub struct Shortest(zmij::Buffer);

impl Shortest {
    /// A buffer for writing numbers.
    pub fn new() -> Shortest {
        Shortest(zmij::Buffer::new())
    }

    /// `x` as text; `NaN`, `inf` and `-inf` for values that are not finite.
    #[inline(always)]
    pub fn format(&mut self, x: f64) -> &str {
        self.0.format(x)
    }

    /// `x` as text, for a finite `x` (what a non-finite one gives is unspecified).
    #[inline(always)]
    pub fn format_finite(&mut self, x: f64) -> &str {
        self.0.format_finite(x)
    }
}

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
        fixed(rounded, (TEXT_DIGITS as i32 - 1 - e).max(0) as usize)
    } else {
        scientific(x, TEXT_DIGITS)
    }
}

/// The shortest decimal text of `x` as Rust writes it (`0.3`, `20`, `0.000001`), `-0` written
/// `0`.
pub fn plain(x: f64) -> String {
    let s = format!("{x}");
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

/// `x` with `decimals` decimals, the zeros that end them and a bare `.` dropped, `-0` written
/// `0` (`0.025`, `-1.5`, `20`).
pub fn fixed(x: f64, decimals: usize) -> String {
    let s = trim_zeros(format!("{x:.decimals$}"));
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

/// `x` as `<mantissa>e<exponent>` with at most `digits` significant digits and no trailing
/// zeros (`1e-6`, `2.5e-6`, `-1.25e5`).
pub fn scientific(x: f64, digits: usize) -> String {
    let s = format!("{:.*e}", digits.saturating_sub(1), x);
    match s.split_once('e') {
        Some((mantissa, exp)) => format!("{}e{exp}", trim_zeros(mantissa.to_string())),
        None => s,
    }
}

/// `s` without the zeros that end its decimals, nor a bare `.`.
fn trim_zeros(s: String) -> String {
    if !s.contains('.') {
        return s;
    }
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summary_numbers_switch_to_exponent_form_only_when_long() {
        // Long plain forms: exponent form with the shortest mantissa that reads back.
        let tiny = 7.328345303975491e-19;
        assert_eq!(cell(tiny), "7.328345303975491e-19");
        assert_eq!(cell(-5.074869534603667e-32), "-5.074869534603667e-32");
        assert_eq!(cell(2.5e15), "2.5e15");
        assert_eq!(cell(1e-8), "1e-8");
        // Ordinary magnitudes stay plain, as before.
        assert_eq!(cell(-0.015995), "-0.015995");
        assert_eq!(cell(0.000008213510568044756), "0.000008213510568044756");
        assert_eq!(cell(123456.5), "123456.5");
        assert_eq!(cell(0.0), "0");
        assert_eq!(cell(1e-7), "0.0000001");
        // Every form reads back to the same number.
        for x in [tiny, 2.5e15, 1e-8, 1.0 / 3.0, -1e300, 5e-324, 123456.5] {
            assert_eq!(cell(x).parse::<f64>().unwrap(), x, "{x:e}");
        }
    }
}
