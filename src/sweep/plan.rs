//! What a sweep runs: its axes, the range syntax of their values, the Cartesian product of cases
//! and the split of that product into shards.

use crate::scenario::Factors;
use serde::{Deserialize, Serialize};

/// Largest number of cases a sweep may have.
pub const MAX_CASES: usize = 1_000_000;

crate::named::named_enum! {
    /// How each case of a sweep is evaluated (`vdyn sweep --method`).
    #[derive(Default)]
    pub enum SweepMethod: "sweep method" {
        /// A time-domain run, as `vdyn run` makes it: per-DOF statistics, wheel, travel and
        /// seat metrics.
        #[default]
        Time = "time",
        /// The spectral method, as `vdyn spectral` computes it (an ISO 8608 road): r.m.s.
        /// responses, weighted comfort values and dynamic load coefficients, without a run.
        Spectral = "spectral",
    }
}

impl SweepMethod {
    /// Whether this is the time domain, the method of sweep files that do not name one.
    pub fn is_time(&self) -> bool {
        *self == SweepMethod::Time
    }
}

/// A sweep axis: which factors it multiplies.
///
/// The serde name of a kind is its [`AxisKind::name`] (a test holds them together).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AxisKind {
    /// Both springs.
    Stiffness,
    /// Both dampers.
    Damping,
    /// Front springs.
    FrontStiffness,
    /// Rear springs.
    RearStiffness,
    /// Front dampers.
    FrontDamping,
    /// Rear dampers.
    RearDamping,
}

impl AxisKind {
    /// All kinds, in the order their columns appear (whatever the order they are given in).
    pub const ALL: [AxisKind; 6] = [
        AxisKind::Stiffness,
        AxisKind::Damping,
        AxisKind::FrontStiffness,
        AxisKind::RearStiffness,
        AxisKind::FrontDamping,
        AxisKind::RearDamping,
    ];

    /// Name and description of each kind, the one table both come from.
    fn info(self) -> (&'static str, &'static str) {
        match self {
            AxisKind::Stiffness => ("stiffness", "Stiffness factors for both axles"),
            AxisKind::Damping => ("damping", "Damping factors for both axles"),
            AxisKind::FrontStiffness => (
                "front_stiffness",
                "Front stiffness factors (multiply the global ones)",
            ),
            AxisKind::RearStiffness => ("rear_stiffness", "Rear stiffness factors"),
            AxisKind::FrontDamping => ("front_damping", "Front damping factors"),
            AxisKind::RearDamping => ("rear_damping", "Rear damping factors"),
        }
    }

    /// Name of the kind (`front_stiffness`): its column in `sweep.csv` and its key in
    /// `sweep.json`.
    pub fn name(self) -> &'static str {
        self.info().0
    }

    /// What the axis values are, in a few words without a final period (`Rear damping
    /// factors`), for help texts.
    pub fn description(self) -> &'static str {
        self.info().1
    }

    /// Multiply the factors this kind sweeps by `v`.
    pub(super) fn apply(self, f: &mut Factors, v: f64) {
        match self {
            AxisKind::Stiffness => {
                f.front_stiffness *= v;
                f.rear_stiffness *= v;
            }
            AxisKind::Damping => {
                f.front_damping *= v;
                f.rear_damping *= v;
            }
            AxisKind::FrontStiffness => f.front_stiffness *= v,
            AxisKind::RearStiffness => f.rear_stiffness *= v,
            AxisKind::FrontDamping => f.front_damping *= v,
            AxisKind::RearDamping => f.rear_damping *= v,
        }
    }
}

/// What an axis sets: suspension factors (the factor flags), or any numeric key of the
/// scenario by its dotted TOML path (`run.speed_kmh`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Param {
    /// Multiplies the factors of this kind.
    Factor(AxisKind),
    /// Sets this key of the base scenario's TOML, the case validated as a file would be.
    Key(String),
}

impl Param {
    /// The axis' column in `sweep.csv`: the factor kind's name (`front_stiffness`) or the key
    /// (`run.speed_kmh`). The two cannot collide: every key has a dot, no factor name does.
    pub fn name(&self) -> &str {
        match self {
            Param::Factor(kind) => kind.name(),
            Param::Key(key) => key,
        }
    }

