//! Figures of a run's corners: the tyre loads against their static values and zero (road
//! holding), and the suspension travel about static against the stops (working space), with
//! the levels read from the run's `summary.json`.

use super::columns::wheel_columns;
use super::history::History;
use super::plot::{Figure, Series};
use super::{panel, time_figure};
use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// The history columns of the tyre loads (`tire_load1..4`, N, compression +).
pub const TIRE_LOAD_PREFIX: &str = "tire_load";
/// The history columns of the suspension deflections (`susp_defl1..4`, m, extension +).
pub const SUSP_DEFL_PREFIX: &str = "susp_defl";

/// The keys of `summary.json` the figures read, `<group>.<wheel>.<key>`: the road holding
/// group and its static load...
const WHEELS: &str = "wheels";
const STATIC_LOAD: &str = "static_load_n";
/// ...and the travel group with the static deflection and the room to each stop at rest.
const TRAVEL: &str = "travel";
const STATIC_DEFLECTION: &str = "static_deflection_m";
const TO_BUMP_STOP: &str = "to_bump_stop_at_rest_m";
const TO_REBOUND_STOP: &str = "to_rebound_stop_at_rest_m";

/// A run's `summary.json`, read for the levels its wheel figures mark.
pub struct RunSummary {
    path: PathBuf,
    json: serde_json::Value,
}

impl RunSummary {
    /// Read `path`; an unreadable file or malformed JSON is an input error naming it.
    pub fn read(path: &Path) -> Result<RunSummary> {
        let text = crate::error::read_text(path)?;
        let json = serde_json::from_str(&text).map_err(|e| Error::Table {
            source_name: path.display().to_string(),
            row: Some(e.line()),
            message: format!("not a vdyn summary: {e}"),
        })?;
        Ok(RunSummary {
            path: path.to_path_buf(),
            json,
        })
    }

    /// `<group>.<wheel>.<key>` (wheel 1 .. 4): `None` when it is `null`; missing or not a
    /// number is [`Error::Invalid`] naming the key.
    fn value(&self, group: &str, wheel: usize, key: &str) -> Result<Option<f64>> {
        let v = &self.json[group][wheel.to_string()][key];
        if v.is_null() && self.json[group][wheel.to_string()].get(key).is_some() {
            return Ok(None);
        }
        v.as_f64().map(Some).ok_or_else(|| Error::Invalid {
            file: self.path.clone(),
            key: format!("{group}.{wheel}.{key}"),
            message: "missing or not a number (the wheel figures mark it)".into(),
        })
    }

    /// Like [`RunSummary::value`], but `null` is an error too.
    fn number(&self, group: &str, wheel: usize, key: &str) -> Result<f64> {
        self.value(group, wheel, key)?
            .ok_or_else(|| Error::Invalid {
                file: self.path.clone(),
                key: format!("{group}.{wheel}.{key}"),
                message: "is null; the wheel figures need a number".into(),
            })
    }
}

/// Whether the history has every column of the per-wheel group `prefix`.
fn has_all(h: &History, prefix: &str) -> bool {
    wheel_columns(prefix).iter().all(|w| h.has(w.column))
}

/// Whether the history has the columns of [`tyre_loads`] or of [`suspension_travel`].
pub fn has_corner_columns(h: &History) -> bool {
    has_all(h, TIRE_LOAD_PREFIX) || has_all(h, SUSP_DEFL_PREFIX)
}

/// `tyre_loads`: `tire_load1..4` against time, one panel per wheel, with the static load and
/// zero (the wheel off the road) as levels. `None` when the history lacks the columns.
pub fn tyre_loads(name: &str, h: &History, summary: &RunSummary) -> Result<Option<Figure>> {
    if !has_all(h, TIRE_LOAD_PREFIX) {
        return Ok(None);
    }
    let (t0, t1) = h.time_span();
    let panels = wheel_columns(TIRE_LOAD_PREFIX)
        .iter()
        .map(|w| {
            let fz0 = summary.number(WHEELS, w.wheel + 1, STATIC_LOAD)?;
            Ok(panel(
                &format!("{} (N)", w.column),
                vec![
                    h.series(w.column, &format!("{}, tyre load", w.wheel_label()))?,
                    Series::level(format!("static load {fz0:.0} N"), fz0, t0, t1),
                    Series::level("zero (off the road)", 0.0, t0, t1),
                ],
            ))
        })
        .collect::<Result<_>>()?;
    Ok(Some(time_figure(
        format!("{name}: tyre loads (compression +)"),
        panels,
    )))
}

/// `suspension_travel`: `susp_defl1..4` minus the static deflection (the motion about
/// static, extension +), one panel per wheel, with the bump stop at `-to_bump_stop_at_rest_m`
/// and the rebound stop at `+to_rebound_stop_at_rest_m` as levels where the stops exist.
/// `None` when the history lacks the columns.
pub fn suspension_travel(name: &str, h: &History, summary: &RunSummary) -> Result<Option<Figure>> {
    if !has_all(h, SUSP_DEFL_PREFIX) {
        return Ok(None);
    }
    let (t0, t1) = h.time_span();
    let panels = wheel_columns(SUSP_DEFL_PREFIX)
        .iter()
        .map(|w| {
            let i = w.wheel + 1;
            let d0 = summary.number(TRAVEL, i, STATIC_DEFLECTION)?;
            let mut travel = h.series(w.column, &format!("{}, about static", w.wheel_label()))?;
            for p in &mut travel.points {
                p.1 -= d0;
            }
            let mut series = vec![travel];
            if let Some(bump) = summary.value(TRAVEL, i, TO_BUMP_STOP)? {
                series.push(Series::level(
                    format!("bump stop at rest ({:.4} m)", -bump),
                    -bump,
                    t0,
                    t1,
                ));
            }
            if let Some(rebound) = summary.value(TRAVEL, i, TO_REBOUND_STOP)? {
                series.push(Series::level(
                    format!("rebound stop at rest (+{rebound:.4} m)"),
                    rebound,
                    t0,
                    t1,
                ));
            }
            Ok(panel(&format!("{} - static (m)", w.column), series))
        })
        .collect::<Result<_>>()?;
    Ok(Some(time_figure(
        format!("{name}: suspension travel about static (extension +) and the stops at rest"),
        panels,
    )))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::{TRAVEL_METRICS, WHEEL_METRICS};
    use crate::output::HISTORY_COLUMNS;

    #[test]
    fn the_keys_read_are_those_summary_json_writes() {
        assert!(WHEEL_METRICS.iter().any(|m| m.name == STATIC_LOAD));
        for k in [STATIC_DEFLECTION, TO_BUMP_STOP, TO_REBOUND_STOP] {
            assert!(TRAVEL_METRICS.iter().any(|m| m.name == k), "{k}");
        }
        // The groups are the prefixes of the flat (sweep) names, which are summary.json paths.
        let flat = crate::metrics::flat_names(crate::model::Contact::Unilateral);
        assert!(flat.contains(&format!("{WHEELS}.1.{STATIC_LOAD}")));
        assert!(flat.contains(&format!("{TRAVEL}.4.{TO_BUMP_STOP}")));
    }

    #[test]
    fn the_columns_drawn_are_history_columns() {
        for prefix in [TIRE_LOAD_PREFIX, SUSP_DEFL_PREFIX] {
            let cols: Vec<&str> = wheel_columns(prefix).iter().map(|w| w.column).collect();
            assert_eq!(cols.len(), 4, "{prefix}");
            assert!(cols.iter().all(|c| HISTORY_COLUMNS.contains(c)));
        }
    }
}
