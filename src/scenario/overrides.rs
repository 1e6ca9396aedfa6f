//! A scenario file with keys set: the base TOML kept as a table, numeric keys set in it by their
//! dotted path (`run.speed_kmh`, `vehicle.front.bump_stop.at`), and the result validated exactly
//! as a file with those values written in would be. This is what a sweep over any key runs.

use super::files::FileCache;
use super::presets;
use super::Scenario;
use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// A scenario's TOML, the file it came from (named in messages) and the directory its relative
/// paths resolve against, with the files it names read once ([`FileCache`]).
#[derive(Debug)]
pub struct ScenarioSource {
    text: String,
    table: toml::Table,
    file: PathBuf,
    dir: PathBuf,
    files: FileCache,
    /// Whether [`ScenarioSource::set`] changed the table.
    edited: bool,
}

impl ScenarioSource {
    /// Parse `text` (syntax only; [`ScenarioSource::scenario`] validates it).
    pub fn new(text: String, file: &Path, dir: &Path) -> Result<ScenarioSource> {
        let table = text.parse().map_err(|e: toml::de::Error| Error::Toml {
            file: file.to_path_buf(),
            key: None,
            message: e.to_string().trim_end().to_string(),
        })?;
        Ok(ScenarioSource {
            text,
            table,
            file: file.to_path_buf(),
            dir: dir.to_path_buf(),
            files: FileCache::new(),
            edited: false,
        })
    }

    /// The TOML text as given (without the keys of [`ScenarioSource::set`]).
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The scenario a sweep records in `sweep.json`: the file's text as written or, when keys
    /// were set on it (the command line's `--integrator` or `--history-format`), its table with
    /// them, written out again (comments and layout are then lost, the values kept), so that
    /// the record says how the cases were run.
    pub fn recorded_text(&self) -> String {
        if self.edited {
            toml::to_string(&self.table).unwrap_or_else(|_| self.text.clone())
        } else {
            self.text.clone()
        }
    }

    /// The scenario file, as messages name it.
    pub fn file(&self) -> &Path {
        &self.file
    }

    /// The files read so far.
    pub fn files(&self) -> &FileCache {
        &self.files
    }

    /// Set `key` to `value` in the base itself (not a sweep axis: an override every scenario
    /// made from this source has, such as a command-line flag standing for a scenario key).
    pub fn set(&mut self, key: &str, value: toml::Value) -> Result<()> {
        let path = self.path_of(key)?;
        set_in(&mut self.table, &path, value).map_err(|m| self.invalid(key, m))?;
        self.edited = true;
        Ok(())
    }

    /// The scenario as written (with the keys of [`ScenarioSource::set`]). Its text is
    /// validated first, so that an error in the file names its line and column.
    pub fn scenario(&self) -> Result<Scenario> {
        let written = Scenario::from_toml_cached(&self.text, &self.file, &self.dir, &self.files)?;
        if !self.edited {
            return Ok(written);
        }
        Scenario::from_table(&self.table, &self.file, &self.dir, Some(&self.files))
    }

    /// The scenario with each numeric `key` set to its value, validated as a file with those
    /// values written in: a key of the vehicle preset absent in the file overlays the preset as
    /// a written key does. An unknown key, one that is not a number, or a value out of the
    /// key's range is an input error naming the key.
    pub fn with_numbers(&self, keys: &[(&str, f64)]) -> Result<Scenario> {
        let mut table = self.table.clone();
        for (key, value) in keys {
            self.check_numeric(key)?;
            let path = self.path_of(key)?;
            set_in(&mut table, &path, number(*value)).map_err(|m| self.invalid(key, m))?;
        }
        Scenario::from_table(&table, &self.file, &self.dir, Some(&self.files))
    }

    /// `key` can be set to a number: a dotted path whose parents are tables (or absent), and
    /// whose value, where the file or the vehicle preset gives one, is a number. Whether an
    /// absent key exists at all, and which numbers it takes, is for validation to say.
    pub fn check_numeric(&self, key: &str) -> Result<()> {
        let path = self.path_of(key)?;
        let effective = self.with_preset();
        let mut table = &effective;
        for (depth, part) in path.iter().enumerate() {
            let Some(value) = table.get(*part) else {
                return Ok(());
            };
            let last = depth + 1 == path.len();
            match value {
                toml::Value::Table(t) if !last => table = t,
                toml::Value::Integer(_) | toml::Value::Float(_) if last => return Ok(()),
                other => {
                    let at = path[..=depth].join(".");
                    let what = describe(other);
                    return Err(self.invalid(
                        key,
                        if last {
                            let instead = match (other, curve_advice(&path)) {
                                (toml::Value::String(_), Some(advice)) => {
                                    format!(", a curve file; {advice}")
                                }
                                (toml::Value::String(_), None) if path == ["run", "duration"] => {
                                    "; a run that covers the road is set by run.speed_kmh and \
                                     run.settle, or write a time in s in the scenario"
                                        .to_string()
                                }
                                _ => String::new(),
                            };
                            format!("is not a number: the scenario gives it {what}{instead}")
                        } else {
                            format!("cannot be set: the scenario gives `{at}` {what}")
                        },
                    ));
                }
            }
        }
        Ok(())
    }