    /// The key, for a key axis.
    pub fn key(&self) -> Option<&str> {
        match self {
            Param::Factor(_) => None,
            Param::Key(key) => Some(key),
        }
    }
}

/// One axis and its values. In `sweep.json` a factor axis is `{"kind": "damping", "values":
/// [...]}` and a key axis `{"key": "run.speed_kmh", "values": [...]}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "AxisRepr", into = "AxisRepr")]
pub struct Axis {
    /// What the values set.
    pub param: Param,
    /// The values: factors (> 0) or values of the key.
    pub values: Vec<f64>,
}

impl Axis {
    /// A factor axis.
    pub fn factor(kind: AxisKind, values: Vec<f64>) -> Axis {
        Axis {
            param: Param::Factor(kind),
            values,
        }
    }

    /// A key axis.
    pub fn key(key: impl Into<String>, values: Vec<f64>) -> Axis {
        Axis {
            param: Param::Key(key.into()),
            values,
        }
    }
}

/// An [`Axis`] as serialised: `kind` or `key`, exactly one of them.
#[derive(Serialize, Deserialize)]
struct AxisRepr {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    kind: Option<AxisKind>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    key: Option<String>,
    values: Vec<f64>,
}

impl TryFrom<AxisRepr> for Axis {
    type Error = String;
    fn try_from(r: AxisRepr) -> Result<Axis, String> {
        let param = match (r.kind, r.key) {
            (Some(kind), None) => Param::Factor(kind),
            (None, Some(key)) => Param::Key(key),
            _ => return Err("an axis has either `kind` or `key`".into()),
        };
        Ok(Axis {
            param,
            values: r.values,
        })
    }
}

impl From<Axis> for AxisRepr {
    fn from(a: Axis) -> AxisRepr {
        let (kind, key) = match a.param {
            Param::Factor(kind) => (Some(kind), None),
            Param::Key(key) => (None, Some(key)),
        };
        AxisRepr {
            kind,
            key,
            values: a.values,
        }
    }
}

/// A malformed range or axis (an input error).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct RangeError(pub String);

/// Round to 12 decimals so that grid values print as written (0.7 + 3 * 0.1 is 1, not
/// 1.0000000000000002); far below any meaningful factor resolution. Outside 1e-3 <= |x| < 1e12,
/// where 12 decimals would be fewer than 9 significant digits (1e-13 would become 0) or
/// `x * 1e12` could overflow (1e297 would become inf), to 12 significant digits instead: a
/// finite value stays finite and a nonzero one nonzero.
fn tidy(x: f64) -> f64 {
    if (1e-3..1e12).contains(&x.abs()) {
        (x * 1e12).round() / 1e12
    } else {
        // `{:e}` and `parse` round correctly, so this is x to 12 significant digits.
        format!("{x:.11e}").parse().unwrap_or(x)
    }
}

/// The largest integer every value holds exactly (values are f64): 2^53.
pub const MAX_EXACT_INTEGER: f64 = 9_007_199_254_740_992.0;

/// Parse a range: `START..END` on a grid of `default_step`, `START..END:STEP`, or a comma list
/// `a,b,c`. Grid values are `START + i * STEP` (no accumulation), `END` included when it falls on
/// the grid (to 1e-9 of a step). Every value must be > 0 (a factor); [`parse_values`] takes
/// any finite value.
pub fn parse_range(text: &str, default_step: f64) -> Result<Vec<f64>, RangeError> {
    let values = parse_values(text, default_step)?;
    if let Some(bad) = values.iter().find(|v| **v <= 0.0) {
        return Err(RangeError(format!(
            "range `{text}`: factors must be > 0, got {bad}"
        )));
    }
    Ok(values)
}

