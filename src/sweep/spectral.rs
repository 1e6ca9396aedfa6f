//! The `sweep.csv` columns of a spectral sweep (`vdyn sweep --method spectral`): the numbers of
//! `spectral.json`, flattened by joining the keys on the path to each with dots.
//!
//! `spectral.json`'s `rms.<quantity>` and `sd.<quantity>` (a quantity is named as its history
//! column, `x1`, `susp_defl2`, `tire_load3`, or `a_<point>_<axis>`), `mean.<quantity>` (the
//! DOFs, deflections and tyre loads), `comfort.<point>.<axis>` (the weighted r.m.s. `aw` of `x`,
//! `y`, `z`, `roll`, `pitch`) and `comfort.<point>.av`, `static_load_n.<wheel>`,
//! `dynamic_load_coefficient.<wheel>` and `lift_off_probability.<wheel>` (wheels 1 to 4) are
//! columns of these names. The flattening is unambiguous: no key has a dot (quantity and point names
//! are plain identifiers), so the dots are exactly the levels of the JSON. Left out: the
//! `scenario`, `speed_kmh`, band and `points` at its top (the sweep's, in its file; a swept key
//! is its axis column) and each point's `label`, a word that follows from `av` (ISO 2631-1
//! Annex C).

use crate::analysis::spectral::{quantities, Spectral};
use crate::comfort::Axis;
use crate::metrics::{Flat, Value};

/// The keys of `spectral.json` that hold a point's values, in column order: `aw` of each axis
/// ([`Axis::ALL`] order, as `Spectral::comfort[p].aw`), then `av`.
fn comfort_keys() -> impl Iterator<Item = &'static str> {
    Axis::ALL.into_iter().map(Axis::name).chain(["av"])
}

/// The spectral columns of a sweep whose scenarios have the seat points `points` (their
/// names, in `[comfort] points` order), in `sweep.csv` order.
pub fn spectral_columns(points: &[String]) -> Vec<String> {
    let q = quantities(points);
    let mut out: Vec<String> = q.iter().map(|q| format!("rms.{}", q.name)).collect();
    out.extend(q.iter().map(|q| format!("sd.{}", q.name)));
    // The mean state: the DOFs, the deflections and the tyre loads (the accelerations' is 0).
    out.extend(
        q[..MEAN_QUANTITIES]
            .iter()
            .map(|q| format!("mean.{}", q.name)),
    );
    for p in points {
        out.extend(comfort_keys().map(|k| format!("comfort.{p}.{k}")));
    }
    for what in [
        "static_load_n",
        "dynamic_load_coefficient",
        "lift_off_probability",
    ] {
        out.extend((1..=4).map(|i| format!("{what}.{i}")));
    }
    out
}

/// The quantities with a mean in `spectral.json`: the DOFs, `susp_defl1..4`, `tire_load1..4`.
const MEAN_QUANTITIES: usize = crate::model::DOF + 8;

/// The spectral columns of the sweeps of `base` ([`spectral_columns`] of its seat points).
pub fn spectral_columns_of(base: &crate::Scenario) -> Vec<String> {
    let points: Vec<String> = base.comfort_points.iter().map(|p| p.name.clone()).collect();
    spectral_columns(&points)
}

/// The values of `s` under the names of [`spectral_columns`] of its points, in that order.
pub fn spectral_values(s: &Spectral) -> Flat {
    let points: Vec<String> = s.comfort.iter().map(|c| c.name.clone()).collect();
    let mut values: Vec<f64> = s.rms.clone();
    values.extend(&s.sd);
    values.extend(
        s.mean
            .iter()
            .chain(&s.mean_deflection)
            .chain(&s.static_load),
    );
    for c in &s.comfort {
        values.extend(c.aw);
        values.push(c.metrics.av);
    }
    values.extend(s.static_load);
    values.extend(s.dynamic_load_coefficient);
    values.extend(s.lift_off_probability);
    Flat(
        spectral_columns(&points)
            .into_iter()
            .zip(values)
            .map(|(n, v)| (n, Value::Number(v)))
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `spectral.json` flattened with dots, its numbers only, without its top-level scalars:
    /// the names and values of [`spectral_values`].
    #[test]
    fn the_columns_are_spectral_json_flattened_with_dots() {
        let sc = crate::Scenario::from_file(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/scenarios/iso8608_class_c_loaded.toml"
        )))
        .unwrap();
        let sim = crate::Simulation::prepare_at_rest(sc).unwrap();
        let s = sim.spectral(50).unwrap();
        let json: serde_json::Value =
            serde_json::from_str(&crate::analysis::spectral::to_json("x", &s).unwrap()).unwrap();
        fn flatten(prefix: &str, v: &serde_json::Value, out: &mut Vec<(String, f64)>) {
            match v {
                serde_json::Value::Object(m) => {
                    for (k, v) in m {
                        assert!(!k.contains('.'), "{k}");
                        let name = if prefix.is_empty() {
                            k.clone()
                        } else {
                            format!("{prefix}.{k}")
                        };
                        flatten(&name, v, out);
                    }
                }
                serde_json::Value::Number(x) if prefix.contains('.') => {
                    out.push((prefix.to_string(), x.as_f64().unwrap()))
                }
                _ => {}
            }
        }
        let mut from_json = Vec::new();
        flatten("", &json, &mut from_json);
        let flat: Vec<(String, f64)> = spectral_values(&s)
            .0
            .into_iter()
            .map(|(n, v)| match v {
                Value::Number(x) => (n, x),
                other => panic!("{n}: {other:?}"),
            })
            .collect();
        // The JSON's objects read back with their keys sorted: compare the sets.
        let mut sorted = flat.clone();
        sorted.sort_by(|a, b| a.0.cmp(&b.0));
        from_json.sort_by(|a, b| a.0.cmp(&b.0));
        assert_eq!(sorted, from_json);
        assert_eq!(
            spectral_columns_of(&sim.scenario),
            flat.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>()
        );
        assert!(flat.iter().any(|(n, _)| n == "comfort.driver.z"));
        assert!(flat.iter().any(|(n, _)| n == "rms.susp_defl1"));
    }
}