    /// The table with the vehicle preset, if any, laid under the written `[vehicle]`: what the
    /// file's keys are once the preset's are filled in.
    fn with_preset(&self) -> toml::Table {
        let mut table = self.table.clone();
        let vehicle = match table.get("vehicle") {
            Some(toml::Value::Table(v)) => v.clone(),
            _ => return table,
        };
        let Some(toml::Value::String(name)) = vehicle.get("preset") else {
            return table;
        };
        if let Some(Ok(mut base)) = presets::preset(name) {
            presets::overlay(&mut base, &vehicle);
            table.insert("vehicle".into(), toml::Value::Table(base));
        }
        table
    }

    /// The parts of a dotted key path; empty parts are an error.
    fn path_of<'k>(&self, key: &'k str) -> Result<Vec<&'k str>> {
        let path: Vec<&str> = key.split('.').collect();
        if path.iter().any(|p| p.trim().is_empty() || p.trim() != *p) {
            return Err(self.invalid(
                key,
                "is not a dotted key path (e.g. `run.speed_kmh`, `vehicle.front.bump_stop.at`)",
            ));
        }
        Ok(path)
    }

    fn invalid(&self, key: &str, message: impl Into<String>) -> Error {
        Error::Invalid {
            file: self.file.clone(),
            key: key.to_string(),
            message: message.into(),
        }
    }
}

/// What to use instead of a number for a key that names a curve file: setting it would replace
/// the curve by a linear rate unseen. A factor scales a spring or damper curve (the sweep's
/// `--front-stiffness` and the others, or `suspension.stiffness_factor` / `damping_factor` for
/// both axles); a rate written in the scenario replaces it. `None` for other keys.
fn curve_advice(path: &[&str]) -> Option<String> {
    match path {
        ["vehicle", axle @ ("front" | "rear"), what @ ("spring" | "damper")] => {
            let (factor, unit) = if *what == "spring" {
                ("stiffness", "N/m")
            } else {
                ("damping", "N s/m")
            };
            Some(format!(
                "to scale the curve use `vdyn sweep --{axle}-{factor}` (or the key \
                 `suspension.{factor}_factor`, both axles); for a linear rate write a number \
                 ({unit}) for `vehicle.{axle}.{what}` in the scenario"
            ))
        }
        ["vehicle", axle @ ("front" | "rear"), stop @ ("bump_stop" | "rebound_stop"), "force"] => {
            Some(format!(
                "no factor scales a stop; for a linear rate write a number (N/m) for \
                 `vehicle.{axle}.{stop}.force` in the scenario"
            ))
        }
        _ => None,
    }
}

/// A number as a TOML value: a whole number within f64's exact integers is an integer (which
/// every numeric key reads, including the integer `road.seed`), anything else a float.
fn number(v: f64) -> toml::Value {
    const EXACT: f64 = 9_007_199_254_740_992.0; // 2^53
    if v.fract() == 0.0 && v.abs() <= EXACT {
        toml::Value::Integer(v as i64)
    } else {
        toml::Value::Float(v)
    }
}

