//! Helpers shared by the integration tests.
#![allow(dead_code)] // not every helper is used

use std::path::{Path, PathBuf};
use vdyn::integrate::{Interval, Observer, Sample};
use vdyn::{Result, Scenario, Simulation, State};

/// The `vdyn` binary of this build, as a command to run.
pub fn vdyn() -> assert_cmd::Command {
    assert_cmd::Command::cargo_bin("vdyn").expect("binary built")
}

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A shipped scenario file.
pub fn shipped(name: &str) -> PathBuf {
    root().join("scenarios").join(name)
}

/// The names (file stems) of every shipped scenario, sorted.
pub fn shipped_names() -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(root().join("scenarios"))
        .expect("scenarios/ exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .filter_map(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
        .collect();
    names.sort();
    names
}

/// Parse scenario text as if it were a file in `scenarios/`.
pub fn scenario(toml: &str) -> Scenario {
    let dir = root().join("scenarios");
    Scenario::from_toml(toml, &dir.join("test.toml"), &dir).expect("valid test scenario")
}

/// Prepare scenario text.
pub fn sim(toml: &str) -> Simulation {
    Simulation::prepare(scenario(toml)).expect("scenario prepares")
}

/// Calls a closure for the initial sample and at the end of every step.
pub struct Each<F: FnMut(&Sample)>(pub F);

impl<F: FnMut(&Sample)> Observer for Each<F> {
    fn observe(&mut self, sample: &Sample, _: Option<&Interval>) -> Result<()> {
        (self.0)(sample);
        Ok(())
    }
}

/// Collect the whole trajectory (every step).
pub fn trajectory(sim: &Simulation) -> Vec<(f64, State)> {
    let mut out = Vec::new();
    sim.run_with(&mut Each(|s: &Sample| out.push((s.t, *s.y))))
        .expect("run succeeds");
    out
}

/// Read a whole file.
pub fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Run scenario text `toml` (with extra files beside it) and assert that it is bad input: exit
/// code 2, every one of `needles` in the message, no panic, and no output directory created.
pub fn rejects(toml: &str, files: &[(&str, &str)], needles: &[&str]) {
    let tmp = tempfile::TempDir::new().unwrap();
    std::fs::write(tmp.path().join("case.toml"), toml).unwrap();
    for (name, text) in files {
        std::fs::write(tmp.path().join(name), text).unwrap();
    }
    let assert = vdyn()
        .current_dir(tmp.path())
        .args(["run", "case.toml", "-o", "out"])
        .assert()
        .code(2);
    let stderr = String::from_utf8_lossy(&assert.get_output().stderr).into_owned();
    for n in needles {
        assert!(
            stderr.contains(n),
            "stderr lacks `{n}`:\n{stderr}\nfor:\n{toml}"
        );
    }
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(
        !std::path::Path::new(&tmp.path().join("out")).exists(),
        "output dir created for:\n{toml}"
    );
}

/// The indices of the cases no other case dominates (at least as small in both coordinates
/// and smaller in one): the Pareto set by its definition, in O(n^2).
pub fn pareto_by_definition(p: &[(f64, f64)]) -> Vec<usize> {
    (0..p.len())
        .filter(|&i| {
            !(0..p.len()).any(|j| {
                p[j].0 <= p[i].0 && p[j].1 <= p[i].1 && (p[j].0 < p[i].0 || p[j].1 < p[i].1)
            })
        })
        .collect()
}

/// The rows of a CSV file (no quoted commas) as maps from column name to cell.
pub fn csv_rows(path: &Path) -> Vec<std::collections::HashMap<String, String>> {
    let text = read(path);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    lines
        .map(|l| {
            header
                .iter()
                .zip(l.split(','))
                .map(|(h, c)| (h.to_string(), c.to_string()))
                .collect()
        })
        .collect()
}