/// Parse a range as [`parse_range`] does, with values of any sign (the values of a key, which
/// the scenario's validation then checks).
pub fn parse_values(text: &str, default_step: f64) -> Result<Vec<f64>, RangeError> {
    let err = |m: String| RangeError(format!("range `{text}`: {m}"));
    let num = |s: &str| -> Result<f64, RangeError> {
        let v: f64 = s
            .trim()
            .parse()
            .map_err(|_| err(format!("`{}` is not a number", s.trim())))?;
        if !v.is_finite() {
            return Err(err(format!("`{}` is not finite", s.trim())));
        }
        // Values are f64: an integer written past 2^53 would silently become another one
        // (`road.seed=9007199254740993` ran seed ...992).
        let t = s.trim();
        let digits = t.strip_prefix(['+', '-']).unwrap_or(t);
        let integer = !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit());
        // Compared as an integer: 2^53 + 1 parses to the f64 2^53 itself. (Too long for i128
        // is past the bound too.)
        if integer
            && t.parse::<i128>()
                .map_or(true, |i| i.unsigned_abs() > 1 << 53)
        {
            return Err(err(format!(
                "`{t}` is an integer past 2^53 = {MAX_EXACT_INTEGER:.0}, which a value cannot \
                 hold exactly"
            )));
        }
        Ok(v)
    };
    let values = if let Some((start, rest)) = text.split_once("..") {
        let (end, step) = match rest.split_once(':') {
            Some((e, s)) => (num(e)?, num(s)?),
            None => (num(rest)?, default_step),
        };
        let start = num(start)?;
        if !(step > 0.0 && step.is_finite()) {
            return Err(err(format!("the step must be > 0, got {step}")));
        }
        if end < start {
            return Err(err(format!("empty: END {end} is below START {start}")));
        }
        let steps = (end - start) / step;
        let n = (steps + 1e-9).floor();
        if n + 1.0 > MAX_CASES as f64 {
            return Err(err(format!(
                "{} values, more than the {MAX_CASES} allowed",
                n + 1.0
            )));
        }
        // An END off the grid would be silently dropped: say so instead.
        if (steps - n).abs() > 1e-6 {
            let last = tidy(start + n * step);
            let next = tidy(start + (n + 1.0) * step);
            return Err(err(format!(
                "END {end} is not START {start} plus a whole number of steps of {step} \
                 (the grid stops at {last}); give END {last} or {next}, or another step"
            )));
        }
        (0..=n as usize)
            .map(|i| tidy(start + i as f64 * step))
            .collect::<Vec<_>>()
    } else {
        text.split(',').map(num).collect::<Result<Vec<_>, _>>()?
    };
    if values.is_empty() {
        return Err(err("no values".into()));
    }
    Ok(values)
}

/// One case of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Index in the full Cartesian product (row-major: the first axis varies slowest).
    pub index: usize,
    /// One value per axis.
    pub values: Vec<f64>,
}

/// Number of cases of the product of `axes`; an error when there is no axis or past
/// [`MAX_CASES`].
pub fn case_count(axes: &[Axis]) -> Result<usize, RangeError> {
    if axes.is_empty() {
        return Err(RangeError("no sweep axis given".into()));
    }
    let mut n: usize = 1;
    for a in axes {
        n = n.saturating_mul(a.values.len());
    }
    if n > MAX_CASES {
        return Err(RangeError(format!(
            "the axes give {n} cases, more than the {MAX_CASES} allowed"
        )));
    }
    Ok(n)
}

/// Case `index` of the product of `axes`.
pub fn case(axes: &[Axis], index: usize) -> Case {
    let mut rest = index;
    let mut values = vec![0.0; axes.len()];
    for (k, a) in axes.iter().enumerate().rev() {
        values[k] = a.values[rest % a.values.len()];
        rest /= a.values.len();
    }
    Case { index, values }
}

/// Which cases to run: `index mod count == k`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// This shard, `0 <= index < count`.
    pub index: usize,
    /// Number of shards, >= 1.
    pub count: usize,
}

impl Shard {
    /// The whole sweep.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// `K/N` as a shard, if `0 <= K < N`.
    pub fn new(index: usize, count: usize) -> Option<Shard> {
        (index < count).then_some(Shard { index, count })
    }

    /// Parse `K/N`.
    pub fn parse(text: &str) -> Result<Shard, RangeError> {
        let err = || RangeError(format!("shard `{text}`: expected K/N with 0 <= K < N"));
        let (k, n) = text.split_once('/').ok_or_else(err)?;
        let index: usize = k.trim().parse().map_err(|_| err())?;
        let count: usize = n.trim().parse().map_err(|_| err())?;
        Shard::new(index, count).ok_or_else(err)
    }

