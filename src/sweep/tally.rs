//! The warnings of a sweep's cases counted per kind, for the lines a sweep ends with and for
//! `--deny-warnings`: memory does not grow with the number of cases (one entry per kind).

use super::case::CaseResult;
use crate::metrics::{Warning, WarningKind};

/// The first case that has a kind of warning: its index, its axis values and its first warning
/// of that kind.
#[derive(Debug, Clone, PartialEq)]
pub struct FirstCase {
    /// Case index.
    pub case: usize,
    /// Axis values, in axis order.
    pub values: Vec<f64>,
    /// Its first warning of the kind.
    pub warning: Warning,
}

/// One kind of warning over the cases counted.
#[derive(Debug, Clone, PartialEq)]
pub struct KindCount {
    /// The kind.
    pub kind: WarningKind,
    /// Cases with at least one warning of this kind.
    pub cases: usize,
    /// Warnings of this kind, in all those cases.
    pub warnings: usize,
    /// The first case (lowest index among those counted, as they come in case order).
    pub first: FirstCase,
}

/// Warnings counted per kind over cases given in case order ([`WarningTally::add`]).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WarningTally {
    /// Cases counted.
    pub cases: usize,
    /// Cases with at least one warning.
    pub cases_warned: usize,
    /// One entry per kind found, in [`WarningKind::ALL`] order.
    counts: Vec<KindCount>,
}

impl WarningTally {
    /// Count the warnings of case `case` (axis values `values`).
    pub fn add(&mut self, case: usize, values: &[f64], warnings: &[Warning]) {
        self.cases += 1;
        self.cases_warned += usize::from(!warnings.is_empty());
        for kind in WarningKind::ALL {
            let mut of_kind = warnings.iter().filter(|w| w.kind == kind);
            let Some(first) = of_kind.next() else {
                continue;
            };
            let n = 1 + of_kind.count();
            match self.counts.iter_mut().find(|c| c.kind == kind) {
                Some(c) => {
                    c.cases += 1;
                    c.warnings += n;
                }
                None => {
                    self.counts.push(KindCount {
                        kind,
                        cases: 1,
                        warnings: n,
                        first: FirstCase {
                            case,
                            values: values.to_vec(),
                            warning: first.clone(),
                        },
                    });
                    self.counts.sort_by_key(|c| c.kind);
                }
            }
        }
    }

    /// Count a sweep case's warnings.
    pub fn add_case(&mut self, r: &CaseResult) {
        self.add(r.case, &r.values, &r.warnings);
    }

    /// The kinds found, in [`WarningKind::ALL`] order.
    pub fn kinds(&self) -> &[KindCount] {
        &self.counts
    }

    /// Warnings of every kind.
    pub fn total(&self) -> usize {
        self.counts.iter().map(|c| c.warnings).sum()
    }
}

/// The distinct kinds among `warnings`, in [`WarningKind::ALL`] order, `;`-separated: the
/// `warning_kinds` column of `sweep.csv` (empty for none).
pub fn kinds_column(warnings: &[Warning]) -> String {
    let mut out = String::new();
    for kind in WarningKind::ALL {
        if warnings.iter().any(|w| w.kind == kind) {
            if !out.is_empty() {
                out.push(';');
            }
            out.push_str(kind.name());
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn w(kind: WarningKind) -> Warning {
        Warning::new(kind, format!("{kind} here"))
    }

    /// Kinds are listed once each in the order of the docs, whatever the order of the warnings.
    #[test]
    fn the_kinds_column_lists_each_kind_once_in_the_docs_order() {
        use WarningKind::*;
        assert_eq!(kinds_column(&[]), "");
        let ws = [w(Extrapolation), w(FeatureNotReached), w(Extrapolation)];
        assert_eq!(kinds_column(&ws), "feature_not_reached;extrapolation");
        let all: Vec<Warning> = WarningKind::ALL.iter().rev().map(|k| w(*k)).collect();
        assert_eq!(
            kinds_column(&all),
            WarningKind::ALL.map(WarningKind::name).join(";")
        );
    }

    /// Cases and warnings are counted per kind; the first case is the first one added.
    #[test]
    fn the_tally_counts_cases_and_warnings_per_kind_and_keeps_the_first_case() {
        use WarningKind::*;
        let mut t = WarningTally::default();
        t.add(0, &[0.0], &[w(Extrapolation), w(Extrapolation)]);
        t.add(1, &[2.0], &[]);
        t.add(2, &[40.0], &[w(Extrapolation), w(FeatureNotReached)]);
        assert_eq!((t.cases, t.cases_warned, t.total()), (3, 2, 4));
        let k = t.kinds();
        assert_eq!(k.len(), 2);
        assert_eq!(
            (k[0].kind, k[0].cases, k[0].warnings),
            (FeatureNotReached, 1, 1)
        );
        assert_eq!(
            (k[0].first.case, k[0].first.values.as_slice()),
            (2, &[40.0][..])
        );
        assert_eq!(
            (k[1].kind, k[1].cases, k[1].warnings),
            (Extrapolation, 2, 3)
        );
        assert_eq!(k[1].first.case, 0);
        assert_eq!(k[1].first.warning.message, "extrapolation here");
    }
}