/// Set `path` to `value` in `table`, creating the tables on the way; a part of the path that
/// holds something other than a table is an error (its message).
fn set_in(
    table: &mut toml::Table,
    path: &[&str],
    value: toml::Value,
) -> std::result::Result<(), String> {
    let Some((last, parents)) = path.split_last() else {
        return Err("is empty".into());
    };
    let mut t = table;
    for (depth, part) in parents.iter().enumerate() {
        let entry = t
            .entry(part.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        t = match entry {
            toml::Value::Table(inner) => inner,
            other => {
                return Err(format!(
                    "cannot be set: the scenario gives `{}` {}",
                    path[..=depth].join("."),
                    describe(other)
                ))
            }
        };
    }
    t.insert(last.to_string(), value);
    Ok(())
}

/// A TOML value in words, for messages: `the string "hole"`, `a table`.
fn describe(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => format!("the string \"{s}\""),
        toml::Value::Integer(i) => format!("the number {i}"),
        toml::Value::Float(f) => format!("the number {f}"),
        toml::Value::Boolean(b) => format!("the boolean {b}"),
        toml::Value::Datetime(d) => format!("the date {d}"),
        toml::Value::Array(_) => "an array".into(),
        toml::Value::Table(_) => "a table".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn source(text: &str) -> ScenarioSource {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
        ScenarioSource::new(text.into(), &dir.join("t.toml"), &dir).unwrap()
    }

    const HOLE: &str = r#"
[vehicle]
preset = "light-truck-loaded"
front.bump_stop = "none"
[road]
kind = "hole"
length = 1.0
depth = 0.15
[run]
speed_kmh = 40.0
duration = 1.0
"#;

    #[test]
    fn a_set_key_equals_the_value_written_in_the_file() {
        let s = source(HOLE);
        let set = s
            .with_numbers(&[("run.speed_kmh", 25.0), ("road.depth", 0.1)])
            .unwrap();
        let written = Scenario::from_toml(
            &HOLE
                .replace("speed_kmh = 40.0", "speed_kmh = 25.0")
                .replace("depth = 0.15", "depth = 0.1"),
            s.file(),
            s.file().parent().unwrap(),
        )
        .unwrap();
        assert_eq!(set, written);
        // A preset key absent in the file, and an integer key.
        let heavy = s.with_numbers(&[("vehicle.sprung_mass", 9000.0)]).unwrap();
        assert_eq!(heavy.vehicle.sprung_mass, 9000.0);
        assert_eq!(heavy.vehicle.cg_to_front, written.vehicle.cg_to_front);
        let stop = s
            .with_numbers(&[("vehicle.rear.bump_stop.at", -0.2)])
            .unwrap();
        assert_eq!(stop.vehicle.rear.bump_stop.as_ref().unwrap().at, -0.2);
        assert_eq!(
            stop.vehicle.rear.bump_stop.as_ref().unwrap().force,
            written.vehicle.rear.bump_stop.as_ref().unwrap().force
        );
    }

    #[test]
    fn keys_that_are_not_numbers_are_named() {
        let s = source(HOLE);
        let msg = |key: &str, v: f64| s.with_numbers(&[(key, v)]).unwrap_err().to_string();
        assert!(msg("road.kind", 1.0).contains("`road.kind`: is not a number"));
        assert!(msg("vehicle.front.spring", 1.0).contains("is not a number"));
        // A key naming a curve file says what to use instead.
        let spring = msg("vehicle.front.spring", 1.0);
        assert!(
            spring.contains("a curve file")
                && spring.contains("--front-stiffness")
                && spring.contains("suspension.stiffness_factor")
                && spring.contains("a number (N/m) for `vehicle.front.spring`"),
            "{spring}"
        );
        let damper = msg("vehicle.rear.damper", 1.0);
        assert!(
            damper.contains("--rear-damping") && damper.contains("(N s/m)"),
            "{damper}"
        );
        let stop = msg("vehicle.rear.bump_stop.force", 1.0);
        assert!(
            stop.contains("no factor scales a stop")
                && stop.contains("`vehicle.rear.bump_stop.force`"),
            "{stop}"
        );
        let stop = msg("vehicle.front.bump_stop.at", -0.2);
        assert!(
            stop.contains("`vehicle.front.bump_stop` the string \"none\""),
            "{stop}"
        );
        assert!(msg("vehicle.sprung", 1.0).contains("unknown field `sprung`"));
        assert!(msg("vehicle.sprung_mass", -1.0).contains("is -1"));
        assert!(msg("run..speed_kmh", 1.0).contains("dotted key path"));
        assert!(msg("run.speed_kmh.x", 1.0).contains("`run.speed_kmh` the number 40"));
    }

    /// The curve and profile files are read once, by the first scenario made from the source;
    /// the cases after it do not read them again (they are gone here).
    #[test]
    fn files_are_read_once_per_source() {
        let dir = tempfile::TempDir::new().unwrap();
        let curves = Path::new(env!("CARGO_MANIFEST_DIR")).join("curves");
        std::fs::copy(curves.join("front_spring.csv"), dir.path().join("s.csv")).unwrap();
        std::fs::write(
            dir.path().join("p.csv"),
            "distance_m,left_m\n0,0\n1,0.01\n2,0\n",
        )
        .unwrap();
        let text = r#"
[vehicle]
preset = "light-truck-loaded"
front.spring = "s.csv"
[road]
kind = "profile"
file = "p.csv"
[run]
speed_kmh = 40.0
duration = 1.0
"#;
        let file = dir.path().join("t.toml");
        let s = ScenarioSource::new(text.into(), &file, dir.path()).unwrap();
        let base = s.scenario().unwrap();
        assert_eq!(
            s.files().paths(),
            vec![dir.path().join("p.csv"), dir.path().join("s.csv")]
        );
        std::fs::remove_file(dir.path().join("s.csv")).unwrap();
        std::fs::remove_file(dir.path().join("p.csv")).unwrap();
        let case = s.with_numbers(&[("run.speed_kmh", 40.0)]).unwrap();
        assert_eq!(case, base);
        assert!(Scenario::from_toml(text, &file, dir.path()).is_err());
    }
}