    /// An error unless this shard fits a sweep of `total` cases: at most as many shards as
    /// cases, so that every shard has a case.
    pub fn check_fits(self, total: usize) -> Result<(), RangeError> {
        if self.count > total {
            return Err(RangeError(format!(
                "shard {}/{}: {} shards for {total} case(s); at most one shard per case",
                self.index, self.count, self.count
            )));
        }
        Ok(())
    }

    /// The case indices of this shard among `total`.
    pub fn indices(self, total: usize) -> impl Iterator<Item = usize> {
        (self.index..total).step_by(self.count)
    }

    /// Whether case `i` is one of this shard's.
    pub fn contains(self, i: usize) -> bool {
        i % self.count == self.index
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Integers up to 2^53 are values exactly; past it one would become its f64 neighbour
    /// (9007199254740993 ran as ...992), so it is refused, naming the bound. Floats written
    /// with a point or an exponent are not integers and round as floats do.
    #[test]
    fn integers_past_two_to_the_53_are_refused_not_rounded() {
        assert_eq!(
            parse_values("9007199254740992", 1.0).unwrap(),
            [9_007_199_254_740_992.0]
        );
        assert_eq!(parse_values("-42,7", 1.0).unwrap(), [-42.0, 7.0]);
        for text in [
            "9007199254740993",
            "9223372036854775807",
            "-9007199254740993",
            "1,9007199254740994",
        ] {
            let e = parse_values(text, 1.0).unwrap_err().to_string();
            assert!(e.contains("2^53 = 9007199254740992"), "{text}: {e}");
        }
        assert!(parse_values("9007199254740993.0", 1.0).is_ok());
        assert!(parse_values("1e300", 1.0).is_ok());
    }

    #[test]
    fn ranges_parse_as_documented() {
        assert_eq!(
            parse_range("0.7..1.3", 0.1).unwrap(),
            vec![0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3]
        );
        assert_eq!(
            parse_range("0.5..1.5:0.25", 0.1).unwrap(),
            vec![0.5, 0.75, 1.0, 1.25, 1.5]
        );
        // An END off the grid is refused rather than dropped.
        let off = parse_range("0.5..1.4:0.25", 0.1).unwrap_err().0;
        assert!(off.contains("1.25") && off.contains("1.5"), "{off}");
        assert_eq!(
            parse_range("0.7,1.0,1.3", 0.1).unwrap(),
            vec![0.7, 1.0, 1.3]
        );
        assert_eq!(parse_range("1..1", 0.1).unwrap(), vec![1.0]);
        for bad in [
            "1.3..0.7",
            "0.7..1.3:0",
            "0.7..1.3:-0.1",
            "0..1",
            "a..b",
            "1,,2",
            "-1,2",
            "0.7..1.3:nan",
        ] {
            assert!(parse_range(bad, 0.1).is_err(), "{bad}");
        }
        assert!(parse_range("1..2e7:1e-3", 0.1).is_err());
        // Key values may have any sign; the syntax is the same.
        assert_eq!(
            parse_values("-0.3..-0.1:0.1", 0.1).unwrap(),
            vec![-0.3, -0.2, -0.1]
        );
        assert_eq!(parse_values("0,-1,2e3", 0.1).unwrap(), vec![0.0, -1.0, 2e3]);
        assert!(parse_range("0,-1", 0.1).is_err());
        for bad in ["1.3..0.7", "a..1", "1,,2", "0..1:0", "inf"] {
            assert!(parse_values(bad, 0.1).is_err(), "{bad}");
        }
    }

    /// A factor axis is written as before (`kind`), a key axis by its key; both read back.
    #[test]
    fn axes_serialise_by_kind_or_key() {
        let f = Axis::factor(AxisKind::Damping, vec![0.5]);
        let k = Axis::key("run.speed_kmh", vec![10.0, 20.0]);
        let fj = serde_json::to_string(&f).unwrap();
        let kj = serde_json::to_string(&k).unwrap();
        assert_eq!(fj, "{\"kind\":\"damping\",\"values\":[0.5]}");
        assert_eq!(kj, "{\"key\":\"run.speed_kmh\",\"values\":[10.0,20.0]}");
        assert_eq!(serde_json::from_str::<Axis>(&fj).unwrap(), f);
        assert_eq!(serde_json::from_str::<Axis>(&kj).unwrap(), k);
        assert_eq!(k.param.name(), "run.speed_kmh");
        let both = "{\"kind\":\"damping\",\"key\":\"a.b\",\"values\":[1.0]}";
        assert!(serde_json::from_str::<Axis>(both).is_err());
        assert!(serde_json::from_str::<Axis>("{\"values\":[1.0]}").is_err());
    }

    #[test]
    fn product_is_row_major_and_bounded() {
        let axes = vec![
            Axis::factor(AxisKind::Stiffness, vec![1.0, 2.0]),
            Axis::factor(AxisKind::Damping, vec![3.0, 4.0, 5.0]),
        ];
        assert_eq!(case_count(&axes).unwrap(), 6);
        assert_eq!(case(&axes, 0).values, vec![1.0, 3.0]);
        assert_eq!(case(&axes, 2).values, vec![1.0, 5.0]);
        assert_eq!(case(&axes, 4).values, vec![2.0, 4.0]);
        let big = vec![Axis::factor(AxisKind::Stiffness, vec![1.0; 1001]); 2];
        assert!(case_count(&big).is_err());
        assert!(case_count(&[]).is_err());
    }

    #[test]
    fn tidied_values_stay_finite_and_nonzero_at_any_magnitude() {
        for text in [
            "1e297..1e297",
            "1e-13..1e-13",
            "1.7e308..1.7e308",
            "5e-324..5e-324",
        ] {
            let v = parse_range(text, 0.1).unwrap();
            let written: f64 = text.split_once("..").unwrap().0.parse().unwrap();
            assert_eq!(v.len(), 1, "{text}");
            assert!(v[0].is_finite() && v[0] > 0.0, "{text}: {v:?}");
            assert!((v[0] - written).abs() <= 1e-11 * written, "{text}: {v:?}");
        }
        let v = parse_range("1e-13..3e-13:1e-13", 0.1).unwrap();
        assert_eq!(v, [1e-13, 2e-13, 3e-13]);
        assert_eq!(parse_range("0.7..1.0", 0.1).unwrap(), [0.7, 0.8, 0.9, 1.0]);
    }

    #[test]
    fn shards_beyond_the_case_count_do_not_fit() {
        let huge = Shard::parse("0/18446744073709551615").unwrap();
        assert!(huge.check_fits(2).unwrap_err().0.contains("2 case(s)"));
        assert!(Shard::parse("1/2").unwrap().check_fits(2).is_ok());
        assert!(Shard::parse("0/3").unwrap().check_fits(2).is_err());
    }

    #[test]
    fn shards_partition_the_cases() {
        let s = Shard::parse("1/4").unwrap();
        assert_eq!(s.indices(10).collect::<Vec<_>>(), vec![1, 5, 9]);
        let all: usize = (0..4)
            .map(|k| Shard { index: k, count: 4 }.indices(10).count())
            .sum();
        assert_eq!(all, 10);
        for bad in ["4/4", "1", "a/2", "0/0", "-1/2"] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn axes_multiply_factors() {
        let mut f = Factors::ONE;
        AxisKind::Stiffness.apply(&mut f, 2.0);
        AxisKind::FrontStiffness.apply(&mut f, 1.5);
        AxisKind::RearDamping.apply(&mut f, 0.5);
        assert_eq!(
            (
                f.front_stiffness,
                f.rear_stiffness,
                f.front_damping,
                f.rear_damping
            ),
            (3.0, 2.0, 1.0, 0.5)
        );
    }

    /// The names are written by hand once and derived by serde once: they must agree, be
    /// distinct, and every kind must be in `ALL` exactly once.
    #[test]
    fn axis_names_are_their_serde_names_and_distinct() {
        let expected = [
            "stiffness",
            "damping",
            "front_stiffness",
            "rear_stiffness",
            "front_damping",
            "rear_damping",
        ];
        for (kind, name) in AxisKind::ALL.iter().zip(expected) {
            assert_eq!(kind.name(), name);
            assert_eq!(serde_json::to_string(kind).unwrap(), format!("\"{name}\""));
            let back: AxisKind = serde_json::from_str(&format!("\"{name}\"")).unwrap();
            assert_eq!(back, *kind);
            assert!(!kind.description().ends_with('.'));
        }
        for (i, a) in AxisKind::ALL.iter().enumerate() {
            assert!(!AxisKind::ALL[..i].contains(a), "{a:?} twice");
        }
    }
}
